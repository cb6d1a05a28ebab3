// The what-if campaign's cost per point (issue 18, point 2; docs/whatif.md "A campaign"), on the
// path users take: examples/gemini_campaign.toml read by studies::read_case (the reader
// `capsule whatif` uses), then studies::run_whatif. The campaign is 25 shape points (nose
// radius x shoulder radius) of 25 CG points each; one shape point's work is the unit that
// repeats: its mesh (geometry::generate_shape, 180 segments, 43,920 triangles) and solver, the
// shared trim scan (-10..60 deg every 0.5 deg) and C_m(alpha) curves (0..40 deg every 2 deg), and
// for each of its 25 CGs the trim refinement and derivatives, the split body and the damping
// experiment, the Gemini XII entry (point mass, 90 to 15 km) and the linear pitch motion along it
// (history every 0.02 s). BM_CampaignShapePoint runs the nominal shape point (R_n 3.658 m, sharp
// shoulder; rounded:1 the 0.10-m shoulder, a heavier mesh) with its 25 CGs: s_per_point is the campaign's cost per point (the mesh amortised over
// its 25 CGs as in the campaign), on the threads given (TBB: the CG points of a shape in
// parallel). Arg 0: the whole chain; 1: without the pitch motion; 2: without the entry and the
// pitch; 3: without the damping, entry and pitch (statics and trim only): the differences are
// each stage's share. BM_CampaignPitchPoint is the pitch motion of one point alone
// (fly_point_pitch: the path and the linear run and analysis). BM_CampaignSmall is
// examples/gemini_campaign_small.toml whole (16 points, 4 meshes of 48 segments), the Slurm
// test's case. Wall time (UseRealTime), one iteration each: a shape point takes seconds.
#include <benchmark/benchmark.h>

#include <tbb/global_control.h>

#include <filesystem>
#include <string>

#include "capsule/aero/cases.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/studies/case.hpp"
#include "capsule/studies/whatif.hpp"

namespace {

namespace fs = std::filesystem;
using namespace capsule;

const fs::path kExamples = fs::path(CAPSULE_SOURCE_DIR) / "examples";

studies::WhatIfCase campaign(const std::string& file) {
  return studies::read_case(kExamples / file, kExamples, studies::CaseJob::whatif).whatif;
}

/// The campaign with each swept shape parameter held at the preset's default (the nominal shape:
/// a sharp shoulder, 43,920 triangles), or with the shoulder rounded to 0.10 m (57,600 triangles,
/// as the campaign's 20 rounded shape points have 55,800-59,400).
studies::WhatIfCase shape_point(bool rounded = false) {
  studies::WhatIfCase c = campaign("gemini_campaign.toml");
  const auto& preset = geometry::shape_preset(c.body.shape);
  for (auto& a : c.sweep)
    if (a.kind == studies::SweepAxis::Kind::shape_parameter)
      for (const auto& p : preset.parameters)
        if (p.name == a.parameter) a.values = {rounded && p.name == "shoulder-radius" ? 0.10 : p.default_value};
  return c;
}

// Runs the case once per iteration and reports its points and the seconds per point.
void time_points(benchmark::State& state, const studies::WhatIfCase& c) {
  std::size_t points = 0;
  for (auto _ : state) {
    const studies::WhatIfResult r = studies::run_whatif(c);
    points = r.points.size();
    benchmark::DoNotOptimize(r.points.data());
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["s_per_point"] = benchmark::Counter(static_cast<double>(points),
                                                     benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_CampaignShapePoint(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(1)));
  studies::WhatIfCase c = shape_point(state.range(2) != 0);
  const auto stages = state.range(0);
  if (stages >= 1) c.pitch.enabled = false;
  if (stages >= 2) c.entry.enabled = false;
  if (stages >= 3) c.damping.enabled = false;
  time_points(state, c);
  state.SetLabel(stages == 0 ? "mesh+statics+trim+damping+entry+pitch"
                 : stages == 1 ? "mesh+statics+trim+damping+entry"
                 : stages == 2 ? "mesh+statics+trim+damping"
                               : "mesh+statics+trim");
}
BENCHMARK(BM_CampaignShapePoint)
    ->ArgsProduct({{0, 1, 2, 3}, {2}, {0}})
    ->Args({0, 2, 1})
    ->Args({0, 1, 0})
    ->Args({0, 1, 1})
    ->ArgNames({"stages_off", "threads", "rounded"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

void BM_CampaignPitchPoint(benchmark::State& state) {
  // The nominal point's own derivatives and entry, from a one-point run of the case.
  studies::WhatIfCase c = shape_point();
  for (auto& a : c.sweep)
    if (a.kind != studies::SweepAxis::Kind::shape_parameter) a.values = {a.kind == studies::SweepAxis::Kind::cg_x ? -1.145 : 0.038};
  c.pitch.enabled = false;
  const studies::WhatIfResult r = studies::run_whatif(c);
  const studies::WhatIfPoint& p = r.points.front();
  if (!p.entry) {
    state.SkipWithError("the nominal point has no entry");
    return;
  }
  // Its entry's aerodynamics: B and L/D at the case's Mach (the Mach rows differ by the Cp_max
  // law only; the cost is the path's, not the table's).
  const dynamics::ConstantAerodynamics path(p.entry->ballistic_coefficient_m2_kg, p.entry->lift_up_L_over_D);
  studies::PitchStudy s;
  s.enabled = true;
  for (auto _ : state) {
    const auto out = studies::fly_point_pitch(s, c.entry, c.aero.ref, path, studies::pitch_derivatives(p));
    benchmark::DoNotOptimize(out.alpha_amplitude_at_end_rad);
  }
}
BENCHMARK(BM_CampaignPitchPoint)->Unit(benchmark::kMillisecond);

void BM_CampaignSmall(benchmark::State& state) {
  time_points(state, campaign("gemini_campaign_small.toml"));
}
BENCHMARK(BM_CampaignSmall)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace
