# libFuzzer targets (configure preset `fuzz`: clang, -fsanitize=fuzzer-no-link plus ASan and
# UBSan on the whole project; scripts/fuzz builds and runs them). One binary per reader: the
# mesh formats (the extension picks the reader), the aerodynamics' table readers, the case
# layer's TOML readers and the list parser. Seed
# corpora in corpus/<target>/, inputs that once found a fault in regressions/<target>/.
set(capsule_fuzz_readers
  "mesh_stl|stl|.stl" "mesh_obj|obj|.obj" "mesh_ply|ply|.ply" "mesh_off|off|.off" "mesh_glb|glb|.glb"
  "mesh_gltf|gltf|.gltf" "aero_table|aero_table|.csv" "daveml|daveml|.dml" "damping_table|damping_table|.csv"
  "afterbody_table|afterbody_table|.csv" "case_database|case_database|.toml" "case_whatif|case_whatif|.toml"
  "config|config|.toml" "number_list|number_list|.txt" "vector3|vector3|.txt")
add_custom_target(fuzz_targets)
foreach(entry IN LISTS capsule_fuzz_readers)
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 reader)
  list(GET parts 2 extension)
  add_executable(fuzz_${name} fuzz_file_reader.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE CAPSULE_FUZZ_READER="${reader}" CAPSULE_FUZZ_EXTENSION="${extension}")
  target_link_libraries(fuzz_${name} PRIVATE capsule::geometry capsule::aero_tables capsule::aero_separated capsule::studies
                        capsule_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_targets fuzz_${name})
endforeach()
