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

# capsule_test(NAME SOURCES ... LIBS ... [RUNS_PROGRAM]): one Catch2 binary, its test cases
# discovered by CTest. RUNS_PROGRAM: it runs the built `capsule` (tests/support/run_program.hpp),
# so it is built after it.
function(capsule_test name)
  cmake_parse_arguments(ARG "RUNS_PROGRAM" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} capsule_test_support capsule_catch_main capsule_warnings)
  if(ARG_RUNS_PROGRAM)
    add_dependencies(${name} capsule)
  endif()
  catch_discover_tests(${name} ${CAPSULE_CATCH_PROPERTIES})
endfunction()

# One Catch2 binary per library.
capsule_test(test_geometry LIBS capsule::geometry SOURCES
  geometry/test_shapes.cpp geometry/test_mass_properties.cpp geometry/test_transform.cpp
  geometry/test_mesh_check.cpp geometry/test_mesh_io.cpp geometry/test_ray_scene.cpp
  geometry/test_hull_precision.cpp geometry/test_mesh_hostile.cpp)

# The program's command-line contract, run against the real executable. capsule::aero only to
# read back the files the program writes (DampingTable::read).
capsule_test(test_cli RUNS_PROGRAM LIBS capsule::aero pugixml::pugixml nlohmann_json::nlohmann_json SOURCES
  apps/test_cli.cpp apps/test_config.cpp)

# test_render.cpp runs the program too: which shared libraries a command loads (the image codecs
# only where a picture is made).
capsule_test(test_aero RUNS_PROGRAM LIBS capsule::aero pugixml::pugixml SOURCES
  aero/test_flow.cpp aero/test_newtonian.cpp aero/test_shadow.cpp aero/test_gemini.cpp
  aero/test_table.cpp aero/test_render.cpp aero/test_rate_derivatives.cpp
  aero/test_dynamic_derivatives.cpp aero/test_afterbody.cpp aero/test_damping.cpp
  aero/test_database.cpp aero/test_daveml.cpp aero/test_trim_finder.cpp
  common/test_input_file.cpp)

capsule_test(test_dynamics LIBS capsule::dynamics SOURCES
  dynamics/test_atmosphere.cpp dynamics/test_heating.cpp dynamics/test_orbit.cpp
  dynamics/test_chapman.cpp dynamics/test_point_mass.cpp dynamics/test_aero_tables.cpp
  dynamics/test_entry_models.cpp dynamics/test_pitch.cpp)

capsule_test(test_windtunnel LIBS capsule::windtunnel SOURCES
  windtunnel/test_delay_integrator.cpp windtunnel/test_test_section.cpp
  windtunnel/test_signal_fit.cpp windtunnel/test_tunnel.cpp)

capsule_test(test_studies RUNS_PROGRAM LIBS capsule::studies SOURCES
  studies/test_case.cpp studies/test_case_vehicle.cpp studies/test_whatif.cpp studies/test_whatif_pitch.cpp studies/test_report.cpp
  studies/test_output_kinds.cpp studies/test_plot.cpp studies/test_whatif_job.cpp)
target_compile_definitions(test_studies PRIVATE CAPSULE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# examples/minimal.cpp, run on the committed Gemini mesh and checked against the report.
capsule_test(test_examples SOURCES examples/test_minimal.cpp)
target_compile_definitions(test_examples PRIVATE MINIMAL_EXE="$<TARGET_FILE:minimal>" CAPSULE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_examples minimal)

# scripts/compare-outputs (the proof that behaviour is unchanged) on folders with known changes.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME compare_outputs_selftest COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_compare_outputs.py)

# The Python module's tests (tests/python, pytest; issue 17), one CTest test per file, against the
# module in <build>/python and the built program (CAPSULE_EXE) they compare with. Under the
# sanitizers the extension would need the ASan runtime preloaded into the interpreter: there each
# file is reported as skipped, saying so (SKIP_RETURN_CODE).
file(GLOB capsule_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(t ${capsule_python_tests})
  get_filename_component(n ${t} NAME_WE)
  if(CAPSULE_SANITIZE)
    add_test(NAME python.${n} COMMAND ${Python_EXECUTABLE} -c
             "print('skipped: the Python tests run in the release suite; under ASan the interpreter would need the sanitizer runtime preloaded'); raise SystemExit(77)")
    set_tests_properties(python.${n} PROPERTIES SKIP_RETURN_CODE 77)
  else()
    add_test(NAME python.${n} COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.${n} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CAPSULE_EXE=$<TARGET_FILE:capsule>;CAPSULE_SOURCE_DIR=${CMAKE_SOURCE_DIR};CAPSULE_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
  endif()
endforeach()
