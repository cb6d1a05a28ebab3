// The pitching motion along the Gemini XII entry (issue 7): the nonlinear planar model (point mass
// + pitch equation, aerodynamics from tables) from 90 km to 15 km, with and without control.
// Target: one controlled run under 0.2 s on the 2-core development machine. The tables are built
// once outside the loop, as `capsule pitch` builds them from the gemini preset: Newtonian statics
// on 7 Mach x 56 alpha (-10..45 deg), the damping table on the same Mach numbers.
#include <benchmark/benchmark.h>

#include "capsule/common/angles.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/damping.hpp"
#include "capsule/aero/table.hpp"
#include "capsule/dynamics/atmosphere.hpp"
#include "capsule/dynamics/pitch.hpp"
#include "capsule/geometry/shapes.hpp"
#include "../tests/support/gemini_entry.hpp"

using capsule::kDeg;
using namespace capsule;
using namespace capsule::dynamics;

namespace {

const PitchTables& gemini_tables() {
  static const PitchTables t = [] {
    const geometry::Mesh mesh = geometry::generate_shape("gemini");
    const aero::AeroCase c = aero::case_preset("gemini");
    const aero::NewtonianSolver solver(mesh);
    const std::vector<double> mach = {1.5, 2, 3, 5, 10, 20, 30};
    std::vector<double> alpha;
    for (int d = -10; d <= 45; ++d) alpha.push_back(d * kDeg);
    const aero::AeroTable statics = aero::build_table(solver, mach, alpha, {0.0}, c);
    const aero::SplitBody body(mesh);
    return PitchTables(statics, aero::build_damping_table(body, c, aero::parse_afterbody_model("newtonian"), mach));
  }();
  return t;
}

ControlLaw control(int arg) {
  switch (arg) {
    case 1: return parse_control("rate-deadband:4:200");
    case 2: return parse_control("rate-deadband:0.5:200");
    case 3: return parse_control("pd:1462:1462");  // K1/I_y = 0.514 1/s, the text's zeta 0.1
    default: return parse_control("none");
  }
}

const char* label(int arg) {
  switch (arg) {
    case 1: return "nonlinear 90->15 km, rate deadband 4 deg/s";
    case 2: return "nonlinear 90->15 km, rate deadband 0.5 deg/s";
    case 3: return "nonlinear 90->15 km, pd";
    default: return "nonlinear 90->15 km, free";
  }
}

// US76, 10 deg initial offset, L/D 0.19 by bank then rolling at 15 deg/s from 170 s, relative
// tolerance 1e-9, history every 0.02 s (about 18 000 samples).
void BM_PitchNonlinearGeminiXII(benchmark::State& state) {
  const PitchTables& tables = gemini_tables();
  const StandardAtmosphere1976 atm;
  EntryOptions entry;
  entry.atmosphere = &atm;
  BankProgram bank;
  bank.sigma0_rad = 46 * kDeg;  // about the bank `capsule pitch` flies for L/D 0.19
  const PlanarState s0 = gemini_xii_entry_state();
  const ControlLaw c = control(static_cast<int>(state.range(0)));
  PitchVehicle v;
  for (auto _ : state) benchmark::DoNotOptimize(simulate_nonlinear_pitch(s0, v, tables, bank, 10 * kDeg, c, entry));
  state.SetLabel(label(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_PitchNonlinearGeminiXII)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// The linear model along a precomputed path (the report's derivatives), rate deadband 4 deg/s.
void BM_PitchLinearGeminiXII(benchmark::State& state) {
  const FlightPath path = capsule::test::gemini_xii_constant_path(StandardAtmosphere1976{});
  const PitchVehicle v;
  const PitchDerivatives d = report_gemini_derivatives(v);
  const auto derivs = [d](double) { return d; };
  const ControlLaw c = control(1);
  for (auto _ : state) benchmark::DoNotOptimize(simulate_linear_pitch(path, v, derivs, 10 * kDeg, c));
  state.SetLabel("linear 90->15 km, rate deadband 4 deg/s");
}
BENCHMARK(BM_PitchLinearGeminiXII)->Unit(benchmark::kMillisecond);
}  // namespace
