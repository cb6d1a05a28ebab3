// Deorbit, Kepler coast, two burns and the J2 correction against the worked numbers of
// TR-651 chapters 3-4. Where docs/tr651.md lists a slip, the test asserts the corrected value
// and, where it can, shows how the printed one arose.
#include <catch2/catch.hpp>

#include <cmath>

#include "capsule/common/angles.hpp"
#include "capsule/dynamics/orbit.hpp"
#include "capsule/common/error.hpp"

using capsule::kDeg;
using namespace capsule::dynamics;
using capsule::kPi;

namespace {
constexpr double km = 1e3;
// Gemini XII (sec. 3a): H_a, H_p and the retro dV.
const ReferenceOrbit kGemini = orbit_from_apsides(287.06 * km, 260.76 * km);
constexpr double kGeminiDv = 97.6;
// The recomputed values (docs/tr651.md) carry 5-6 digits; half a unit of the last printed digit is
// the tolerance unless a line says otherwise.
}  // namespace

TEST_CASE("deorbit: Gemini XII reference orbit (sec. 3a)", "[orbit][deorbit]") {
  CHECK(kGemini.semi_major_axis_m / km == Approx(6652.07).epsilon(0).margin(0.005));
  CHECK(kGemini.eccentricity == Approx(0.0019768).epsilon(0).margin(5e-8));
  CHECK(kGemini.mean_motion_rad_s == Approx(1.163685e-3).epsilon(0).margin(5e-10));
  CHECK(kGemini.height_m / km == Approx(273.91).epsilon(0).margin(0.005));
  CHECK(1.0 / euler_hill_k(kGemini, kGeminiDv) == Approx(0.306201).epsilon(0).margin(5e-7));
}

TEST_CASE("deorbit: optimal phi and arrival by Euler-Hill (3.1)-(3.10)", "[orbit][deorbit]") {
  const double phi = *optimal_phi_rad(kGemini, kGeminiDv);
  CHECK(std::cos(phi) == Approx(0.968472).epsilon(0).margin(5e-7));
  CHECK(std::sin(phi) == Approx(0.249123).epsilon(0).margin(5e-7));  // printed 0.249121: 2e-6 rounding
  CHECK(phi / kDeg == Approx(14.4256).epsilon(0).margin(5e-5));
  const auto a = euler_hill_arrival(kGemini, {kGeminiDv, phi});
  REQUIRE(a.reaches_ground);
  CHECK(a.nT_rad == Approx(2.191285).epsilon(0).margin(5e-7));
  CHECK(a.T_s / 60 == Approx(31.3843).epsilon(0).margin(5e-5));
  CHECK(a.y_T_m / km == Approx(335.717).epsilon(0).margin(5e-4));
  CHECK(a.range_m / km == Approx(14312.1).epsilon(0).margin(0.05));
  // x(T) = -H is the arrival condition (3.3): the (3.2) trajectory passes through the ground.
  CHECK(euler_hill_position_m(kGemini, {kGeminiDv, phi}, a.T_s).x() == Approx(-kGemini.height_m).epsilon(0).margin(1e-6));
  // (3.7) is (3.2) simplified with the stationarity (3.8): equal at phi*, not elsewhere.
  CHECK(euler_hill_y_T_at_optimum_m(kGemini, {kGeminiDv, phi}, a.T_s) == Approx(a.y_T_m).epsilon(1e-12));
  const auto off = euler_hill_arrival(kGemini, {kGeminiDv, 2 * phi});
  CHECK(std::abs(euler_hill_y_T_at_optimum_m(kGemini, {kGeminiDv, 2 * phi}, off.T_s) - off.y_T_m) > 10 * km);
  // phi* is the minimum of T(phi) (3.8): neighbours arrive later.
  CHECK(euler_hill_arrival(kGemini, {kGeminiDv, phi + 0.01}).T_s > a.T_s);
  CHECK(euler_hill_arrival(kGemini, {kGeminiDv, phi - 0.01}).T_s > a.T_s);
  // tan(nT*/2) = c_phi* / (2 s_phi*) (3.9)
  CHECK(std::tan(a.nT_rad / 2) == Approx(std::cos(phi) / (2 * std::sin(phi))).epsilon(1e-12));
}

