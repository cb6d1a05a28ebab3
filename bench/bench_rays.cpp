// The ray scene and the convex hull: build times of both, the raw Embree occlusion-ray
// throughput (single thread), primary rays of an orthographic picture, and the
// once-per-mesh culling of panels that cannot be shadowed. Problem sizes (preset, ~triangle
// count) and scene options (build quality, robust or fast) are in the names; the options'
// defaults in ray_scene.hpp were chosen from these figures.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "capsule/geometry/convex_hull.hpp"
#include "capsule/geometry/ray_scene.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/geometry/transform.hpp"

namespace {

using namespace capsule::geometry;

constexpr double kAlphaRad = 20.0 * std::numbers::pi / 180.0;

/// The preset revolved to about `triangles` triangles (the count grows as segments^2, so
/// one trial mesh fixes the segment count); cached, the 1M meshes take a while to make.
const Mesh& mesh_of(const std::string& preset, long triangles) {
  static std::map<std::pair<std::string, long>, Mesh> cache;
  auto it = cache.find({preset, triangles});
  if (it != cache.end()) return it->second;
  constexpr int kTrial = 60;
  const double trial = static_cast<double>(generate_shape(preset, {}, Resolution{kTrial, 0.0}).num_triangles());
  const int segments = static_cast<int>(std::lround(kTrial * std::sqrt(static_cast<double>(triangles) / trial)));
  return cache.emplace(std::pair{preset, triangles}, generate_shape(preset, {}, Resolution{segments, 0.0}))
      .first->second;
}

std::string size_name(long triangles) {
  return triangles >= 1'000'000 ? std::to_string(triangles / 1'000'000) + "M" : std::to_string(triangles / 1000) + "k";
}

void set_size_counters(benchmark::State& state, const Mesh& m) {
  state.counters["triangles"] = static_cast<double>(m.num_triangles());
  state.counters["triangles_per_s"] =
      benchmark::Counter(static_cast<double>(m.num_triangles()), benchmark::Counter::kIsIterationInvariantRate);
}

const char* quality_name(RaySceneOptions::Quality q) { return q == RaySceneOptions::Quality::high ? "high" : "medium"; }

void scene_build(benchmark::State& state, const std::string& preset, long triangles, RaySceneOptions options) {
  const Mesh& m = mesh_of(preset, triangles);
  for (auto _ : state) {
    RayScene scene(m, options);
    benchmark::DoNotOptimize(scene.scale_m());
  }
  set_size_counters(state, m);
}

void hull_build(benchmark::State& state, const std::string& preset, long triangles) {
  const Mesh& m = mesh_of(preset, triangles);
  std::size_t extreme = 0;
  for (auto _ : state) {
    ConvexHull hull(m);
    extreme = hull.num_vertices();
    benchmark::DoNotOptimize(extreme);
  }
  set_size_counters(state, m);
  state.counters["hull_vertices"] = static_cast<double>(extreme);
}

/// Shadow rays of one attitude: from the centroid of every panel facing the flow at
/// alpha = 20 deg (only the ones culling leaves, if `culled`), offset along the normal,
/// toward the oncoming flow.
struct ShadowRays {
  Eigen::Vector3d dir_B;
  std::vector<Eigen::Vector3f> origins_B;
  double tnear_m = 0.0;
};

ShadowRays shadow_rays(const Mesh& m, const RayScene& scene, bool culled) {
  ShadowRays rays{velocity_direction_B(kAlphaRad, 0.0), {}, scene.ray_offset_m()};
  std::vector<std::uint8_t> supporting;
  if (culled) supporting = ConvexHull(m).supporting_triangles(m);
  for (std::size_t f = 0; f < m.num_triangles(); ++f) {
    const Eigen::Vector3d n = m.doubled_area_normal(f).normalized();
    if (!(n.dot(rays.dir_B) > 0.0) || (culled && supporting[f])) continue;
    const Eigen::Vector3d c = (m.corner(f, 0) + m.corner(f, 1) + m.corner(f, 2)) / 3.0;
    rays.origins_B.push_back((c + rays.tnear_m * n).cast<float>());
  }
  return rays;
}

void set_ray_counters(benchmark::State& state, std::size_t rays, std::size_t hits) {
  state.counters["rays"] = static_cast<double>(rays);
  state.counters["hit_fraction"] = static_cast<double>(hits) / static_cast<double>(rays);
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsIterationInvariantRate);
}

// One rtcOccluded1 per ray (RayScene::occluded(Vector3d ...)).
void occlusion_single(benchmark::State& state, const std::string& preset, long triangles, RaySceneOptions options) {
  const Mesh& m = mesh_of(preset, triangles);
  const RayScene scene(m, options);
  const ShadowRays rays = shadow_rays(m, scene, false);
  std::size_t hits = 0;
  for (auto _ : state) {
    hits = 0;
    for (const Eigen::Vector3f& o : rays.origins_B) hits += scene.occluded(o.cast<double>(), rays.dir_B, rays.tnear_m);
    benchmark::DoNotOptimize(hits);
  }
  set_ray_counters(state, rays.origins_B.size(), hits);
}

