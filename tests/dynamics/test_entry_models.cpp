// Two paths that must agree: the point-mass simulation against Kepler's closed form with the
// atmosphere switched off, and against Chapman's solution in the same exponential atmosphere
// with the point mass flying Chapman's own model (constant r and g), where only Chapman's
// approximations I and II separate them (TR-651 sec. 5.1).
#include <catch2/catch.hpp>

#include <cmath>

#include "capsule/common/angles.hpp"
#include "capsule/dynamics/atmosphere.hpp"
#include "capsule/dynamics/chapman.hpp"
#include "capsule/dynamics/orbit.hpp"
#include "capsule/dynamics/point_mass.hpp"

using capsule::kDeg;
using namespace capsule::dynamics;

namespace {
constexpr double km = 1e3;
}  // namespace

TEST_CASE("entry models: the point mass in vacuum is the Kepler arc", "[entry_models]") {
  const ReferenceOrbit orbit = orbit_from_apsides(287.06 * km, 260.76 * km);
  const KeplerArc arc = kepler_after_burn(orbit, {97.6, *optimal_phi_rad(orbit, 97.6)});
  const ExponentialAtmosphere vacuum(1e-30);
  EntryOptions opt;
  opt.atmosphere = &vacuum;
  opt.rotating_atmosphere = false;
  opt.relative_tolerance = 1e-12;
  opt.absolute_tolerance = 1e-15;
  opt.output_interval_s = 0;
  for (double H : {120.0, 90.0, 0.5}) {
    CAPTURE(H);
    opt.end_altitude_m = H * km;
    const EntryResult r = simulate_entry(
        planar_state_from(arc.start().radius_m - kReportEarth.radius_m, arc.start().speed_m_s, arc.start().flight_path_rad),
        ConstantAerodynamics(1e-3, 0.0), opt);
    const auto k = arc.at_altitude(H * km);
    REQUIRE(k);
    REQUIRE(r.reached_end_altitude);
    // At relative tolerance 1e-12 over ~1900 s the integration error is ~1e-9 of the state:
    // 1e-4 s in time, 1e-5 m/s in speed, 1e-8 rad in angle, 0.1 m in range.
    CHECK(r.final.time_s == Approx(k->time_s).epsilon(0).margin(1e-4));
    CHECK(r.final.speed_m_s == Approx(k->speed_m_s).epsilon(0).margin(1e-5));
    CHECK(r.final.flight_path_rad == Approx(k->flight_path_rad).epsilon(0).margin(1e-8));
    CHECK(r.final.range_inertial_m == Approx(k->range_m).epsilon(0).margin(0.1));
  }
}

TEST_CASE("entry models: the point mass flying Chapman's model agrees with Chapman", "[entry_models]") {
  const ExponentialAtmosphere atm;  // the report's rho0 and scale height, as Chapman's constants
  for (ChapmanForm form : {ChapmanForm::original, ChapmanForm::rotating}) {
    for (double ld : {0.19, 0.0}) {
      CAPTURE(ld, form == ChapmanForm::rotating);
      ChapmanInput in;
      in.lift_to_drag = ld;
      in.form = form;
      in.u_bar_i = form == ChapmanForm::original ? 1.0020 : 0.9500;
      in.gamma_i_rad = (form == ChapmanForm::original ? -1.3821 : -1.4578) * kDeg;
      const ChapmanResult c = solve_chapman(in);

      EntryOptions opt;
      opt.atmosphere = &atm;
      opt.gravity = GravityModel::constant;
      opt.constant_gravity_m_s2 = in.constants.gravity_m_s2();
      opt.constant_radius_m = in.constants.radius_m;
      opt.rotating_atmosphere = form == ChapmanForm::rotating;
      opt.output_interval_s = 0;
      // Chapman's u-bar is the horizontal speed over sqrt(g r): the same start.
      const double V = in.u_bar_i * in.constants.circular_speed_m_s() / std::cos(in.gamma_i_rad);
      const PlanarState s0 = form == ChapmanForm::original
                                 ? planar_state_from(90 * km, V, in.gamma_i_rad)
                                 : planar_state_from_relative(90 * km, V, in.gamma_i_rad, in.inclination_rad);
      const EntryResult p = simulate_entry(s0, ConstantAerodynamics(in.ballistic_coefficient_m2_kg, ld), opt);
      REQUIRE(p.reached_end_altitude);
      // What separates them: assumption II drops L sin(gamma) against D cos(gamma) in du/dt, a
      // relative (L/D) |tan gamma| (1.2 % at the lifting maximum, gamma -3.5 deg), and assumption I
      // drops uv/r, which near the maximum is a few 1e-3 (0.3 % measured for L/D = 0). Tolerance:
      // 0.6 % plus 1.5 (L/D) |tan gamma| at Chapman's maximum.
      const double tol = 0.006 + 1.5 * std::abs(ld * std::tan(c.max_q.gamma_rad));
      CHECK(p.max_q.dynamic_pressure_Pa == Approx(c.max_q.dynamic_pressure_Pa).epsilon(tol));
      CHECK(p.max_deceleration.drag_deceleration_m_s2 == Approx(c.max_deceleration.deceleration_m_s2).epsilon(tol));
      CHECK(p.max_heat_flux.heat_flux_W_m2 == Approx(c.max_heat_flux.heat_flux_W_m2).epsilon(tol));
      // The altitude of the maximum: 0.11 km apart at most (lifting); 0.15 km covers it.
      CHECK(p.max_q.altitude_m / km == Approx(c.max_q.altitude_m / km).epsilon(0).margin(0.15));
    }
  }
}

