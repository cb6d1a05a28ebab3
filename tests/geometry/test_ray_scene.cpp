// The ray scene (Embree) against a brute-force ray-triangle test in double, and the convex
// hull's support function and panel culling against brute force and against casting every
// ray.
#include "capsule/common/angles.hpp"
#include "capsule/geometry/ray_scene.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "capsule/geometry/convex_hull.hpp"
#include "capsule/common/error.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/geometry/transform.hpp"
#include "simple_meshes.hpp"

using capsule::kPi;
using capsule::kDeg;
using namespace capsule::geometry;

namespace {


// Float rounding decides a ray that passes this close to a triangle edge (or starts this
// close to a triangle): Embree stores vertices in float (relative rounding 6e-8 of the
// coordinates, here of the model's size) and intersects in float, a few ulps more. 1e-6 of
// the bounding-box diagonal is ~16 float ulps of the size: rays beyond it are decided
// exactly the same way by any correct test.
constexpr double kGrazingBandRel = 1e-6;
// Rays within that band are left out of the comparison; on these meshes they are rare
// (a band of 1e-6 of the size around every edge), so more than 1 % would mean the band or
// the brute force is wrong.
constexpr double kMaxAmbiguousFraction = 0.01;
// Embree's hit distance is computed in float: the hit point is good to ~1e-7 of the size
// along the normal, so t to that over |cos incidence|. 1e-6 of the size leaves a margin of
// ten.
constexpr double kHitPointTolRel = 1e-6;
// The support function is a max of dot products of unit-size vectors (rounding ~1e-16 of
// the size); the hull's graph is that of the vertices jittered by 1e-13 of the diagonal
// (convex_hull.cpp), which can cost at most about that much. 1e-12 of the size bounds both.
constexpr double kSupportRelTol = 1e-12;

struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d dir;  ///< unit
  double tnear = 0.0;
};

/// t of the ray's hit with triangle (a, b, c) past tnear (Moller-Trumbore, double).
std::optional<double> moller_trumbore(const Ray& r, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = r.dir.cross(e2);
  const double det = e1.dot(p);
  if (det == 0.0) return std::nullopt;  // parallel: a grazing ray, classified ambiguous
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = r.origin - a;
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return std::nullopt;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = r.dir.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return std::nullopt;
  const double t = e2.dot(q) * inv;
  if (t < r.tnear) return std::nullopt;
  return t;
}

struct BruteHit {
  std::uint32_t triangle = 0;
  double t = 0.0;
};

std::optional<BruteHit> brute_closest(const Mesh& m, const Ray& r) {
  std::optional<BruteHit> best;
  for (std::size_t f = 0; f < m.num_triangles(); ++f)
    if (auto t = moller_trumbore(r, m.corner(f, 0), m.corner(f, 1), m.corner(f, 2)))
      if (!best || *t < best->t) best = BruteHit{static_cast<std::uint32_t>(f), *t};
  return best;
}

/// Distance between segments p1-q1 and p2-q2 (Ericson, Real-Time Collision Detection 5.1.9).
double segment_distance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                        const Eigen::Vector3d& q2) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a == 0.0 && e == 0.0) return r.norm();
  if (a == 0.0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e == 0.0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).norm();
}

