// Planar point-mass entry: Kepler's closed form in vacuum, the integrators' convergence order,
// the report's Table 5.1 simulation, Allen-Eggers' exact ballistic solution, and the events.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <vector>

#include "capsule/common/angles.hpp"
#include "capsule/dynamics/atmosphere.hpp"
#include "capsule/dynamics/constants.hpp"
#include "capsule/dynamics/heating.hpp"
#include "capsule/dynamics/point_mass.hpp"
#include "capsule/common/error.hpp"
#include "../input_error_flag.hpp"

using capsule::kDeg;
using namespace capsule::dynamics;
using capsule::kPi;

namespace {

constexpr double kGeminiB_m2_kg = 1.46045e-3;  // TR-651 sec. 5.2
const Planet kEarth = kReportEarth;

// Gemini XII just after the retro burn (TR-651 sec. 4.1a).
constexpr double kR1_m = 6652.07e3;
constexpr double kV1_m_s = 7646.433;
constexpr double kGamma1_rad = -3.17985e-3;

// "Vacuum": the report's exponential law scaled to rho0 = 1e-30 kg/m^3. Drag is then
// ~1e-26 m/s^2, 25 orders below gravity.
const ExponentialAtmosphere& vacuum() {
  static const ExponentialAtmosphere atm(1e-30);
  return atm;
}
const ExponentialAtmosphere& report_exponential() {
  static const ExponentialAtmosphere atm;
  return atm;
}

PlanarState gemini_post_burn() { return planar_state_from(kR1_m - kEarth.radius_m, kV1_m_s, kGamma1_rad); }

// Kepler's closed form for the coast (TR-651 (4.3)-(4.11)), with the stable
// eccentricity e cos th = p/r1 - 1, e sin th = tan(gamma1) p/r1 in place of (4.7)-(4.8).
struct Kepler {
  double p, e, a, n, theta1, mean1;
  Kepler() {
    const double k2 = kR1_m * kV1_m_s * std::cos(kGamma1_rad);  // (4.4)
    p = k2 * k2 / kEarth.mu_m3_s2;
    const double ec = p / kR1_m - 1.0;
    const double es = std::tan(kGamma1_rad) * p / kR1_m;
    e = std::hypot(ec, es);
    theta1 = std::atan2(es, ec);
    if (theta1 < 0) theta1 += 2 * kPi;  // descending half: (pi, 2 pi)
    a = p / (1 - e * e);
    n = std::sqrt(kEarth.mu_m3_s2 / (a * a * a));
    mean1 = mean_from_true(theta1);
  }
  double eccentric_from_true(double th) const {  // (4.10), any branch
    double ea = 2 * std::atan2(std::sqrt(1 - e) * std::sin(th / 2), std::sqrt(1 + e) * std::cos(th / 2));
    if (ea < 0) ea += 2 * kPi;
    return ea;
  }
  double mean_from_true(double th) const {  // (4.11)
    const double ea = eccentric_from_true(th);
    return ea - e * std::sin(ea);
  }
  // Descending crossing of radius r: true anomaly (4.9), time after the burn (4.11).
  double true_anomaly_at_radius(double r) const { return 2 * kPi - std::acos((p / r - 1) / e); }
  double time_to_radius(double r) const { return (mean_from_true(true_anomaly_at_radius(r)) - mean1) / n; }
  double speed_at_radius(double r) const {  // (4.5)
    return std::sqrt(kV1_m_s * kV1_m_s + 2 * kEarth.mu_m3_s2 * (1 / r - 1 / kR1_m));
  }
  double flight_path_at_radius(double r) const {  // tan gamma = e sin th r / p (stable)
    return std::atan(e * std::sin(true_anomaly_at_radius(r)) * r / p);
  }
  // Position at time t after the burn: Kepler's equation by Newton.
  struct Where {
    double r, theta_travelled, v_r, v_t;
  };
  Where at_time(double t) const {
    const double m = mean1 + n * t;
    double ea = m;
    for (int i = 0; i < 50; ++i) {
      const double d = (ea - e * std::sin(ea) - m) / (1 - e * std::cos(ea));
      ea -= d;
      if (std::abs(d) < 1e-16) break;
    }
    double th = 2 * std::atan2(std::sqrt(1 + e) * std::sin(ea / 2), std::sqrt(1 - e) * std::cos(ea / 2));
    while (th < theta1 - 1e-9) th += 2 * kPi;
    const double r = a * (1 - e * std::cos(ea));
    const double vp = std::sqrt(kEarth.mu_m3_s2 / p);
    return {r, th - theta1, vp * e * std::sin(th), vp * (1 + e * std::cos(th))};
  }
};

EntryOptions vacuum_options() {
  EntryOptions o;
  o.atmosphere = &vacuum();
  o.end_altitude_m = 90e3;
  return o;
}

// Distance between the simulated and the Kepler positions at the final time [m].
double position_error_m(const EntryResult& res, const Kepler::Where& ref) {
  const double r = kEarth.radius_m + res.final.altitude_m;
  const double dtheta = res.final.range_inertial_m / kEarth.radius_m - ref.theta_travelled;
  return std::hypot(r - ref.r, ref.r * dtheta);
}

}  // namespace