TEST_CASE("deorbit: dV-error sensitivity (3.12)-(3.13), corrected", "[orbit][deorbit]") {
  const double phi = *optimal_phi_rad(kGemini, kGeminiDv);
  const auto a = euler_hill_arrival(kGemini, {kGeminiDv, phi});
  // [SLIP] 4: printed -2.2885 (from nH/dV = 3.275); the exact k gives -2.2821.
  CHECK(a.dnT_d_eps_rad == Approx(-2.2821).epsilon(0).margin(5e-5));
  CHECK(std::abs(a.dnT_d_eps_rad - -2.2885) > 5e-3);
  CHECK(0.01 * a.dRange_d_eps_m / km == Approx(-145.6).epsilon(0).margin(0.05));
  // Against a finite difference of the exact arrival: dV (1 +- 1e-5), central, error O(1e-10).
  const double h = 1e-5;
  const double up = euler_hill_arrival(kGemini, {kGeminiDv * (1 + h), phi}).nT_rad;
  const double dn = euler_hill_arrival(kGemini, {kGeminiDv * (1 - h), phi}).nT_rad;
  CHECK((up - dn) / (2 * h) == Approx(a.dnT_d_eps_rad).epsilon(1e-8));
}

TEST_CASE("deorbit: the effect of phi (sec. 3b)", "[orbit][deorbit]") {
  const double phi_star = *optimal_phi_rad(kGemini, kGeminiDv);
  const auto best = euler_hill_arrival(kGemini, {kGeminiDv, phi_star});
  const double rE = kReportEarth.radius_m;
  // phi = 0: [OCR/SLIP] 5, p = sqrt(k/(4-k)) = 2.1091 (printed 2.1151).
  const auto zero = euler_hill_arrival(kGemini, {kGeminiDv, 0.0});
  const double k = euler_hill_k(kGemini, kGeminiDv);
  CHECK(std::tan(zero.nT_rad / 2) == Approx(std::sqrt(k / (4 - k))).epsilon(1e-12));
  CHECK(std::tan(zero.nT_rad / 2) == Approx(2.1091).epsilon(0).margin(5e-5));
  CHECK(zero.nT_rad == Approx(2.25611).epsilon(0).margin(5e-6));
  CHECK((zero.T_s - best.T_s) / 60 == Approx(0.928).epsilon(0).margin(5e-4));
  CHECK((zero.nT_rad - best.nT_rad) * rE / km == Approx(413.5).epsilon(0).margin(0.05));
  CHECK((zero.range_m - best.range_m) / km == Approx(385.7).epsilon(0).margin(0.05));  // with the y_T change, (3.2)
  // phi = 2 phi* [VERIFIED].
  const auto twice = euler_hill_arrival(kGemini, {kGeminiDv, 2 * phi_star});
  CHECK(2 * phi_star / kDeg == Approx(28.851).epsilon(0).margin(5e-4));
  CHECK(std::tan(twice.nT_rad / 2) == Approx(2.19619).epsilon(0).margin(5e-6));
  CHECK(twice.nT_rad == Approx(2.28703).epsilon(0).margin(5e-6));
  CHECK((twice.T_s - best.T_s) / 60 == Approx(1.3713).epsilon(0).margin(5e-5));
  CHECK((twice.nT_rad - best.nT_rad) * rE / km == Approx(610.7).epsilon(0).margin(0.05));
  CHECK((twice.range_m - best.range_m) / km == Approx(691).epsilon(0).margin(0.5));
  // The phi limit: [SLIP] 6, 38.06 deg (printed 37.81 needs k = 3.2751).
  const double lim = *phi_limit_rad(kGemini, kGeminiDv);
  CHECK(lim / kDeg == Approx(38.06).epsilon(0).margin(5e-3));
  CHECK(euler_hill_arrival(kGemini, {kGeminiDv, lim - 1e-6}).reaches_ground);
  CHECK_FALSE(euler_hill_arrival(kGemini, {kGeminiDv, lim + 1e-6}).reaches_ground);
}

