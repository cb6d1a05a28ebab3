// Chapman's entry equations and the Earth-rotation-corrected form against TR-651 sec. 5
// (docs/tr651.md): Table 5.1, its recomputation, the numerical
// forms (5.16')-(5.24'), the conclusions of ch. 7, and Chapman's second-order form (5.14) as a
// second path.
#include <catch2/catch.hpp>

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "capsule/common/angles.hpp"
#include "capsule/dynamics/chapman.hpp"
#include "capsule/common/error.hpp"
#include "../support/gemini_entry.hpp"

using capsule::kDeg;
using namespace capsule::dynamics;

namespace {
constexpr double km = 1e3;
constexpr double kKcal = kJoulePerKcal;

// The report's initial values at H_i = 90 km (sec. 5.2, from Table 4.1).
using capsule::test::report_chapman_input;
}  // namespace

TEST_CASE("chapman: the numerical forms of (5.16')-(5.24')", "[chapman]") {
  const ChapmanConstants k;
  CHECK(k.gravity_m_s2() == Approx(9.587).epsilon(0).margin(5e-4));
  CHECK(k.sqrt_beta_r() == Approx(30.003).epsilon(0).margin(5e-4));
  // (5.16'): H = 40.8288 - 7.163 ln(z / (1e3 B u)) km, i.e. (1/beta) ln(rho0 sqrt(r/beta) 1e3).
  CHECK(std::log(k.rho0_kg_m3 * std::sqrt(k.radius_m / k.beta_per_m) * 1e-3) / k.beta_per_m / km ==
        Approx(40.82883).epsilon(0).margin(5e-6));
  CHECK(1 / std::sqrt(k.beta_per_m * k.gravity_m_s2()) == Approx(27.334).epsilon(0).margin(5e-4));  // (5.17')
  CHECK(k.gravity_m_s2() * k.sqrt_beta_r() / 2 == Approx(143.822).epsilon(0).margin(5e-3));         // (5.20')
  // (5.21'): sqrt(g beta) / (mu g_conv): 2331.6 with g0 (ours); the printed 2386 used g = 9.587.
  const double re_pref = std::sqrt(k.gravity_m_s2() * k.beta_per_m) / k.viscosity_Pa_s;
  CHECK(re_pref == Approx(2331.6).epsilon(0).margin(0.05));
  CHECK(std::sqrt(k.gravity_m_s2() * k.beta_per_m) / (1.60e-6 * k.gravity_m_s2()) == Approx(2385.0).epsilon(0).margin(0.5));
  // (5.22'): q_s = P [1/sqrt(2 B R_s)] u^5/2 z^1/2 / cos^3 g kcal/(m^2 s). From the printed C,
  // rho0, beta and r, P = 65.86 ([SLIP] 31: the printed 70.5 is not reproducible). The library's
  // heat flux (5.22, first form) must equal this second form at any state.
  const double B = 1.46045e-3, Rs = 3.658, u = 0.8, z = 0.05, g = -3 * kDeg;
  const double rho = z / (B * std::sqrt(k.radius_m / k.beta_per_m) * u);
  const double V = u * k.circular_speed_m_s() / std::cos(g);
  const double qs_kcal = chapman_heat_flux_W_m2(rho, V, Rs) / kKcal;
  const double form2 = std::pow(u, 2.5) * std::sqrt(z) / std::pow(std::cos(g), 3) / std::sqrt(2 * B * Rs);
  CHECK(qs_kcal / form2 == Approx(65.86).epsilon(0).margin(5e-3));
  // (5.24'): T_ws prefactor (P / sigma)^(1/4): 1485.1 K from 65.86 (1510.6 from the printed 70.5),
  // with the report's sigma = 13.54e-12 kcal/(m^2 s K^4).
  CHECK(std::pow(65.86 / 13.54e-12, 0.25) == Approx(1485.1).epsilon(0).margin(0.05));
  CHECK(std::pow(70.5 / 13.54e-12, 0.25) == Approx(1510.6).epsilon(0).margin(0.05));
  CHECK(13.54e-12 * kKcal == Approx(kStefanBoltzmann_W_m2K4).epsilon(5e-4));
}

