// The pitching motion along the entry (TR-651 sec. 6.3; docs/pitch.md):
// the report's constants (6.15)-(6.24), the corrected sign of (6.8) against the integrated
// equations, the time-varying frequency (6.22) against its asymptotic solution (6.23), the
// linear model against the nonlinear one, the control laws, the energy check, bad input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "capsule/common/angles.hpp"
#include "capsule/aero/damping.hpp"
#include "capsule/aero/table.hpp"
#include "capsule/dynamics/aero_tables.hpp"
#include "capsule/dynamics/atmosphere.hpp"
#include "capsule/dynamics/pitch.hpp"
#include "capsule/dynamics/pitch_analysis.hpp"
#include "capsule/common/error.hpp"
#include "../input_error_flag.hpp"
#include "../support/gemini_entry.hpp"

using capsule::kDeg;
using namespace capsule::dynamics;
using capsule::kPi;
namespace aero = capsule::aero;

namespace {


// Report values of sec. 6.3 at maximum q: q = 20 000 Pa, rho = 3.68e-3 kg/m^3 (the
// density implied by zeta = 4.45e-3; docs/tr651.md), V = sqrt(2 q / rho).
constexpr double kMaxQ_Pa = 20000.0;
constexpr double kRhoMaxQ = 3.68e-3;
const double kVMaxQ = std::sqrt(2 * kMaxQ_Pa / kRhoMaxQ);

PitchDerivatives undamped() {
  PitchDerivatives d;  // C_m_alpha -0.2, no lift slope, no rate derivatives
  d.CL_alpha = 0.0;
  return d;
}

FlightPath constant_path(double q, double V, double duration) {
  return FlightPath::constant(FlightPoint{40e3, V, q, 2 * q / (V * V), 8.0}, duration);
}

std::function<PitchDerivatives(double)> constant(const PitchDerivatives& d) {
  return [d](double) { return d; };
}

// The peaks of |theta-dot| over [t0, t1].
double peak_rate(const PitchRun& r, double t0, double t1) {
  double m = 0;
  for (const PitchSample& s : r.history)
    if (s.time_s >= t0 && s.time_s <= t1) m = std::max(m, std::abs(s.pitch_rate_rad_s));
  return m;
}

}  // namespace

TEST_CASE("pitch: the report's constants (6.15) and (6.16) with I_y = m c^2", "[pitch][report]") {
  const PitchVehicle v;  // m 2178 kg, S 4.1043, c 1.143, I_y = m c^2
  CHECK(v.Iy_kg_m2 == Approx(2845).epsilon(0).margin(0.5));  // printed 2845
  const PitchDerivatives d = report_gemini_derivatives(v);
  // Constants to 1e-3 relative (the tolerance for the printed 4-digit constants).
  CHECK(frequency_constant(v, d) == Approx(1.816e-2).epsilon(1e-3));
  CHECK(damping_constant(v, d) == Approx(0.07338).epsilon(1e-3));
  // Rounded figures to their printed digits (half a unit of the last one).
  CHECK(natural_frequency_rad_s(v, d, kMaxQ_Pa) == Approx(2.568).epsilon(0).margin(5e-4));
  // At 360 s the text truncates: 1.816e-2 sqrt(6000) = 1.4067 is printed 1.406 (one unit).
  CHECK(natural_frequency_rad_s(v, d, 6000.0) == Approx(1.406).epsilon(0).margin(1e-3));
  CHECK(damping_ratio(v, d, kMaxQ_Pa, kVMaxQ) == Approx(4.45e-3).epsilon(0).margin(5e-6));
  CHECK(damping_constant(v, d) * std::sqrt(9.2e-2) == Approx(2.23e-2).epsilon(0).margin(5e-5));
  CHECK(damping_constant(v, d) * std::sqrt(1e-2) == Approx(7.338e-3).epsilon(0).margin(5e-7));
  // The same zeta through the coefficients k2, k3, a at any (q, V): (6.16) holds for every V.
  for (double V : {500.0, 3300.0, 7000.0}) {
    const double q = 0.5 * kRhoMaxQ * V * V;
    CHECK(damping_ratio(v, d, q, V) == Approx(damping_constant(v, d) * std::sqrt(kRhoMaxQ)).epsilon(1e-12));
  }
  // (6.21): 2 zeta omega_n = 0.2665e-2 sqrt(rho q), omega_n^2 = 3.298e-4 q (1e-3 relative).
  CHECK(two_zeta_omega_n_per_s(v, d, kMaxQ_Pa, kVMaxQ) / std::sqrt(kRhoMaxQ * kMaxQ_Pa) == Approx(0.2665e-2).epsilon(1e-3));
  CHECK(std::pow(natural_frequency_rad_s(v, d, kMaxQ_Pa), 2) / kMaxQ_Pa == Approx(3.298e-4).epsilon(1e-3));
  // (6.20)'s check: c1 = -0.0160 1/s at maximum q with V ~ 3300 m/s (printed digits).
  CHECK(pitch_coefficients(v, d, kMaxQ_Pa, 3300.0).a == Approx(-0.0160).epsilon(0).margin(5e-5));
}