TEST_CASE("point mass: vacuum coast to 90 km is Kepler's closed form", "[point_mass]") {
  const Kepler k;
  const double r2 = kEarth.radius_m + 90e3;
  const double t_ref = k.time_to_radius(r2);
  const double v_ref = k.speed_at_radius(r2);
  const double gamma_ref = k.flight_path_at_radius(r2);
  const double range_ref = kEarth.radius_m * (k.true_anomaly_at_radius(r2) - k.theta1);

  // The closed form itself against the recomputed correct values (sec. 4.1a, docs/tr651.md), at
  // their print precision. V(90 km): the recomputation prints 7.866064 km/s, but (4.5) with its
  // own r1, V1 gives 7.8660960 (a 0.032 m/s, 4e-6 gap no rounding of r1 or V1 explains). Its own
  // V_rel = V - w = 7.45762 (w = 0.408474) needs V = 7.866096, so 7.866064 is a digit slip
  // of the recomputation; we keep a 0.05 m/s margin against it.
  CHECK(k.e == Approx(0.024470).epsilon(0).margin(5e-7));
  CHECK(t_ref / 60 == Approx(22.4926).epsilon(0).margin(5e-5));
  CHECK(range_ref / 1e3 == Approx(10115.5).epsilon(0).margin(0.05));
  CHECK(gamma_ref / kDeg == Approx(-1.38279).epsilon(0).margin(5e-6));
  CHECK(v_ref == Approx(7866.064).epsilon(0).margin(0.05));

  EntryOptions o = vacuum_options();
  const EntryResult res = simulate_entry(gemini_post_burn(), ConstantAerodynamics(kGeminiB_m2_kg, 0.0), o);
  REQUIRE(res.reached_end_altitude);
  CAPTURE(res.final, res.steps);
  // The run's relative tolerance 1e-9 (about 30 steps over 22 min) as the allowed error:
  // 1e-9 V = 8e-6 m/s in V, 1e-9 rad in gamma, and for the time a radial error of
  // 1e-9 r = 6.5 mm over v_r = -190 m/s, 3.4e-5 s; the range error is V times the time's.
  // (Achieved: 3e-9 m/s, < 1e-10 rad, 1.2e-6 s, 9 mm.)
  constexpr double kSpeedTol_m_s = 1e-5;
  constexpr double kGammaTol_rad = 1e-9;
  constexpr double kTimeTol_s = 5e-5;
  constexpr double kRangeTol_m = 0.4;
  CHECK(std::abs(res.final.speed_m_s - v_ref) < kSpeedTol_m_s);
  CHECK(std::abs(res.final.flight_path_rad - gamma_ref) < kGammaTol_rad);
  CHECK(std::abs(res.final.time_s - t_ref) < kTimeTol_s);
  CHECK(std::abs(res.final.range_inertial_m - range_ref) < kRangeTol_m);
  // The vacuum atmosphere does not rotate the result: relative speed is V - w.
  const double w = kEarth.omega_rad_s * r2 * std::cos(o.inclination_rad);
  CHECK(res.final.relative_speed_m_s == Approx(std::hypot(v_ref * std::sin(gamma_ref), v_ref * std::cos(gamma_ref) - w))
                                            .epsilon(1e-8));

  // Energy (4.3) and angular momentum (4.4) along the sampled history.
  const double k1 = kV1_m_s * kV1_m_s / 2 - kEarth.mu_m3_s2 / kR1_m;
  const double k2 = kR1_m * kV1_m_s * std::cos(kGamma1_rad);
  double worst_energy = 0, worst_momentum = 0;
  for (const EntrySample& s : res.history) {
    const double r = kEarth.radius_m + s.altitude_m;
    worst_energy = std::max(worst_energy, std::abs((s.speed_m_s * s.speed_m_s / 2 - kEarth.mu_m3_s2 / r) / k1 - 1));
    worst_momentum = std::max(worst_momentum, std::abs(r * s.speed_m_s * std::cos(s.flight_path_rad) / k2 - 1));
  }
  CAPTURE(worst_energy, worst_momentum);
  constexpr double kInvariantTol = 1e-9;  // the run's relative tolerance (achieved: 2e-12, 1e-12)
  CHECK(worst_energy < kInvariantTol);
  CHECK(worst_momentum < kInvariantTol);
  CHECK(res.history.size() == static_cast<std::size_t>(std::ceil(t_ref)) + 1);
}