TEST_CASE("chapman: Table 5.1, H_i = 90 km, both L/D", "[chapman][table51]") {
  struct Row { double ld, q_printed, q_ours, Hq_printed, Hq_ours, Hm_printed, Hm_ours, t_printed, t_ours, R_printed, R_ours; };
  // Printed Chapman columns of Table 5.1 and their independent recomputation (docs/tr651.md).
  const Row rows[] = {{0.19, 10842, 10842.9, 44.106, 44.134, 81.396, 81.398, 8.2236, 8.2969, 2322.5, 2371.7},
                      {0.0, 27624, 27628.0, 41.093, 41.083, 81.296, 81.298, 5.1416, 5.2191, 1577.4, 1626.9}};
  for (const Row& r : rows) {
    CAPTURE(r.ld);
    const ChapmanResult c = solve_chapman(report_chapman_input(r.ld, ChapmanForm::original));
    // The tolerances against the printed values.
    CHECK(c.max_q.dynamic_pressure_Pa == Approx(r.q_printed).epsilon(2e-3));
    CHECK(c.max_q.altitude_m / km == Approx(r.Hq_printed).epsilon(0).margin(0.1));
    CHECK(c.junction.altitude_m / km == Approx(r.Hm_printed).epsilon(0).margin(0.02));
    CHECK(c.time_s / 60 == Approx(r.t_printed).epsilon(0.03));
    CHECK(c.range_report_m() / km == Approx(r.R_printed).epsilon(0.05));
    // The recomputation carries 5-6 digits; t and R within 1e-4 relative (its junction
    // arc was integrated separately, we take the Kepler arc in closed form).
    CHECK(c.max_q.dynamic_pressure_Pa == Approx(r.q_ours).epsilon(0).margin(0.05));
    CHECK(c.max_q.altitude_m / km == Approx(r.Hq_ours).epsilon(0).margin(5e-4));
    CHECK(c.junction.altitude_m / km == Approx(r.Hm_ours).epsilon(0).margin(5e-4));
    CHECK(c.time_s / 60 == Approx(r.t_ours).epsilon(1e-4));
    CHECK(c.range_inertial_m / km == Approx(r.R_ours).epsilon(1e-4));
    // The physical initial z (docs/tr651.md, sec. 5.1): 1.528e-3 at 90 km.
    CHECK(c.z_i == Approx(1.528e-3).epsilon(0).margin(5e-7));
    // The end is at 15 km, and the report's sample there is consistent: q = rho V^2 / 2.
    CHECK(c.end.altitude_m == Approx(15 * km).epsilon(0).margin(1e-3));
    const double rho15 = 1.3906 * std::exp(-15.0 / 7.163);
    CHECK(c.end.dynamic_pressure_Pa == Approx(0.5 * rho15 * c.end.speed_m_s * c.end.speed_m_s).epsilon(1e-9));
  }
}

TEST_CASE("chapman: the junction rules (5.27)-(5.29)", "[chapman]") {
  // (5.29): u_m / u_i = 1 - 1/(beta r r_m): 0.99445 for r_m = 0.2, 0.98889 for 0.1.
  const ChapmanConstants k;
  const double br = k.sqrt_beta_r() * k.sqrt_beta_r();
  CHECK(1 - 1 / (br * 0.2) == Approx(0.99445).epsilon(0).margin(5e-6));
  CHECK(1 - 1 / (br * 0.1) == Approx(0.98889).epsilon(0).margin(5e-6));
  // At the author's u-offset junction the exact r-tilde is only 0.15 (docs/tr651.md, item 32); the
  // exact r-tilde = 0.2 point lies at 83.26 and 83.07 km for L/D 0.19 and 0.
  for (auto [ld, Hm] : {std::pair{0.19, 83.26}, std::pair{0.0, 83.07}}) {
    CAPTURE(ld);
    ChapmanInput in = report_chapman_input(ld, ChapmanForm::original);
    CHECK(solve_chapman(in).r_tilde_at_junction == Approx(0.15).epsilon(0).margin(0.01));
    in.junction = JunctionRule::r_tilde;
    const ChapmanResult c = solve_chapman(in);
    CHECK(c.r_tilde_at_junction == Approx(0.2).epsilon(1e-9));
    CHECK(c.junction.altitude_m / km == Approx(Hm).epsilon(0).margin(5e-3));
  }
}

