# capsule_aero: the aerodynamics, in four libraries by concern, each depending only on those
# listed before it:
#   panel/      capsule_aero_panel      the static modified-Newtonian panel method: flow and
#                                       Cp_max, panels, shadow masks, coefficients per part,
#                                       trim and static derivatives, the named cases,
#                                       closed-form references
#   separated/  capsule_aero_separated  separated flow and dynamic stability: afterbody models,
#                                       the split body, calibration, pitch-rate derivatives,
#                                       Ericsson's relations and the damping picture
#   tables/     capsule_aero_tables     table formats: the aerodynamic table (CSV), DAVE-ML,
#                                       JSBSim, the database engine's per-Mach core
#   render/     capsule_aero_render     pressure-map pictures (OpenCV) and VTK surfaces
# capsule::aero is all four.

capsule_library(capsule_aero_panel ALIAS aero_panel INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/panel/include
  SOURCES
  panel/src/flow.cpp
  panel/src/panels.cpp
  panel/src/solver.cpp
  panel/src/coefficients.cpp
  panel/src/trim.cpp
  panel/src/cases.cpp
  PUBLIC capsule::geometry TBB::tbb
  PRIVATE fmt::fmt
)

capsule_library(capsule_aero_separated ALIAS aero_separated INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/separated/include
  SOURCES
  separated/src/rate_derivatives.cpp
  separated/src/dynamic_derivatives.cpp
  separated/src/afterbody.cpp
  separated/src/calibration.cpp
  separated/src/damping.cpp
  PUBLIC capsule::aero_panel
  PRIVATE fmt::fmt
)

capsule_library(capsule_aero_tables ALIAS aero_tables INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/tables/include
  SOURCES
  tables/src/table.cpp
  tables/src/daveml.cpp
  tables/src/table_file.cpp
  tables/src/database.cpp
  PUBLIC capsule::aero_separated capsule::aero_panel
  PRIVATE fmt::fmt pugixml::pugixml
)

capsule_library(capsule_aero_render ALIAS aero_render INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/render/include
  SOURCES
  render/src/render.cpp
  render/src/png_codec.cpp
  render/src/vtk.cpp
  PUBLIC capsule::aero_panel
  PRIVATE fmt::fmt opencv_core opencv_imgproc ${CMAKE_DL_LIBS}
)

add_library(capsule_aero INTERFACE)
add_library(capsule::aero ALIAS capsule_aero)
target_link_libraries(capsule_aero INTERFACE capsule::aero_panel capsule::aero_separated capsule::aero_tables
                      capsule::aero_render)

# capsule_png_codec: OpenCV's image codecs (cv::imencode / cv::imdecode) behind a plain-C
# table (render/src/png_codec_abi.h). libopencv_imgcodecs alone pulls in ~140 shared libraries
# (GDAL, Poppler, HDF5, ...), so nothing links it: write_png / read_png dlopen() this
# module on first use (render/src/png_codec.cpp) and commands that make no picture start
# without them. Looked for at its build path (compiled in below), then beside the program;
# $CAPSULE_PNG_CODEC overrides both.
add_library(capsule_png_codec MODULE render/src/png_codec_module.cpp)
set_target_properties(capsule_png_codec PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(capsule_png_codec PRIVATE capsule_warnings opencv_core opencv_imgcodecs)
# Built with the library, so every program and test that links capsule_aero_render finds it.
add_dependencies(capsule_aero_render capsule_png_codec)
set_property(SOURCE render/src/png_codec.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  "CAPSULE_PNG_CODEC_BUILD_PATH=\"$<TARGET_FILE:capsule_png_codec>\""
  "CAPSULE_PNG_CODEC_FILE_NAME=\"$<TARGET_FILE_NAME:capsule_png_codec>\"")