TEST_CASE("point mass: fixed-step RK4 converges at 4th order, adaptive error follows the tolerance", "[point_mass]") {
  // Vacuum coast for 1200 s (it reaches 90 km only at 1349.6 s): the final state is then a
  // step end for every step below, compared with Kepler's equation solved to 1e-16.
  const Kepler k;
  constexpr double kDuration_s = 1200.0;
  const Kepler::Where ref = k.at_time(kDuration_s);
  const ConstantAerodynamics aero(kGeminiB_m2_kg, 0.0);

  EntryOptions o = vacuum_options();
  o.max_time_s = kDuration_s;
  o.output_interval_s = 0.0;
  std::vector<double> errors;
  for (double h : {60.0, 30.0, 15.0}) {
    o.fixed_step_s = h;
    const EntryResult res = simulate_entry(gemini_post_burn(), aero, o);
    REQUIRE_FALSE(res.reached_end_altitude);
    CHECK(res.final.time_s == kDuration_s);
    CHECK(res.steps == static_cast<std::size_t>(kDuration_s / h));
    errors.push_back(position_error_m(res, ref));
  }
  CAPTURE(errors[0], errors[1], errors[2]);
  // RK4: halving h divides the error by 2^4 = 16 once h is in the asymptotic range (here
  // omega h <= 0.07 for the orbital rate omega = 1.2e-3 /s); the band allows the O(h^5) term.
  constexpr double kRatioLow = 14.0, kRatioHigh = 18.0;
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    const double ratio = errors[i] / errors[i + 1];
    CAPTURE(i, ratio);
    CHECK(ratio > kRatioLow);
    CHECK(ratio < kRatioHigh);
  }
  // The smallest error is far above round-off (6.5e6 m x 1e-16 x 80 steps ~ 1e-7 m).
  CHECK(errors.back() > 1e-5);

  // Adaptive Dormand-Prince: the global error falls with the tolerance, roughly in proportion.
  o.fixed_step_s = 0.0;
  std::vector<double> adaptive;
  for (double tol : {1e-6, 1e-8, 1e-10}) {
    o.relative_tolerance = tol;
    o.absolute_tolerance = tol * 1e-3;
    adaptive.push_back(position_error_m(simulate_entry(gemini_post_burn(), aero, o), ref));
  }
  CAPTURE(adaptive[0], adaptive[1], adaptive[2]);
  // A factor 100 in tolerance: a 5th-order method's global error follows tol^(5/5) to
  // tol^(4/5) (per-step control), i.e. a factor 40 to 100; the band is 10 to 1000.
  for (std::size_t i = 0; i + 1 < adaptive.size(); ++i) {
    const double ratio = adaptive[i] / adaptive[i + 1];
    CAPTURE(i, ratio);
    CHECK(ratio > 10.0);
    CHECK(ratio < 1000.0);
  }
  // And the error stays within a small multiple of the tolerance times the distance.
  CHECK(adaptive[1] < 100 * 1e-8 * kEarth.radius_m);
}

