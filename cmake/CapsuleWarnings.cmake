# One INTERFACE target carries the project's warning flags (and the sanitizer flags when
# CAPSULE_SANITIZE is on); every project target links it PRIVATE-ly.
add_library(capsule_warnings INTERFACE)
target_compile_options(capsule_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Wunused
  -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough)

if(CAPSULE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The fuzz build (preset `fuzz`): every translation unit carries libFuzzer's coverage
# instrumentation and the sanitizers; the fuzz targets link libFuzzer itself (tests/fuzz).
if(CAPSULE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CAPSULE_FUZZ needs clang (libFuzzer); use the preset `fuzz`")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
