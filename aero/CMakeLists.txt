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
  PRIVATE capsule_warnings fmt::fmt pugixml::pugixml opencv_core opencv_imgproc opencv_imgcodecs)