TEST_CASE("pitch: the corrected damping needs C_mq + C_malphadot = -3.4 for the report's bracket", "[pitch][report]") {
  const PitchVehicle v;
  const PitchDerivatives d = report_gemini_derivatives(v);
  // The report's bracket -2 is the damping 2 zeta omega_n = 2 S q/(m V); with the corrected
  // sign C_L_alpha - (m c^2/I_y)(C_mq + C_malphadot) = +2 with C_L_alpha = -1.4.
  CHECK(d.Cmq_cV + d.Cmalphadot_cV == Approx(-3.4).epsilon(1e-12));
  CHECK(two_zeta_omega_n_per_s(v, d, kMaxQ_Pa, kVMaxQ) == Approx(2 * v.ref_area_m2 * kMaxQ_Pa / (v.mass_kg * kVMaxQ)).epsilon(1e-12));
  // Stability margin of (6.12' corrected): C_mq + C_malphadot < +(I_y/(m c^2)) C_L_alpha = -1.4.
  PitchDerivatives marginal = d;
  marginal.Cmq_cV = -1.4;
  CHECK(std::abs(damping_ratio(v, marginal, kMaxQ_Pa, kVMaxQ)) < 1e-15);
}

TEST_CASE("pitch: the control ratios of the text, (6.17)-(6.19)", "[pitch][report][control]") {
  const PitchVehicle v;
  const PitchDerivatives d = report_gemini_derivatives(v);
  const double w = natural_frequency_rad_s(v, d, kMaxQ_Pa);
  const double z = damping_ratio(v, d, kMaxQ_Pa, kVMaxQ);
  // Printed 6.596 = (1.816e-2)^2 q from the rounded constant; the constant's rounding (2.8e-4
  // relative, doubled by the square) allows 3.7e-3.
  CHECK(w * w == Approx(6.596).epsilon(0).margin(3.7e-3));
  // 2 zeta omega_n: the text prints 2.284e-2; ours is 2.2864e-2 (0.1 %).
  CHECK(2 * z * w == Approx(2.284e-2).epsilon(2e-3));
  // "a gain about 300 times (288.8) larger": printed digit 3e2; 288.8 to the 0.2 % the rounding
  // of 2 zeta omega_n above allows.
  const double gain_ratio = w * w / (2 * z * w);
  CHECK(std::round(gain_ratio / 100) == 3);
  CHECK(gain_ratio == Approx(288.8).epsilon(2e-3));
  // "The torque ratio is at least about 100 (112)": gain ratio / omega_n.
  CHECK(gain_ratio / w == Approx(112).epsilon(0).margin(0.5));
  // zeta_bar = 0.1: K1/I_y = 2 zeta_bar omega_bar ~ 0.514 1/s; exactly, less 2 zeta omega_n, 0.491.
  const double K1_I = 2 * 0.1 * w;
  CHECK(K1_I == Approx(0.514).epsilon(0).margin(5e-4));
  CHECK(K1_I - 2 * z * w == Approx(0.491).epsilon(0).margin(5e-4));
  CHECK(closed_loop(w, z, 0.0, K1_I - 2 * z * w).zeta == Approx(0.1).epsilon(1e-12));
  // The same gain as K0 moves omega_bar by only 3.8 %.
  const double change = closed_loop(w, z, K1_I, 0.0).omega_n_rad_s / w - 1;
  CHECK(change * 100 == Approx(3.8).epsilon(0).margin(0.05));
}

TEST_CASE("pitch: the equivalent damping (6.24) of the corrected 280-360 s fit", "[pitch][report]") {
  const PitchVehicle v;
  const PitchDerivatives d = report_gemini_derivatives(v);
  // sqrt(q) = 139.6 - 0.627 t gives omega_n = 2.535 - 0.01139 t through (6.15) (printed digits).
  CHECK(frequency_constant(v, d) * 139.6 == Approx(2.535).epsilon(0).margin(5e-4));
  CHECK(frequency_constant(v, d) * 0.627 == Approx(0.01139).epsilon(0).margin(5e-6));
  CHECK(equivalent_damping_ratio(2.535, -0.01139) == Approx(-8.862e-4).epsilon(1e-3));
  // The fit of a run's omega_n(t) recovers a straight line exactly (least squares on a line).
  std::vector<PitchSample> h;
  for (int i = 0; i <= 800; ++i) {
    PitchSample s;
    s.time_s = 280 + 0.1 * i;
    s.omega_n_rad_s = 2.535 - 0.01139 * (s.time_s - 280);
    h.push_back(s);
  }
  const auto fit = fit_frequency(h, 280, 360);
  REQUIRE(fit);
  CHECK(fit->omega_rad_s == Approx(2.535).epsilon(1e-12));
  CHECK(fit->slope_rad_s2 == Approx(-0.01139).epsilon(1e-10));
  CHECK(fit->zeta_eq == Approx(-8.862e-4).epsilon(1e-3));
}