/// Whether float rounding may decide this ray: it passes within band_m of a triangle edge
/// (this covers rays grazing a triangle's plane inside it too: they cross its edges), or it
/// starts within band_m of a triangle's interior. The ray is taken as the segment from
/// tnear to tnear + length_m.
bool ambiguous(const Mesh& m, const Ray& r, double band_m, double length_m) {
  const Eigen::Vector3d s = r.origin + r.tnear * r.dir, e = s + length_m * r.dir;
  for (std::size_t f = 0; f < m.num_triangles(); ++f) {
    const Eigen::Vector3d &a = m.corner(f, 0), &b = m.corner(f, 1), &c = m.corner(f, 2);
    // Cheap rejection: the ray's line far from the triangle's bounding sphere.
    const Eigen::Vector3d centre = (a + b + c) / 3.0;
    const double radius = std::max({(a - centre).norm(), (b - centre).norm(), (c - centre).norm()});
    const double along = std::clamp((centre - s).dot(r.dir), 0.0, length_m);
    if ((s + along * r.dir - centre).norm() > radius + band_m) continue;
    if (segment_distance(s, e, a, b) < band_m || segment_distance(s, e, b, c) < band_m ||
        segment_distance(s, e, c, a) < band_m)
      return true;
    const Eigen::Vector3d n = (b - a).cross(c - a), w = s - a;
    const double n2 = n.squaredNorm();
    if (n2 == 0.0) continue;
    if (std::abs(n.dot(w)) / std::sqrt(n2) < band_m) {
      const double gamma = n.dot((b - a).cross(w)) / n2, beta = n.dot(w.cross(c - a)) / n2;
      if (beta >= 0.0 && gamma >= 0.0 && beta + gamma <= 1.0) return true;
    }
  }
  return false;
}

Eigen::Vector3d unit_normal(const Mesh& m, std::size_t f) { return m.doubled_area_normal(f).normalized(); }

Eigen::Vector3d centroid(const Mesh& m, std::size_t f) {
  return (m.corner(f, 0) + m.corner(f, 1) + m.corner(f, 2)) / 3.0;
}

Eigen::Vector3d barycentric_point(const Mesh& m, std::size_t f, double b0, double b1) {
  return b0 * m.corner(f, 0) + b1 * m.corner(f, 1) + (1.0 - b0 - b1) * m.corner(f, 2);
}

Eigen::Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  for (;;) {
    const Eigen::Vector3d v(g(rng), g(rng), g(rng));
    if (v.norm() > 1e-6) return v.normalized();
  }
}

/// The triangles of `m` for which keep(f) holds, with only the vertices they use.
template <class Keep>
Mesh submesh(const Mesh& m, Keep keep) {
  Mesh out;
  std::vector<std::uint32_t> remap(m.num_vertices(), std::numeric_limits<std::uint32_t>::max());
  for (std::size_t f = 0; f < m.num_triangles(); ++f) {
    if (!keep(f)) continue;
    Triangle t = m.triangles[f];
    for (auto& i : t) {
      if (remap[i] == std::numeric_limits<std::uint32_t>::max()) {
        remap[i] = static_cast<std::uint32_t>(out.vertices_B.size());
        out.vertices_B.push_back(m.vertices_B[i]);
      }
      i = remap[i];
    }
    out.triangles.push_back(t);
    out.parts.push_back(m.parts[f]);
  }
  return out;
}


/// A thin plate facing +x_B (x in [0, 0.1], |y|, |z| <= 2) and a small box behind it
/// (x in [-1, -0.5], |y|, |z| <= 0.5). The plate's triangles come first (0..11).
Mesh box_behind_plate() {
  Mesh m = capsule::test::box(0.1, 4.0, 4.0, Eigen::Vector3d(0.0, -2.0, -2.0));
  append(m, capsule::test::box(0.5, 1.0, 1.0, Eigen::Vector3d(-1.0, -0.5, -0.5)));
  return m;
}

std::vector<std::pair<double, double>> attitudes_rad() {
  std::vector<std::pair<double, double>> out;
  for (double a : {0.0, 10.0, 20.0, 45.0, 90.0, 135.0, 170.0})
    for (double b : {0.0, 15.0}) out.emplace_back(a * kDeg, b * kDeg);
  return out;
}

struct NamedMesh {
  std::string name;
  Mesh mesh;
};

std::vector<NamedMesh> small_meshes() {
  return {{"sphere", generate_shape("sphere", {}, Resolution{24, 0.0})},
          {"gemini-stepped", generate_shape("gemini-stepped", {}, Resolution{24, 0.0})},
          {"box-with-recess", capsule::test::box_with_recess()},
          {"box-behind-plate", box_behind_plate()}};
}

}  // namespace