TEST_CASE("deorbit: an upward burn arrives after half a revolution", "[orbit][deorbit]") {
  // phi = -37 deg (dV 15 % above the horizontal): 4 c_phi < k, both roots of (3.4) negative, the
  // arrival at nT in (pi, 2 pi). Check it on the CW trajectory (3.2) itself: x(T) = -H there and
  // x > -H before (scanned at 1e-4 of the arc).
  const RetroBurn burn{kGeminiDv, -37 * kDeg};
  const auto a = euler_hill_arrival(kGemini, burn);
  REQUIRE(a.reaches_ground);
  CHECK(a.nT_rad > kPi);
  CHECK(euler_hill_position_m(kGemini, burn, a.T_s).x() == Approx(-kGemini.height_m).epsilon(1e-9));
  for (int i = 1; i < 10000; ++i) {
    const double t = a.T_s * i / 10000.0;
    if (euler_hill_position_m(kGemini, burn, t).x() <= -kGemini.height_m) FAIL("reached earlier at t = " << t);
  }
  CHECK(a.nT_rad == Approx(3.2896).epsilon(0).margin(5e-5));  // the review's independent root
}

TEST_CASE("deorbit: the minimum dV (3.11) and what does not reach the ground", "[orbit][deorbit]") {
  const double dv_min = minimum_deorbit_dv_m_s(kGemini);
  CHECK(dv_min == Approx(0.25 * kGemini.mean_motion_rad_s * kGemini.height_m).epsilon(1e-15));
  // At equality phi* = 0: a Hohmann-type transfer with perigee at the ground, half an orbit (nT = pi).
  CHECK(*optimal_phi_rad(kGemini, dv_min * (1 + 1e-12)) == Approx(0.0).epsilon(0).margin(2e-6));
  CHECK(euler_hill_arrival(kGemini, {dv_min * (1 + 1e-9), 0.0}).nT_rad == Approx(kPi).epsilon(0).margin(1e-3));
  CHECK_FALSE(optimal_phi_rad(kGemini, 0.9 * dv_min).has_value());
  CHECK_FALSE(phi_limit_rad(kGemini, 0.9 * dv_min).has_value());
  const auto a = euler_hill_arrival(kGemini, {0.9 * dv_min, 0.0});
  CHECK_FALSE(a.reaches_ground);
  CHECK(std::isfinite(a.k));
  CHECK_THROWS_AS(euler_hill_arrival(kGemini, {-1.0, 0.0}), capsule::InputError);
  CHECK_THROWS_AS(euler_hill_arrival(kGemini, {std::nan(""), 0.0}), capsule::InputError);
  CHECK_THROWS_AS(euler_hill_arrival(kGemini, {kGeminiDv, 95 * kDeg}), capsule::InputError);
  CHECK_THROWS_AS(circular_orbit(-5 * km), capsule::InputError);
  CHECK_THROWS_AS(orbit_from_apsides(200 * km, 300 * km), capsule::InputError);
}

