# capsule_dynamics: atmosphere, deorbit and coast, entry trajectories, heating.
capsule_library(capsule_dynamics ALIAS dynamics INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
  src/atmosphere.cpp
  src/us76.cpp
  src/heating.cpp
  src/orbit.cpp
  src/chapman.cpp
  src/point_mass.cpp
  src/aero_tables.cpp
  src/pitch.cpp
  src/pitch_analysis.cpp
  src/pitch_scenario.cpp
  PUBLIC capsule::aero Eigen3::Eigen Boost::headers
  PRIVATE fmt::fmt
)