TEST_CASE("ray_scene: occlusion and closest hits agree with brute force", "[ray_scene]") {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  for (const auto& [name, mesh] : small_meshes()) {
    CAPTURE(name, mesh.num_triangles());
    const RayScene scene(mesh);
    const double band = kGrazingBandRel * scene.scale_m(), length = 3.0 * scene.scale_m();
    const double offset = scene.ray_offset_m();

    // Shadow rays: from points of every facing panel (its centroid; on the coarse meshes
    // also random points inside) along several flow directions.
    std::vector<Eigen::Vector3d> dirs;
    for (double a : {0.0, 20.0, 90.0, 160.0})
      for (double b : {0.0, 15.0}) dirs.push_back(velocity_direction_B(a * kDeg, b * kDeg));
    for (int k = 0; k < 6; ++k) dirs.push_back(random_unit(rng));
    const int extra_samples = mesh.num_triangles() < 100 ? 12 : 0;

    std::size_t rays = 0, ambiguous_rays = 0, hits = 0;
    for (const Eigen::Vector3d& d : dirs) {
      std::vector<Ray> batch;
      for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
        const Eigen::Vector3d n = unit_normal(mesh, f);
        if (n.dot(d) <= 0.0) continue;
        batch.push_back({centroid(mesh, f) + offset * n, d, offset});
        for (int k = 0; k < extra_samples; ++k) {
          double b0 = unif(rng), b1 = unif(rng);
          if (b0 + b1 > 1.0) {  // fold into the triangle
            b0 = 1.0 - b0;
            b1 = 1.0 - b1;
          }
          batch.push_back({barycentric_point(mesh, f, b0, b1) + offset * n, d, offset});
        }
      }
      std::vector<Eigen::Vector3f> origins;
      for (const Ray& r : batch) origins.push_back(r.origin.cast<float>());
      std::vector<std::uint8_t> batched(batch.size(), 2);
      scene.occluded(origins, d.cast<float>(), static_cast<float>(offset), batched);

      for (std::size_t i = 0; i < batch.size(); ++i) {
        const Ray& r = batch[i];
        ++rays;
        if (ambiguous(mesh, r, band, length)) {
          ++ambiguous_rays;
          continue;
        }
        const auto expected = brute_closest(mesh, r);
        CAPTURE(r.origin.transpose(), r.dir.transpose(), i);
        hits += expected.has_value();
        REQUIRE(scene.occluded(r.origin, r.dir, r.tnear) == expected.has_value());
        REQUIRE(static_cast<bool>(batched[i]) == expected.has_value());
        const auto hit = scene.intersect(r.origin, r.dir, r.tnear);
        REQUIRE(hit.has_value() == expected.has_value());
        if (hit) {
          REQUIRE(hit->triangle == expected->triangle);
          const double cos_inc = std::abs(unit_normal(mesh, hit->triangle).dot(r.dir));
          CHECK(std::abs(hit->t_m - expected->t) <= kHitPointTolRel * scene.scale_m() / cos_inc);
        }
      }
    }
    CAPTURE(rays, ambiguous_rays, hits);
    CHECK(static_cast<double>(ambiguous_rays) <= kMaxAmbiguousFraction * static_cast<double>(rays));
    // The classifier itself: a ray through a vertex, or starting on a triangle, is ambiguous.
    const Eigen::Vector3d v0 = mesh.vertices_B[mesh.triangles[0][0]], c0 = centroid(mesh, 0);
    CHECK(ambiguous(mesh, Ray{v0 + Eigen::Vector3d(1, 2, 3).normalized(), -Eigen::Vector3d(1, 2, 3).normalized(), 0.0},
                    band, length));
    CHECK(ambiguous(mesh, Ray{c0, unit_normal(mesh, 0), 0.0}, band, length));
    if (name != "sphere") CHECK(hits > 0);  // the concave meshes shadow part of themselves
  }
}

