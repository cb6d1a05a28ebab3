// Generation of parametric meshes: a 1M-triangle Gemini (issue 2, section 6).
#include <benchmark/benchmark.h>

#include <cmath>

#include "capsule/geometry/mass_properties.hpp"
#include "capsule/geometry/shapes.hpp"

namespace {

using namespace capsule::geometry;

// --segments N gives about 2 N (N / 180 * 123) triangles on the default Gemini; N = 900
// gives ~1.1e6 triangles.
void BM_GenerateGemini(benchmark::State& state) {
  const Resolution res{static_cast<int>(state.range(0)), 0.0};
  std::size_t triangles = 0;
  for (auto _ : state) {
    Mesh m = generate_shape("gemini", {}, res);
    triangles = m.num_triangles();
    benchmark::DoNotOptimize(m.vertices_B.data());
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["triangles_per_s"] =
      benchmark::Counter(static_cast<double>(triangles), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_GenerateGemini)->Arg(180)->Arg(900)->Unit(benchmark::kMillisecond);

void BM_SolidMassProperties(benchmark::State& state) {
  const Mesh m = generate_shape("gemini", {}, Resolution{static_cast<int>(state.range(0)), 0.0});
  for (auto _ : state) benchmark::DoNotOptimize(solid_mass_properties(m, MassSpec{2178.0, 0.0}));
  state.counters["triangles"] = static_cast<double>(m.num_triangles());
  state.counters["triangles_per_s"] =
      benchmark::Counter(static_cast<double>(m.num_triangles()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SolidMassProperties)->Arg(900)->Unit(benchmark::kMillisecond);

}  // namespace
