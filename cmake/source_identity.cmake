# Run at every build (cmake -P, from common/CMakeLists.txt), not only at configure: writes the
# identity of the source the program is built from to OUTPUT, a C++ fragment, and rewrites it only
# when the identity changed, so an unchanged tree rebuilds nothing and a changed one recompiles the
# one translation unit that includes it (common/src/source_identity.cpp).
#
#   -DSOURCE_DIR=<the source tree>  -DOUTPUT=<generated/capsule/source_identity.inc>
#
# The program's sources: the files below that build the libraries and the program (their names and
# contents); tests, docs, examples and meshes are not part of it.
#   git, no change in them:  "<revision, 12 hex>"
#   git, changed:            "<revision>-dirty+<source hash>"
#   no git (a tarball):      "src+<source hash>"
# The source hash is the first 16 hex digits of a SHA-256 over each source file's path and the
# SHA-256 of its contents, in path order. What it does not see: the compiler, its flags and the
# versions of the libraries the program links (those print in `capsule version`).
set(_program_sources CMakeLists.txt CMakePresets.json cmake common geometry aero dynamics windtunnel studies apps)

function(_source_hash out)
  set(_files "")
  foreach(p IN LISTS _program_sources)
    if(IS_DIRECTORY "${SOURCE_DIR}/${p}")
      file(GLOB_RECURSE _f RELATIVE "${SOURCE_DIR}" "${SOURCE_DIR}/${p}/*")
      list(APPEND _files ${_f})
    elseif(EXISTS "${SOURCE_DIR}/${p}")
      list(APPEND _files "${p}")
    endif()
  endforeach()
  list(SORT _files)
  set(_all "")
  foreach(f IN LISTS _files)
    file(SHA256 "${SOURCE_DIR}/${f}" _h)
    string(APPEND _all "${f} ${_h}\n")
  endforeach()
  string(SHA256 _h "${_all}")
  string(SUBSTRING "${_h}" 0 16 _h)
  set(${out} "${_h}" PARENT_SCOPE)
endfunction()

set(_identity "")
find_program(_git git)
if(_git)
  execute_process(COMMAND "${_git}" -C "${SOURCE_DIR}" rev-parse --short=12 HEAD
                  OUTPUT_VARIABLE _rev OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc ERROR_QUIET)
  if(_rc EQUAL 0 AND _rev)
    # Modified, staged, deleted or new (not ignored) files among the program's sources.
    # --no-optional-locks: a build must not take the index lock from a git command running beside it.
    execute_process(COMMAND "${_git}" -C "${SOURCE_DIR}" --no-optional-locks status --porcelain --untracked-files=all -- ${_program_sources}
                    OUTPUT_VARIABLE _changes RESULT_VARIABLE _rc ERROR_QUIET)
    if(_rc EQUAL 0)
      if(_changes STREQUAL "")
        set(_identity "${_rev}")
      else()
        _source_hash(_h)
        set(_identity "${_rev}-dirty+${_h}")
      endif()
    endif()
  endif()
endif()
if(_identity STREQUAL "")
  _source_hash(_h)
  set(_identity "src+${_h}")
endif()

set(_text "// Generated at build time by cmake/source_identity.cmake; do not edit.\n#define CAPSULE_SOURCE_IDENTITY \"${_identity}\"\n")
set(_old "")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" _old)
endif()
if(NOT _old STREQUAL _text)
  file(WRITE "${OUTPUT}" "${_text}")
endif()
