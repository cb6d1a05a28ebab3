#pragma once
// The convex hull of a mesh's vertices (CGAL), used to decide once per mesh which panels
// can never be shadowed: a panel whose plane supports the body (no vertex of the body lies
// in front of it) sends its upstream ray into an empty half-space, so it needs no ray.
//
// Valid only for one rigid scene whose vertex set contains every occluder: when parts move
// relative to each other the hull must be rebuilt (or culling switched off).
//
// Coordinates read from a file are rounded (mesh_io.hpp: every format goes through
// float32), and a rounded flat face or cylinder generator is no longer flat: a panel's
// normal, computed from its three rounded corners, is tilted by ~eps |x| / edge, so a
// coplanar vertex a distance d away appears in front of the plane by ~eps |x| (1 + d / edge)
// (eps = 2^-24, |x| the coordinates' size): on a 3.5-m capsule of 8-mm panels, ~1e-4 m,
// far above a tolerance made for double coordinates. The default test of
// supporting_triangles() therefore follows the precision the coordinates actually carry
// (coordinate_precision() below): it allows each panel the tilt of the normal its corners'
// rounding allows (beta, at most kMaxCullTiltRad) and a lift of the plane by the rounding of
// a vertex and of the centroid (t0, at most a quarter of the ray offset). See
// supporting_triangles() for the test and why culling within it is safe.
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "capsule/geometry/mesh.hpp"

namespace capsule::geometry {

/// What the coordinates' values say about their rounding, without the file: either every
/// coordinate is a float32 value (times a length unit of units.hpp: read_mesh multiplies
/// by it in double, which keeps it recognisable), optionally with few significant decimal
/// digits (text written with fewer digits than a float holds, e.g. "%.6f" or "%e"), or they
/// are plain doubles (generated in memory) and are taken as exact. Coordinates transformed
/// in double after reading (a glTF node's rotation, a user's shift) look like doubles too:
/// they get the exact test, i.e. their rays (correct, as slow as before issue 14).
struct CoordinatePrecision {
  enum class Kind : std::uint8_t {
    exact,    ///< doubles: no rounding beyond double's own (the generated meshes)
    float32,  ///< every coordinate is unit_m x (a float32): stored to 2^-24, parsed to 1 ulp more
    decimal,  ///< float32 values of at most `digits` significant digits (a text file's)
  };
  Kind kind = Kind::exact;
  double unit_m = 1.0;      ///< metres per file unit the float32 values are in
  int digits = 0;           ///< decimal: significant digits every coordinate fits (<= 7)
  double relative = 0.0;    ///< rounding relative to |x|: 2^-22 unless exact (float32 and parse)
  double absolute_m = 0.0;  ///< decimal: half a unit of the last digit at the largest coordinate, m
  /// Bound on the rounding error of a coordinate of value x, metres.
  double bound_m(double x) const;
};

/// Detects the precision of `mesh`'s coordinates (O(#V), stops early on doubles).
CoordinatePrecision coordinate_precision(const Mesh& mesh);

/// Largest tilt a panel's normal may be given by the precision-following cull (radians):
/// the Newtonian Cp a wrongly culled panel could carry is at most Cp_max sin^2 of it.
inline constexpr double kMaxCullTiltRad = 1e-3;

class ConvexHull {
 public:
  /// Hull of the mesh's vertices. A degenerate hull (all points coplanar, collinear, or
  /// one point) is handled: support() still answers exactly. Detects the coordinates'
  /// precision (coordinate_precision()) for supporting_triangles().
  explicit ConvexHull(const Mesh& mesh);
  ~ConvexHull();
  ConvexHull(ConvexHull&&) noexcept;
  ConvexHull& operator=(ConvexHull&&) noexcept;

  /// Hull vertices: the extreme points (for a solid also any point within the jitter of
  /// support() below of being one).
  std::size_t num_vertices() const;
  std::size_t num_facets() const;    ///< 0 for a degenerate hull
  bool degenerate() const;
  /// The precision of the coordinates the hull was built from.
  const CoordinatePrecision& precision() const;

