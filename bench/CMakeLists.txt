# Throughput benchmarks (Google Benchmark). Problem sizes are in the benchmark names.
add_executable(bench_geometry
  bench_shapes.cpp
  bench_mesh_io.cpp
  bench_mesh_check.cpp
  bench_rays.cpp
)
target_link_libraries(bench_geometry PRIVATE capsule::geometry benchmark::benchmark benchmark::benchmark_main
                      capsule_warnings)

add_executable(bench_aero bench_aero.cpp bench_split.cpp bench_database.cpp bench_file_path.cpp)
target_link_libraries(bench_aero PRIVATE capsule::aero benchmark::benchmark benchmark::benchmark_main capsule_warnings)

add_executable(bench_dynamics bench_dynamics.cpp)
target_link_libraries(bench_dynamics PRIVATE capsule::dynamics benchmark::benchmark benchmark::benchmark_main capsule_warnings)

add_executable(bench_tunnel bench_tunnel.cpp)
target_link_libraries(bench_tunnel PRIVATE capsule::windtunnel benchmark::benchmark benchmark::benchmark_main capsule_warnings)

add_executable(bench_pitch bench_pitch.cpp)
target_link_libraries(bench_pitch PRIVATE capsule::dynamics benchmark::benchmark benchmark::benchmark_main capsule_warnings)

# The what-if campaign's cost per point (examples/gemini_campaign.toml read as `capsule whatif` reads it).
add_executable(bench_whatif bench_whatif.cpp)
target_link_libraries(bench_whatif PRIVATE capsule::studies benchmark::benchmark benchmark::benchmark_main capsule_warnings)
target_compile_definitions(bench_whatif PRIVATE CAPSULE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
