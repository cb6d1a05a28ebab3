#pragma once
// Planar point-mass entry simulation over a spherical, rotating Earth (Boost.Odeint).
//
// Model (TR-651 secs. 4.1, 5.1-5.2; docs/flight.md). Motion in the orbit plane,
// inertial polar coordinates: radius r, central angle theta travelled since t = 0, radial and
// along-track inertial velocity v_r, v_t, and the stagnation heat load Q:
//
//   dr/dt     = v_r                      dtheta/dt = v_t / r_k
//   dv_r/dt   =  v_t^2 / r_k - g + a_r   dv_t/dt   = -v_r v_t / r_k + a_t
//   dQ/dt     = q_s(rho, |v_rel|)
//
// with r_k = r (inverse-square gravity, g = mu/r^2) or r_k = r_c (constant gravity, see
// GravityModel). The atmosphere rotates with the Earth; only its in-plane component is kept
// (4.14): the air moves along-track at w = omega r_k cos(i). The air-relative velocity is
// v_rel = (v_r, v_t - w). Drag per unit mass D = B(M) rho |v_rel|^2 opposes v_rel
// (B = C_D S/(2m), sec. 5.1); lift L = (L/D)(M) D is perpendicular to v_rel in the plane,
// pointing away from the Earth for bank sigma = 0 and scaled by cos(sigma): a bank of pi is
// lift down. (The out-of-plane part L sin(sigma) is dropped by the planar model; it would
// produce cross-range.) Written out, with V = |v_rel| and l = (L/D) cos(sigma):
//   (a_r, a_t) = B rho V [ -(v_r, v_t - w) + l (v_t - w, -v_r) ].
//
// Units: SI throughout (m, s, rad, kg, Pa, W/m^2, J/m^2).
#include <cstddef>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "capsule/dynamics/atmosphere.hpp"
#include "capsule/dynamics/constants.hpp"

namespace capsule::dynamics {

/// The simulation state. theta is the inertial central angle travelled since the epoch
/// t = 0 (so that the Earth-relative angle is theta - omega cos(i) t).
struct PlanarState {
  double time_s = 0.0;
  double radius_m = 0.0;
  double range_angle_rad = 0.0;
  double radial_speed_m_s = 0.0;      ///< inertial, positive up
  double along_track_speed_m_s = 0.0; ///< inertial, positive in the direction of motion
};

/// From altitude, inertial speed and inertial path angle (negative = descending), at
/// t = 0 and theta = 0. Throws capsule::InputError for non-finite values, a negative speed
/// or a radius <= 0.
PlanarState planar_state_from(double altitude_m, double speed_m_s, double flight_path_rad,
                              const Planet& planet = kReportEarth);

/// From the air-relative speed and path angle (sec. 4.1, (4.15)): the along-track component
/// of the inertial velocity is V_rel cos(gamma_rel) + omega r cos(i). Same checks as above.
PlanarState planar_state_from_relative(double altitude_m, double relative_speed_m_s,
                                       double relative_flight_path_rad, double inclination_rad,
                                       const Planet& planet = kReportEarth);

/// The aerodynamics the point mass needs, as functions of the Mach number.
class EntryAerodynamics {
 public:
  virtual ~EntryAerodynamics() = default;
  /// B = C_D S / (2 m) [m^2/kg], so that the drag deceleration is B rho V^2.
  virtual double ballistic_coefficient_m2_kg(double mach) const = 0;
  /// L/D; positive = lift away from the Earth at bank 0 (sign as printed, notation.md).
  virtual double lift_to_drag(double mach) const = 0;
  /// False lets the integrator skip the speed of sound (Atmosphere::state) in its RHS.
  virtual bool depends_on_mach() const = 0;
};

/// Mach-independent B and L/D. Throws capsule::InputError of field "ballistic_coefficient"
/// unless B is finite and > 0, of field "ld" unless L/D is finite with |L/D| <= 5.
class ConstantAerodynamics final : public EntryAerodynamics {
 public:
  ConstantAerodynamics(double ballistic_coefficient_m2_kg, double lift_to_drag);
  double ballistic_coefficient_m2_kg(double) const override { return b_m2_kg_; }
  double lift_to_drag(double) const override { return ld_; }
  bool depends_on_mach() const override { return false; }