TEST_CASE("pitch: the time-varying frequency (6.22) integrated against (6.23) and the slowly-varying envelope",
          "[pitch][6.22]") {
  // Delta alpha-ddot + (omega + s t)^2 Delta alpha = 0, Delta alpha(0) = A, with the
  // report's Gemini numbers omega = 2.535, s = eps omega_0 = -0.01139: q(t) = (omega + s t)^2 / K^2 with
  // K the (6.15) constant, no lift slope, no rate damping.
  const PitchVehicle v;
  const PitchDerivatives d = undamped();
  const double K = frequency_constant(v, d), w0 = 2.535, s = -0.01139, A = 2 * kDeg, T = 60.0;
  FlightPath path;
  path.end_s = T;
  path.at = [=](double t) {
    const double w = w0 + s * t;
    return FlightPoint{40e3, 3300.0, w * w / (K * K), 1e-2, 8.0};
  };
  PitchOptions o;
  o.relative_tolerance = 1e-11;
  o.absolute_tolerance = 1e-14;
  o.output_interval_s = 0.005;
  const PitchRun r = simulate_linear_pitch(path, v, constant(d), A, ControlLaw{}, o);
  // The time series against (6.23) for t <= 20 s: (6.23) is first order in eps t; its error is
  // (3/8)(s t/omega)^2 A in amplitude (the next term of (1 + s t/omega)^(-1/2)), 0.3 % of A at
  // 20 s, plus the initial-condition mismatch of order s/omega^2 = 1.8e-3: bound 1e-2 A.
  double worst = 0;
  for (const PitchSample& p : r.history)
    if (p.time_s <= 20) worst = std::max(worst, std::abs(p.delta_alpha_rad - asymptotic_solution_623(A, w0, s, p.time_s)));
  CHECK(worst < 1e-2 * A);
  // The envelope of the extrema against (6.23)'s envelope up to 40 s. (6.23) truncates
  // (1 + x)^(-1/2), x = s t/omega, after the linear term; the Lagrange remainder bounds the rest
  // by (3/8) x^2 / (1 - |x|)^(5/2) (1.9 % at 40 s), plus the 1.8e-3 mismatch.
  const auto ext = extrema(r.history);
  REQUIRE(ext.size() > 40);
  for (const Extremum& e : ext) {
    if (e.time_s > 40) break;
    const double x = s * e.time_s / w0;
    CAPTURE(e.time_s);
    CHECK(std::abs(e.delta_alpha_rad) == Approx(A * (1 - x / 2)).epsilon(0).margin(A * (0.375 * x * x / std::pow(1 - std::abs(x), 2.5) + 2e-3)));
  }
  // Over the whole minute against the slowly-varying (WKB) envelope A sqrt(omega/omega(t)),
  // whose error is of order s/omega^2 = 1.8e-3: 3e-3 relative.
  for (const Extremum& e : ext)
    CHECK(std::abs(e.delta_alpha_rad) == Approx(A * std::sqrt(w0 / (w0 + s * e.time_s))).epsilon(3e-3));
  // The amplitude grows: zeta_eq = s/(2 omega^2) < 0, and the amplitude's logarithmic rate at
  // t = 0 is -zeta_eq omega (6.24): compare over the first 10 s (rate varies by 1 %).
  const auto env = amplitude_envelope(ext);
  const double a10 = amplitude_at(env, 10.0, 0.0, A);
  CHECK(std::log(a10 / A) / 10.0 == Approx(-equivalent_damping_ratio(w0, s) * w0).epsilon(0.03));
  // The extrema's times: the phase int omega dt = omega t + s t^2/2 equals k pi there (WKB
  // phase; error of order s/omega^2 rad, i.e. 2e-3/omega s).
  for (std::size_t k = 0; k < ext.size(); ++k) {
    const double t = ext[k].time_s;
    CHECK(w0 * t + 0.5 * s * t * t == Approx((k + 1) * kPi).epsilon(0).margin(3e-3));
  }
}

