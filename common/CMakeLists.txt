# capsule_common: what every library uses: the input error, units at the edges (lengths,
# degrees), the angle constants, atomic file writes, bounded reads of input files. Depends on nothing of the project.
add_library(capsule_common
  src/units.cpp
  src/atomic_file.cpp
  src/csv.cpp
  src/input_file.cpp
  src/budget.cpp
)
add_library(capsule::common ALIAS capsule_common)
target_include_directories(capsule_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_link_libraries(capsule_common PRIVATE capsule_warnings)

# The source identity (common/include/capsule/common/source_identity.hpp): generated at every build,
# not only at configure, so a rebuild after an edit carries the new one. The script rewrites its
# output only when the identity changed (Ninja then sees an unchanged byproduct and recompiles
# nothing); a new identity recompiles source_identity.cpp alone.
set(CAPSULE_SOURCE_IDENTITY_INC ${PROJECT_BINARY_DIR}/generated/capsule/source_identity.inc)
add_custom_target(capsule_source_identity_inc
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${CAPSULE_SOURCE_IDENTITY_INC}
          -P ${PROJECT_SOURCE_DIR}/cmake/source_identity.cmake
  BYPRODUCTS ${CAPSULE_SOURCE_IDENTITY_INC}
  COMMENT "Source identity"
  VERBATIM)
add_library(capsule_source_identity STATIC src/source_identity.cpp)
add_library(capsule::source_identity ALIAS capsule_source_identity)
add_dependencies(capsule_source_identity capsule_source_identity_inc)
target_include_directories(capsule_source_identity PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_link_libraries(capsule_source_identity PRIVATE capsule_warnings)
