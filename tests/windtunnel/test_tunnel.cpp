// The virtual tunnel's procedures recover what they are given: a linear model's derivatives, the
// mount's constants, and the separated-flow model's own linearisation (TR-651 sec. 6.4).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>
#include <numbers>

#include "capsule/common/angles.hpp"
#include "capsule/aero/calibration.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/damping.hpp"
#include "capsule/common/error.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/windtunnel/tunnel.hpp"
#include "../reference/dynamic_references.hpp"

using capsule::kDeg;
using namespace capsule;
using namespace capsule::windtunnel;

namespace {

// A 1/10 Gemini at M 6, q 20 kPa, T0 500 K on a ~10 Hz sting.
TestSection section() {
  TestSectionSpec s;
  s.mach = 6;
  s.q_Pa = 20000;
  return test_section(s);
}
ModelScale model() { return {4.1043 * 0.01, 0.1143}; }
Mount mount() { return {112.0, 0.005, 2845.0 * 1e-5}; }
}  // namespace

TEST_CASE("tunnel: a linear model's derivatives come back from both procedures", "[tunnel]") {
  const LinearPitchMoment lin(0.01, -0.2, -0.5);
  RunOptions o;
  o.amplitude_rad = 1 * kDeg;
  // Linear: no amplitude effect and no k^2 term (C_m has no theta-ddot part); what is left is the
  // integrator (RK4, 400 steps per period: 1e-10) and the fit (1e-13): 1e-6 relative.
  const FreeResult f = free_oscillation(section(), model(), mount(), lin, o);
  CHECK(f.Cm_alpha_minus_k2_Cmqdot == Approx(-0.2).epsilon(1e-6));
  CHECK(f.Cmq_plus_Cmalphadot_cV == Approx(-0.5).epsilon(1e-6));
  CHECK(f.wind_on.offset == Approx(f.theta_static_rad).epsilon(1e-6));  // the static equilibrium
  const ForcedResult g = forced_oscillation(section(), model(), mount(), lin, o);
  // Steady state after a 1e-6 transient, demodulated over whole cycles at 100 samples each.
  CHECK(g.Cm_alpha_minus_k2_Cmqdot == Approx(-0.2).epsilon(1e-5));
  CHECK(g.Cmq_plus_Cmalphadot_cV == Approx(-0.5).epsilon(1e-5));
  CHECK(g.phase_deg == Approx(90.0).epsilon(0).margin(0.01));  // forced at the wind-on resonance
}

TEST_CASE("tunnel: a pure delay comes back exactly from the forced procedure", "[tunnel]") {
  // C_m = Cm_alpha theta(t - tau) + Cmq q_hat: in steady state at omega the in-phase stiffness is
  // q S c Cm_alpha cos(omega tau) and the quadrature damping q S c [Cmq c/V - Cm_alpha sin(omega tau)/omega],
  // so (6.38) must return Cm_alpha cos(omega tau) and Cmq - Cm_alpha (V/c) sin(omega tau)/omega.
  // tau = 1.5 c/V (0.18 ms): the lag adds +0.3 to the damping sum (a wrong delay would miss it by
  // far more than the tolerance) and leaves the net damping positive, as a forced test needs.
  const TestSection s = section();
  const double c_over_V = model().length_m / s.V_m_s, tau = 1.5 * c_over_V;
  const DelayedLinearPitchMoment pm(-0.2, -0.5, tau, c_over_V);
  RunOptions o;
  const ForcedResult g = forced_oscillation(s, model(), mount(), pm, o);
  const double w = g.omega_rad_s;
  CAPTURE(w, g.Cm_alpha_minus_k2_Cmqdot, g.Cmq_plus_Cmalphadot_cV);
  // RK4 with the delay on the grid and exact whole-cycle demodulation: 1e-5 relative on the
  // stiffness; the damping is the quadrature part, 1e-2 of the response here (k ~ 8e-3), so the
  // same absolute error is 1e-4 of it.
  CHECK(g.Cm_alpha_minus_k2_Cmqdot == Approx(-0.2 * std::cos(w * tau)).epsilon(1e-5));
  CHECK(g.Cmq_plus_Cmalphadot_cV == Approx(-0.5 + 0.2 * std::sin(w * tau) / (w * c_over_V)).epsilon(1e-4));
  // The lag's first-order expansion is the model's own linearisation; the exact answer differs
  // from it by O((omega tau)^2).
  CHECK(pm.Cmq_plus_Cmalphadot_cV() == Approx(-0.5 + 0.2 * tau / c_over_V).epsilon(1e-14));
}

