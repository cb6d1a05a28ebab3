#include "capsule/geometry/convex_hull.hpp"

// CGAL stays in this translation unit (it is slow to compile).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Convex_hull_traits_3.h>
#include <CGAL/Extreme_points_traits_adapter_3.h>
#include <CGAL/convex_hull_3.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>

#include "capsule/geometry/error.hpp"

namespace capsule::geometry {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

// Default tolerance of supporting_triangles(), a fraction of the bounding-box diagonal:
// coplanar neighbours of a revolved mesh differ from their common plane by rounding of
// cos/sin and of the dot products (~1e-16 of the size), far below this; a real step of the
// body (millimetres on a metre-size capsule) is far above it.
constexpr double kDefaultSupportTolRel = 1e-9;

// Jitter of the vertices for CGAL, a fraction of the diagonal (each coordinate moves by up
// to this much): it gives formerly coplanar points orientation determinants (~ jitter x
// area) well clear of the floating-point filters' error bounds (~1e-15 x size x area), so
// CGAL decides them without exact arithmetic (hull builds measured 3-13x faster on revolved
// meshes), and it is 1e-4 of kDefaultSupportTolRel.
constexpr double kJitterRel = 1e-13;

using HullTraits = CGAL::Convex_hull_traits_3<Kernel, CGAL::Default, CGAL::Tag_true>;

/// A deterministic value in [-1, 1) from an integer (splitmix64).
double hash_unit(std::uint64_t i) {
  std::uint64_t z = i + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0;
}

/// 0, 1, 2 or 3 (a point, a segment, a polygon, a solid), by CGAL's exact predicates.
int affine_dimension(const std::vector<Point>& p) {
  const std::size_t n = p.size();
  std::size_t i1 = 1;
  while (i1 < n && p[i1] == p[0]) ++i1;
  if (i1 == n) return 0;
  std::size_t i2 = i1 + 1;
  while (i2 < n && CGAL::collinear(p[0], p[i1], p[i2])) ++i2;
  if (i2 >= n) return 1;
  std::size_t i3 = i2 + 1;
  while (i3 < n && CGAL::coplanar(p[0], p[i1], p[i2], p[i3])) ++i3;
  return i3 >= n ? 2 : 3;
}

}  // namespace

struct ConvexHull::Impl {
  // Extreme points of the vertex set (hull vertices), and their graph in compressed rows:
  // the neighbours of vertex i are adjacency[offsets[i] .. offsets[i + 1]).
  std::vector<Eigen::Vector3d> points;
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> adjacency;
  std::size_t facets = 0;
  bool degenerate = false;
  double diagonal_m = 0.0;

  // Steepest ascent of n . p over the vertex graph. Exact for a convex polytope (and for a
  // convex polygon's boundary cycle): the body lies in the cone spanned at a vertex by its
  // edges, so a vertex no neighbour improves on is a global maximiser. (The graph of a
  // solid is that of the jittered vertices: the answer is then good to about the jitter.)
  double climb(const Eigen::Vector3d& n, std::uint32_t& v) const {
    if (adjacency.empty()) {  // one or two points (or a set without edges): brute force
      double best = -std::numeric_limits<double>::infinity();
      for (std::uint32_t i = 0; i < points.size(); ++i) {
        const double h = n.dot(points[i]);
        if (h > best) {
          best = h;
          v = i;
        }
      }
      return best;
    }
    if (v >= points.size()) v = 0;
    double best = n.dot(points[v]);
    for (;;) {
      std::uint32_t next = v;
      for (std::uint32_t k = offsets[v]; k < offsets[v + 1]; ++k) {
        const std::uint32_t w = adjacency[k];
        const double h = n.dot(points[w]);
        if (h > best) {
          best = h;
          next = w;
        }
      }
      if (next == v) return best;
      v = next;
    }
  }
};

