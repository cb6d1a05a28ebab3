# capsule_geometry: Mesh, parametric shapes, mesh I/O (assimp), checks and repair (CGAL),
# mass properties, rigid transforms.
add_library(capsule_geometry
  src/mesh.cpp
  src/units.cpp
  src/transform.cpp
  src/profile.cpp
  src/shapes.cpp
  src/mass_properties.cpp
  src/atomic_file.cpp
  src/mesh_check.cpp
  src/mesh_io.cpp
  src/ray_scene.cpp
  src/convex_hull.cpp
)
add_library(capsule::geometry ALIAS capsule_geometry)
target_include_directories(capsule_geometry PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_link_libraries(capsule_geometry
  PUBLIC Eigen3::Eigen
  PRIVATE capsule_warnings assimp::assimp embree)
include(CGAL_TBB_support)
target_link_libraries(capsule_geometry PRIVATE CGAL::CGAL CGAL::TBB_support)