TEST_CASE("tunnel: off trim the model oscillates about its static equilibrium", "[tunnel]") {
  // C_m = 0.01 - 0.2 theta on a sting neutral at theta = 0: the equilibrium K theta = q S c C_m.
  const LinearPitchMoment lin(0.01, -0.2, -0.5);
  const double qSc = section().q_Pa * model().area_m2 * model().length_m;
  const double ths = static_equilibrium(section(), model(), mount(), lin);
  CHECK(ths == Approx(qSc * 0.01 / (mount().spring_Nm_rad + 0.2 * qSc)).epsilon(1e-12));
  const FreeResult f = free_oscillation(section(), model(), mount(), lin, RunOptions{});
  CHECK(f.theta_static_rad == Approx(ths).epsilon(1e-12));
  CHECK(f.wind_on.offset == Approx(ths).epsilon(1e-6));
  CHECK(f.wind_on.amplitude == Approx(RunOptions{}.amplitude_rad).epsilon(1e-3));  // released A from the equilibrium
}

TEST_CASE("tunnel: the wind-off tare returns the mount", "[tunnel]") {
  const Mount m = mount();
  RunOptions o;
  const double w0 = std::sqrt(m.spring_Nm_rad / m.inertia_kg_m2);
  const Mount id = identify_mount(m, o, 0.8 * w0, 1.2 * w0);
  // Exact in steady state: demodulation over whole cycles, RK4 at 400 steps per period.
  CHECK(id.spring_Nm_rad == Approx(m.spring_Nm_rad).epsilon(1e-6));
  CHECK(id.inertia_kg_m2 == Approx(m.inertia_kg_m2).epsilon(1e-6));
  CHECK(id.damping_Nms_rad == Approx(m.damping_Nms_rad).epsilon(1e-5));
  // The free wind-off run gives the same: omega_n0^2 = K / I, mu0 = -C / (2 I).
  const FreeResult f = free_oscillation(section(), model(), m, LinearPitchMoment(0, -0.2, -0.5), o);
  CHECK(f.wind_off.omega_rad_s * f.wind_off.omega_rad_s + f.wind_off.mu_1_s * f.wind_off.mu_1_s ==
        Approx(m.spring_Nm_rad / m.inertia_kg_m2).epsilon(1e-8));
  CHECK(f.wind_off.mu_1_s == Approx(-m.damping_Nms_rad / (2 * m.inertia_kg_m2)).epsilon(1e-7));
}

