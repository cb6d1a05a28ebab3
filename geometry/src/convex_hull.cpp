#include "capsule/geometry/convex_hull.hpp"

// CGAL stays in this translation unit (it is slow to compile).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Convex_hull_traits_3.h>
#include <CGAL/Extreme_points_traits_adapter_3.h>
#include <CGAL/convex_hull_3.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>

#include "capsule/common/error.hpp"
#include "capsule/common/units.hpp"

namespace capsule::geometry {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

// Floor of the lift t0 of supporting_triangles(), a fraction of the bounding-box diagonal,
// and the whole tolerance for exact (double) coordinates: coplanar neighbours of a revolved
// mesh differ from their common plane by rounding of cos/sin and of the dot products
// (~1e-16 of the size), far below this; a real step of the body (millimetres on a
// metre-size capsule) is far above it.
constexpr double kDefaultSupportTolRel = 1e-9;

// Caps of the precision-following test, a fraction of the diagonal D: the lift t0 and the
// tilt's displacement of the panel's farthest point (beta r_f) each stay below a quarter of
// the ray offset (1e-5 D, ray_scene.hpp), so a culled panel's lifted ray origin stays above
// every vertex at any incidence beyond beta (convex_hull.hpp).
constexpr double kMaxLiftRel = 2.5e-6;

// Rounding of a coordinate that went through float32, relative: storing rounds to nearest
// (half an ulp, <= 2^-24 |y|), and assimp's text parsers (OBJ, ASCII STL) are not correctly
// rounded: capsule's own 9-digit OBJ read back measured up to 1 ulp off the float it wrote,
// 1.43e-7 relative in all. 2^-22 (2.4e-7) covers half an ulp plus one.
constexpr double kFloatRounding = 0x1.0p-22;

// How far (float ulps) assimp's parse of a printed decimal may land from it: measured up to
// 1.63 ulp ("%e", "%.5e"; 0.73 for "%.6f"), on 8e4 coordinates of a Gemini mesh.
constexpr double kDecimalParseUlps = 4.0;

// A float32 holds 7.2 significant digits: text of 8 or more is indistinguishable from
// float storage (and its rounding below the float's own), so only up to 7 is "decimal".
constexpr int kMaxDecimalDigits = 7;

// Tilt search: support queries after the first (each moves the normal away from the
// current maximiser until it sits at half the lift). The rounding tilts a panel's normal
// about one axis, which the first step undoes: one step sufficed for every panel of the
// presets read back from files (up to 1M triangles), using at most 3.5 % of its tilt.
constexpr int kMaxTiltSteps = 8;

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

/// y rounded to the nearest float32 (ties to even), on its bits: GCC 12 -O2/-O3 compiles
/// adjacent `a[i] = double(float(a[i]))` to nothing (SLP vectorizer), so the detection
/// does not lean on that conversion. Normal float range only: 0 stays 0, anything else
/// outside [2^-126, 2^128) gives NaN (equal to nothing, i.e. "not a float").
double rounded_to_float32(double y) {
  if (y == 0.0) return y;
  std::uint64_t u = std::bit_cast<std::uint64_t>(y);
  const int exponent = static_cast<int>((u >> 52) & 0x7ff) - 1023;
  if (exponent < -126 || exponent > 127) return std::numeric_limits<double>::quiet_NaN();
  constexpr int kDropped = 52 - 23;  // mantissa bits a float does not have
  constexpr std::uint64_t kLow = (std::uint64_t{1} << kDropped) - 1, kHalf = std::uint64_t{1} << (kDropped - 1);
  const std::uint64_t rest = u & kLow;
  u &= ~kLow;
  if (rest > kHalf || (rest == kHalf && ((u >> kDropped) & 1))) u += std::uint64_t{1} << kDropped;  // carries into the exponent
  return std::bit_cast<double>(u);
}

/// True if every coordinate is rounded_to_float32(x / unit) * unit exactly: float32 values
/// in that unit, multiplied by it in double (read_mesh's units; x / unit is then within two
/// double ulps of the float, which rounds back to it). A double that is not one fails at
/// its first coordinate almost surely, so doubles cost O(1) per unit.
bool all_float_times(const std::vector<Eigen::Vector3d>& vertices, double unit) {
  for (const Eigen::Vector3d& v : vertices)
    for (int k = 0; k < 3; ++k)
      if (rounded_to_float32(v[k] / unit) * unit != v[k]) return false;
  return true;
}

/// True if x (a float32 value, != 0) is within kDecimalParseUlps of a decimal of `digits`
/// significant digits: text printed with that many, parsed by assimp (not correctly rounded).
bool near_decimal(double x, int digits) {
  const double ax = std::abs(x);
  int e = static_cast<int>(std::floor(std::log10(ax)));
  if (std::pow(10.0, e) > ax) --e;  // log10's rounding at powers of ten
  if (std::pow(10.0, e + 1) <= ax) ++e;
  const double q = std::pow(10.0, e - digits + 1);
  const double nearest = std::nearbyint(ax / q) * q;
  const double ulp = std::ldexp(1.0, std::ilogb(ax) - 23);  // spacing of float32 values at x
  return std::abs(nearest - ax) <= kDecimalParseUlps * ulp;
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
  CoordinatePrecision precision;
  double largest_rounding_m = 0.0;  ///< precision.bound_m of the largest coordinate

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

  // True if some unit m within angle `tilt` of n has h(m) - m . c <= lift (see
  // supporting_triangles()). Starts at m = n; each step tilts m away from the current
  // maximiser w, in the plane of m and w - c, until w is at lift / 2.
  bool supports(const Eigen::Vector3d& n, const Eigen::Vector3d& c, double lift, double tilt, std::uint32_t& warm) const {
    double rise = climb(n, warm) - n.dot(c);
    if (rise <= lift) return true;
    if (!(tilt > 0.0)) return false;
    const double cos_tilt = std::cos(tilt), sin_tilt = std::sin(tilt);
    Eigen::Vector3d m = n;
    for (int step = 0; step < kMaxTiltSteps; ++step) {
      const Eigen::Vector3d d = points[warm] - c;
      const Eigen::Vector3d g = d - d.dot(m) * m;  // the maximiser's lever arm in m's plane
      const double gn = g.norm();
      // Any unit m' = cos(phi) n + sin(phi) u (u _|_ n, phi <= tilt) has h(m') - m' . c >=
      // m' . (w - c) >= cos(tilt) rise - sin(tilt) |g|: past the lift, no tilt can help.
      if (step == 0 && cos_tilt * rise - sin_tilt * gn > lift) return false;
      if (!(gn > 0.0)) return false;
      m -= ((rise - 0.5 * lift) / (gn * gn)) * g;
      m.normalize();
      if (!(m.dot(n) >= cos_tilt)) return false;
      rise = climb(m, warm) - m.dot(c);
      if (rise <= lift) return true;
    }
    return false;
  }
};

ConvexHull::ConvexHull(const Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  if (mesh.vertices_B.empty()) throw InputError("convex hull: the mesh has no vertices");
  const std::size_t n = mesh.vertices_B.size();
  if (n > std::numeric_limits<std::uint32_t>::max()) throw InputError("convex hull: more than 2^32 vertices");
  const Bounds b = finite_bounds(mesh, "convex hull");
  const Eigen::Vector3d &lo = b.min_B, &hi = b.max_B;
  std::vector<Point> input;
  input.reserve(n);
  for (const Eigen::Vector3d& p : mesh.vertices_B) input.emplace_back(p.x(), p.y(), p.z());
  impl_->diagonal_m = (hi - lo).norm();
  Impl& h = *impl_;
  h.precision = coordinate_precision(mesh);
  h.largest_rounding_m = h.precision.bound_m(std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()));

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
  const auto traits = CGAL::make_extreme_points_traits_adapter(CGAL::make_property_map(jittered), HullTraits());
  auto hull_of = [&](auto first, auto last, std::vector<std::uint32_t>& hull_ids, std::vector<std::array<std::uint32_t, 3>>& faces) {
    CGAL::Convex_hull_3::internal::Indexed_triangle_set<std::vector<std::uint32_t>, std::vector<std::array<std::uint32_t, 3>>> its(
        hull_ids, faces);
    CGAL::convex_hull_3(first, last, its, traits);
  };
  std::vector<std::uint32_t> hull_ids;
  std::vector<std::array<std::uint32_t, 3>> faces;
  hull_of(ids.begin(), ids.end(), hull_ids, faces);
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
const CoordinatePrecision& ConvexHull::precision() const { return impl_->precision; }

double ConvexHull::support(const Eigen::Vector3d& n_B, std::uint32_t* warm_start) const {
  std::uint32_t v = warm_start ? *warm_start : 0;
  const double h = impl_->climb(n_B, v);
  if (warm_start) *warm_start = v;
  return h;
}

std::vector<std::uint8_t> ConvexHull::supporting_triangles(const Mesh& mesh, double tolerance_m) const {
  const Impl& H = *impl_;
  const double D = H.diagonal_m;
  const bool plain = tolerance_m >= 0.0;
  const bool rounded = !plain && H.precision.kind != CoordinatePrecision::Kind::exact;
  constexpr double kSqrt3 = std::numbers::sqrt3;
  // t0: a vertex and the centroid each off by sqrt3 delta, twice that for the search's margin.
  const double lift = plain ? tolerance_m
                            : std::max(kDefaultSupportTolRel * D, std::min(4.0 * kSqrt3 * H.largest_rounding_m, kMaxLiftRel * D));
  std::vector<std::uint8_t> out(mesh.num_triangles(), 0);
  // Triangles of a revolved mesh come ring by ring, so the previous maximiser is a step or
  // two from the next one: each task climbs from its own previous one.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.num_triangles(), 1 << 13),
                    [&](const tbb::blocked_range<std::size_t>& range) {
  std::uint32_t warm = 0;
  for (std::size_t f = range.begin(); f != range.end(); ++f) {
    const Triangle& t = mesh.triangles[f];
    assert(t[0] < mesh.num_vertices() && t[1] < mesh.num_vertices() && t[2] < mesh.num_vertices());
    const Eigen::Vector3d& a = mesh.vertices_B[t[0]];
    const Eigen::Vector3d& b = mesh.vertices_B[t[1]];
    const Eigen::Vector3d& c = mesh.vertices_B[t[2]];
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();  // twice the area
    if (!(len > 0.0) || !std::isfinite(len)) continue;  // degenerate triangle: no plane
    n /= len;
    const Eigen::Vector3d centroid = (a + b + c) / 3.0;
    double tilt = 0.0;
    if (rounded) {
      const double corner_rounding = H.precision.bound_m(
          std::max({a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff(), c.cwiseAbs().maxCoeff()}));
      const double perimeter = (b - a).norm() + (c - b).norm() + (a - c).norm();
      const double reach = std::max({(a - centroid).norm(), (b - centroid).norm(), (c - centroid).norm()});
      tilt = std::min({2.0 * kSqrt3 * corner_rounding * perimeter / len, kMaxCullTiltRad, kMaxLiftRel * D / reach});
    }
    out[f] = H.supports(n, centroid, lift, tilt, warm) ? 1 : 0;
  }
  });
  return out;
}

