# capsule_dynamics: atmosphere, deorbit and coast, entry trajectories, heating.
add_library(capsule_dynamics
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
)
add_library(capsule::dynamics ALIAS capsule_dynamics)
target_include_directories(capsule_dynamics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(capsule_dynamics
  PUBLIC capsule::aero Eigen3::Eigen Boost::headers
  PRIVATE capsule_warnings fmt::fmt)