TEST_CASE("point mass: Gemini entry from 90 km against the report's Table 5.1 simulation", "[point_mass]") {
  // Table 5.1, "sim spherical Earth" column. The report's simulation used the U.S. Standard
  // Atmosphere Supplements 1966 and continued its own 274 km trajectory (with drag from
  // 120 km); ours uses the report's exponential fit and starts on the Kepler state at
  // 90 km. The fit is ~30 % denser than the standard near 40 km (the two cross at 80, 60 and
  // 22 km, Fig. 5.4), which lifts the peak of q by ~3 km and lowers it by a few per cent; the
  // time and the Earth-relative range are integrals over the whole descent and agree better.
  constexpr double kQRelTol = 0.06;      // max q
  constexpr double kHeightTol_m = 4e3;   // altitude of max q
  constexpr double kTimeRelTol = 0.02;   // t_90-15
  constexpr double kRangeRelTol = 0.02;  // R_90-15 on the rotating Earth
  struct Case {
    double ld, max_q_Pa, h_max_q_m, t_min, range_km;
  };
  const EntryOptions base = [] {
    EntryOptions o;
    o.atmosphere = &report_exponential();
    o.end_altitude_m = 15e3;
    return o;
  }();
  for (const Case c : {Case{0.19, 10897, 40.283e3, 8.3656, 2263.2}, Case{0.0, 26622, 37.411e3, 5.2448, 1581.8}}) {
    const ConstantAerodynamics aero(kGeminiB_m2_kg, c.ld);
    // Table 4.1 at 90 km: inertial V, gamma, and the same state given relative to the air.
    const PlanarState inertial = planar_state_from(90e3, 7866.064, -1.38279 * kDeg);
    const PlanarState relative = planar_state_from_relative(90e3, 7457.62, -1.45854 * kDeg, base.inclination_rad);
    // The two describe one state to 2e-5: Table 4.1's relative state uses (4.15)'s small-angle
    // form V_rel = V - w, which is short of |v - w| by V w (1 - cos gamma) / V_rel = 0.12 m/s
    // at gamma = -1.38 deg (1.6e-5 of v_t); the radial component V sin gamma is exact.
    CHECK(relative.along_track_speed_m_s == Approx(inertial.along_track_speed_m_s).epsilon(2e-5));
    CHECK(relative.radial_speed_m_s == Approx(inertial.radial_speed_m_s).epsilon(2e-4));

    const EntryResult a = simulate_entry(inertial, aero, base);
    const EntryResult b = simulate_entry(relative, aero, base);
    for (const EntryResult* res : {&a, &b}) {
      CAPTURE(c.ld, res->max_q, res->final);
      REQUIRE(res->reached_end_altitude);
      CHECK(res->max_q.dynamic_pressure_Pa == Approx(c.max_q_Pa).epsilon(kQRelTol));
      CHECK(std::abs(res->max_q.altitude_m - c.h_max_q_m) < kHeightTol_m);
      CHECK(res->final.time_s / 60 == Approx(c.t_min).epsilon(kTimeRelTol));
      CHECK(res->final.range_earth_m / 1e3 == Approx(c.range_km).epsilon(kRangeRelTol));
      // TR-651 sec. 5.2 (docs/tr651.md, item 34): the table's R is Earth-relative; the inertial range is
      // larger by about w t (~200 and ~127 km) and does not match it.
      CHECK(res->final.range_inertial_m / 1e3 - c.range_km > 100.0);
    }
    // The inertial and relative starts agree to what the 6-digit state allows.
    CHECK(b.max_q.dynamic_pressure_Pa == Approx(a.max_q.dynamic_pressure_Pa).epsilon(1e-4));
    CHECK(b.final.time_s == Approx(a.final.time_s).epsilon(1e-4));
    CHECK(b.final.range_earth_m == Approx(a.final.range_earth_m).epsilon(1e-4));
    // Deceleration: about 3.5 g with L/D 0.19 and 8 g ballistic (sec. 7, conclusion 8).
    CHECK(a.max_deceleration.load_factor_g == Approx(c.ld > 0 ? 3.5 : 8.0).epsilon(0.15));
  }
}