TEST_CASE("ray_scene: primary rays from outside agree with brute force, single and batched", "[ray_scene]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  for (const auto& [name, mesh] : small_meshes()) {
    CAPTURE(name);
    const RayScene scene(mesh);
    const Bounds bb = bounds(mesh);
    const Eigen::Vector3d mid = 0.5 * (bb.min_B + bb.max_B);
    const double band = kGrazingBandRel * scene.scale_m(), length = 3.0 * scene.scale_m();
    // Rays from a sphere around the body toward random points of its box; and a parallel
    // (orthographic) bundle for the shared-direction batch.
    std::vector<Ray> rays;
    for (int k = 0; k < 400; ++k) {
      const Eigen::Vector3d o = mid + scene.scale_m() * random_unit(rng);
      const Eigen::Vector3d target = bb.min_B + (bb.max_B - bb.min_B).cwiseProduct(
                                                    Eigen::Vector3d(unif(rng), unif(rng), unif(rng)));
      rays.push_back({o, (target - o).normalized(), 0.0});
    }
    const Eigen::Vector3d view = random_unit(rng);
    std::vector<Ray> bundle;
    for (int k = 0; k < 400; ++k) {
      const Eigen::Vector3d target = bb.min_B + (bb.max_B - bb.min_B).cwiseProduct(
                                                    Eigen::Vector3d(unif(rng), unif(rng), unif(rng)));
      bundle.push_back({target - scene.scale_m() * view, view, 0.0});
    }
    for (const auto* set : {&rays, &bundle}) {
      const bool shared = set == &bundle;
      std::vector<Eigen::Vector3f> origins, dirs;
      for (const Ray& r : *set) {
        origins.push_back(r.origin.cast<float>());
        if (!shared) dirs.push_back(r.dir.cast<float>());
      }
      if (shared) dirs.push_back(view.cast<float>());
      std::vector<std::optional<RayHit>> batched(set->size());
      scene.intersect(origins, dirs, 0.0f, batched);
      std::size_t ambiguous_rays = 0, hits = 0;
      for (std::size_t i = 0; i < set->size(); ++i) {
        const Ray& r = (*set)[i];
        if (ambiguous(mesh, r, band, length)) {
          ++ambiguous_rays;
          continue;
        }
        CAPTURE(shared, i, r.origin.transpose(), r.dir.transpose());
        const auto expected = brute_closest(mesh, r);
        const auto single = scene.intersect(r.origin, r.dir, 0.0);
        REQUIRE(single.has_value() == expected.has_value());
        REQUIRE(batched[i].has_value() == expected.has_value());
        if (!expected) continue;
        ++hits;
        const double t_tol = kHitPointTolRel * scene.scale_m() /
                             std::abs(unit_normal(mesh, expected->triangle).dot(r.dir));
        REQUIRE(single->triangle == expected->triangle);
        REQUIRE(batched[i]->triangle == expected->triangle);
        CHECK(std::abs(single->t_m - expected->t) <= t_tol);
        CHECK(std::abs(batched[i]->t_m - expected->t) <= t_tol);
        // The barycentrics locate the hit point on the triangle.
        const Eigen::Vector3d p = (1.0 - single->u - single->v) * mesh.corner(single->triangle, 0) +
                                  single->u * mesh.corner(single->triangle, 1) +
                                  single->v * mesh.corner(single->triangle, 2);
        CHECK((p - (r.origin + expected->t * r.dir)).norm() <= t_tol);
      }
      CAPTURE(ambiguous_rays, hits);
      CHECK(static_cast<double>(ambiguous_rays) <= kMaxAmbiguousFraction * static_cast<double>(set->size()));
      CHECK(hits > 0);
    }
  }
}

