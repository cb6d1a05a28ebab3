# capsule_windtunnel: the virtual wind tunnel (issue 6, in progress).
add_library(capsule_windtunnel
  src/test_section.cpp
  src/signal_fit.cpp
  src/tunnel.cpp
  src/campaign.cpp
)
add_library(capsule::windtunnel ALIAS capsule_windtunnel)
target_include_directories(capsule_windtunnel PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(capsule_windtunnel PUBLIC capsule::aero Eigen3::Eigen PRIVATE capsule_warnings)
