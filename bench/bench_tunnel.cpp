// The virtual tunnel (issue 6, section 4): one free-oscillation run of 20 cycles with its wind-off
// tare, driven by the separated-flow tables (precomputed once, outside the timing), 1/10 Gemini at
// M 6, q 20 kPa, on a 13 Hz sting, 100 samples per period, 4 RK4 steps per sample (the lag sets
// the step: 121 us). Target: under 0.5 s, so a campaign of a hundred runs fits in a minute.
#include <benchmark/benchmark.h>

#include <numbers>

#include "capsule/common/angles.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/windtunnel/tunnel.hpp"

using capsule::kDeg;
namespace {
using namespace capsule;

void BM_FreeOscillation20Cycles(benchmark::State& state) {
  const aero::AeroCase c = [] {
    aero::AeroCase k = aero::case_preset("gemini");
    k.flow.mach = 6;
    return k;
  }();
  const aero::SplitBody body(geometry::generate_shape("gemini"));
  const aero::AfterbodyModel m = aero::parse_afterbody_model("reattachment:turn_deg=25,q_ratio=0.153");
  const windtunnel::SeparatedFlowTables t = windtunnel::separated_flow_tables(body, c, m, 14 * kDeg, 5 * kDeg, 0.5 * kDeg);
  windtunnel::TestSectionSpec spec;
  spec.mach = 6;
  spec.q_Pa = 20000;
  const windtunnel::TestSection s = windtunnel::test_section(spec);
  const windtunnel::SeparatedFlowPitchMoment pm(t, 14 * kDeg, s.V_m_s, 0.1, 1.0);
  const windtunnel::ModelScale ms{4.1043e-2, 0.1143};
  const windtunnel::Mount mount{112.0, 0.005, 0.0198};
  windtunnel::RunOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(windtunnel::free_oscillation(s, ms, mount, pm, o));
  state.SetLabel("wind off + wind on, 20 cycles each, separated-flow tables 21 x 21");
}
BENCHMARK(BM_FreeOscillation20Cycles)->Unit(benchmark::kMillisecond);
}  // namespace