TEST_CASE("tunnel: noise averages out within its stated uncertainty", "[tunnel]") {
  const LinearPitchMoment lin(0.0, -0.2, -0.5);
  RunOptions o;
  o.noise_rad = 0.01 * kDeg;
  const int runs = 8;
  double sum = 0, sum2 = 0, s_std = 0;
  for (int i = 0; i < runs; ++i) {
    o.seed = 100 + i;
    const FreeResult f = free_oscillation(section(), model(), mount(), lin, o);
    sum += f.Cmq_plus_Cmalphadot_cV;
    sum2 += f.Cmq_plus_Cmalphadot_cV * f.Cmq_plus_Cmalphadot_cV;
    s_std += f.wind_on.mu_std;
  }
  const double mean = sum / runs, sd = std::sqrt(std::max(0.0, sum2 / runs - mean * mean) * runs / (runs - 1));
  // The fit's stated uncertainty of mu, carried to the derivative by the (6.35) factor, against the
  // scatter over runs (both runs of a pair are noisy: the wind-off fit adds a like share).
  const double factor = 2 * mount().inertia_kg_m2 * section().V_m_s /
                        (section().q_Pa * model().area_m2 * model().length_m * model().length_m);
  const double stated = factor * std::sqrt(2.0) * s_std / runs;
  CAPTURE(mean, sd, stated);
  // The mean of 8 runs lies within 3 standard errors of the noiseless value (a 3-sigma test).
  CHECK(std::abs(mean - -0.5) < 3 * sd / std::sqrt(runs) + 1e-9);
  CHECK(sd > 0.0);
  // The stated uncertainty matches the observed scatter within a factor 2 (8 runs estimate a
  // standard deviation to about 25 %).
  CHECK(stated / sd > 0.5);
  CHECK(stated / sd < 2.0);
}

TEST_CASE("tunnel: the separated-flow model's own linearisation comes back at small amplitude", "[tunnel][ericsson]") {
  const aero::AeroCase c = aero::case_preset("gemini");
  const aero::SplitBody body(geometry::generate_shape("gemini"));
  const aero::AfterbodyModel afterbody = aero::parse_afterbody_model("reattachment:turn_deg=25,q_ratio=0.153219");
  const double am = 14 * kDeg;
  const SeparatedFlowTables t = separated_flow_tables(body, c, afterbody, am, 10 * kDeg, 1 * kDeg);
  const TestSection s = section();
  const SeparatedFlowPitchMoment pm(t, am, s.V_m_s, 0.1, 1.0);
  const double Cma = pm.Cm_alpha(), Cmq = pm.Cmq_plus_Cmalphadot_cV();
  CAPTURE(Cma, Cmq);
  RunOptions o;
  o.amplitude_rad = 1 * kDeg;
  const FreeResult f = free_oscillation(s, model(), mount(), pm, o);
  const ForcedResult g = forced_oscillation(s, model(), mount(), pm, o);
  CAPTURE(f.Cm_alpha_minus_k2_Cmqdot, f.Cmq_plus_Cmalphadot_cV, g.Cm_alpha_minus_k2_Cmqdot, g.Cmq_plus_Cmalphadot_cV, f.k);
  // The forced run at omega against the linearisation's response at that omega, the lag turned by
  // e^{-i omega dt} (linear_response): what is left is the integrator and demodulation (1e-5 of the
  // stiffness, as for the pure delay above) and the amplitude (1 deg; the turned-stream load's
  // curvature, < 1e-4 relative here, measured by the 0.5-to-8-deg sweep of docs/windtunnel.md).
  const LinearResponse at_w = pm.linear_response(g.theta_static_rad, g.omega_rad_s, model().length_m / s.V_m_s);
  CHECK(g.Cm_alpha_minus_k2_Cmqdot == Approx(at_w.in_phase).epsilon(2e-4));
  CHECK(g.Cmq_plus_Cmalphadot_cV == Approx(at_w.quadrature_cV).epsilon(2e-4));
  CHECK(f.Cm_alpha_minus_k2_Cmqdot == Approx(Cma).epsilon(2e-4));
  CHECK(f.Cmq_plus_Cmalphadot_cV == Approx(Cmq).epsilon(2e-4));
  // The direct mode checks the tables: the front panel's C_m is smooth, so the 1-deg linear
  // interpolation errs by h^2/8 |C_m''| ~ 1e-5; the afterbody's C_m is smooth now too (no kink at
  // alpha_N = alpha_S; tests/aero/test_afterbody.cpp), so the bilinear table errs by h^2/8 times its
  // curvature, ~1e-5 as well: 1e-4 for both.
  const TableCheck tc = check_tables(body, c, afterbody, t, 20, 7);
  CAPTURE(tc.max_front_Cm_error, tc.max_afterbody_Cm_error, tc.afterbody_Cm_range);
  CHECK(tc.max_front_Cm_error < 1e-4);
  CHECK(tc.max_afterbody_Cm_error < 1e-4);
  // At 8 deg the model's nonlinearity shows: the departure from the linearisation clearly
  // exceeds the small-amplitude one (the large-amplitude departure, docs/windtunnel.md).
  o.amplitude_rad = 8 * kDeg;
  const FreeResult big = free_oscillation(s, model(), mount(), pm, o);
  CAPTURE(big.Cm_alpha_minus_k2_Cmqdot, big.Cmq_plus_Cmalphadot_cV);
  CHECK(std::abs(big.Cmq_plus_Cmalphadot_cV - Cmq) > 1.5 * std::abs(f.Cmq_plus_Cmalphadot_cV - Cmq));
  CHECK(std::abs(big.Cm_alpha_minus_k2_Cmqdot - Cma) > 10 * std::abs(f.Cm_alpha_minus_k2_Cmqdot - Cma));
}

