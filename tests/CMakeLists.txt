include(Catch)

# One Catch2 binary per library.
add_executable(test_geometry
  main.cpp
  geometry/test_shapes.cpp
  geometry/test_mass_properties.cpp
  geometry/test_transform.cpp
  geometry/test_mesh_check.cpp
  geometry/test_mesh_io.cpp
  geometry/test_ray_scene.cpp
)
target_link_libraries(test_geometry PRIVATE capsule::geometry Catch2::Catch2 capsule_warnings)
target_compile_definitions(test_geometry PRIVATE CAPSULE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
catch_discover_tests(test_geometry)

# The program's command-line contract, run against the real executable.
add_executable(test_cli main.cpp apps/test_cli.cpp)
target_link_libraries(test_cli PRIVATE Catch2::Catch2 nlohmann_json::nlohmann_json capsule_warnings)
target_compile_definitions(test_cli PRIVATE CAPSULE_EXE="$<TARGET_FILE:capsule>")
add_dependencies(test_cli capsule)
catch_discover_tests(test_cli)

add_executable(test_aero
  main.cpp
  aero/test_flow.cpp
  aero/test_newtonian.cpp
  aero/test_shadow.cpp
  aero/test_gemini.cpp
  aero/test_table.cpp
  aero/test_render.cpp
)
target_link_libraries(test_aero PRIVATE capsule::aero Catch2::Catch2 capsule_warnings)
catch_discover_tests(test_aero)
