# capsule_studies: the case layer (one case, one TOML reader), the database job, the what-if
# sweeps and their outputs, and the results report (issues 8, 15). Above aero and dynamics.
add_library(capsule_studies
  src/case.cpp
  src/database_job.cpp
  src/json.cpp
  src/plot.cpp
  src/whatif.cpp
  src/whatif_job.cpp
  src/report.cpp
  src/output_kinds.cpp
)
add_library(capsule::studies ALIAS capsule_studies)
target_include_directories(capsule_studies PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(capsule_studies
  PUBLIC capsule::dynamics capsule::aero capsule::geometry nlohmann_json::nlohmann_json
  PRIVATE capsule_warnings fmt::fmt tomlplusplus::tomlplusplus capsule::source_identity)