TEST_CASE("point mass: ballistic straight-line entry is Allen and Eggers' exact solution", "[point_mass]") {
  // With g = 0, a flat Earth (r_c = infinity: no curvature terms), no rotation and L/D = 0
  // our equations are exactly dV/dt = -B rho V^2 along a straight line at the initial gamma,
  // and rho = rho0 exp(-beta h). Then (Allen and Eggers 1958, NACA TR 1381, with the initial
  // density kept; s = |sin gamma|):
  //   V = V_i exp(-B (rho - rho_i) / (beta s)),
  //   max deceleration at rho* = beta s / (2B): a* = (beta s / 2) V_i^2 exp(-1 + 2 B rho_i/(beta s)),
  //   max heat flux (k sqrt(rho) V^3) at rho = beta s / (6B),
  //   heat load Q = (k V_i^2 / (beta s)) e^(c rho_i) sqrt(pi/c) [erf(sqrt(c rho)) - erf(sqrt(c rho_i))],
  //   c = 2B/(beta s).
  const ExponentialAtmosphere& atm = report_exponential();
  constexpr double kVi_m_s = 7000.0;
  constexpr double kGamma_rad = -60.0 * kDeg;
  constexpr double kHi_m = 120e3;
  const double beta = atm.beta_per_m();
  const double s = std::abs(std::sin(kGamma_rad));
  const double rho_i = atm.density_kg_m3(kHi_m);
  const double B = kGeminiB_m2_kg;
  auto speed = [&](double h) { return kVi_m_s * std::exp(-B * (atm.density_kg_m3(h) - rho_i) / (beta * s)); };

  EntryOptions o;
  o.atmosphere = &atm;
  o.gravity = GravityModel::constant;
  o.constant_gravity_m_s2 = 0.0;
  o.constant_radius_m = std::numeric_limits<double>::infinity();
  o.rotating_atmosphere = false;
  o.output_interval_s = 0.5;
  for (const HeatingLaw law : {HeatingLaw::chapman, HeatingLaw::sutton_graves}) {
    o.heating = law;
    const EntryResult res = simulate_entry(planar_state_from(kHi_m, kVi_m_s, kGamma_rad), ConstantAerodynamics(B, 0.0), o);
    REQUIRE(res.reached_end_altitude);
    CAPTURE(res.final, res.max_deceleration, res.steps);
    // The integration tolerance (1e-9) sets these; the max is refined by Brent to sqrt(eps)
    // in time, i.e. ~1e-15 in value, and its altitude to ~ V dt ~ 1e-4 m (plus the flatness
    // of the peak: a 1e-10 value error is ~ 2 m in altitude at a 7 km scale height).
    constexpr double kSpeedRelTol = 1e-8;
    constexpr double kPeakRelTol = 1e-8;
    constexpr double kPeakAltitudeTol_m = 5.0;
    constexpr double kHeatLoadRelTol = 1e-7;
    double worst = 0, worst_gamma = 0;
    for (const EntrySample& e : res.history) {
      worst = std::max(worst, std::abs(e.speed_m_s / speed(e.altitude_m) - 1));
      worst_gamma = std::max(worst_gamma, std::abs(e.flight_path_rad - kGamma_rad));
    }
    CAPTURE(worst, worst_gamma);
    CHECK(worst < kSpeedRelTol);
    CHECK(worst_gamma < 1e-12);  // a straight line: v_r / v_t is invariant
    CHECK(res.final.altitude_m == Approx(15e3).epsilon(0).margin(1e-3));

    const double rho_star = beta * s / (2 * B);
    const double a_star = 0.5 * beta * s * kVi_m_s * kVi_m_s * std::exp(-1 + 2 * B * rho_i / (beta * s));
    const double h_star = std::log(atm.rho0_kg_m3() / rho_star) / beta;
    CHECK(res.max_deceleration.drag_deceleration_m_s2 == Approx(a_star).epsilon(kPeakRelTol));
    CHECK(res.max_deceleration.altitude_m == Approx(h_star).epsilon(0).margin(kPeakAltitudeTol_m));
    CHECK(res.max_q.dynamic_pressure_Pa == Approx(a_star / (2 * B)).epsilon(kPeakRelTol));  // q = D/(2B)
    CHECK(res.max_q.altitude_m == Approx(h_star).epsilon(0).margin(kPeakAltitudeTol_m));

    const double rho_heat = beta * s / (6 * B);
    const double h_heat = std::log(atm.rho0_kg_m3() / rho_heat) / beta;
    const double q_heat = law == HeatingLaw::chapman ? chapman_heat_flux_W_m2(rho_heat, speed(h_heat), o.nose_radius_m)
                                                     : sutton_graves_heat_flux_W_m2(rho_heat, speed(h_heat), o.nose_radius_m);
    CHECK(res.max_heat_flux.heat_flux_W_m2 == Approx(q_heat).epsilon(kPeakRelTol));
    CHECK(res.max_heat_flux.altitude_m == Approx(h_heat).epsilon(0).margin(kPeakAltitudeTol_m));
    CHECK(res.max_heat_flux.wall_temperature_K ==
          Approx(radiative_equilibrium_temperature_K(q_heat, o.emissivity)).epsilon(kPeakRelTol));

    // Heat load: q_s = k sqrt(rho) V^3 with k from the law itself at any (rho, V).
    const double k = (law == HeatingLaw::chapman ? chapman_heat_flux_W_m2(1.0, 1.0, o.nose_radius_m)
                                                 : sutton_graves_heat_flux_W_m2(1.0, 1.0, o.nose_radius_m));
    const double c = 2 * B / (beta * s);
    const double rho_e = atm.density_kg_m3(15e3);
    const double q_load = k * kVi_m_s * kVi_m_s / (beta * s) * std::exp(c * rho_i) * std::sqrt(kPi / c) *
                          (std::erf(std::sqrt(c * rho_e)) - std::erf(std::sqrt(c * rho_i)));
    CHECK(res.final.heat_load_J_m2 == Approx(q_load).epsilon(kHeatLoadRelTol));
  }
}

