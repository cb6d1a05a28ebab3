# The `capsule` program: thin; parse, call the libraries, write.
add_executable(capsule
  main.cpp
  cli.cpp
  mesh_commands.cpp
  render_command.cpp
  aero_commands.cpp
  flight_commands.cpp
  stability_commands.cpp
  tunnel_command.cpp
  pitch_command.cpp
  database_command.cpp
  whatif_command.cpp
  report_command.cpp
  plot.cpp
)
target_include_directories(capsule PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# assimp for its version functions; `capsule version` reads the CGAL and Embree versions from
# their headers only.
target_link_libraries(capsule PRIVATE capsule::studies capsule::windtunnel capsule::dynamics capsule::aero capsule::geometry CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
                      assimp::assimp capsule_warnings)

# tests/aero/test_render.cpp runs the program too (which shared libraries a command loads:
# the image codecs only where a picture is made), so test_aero is told the program's path
# and built after it. tests/ is added after apps/: deferred to the end of the top level.
function(capsule_give_test_render_the_program)
  if(TARGET test_aero)
    set_property(SOURCE ${PROJECT_SOURCE_DIR}/tests/aero/test_render.cpp DIRECTORY ${PROJECT_SOURCE_DIR}/tests
                 APPEND PROPERTY COMPILE_DEFINITIONS "CAPSULE_EXE=\"$<TARGET_FILE:capsule>\"")
    add_dependencies(test_aero capsule)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL capsule_give_test_render_the_program)
