# capsule_aero: the modified-Newtonian panel method.
add_library(capsule_aero
  src/flow.cpp
  src/panels.cpp
  src/solver.cpp
  src/coefficients.cpp
  src/trim.cpp
  src/table.cpp
  src/cases.cpp
  src/render.cpp
  src/png_codec.cpp
  src/vtk.cpp
  src/rate_derivatives.cpp
  src/dynamic_derivatives.cpp
  src/afterbody.cpp
  src/calibration.cpp
  src/damping.cpp
  src/database.cpp
  src/daveml.cpp
)
add_library(capsule::aero ALIAS capsule_aero)
target_include_directories(capsule_aero PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(capsule_aero
  PUBLIC capsule::geometry TBB::tbb
  PRIVATE capsule_warnings fmt::fmt pugixml::pugixml opencv_core opencv_imgproc ${CMAKE_DL_LIBS})

# capsule_png_codec: OpenCV's image codecs (cv::imencode / cv::imdecode) behind a plain-C
# table (src/png_codec_abi.h). libopencv_imgcodecs alone pulls in ~140 shared libraries
# (GDAL, Poppler, HDF5, ...), so nothing links it: write_png / read_png dlopen() this
# module on first use (src/png_codec.cpp) and commands that make no picture start without
# them. Looked for at its build path (compiled in below), then beside the program;
# $CAPSULE_PNG_CODEC overrides both.
add_library(capsule_png_codec MODULE src/png_codec_module.cpp)
set_target_properties(capsule_png_codec PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(capsule_png_codec PRIVATE capsule_warnings opencv_core opencv_imgcodecs)
# Built with the library, so every program and test that links capsule_aero finds it.
add_dependencies(capsule_aero capsule_png_codec)
set_property(SOURCE src/png_codec.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  "CAPSULE_PNG_CODEC_BUILD_PATH=\"$<TARGET_FILE:capsule_png_codec>\""
  "CAPSULE_PNG_CODEC_FILE_NAME=\"$<TARGET_FILE_NAME:capsule_png_codec>\"")
