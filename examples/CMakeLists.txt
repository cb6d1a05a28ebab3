# minimal.cpp: the first file a newcomer reads; tests/examples/test_minimal.cpp runs it.
add_executable(minimal minimal.cpp)
target_link_libraries(minimal PRIVATE capsule::aero capsule::geometry capsule_warnings)
