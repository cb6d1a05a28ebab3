# capsule_studies: what-if sweeps and the results report (issue 8). Above aero and dynamics.
add_library(capsule_studies
  src/whatif.cpp
  src/report.cpp
)
add_library(capsule::studies ALIAS capsule_studies)
target_include_directories(capsule_studies PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(capsule_studies
  PUBLIC capsule::dynamics capsule::aero capsule::geometry nlohmann_json::nlohmann_json
  PRIVATE capsule_warnings fmt::fmt)