TEST_CASE("point mass: events are refined maxima and exact crossings", "[point_mass]") {
  EntryOptions o;
  o.atmosphere = &report_exponential();
  o.altitude_events_m = {40e3, 60e3, 10e3, 150e3};  // 10 km: below the end; 150 km: above the start
  o.output_interval_s = 0.01;                     // a very dense history to compare with
  const PlanarState start = planar_state_from(90e3, 7866.064, -1.38279 * kDeg);
  const EntryResult res = simulate_entry(start, ConstantAerodynamics(kGeminiB_m2_kg, 0.19), o);
  REQUIRE(res.reached_end_altitude);
  CAPTURE(res.max_q, res.steps);

  // The largest sampled values lie within (0.005 s / ~50 s)^2 ~ 1e-8 of the true maxima;
  // the refined maxima must match them to 1e-6 and never fall below them.
  constexpr double kMaxRelTol = 1e-6;
  double q = 0, d = 0, qs = 0;
  for (const EntrySample& s : res.history) {
    q = std::max(q, s.dynamic_pressure_Pa);
    d = std::max(d, s.drag_deceleration_m_s2);
    qs = std::max(qs, s.heat_flux_W_m2);
  }
  CHECK(res.max_q.dynamic_pressure_Pa == Approx(q).epsilon(kMaxRelTol));
  CHECK(res.max_deceleration.drag_deceleration_m_s2 == Approx(d).epsilon(kMaxRelTol));
  CHECK(res.max_heat_flux.heat_flux_W_m2 == Approx(qs).epsilon(kMaxRelTol));
  CHECK(res.max_q.dynamic_pressure_Pa >= q * (1 - 1e-12));
  CHECK(res.max_heat_flux.heat_flux_W_m2 >= qs * (1 - 1e-12));

  // Stops exactly at the end altitude; crossings exactly at their altitudes, in time order.
  constexpr double kAltitudeTol_m = 1e-3;
  CHECK(std::abs(res.final.altitude_m - o.end_altitude_m) < kAltitudeTol_m);
  CHECK(res.history.back().time_s == res.final.time_s);
  REQUIRE(res.altitude_crossings.size() == 2);
  CHECK(res.altitude_crossings[0].name == "altitude_60km");
  CHECK(res.altitude_crossings[1].name == "altitude_40km");
  for (const EntryEvent& e : res.altitude_crossings) {
    const double level = e.name == "altitude_60km" ? 60e3 : 40e3;
    CHECK(std::abs(e.at.altitude_m - level) < kAltitudeTol_m);
    // Bracketed by the history samples on either side.
    const auto after = std::find_if(res.history.begin(), res.history.end(),
                                    [&](const EntrySample& s) { return s.time_s > e.at.time_s; });
    REQUIRE(after != res.history.begin());
    REQUIRE(after != res.history.end());
    CHECK(std::prev(after)->altitude_m >= level);
    CHECK(after->altitude_m < level);
  }
  const std::vector<EntryEvent> events = entry_events(res);
  REQUIRE(events.size() == 5);
  CHECK(std::is_sorted(events.begin(), events.end(),
                       [](const EntryEvent& a, const EntryEvent& b) { return a.at.time_s < b.at.time_s; }));

  // A coarse run (tolerance 1e-6, a few dozen steps) still lands on the end altitude and
  // finds max q within the coarse integration's own error.
  EntryOptions coarse = o;
  coarse.relative_tolerance = 1e-6;
  coarse.absolute_tolerance = 1e-9;
  coarse.output_interval_s = 0.0;
  const EntryResult rc = simulate_entry(start, ConstantAerodynamics(kGeminiB_m2_kg, 0.19), coarse);
  CHECK(rc.history.size() == 2);
  CHECK(std::abs(rc.final.altitude_m - o.end_altitude_m) < kAltitudeTol_m);
  CHECK(rc.max_q.dynamic_pressure_Pa == Approx(res.max_q.dynamic_pressure_Pa).epsilon(1e-4));
  CHECK(rc.steps < res.steps);
}

