// Panel-method throughput (issue 3, section 5). Problem sizes are in the names:
// panel-attitudes per second for ~10k, 50k, 200k, 1M-panel meshes on 1 and 2 threads, the
// raw Embree occlusion-ray rate on the same rays, and the Gemini alpha sweep.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <numbers>

#include <tbb/global_control.h>

#include "capsule/common/angles.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/geometry/ray_scene.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/geometry/transform.hpp"

using capsule::kDeg;
namespace {

using namespace capsule;

// Azimuthal segments giving ~10k, 50k, 200k, 1M triangles per shape.
int segments_for(const std::string& shape, int target) {
  const double per_n2 = shape == "sphere" ? 1.0 : shape == "gemini" ? 1.367 : 1.39;
  return static_cast<int>(std::round(std::sqrt(target / per_n2)));
}

const aero::NewtonianSolver& solver_for(const std::string& shape, int target, bool cull = true) {
  static std::map<std::tuple<std::string, int, bool>, std::unique_ptr<aero::NewtonianSolver>> cache;
  auto& s = cache[{shape, target, cull}];
  if (!s) {
    aero::ShadowOptions o;
    o.cull_supporting = cull;
    s = std::make_unique<aero::NewtonianSolver>(
        geometry::generate_shape(shape, {}, geometry::Resolution{segments_for(shape, target), 0.0}), o);
  }
  return *s;
}

// Shadow + integration (+ evaluation) over 32 attitudes (alpha 0..31 deg, beta 2 deg).
void BM_PanelAttitudes(benchmark::State& state, const std::string& shape) {
  const int target = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const auto& solver = solver_for(shape, target);
  std::vector<aero::Attitude> atts;
  for (int i = 0; i < 32; ++i) atts.push_back({i * kDeg, 2 * kDeg});
  const aero::AeroCase c = aero::case_preset("gemini");
  std::size_t rays = 0;
  for (auto _ : state) {
    const auto geo = solver.geometry(atts);
    rays = 0;
    for (const auto& g : geo) {
      benchmark::DoNotOptimize(aero::evaluate(g, c.flow, c.model, c.ref));
      rays += g.rays_cast;
    }
  }
  const double pa = double(solver.panels().size()) * atts.size();
  state.counters["panels"] = double(solver.panels().size());
  state.counters["rays_per_attitude"] = double(rays) / atts.size();
  state.counters["panel_attitudes_per_s"] = benchmark::Counter(pa, benchmark::Counter::kIsIterationInvariantRate);
}

// Raw Embree: exactly the shadow rays the solver casts (facing shadow candidates, from the
// lifted centroid toward the flow), prepared outside the timed loop, one thread.
void BM_RawOcclusionRays(benchmark::State& state, const std::string& shape) {
  const int target = static_cast<int>(state.range(0));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
  const auto& solver = solver_for(shape, target);
  const Eigen::Vector3d v = geometry::velocity_direction_B(20 * kDeg, 2 * kDeg);
  const double off = solver.scene().ray_offset_m();
  std::vector<Eigen::Vector3f> origins;
  for (const std::uint32_t i : solver.shadow_candidates())
    if (solver.panels().normal_B[i].dot(v) > 0)
      origins.push_back((solver.panels().centroid_B[i] + off * solver.panels().normal_B[i]).cast<float>());
  std::vector<std::uint8_t> hit(origins.size());
  for (auto _ : state) {
    solver.scene().occluded(origins, v.cast<float>(), float(off), hit);
    benchmark::DoNotOptimize(hit.data());
  }
  state.counters["rays"] = double(origins.size());
  state.counters["rays_per_s"] = benchmark::Counter(double(origins.size()), benchmark::Counter::kIsIterationInvariantRate);
}

// The solver's shadow pass alone on gemini-stepped at alpha 20 deg (rays only where a shadow
// is possible), to compare its per-ray cost with the raw rate above.
void BM_ShadowPass(benchmark::State& state, const std::string& shape) {
  const int target = static_cast<int>(state.range(0));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
  const auto& solver = solver_for(shape, target);
  std::size_t rays = 0;
  for (auto _ : state) {
    const auto m = solver.shadow({20 * kDeg, 2 * kDeg});
    rays = m.rays_cast;
    benchmark::DoNotOptimize(m.not_wetted.data());
  }
  state.counters["rays"] = double(rays);
  state.counters["rays_per_s"] = benchmark::Counter(double(rays), benchmark::Counter::kIsIterationInvariantRate);
}

// Issue 3: alpha 0..180 step 1 at beta 0 on a 200k-panel Gemini, wall time (2 threads),
// with 1, 2 or 5 Mach numbers x 1 or 3 CGs evaluated per attitude.
void BM_GeminiAlphaSweep(benchmark::State& state) {
  const int machs = static_cast<int>(state.range(0)), cgs = static_cast<int>(state.range(1));
  const auto& solver = solver_for("gemini", 200'000);
  std::vector<aero::Attitude> atts;
  for (int a = 0; a <= 180; ++a) atts.push_back({a * kDeg, 0.0});
  aero::AeroCase c = aero::case_preset("gemini");
  for (auto _ : state) {
    const auto geo = solver.geometry(atts);
    for (const auto& g : geo)
      for (int m = 0; m < machs; ++m)
        for (int k = 0; k < cgs; ++k) {
          c.flow.mach = 5.0 + 5.0 * m;
          c.ref.point_B.x() = -1.145 - 0.01 * k;
          benchmark::DoNotOptimize(aero::evaluate(g, c.flow, c.model, c.ref));
        }
  }
  state.counters["panels"] = double(solver.panels().size());
}

// The panel sizes and thread counts every shape's attitude benchmark runs at.
void panel_attitude_args(benchmark::internal::Benchmark* b) {
  b->ArgsProduct({{10'000, 50'000, 200'000, 1'000'000}, {1, 2}})
      ->ArgNames({"panels", "threads"})
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
}

}  // namespace

BENCHMARK_CAPTURE(BM_PanelAttitudes, sphere, std::string("sphere"))->Apply(panel_attitude_args);
BENCHMARK_CAPTURE(BM_PanelAttitudes, gemini, std::string("gemini"))->Apply(panel_attitude_args);
BENCHMARK_CAPTURE(BM_PanelAttitudes, gemini_stepped, std::string("gemini-stepped"))->Apply(panel_attitude_args);
BENCHMARK_CAPTURE(BM_RawOcclusionRays, gemini_stepped, std::string("gemini-stepped"))
    ->Arg(10'000)->Arg(50'000)->Arg(200'000)->Arg(1'000'000)->ArgName("panels")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ShadowPass, gemini_stepped, std::string("gemini-stepped"))
    ->Arg(10'000)->Arg(50'000)->Arg(200'000)->Arg(1'000'000)->ArgName("panels")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeminiAlphaSweep)
    ->Args({1, 1})->Args({2, 1})->Args({5, 1})->Args({1, 3})->Args({5, 3})
    ->ArgNames({"machs", "cgs"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
