#pragma once
// Deorbit and coast where the atmosphere can be neglected: the Euler-Hill (Clohessy-Wiltshire)
// deorbit of TR-651 chapter 3, Kepler motion after the burn (4.1)-(4.15), the two-burn scheme of
// sec. 4.1b, and the J2 correction by the Euler-Hill equations (4.16)-(4.17).
// Equation numbers are the report's; the corrections applied are listed in docs/tr651.md.
// SI: m, s, m/s, rad.
//
// Euler-Hill frame H: origin on the circular reference orbit, x_H radially outward, y_H
// along-track in the direction of motion. The retro increment dV is applied phi below the
// retrograde direction: (xdot0, ydot0) = (-dV sin phi, -dV cos phi) (3.0).
#include <Eigen/Core>
#include <optional>
#include <ostream>

#include "capsule/dynamics/constants.hpp"
#include "capsule/aero/cases.hpp"

namespace capsule::dynamics {

/// The mission orbit, treated as circular at its mean height (sec. 3a).
struct ReferenceOrbit {
  double semi_major_axis_m = 0.0;
  double eccentricity = 0.0;      ///< of the real orbit; the method ignores it
  double mean_motion_rad_s = 0.0; ///< n = sqrt(mu / a^3)
  double height_m = 0.0;          ///< H = a - r_E, the height to lose
  double circular_speed_m_s = 0.0;///< V_c = sqrt(mu / a)
  Planet planet = kReportEarth;
};
/// Throws capsule::InputError (of field "altitude_km") unless 0 < H < 1e8 m.
ReferenceOrbit circular_orbit(double height_m, const Planet& planet = kReportEarth);
/// a = r_E + (H_a + H_p)/2, e = (H_a - H_p)/(2a). Throws (of field "apogee_km" / "perigee_km")
/// unless 0 < H_p <= H_a.
ReferenceOrbit orbit_from_apsides(double apogee_height_m, double perigee_height_m,
                                  const Planet& planet = kReportEarth);

/// A retro burn: increment dV > 0, applied phi below the retrograde direction.
struct RetroBurn {
  double dv_m_s = 0.0;
  double phi_rad = 0.0;
};
/// Throws capsule::InputError (of field "dv_mps" / "phi_deg") for dV <= 0, NaN, or |phi| >= 90 deg.
void validate(const RetroBurn& burn);

/// k = n H / dV, the one number the Euler-Hill deorbit depends on besides phi.
double euler_hill_k(const ReferenceOrbit& orbit, double dv_m_s);
/// Minimum dV for which an optimal phi exists, (3.11): dV / (n H) >= 1/4.
double minimum_deorbit_dv_m_s(const ReferenceOrbit& orbit);
/// phi* of (3.10): c_phi* = [-2/k + 2 sqrt(1/k^2 + 3)] / 3. Empty when dV < n H / 4 (3.11).
std::optional<double> optimal_phi_rad(const ReferenceOrbit& orbit, double dv_m_s);
/// The phi beyond which the ground is not reached (root of (3.4) imaginary):
/// c_phi = 2k - sqrt(3k^2 + 1). Empty when no phi reaches the ground.
std::optional<double> phi_limit_rad(const ReferenceOrbit& orbit, double dv_m_s);

/// In-plane displacement from the reference orbit t after the burn, (3.2). Returns (x_H, y_H), m.
Eigen::Vector2d euler_hill_position_m(const ReferenceOrbit& orbit, const RetroBurn& burn, double t_s);

/// Where and when the Euler-Hill motion meets the ground, x(T) = -H (3.3)-(3.6), (3.12)-(3.13).
struct EulerHillArrival {
  bool reaches_ground = false;
  double k = 0.0;                 ///< n H / dV
  double nT_rad = 0.0;            ///< phase at arrival (3.5)
  double T_s = 0.0;               ///< time from the burn to the ground
  double y_T_m = 0.0;             ///< along-track offset at arrival from (3.2) (valid at any phi)
  double range_m = 0.0;           ///< R_a = nT r_E + y_T (3.6)
  double dnT_d_eps_rad = 0.0;     ///< delta(nT) per unit relative dV error eps (3.12)
  double dT_d_eps_s = 0.0;        ///< the same for T
  double dRange_d_eps_m = 0.0;    ///< delta R_a = delta(nT) r_E per unit eps (3.13)
};
std::ostream& operator<<(std::ostream& os, const EulerHillArrival& a);
EulerHillArrival euler_hill_arrival(const ReferenceOrbit& orbit, const RetroBurn& burn);
/// y_T by the simplified (3.7), 3 (T dV - H s_phi) c_phi: valid only at phi = phi*.
double euler_hill_y_T_at_optimum_m(const ReferenceOrbit& orbit, const RetroBurn& burn, double T_s);

/// A point on a Kepler arc, descending half (true anomaly in (pi, 2 pi)).
struct KeplerPoint {
  double radius_m = 0.0;
  double speed_m_s = 0.0;            ///< inertial (4.5)
  double flight_path_rad = 0.0;      ///< inertial, negative descending (4.6)
  double true_anomaly_rad = 0.0;     ///< (4.9)
  double eccentric_anomaly_rad = 0.0;///< (4.10)
  double time_since_periapsis_s = 0.0;///< (4.11), of the arc's last periapsis passage
  double time_s = 0.0;               ///< since the arc's start (4.13)
  double range_angle_rad = 0.0;      ///< central angle travelled since the start
  double range_m = 0.0;              ///< r_E times the range angle (4.12)
};

/// A Kepler arc from an initial radius, inertial speed and flight-path angle. The invariants are
/// (4.3)-(4.4); the eccentricity comes from the stable form e cos th = p/r - 1,
/// e sin th = tan(gamma) p / r, not from the cancelling (4.7)-(4.8).
class KeplerArc {
 public:
  /// Throws capsule::InputError unless the state is bound (K1 < 0) and r > 0.
  KeplerArc(double radius_m, double speed_m_s, double flight_path_rad, const Planet& planet = kReportEarth);