TEST_CASE("ray_scene: a body hidden behind a plate is fully occluded", "[ray_scene]") {
  const Mesh mesh = box_behind_plate();
  const RayScene scene(mesh);
  const double offset = scene.ray_offset_m();
  constexpr std::size_t kPlateTriangles = 12;
  // Within 40 deg of +x_B the plate's shadow (half-width 2 m, 1.1 m ahead of the box's far
  // corner) covers the whole box (half-width 0.5 m): tan 40 deg * 1.1 + 0.5 < 2.
  for (double alpha_deg : {0.0, 20.0, 40.0}) {
    for (double beta_deg : {0.0, 15.0}) {
      const Eigen::Vector3d v = velocity_direction_B(alpha_deg * kDeg, beta_deg * kDeg);
      std::vector<Eigen::Vector3f> origins;
      for (std::size_t f = kPlateTriangles; f < mesh.num_triangles(); ++f) {
        const Eigen::Vector3d n = unit_normal(mesh, f);
        if (n.dot(v) <= 0.0) continue;
        for (const auto& [b0, b1] : {std::pair{1.0 / 3, 1.0 / 3}, std::pair{0.8, 0.1}, std::pair{0.1, 0.8},
                                     std::pair{0.1, 0.1}}) {
          const Eigen::Vector3d o = barycentric_point(mesh, f, b0, b1) + offset * n;
          CAPTURE(alpha_deg, beta_deg, f, b0, b1);
          CHECK(scene.occluded(o, v, offset));
          const auto hit = scene.intersect(o, v, offset);
          REQUIRE(hit.has_value());
          CHECK(hit->triangle < kPlateTriangles);
          origins.push_back(o.cast<float>());
        }
      }
      REQUIRE(!origins.empty());
      std::vector<std::uint8_t> out(origins.size(), 0);
      scene.occluded(origins, v.cast<float>(), static_cast<float>(offset), out);
      CAPTURE(alpha_deg, beta_deg);
      CHECK(std::all_of(out.begin(), out.end(), [](std::uint8_t o) { return o == 1; }));
    }
  }
}

TEST_CASE("ray_scene: a convex body never shadows itself", "[ray_scene]") {
  // Every panel of a sphere, rays along facing directions down to grazing (n . d = 1e-3),
  // starting ray_offset_m() off the surface: no ray may come back to the body.
  const Mesh mesh = generate_shape("sphere", {}, Resolution{48, 0.0});
  const RayScene scene(mesh);
  const double offset = scene.ray_offset_m();
  std::mt19937 rng(3);
  std::size_t rays = 0;
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
    const Eigen::Vector3d n = unit_normal(mesh, f), c = centroid(mesh, f) + offset * n;
    for (int k = 0; k < 8; ++k) {
      Eigen::Vector3d d = random_unit(rng);
      if (k < 3) {  // grazing: tangent plus a little of the normal
        const Eigen::Vector3d tangent = (d - d.dot(n) * n).normalized();
        d = (tangent + std::array{1e-3, 1e-2, 1e-1}[static_cast<std::size_t>(k)] * n).normalized();
      } else if (d.dot(n) < 0.0) {
        d = -d;
      }
      if (!(d.dot(n) > 0.0)) continue;
      CAPTURE(f, k, d.transpose(), d.dot(n));
      ++rays;
      CHECK_FALSE(scene.occluded(c, d, offset));
    }
  }
  // Batched, for a few shared directions.
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d d = random_unit(rng);
    std::vector<Eigen::Vector3f> origins;
    for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
      const Eigen::Vector3d n = unit_normal(mesh, f);
      if (n.dot(d) > 0.0) origins.push_back((centroid(mesh, f) + offset * n).cast<float>());
    }
    std::vector<std::uint8_t> out(origins.size(), 2);
    scene.occluded(origins, d.cast<float>(), static_cast<float>(offset), out);
    CAPTURE(k, d.transpose());
    CHECK(std::count(out.begin(), out.end(), std::uint8_t{0}) == static_cast<std::ptrdiff_t>(out.size()));
  }
  CHECK(rays > 7 * mesh.num_triangles());
}