TEST_CASE("pitch: energy check, no damping and constant q keep the amplitude", "[pitch][energy]") {
  const PitchVehicle v;
  const double A = 3 * kDeg;
  PitchOptions o;
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = 1e-13;
  const PitchRun r = simulate_linear_pitch(constant_path(kMaxQ_Pa, kVMaxQ, 120.0), v, constant(undamped()), A,
                                           ControlLaw{}, o);
  const auto ext = extrema(r.history);
  REQUIRE(ext.size() > 90);  // 120 s at 2.568 rad/s: 49 periods, 98 extrema
  // The integrator's tolerance 1e-10 per step over ~1e4 steps: drift below 1e-6 relative.
  for (const Extremum& e : ext) CHECK(std::abs(e.delta_alpha_rad) == Approx(A).epsilon(1e-6));
  // and the frequency is (6.13)'s to the same order.
  for (const AmplitudePoint& f : measured_frequency(ext))
    CHECK(f.amplitude_rad == Approx(natural_frequency_rad_s(v, undamped(), kMaxQ_Pa)).epsilon(1e-6));
}

TEST_CASE("pitch: at constant q the amplitude decays at zeta omega_n of the corrected (6.14)", "[pitch][report]") {
  const PitchVehicle v;
  PitchOptions o;
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = 1e-13;
  const double A = 3 * kDeg, T = 200.0;
  // The report's derivatives (damped), and the lift slope alone (undamped by C_mq = 0: the
  // corrected sign makes a negative C_L_alpha destabilising, the printed sign would damp).
  PitchDerivatives lift_only;
  lift_only.Cmq_cV = 0;
  for (const PitchDerivatives& d : {report_gemini_derivatives(v), lift_only}) {
    const PitchRun r = simulate_linear_pitch(constant_path(kMaxQ_Pa, kVMaxQ, T), v, constant(d), A, ControlLaw{}, o);
    const auto env = amplitude_envelope(extrema(r.history));
    const double rate = std::log(amplitude_at(env, 150.0, 0, A) / amplitude_at(env, 50.0, 0, A)) / 100.0;
    const double expected = -0.5 * two_zeta_omega_n_per_s(v, d, kMaxQ_Pa, kVMaxQ);
    CAPTURE(d.Cmq_cV, rate, expected);
    // With constant coefficients the reduced (6.10 corrected) is exact for the unreduced system's
    // pitching pair; what remains is the envelope's half-swing estimate of a decaying cosine,
    // of order (zeta omega_n dt_half)^2 ~ 1e-5 (measured 1e-5): 1e-4.
    CHECK(rate == Approx(expected).epsilon(1e-4));
  }
  CHECK(-0.5 * two_zeta_omega_n_per_s(v, lift_only, kMaxQ_Pa, kVMaxQ) > 0);  // grows
}

TEST_CASE("pitch: attitude and rate feedback against (6.18)-(6.19)", "[pitch][control]") {
  const PitchVehicle v;
  const PitchDerivatives d = report_gemini_derivatives(v);
  const double w = natural_frequency_rad_s(v, d, kMaxQ_Pa), z = damping_ratio(v, d, kMaxQ_Pa, kVMaxQ);
  const double K = 0.514 * v.Iy_kg_m2;  // the text's gain for zeta_bar ~ 0.1
  PitchOptions o;
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = 1e-13;
  o.output_interval_s = 0.005;
  for (double K0 : {0.0, K}) {
    ControlLaw c;
    c.kind = ControlLaw::Kind::pd;
    c.K0_Nm_per_rad = K0;
    c.K1_Nms_per_rad = K;
    const PitchRun r = simulate_linear_pitch(constant_path(kMaxQ_Pa, kVMaxQ, 20.0), v, constant(d), 5 * kDeg, c, o);
    const auto ext = extrema(r.history);
    REQUIRE(ext.size() > 6);
    const ClosedLoop cl = closed_loop(w, z, K0 / v.Iy_kg_m2, K / v.Iy_kg_m2);
    // Damped frequency omega sqrt(1 - zeta^2) from the period of the extrema. (6.18) leaves out
    // the rate feedback's a K1/I_y in the stiffness (theta-dot = Delta alpha-dot + a Delta alpha):
    // |a| K1/I_y / omega_n^2 = 1.2e-3 in omega^2, 6e-4 in omega (measured 6.1e-4 and 6.8e-4).
    const double wd = measured_frequency(ext)[1].amplitude_rad;
    const double stiffness_term = std::abs(pitch_coefficients(v, d, kMaxQ_Pa, kVMaxQ).a) * K / v.Iy_kg_m2 /
                                  (cl.omega_n_rad_s * cl.omega_n_rad_s);
    CHECK(wd == Approx(cl.omega_n_rad_s * std::sqrt(1 - cl.zeta * cl.zeta)).epsilon(0.5 * stiffness_term + 2e-4));
    // The decay between the second and sixth extrema: exp(-zeta omega_n dt). (6.19) is the
    // second-order pair of a third-order loop; with K0 > 0 the attitude loop's real pole takes
    // part of the damping (measured 1.8e-3 relative; 2e-7 without K0): 4e-3.
    const double ratio = std::abs(ext[5].delta_alpha_rad / ext[1].delta_alpha_rad);
    const double decay = -std::log(ratio) / (ext[5].time_s - ext[1].time_s);
    CHECK(decay == Approx(cl.zeta * cl.omega_n_rad_s).epsilon(4e-3));
    CHECK(r.thruster_angular_impulse_Nms > 0);
  }
}