double CoordinatePrecision::bound_m(double x) const { return relative * std::abs(x) + absolute_m; }

CoordinatePrecision coordinate_precision(const Mesh& mesh) {
  CoordinatePrecision p;
  if (mesh.vertices_B.empty()) return p;
  // Metres per file unit: 1 first (no scaling), then read_mesh's units.
  const std::array<double, 5> units = {1.0, metres_per(LengthUnit::mm), metres_per(LengthUnit::cm),
                                       metres_per(LengthUnit::in), metres_per(LengthUnit::ft)};
  const auto unit = std::find_if(units.begin(), units.end(), [&](double u) { return all_float_times(mesh.vertices_B, u); });
  if (unit == units.end()) return p;  // doubles: exact
  p.kind = CoordinatePrecision::Kind::float32;
  p.unit_m = *unit;
  p.relative = kFloatRounding;
  // The fewest significant digits that every value (in the file's unit) is a parse of: a
  // float32's own need 8 or 9; text printed with fewer (OBJ or ASCII STL from other tools,
  // "%.6f", "%e") needs no more than it has. Stops at the first value needing more than
  // kMaxDecimalDigits, i.e. within a few values on float data.
  int digits = 1;
  for (const Eigen::Vector3d& v : mesh.vertices_B) {
    for (int k = 0; k < 3; ++k) {
      const double x = rounded_to_float32(v[k] / p.unit_m);  // the file's value
      if (x == 0.0) continue;
      while (digits <= kMaxDecimalDigits && !near_decimal(x, digits)) ++digits;
    }
    if (digits > kMaxDecimalDigits) break;
  }
  if (digits <= kMaxDecimalDigits) {
    double largest = 0.0;  // in file units
    for (const Eigen::Vector3d& v : mesh.vertices_B) largest = std::max(largest, v.cwiseAbs().maxCoeff() / p.unit_m);
    if (largest > 0.0) {
      p.kind = CoordinatePrecision::Kind::decimal;
      p.digits = digits;
      int e = static_cast<int>(std::floor(std::log10(largest)));
      if (std::pow(10.0, e + 1) <= largest) ++e;
      p.absolute_m = 0.5 * std::pow(10.0, e - digits + 1) * p.unit_m;
    }
  }
  return p;
}

}  // namespace capsule::geometry
