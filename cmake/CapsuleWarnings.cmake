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