TEST_CASE("ray_scene: rays aimed at vertices and edge midpoints do not slip through a closed mesh", "[ray_scene]") {
  // Watertightness (robust mode, the default): a ray from outside through a vertex or an
  // edge midpoint (at the float positions Embree stores) toward the centre of a closed body
  // that is star-shaped about it must hit. Without RTC_SCENE_FLAG_ROBUST about 2 % of these
  // rays slip through (899 of 49562 on this sphere, measured with Embree 3.13.5).
  for (const auto& [name, mesh, centre] :
       {std::tuple{"sphere", generate_shape("sphere", {}, Resolution{120, 0.0}), Eigen::Vector3d(-1.0, 0.0, 0.0)},
        std::tuple{"gemini-stepped", generate_shape("gemini-stepped", {}, Resolution{96, 0.0}),
                   Eigen::Vector3d(-1.5, 0.0, 0.0)}}) {
    CAPTURE(name);
    const RayScene scene(mesh);
    std::size_t rays = 0, leaks = 0;
    auto shoot = [&](const Eigen::Vector3d& p) {
      // volatile: g++ -O2 drops a plain double -> float -> double round trip.
      volatile float fx = static_cast<float>(p.x()), fy = static_cast<float>(p.y()), fz = static_cast<float>(p.z());
      const Eigen::Vector3d target(fx, fy, fz);
      const Eigen::Vector3d o = centre + 3.0 * (target - centre).normalized();
      ++rays;
      if (!scene.occluded(o, (target - o).normalized(), 0.0)) ++leaks;
    };
    for (const Eigen::Vector3d& v : mesh.vertices_B) shoot(v);
    for (const Triangle& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) shoot(0.5 * (mesh.vertices_B[t[k]] + mesh.vertices_B[t[(k + 1) % 3]]));
    CAPTURE(rays, leaks);
    CHECK(leaks == 0);
  }
}

TEST_CASE("ray_scene: rejects invalid meshes and survives a move", "[ray_scene]") {
  CHECK_THROWS_AS(RayScene(Mesh{}), capsule::InputError);
  Mesh bad = capsule::test::tetrahedron();
  bad.triangles[1][2] = 17;
  CHECK_THROWS_AS(RayScene(bad), capsule::InputError);
  Mesh nan = capsule::test::tetrahedron();
  nan.vertices_B[2].y() = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(RayScene(nan), capsule::InputError);

  RayScene a(capsule::test::box());
  RayScene b(std::move(a));
  CHECK(b.scale_m() == Approx(std::sqrt(3.0)));
  CHECK(b.ray_offset_m() == Approx(1e-5 * std::sqrt(3.0)));
  CHECK(b.occluded(Eigen::Vector3d(0.3, 0.6, -1.0), Eigen::Vector3d(0, 0, 1), 0.0));
  CHECK_FALSE(b.occluded(Eigen::Vector3d(0.3, 0.6, -1.0), Eigen::Vector3d(0, 0, -1), 0.0));
  RayScene c(capsule::test::tetrahedron());
  c = std::move(b);
  const auto hit = c.intersect(Eigen::Vector3d(0.3, 0.6, -1.0), Eigen::Vector3d(0, 0, 1), 0.0);
  REQUIRE(hit.has_value());
  CHECK(hit->t_m == Approx(1.0));
  CHECK(hit->triangle < 2);  // the bottom face (z = 0) is the box's first quad
}