  double K1_m2_s2() const { return K1_; }              ///< V^2/2 - mu/r (4.3)
  double K2_m2_s() const { return K2_; }               ///< r V cos(gamma) (4.4)
  double semi_latus_rectum_m() const { return p_; }    ///< K2^2 / mu
  double eccentricity() const { return e_; }
  double apogee_radius_m() const { return p_ / (1.0 - e_); }
  double perigee_radius_m() const { return p_ / (1.0 + e_); }
  double semi_major_axis_m() const { return p_ / (1.0 - e_ * e_); }  ///< a' = r_a / (1 + e)
  double mean_motion_rad_s() const;                                  ///< n' = sqrt(mu / a'^3)
  const Planet& planet() const { return planet_; }
  const KeplerPoint& start() const { return start_; }

  /// The first point at radius r after the start (descending), or empty when the arc does not
  /// come down to r (r below the perigee) or r lies above the start on an ascending arc.
  std::optional<KeplerPoint> at_radius(double radius_m) const;
  std::optional<KeplerPoint> at_altitude(double altitude_m) const {
    return at_radius(planet_.radius_m + altitude_m);
  }

 private:
  KeplerPoint point_at_anomaly(double true_anomaly_rad) const;
  Planet planet_;
  double K1_, K2_, p_, e_;
  KeplerPoint start_;
};

/// Apogee radius by the printed (4.7), [-mu - sqrt(mu^2 + 2 K1 K2^2)] / (2 K1). It subtracts
/// nearly equal numbers (they differ by 6e-4 relative for Gemini), so K1 and K2 rounded to 5-6
/// digits move r_a by 0.5 km ([SLIP] 10); KeplerArc does not use it.
double apogee_radius_cancelling_m(double K1_m2_s2, double K2_m2_s, double mu_m3_s2);

/// The state just after a retro burn on the circular reference orbit, (4.1)-(4.2).
KeplerArc kepler_after_burn(const ReferenceOrbit& orbit, const RetroBurn& burn);

/// Speed and path angle relative to the rotating atmosphere, (4.14)-(4.15): only the in-plane
/// (along-track) component w = omega r cos i of the air's velocity is kept.
struct RelativeVelocity {
  double air_speed_m_s = 0.0;        ///< w = omega r cos i
  double speed_m_s = 0.0;            ///< |(V sin g, V cos g - w)|
  double flight_path_rad = 0.0;      ///< atan2(V sin g, V cos g - w)
  double speed_report_m_s = 0.0;     ///< the report's V - w (4.15), for comparison
  double flight_path_report_rad = 0.0;  ///< asin(V sin g / (V - w)) (4.15)
};
RelativeVelocity relative_velocity(double radius_m, double speed_m_s, double flight_path_rad,
                                   double inclination_rad, const Planet& planet = kReportEarth);

/// Sec. 4.1b: the retro impulse split into two burns of two motors each.
struct TwoBurnInput {
  double height_m = 273.91e3;            ///< circular orbit height of burn 1
  double total_impulse_Ns = 252663.0;    ///< f dt of the four motors
  double capsule_mass_kg = 2177.56;      ///< re-entry module without retro pack
  double propellant_kg = 100.0;          ///< about half burnt in burn 1
  double single_burn_dv_m_s = aero::GeminiCase::deorbit_dv_m_s;      ///< fixes the retro-pack mass: (m + m_r) dV = f dt
  double single_burn_phi_rad = 0.0;      ///< phi of the single-burn arc that burn 2 must join
};
struct TwoBurnResult {
  double retro_pack_mass_kg = 0.0;       ///< m_r
  double dv1_m_s = 0.0;                  ///< burn 1, retrograde: makes the burn point the apogee
  double dv2_m_s = 0.0;                  ///< what burn 2 delivers
  double perigee_height_m = 0.0;         ///< of the ellipse after burn 1
  double perigee_speed_m_s = 0.0;
  double eccentricity = 0.0;
  double dv2a_m_s = 0.0;                 ///< circularise at the perigee: V_p - V_pc
  double dv2_left_m_s = 0.0;             ///< dv2 - dv2a, what is left for deorbit
  double dv_min_m_s = 0.0;               ///< (3.11) at the perigee height: n H / 4
  bool reaches_ground = false;           ///< dv2_left >= dv_min
  /// The burn at the perigee height (from the circular orbit there) that joins the single-burn
  /// Kepler arc of sec. 4.1a: dV sin phi = -V1 sin g1, dV cos phi = V_c - V1 cos g1.
  double dv2b_m_s = 0.0;
  double phi2_rad = 0.0;                 ///< from retrograde; beyond 90 deg the burn points forward
};
TwoBurnResult two_burn(const TwoBurnInput& in, const Planet& planet = kReportEarth);

/// The Euler-Hill state in position and inertial velocity: x, y [m], v_x = xdot - n y,
/// v_y = ydot + n x [m/s] (sec. 4.2).
struct HillState {
  double x_m = 0.0, y_m = 0.0, vx_m_s = 0.0, vy_m_s = 0.0;
  Eigen::Vector4d vector() const { return {x_m, y_m, vx_m_s, vy_m_s}; }
};
std::ostream& operator<<(std::ostream& os, const HillState& s);

/// The forced (non-drifting) J2 perturbation of a near-circular orbit of radius a and mean
/// motion n at argument of latitude theta, (4.16), with 1/8 on y (the copy prints 1/2; docs/tr651.md, item 18).
/// K = J2 a (r_E / a)^2.
HillState j2_forced_perturbation(double a_m, double n_rad_s, double inclination_rad, double argument_of_latitude_rad,
                                 const Planet& planet = kReportEarth);
/// The Clohessy-Wiltshire transition matrix for (x, y, v_x, v_y) with inertial velocities, (4.17).
Eigen::Matrix4d cw_transition_inertial(double n_rad_s, double t_s);
/// The contact orbit's deviation from the J2 orbit t after a burn at argument of latitude theta0:
/// Phi(t) applied to minus the forced perturbation at theta0 (sec. 4.2).
HillState contact_orbit_deviation(double a_m, double n_rad_s, double inclination_rad, double theta0_rad, double t_s,
                                  const Planet& planet = kReportEarth);

/// The J2-corrected initial state: the Kepler state after the burn plus (x-bar(0), v-bar_y(0)) of
/// (4.16) at the burn point; to the accuracy of (4.16) it then follows the J2 orbit.
struct CorrectedInitialState {
  double radius_m = 0.0;
  double radial_speed_m_s = 0.0;
  double along_track_speed_m_s = 0.0;
  HillState correction;
};
CorrectedInitialState j2_corrected_initial_state(const KeplerArc& arc, double inclination_rad, double theta0_rad = 0.0);

}  // namespace capsule::dynamics