// The batched call (shared direction). With `culled`, only the panels the hull leaves.
void occlusion_batched(benchmark::State& state, const std::string& preset, long triangles, RaySceneOptions options,
                       bool culled) {
  const Mesh& m = mesh_of(preset, triangles);
  const RayScene scene(m, options);
  const ShadowRays rays = shadow_rays(m, scene, culled);
  std::vector<std::uint8_t> out(rays.origins_B.size());
  const Eigen::Vector3f dir = rays.dir_B.cast<float>();
  for (auto _ : state) {
    scene.occluded(rays.origins_B, dir, static_cast<float>(rays.tnear_m), out);
    benchmark::DoNotOptimize(out.data());
  }
  std::size_t hits = 0;
  for (auto o : out) hits += o;
  set_ray_counters(state, rays.origins_B.size(), hits);
}

// Supporting-plane culling, and what it saves at alpha = 20 deg.
void supporting(benchmark::State& state, const std::string& preset, long triangles) {
  const Mesh& m = mesh_of(preset, triangles);
  const ConvexHull hull(m);
  std::vector<std::uint8_t> s;
  for (auto _ : state) {
    s = hull.supporting_triangles(m);
    benchmark::DoNotOptimize(s.data());
  }
  const Eigen::Vector3d v = velocity_direction_B(kAlphaRad, 0.0);
  std::size_t supported = 0, facing = 0, facing_culled = 0;
  for (std::size_t f = 0; f < m.num_triangles(); ++f) {
    supported += s[f];
    if (m.doubled_area_normal(f).dot(v) > 0.0) {
      ++facing;
      facing_culled += s[f];
    }
  }
  set_size_counters(state, m);
  state.counters["supporting_fraction"] = static_cast<double>(supported) / static_cast<double>(m.num_triangles());
  state.counters["facing_culled_fraction_a20"] = static_cast<double>(facing_culled) / static_cast<double>(facing);
}

// Primary rays of an orthographic picture: a square grid of `pixels`^2 rays along the flow.
void primary_batched(benchmark::State& state, const std::string& preset, long triangles, int pixels) {
  const Mesh& m = mesh_of(preset, triangles);
  const RayScene scene(m);
  const Eigen::Vector3d d = -velocity_direction_B(kAlphaRad, 0.0);
  const Eigen::Vector3d u = d.unitOrthogonal(), w = d.cross(u);
  const double half = 0.5 * scene.scale_m();
  Eigen::Vector3d lo = m.vertices_B[0], hi = lo;
  for (const auto& v : m.vertices_B) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  std::vector<Eigen::Vector3f> origins;
  for (int i = 0; i < pixels; ++i)
    for (int j = 0; j < pixels; ++j)
      origins.push_back((centre - 2.0 * half * d + half * ((2.0 * i + 1) / pixels - 1) * u +
                         half * ((2.0 * j + 1) / pixels - 1) * w)
                            .cast<float>());
  const std::vector<Eigen::Vector3f> dirs = {d.cast<float>()};
  std::vector<std::optional<RayHit>> out(origins.size());
  for (auto _ : state) {
    scene.intersect(origins, dirs, 0.0f, out);
    benchmark::DoNotOptimize(out.data());
  }
  std::size_t hits = 0;
  for (const auto& h : out) hits += h.has_value();
  set_ray_counters(state, out.size(), hits);
}
const bool registered = [] {
  using Q = RaySceneOptions::Quality;
  const std::vector<std::string> presets = {"sphere", "gemini", "gemini-stepped"};
  const std::vector<long> sizes = {10'000, 50'000, 200'000, 1'000'000};
  for (const auto& p : presets)
    for (long n : sizes) {
      for (Q q : {Q::medium, Q::high})
        for (bool robust : {true, false})
          benchmark::RegisterBenchmark(("BM_RaySceneBuild/" + p + "/" + size_name(n) + "/" + quality_name(q) +
                                        (robust ? "/robust" : "/fast"))
                                           .c_str(),
                                       scene_build, p, n, RaySceneOptions{q, robust})
              ->Unit(benchmark::kMillisecond)
              ->UseRealTime();
      benchmark::RegisterBenchmark(("BM_ConvexHullBuild/" + p + "/" + size_name(n)).c_str(), hull_build, p, n)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("BM_SupportingTriangles/" + p + "/" + size_name(n)).c_str(), supporting, p, n)
          ->Unit(benchmark::kMillisecond);
    }
  for (long n : {50'000L, 200'000L, 1'000'000L})
    for (Q q : {Q::medium, Q::high})
      for (bool robust : {true, false}) {
        const std::string tail = "gemini-stepped/" + size_name(n) + "/" + quality_name(q) + (robust ? "/robust" : "/fast");
        const RaySceneOptions o{q, robust};
        benchmark::RegisterBenchmark(("BM_OcclusionRaysSingle/" + tail).c_str(), occlusion_single,
                                     std::string("gemini-stepped"), n, o)
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("BM_OcclusionRaysBatched/" + tail).c_str(), occlusion_batched,
                                     std::string("gemini-stepped"), n, o, false)
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("BM_OcclusionRaysBatchedCulled/" + tail).c_str(), occlusion_batched,
                                     std::string("gemini-stepped"), n, o, true)
            ->Unit(benchmark::kMillisecond);
      }
  for (long n : {200'000L, 1'000'000L})
    benchmark::RegisterBenchmark(("BM_PrimaryRaysBatched/gemini-stepped/" + size_name(n) + "/512x512").c_str(),
                                 primary_batched, std::string("gemini-stepped"), n, 512)
        ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