TEST_CASE("chapman: the rotating form (5.30)-(5.32) and the conclusions of ch. 7", "[chapman][rotating]") {
  ChapmanInput in = report_chapman_input(0.19, ChapmanForm::rotating);
  const ChapmanResult mod19 = solve_chapman(in);
  CHECK(mod19.w_bar == Approx(0.051790).epsilon(0).margin(5e-7));
  const ChapmanResult mod0 = solve_chapman(report_chapman_input(0.0, ChapmanForm::rotating));
  const ChapmanResult org19 = solve_chapman(report_chapman_input(0.19, ChapmanForm::original));
  const ChapmanResult org0 = solve_chapman(report_chapman_input(0.0, ChapmanForm::original));
  // Inertial minus Earth-relative range is the ground's motion r_E omega cos(i) t: "about 200 km
  // for L/D 0.19 (recomputed 200.3) and 120 km for L/D 0 (127.1)". 1 km: the recomputation's t is not given.
  const double wg = kReportEarth.radius_m * kReportEarth.omega_rad_s * std::cos(30 * kDeg);
  CHECK(mod19.range_inertial_m - mod19.range_earth_m == Approx(wg * mod19.time_s).epsilon(1e-9));
  CHECK((mod19.range_inertial_m - mod19.range_earth_m) / km == Approx(200.3).epsilon(0).margin(1.5));
  CHECK((mod0.range_inertial_m - mod0.range_earth_m) / km == Approx(127.1).epsilon(0).margin(1.0));
  // The recomputed Q ratios with u^{3/2} in (5.23) ([SLIP] 29): L/D 0.19 over 0: 1.29 (original),
  // 1.28 (modified); original over modified 1.147 (L/D 0.19). Two digits as printed.
  CHECK(org19.end.heat_load_J_m2 / org0.end.heat_load_J_m2 == Approx(1.29).epsilon(0).margin(5e-3));
  CHECK(mod19.end.heat_load_J_m2 / mod0.end.heat_load_J_m2 == Approx(1.28).epsilon(0).margin(5e-3));
  CHECK(org19.end.heat_load_J_m2 / mod19.end.heat_load_J_m2 == Approx(1.147).epsilon(0).margin(5e-4));
  // Conclusion 7: at 90 km q_s is 16-22 % of its maximum and T_ws 0.63-0.68 of its maximum (the
  // recomputed ranges over the four cases; bounds widened by half a unit of the last digit).
  for (const ChapmanResult* c : {&org19, &org0, &mod19, &mod0}) {
    const ChapmanSample& s0 = c->history.front();
    CHECK(s0.altitude_m == Approx(90 * km).epsilon(0).margin(1e-6));
    const double q_ratio = s0.heat_flux_W_m2 / c->max_heat_flux.heat_flux_W_m2;
    const double T_ratio = s0.wall_temperature_K / c->max_heat_flux.wall_temperature_K;
    CAPTURE(q_ratio, T_ratio);
    CHECK(q_ratio >= 0.155);
    CHECK(q_ratio <= 0.225);
    CHECK(T_ratio >= 0.625);
    CHECK(T_ratio <= 0.685);
    // T_ws ~ q_s^(1/4) (5.24): the two ratios are one fact.
    CHECK(T_ratio == Approx(std::pow(q_ratio, 0.25)).epsilon(1e-12));
  }
  // Conclusion 8: the maximum deceleration, "about 3.5 g vs 8 g" (one digit): within 0.5 g.
  CHECK(org19.max_deceleration.deceleration_m_s2 / kStandardGravity_m_s2 == Approx(3.5).epsilon(0).margin(0.5));
  CHECK(org0.max_deceleration.deceleration_m_s2 / kStandardGravity_m_s2 == Approx(8.0).epsilon(0).margin(0.5));
}

