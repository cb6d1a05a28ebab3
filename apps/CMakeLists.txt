# The `capsule` program: thin; parse, call the libraries, write.
add_executable(capsule
  main.cpp
  cli.cpp
  config.cpp
  mesh_commands.cpp
  render_command.cpp
  aero_commands.cpp
  flight_commands.cpp
  entry_command.cpp
  stability_commands.cpp
  tunnel_command.cpp
  pitch_command.cpp
  database_command.cpp
  whatif_command.cpp
  report_command.cpp
)
target_include_directories(capsule PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# assimp for its version functions; `capsule version` reads the CGAL and Embree versions from
# their headers only.
target_link_libraries(capsule PRIVATE capsule::studies capsule::windtunnel capsule::dynamics capsule::aero capsule::geometry capsule::source_identity CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
                      assimp::assimp capsule_warnings)