TEST_CASE("point mass: two paths agree (tables, bank, constant-gravity circular flight)", "[point_mass]") {
  const PlanarState start = planar_state_from(90e3, 7866.064, -1.38279 * kDeg);
  EntryOptions o;
  o.atmosphere = &report_exponential();
  o.output_interval_s = 0.0;
  const EntryResult lift_up = simulate_entry(start, ConstantAerodynamics(kGeminiB_m2_kg, 0.19), o);

  // A Mach table with constant rows takes the Mach-dependent path (state() in the RHS).
  const TabulatedAerodynamics table({2.0, 10.0, 30.0}, {kGeminiB_m2_kg, kGeminiB_m2_kg, kGeminiB_m2_kg},
                                    {0.19, 0.19, 0.19});
  REQUIRE(table.depends_on_mach());
  const EntryResult tab = simulate_entry(start, table, o);
  CHECK(tab.final.time_s == Approx(lift_up.final.time_s).epsilon(1e-12));
  CHECK(tab.max_q.dynamic_pressure_Pa == Approx(lift_up.max_q.dynamic_pressure_Pa).epsilon(1e-12));
  // Interpolation and clamping.
  const TabulatedAerodynamics ramp({5.0, 15.0}, {1e-3, 2e-3}, {0.1, 0.3});
  CHECK(ramp.ballistic_coefficient_m2_kg(10.0) == Approx(1.5e-3).epsilon(1e-15));
  CHECK(ramp.lift_to_drag(1.0) == 0.1);
  CHECK(ramp.lift_to_drag(std::numeric_limits<double>::infinity()) == 0.3);

  // Bank pi (lift down) is L/D -0.19; bank pi/2 keeps no lift in the plane (L/D 0) but the
  // crew still feels the full lift in the load factor.
  EntryOptions down = o;
  down.bank_angle_rad = [](double, const PlanarState&) { return kPi; };
  const EntryResult banked = simulate_entry(start, ConstantAerodynamics(kGeminiB_m2_kg, 0.19), down);
  const EntryResult negative = simulate_entry(start, ConstantAerodynamics(kGeminiB_m2_kg, -0.19), o);
  CHECK(banked.final.time_s == Approx(negative.final.time_s).epsilon(1e-9));
  CHECK(banked.final.range_earth_m == Approx(negative.final.range_earth_m).epsilon(1e-9));
  CHECK(banked.final.time_s < lift_up.final.time_s);
  EntryOptions side = o;
  side.bank_angle_rad = [](double, const PlanarState&) { return kPi / 2; };
  const EntryResult knife = simulate_entry(start, ConstantAerodynamics(kGeminiB_m2_kg, 0.19), side);
  const EntryResult ballistic = simulate_entry(start, ConstantAerodynamics(kGeminiB_m2_kg, 0.0), o);
  CHECK(knife.final.time_s == Approx(ballistic.final.time_s).epsilon(1e-9));
  CHECK(knife.max_deceleration.load_factor_g ==
        Approx(ballistic.max_deceleration.load_factor_g * std::sqrt(1 + 0.19 * 0.19)).epsilon(1e-6));

  // Constant-gravity model: V = sqrt(g r_c) horizontal is exactly circular (Chapman's ubar = 1).
  EntryOptions chap = vacuum_options();
  chap.gravity = GravityModel::constant;
  chap.max_time_s = 3000.0;
  const double vc = std::sqrt(chap.constant_gravity_m_s2 * chap.constant_radius_m);
  const EntryResult circ = simulate_entry(planar_state_from(100e3, vc, 0.0), ConstantAerodynamics(kGeminiB_m2_kg, 0.0), chap);
  CHECK_FALSE(circ.reached_end_altitude);
  CHECK(circ.final.altitude_m == Approx(100e3).epsilon(0).margin(1e-6));
  CHECK(circ.final.range_inertial_m == Approx(kEarth.radius_m * vc * 3000.0 / chap.constant_radius_m).epsilon(1e-12));
}