TEST_CASE("pitch: the rate deadband leaves a residual rate near the deadband", "[pitch][control]") {
  // Undamped aerodynamics at constant q: only the thrusters remove energy, in pulses while
  // |theta-dot| > deadband; the motion settles where the peak rate just stays inside it.
  const PitchVehicle v;
  for (double db_deg : {0.5, 4.0}) {
    const ControlLaw c = parse_control("rate-deadband:" + std::to_string(db_deg) + ":200");
    const PitchRun r = simulate_linear_pitch(constant_path(kMaxQ_Pa, kVMaxQ, 200.0), v, constant(undamped()), 5 * kDeg, c);
    const double peak = peak_rate(r, 150.0, 200.0);
    CAPTURE(db_deg, peak / kDeg);
    // A pulse ends within one sampling period of the crossing: one period of torque changes the
    // rate by (T/I_y) x period = 0.040 deg/s, so the last pulses can leave the peak rate at most
    // two of those (0.081 deg/s) below the deadband, and the sampling lets it exceed the
    // deadband by as much before a pulse starts.
    const double slack = 2 * c.torque_Nm / v.Iy_kg_m2 * c.period_s;
    CHECK(peak <= c.deadband_rad_s + slack);
    CHECK(peak >= c.deadband_rad_s - slack);
    // The on-time counted a second way: the history's samples (every 0.02 s) with the thrusters
    // on, times the interval; each pulse edge can be off by one interval.
    std::size_t on = 0, edges = 0;
    for (std::size_t i = 0; i < r.history.size(); ++i) {
      on += r.history[i].control_torque_Nm != 0;
      if (i > 0) edges += (r.history[i].control_torque_Nm != 0) != (r.history[i - 1].control_torque_Nm != 0);
    }
    const double dt = PitchOptions{}.output_interval_s;
    CHECK(r.thruster_on_time_s > 0);
    CHECK(r.thruster_on_time_s == Approx(on * dt).epsilon(0).margin((edges + 1) * dt));
  }
}

namespace {

// A capsule with exactly linear aerodynamics about a 15 deg trim, constant in Mach:
// C_m = C_m_alpha (alpha - 15 deg), C_L = C_L0 + C_L_alpha (alpha - 15 deg), C_D = 1.55, as
// C_A, C_N on a 0.5 deg grid (the rotation makes C_A, C_N slightly curved; the grid's
// interpolation error in C_L is below 1e-5), and C_mq = -0.3.
struct Synthetic {
  static constexpr double kTrim = 15 * kDeg, kCmAlpha = -0.2, kCLAlpha = -1.4, kCL0 = -0.3, kCD = 1.55, kCmq = -0.3;
  aero::AeroTable statics;
  aero::DampingTable damping;
  Synthetic() : statics(make_statics()), damping(make_damping()) {}
  static aero::Reference ref() {
    aero::Reference r;
    r.area_m2 = 4.1043;
    r.length_m = 1.143;
    return r;
  }
  static aero::AeroTable make_statics() {
    std::vector<double> alpha;
    for (int i = -20; i <= 80; ++i) alpha.push_back(0.5 * i * kDeg);
    aero::AeroTable t({1.2, 40.0}, alpha, {0.0}, ref(), {});
    for (std::size_t im = 0; im < 2; ++im)
      for (std::size_t ia = 0; ia < alpha.size(); ++ia) {
        const double a = alpha[ia], CL = kCL0 + kCLAlpha * (a - kTrim), CD = kCD;
        t.at(im, ia, 0, 0, aero::Coef::CA) = CD * std::cos(a) - CL * std::sin(a);
        t.at(im, ia, 0, 0, aero::Coef::CN) = CL * std::cos(a) + CD * std::sin(a);
        t.at(im, ia, 0, 0, aero::Coef::Cm) = kCmAlpha * (a - kTrim);
        t.at(im, ia, 0, 0, aero::Coef::CL) = CL;
        t.at(im, ia, 0, 0, aero::Coef::CD) = CD;
      }
    return t;
  }
  static aero::DampingTable make_damping() {
    std::vector<aero::DampingRow> rows;
    for (double m : {1.2, 40.0}) rows.push_back({m, kTrim, kCLAlpha, kCmAlpha, kCmq, 0.0});
    return aero::DampingTable(rows, ref(), "synthetic");
  }
};

// The synthetic capsule's tables flown by the default vehicle from the Gemini XII entry state
// through an atmosphere of type Atm.
template <typename Atm>
struct SyntheticEntry {
  Synthetic s;
  PitchTables tables{s.statics, s.damping};
  PitchVehicle v;
  Atm atm;
  EntryOptions entry = capsule::test::entry_options(atm);
  PlanarState s0 = gemini_xii_entry_state();
};

}  // namespace