TEST_CASE("convex_hull: support function equals the brute-force maximum", "[convex_hull]") {
  const Mesh disc = generate_shape("disc", {}, Resolution{40, 0.0});
  const Mesh plate = submesh(disc, [&](std::size_t f) { return disc.parts[f] == Part::heat_shield; });
  Mesh collinear;
  // Exactly collinear in double (0.3 k would round off the line and give a sliver polygon).
  for (int k = 0; k < 6; ++k) collinear.vertices_B.emplace_back(k, -2.0 * k, 3.0 * k + 1.0);
  collinear.triangles = {{0, 1, 2}, {2, 3, 5}, {4, 1, 3}};
  collinear.parts.assign(3, Part::other);
  Mesh point;
  point.vertices_B.assign(3, Eigen::Vector3d(1.0, 2.0, 3.0));
  point.triangles = {{0, 1, 2}};
  point.parts = {Part::other};

  struct Case {
    std::string name;
    Mesh mesh;
    bool degenerate;
  };
  const std::vector<Case> cases = {
      {"sphere", generate_shape("sphere", {}, Resolution{48, 0.0}), false},
      {"gemini", generate_shape("gemini", {}, Resolution{48, 0.0}), false},
      {"gemini-stepped", generate_shape("gemini-stepped", {}, Resolution{48, 0.0}), false},
      {"box-with-recess", capsule::test::box_with_recess(), false},
      {"flat plate", plate, true},
      {"collinear", collinear, true},
      {"point", point, true},
  };
  std::mt19937 rng(11);
  for (const auto& [name, mesh, degenerate] : cases) {
    CAPTURE(name);
    const ConvexHull hull(mesh);
    CHECK(hull.degenerate() == degenerate);
    CHECK((hull.num_facets() > 0) == !degenerate);
    CHECK(hull.num_vertices() <= mesh.num_vertices());
    if (name == "collinear") CHECK(hull.num_vertices() == 2);
    if (name == "point") CHECK(hull.num_vertices() == 1);
    if (name == "flat plate") CHECK(hull.num_vertices() == 40);  // the rim ring, all extreme

    double size = 0.0;
    for (const auto& v : mesh.vertices_B) size = std::max(size, v.norm());
    std::vector<Eigen::Vector3d> dirs;
    for (int k = 0; k < 3; ++k)
      for (double s : {1.0, -1.0}) dirs.push_back(s * Eigen::Vector3d::Unit(k));  // ties on flat faces
    for (int k = 0; k < 300; ++k) dirs.push_back(random_unit(rng));
    std::uint32_t warm = 0;
    for (const Eigen::Vector3d& n : dirs) {
      double brute = -std::numeric_limits<double>::infinity();
      for (const auto& v : mesh.vertices_B) brute = std::max(brute, n.dot(v));
      CAPTURE(n.transpose());
      CHECK(std::abs(hull.support(n) - brute) <= kSupportRelTol * size);
      CHECK(std::abs(hull.support(n, &warm) - brute) <= kSupportRelTol * size);
      CHECK(warm < hull.num_vertices());
    }
  }
}

TEST_CASE("convex_hull: supporting triangles of convex and degenerate bodies", "[convex_hull]") {
  for (const Mesh& m : {capsule::test::box(1.0, 2.0, 3.0), capsule::test::tetrahedron()}) {
    const auto s = ConvexHull(m).supporting_triangles(m);
    CHECK(std::all_of(s.begin(), s.end(), [](std::uint8_t x) { return x == 1; }));
  }
  // An open flat plate (degenerate hull): its front face supports it.
  const Mesh disc = generate_shape("disc", {}, Resolution{40, 0.0});
  const Mesh plate = submesh(disc, [&](std::size_t f) { return disc.parts[f] == Part::heat_shield; });
  const auto s = ConvexHull(plate).supporting_triangles(plate);
  CHECK(std::all_of(s.begin(), s.end(), [](std::uint8_t x) { return x == 1; }));
  // Zero-area triangles have no plane: never culled.
  Mesh collinear;
  for (int k = 0; k < 4; ++k) collinear.vertices_B.emplace_back(k, 2.0 * k, 0.0);
  collinear.triangles = {{0, 1, 2}, {1, 2, 3}};
  collinear.parts.assign(2, Part::other);
  const auto z = ConvexHull(collinear).supporting_triangles(collinear);
  CHECK(z == std::vector<std::uint8_t>{0, 0});
  // The recess: its floor and inner walls have body in front of them.
  const Mesh recess = capsule::test::box_with_recess();
  const auto r = ConvexHull(recess).supporting_triangles(recess);
  const auto supported = std::count(r.begin(), r.end(), std::uint8_t{1});
  CHECK(supported > 0);
  CHECK(supported < static_cast<std::ptrdiff_t>(r.size()));
  // A negative tolerance asks for the default; a huge one culls everything.
  const auto all = ConvexHull(recess).supporting_triangles(recess, 10.0);
  CHECK(std::all_of(all.begin(), all.end(), [](std::uint8_t x) { return x == 1; }));
  CHECK_THROWS_AS(ConvexHull(Mesh{}), capsule::InputError);
}