TEST_CASE("point mass: orbit without entry returns reached_end_altitude = false", "[point_mass]") {
  EntryOptions o;
  o.atmosphere = &report_exponential();
  o.max_time_s = 600.0;
  const double r = kEarth.radius_m + 200e3;
  const EntryResult res =
      simulate_entry(planar_state_from(200e3, std::sqrt(kEarth.mu_m3_s2 / r), 0.0), ConstantAerodynamics(kGeminiB_m2_kg, 0.0), o);
  CHECK_FALSE(res.reached_end_altitude);
  CHECK(res.final.time_s == 600.0);
  CHECK(res.final.altitude_m == Approx(200e3).epsilon(0).margin(10.0));  // drag at 200 km: ~mm/s
  CHECK(res.history.size() == 601);
}

TEST_CASE("point mass: invalid input throws InputError", "[point_mass]") {
  const PlanarState start = planar_state_from(90e3, 7866.064, -1.38279 * kDeg);
  const ConstantAerodynamics aero(kGeminiB_m2_kg, 0.19);
  EntryOptions ok;
  ok.atmosphere = &report_exponential();
  const double nan = std::nan("");

  EntryOptions o = ok;
  o.atmosphere = nullptr;
  CHECK_THROWS_AS(simulate_entry(start, aero, o), capsule::InputError);
  CHECK_THROWS_WITH(simulate_entry(start, aero, o), Catch::Contains("atmosphere"));
  o = ok;
  o.end_altitude_m = 100e3;  // above the start
  CHECK_THROWS_WITH(simulate_entry(start, aero, o), Catch::Contains("not above the end altitude"));
  PlanarState below = start;
  below.radius_m = kEarth.radius_m - 1.0;
  CHECK_THROWS_WITH(simulate_entry(below, aero, ok), Catch::Contains("negative"));
  PlanarState bad = start;
  bad.radial_speed_m_s = nan;
  CHECK_THROWS_AS(simulate_entry(bad, aero, ok), capsule::InputError);
  for (double tol : {0.0, -1e-9, nan}) {
    o = ok;
    o.relative_tolerance = tol;
    CHECK_THROWS_AS(simulate_entry(start, aero, o), capsule::InputError);
    o = ok;
    o.absolute_tolerance = tol;
    CHECK_THROWS_AS(simulate_entry(start, aero, o), capsule::InputError);
  }
  o = ok;
  o.inclination_rad = nan;
  CHECK_THROWS_AS(simulate_entry(start, aero, o), capsule::InputError);
  o = ok;
  o.altitude_events_m = {nan};
  CHECK_THROWS_AS(simulate_entry(start, aero, o), capsule::InputError);
  o = ok;
  o.fixed_step_s = -1.0;
  CHECK_THROWS_AS(simulate_entry(start, aero, o), capsule::InputError);
  o = ok;
  o.gravity = GravityModel::constant;
  o.constant_radius_m = std::numeric_limits<double>::infinity();  // rotating atmosphere
  CHECK_THROWS_AS(simulate_entry(start, aero, o), capsule::InputError);
  o = ok;
  o.bank_angle_rad = [](double, const PlanarState&) { return std::nan(""); };
  CHECK_THROWS_WITH(simulate_entry(start, aero, o), Catch::Contains("non-finite"));

  CHECK(flag_of([&] { (void)ConstantAerodynamics(0.0, 0.19); }) == "--ballistic-coefficient");
  CHECK(flag_of([&] { (void)ConstantAerodynamics(nan, 0.19); }) == "--ballistic-coefficient");
  CHECK(flag_of([&] { (void)ConstantAerodynamics(1e-3, 6.0); }) == "--ld");
  CHECK(flag_of([&] { (void)ConstantAerodynamics(1e-3, nan); }) == "--ld");
  CHECK_THROWS_AS(TabulatedAerodynamics({10.0, 5.0}, {1e-3, 1e-3}, {0.1, 0.1}), capsule::InputError);
  CHECK_THROWS_AS(TabulatedAerodynamics({5.0, 10.0}, {1e-3}, {0.1, 0.1}), capsule::InputError);
  CHECK_THROWS_AS(TabulatedAerodynamics({}, {}, {}), capsule::InputError);
  CHECK_THROWS_AS(planar_state_from(nan, 7000.0, 0.0), capsule::InputError);
}