TEST_CASE("coast: Kepler motion after the Gemini burn (sec. 4.1a)", "[orbit][kepler]") {
  const double phi = *optimal_phi_rad(kGemini, kGeminiDv);
  const KeplerArc arc = kepler_after_burn(kGemini, {kGeminiDv, phi});
  CHECK(kGemini.circular_speed_m_s / km == Approx(7.740917).epsilon(0).margin(5e-7));
  CHECK(arc.start().flight_path_rad == Approx(-3.17985e-3).epsilon(0).margin(5e-9));
  CHECK(arc.start().speed_m_s / km == Approx(7.646433).epsilon(0).margin(5e-7));
  CHECK(arc.K1_m2_s2() / 1e6 == Approx(-30.68783).epsilon(0).margin(5e-6));
  CHECK(arc.K2_m2_s() / 1e6 == Approx(50864.35).epsilon(0).margin(5e-3));
  CHECK(arc.semi_latus_rectum_m() / km == Approx(6490.61).epsilon(0).margin(5e-3));
  // [SLIP] 10: r_a 6653.42 and e 0.024470 (printed 6653.97 and 0.02456, from (4.7) with
  // K1 and K2 rounded to 5-6 digits). The printed invariants reproduce the printed r_a:
  CHECK(arc.apogee_radius_m() / km == Approx(6653.42).epsilon(0).margin(5e-3));
  CHECK(arc.eccentricity() == Approx(0.024470).epsilon(0).margin(5e-7));
  CHECK(apogee_radius_cancelling_m(-30.688, 50864.1, 398604.0) == Approx(6653.95).epsilon(0).margin(0.02));
  // In double precision (4.7) loses only ~1e-12 of the 6e-4 difference: both paths agree.
  CHECK(apogee_radius_cancelling_m(arc.K1_m2_s2(), arc.K2_m2_s(), kReportEarth.mu_m3_s2) ==
        Approx(arc.apogee_radius_m()).epsilon(1e-9));
  CHECK(arc.start().true_anomaly_rad == Approx(3.26873).epsilon(0).margin(5e-6));
  CHECK(arc.start().eccentric_anomaly_rad == Approx(3.27187).epsilon(0).margin(5e-6));
  CHECK(arc.semi_major_axis_m() / km == Approx(6494.50).epsilon(0).margin(5e-3));
  CHECK(arc.mean_motion_rad_s() == Approx(1.206292e-3).epsilon(0).margin(5e-10));
  CHECK(arc.start().time_since_periapsis_s == Approx(2714.97).epsilon(0).margin(5e-3));

  const auto ground = arc.at_altitude(0.0);
  REQUIRE(ground);
  // [SLIP] 11: theta2* 5.51688 (printed 5.56572 = 2 pi - 0.71747, the acos omitted).
  CHECK(ground->true_anomaly_rad == Approx(5.51688).epsilon(0).margin(5e-6));
  // The author's p = 6490.55 and e = 0.02456 without the acos give his 5.56572.
  CHECK(2 * kPi - (6490.55 - 6378.16) / (6378.16 * 0.02456) == Approx(5.56572).epsilon(0).margin(5e-6));
  CHECK(ground->eccentric_anomaly_rad == Approx(5.53370).epsilon(0).margin(5e-6));
  CHECK(ground->time_since_periapsis_s == Approx(4601.18).epsilon(0).margin(5e-3));
  CHECK(ground->time_s / 60 == Approx(31.437).epsilon(0).margin(5e-4));
  CHECK(ground->range_m / km == Approx(14339.1).epsilon(0).margin(0.05));
  // Euler-Hill is within 0.17 % (T*) and 0.19 % (R_a) of Kepler, as recomputed (docs/tr651.md).
  const auto eh = euler_hill_arrival(kGemini, {kGeminiDv, phi});
  CHECK(std::abs(eh.T_s / ground->time_s - 1) == Approx(0.0017).epsilon(0).margin(5e-5));
  CHECK(std::abs(eh.range_m / ground->range_m - 1) == Approx(0.0019).epsilon(0).margin(5e-5));
}

