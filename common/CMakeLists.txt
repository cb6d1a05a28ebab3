# capsule_common: what every library uses: the input error, units at the edges (lengths,
# degrees), the angle constants, atomic file writes. Depends on nothing of the project.
add_library(capsule_common
  src/units.cpp
  src/atomic_file.cpp
  src/csv.cpp
)
add_library(capsule::common ALIAS capsule_common)
target_include_directories(capsule_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_link_libraries(capsule_common PRIVATE capsule_warnings)