TEST_CASE("pitch: the tables' local derivatives are the synthetic capsule's", "[pitch][tables]") {
  const Synthetic s;
  const PitchTables t(s.statics, s.damping);
  const auto d = t.derivatives(10.0);
  REQUIRE(d);
  // Exact for C_m (linear on the grid); C_L through C_A, C_N rotated at the exact alpha: the
  // grid's curvature error (0.5 deg)^2/8 x |C| ~ 1e-5 per cell.
  CHECK(d->alpha_trim_rad == Approx(Synthetic::kTrim).epsilon(1e-12));
  CHECK(d->Cm_alpha == Approx(Synthetic::kCmAlpha).epsilon(1e-12));
  CHECK(d->CL_alpha == Approx(Synthetic::kCLAlpha).epsilon(1e-4));
  CHECK(d->Cmq_cV == Approx(Synthetic::kCmq).epsilon(1e-12));
  bool cm = false, ca = false;
  const auto x = t.at(0.8, 0.0, &cm, &ca);
  CHECK(cm);
  CHECK_FALSE(ca);
  CHECK(x.CD == Approx(Synthetic::kCD).epsilon(1e-5));
  // No stable trim (C_m positive everywhere) gives none.
  aero::AeroTable bad = Synthetic::make_statics();
  for (std::size_t im = 0; im < 2; ++im)
    for (std::size_t ia = 0; ia < bad.alpha_rad().size(); ++ia) bad.at(im, ia, 0, 0, aero::Coef::Cm) = 0.1;
  CHECK_FALSE(PitchTables(bad, s.damping).derivatives(10.0));
  // A table without beta = 0 is refused.
  aero::AeroTable side({2.0}, {0.0, 0.1}, {0.1, 0.2}, Synthetic::ref(), {});
  CHECK_THROWS_AS(PitchTables(side, s.damping), capsule::InputError);
}

TEST_CASE("pitch: linear and nonlinear models agree at small amplitude", "[pitch][nonlinear]") {
  const SyntheticEntry<ExponentialAtmosphere> f;
  BankProgram bank;
  bank.roll_start_s = 1e9;  // lift up to the end
  const double A = 0.5 * kDeg;
  PitchOptions o;
  o.output_interval_s = 0.01;
  const PitchRun nl = simulate_nonlinear_pitch(f.s0, f.v, f.tables, bank, A, ControlLaw{}, f.entry, o);
  const TabulatedAerodynamics trimmed = trimmed_aerodynamics(trimmed_rows(f.s.statics, f.v.mass_kg));
  const EntryResult path = entry_trajectory(f.s0, trimmed, bank, f.entry);
  const auto d = f.tables.derivatives(10.0);
  REQUIRE(d);
  const PitchRun lin = simulate_linear_pitch(FlightPath::from_entry(path), f.v, constant(*d), A, ControlLaw{}, o);
  REQUIRE(nl.reached_end);
  // Lift up throughout (no roll: the roll makes the gravity turn a forcing at the roll frequency
  // that the linear model, which drops g cos(Gamma) Delta Gamma / V, does not have).
  // The trajectories: the nonlinear one flies the trim it oscillates about (0.5 deg swings
  // change C_L by 1.2 % and average out to second order, 1e-4): end time and max q within 0.1 %.
  CHECK(nl.final.time_s == Approx(lin.final.time_s).epsilon(1e-3));
  auto max_q = [](const PitchRun& r) {
    double m = 0;
    for (const PitchSample& p : r.history) m = std::max(m, p.dynamic_pressure_Pa);
    return m;
  };
  CHECK(max_q(nl) == Approx(max_q(lin)).epsilon(1e-3));
  // The frequency measured from the extrema, and the envelope, from 100 s to 300 s: the linear
  // model drops the gravity term g cos(Gamma) Delta Gamma / V of (6.7) and takes q(t) from the
  // trimmed path; g cos(Gamma)/V is below 3e-3 1/s against omega_n > 0.5 rad/s from 100 s, so
  // omega_n moves by less than 5e-4 relative and the envelope (the integral of the damping
  // over the run) by less than 2e-3 (measured 4e-4).
  const auto fn = measured_frequency(extrema(nl.history)), fl = measured_frequency(extrema(lin.history));
  const auto en = amplitude_envelope(extrema(nl.history)), el = amplitude_envelope(extrema(lin.history));
  for (double t : {100.0, 150.0, 200.0, 250.0, 300.0}) {
    CAPTURE(t);
    CHECK(amplitude_at(fn, t, 0, 0) == Approx(amplitude_at(fl, t, 0, 0)).epsilon(5e-4));
    CHECK(amplitude_at(en, t, 0, A) == Approx(amplitude_at(el, t, 0, A)).epsilon(2e-3));
  }
}

