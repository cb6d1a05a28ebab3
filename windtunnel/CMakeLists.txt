# capsule_windtunnel: the virtual wind tunnel: test section, free and forced oscillation, the
# reduction of their records, campaigns.
capsule_library(capsule_windtunnel ALIAS windtunnel INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
  src/test_section.cpp
  src/signal_fit.cpp
  src/tunnel.cpp
  src/campaign.cpp
  PUBLIC capsule::aero Eigen3::Eigen
)