namespace {
// The tunnel's damping sum against a reference R, with the tolerance the issue asks for, derived
// from the test itself: the k^2 part (the linearisation at the test's omega against omega -> 0,
// computed from the model), the amplitude part (a symmetric nonlinearity moves a describing-function
// measurement by ~kappa A^2, so the departure at A is (m(2A) - m(A)) / 3), the fit's stated
// uncertainty, and the reference's own uncertainty.
struct OnePath {
  double free, forced, tol;
};
OnePath tunnel_sum(const TestSection& s, const ModelScale& ms, const Mount& mt, const PitchMoment& pm, double amp,
                   double reference_error) {
  RunOptions o;
  o.amplitude_rad = amp;
  const FreeResult f1 = free_oscillation(s, ms, mt, pm, o);
  const ForcedResult g1 = forced_oscillation(s, ms, mt, pm, o);
  o.amplitude_rad = 2 * amp;
  const FreeResult f2 = free_oscillation(s, ms, mt, pm, o);
  const ForcedResult g2 = forced_oscillation(s, ms, mt, pm, o);
  const double c_over_V = ms.length_m / s.V_m_s;
  const double k2_part = std::abs(pm.linear_response(f1.theta_static_rad, f1.wind_on.omega_rad_s, c_over_V).quadrature_cV -
                                  pm.Cmq_plus_Cmalphadot_cV(f1.theta_static_rad));
  const double amp_part = std::max(std::abs(f2.Cmq_plus_Cmalphadot_cV - f1.Cmq_plus_Cmalphadot_cV),
                                   std::abs(g2.Cmq_plus_Cmalphadot_cV - g1.Cmq_plus_Cmalphadot_cV)) / 3;
  // The fit's standard error of mu, through (6.35): (2 I V / (q S c^2)) mu_std.
  const double fit_part = 2 * mt.inertia_kg_m2 * s.V_m_s / (s.q_Pa * ms.area_m2 * ms.length_m * ms.length_m) *
                          std::hypot(f1.wind_on.mu_std, f1.wind_off.mu_std);
  // The integrator's and demodulation's floor, 1e-4 of the quadrature (the pure-delay test above).
  const double floor = 1e-4 * std::abs(pm.Cmq_plus_Cmalphadot_cV(f1.theta_static_rad));
  return {f1.Cmq_plus_Cmalphadot_cV, g1.Cmq_plus_Cmalphadot_cV, k2_part + amp_part + fit_part + floor + reference_error};
}
}  // namespace