TEST_CASE("convex_hull: culled panels are never shadowed (against casting every ray)", "[convex_hull]") {
  struct Case {
    std::string name;
    Mesh mesh;
    bool convex;  ///< expect every facing panel culled
  };
  const Resolution res{24, 0.0};
  const std::vector<Case> cases = {
      {"gemini", generate_shape("gemini", {}, res), true},
      {"sphere", generate_shape("sphere", {}, res), true},
      {"cone", generate_shape("cone", {}, res), true},
      {"sphere-cone", generate_shape("sphere-cone", {}, res), true},  // its flat base is a hull facet
      {"apollo", generate_shape("apollo", {}, res), true},  // cap, torus, cone, tangent rear cap: convex
      {"gemini-stepped", generate_shape("gemini-stepped", {}, res), false},
      {"box-with-recess", capsule::test::box_with_recess(), false},
  };
  for (const auto& [name, mesh, convex] : cases) {
    CAPTURE(name);
    const ConvexHull hull(mesh);
    const RayScene scene(mesh);
    const double offset = scene.ray_offset_m();
    const std::vector<std::uint8_t> supporting = hull.supporting_triangles(mesh);
    REQUIRE(supporting.size() == mesh.num_triangles());
    std::size_t facing_total = 0, culled_total = 0, shadowed_total = 0;
    for (const auto& [alpha, beta] : attitudes_rad()) {
      const Eigen::Vector3d v = velocity_direction_B(alpha, beta);
      std::size_t facing = 0, culled = 0;
      for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
        const Eigen::Vector3d n = unit_normal(mesh, f);
        if (!(n.dot(v) > 0.0)) continue;
        ++facing;
        if (!supporting[f]) {
          shadowed_total += scene.occluded(centroid(mesh, f) + offset * n, v, offset);
          continue;
        }
        ++culled;
        // The centroid and four sub-samples (they lie in the same supporting plane).
        for (const auto& [b0, b1] : {std::pair{1.0 / 3, 1.0 / 3}, std::pair{0.8, 0.1}, std::pair{0.1, 0.8},
                                     std::pair{0.1, 0.1}, std::pair{0.45, 0.45}}) {
          CAPTURE(alpha / kDeg, beta / kDeg, f, b0, b1);
          CHECK_FALSE(scene.occluded(barycentric_point(mesh, f, b0, b1) + offset * n, v, offset));
        }
      }
      CAPTURE(alpha / kDeg, beta / kDeg, facing, culled);
      if (convex) CHECK(culled == facing);
      facing_total += facing;
      culled_total += culled;
    }
    CAPTURE(facing_total, culled_total, shadowed_total);
    CHECK(facing_total > 0);
    if (convex) {
      CHECK(culled_total == facing_total);
      CHECK(std::all_of(supporting.begin(), supporting.end(), [](std::uint8_t x) { return x == 1; }));
    } else {
      CHECK(culled_total > 0);
      CHECK(culled_total < facing_total);
      CHECK(shadowed_total > 0);  // the rays that are left are needed
    }
    // The heat shield supports every capsule here.
    for (std::size_t f = 0; f < mesh.num_triangles(); ++f)
      if (mesh.parts[f] == Part::heat_shield) CHECK(supporting[f] == 1);
  }
}