TEST_CASE("coast: Kepler state at 90 km and the air-relative velocity (4.14)-(4.15)", "[orbit][kepler]") {
  const double phi = *optimal_phi_rad(kGemini, kGeminiDv);
  const KeplerArc arc = kepler_after_burn(kGemini, {kGeminiDv, phi});
  const auto p = arc.at_altitude(90 * km);
  REQUIRE(p);
  const double r = kReportEarth.radius_m + 90 * km;
  const double vc = std::sqrt(kReportEarth.mu_m3_s2 / r);
  // The recomputation prints 7.866064, but its own r1 and V1 in the energy equation (4.5) give
  // 7.866096, and so does its V~ = V - w = 7.45762 below: a digit slip there (docs/tr651.md).
  CHECK(p->speed_m_s / km == Approx(7.866096).epsilon(0).margin(5e-7));
  // Energy (4.5) gives the same speed: an independent path.
  const double V1 = arc.start().speed_m_s;
  CHECK(p->speed_m_s == Approx(std::sqrt(V1 * V1 + 2 * kReportEarth.mu_m3_s2 * (1 / r - 1 / arc.start().radius_m))).epsilon(1e-13));
  // (4.6), acos(K2 / (r V)), agrees with the stable atan2 form (to its conditioning).
  CHECK(p->flight_path_rad == Approx(-std::acos(arc.K2_m2_s() / (r * p->speed_m_s))).epsilon(0).margin(1e-7));
  CHECK(p->flight_path_rad / kDeg == Approx(-1.38279).epsilon(0).margin(5e-6));
  CHECK(vc / km == Approx(7.85020).epsilon(0).margin(5e-6));
  CHECK(p->true_anomaly_rad == Approx(4.85469).epsilon(0).margin(5e-6));
  CHECK(p->eccentric_anomaly_rad == Approx(4.87888).epsilon(0).margin(5e-6));
  CHECK(p->time_since_periapsis_s == Approx(4064.53).epsilon(0).margin(5e-3));
  CHECK(p->time_s / 60 == Approx(22.4926).epsilon(0).margin(5e-5));
  CHECK(p->range_m / km == Approx(10115.5).epsilon(0).margin(0.05));
  const auto rel = relative_velocity(r, p->speed_m_s, p->flight_path_rad, 30 * kDeg);
  CHECK(rel.air_speed_m_s / km == Approx(0.408474).epsilon(0).margin(5e-7));
  CHECK(rel.speed_report_m_s / km == Approx(7.45762).epsilon(0).margin(5e-6));  // V - w (4.15)
  // The vector difference |(V sin g, V cos g - w)| exceeds V - w by V w (1 - cos g) / V~ (law of
  // cosines), 0.13 m/s here; the report's 4-5 digits do not see it.
  const double g = p->flight_path_rad;
  CHECK(rel.speed_m_s - rel.speed_report_m_s ==
        Approx(p->speed_m_s * rel.air_speed_m_s * (1 - std::cos(g)) / rel.speed_m_s).epsilon(1e-4));
  CHECK(rel.speed_m_s / vc == Approx(0.94999).epsilon(0).margin(5e-5));
  CHECK(rel.flight_path_report_rad / kDeg == Approx(-1.45854).epsilon(0).margin(5e-5));
  CHECK(rel.flight_path_rad / kDeg == Approx(-1.45854).epsilon(0).margin(5e-4));
  // [SLIP] 8: the printed rate 7.2722e-5 (solar day) gives w = 0.4074, not Table 4.1's 0.4085.
  Planet solar = kReportEarth;
  solar.omega_rad_s = kSolarDayRate_rad_s;
  CHECK(relative_velocity(r, p->speed_m_s, p->flight_path_rad, 30 * kDeg, solar).air_speed_m_s / km ==
        Approx(0.4074).epsilon(0).margin(5e-5));
}

TEST_CASE("coast: Table 4.1 columns 274, 120 and 90 km", "[orbit][kepler]") {
  const double phi = *optimal_phi_rad(kGemini, kGeminiDv);
  const KeplerArc arc = kepler_after_burn(kGemini, {kGeminiDv, phi});
  struct Column { double H_km, Vc, V, w, V_Vc, Vrel_Vc, gamma_deg, gamma_rel_deg, t_min; };
  // Printed values, with the corrections of docs/tr651.md in place (gamma, gamma-tilde and t at 120 and
  // 90 km: the printed t follows the e slip). 274 km is the burn point itself (273.91 km).
  const Column cols[] = {
      {273.91, 7.7409, 7.6464, 0.4201, 0.9878, 0.9335, -0.1822, -0.1928, 0.0},
      {120.0, 7.8321, 7.8298, 0.4104, 0.9997, 0.9473, -1.4018, -1.4793, 19.878},
      {90.0, 7.8502, 7.8661, 0.4085, 1.0020, 0.9500, -1.3828, -1.4585, 22.493},
  };
  for (const Column& c : cols) {
    CAPTURE(c.H_km);
    const auto p = arc.at_altitude(c.H_km * km);
    REQUIRE(p);
    const double r = kReportEarth.radius_m + c.H_km * km;
    const double vc = std::sqrt(kReportEarth.mu_m3_s2 / r);
    const auto rel = relative_velocity(r, p->speed_m_s, p->flight_path_rad, 30 * kDeg);
    // Half a unit of the 4th decimal (5th for t), with 1e-5 for the printed rounding of the recomputation.
    CHECK(vc / km == Approx(c.Vc).epsilon(0).margin(6e-5));
    CHECK(p->speed_m_s / km == Approx(c.V).epsilon(0).margin(6e-5));
    CHECK(rel.air_speed_m_s / km == Approx(c.w).epsilon(0).margin(6e-5));
    CHECK(p->speed_m_s / vc == Approx(c.V_Vc).epsilon(0).margin(6e-5));
    CHECK(rel.speed_m_s / vc == Approx(c.Vrel_Vc).epsilon(0).margin(6e-5));
    CHECK(p->flight_path_rad / kDeg == Approx(c.gamma_deg).epsilon(0).margin(6e-5));
    CHECK(rel.flight_path_rad / kDeg == Approx(c.gamma_rel_deg).epsilon(0).margin(1e-4));
    CHECK(p->time_s / 60 == Approx(c.t_min).epsilon(0).margin(6e-4));
  }
  // Above the burn point the descending arc has already passed: no answer, not a wrong one.
  CHECK_FALSE(arc.at_altitude(275.0 * km).has_value());
  // Below the perigee (-42.6 km: the arc meets the ground) there is no point either.
  CHECK_FALSE(arc.at_altitude(-100.0 * km).has_value());
}