TEST_CASE("chapman: the first-order system agrees with Chapman's second-order form (5.14)", "[chapman]") {
  // u z'' - z' + z/u = ((1 - u^2)/(u z)) cos^4 g - sqrt(beta r)(L/D) cos^3 g, with g from (5.15):
  // sin g = (z' - z/u)/sqrt(beta r). Integrated here with fixed-step RK4 in u, independently of
  // the library's adaptive Dormand-Prince on (5.12)-(5.13).
  namespace odeint = boost::numeric::odeint;
  for (double ld : {0.19, 0.0}) {
    CAPTURE(ld);
    const ChapmanInput in = report_chapman_input(ld, ChapmanForm::original);
    const ChapmanResult c = solve_chapman(in);
    const double sbr = in.constants.sqrt_beta_r();
    using S = std::array<double, 2>;
    auto rhs = [&](const S& x, S& dx, double u) {
      const double sg = (x[1] - x[0] / u) / sbr;
      const double cg2 = 1 - sg * sg;
      dx[0] = x[1];
      dx[1] = (x[1] - x[0] / u + (1 - u * u) / (u * x[0]) * cg2 * cg2 - sbr * ld * cg2 * std::sqrt(cg2)) / u;
    };
    const double zi = c.z_i;
    S x{zi, zi / in.u_bar_i + sbr * std::sin(in.gamma_i_rad)};
    odeint::runge_kutta4<S> rk4;
    const double du = -2e-6;
    double u = in.u_bar_i, best_q = 0, best_u = 0;
    const double g = in.constants.gravity_m_s2(), B = in.ballistic_coefficient_m2_kg;
    while (u > c.max_q.u_bar - 0.05) {
      rk4.do_step(rhs, x, u, du);
      u += du;
      const double sg = (x[1] - x[0] / u) / sbr;
      const double q = g / (2 * B) * sbr * u * x[0] / (1 - sg * sg);
      if (q > best_q) best_q = q, best_u = u;
    }
    // RK4 at du = 2e-6 resolves the maximum to ~du^2 q'' in u: 1e-6 relative covers it, and the
    // recomputation's own two-path agreement was 3e-8.
    CHECK(best_q == Approx(c.max_q.dynamic_pressure_Pa).epsilon(1e-6));
    CHECK(best_u == Approx(c.max_q.u_bar).epsilon(0).margin(5e-6));
  }
}

TEST_CASE("chapman: the default initial values from the coast", "[chapman]") {
  // The coast of sec. 4.1a to 90 km gives u_i = 1.00203 and gamma_i = -1.38279 deg (inertial) and
  // 0.94999, -1.45854 deg (relative), the corrected Table 4.1 values.
  const ReferenceOrbit orbit = orbit_from_apsides(287.06 * km, 260.76 * km);
  const KeplerArc arc = kepler_after_burn(orbit, {97.6, *optimal_phi_rad(orbit, 97.6)});
  const auto o = chapman_initial_values(arc, 90 * km, ChapmanForm::original, 30 * kDeg);
  CHECK(o.u_bar == Approx(1.00203).epsilon(0).margin(5e-6));
  CHECK(o.gamma_rad / kDeg == Approx(-1.38279).epsilon(0).margin(5e-6));
  const auto r = chapman_initial_values(arc, 90 * km, ChapmanForm::rotating, 30 * kDeg);
  CHECK(r.u_bar == Approx(0.94999).epsilon(0).margin(5e-5));
  CHECK(r.gamma_rad / kDeg == Approx(-1.45854).epsilon(0).margin(5e-4));
  // The arc rebuilt through the entry point is the coast arc: same eccentricity.
  CHECK(arc_through_entry_point(90 * km, o.u_bar, o.gamma_rad, ChapmanForm::original, 30 * kDeg).eccentricity() ==
        Approx(arc.eccentricity()).epsilon(1e-10));
  CHECK(arc_through_entry_point(90 * km, r.u_bar, r.gamma_rad, ChapmanForm::rotating, 30 * kDeg).eccentricity() ==
        Approx(arc.eccentricity()).epsilon(1e-10));
}

