# The Python module `capsule` (issue 17): the compiled extension _capsule (pybind11, numpy) and
# the pure-Python package around it, laid out in the build tree as <build>/python/capsule/ so
# that PYTHONPATH=<build>/python imports it, and installed by `cmake --install` into the
# interpreter's site-packages (CAPSULE_PYTHON_INSTALL_DIR). docs/python.md is its guide.
# NO_EXTRAS: no link-time optimisation (the libraries it links are not LTO objects, so it buys nothing
# and slows the link) and no strip.
pybind11_add_module(_capsule NO_EXTRAS
  src/module.cpp
  src/arrays.cpp
  src/geometry.cpp
  src/aero.cpp
  src/stability.cpp
  src/flight.cpp
  src/studies.cpp)
target_link_libraries(_capsule PRIVATE capsule::studies capsule::windtunnel capsule::dynamics capsule::aero
  capsule::geometry capsule::common Python::NumPy fmt::fmt TBB::tbb capsule_warnings)
set(capsule_python_dir ${CMAKE_BINARY_DIR}/python/capsule)
set_target_properties(_capsule PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${capsule_python_dir})

# The package's Python files and type stubs, copied beside the extension at build time.
file(GLOB capsule_python_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/capsule/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/capsule/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/capsule/py.typed)
set(capsule_python_copies)
foreach(f ${capsule_python_files})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${capsule_python_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f}
                     ${capsule_python_dir}/${name} DEPENDS ${f} COMMENT "python/capsule/${name}" VERBATIM)
  list(APPEND capsule_python_copies ${capsule_python_dir}/${name})
endforeach()
add_custom_target(capsule_python ALL DEPENDS ${capsule_python_copies})
add_dependencies(_capsule capsule_python)

execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE capsule_site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(CAPSULE_PYTHON_INSTALL_DIR ${capsule_site} CACHE PATH "Where `cmake --install` puts the package capsule")
install(TARGETS _capsule LIBRARY DESTINATION ${CAPSULE_PYTHON_INSTALL_DIR}/capsule COMPONENT python)
install(FILES ${capsule_python_files} DESTINATION ${CAPSULE_PYTHON_INSTALL_DIR}/capsule COMPONENT python)