TEST_CASE("entry models: Table 4.2, Kepler and the spherical-Earth simulation from the burn", "[entry_models]") {
  const ReferenceOrbit orbit = orbit_from_apsides(287.06 * km, 260.76 * km);
  const KeplerArc arc = kepler_after_burn(orbit, {97.6, *optimal_phi_rad(orbit, 97.6)});
  const double inc = 30 * kDeg;
  // The correct Kepler solution at 120 km (recomputed, docs/tr651.md): V 7.82984, V~ (= V - w) 7.41948 km/s,
  // Hdot -191.545 m/s, gamma -1.4018, gamma~ -1.4793 deg, t 19.878 min.
  const auto k120 = arc.at_altitude(120 * km);
  REQUIRE(k120);
  const double r120 = kReportEarth.radius_m + 120 * km;
  const RelativeVelocity rel = relative_velocity(r120, k120->speed_m_s, k120->flight_path_rad, inc);
  CHECK(k120->speed_m_s / km == Approx(7.82984).epsilon(0).margin(5e-6));
  CHECK(rel.speed_report_m_s / km == Approx(7.41948).epsilon(0).margin(5e-6));
  CHECK(k120->speed_m_s * std::sin(k120->flight_path_rad) == Approx(-191.545).epsilon(0).margin(5e-4));

  // The spherical-Earth simulation of Table 4.2 is the point mass from the burn through the
  // atmosphere (the report's US 1966; US76 here, which differs little above 90 km).
  const StandardAtmosphere1976 us76;
  for (double ld : {0.19, 0.0}) {
    CAPTURE(ld);
    EntryOptions opt;
    opt.atmosphere = &us76;
    opt.inclination_rad = inc;
    opt.end_altitude_m = 90 * km;
    opt.altitude_events_m = {120 * km};
    opt.output_interval_s = 0;
    const EntryResult r = simulate_entry(planar_state_from(orbit.height_m, arc.start().speed_m_s, arc.start().flight_path_rad),
                                         ConstantAerodynamics(1.46045e-3, ld), opt);
    REQUIRE(r.reached_end_altitude);
    REQUIRE(r.altitude_crossings.size() == 1);
    const EntrySample& s120 = r.altitude_crossings[0].at;
    // Above 120 km drag is invisible at table precision (docs/tr651.md: the spherical-Earth column
    // equals the correct Kepler one to 1e-5): V 7.8297, V~ 7.4196 km/s, gamma -1.4019 deg, t 19.878 min.
    CHECK(s120.speed_m_s / km == Approx(7.8297).epsilon(0).margin(1e-4));
    CHECK(s120.flight_path_rad / kDeg == Approx(-1.4019).epsilon(0).margin(5e-4));
    CHECK(s120.time_s / 60 == Approx(19.878).epsilon(0).margin(1e-3));
    CHECK(s120.speed_m_s / k120->speed_m_s == Approx(1.0).epsilon(0).margin(2e-5));
    // At 90 km (Table 4.2b, spherical Earth): V 7.8586, t 22.495 (L/D 0.19) / 22.490 (L/D 0) min,
    // Hdot -188.81 / -190.23 m/s. Between 120 and 90 km the drag acts and the two atmospheres
    // differ by some 10 %: 1 m/s in V, 0.01 min in t, 1 m/s in Hdot.
    const EntrySample& s90 = r.final;
    CHECK(s90.speed_m_s / km == Approx(7.8586).epsilon(0).margin(1e-3));
    CHECK(s90.time_s / 60 == Approx(ld > 0 ? 22.495 : 22.490).epsilon(0).margin(0.01));
    CHECK(s90.speed_m_s * std::sin(s90.flight_path_rad) == Approx(ld > 0 ? -188.81 : -190.23).epsilon(0).margin(1.0));
  }
}