TEST_CASE("chapman: bad input", "[chapman]") {
  ChapmanInput in = report_chapman_input(0.19, ChapmanForm::original);
  auto with = [&](auto f) {
    ChapmanInput c = in;
    f(c);
    return c;
  };
  CHECK_THROWS_AS(solve_chapman(with([](ChapmanInput& c) { c.lift_to_drag = 5; })), capsule::InputError);
  CHECK_THROWS_AS(solve_chapman(with([](ChapmanInput& c) { c.lift_to_drag = std::nan(""); })), capsule::InputError);
  CHECK_THROWS_AS(solve_chapman(with([](ChapmanInput& c) { c.ballistic_coefficient_m2_kg = -1; })), capsule::InputError);
  CHECK_THROWS_AS(solve_chapman(with([](ChapmanInput& c) { c.gamma_i_rad = 0.1; })), capsule::InputError);
  CHECK_THROWS_AS(solve_chapman(with([](ChapmanInput& c) { c.entry_altitude_m = 10e3; })), capsule::InputError);
  // A strongly lifting shallow entry skips: a clear error, not a NaN.
  CHECK_THROWS_AS(solve_chapman(with([](ChapmanInput& c) { c.lift_to_drag = 1.5; })), capsule::InputError);
}

TEST_CASE("chapman: from 120 km the report's quantities still start at 90 km", "[chapman]") {
  for (ChapmanForm form : {ChapmanForm::original, ChapmanForm::rotating}) {
    CAPTURE(form == ChapmanForm::rotating);
    ChapmanInput in;
    in.form = form;
    in.entry_altitude_m = 120 * km;
    // The report's initial values at 120 km (sec. 5.2, from Table 4.1).
    in.u_bar_i = form == ChapmanForm::original ? 0.9997 : 0.9473;
    in.gamma_i_rad = (form == ChapmanForm::original ? -1.3987 : -1.4761) * kDeg;
    in.upper_arc = arc_through_entry_point(120 * km, in.u_bar_i, in.gamma_i_rad, form, in.inclination_rad);
    const ChapmanResult c = solve_chapman(in);
    // The physical initial z (docs/tr651.md): z_i = 2.313e-5 at 120 km (original form, u_i = 0.9997).
    if (form == ChapmanForm::original) CHECK(c.z_i == Approx(2.313e-5).epsilon(0).margin(5e-9));
    CHECK(c.start.altitude_m == Approx(90 * km).epsilon(0).margin(1e-3));
    REQUIRE(c.junction.altitude_m < 90 * km);  // the u-offset junction lies near 83 km
    // Above the junction time and range are the Kepler arc's: the 90-km point is on it.
    const auto k90 = in.upper_arc->at_altitude(90 * km);
    REQUIRE(k90);
    CHECK(c.start.time_s == Approx(k90->time_s).epsilon(1e-9));
    CHECK(c.time_s == Approx(c.end.time_s - k90->time_s).epsilon(1e-12));
    CHECK(c.range_inertial_m == Approx(c.end.range_inertial_m - k90->range_m).epsilon(1e-12));
    CHECK(c.heat_load_J_m2 < c.end.heat_load_J_m2);  // the heat above 90 km is left out, as the report does
  }
}

TEST_CASE("chapman: the maxima are the highest peaks of an oscillating lifting solution", "[chapman]") {
  // From L/D 0.25 the solution skips gently (phugoid): the first local peak of q near 63 km is
  // not the largest. The reported maxima must be at least the largest sampled value (the history
  // is every 0.002 in u-bar; the refined maximum lies between samples, so it can only be higher).
  for (double ld : {0.25, 0.3}) {
    CAPTURE(ld);
    const ChapmanResult c = solve_chapman(report_chapman_input(ld, ChapmanForm::original));
    double q = 0, a = 0, h = 0;
    for (const ChapmanSample& s : c.history) {
      q = std::max(q, s.dynamic_pressure_Pa);
      a = std::max(a, s.deceleration_m_s2);
      h = std::max(h, s.heat_flux_W_m2);
    }
    CHECK(c.max_q.dynamic_pressure_Pa >= q);
    CHECK(c.max_deceleration.deceleration_m_s2 >= a);
    CHECK(c.max_heat_flux.heat_flux_W_m2 >= h);
    // ... and above it only by what the sampling misses (1e-3 relative between samples).
    CHECK(c.max_q.dynamic_pressure_Pa == Approx(q).epsilon(1e-3));
  }
}
