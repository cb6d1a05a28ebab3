// The aerodynamic database (issue 8): 20 Mach x 91 alpha (0..90 deg) x 13 beta (-6..6 deg) on a
// 50k-panel Gemini (191 azimuthal segments: 49,870 triangles), the rows of every chunk computed and
// formatted as the long-form CSV (what `capsule database` writes per chunk; files not included).
// Target: under 30 s on the 2-core development machine. Args: Mach count, CG count; the scaling
// with both should be nearly flat (the geometry of an attitude is shared, a CG moves the moment).
#include <benchmark/benchmark.h>

#include <numbers>
#include <string>
#include <vector>

#include "capsule/common/angles.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/database.hpp"
#include "capsule/geometry/shapes.hpp"

using capsule::kDeg;
namespace {
using namespace capsule;

const aero::NewtonianSolver& gemini_50k() {
  static const geometry::Mesh mesh = geometry::generate_shape("gemini", {}, geometry::Resolution{191, 0.0});
  static const aero::NewtonianSolver solver(mesh);
  return solver;
}

// The concave gemini-stepped body, where the shadow pass needs rays (about 50k panels too).
const aero::NewtonianSolver& stepped_50k() {
  static const geometry::Mesh mesh = geometry::generate_shape("gemini-stepped", {}, geometry::Resolution{120, 0.0});
  static const aero::NewtonianSolver solver(mesh);
  return solver;
}

aero::DatabaseGrid grid(std::size_t n_mach, std::size_t n_cg) {
  const aero::AeroCase c = aero::case_preset("gemini");
  aero::DatabaseGrid g;
  for (std::size_t i = 0; i < n_mach; ++i) g.mach.push_back(2.0 + 2.0 * static_cast<double>(i));
  for (int a = 0; a <= 90; ++a) g.alpha_rad.push_back(a * kDeg);
  for (int b = -6; b <= 6; ++b) g.beta_rad.push_back(b * kDeg);
  for (std::size_t i = 0; i < n_cg; ++i) {
    aero::Reference r = c.ref;
    r.point_B.z() += 0.01 * static_cast<double>(i);
    g.refs.push_back(r);
  }
  g.flow = c.flow;
  g.model = c.model;
  g.chunk_attitudes = 64;
  return g;
}

std::string fmt_label(const aero::DatabaseGrid& g, std::size_t bytes) {
  return std::to_string(g.mach.size()) + " Mach x 91 alpha x 13 beta x " + std::to_string(g.refs.size()) + " CG, " +
         std::to_string(bytes / 1000000) + " MB of CSV";
}

void BM_Database(benchmark::State& state) {
  const aero::NewtonianSolver& solver = gemini_50k();
  const aero::DatabaseGrid g = grid(static_cast<std::size_t>(state.range(0)), static_cast<std::size_t>(state.range(1)));
  std::size_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    for (std::size_t k = 0; k < g.chunk_count(); ++k) bytes += aero::database_chunk_csv(solver, g, k).size();
    benchmark::DoNotOptimize(bytes);
  }
  state.SetLabel(fmt_label(g, bytes));
  state.counters["rows"] = static_cast<double>(g.attitude_count() * g.mach.size() * g.refs.size());
}
// The same grid without the CSV: the shadow pass, the evaluation of every Mach and CG (aero::sweep),
// to show what the extra Mach numbers and CGs cost in computation alone.
void BM_DatabaseCompute(benchmark::State& state) {
  const aero::NewtonianSolver& solver = state.range(2) ? stepped_50k() : gemini_50k();
  const aero::DatabaseGrid g = grid(static_cast<std::size_t>(state.range(0)), static_cast<std::size_t>(state.range(1)));
  std::vector<aero::Attitude> atts;
  for (double a : g.alpha_rad)
    for (double b : g.beta_rad) atts.push_back({a, b});
  std::vector<aero::FlowCondition> flows;
  for (double m : g.mach) {
    aero::FlowCondition f = g.flow;
    f.mach = m;
    flows.push_back(f);
  }
  for (auto _ : state) benchmark::DoNotOptimize(aero::sweep(solver, atts, flows, g.model, g.refs));
  state.SetLabel(std::string(state.range(2) ? "gemini-stepped " : "gemini ") + std::to_string(solver.panels().size()) +
                 " panels, " + std::to_string(g.mach.size()) + " Mach x 91 alpha x 13 beta x " + std::to_string(g.refs.size()) +
                 " CG");
}
BENCHMARK(BM_DatabaseCompute)
    ->Args({1, 1, 0})->Args({20, 1, 0})->Args({20, 3, 0})
    ->Args({1, 1, 1})->Args({20, 1, 1})->Args({20, 3, 1})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK(BM_Database)->Args({20, 1})->Args({1, 1})->Args({5, 1})->Args({20, 3})->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
}  // namespace