TEST_CASE("pitch: the nonlinear model's trajectory at trim is the point mass's", "[pitch][nonlinear]") {
  // Released at trim, the capsule stays there to within the trim's slow drift: the trajectory
  // is then simulate_entry's with the trimmed aerodynamics (a second, independent integration).
  const SyntheticEntry<StandardAtmosphere1976> f;
  BankProgram bank;
  bank.sigma0_rad = 30 * kDeg;
  const PitchRun nl = simulate_nonlinear_pitch(f.s0, f.v, f.tables, bank, 0.0, ControlLaw{}, f.entry);
  const EntryResult pm =
      entry_trajectory(f.s0, trimmed_aerodynamics(trimmed_rows(f.s.statics, f.v.mass_kg)), bank, f.entry);
  // The alpha lag behind the turning flight path is Gamma_p-dot / omega_n^2-scale, 1e-4 rad at
  // most here: C_L changes by 1e-4 relative; the tolerance 2e-4 holds it with margin.
  CHECK(nl.final.time_s == Approx(pm.final.time_s).epsilon(2e-4));
  CHECK(nl.final.speed_m_s == Approx(pm.final.relative_speed_m_s).epsilon(2e-4));
  double max_q = 0;
  for (const PitchSample& p : nl.history) max_q = std::max(max_q, p.dynamic_pressure_Pa);
  CHECK(max_q == Approx(pm.max_q.dynamic_pressure_Pa).epsilon(2e-4));
}

TEST_CASE("pitch: Gemini XII with the rate deadband, a smaller deadband costs more impulse", "[pitch][control]") {
  const PitchVehicle v;
  const FlightPath path = capsule::test::gemini_xii_constant_path(ExponentialAtmosphere{});
  const PitchDerivatives d = report_gemini_derivatives(v);
  PitchRun runs[2];
  const double deadband_deg[2] = {4.0, 0.5};
  for (int i = 0; i < 2; ++i)
    runs[i] = simulate_linear_pitch(path, v, constant(d), 10 * kDeg,
                                    parse_control("rate-deadband:" + std::to_string(deadband_deg[i]) + ":200"));
  CAPTURE(runs[0].thruster_angular_impulse_Nms, runs[1].thruster_angular_impulse_Nms);
  CHECK(runs[1].thruster_angular_impulse_Nms > 2 * runs[0].thruster_angular_impulse_Nms);
  CHECK(runs[1].thruster_on_time_s > runs[0].thruster_on_time_s);
  // and the residual rate after the first 100 s stays within each deadband (plus one pulse).
  for (int i = 0; i < 2; ++i)
    CHECK(peak_rate(runs[i], 100, path.end_s) <= deadband_deg[i] * kDeg + 2 * 200 / v.Iy_kg_m2 * 0.01);
  // Propellant: impulse / (arm Isp g0).
  ControlLaw c = parse_control("rate-deadband:0.5:200");
  c.moment_arm_m = 1.0;
  c.isp_s = 273.0;
  const PitchRun r = simulate_linear_pitch(path, v, constant(d), 10 * kDeg, c);
  REQUIRE(r.propellant_kg);
  CHECK(*r.propellant_kg == Approx(r.thruster_angular_impulse_Nms / (273.0 * kStandardGravity_m_s2)).epsilon(1e-12));
}

