# capsule_geometry: Mesh, parametric shapes, mesh I/O (assimp), checks and repair (CGAL),
# the convex hull (CGAL), mass properties, rigid transforms, the ray scene (Embree).

# CGAL is slow to compile and brings -frounding-math: its two translation units build
# apart, so its flags stay off the rest of the library.
include(CGAL_TBB_support)
add_library(capsule_geometry_cgal OBJECT
  src/mesh_check.cpp
  src/convex_hull.cpp
)
target_include_directories(capsule_geometry_cgal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/common/include)
target_link_libraries(capsule_geometry_cgal PRIVATE Eigen3::Eigen CGAL::CGAL CGAL::TBB_support capsule_warnings)
set_target_properties(capsule_geometry_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(capsule_geometry
  src/mesh.cpp
  src/transform.cpp
  src/profile.cpp
  src/shapes.cpp
  src/mass_properties.cpp
  src/mesh_io.cpp
  src/ray_scene.cpp
  src/surface_checks.cpp
  $<TARGET_OBJECTS:capsule_geometry_cgal>
)
add_library(capsule::geometry ALIAS capsule_geometry)
target_include_directories(capsule_geometry PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_link_libraries(capsule_geometry
  PUBLIC capsule::common Eigen3::Eigen
  PRIVATE capsule_warnings assimp::assimp embree nlohmann_json::nlohmann_json fmt::fmt
  # What the CGAL objects need at link time (GMP, MPFR, TBB), without its compile flags.
  $<LINK_ONLY:CGAL::CGAL> $<LINK_ONLY:CGAL::TBB_support>)
