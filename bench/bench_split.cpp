// The virtual split-model experiment (issue 5, section 6): C_S over a 31 x 31 (alpha_S, alpha_N)
// grid on a 50k-panel Gemini mesh (191 azimuthal segments: 49,870 triangles), each point a
// different relative pose of the heat shield and the afterbody (two Embree instances whose
// transforms are updated per point). Target: under 2 s on the 2-core development machine.
#include <benchmark/benchmark.h>

#include <numbers>

#include "capsule/common/angles.hpp"
#include "capsule/aero/afterbody.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/geometry/shapes.hpp"

using capsule::kDeg;
namespace {
using namespace capsule;

aero::SplitBody& gemini_50k() {
  static aero::SplitBody body(geometry::generate_shape("gemini", {}, geometry::Resolution{191, 0.0}));
  return body;
}

std::vector<double> grid(double center_deg) {
  std::vector<double> g;
  for (int i = -15; i <= 15; ++i) g.push_back((center_deg + i) * kDeg);
  return g;
}

// Arg 0: the newtonian afterbody (free-stream rays only); 1: reattachment (also the turned stream).
void BM_SplitTable31x31(benchmark::State& state) {
  aero::SplitBody& body = gemini_50k();
  const aero::AeroCase c = aero::case_preset("gemini");
  const aero::AfterbodyModel m = aero::parse_afterbody_model(
      state.range(0) ? "reattachment:turn_deg=25,q_ratio=0.153" : "newtonian");
  const auto g = grid(14.0);
  for (auto _ : state) benchmark::DoNotOptimize(aero::split_table(body, g, g, c.flow, m, c.ref));
  state.SetLabel(std::string(state.range(0) ? "reattachment" : "newtonian") + ", 961 points, 49,870 panels");
  state.SetItemsProcessed(state.iterations() * 961);
}
BENCHMARK(BM_SplitTable31x31)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SplitBodyBuild(benchmark::State& state) {
  const geometry::Mesh mesh = geometry::generate_shape("gemini", {}, geometry::Resolution{191, 0.0});
  for (auto _ : state) benchmark::DoNotOptimize(aero::SplitBody(mesh));
  state.SetLabel("49,870 panels: panels, rim, whole-body solver (hull), two instanced scenes");
}
BENCHMARK(BM_SplitBodyBuild)->Unit(benchmark::kMillisecond);
}  // namespace