 private:
  double b_m2_kg_;
  double ld_;
};

/// B and L/D tabulated against Mach: linear interpolation, held constant beyond the ends
/// (a Mach of +infinity, which an atmosphere without a speed of sound gives, takes the last
/// row). Throws capsule::InputError unless the three vectors have the same length >= 1, the
/// Mach grid is finite and strictly ascending, every B finite and > 0 and every |L/D| <= 5.
class TabulatedAerodynamics final : public EntryAerodynamics {
 public:
  TabulatedAerodynamics(std::vector<double> mach, std::vector<double> ballistic_coefficient_m2_kg,
                        std::vector<double> lift_to_drag);
  double ballistic_coefficient_m2_kg(double mach) const override;
  double lift_to_drag(double mach) const override;
  bool depends_on_mach() const override { return mach_.size() > 1; }

 private:
  double interpolate(double mach, const std::vector<double>& values) const;
  std::vector<double> mach_;
  std::vector<double> b_m2_kg_;
  std::vector<double> ld_;
};

/// inverse_square: g = mu / r^2, and every curvature term (v_t^2/r, v_r v_t/r, v_t/r, and
/// w = omega r cos i) uses the actual r.
/// constant: Chapman's model (sec. 5.1: r = 6448 km and g = 9.587 m/s^2 held constant).
/// Every curvature term then uses the fixed r_c (constant_radius_m) while the altitude,
/// and so the density, still follows r. This is what makes the comparison with Chapman's
/// theory fair: the simulated equations are exactly Chapman's model, so ubar = V/sqrt(g r_c)
/// = 1 is exactly circular flight, w is Chapman's w (5.32), the vacuum energy
/// V^2/2 + g r is conserved, and what remains between the two is only Chapman's
/// approximations I (|du/dt| >> |uv/r|) and II (|(L/D) tan gamma| << 1). The range angle
/// is then referred to r_c (Chapman's ds/r). constant_gravity_m_s2 = 0 with
/// constant_radius_m = +infinity (and rotating_atmosphere = false) is the gravity-free,
/// flat-Earth straight-line model of Allen and Eggers (1958) exactly.
enum class GravityModel { inverse_square, constant };

/// Stagnation-point heating law (heating.hpp), evaluated with the air-relative speed.
enum class HeatingLaw { chapman, sutton_graves };

struct EntryOptions {
  const Atmosphere* atmosphere = nullptr;  ///< required; not owned
  Planet planet = kReportEarth;
  double inclination_rad = 30.0 * kDeg;  ///< orbit inclination (report: 30 deg)
  bool rotating_atmosphere = true;
  GravityModel gravity = GravityModel::inverse_square;
  double constant_gravity_m_s2 = 9.587;  ///< GravityModel::constant only; >= 0
  double constant_radius_m = 6448.0e3;   ///< GravityModel::constant only; > 0, may be +inf
  /// Bank angle sigma(t, state) [rad]; empty = 0 (lift up), and then it costs nothing.
  std::function<double(double time_s, const PlanarState&)> bank_angle_rad;
  double end_altitude_m = 15.0e3;  ///< stop (exactly, by root finding) on reaching it; >= 0
  double max_time_s = 7200.0;      ///< duration limit after initial.time_s; > 0
  /// Error control of the adaptive Dormand-Prince 5(4) stepper. The integrated state is
  /// scaled to order one: r / R_planet, theta [rad], v_r and v_t / sqrt(mu / R_planet) (the
  /// surface circular speed, 7.905 km/s for the report's Earth), Q / 1e7 J/m^2. A step is
  /// accepted when, for every component, |err| <= absolute + relative (|x| + dt |dx/dt|)
  /// (odeint's default error checker) in these units. So relative 1e-9 holds r to ~6 mm
  /// and V to ~8 um/s per step; absolute matters only where a component is near zero
  /// (theta and Q at the start, v_r in near-circular flight): 1e-12 is 6 um in r_E theta.
  double relative_tolerance = 1.0e-9;
  double absolute_tolerance = 1.0e-12;
  /// > 0: classical fixed-step RK4 with this step instead (events and samples then use the
  /// cubic Hermite interpolant between steps). Used by the order tests.
  double fixed_step_s = 0.0;
  /// History sampling: t0, t0 + dt, t0 + 2 dt, ... and the final point. 0 = keep only the
  /// initial and final samples.
  double output_interval_s = 1.0;
  /// Descending crossings to report (EntryResult::altitude_crossings), any order.
  std::vector<double> altitude_events_m;
  HeatingLaw heating = HeatingLaw::chapman;
  double nose_radius_m = 3.658;  ///< Gemini heat shield's spherical radius; > 0
  double emissivity = 0.8;       ///< for the radiative-equilibrium wall temperature; (0, 1]
};

/// Everything at one instant. "speed" and "flight_path" without "relative" are inertial.
struct EntrySample {
  double time_s = 0.0;
  double altitude_m = 0.0;
  double speed_m_s = 0.0;
  double relative_speed_m_s = 0.0;
  double flight_path_rad = 0.0;
  double relative_flight_path_rad = 0.0;
  double range_inertial_m = 0.0;  ///< R_planet * theta
  /// R_planet * (theta - omega cos(i) t): over the rotating Earth (the planet's rotation is
  /// subtracted even when EntryOptions::rotating_atmosphere is off).
  double range_earth_m = 0.0;
  double dynamic_pressure_Pa = 0.0;     ///< rho V_rel^2 / 2
  double drag_deceleration_m_s2 = 0.0;  ///< D = B rho V_rel^2
  /// |aerodynamic acceleration| / g0 = D sqrt(1 + (L/D)^2) / g0: includes the out-of-plane
  /// lift of a banked vehicle (what the crew feels).
  double load_factor_g = 0.0;
  double mach = 0.0;  ///< V_rel / speed of sound (infinite if the atmosphere gives none)
  double reynolds_per_m = 0.0;  ///< rho V_rel / mu (0 if the atmosphere gives no viscosity)
  double heat_flux_W_m2 = 0.0;  ///< stagnation point, by EntryOptions::heating
  double wall_temperature_K = 0.0;  ///< radiative equilibrium (5.24)
  double heat_load_J_m2 = 0.0;  ///< integral of heat_flux_W_m2 since the start
  double density_kg_m3 = 0.0;
};

/// A named instant: "max_q", "max_deceleration", "max_heat_flux", "altitude_90km", ...
struct EntryEvent {
  std::string name;
  EntrySample at;
};

struct EntryResult {
  std::vector<EntrySample> history;  ///< sampled every output_interval_s, and the final point
  /// Maxima of q, D and q_s: the largest value at the step ends, refined by a Brent
  /// maximisation on the dense output over the two steps around it. (A maximum is found
  /// for the global largest local peak; the initial point qualifies.)
  EntrySample max_q;
  EntrySample max_deceleration;
  EntrySample max_heat_flux;
  /// Descending crossings of altitude_events_m, in time order, named "altitude_<km>km";
  /// found by root finding on the dense output (a dip and rise within one step is missed).
  std::vector<EntryEvent> altitude_crossings;
  EntrySample final;
  bool reached_end_altitude = false;  ///< false: max_time_s ran out (skip-out, orbit)
  std::size_t steps = 0;              ///< accepted integration steps
};

/// Integrates from `initial` to end_altitude_m or to initial.time_s + max_time_s.
/// Throws capsule::InputError (a message naming the option) for: a null atmosphere; a
/// non-finite value in the state or options; an initial altitude that is negative or not
/// above end_altitude_m; tolerances, step, interval, nose radius, emissivity, gravity or
/// r_c out of range; a rotating atmosphere with an infinite r_c; and if the state turns
/// non-finite (a bank function or aerodynamics returning NaN).
EntryResult simulate_entry(const PlanarState& initial, const EntryAerodynamics& aero,
                           const EntryOptions& options);

/// The report's 90-15 km segment of a point-mass entry (TR-651 sec. 5.2), what ChapmanResult's
/// time_s, ranges and heat load are for Chapman's equations: from the crossing of
/// `start_altitude_m` (the run must have had it among EntryOptions::altitude_events_m; the first
/// sample when no crossing lies within 1 m of it, an entry that starts at or below it) to the end.
struct ReportSegment {
  EntrySample start;
  double time_s = 0.0;
  double range_inertial_m = 0.0;
  double range_earth_m = 0.0;
  double heat_load_J_m2 = 0.0;  ///< stagnation-point heat load over the segment, J/m^2
};
ReportSegment report_segment(const EntryResult& result, double start_altitude_m);

/// All events of a result in time order: the three maxima and the altitude crossings.
std::vector<EntryEvent> entry_events(const EntryResult& result);

std::ostream& operator<<(std::ostream& os, const PlanarState& s);
std::ostream& operator<<(std::ostream& os, const EntrySample& s);

}  // namespace capsule::dynamics
