# capsule_studies: the case layer (one case, one TOML reader), the database job, the what-if
# sweeps and their outputs, and the results report (issues 8, 15). Above aero and dynamics.
capsule_library(capsule_studies ALIAS studies INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
  src/case.cpp
  src/database_job.cpp
  src/job.cpp
  src/json.cpp
  src/flight_json.cpp
  src/entry.cpp
  src/pitch.cpp
  src/stability_json.cpp
  src/plot.cpp
  src/flight_outputs.cpp
  src/whatif.cpp
  src/whatif_job.cpp
  src/report.cpp
  src/output_kinds.cpp
  PUBLIC capsule::windtunnel capsule::dynamics capsule::aero capsule::geometry nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt tomlplusplus::tomlplusplus capsule::source_identity
)