  /// Support function h(n) = max over the body's vertices of n . v, m (n unit). Hill-climbs
  /// the hull's vertex graph from `warm_start` (a hull vertex index; updated to the
  /// maximiser), so neighbouring queries cost O(1) steps. Exact for a degenerate hull; for a
  /// solid good to ~1e-13 of the bounding-box diagonal (the hull's graph is built on the
  /// vertices jittered by that much, which keeps CGAL's exact predicates off their slow
  /// path on the coplanar rings of revolved meshes; the values are the true vertices').
  double support(const Eigen::Vector3d& n_B, std::uint32_t* warm_start = nullptr) const;

  /// For every triangle of `mesh` (the mesh the hull was built from): 1 if it is culled (its
  /// plane supports the body, within the coordinates' precision), 0 otherwise.
  ///
  /// With tolerance_m >= 0: 1 if h(n) - n . c <= tolerance_m, n the unit normal from the
  /// corners and c the centroid (the plain test).
  ///
  /// Default (tolerance_m < 0), from precision(): with delta the rounding bound of a
  /// coordinate (CoordinatePrecision::bound_m of the largest one; of the corners' own for
  /// delta_f), D the bounding-box diagonal, P_f, A_f, r_f the panel's perimeter, area and
  /// largest centroid-corner distance:
  ///   t0     = max(1e-9 D, min(4 sqrt3 delta, 2.5e-6 D))    (the lift)
  ///   beta_f = min(2 sqrt3 delta_f P_f / (2 A_f), kMaxCullTiltRad, 2.5e-6 D / r_f)
  /// a panel is culled if some unit m within angle beta_f of n has h(m) - m . c <= t0,
  /// i.e. if its plane, tilted by no more than its normal's rounding allows, supports the
  /// body. Why those numbers: rounding moves each corner by at most sqrt3 delta_f, which
  /// tilts the normal by at most sqrt3 delta_f P_f / (2 A_f) (each corner rotates the plane
  /// about the opposite edge by its normal displacement over its altitude 2A/edge); beta_f
  /// is twice that. The true plane of a convex body's panel has every true vertex on or
  /// behind it; rounded, a vertex and the centroid move by sqrt3 delta each, so the true
  /// normal meets h(m) - m . c <= 2 sqrt3 delta, half of t0. m is found by tilting away
  /// from the current maximiser (at most 8 support queries); failing to find one leaves
  /// the panel to its ray, which is always correct. Exact (double) coordinates have delta =
  /// 0: beta = 0, t0 = 1e-9 D, the plain test as before.
  ///
  /// Why culling within that is safe. A culled panel has the whole body (the hull of its
  /// vertices) in {x : m . (x - c) <= t0}. Its shadow ray (ray_scene.hpp) starts at a point
  /// p of the panel lifted by eps = 1e-5 D along n, with tnear = eps, toward the flow v,
  /// n . v = sin(sigma); at distance s its point x is at height m . (x - c) >=
  /// eps cos(beta) - beta r_f + s (sin(sigma) - beta) >= 7.5e-6 D > t0 whenever
  /// sin(sigma) >= beta: no vertex, hence no occluder, can be there, so culling changes no
  /// ray at those incidences (float rounding of the ray, ~1e-7 of the size, is far inside
  /// the 5e-6 D margin). An
  /// occluder can hide a culled panel only from a flow within beta of grazing, where its
  /// Newtonian Cp = Cp_max sin^2(sigma) <= Cp_max beta^2 <= 1e-6 Cp_max (beta <=
  /// kMaxCullTiltRad): it is no larger than the uncertainty the panel's own rounded normal
  /// puts on sin(sigma) (+-beta). The bound holds whatever the precision detected (a mesh
  /// whose coordinates merely look coarse, e.g. on a 0.5 grid, gets the caps, not its
  /// apparent rounding), and the caps only ever cost rays.
  std::vector<std::uint8_t> supporting_triangles(const Mesh& mesh, double tolerance_m = -1.0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace capsule::geometry