TEST_CASE("coast: the two-burn scheme of sec. 4.1b cannot reach the ground", "[orbit][twoburn]") {
  TwoBurnInput in;
  in.single_burn_phi_rad = *optimal_phi_rad(kGemini, kGeminiDv);
  const TwoBurnResult r = two_burn(in);
  CHECK(r.retro_pack_mass_kg == Approx(411.20).epsilon(0).margin(5e-3));
  CHECK(r.dv1_m_s == Approx(48.800).epsilon(0).margin(5e-4));
  CHECK(r.dv2_m_s == Approx(49.761).epsilon(0).margin(5e-4));
  // [SLIP] 15: printed 0.012599; the recomputed 0.012573 rounds V_a (see the perigee below): 1e-5.
  CHECK(r.eccentricity == Approx(0.012573).epsilon(0).margin(1e-5));
  // Printed 108.38 (from the K2 slip). The recomputed 108.7 rounds V_a to 7.6921 (1.7e-5 km/s low),
  // which moves r_p by about 4 r dV/V = 0.06 km: hence 0.1 km.
  CHECK(r.perigee_height_m / km == Approx(108.7).epsilon(0).margin(0.1));
  CHECK(r.perigee_speed_m_s / km == Approx(7.8879).epsilon(0).margin(5e-5));
  CHECK(r.dv2a_m_s / km == Approx(0.0491).epsilon(0).margin(5e-5));
  CHECK(r.dv2_left_m_s / km == Approx(0.00065).epsilon(0).margin(1e-4));        // 0.0006-0.0007
  CHECK(r.dv_min_m_s / km == Approx(0.0328).epsilon(0).margin(1e-4));           // 0.03274 at 108.38 km
  CHECK_FALSE(r.reaches_ground);
  // Joining the single-burn arc at the perigee height needs an almost radial burn slightly
  // forward of normal: dV sin phi = -V1 sin g1 = 0.1917 km/s and dV cos phi < 0 ([SLIP] 17,
  // the printed angle is the supplement). That is twice Gemini's whole dV.
  CHECK(r.phi2_rad / kDeg > 90.0);
  CHECK(r.phi2_rad / kDeg < 91.0);
  CHECK(r.dv2b_m_s / km == Approx(0.1917).epsilon(0).margin(5e-4));
  CHECK(r.dv2b_m_s > 1.9 * kGeminiDv);
}