TEST_CASE("pitch: extrema and frequency of a sampled cosine", "[pitch][analysis]") {
  const double A = 0.1, w = 2.0;
  std::vector<PitchSample> h;
  for (int i = 0; i <= 2000; ++i) {
    PitchSample s;
    s.time_s = 0.01 * i;
    s.alpha_rad = A * std::cos(w * s.time_s);
    s.alpha_dot_rad_s = -A * w * std::sin(w * s.time_s);
    h.push_back(s);
  }
  const auto e = extrema(h);
  REQUIRE(e.size() == 12);  // k pi / 2 for k = 1..12 within 20 s
  // Time from the linear root of alpha-dot: the error is third order in the sample spacing
  // (sin is odd about its zero), (w dt)^2/6 dt ~ 7e-7 s; alpha from the cubic Hermite, 1e-8.
  for (std::size_t k = 0; k < e.size(); ++k) {
    CHECK(e[k].time_s == Approx((k + 1) * kPi / w).epsilon(0).margin(1e-6));
    CHECK(std::abs(e[k].alpha_rad) == Approx(A).epsilon(1e-7));
    CHECK(e[k].maximum == (k % 2 == 1));
  }
  for (const AmplitudePoint& p : amplitude_envelope(e)) CHECK(p.amplitude_rad == Approx(A).epsilon(1e-7));
  for (const AmplitudePoint& p : measured_frequency(e)) CHECK(p.amplitude_rad == Approx(w).epsilon(1e-6));
  // amplitude_at: from (t0, A0) to the first point, then held.
  const std::vector<AmplitudePoint> env = {{10, 2}, {20, 4}};
  CHECK(amplitude_at(env, 5, 0, 1) == Approx(1.5).epsilon(1e-15));
  CHECK(amplitude_at(env, 15, 0, 1) == Approx(3).epsilon(1e-15));
  CHECK(amplitude_at(env, 25, 0, 1) == Approx(4).epsilon(1e-15));
}

TEST_CASE("pitch: bad input is refused with the flag named", "[pitch][input]") {
  PitchVehicle v;
  v.Iy_kg_m2 = -1;
  CHECK(flag_of([&] { (void)v.validate(); }) == "--Iy");
  v = PitchVehicle{};
  v.mass_kg = 0;
  CHECK(flag_of([&] { (void)v.validate(); }) == "--mass-kg");
  for (const char* bad : {"pid:1:2", "pd:1", "pd:-1:2", "pd:1:x", "rate-deadband:0:200", "rate-deadband:4:-1",
                          "rate-deadband:4", "none:1", ""})
    CHECK(flag_of([&] { (void)parse_control(bad); }) == "--control");
  const ControlLaw c = parse_control("rate-deadband:4:200");
  CHECK(c.deadband_rad_s == Approx(4 * kDeg).epsilon(1e-15));
  CHECK(to_string(c) == "rate-deadband:4:200");
  CHECK(to_string(parse_control("pd:100:50")) == "pd:100:50");
  // A negative inertia reaches the integrator only through validate().
  const PitchVehicle neg{2178, -2845, 4.1043, 1.143};
  CHECK(flag_of([&] { (void)simulate_linear_pitch(constant_path(1e4, 3000, 10), neg, constant(undamped()), 0.1, ControlLaw{}); }) == "--Iy");
}

TEST_CASE("pitch: in circular flight the nonlinear model's nose turns with the horizon", "[pitch][nonlinear]") {
  // No air to speak of (the exponential law at 1e-30 kg/m^3): released at trim with alpha-dot = 0
  // the capsule keeps its angle to the velocity, which in a circular orbit turns with the local
  // horizontal at the orbital rate V/r about the orbit normal. In lift-up flight +y_B is that
  // normal (z_B up, x_B forward), so the gyro reads +V/r. Closed form; the integration holds it to
  // its tolerance.
  const Synthetic s;
  const PitchTables tables(s.statics, s.damping);
  const ExponentialAtmosphere vacuum(1e-30);
  EntryOptions entry;
  entry.atmosphere = &vacuum;
  entry.rotating_atmosphere = false;
  const double r = kReportEarth.radius_m + 400e3, V = std::sqrt(kReportEarth.mu_m3_s2 / r);
  const PlanarState s0 = planar_state_from(400e3, V, 0.0);
  BankProgram bank;
  bank.roll_start_s = 1e9;
  PitchOptions o;
  o.max_time_s = 100.0;
  o.output_interval_s = 1.0;
  const PitchRun run = simulate_nonlinear_pitch(s0, PitchVehicle{}, tables, bank, 0.0, ControlLaw{}, entry, o);
  CHECK_FALSE(run.reached_end);
  for (const PitchSample& p : run.history) {
    CHECK(p.pitch_rate_rad_s == Approx(V / r).epsilon(1e-7));
    CHECK(p.alpha_rad == Approx(Synthetic::kTrim).epsilon(0).margin(1e-9));
  }
}
