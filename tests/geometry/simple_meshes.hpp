#pragma once
// Small hand-built closed meshes for tests, with exact properties known by inspection.
#include <cstdint>

#include "capsule/geometry/mesh.hpp"

namespace capsule::test {

/// Axis-aligned box [x0,x0+a] x [y0,y0+b] x [z0,z0+c], 8 vertices, 12 outward triangles,
/// all tagged `part`. Exact: area 2(ab+bc+ca), volume abc, centroid at the box centre.
inline geometry::Mesh box(double a = 1.0, double b = 1.0, double c = 1.0, Eigen::Vector3d lo = Eigen::Vector3d::Zero(),
                          geometry::Part part = geometry::Part::other) {
  geometry::Mesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices_B.push_back(lo + Eigen::Vector3d((i & 1) ? a : 0.0, (i & 2) ? b : 0.0, (i & 4) ? c : 0.0));
  // Each face as a quad (CCW seen from outside), split into two triangles.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])});
    m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[2]), std::uint32_t(q[3])});
  }
  m.parts.assign(m.triangles.size(), part);
  return m;
}

/// Tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1): volume 1/6, outward.
inline geometry::Mesh tetrahedron() {
  geometry::Mesh m;
  m.vertices_B = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  m.parts.assign(4, geometry::Part::other);
  return m;
}

/// A block with a notch: the U-shaped polygon (0,0) (3,0) (3,2) (2,2) (2,1) (1,1) (1,2) (0,2)
/// in (a, b), extruded 1.5 m along c and turned so that the notch opens toward +x_B (the flow
/// at alpha = 0): (a, b, c) -> (b, -a, c). Closed, outward, 28 triangles; the notch's floor
/// and walls are concave regions.
inline geometry::Mesh box_with_recess() {
  const double poly[8][2] = {{0, 0}, {3, 0}, {3, 2}, {2, 2}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  constexpr double kDepth = 1.5;
  geometry::Mesh m;
  for (double c : {0.0, kDepth})
    for (const auto& p : poly) m.vertices_B.emplace_back(p[1], -p[0], c);
  // Cap triangulation of the U (counter-clockwise in (a, b), seen from +c).
  const std::uint32_t cap[6][3] = {{0, 1, 4}, {1, 2, 3}, {1, 3, 4}, {0, 4, 5}, {0, 5, 6}, {0, 6, 7}};
  for (const auto& t : cap) {
    m.triangles.push_back({t[0] + 8, t[1] + 8, t[2] + 8});  // top (c = depth), normal +c
    m.triangles.push_back({t[0], t[2], t[1]});              // bottom, normal -c
  }
  for (std::uint32_t i = 0; i < 8; ++i) {
    const std::uint32_t j = (i + 1) % 8;
    m.triangles.push_back({i, j, j + 8});
    m.triangles.push_back({i, j + 8, i + 8});
  }
  m.parts.assign(m.triangles.size(), geometry::Part::other);
  return m;
}

}  // namespace capsule::test