TEST_CASE("coast: J2 by the Euler-Hill equations (4.16)-(4.17)", "[orbit][j2]") {
  // The report's a' and n' (sec. 4.2): 6494.47 km and 1.2063e-3 rad/s; i = 30 deg; theta0 = 0.
  const double a = 6494.47 * km, n = 1.2063e-3, inc = 30 * kDeg;
  const HillState f0 = j2_forced_perturbation(a, n, inc, 0.0);
  CHECK(kReportEarth.j2 * a * std::pow(kReportEarth.radius_m / a, 2) / km == Approx(6.77758).epsilon(0).margin(5e-6));
  CHECK(f0.x_m / km == Approx(2.54159).epsilon(0).margin(5e-6));
  CHECK(f0.y_m == 0.0);
  CHECK(f0.vx_m_s == 0.0);
  CHECK(f0.vy_m_s / km == Approx(3.57691e-3).epsilon(0).margin(5e-9));  // [OCR] 19: printed without 1e-3
  const double th = 1.41385;
  const HillState f = j2_forced_perturbation(a, n, inc, th);
  CHECK(f.x_m / km == Approx(1.71509).epsilon(0).margin(5e-6));
  CHECK(f.y_m / km == Approx(0.065396).epsilon(0).margin(5e-7));  // [OCR] 18: 1/2 would give 0.2616
  CHECK(f.vx_m_s / km == Approx(-0.394435e-3).epsilon(0).margin(5e-10));
  CHECK(f.vy_m_s / km == Approx(1.582895e-3).epsilon(0).margin(5e-10));

  const double t = th / n;
  const Eigen::Matrix4d m = cw_transition_inertial(n, t);
  CHECK(m(0, 0) == Approx(1.843697).epsilon(0).margin(5e-7));
  CHECK(m(0, 3) == Approx(1398.818).epsilon(0).margin(5e-4));
  CHECK(m(1, 0) == Approx(-2.266132).epsilon(0).margin(5e-7));
  CHECK(m(1, 3) == Approx(-240.996).epsilon(0).margin(5e-4));  // [SLIP] 20: printed +241.00
  CHECK(m(2, 0) == Approx(3.92511e-3).epsilon(0).margin(5e-9));
  CHECK(m(2, 3) == Approx(2.26613).epsilon(0).margin(5e-6));
  CHECK(m(3, 0) == Approx(-1.01775e-3).epsilon(0).margin(5e-9));
  CHECK(m(3, 3) == Approx(-0.68739).epsilon(0).margin(5e-6));
  // The matrix is the CW solution: it propagates a state as the CW equations do. Check it
  // against its own composition (a flow: Phi(t1 + t2) = Phi(t2) Phi(t1)) and Phi(0) = I.
  CHECK((cw_transition_inertial(n, 0.0) - Eigen::Matrix4d::Identity()).norm() < 1e-15);
  CHECK((cw_transition_inertial(n, 700.0) * cw_transition_inertial(n, 472.0) - cw_transition_inertial(n, 1172.0))
            .norm() < 1e-9 * cw_transition_inertial(n, 1172.0).norm());

  const HillState d = contact_orbit_deviation(a, n, inc, 0.0, t);
  CHECK(d.x_m / km == Approx(-9.68937).epsilon(0).margin(2e-4));  // [SLIP] 21: printed -9.68290
  CHECK(d.y_m / km == Approx(6.62160).epsilon(0).margin(2e-4));   // [SLIP] 20: printed 4.89734 follows the +241
  CHECK(d.vx_m_s / km == Approx(-18.0818e-3).epsilon(0).margin(5e-8));
  CHECK(d.vy_m_s / km == Approx(5.04546e-3).epsilon(0).margin(5e-8));
}

TEST_CASE("coast: the J2-corrected initial state", "[orbit][j2]") {
  const double phi = *optimal_phi_rad(kGemini, kGeminiDv);
  const KeplerArc arc = kepler_after_burn(kGemini, {kGeminiDv, phi});
  const auto s = j2_corrected_initial_state(arc, 30 * kDeg);
  CHECK(s.radius_m - arc.start().radius_m == Approx(s.correction.x_m).epsilon(1e-12));
  CHECK(s.correction.x_m / km == Approx(2.5416).epsilon(0).margin(1e-4));  // a' = 6494.50 here, not 6494.47
  CHECK(s.along_track_speed_m_s - arc.start().speed_m_s * std::cos(arc.start().flight_path_rad) ==
        Approx(3.5769).epsilon(0).margin(1e-3));
}
