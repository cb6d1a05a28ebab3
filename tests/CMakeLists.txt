include(Catch)
# A test whose name CTest cannot pass back to Catch (a ';' splits it) would run nothing and pass:
# "No tests ran" fails it instead.
set(CAPSULE_CATCH_PROPERTIES PROPERTIES FAIL_REGULAR_EXPRESSION "No tests ran")

# The Catch2 main, compiled once for every test binary. GCC 12 warns falsely
# (-Wmaybe-uninitialized, GCC PR 105593) inside libstdc++'s <regex>, which Catch2's main
# pulls in, in the optimised Debug builds of the asan preset: off for this file only.
add_library(capsule_catch_main STATIC main.cpp)
target_link_libraries(capsule_catch_main PUBLIC Catch2::Catch2)
target_compile_options(capsule_catch_main PRIVATE -Wno-maybe-uninitialized)

# The one harness for running a built program and for scratch folders that are removed when a
# test ends (support/run_program.hpp). CAPSULE_EXE only names the file: the binaries that run the
# program depend on it themselves (add_dependencies below), the others need not wait for it.
add_library(capsule_test_support STATIC support/run_program.cpp)
target_compile_definitions(capsule_test_support PRIVATE CAPSULE_EXE="$<TARGET_FILE:capsule>")
target_link_libraries(capsule_test_support PRIVATE capsule_warnings)

# One Catch2 binary per library.
add_executable(test_geometry
  geometry/test_shapes.cpp
  geometry/test_mass_properties.cpp
  geometry/test_transform.cpp
  geometry/test_mesh_check.cpp
  geometry/test_mesh_io.cpp
  geometry/test_ray_scene.cpp
  geometry/test_hull_precision.cpp
  geometry/test_mesh_hostile.cpp
)
target_link_libraries(test_geometry PRIVATE capsule::geometry capsule_test_support capsule_catch_main capsule_warnings)
catch_discover_tests(test_geometry ${CAPSULE_CATCH_PROPERTIES})

# The program's command-line contract, run against the real executable.
add_executable(test_cli apps/test_cli.cpp apps/test_config.cpp)
# capsule::aero only to read back the files the program writes (DampingTable::read).
target_link_libraries(test_cli PRIVATE capsule::aero pugixml::pugixml capsule_test_support capsule_catch_main nlohmann_json::nlohmann_json capsule_warnings)
add_dependencies(test_cli capsule)
catch_discover_tests(test_cli ${CAPSULE_CATCH_PROPERTIES})

add_executable(test_aero
  aero/test_flow.cpp
  aero/test_newtonian.cpp
  aero/test_shadow.cpp
  aero/test_gemini.cpp
  aero/test_table.cpp
  aero/test_render.cpp
  aero/test_rate_derivatives.cpp
  aero/test_dynamic_derivatives.cpp
  aero/test_afterbody.cpp
  aero/test_damping.cpp
  aero/test_database.cpp
  aero/test_daveml.cpp
  aero/test_trim_finder.cpp
  common/test_input_file.cpp
)
target_link_libraries(test_aero PRIVATE capsule::aero pugixml::pugixml capsule_test_support capsule_catch_main capsule_warnings)
# test_render.cpp runs the program too: which shared libraries a command loads (the image codecs
# only where a picture is made).
add_dependencies(test_aero capsule)
catch_discover_tests(test_aero ${CAPSULE_CATCH_PROPERTIES})

add_executable(test_dynamics
  dynamics/test_atmosphere.cpp
  dynamics/test_heating.cpp
  dynamics/test_orbit.cpp
  dynamics/test_chapman.cpp
  dynamics/test_point_mass.cpp
  dynamics/test_aero_tables.cpp
  dynamics/test_entry_models.cpp
  dynamics/test_pitch.cpp
)
target_link_libraries(test_dynamics PRIVATE capsule::dynamics capsule_catch_main capsule_warnings)
catch_discover_tests(test_dynamics ${CAPSULE_CATCH_PROPERTIES})

add_executable(test_windtunnel
  windtunnel/test_delay_integrator.cpp
  windtunnel/test_test_section.cpp
  windtunnel/test_signal_fit.cpp
  windtunnel/test_tunnel.cpp
)
target_link_libraries(test_windtunnel PRIVATE capsule::windtunnel capsule_catch_main capsule_warnings)
catch_discover_tests(test_windtunnel ${CAPSULE_CATCH_PROPERTIES})

add_executable(test_studies
  studies/test_case.cpp
  studies/test_whatif.cpp
  studies/test_report.cpp
  studies/test_output_kinds.cpp
  studies/test_plot.cpp
)
target_link_libraries(test_studies PRIVATE capsule::studies capsule_test_support capsule_catch_main capsule_warnings)
target_compile_definitions(test_studies PRIVATE CAPSULE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_studies capsule)
catch_discover_tests(test_studies ${CAPSULE_CATCH_PROPERTIES})

# examples/minimal.cpp, run on the committed Gemini mesh and checked against the report.
add_executable(test_examples examples/test_minimal.cpp)
target_link_libraries(test_examples PRIVATE capsule_test_support capsule_catch_main capsule_warnings)
target_compile_definitions(test_examples PRIVATE MINIMAL_EXE="$<TARGET_FILE:minimal>" CAPSULE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_examples minimal)
catch_discover_tests(test_examples ${CAPSULE_CATCH_PROPERTIES})

# scripts/compare-outputs (the proof that behaviour is unchanged) on folders with known changes.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME compare_outputs_selftest COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_compare_outputs.py)
