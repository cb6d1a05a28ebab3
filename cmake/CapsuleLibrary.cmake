# capsule_library(NAME ALIAS ALIAS_NAME INCLUDE DIR SOURCES ... [PUBLIC ...] [PRIVATE ...]):
# one of the project's libraries, the same way every time: capsule_NAME with the alias
# capsule::ALIAS_NAME, its public headers in DIR, the project's warnings, and its dependences
# (PUBLIC: what its headers use; PRIVATE: what only its sources use).
function(capsule_library name)
  cmake_parse_arguments(ARG "" "ALIAS;INCLUDE" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  add_library(capsule::${ARG_ALIAS} ALIAS ${name})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${ARG_INCLUDE}>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE capsule_warnings ${ARG_PRIVATE})
endfunction()
