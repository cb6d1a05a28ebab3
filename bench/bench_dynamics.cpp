// Flight-model throughput. The targets: one Chapman solution (either form) under 5 ms,
// one point-mass entry from 120 km to 15 km under 50 ms, so that studies can run thousands.
#include <benchmark/benchmark.h>

#include "capsule/common/angles.hpp"
#include "capsule/dynamics/atmosphere.hpp"
#include "capsule/dynamics/chapman.hpp"
#include "capsule/dynamics/orbit.hpp"
#include "capsule/dynamics/point_mass.hpp"
#include "../tests/support/gemini_entry.hpp"

using capsule::kDeg;
using namespace capsule::dynamics;

namespace {

// Chapman from 90 km to 15 km, L/D 0.19 (Gemini), the report's constants, relative tolerance 1e-10,
// history every 0.002 in u-bar (about 500 samples), with the Kepler junction.
void BM_Chapman(benchmark::State& state) {
  const ChapmanForm form = state.range(0) ? ChapmanForm::rotating : ChapmanForm::original;
  const ChapmanInput in = capsule::test::report_chapman_input(0.19, form);
  for (auto _ : state) benchmark::DoNotOptimize(solve_chapman(in));
  state.SetLabel(state.range(0) ? "chapman-rotating 90->15 km" : "chapman 90->15 km");
}
BENCHMARK(BM_Chapman)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Point mass from 120 km (the Kepler state of the Gemini coast) to 15 km, L/D 0.19, rotating
// atmosphere, relative tolerance 1e-9, history every 1 s (about 560 samples). Arg: 0 exponential,
// 1 US76 (constructed outside the loop).
void BM_PointMassEntry(benchmark::State& state) {
  const ReferenceOrbit orbit = orbit_from_apsides(287.06e3, 260.76e3);
  const KeplerArc arc = kepler_after_burn(orbit, {97.6, *optimal_phi_rad(orbit, 97.6)});
  const auto p = arc.at_altitude(120e3);
  const auto atm = make_atmosphere(state.range(0) ? "us76" : "exponential");
  EntryOptions opt;
  opt.atmosphere = atm.get();
  opt.altitude_events_m = {90e3};
  const ConstantAerodynamics aero(1.46045e-3, 0.19);
  const PlanarState s0 = planar_state_from(120e3, p->speed_m_s, p->flight_path_rad);
  for (auto _ : state) benchmark::DoNotOptimize(simulate_entry(s0, aero, opt));
  state.SetLabel(state.range(0) ? "point mass 120->15 km, us76" : "point mass 120->15 km, exponential");
}
BENCHMARK(BM_PointMassEntry)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// US76 density at 1000 altitudes spread over 0-86 km (arg 0) or 86-1000 km (arg 1).
void BM_US76Density(benchmark::State& state) {
  const StandardAtmosphere1976 atm;
  const double lo = state.range(0) ? 86e3 : 0.0, hi = state.range(0) ? 1000e3 : 86e3;
  for (auto _ : state) {
    double sum = 0;
    for (int i = 0; i < 1000; ++i) sum += atm.density_kg_m3(lo + (hi - lo) * (i + 0.5) / 1000);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * 1000);
}
BENCHMARK(BM_US76Density)->Arg(0)->Arg(1);

// The deorbit and coast: phi*, the Euler-Hill arrival and the Kepler arc to 90 km.
void BM_DeorbitAndCoast(benchmark::State& state) {
  const ReferenceOrbit orbit = orbit_from_apsides(287.06e3, 260.76e3);
  for (auto _ : state) {
    const double phi = *optimal_phi_rad(orbit, 97.6);
    benchmark::DoNotOptimize(euler_hill_arrival(orbit, {97.6, phi}));
    benchmark::DoNotOptimize(kepler_after_burn(orbit, {97.6, phi}).at_altitude(90e3));
  }
}
BENCHMARK(BM_DeorbitAndCoast);
}  // namespace