TEST_CASE("tunnel: the model rests at the statics' trim and measures derivs' damping sum", "[tunnel][ericsson]") {
  // The calibrated Gemini at M 6 in the tunnel of the main job (1/10 model, 13 Hz sting). Its tables
  // hold the afterbody's whole C_m about the CG, so with the spring neutral at the trim of
  // find_model_trim the model rests there; and free and forced runs at 0.5 deg return the damping
  // sum of damping_derivatives at that trim within the derived tolerance (the 2 % at most).
  aero::AeroCase c = aero::case_preset("gemini");
  c.flow.mach = 6;
  const aero::SplitBody body(geometry::generate_shape("gemini"));
  const aero::AfterbodyModel afterbody = aero::parse_afterbody_model("reattachment:turn_deg=25,q_ratio=0.153219");
  const auto trim = aero::find_model_trim(body, c.flow, afterbody, c.ref);
  REQUIRE(trim);
  const TestSection s = section();
  const SeparatedFlowTables t = separated_flow_tables(body, c, afterbody, trim->alpha_rad, 4 * kDeg, 0.5 * kDeg);
  const SeparatedFlowPitchMoment pm(t, trim->alpha_rad, s.V_m_s, 0.1, 1.0);
  const double theta_s = static_equilibrium(s, model(), mount(), pm);
  CAPTURE(trim->alpha_rad / kDeg, theta_s / kDeg);
  CHECK(std::abs(theta_s) < 0.01 * kDeg);  // the 0.01 deg (the tables hold the trim at a node)

  const aero::DampingDerivatives d = aero::damping_derivatives(body, trim->alpha_rad, c, afterbody);
  const OnePath p = tunnel_sum(s, model(), mount(), pm, 0.5 * kDeg, d.Cmq_plus_Cmalphadot_error_cV);
  CAPTURE(d.Cmq_plus_Cmalphadot_cV(), d.Cmq_plus_Cmalphadot_error_cV, p.free, p.forced, p.tol);
  CHECK(p.tol < 0.02 * std::abs(d.Cmq_plus_Cmalphadot_cV()));
  CHECK(p.free == Approx(d.Cmq_plus_Cmalphadot_cV()).epsilon(0).margin(p.tol));
  CHECK(p.forced == Approx(d.Cmq_plus_Cmalphadot_cV()).epsilon(0).margin(p.tol));
}

TEST_CASE("tunnel: a manufactured afterbody's closed-form lag derivatives come back from both procedures",
          "[tunnel][ericsson]") {
  // Identity 2 of tests/reference/dynamic_references.hpp through the time domain: C_S linear in
  // alpha_S and alpha_N at a fixed x_S, a strong front-panel dependence (b = 0.4 /rad) far aft
  // (x_S = -2.5 m), so the lag's C_m_alphadot (+1.2) outweighs all damping and the sum is positive:
  // the free model diverges slowly, the forced one needs mechanical damping. The reference is the
  // closed forms of both parts: the heat shield's sphere-centre plunge (identity 1) within its
  // faceting error, and the afterbody's hand-derived lag derivatives.
  aero::AeroCase c = aero::case_preset("gemini");
  c.flow.mach = 6;
  const aero::SplitBody body(geometry::generate_shape("gemini"));
  const test_reference::LinearAfterbody lin = test_reference::gemini_linear_afterbody();
  const aero::AfterbodyModel afterbody = lin.model(0.0, 30 * kDeg);
  const TestSection s = section();
  const SeparatedFlowTables t = separated_flow_tables(body, c, afterbody, lin.alpha0_rad, 4 * kDeg, 0.5 * kDeg);
  Mount mt = mount();
  mt.damping_Nms_rad = 0.05;  // above the aerodynamic undamping, 7e-3 N m s/rad
  for (double vbar : {1.0, 0.5}) {
    const SeparatedFlowPitchMoment pm(t, lin.alpha0_rad, s.V_m_s, 0.1, vbar);
    const double theta_s = static_equilibrium(s, model(), mt, pm);
    const auto x = test_reference::linear_afterbody_derivatives(lin, c.ref, test_reference::gemini_x_N_m(), vbar);
    const auto cap = test_reference::spherical_cap_rate(aero::cp_max(c.flow), test_reference::kGeminiRn,
                                                        test_reference::kGeminiRb, lin.alpha0_rad + theta_s,
                                                        c.ref.point_B, c.ref.area_m2, c.ref.length_m);
    const double exact = cap.Cm_q + x.Cmq_cV + x.Cmalphadot_cV;
    const double cap_error = test_reference::kCapRateTol * test_reference::faceting(180) * std::abs(cap.Cm_q);
    const OnePath p = tunnel_sum(s, model(), mt, pm, 0.5 * kDeg, cap_error);
    CAPTURE(vbar, theta_s / kDeg, exact, x.Cmalphadot_cV, p.free, p.forced, p.tol);
    CHECK(exact > 0.0);  // undamped: the lag wins
    CHECK(p.tol < 0.02 * std::abs(exact));
    CHECK(p.free == Approx(exact).epsilon(0).margin(p.tol));
    CHECK(p.forced == Approx(exact).epsilon(0).margin(p.tol));
  }
}

