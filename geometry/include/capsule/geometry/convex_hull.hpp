#pragma once
// The convex hull of a mesh's vertices (CGAL), used to decide once per mesh which panels
// can never be shadowed: a panel whose plane supports the body (no vertex of the body lies
// in front of it) sends its upstream ray into an empty half-space, so it needs no ray.
//
// Valid only for one rigid scene whose vertex set contains every occluder: when parts move
// relative to each other the hull must be rebuilt (or culling switched off).
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "capsule/geometry/mesh.hpp"

namespace capsule::geometry {

class ConvexHull {
 public:
  /// Hull of the mesh's vertices. A degenerate hull (all points coplanar, collinear, or
  /// one point) is handled: support() still answers exactly.
  explicit ConvexHull(const Mesh& mesh);
  ~ConvexHull();
  ConvexHull(ConvexHull&&) noexcept;
  ConvexHull& operator=(ConvexHull&&) noexcept;

  /// Hull vertices: the extreme points (for a solid also any point within the jitter of
  /// support() below of being one).
  std::size_t num_vertices() const;
  std::size_t num_facets() const;    ///< 0 for a degenerate hull
  bool degenerate() const;

  /// Support function h(n) = max over the body's vertices of n . v, m (n unit). Hill-climbs
  /// the hull's vertex graph from `warm_start` (a hull vertex index; updated to the
  /// maximiser), so neighbouring queries cost O(1) steps. Exact for a degenerate hull; for a
  /// solid good to ~1e-13 of the bounding-box diagonal (the hull's graph is built on the
  /// vertices jittered by that much, which keeps CGAL's exact predicates off their slow
  /// path on the coplanar rings of revolved meshes; the values are the true vertices').
  double support(const Eigen::Vector3d& n_B, std::uint32_t* warm_start = nullptr) const;

  /// For every triangle of `mesh` (the mesh the hull was built from): 1 if its plane
  /// supports the body, h(n) - n . c <= tolerance_m with n its unit normal and c its
  /// centroid; 0 otherwise. tolerance_m absorbs rounding of coplanar neighbours (which would
  /// otherwise come out a hair "in front"); default 1e-9 of the bounding-box diagonal.
  std::vector<std::uint8_t> supporting_triangles(const Mesh& mesh, double tolerance_m = -1.0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace capsule::geometry