ConvexHull::ConvexHull(const Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  if (mesh.vertices_B.empty()) throw InputError("convex hull: the mesh has no vertices");
  const std::size_t n = mesh.vertices_B.size();
  if (n > std::numeric_limits<std::uint32_t>::max()) throw InputError("convex hull: more than 2^32 vertices");
  std::vector<Point> input;
  input.reserve(n);
  Eigen::Vector3d lo = mesh.vertices_B.front(), hi = lo;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = mesh.vertices_B[i];
    if (!p.allFinite()) throw InputError("convex hull: vertex " + std::to_string(i) + " has a non-finite coordinate");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    input.emplace_back(p.x(), p.y(), p.z());
  }
  impl_->diagonal_m = (hi - lo).norm();
  Impl& h = *impl_;

  const int dim = affine_dimension(input);
  h.degenerate = dim < 3;
  if (h.degenerate) {
    // CGAL on the exact points: the polygon's vertices in cyclic order (coplanar points),
    // the two end points (collinear) or the point.
    std::vector<Point> vertices;
    std::vector<std::array<std::uint32_t, 3>> faces;
    CGAL::Convex_hull_3::internal::Indexed_triangle_set<decltype(vertices), decltype(faces)> its(vertices, faces);
    CGAL::convex_hull_3(input.begin(), input.end(), its, HullTraits());
    for (const Point& p : vertices) h.points.emplace_back(p.x(), p.y(), p.z());
    const std::size_t m = h.points.size();
    h.offsets.assign(m + 1, 0);
    if (dim == 2) {  // the polygon's boundary cycle
      for (std::size_t i = 0; i < m; ++i) {
        h.offsets[i + 1] = static_cast<std::uint32_t>(2 * (i + 1));
        h.adjacency.push_back(static_cast<std::uint32_t>((i + m - 1) % m));
        h.adjacency.push_back(static_cast<std::uint32_t>((i + 1) % m));
      }
    }
    return;
  }

  // A solid. The vertices of revolved meshes are massively coplanar (every ring, every
  // quad), which sends CGAL's exact predicates down their slow exact-arithmetic path (a
  // 1M-triangle Gemini took 11 s). So the hull is computed on the vertices jittered by
  // kJitterRel of the diagonal, in general position (0.8 s); the jitter is far below the
  // culling tolerance, and the support function evaluates the original vertices.
  const double jitter = kJitterRel * h.diagonal_m;
  std::vector<Point> jittered;
  jittered.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = mesh.vertices_B[i];
    jittered.emplace_back(p.x() + jitter * hash_unit(3 * i), p.y() + jitter * hash_unit(3 * i + 1),
                          p.z() + jitter * hash_unit(3 * i + 2));
  }
  std::vector<std::uint32_t> ids(n);
  for (std::size_t i = 0; i < n; ++i) ids[i] = static_cast<std::uint32_t>(i);
  // Hull over indices (CGAL's extreme-point adapter), written as an indexed triangle set.
  std::vector<std::uint32_t> hull_ids;
  std::vector<std::array<std::uint32_t, 3>> faces;
  CGAL::Convex_hull_3::internal::Indexed_triangle_set<decltype(hull_ids), decltype(faces)> its(hull_ids, faces);
  CGAL::convex_hull_3(ids.begin(), ids.end(), its,
                      CGAL::make_extreme_points_traits_adapter(CGAL::make_property_map(jittered), HullTraits()));
  h.facets = faces.size();

  const std::size_t m = hull_ids.size();
  h.points.reserve(m);
  for (std::uint32_t id : hull_ids) h.points.push_back(mesh.vertices_B[id]);
  // Each edge of the closed triangulated hull appears in two faces, once in each direction:
  // the directed edges a -> b of the faces give every neighbour exactly once.
  h.offsets.assign(m + 1, 0);
  for (const auto& f : faces)
    for (int k = 0; k < 3; ++k) ++h.offsets[f[k] + 1];
  for (std::size_t i = 0; i < m; ++i) h.offsets[i + 1] += h.offsets[i];
  h.adjacency.resize(h.offsets[m]);
  std::vector<std::uint32_t> fill(h.offsets.begin(), h.offsets.end() - 1);
  for (const auto& f : faces)
    for (int k = 0; k < 3; ++k) h.adjacency[fill[f[k]]++] = f[(k + 1) % 3];
}

ConvexHull::~ConvexHull() = default;
ConvexHull::ConvexHull(ConvexHull&&) noexcept = default;
ConvexHull& ConvexHull::operator=(ConvexHull&&) noexcept = default;

std::size_t ConvexHull::num_vertices() const { return impl_->points.size(); }
std::size_t ConvexHull::num_facets() const { return impl_->facets; }
bool ConvexHull::degenerate() const { return impl_->degenerate; }

double ConvexHull::support(const Eigen::Vector3d& n_B, std::uint32_t* warm_start) const {
  std::uint32_t v = warm_start ? *warm_start : 0;
  const double h = impl_->climb(n_B, v);
  if (warm_start) *warm_start = v;
  return h;
}

std::vector<std::uint8_t> ConvexHull::supporting_triangles(const Mesh& mesh, double tolerance_m) const {
  const double tol = tolerance_m < 0.0 ? kDefaultSupportTolRel * impl_->diagonal_m : tolerance_m;
  std::vector<std::uint8_t> out(mesh.num_triangles(), 0);
  // Triangles of a revolved mesh come ring by ring, so the previous maximiser is a step or
  // two from the next one.
  std::uint32_t warm = 0;
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
    const Triangle& t = mesh.triangles[f];
    assert(t[0] < mesh.num_vertices() && t[1] < mesh.num_vertices() && t[2] < mesh.num_vertices());
    const Eigen::Vector3d& a = mesh.vertices_B[t[0]];
    const Eigen::Vector3d& b = mesh.vertices_B[t[1]];
    const Eigen::Vector3d& c = mesh.vertices_B[t[2]];
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    if (!(len > 0.0) || !std::isfinite(len)) continue;  // degenerate triangle: no plane
    n /= len;
    const double h = impl_->climb(n, warm);
    out[f] = h - n.dot((a + b + c) / 3.0) <= tol ? 1 : 0;
  }
  return out;
}

}  // namespace capsule::geometry