TEST_CASE("tunnel: the linearisation does not depend on where the trim falls in a table cell", "[tunnel][ericsson]") {
  // The same absolute attitude (14.2 deg) at four places in a 0.5-deg cell: tables centred at
  // 14.2 deg less 0, 1/4, 1/2 and 3/4 of a cell. The bilinear table's slope at a point is a mix of
  // the two neighbouring cells' secants, which for a smooth load differ by h |C_m''| ~ 0.0087 x 0.05
  // = 4e-4 /rad; the kinked tables of the first design moved the linearisation by 1.7 % (-0.2344 at
  // 0.25-deg steps against -0.2306 at 0.5 deg). Bounds: 1e-3 /rad on C_m_alpha and on the sum.
  constexpr double kCellTol = 1e-3;
  aero::AeroCase c = aero::case_preset("gemini");
  c.flow.mach = 6;
  const aero::SplitBody body(geometry::generate_shape("gemini"));
  const aero::AfterbodyModel afterbody = aero::parse_afterbody_model("reattachment:turn_deg=25,q_ratio=0.153219");
  const double target = 14.2 * kDeg, h = 0.5 * kDeg;
  std::vector<double> cma, cmq;
  for (double f : {0.0, 0.25, 0.5, 0.75}) {
    const double am = target - f * h;
    const SeparatedFlowTables t = separated_flow_tables(body, c, afterbody, am, 2 * kDeg, h);
    const SeparatedFlowPitchMoment pm(t, am, section().V_m_s, 0.1, 1.0);
    cma.push_back(pm.Cm_alpha(target - am));
    cmq.push_back(pm.Cmq_plus_Cmalphadot_cV(target - am));
  }
  const auto [a0, a1] = std::minmax_element(cma.begin(), cma.end());
  const auto [q0, q1] = std::minmax_element(cmq.begin(), cmq.end());
  CAPTURE(cma[0], cma[1], cma[2], cma[3], cmq[0], cmq[1], cmq[2], cmq[3]);
  CHECK(*a1 - *a0 < kCellTol);
  CHECK(*q1 - *q0 < kCellTol);
}

TEST_CASE("tunnel: bad input", "[tunnel]") {
  const LinearPitchMoment lin(0.0, -0.2, -0.5);
  RunOptions o;
  Mount m = mount();
  m.spring_Nm_rad = -1;
  CHECK_THROWS_AS(free_oscillation(section(), model(), m, lin, o), InputError);
  m = mount();
  m.inertia_kg_m2 = 0;
  CHECK_THROWS_AS(free_oscillation(section(), model(), m, lin, o), InputError);
  // A forcing frequency beyond the sampling's Nyquist limit.
  RunOptions fast = o;
  fast.sample_rate_hz = 10;
  fast.forcing_omega_rad_s = 2 * std::numbers::pi * 8;
  CHECK_THROWS_WITH(forced_oscillation(section(), model(), mount(), lin, fast), Catch::Contains("Nyquist"));
  // Negative net damping: the forced test is refused, with the remedy.
  const LinearPitchMoment undamped(0.0, -0.2, +20.0);
  CHECK_THROWS_WITH(forced_oscillation(section(), model(), mount(), undamped, o), Catch::Contains("add mechanical damping"));
}
