#pragma once
// Chapman's entry equations (TR-651 sec. 5.1, (5.12)-(5.13)) and the author's Earth-rotation-
// corrected form (5.30)-(5.32), with u-bar (horizontal speed over the circular speed sqrt(g r))
// as the independent variable and Chapman's z as the dependent one, the derived quantities
// (5.16)-(5.24), and the Kepler/Chapman junction (5.27)-(5.29).
// Equation numbers are the report's; the corrections applied are listed in docs/tr651.md. SI inside.
#include <optional>
#include <ostream>
#include <vector>

#include "capsule/dynamics/constants.hpp"
#include "capsule/dynamics/heating.hpp"
#include "capsule/dynamics/orbit.hpp"

namespace capsule::dynamics {

/// The constants Chapman's theory holds fixed (table C): the exponential atmosphere
/// rho0 exp(-beta H) and a constant radius r (H = 70 km) with g = mu / r^2 = 9.587 m/s^2.
struct ChapmanConstants {
  double rho0_kg_m3 = 1.3906;
  double beta_per_m = 1.0 / 7163.0;
  double radius_m = 6448.0e3;
  /// Air viscosity of (5.21): the report's 1.60e-6 kgf s/m^2 times g0 (the report converts with
  /// its local g = 9.587, which makes its prefactor 2386 instead of 2331.6: [SLIP] 30).
  double viscosity_Pa_s = 1.60e-6 * kStandardGravity_m_s2;
  Planet planet = kReportEarth;

  double gravity_m_s2() const { return planet.mu_m3_s2 / (radius_m * radius_m); }
  double circular_speed_m_s() const;   ///< sqrt(g r)
  double sqrt_beta_r() const;          ///< 30.003 for the report's numbers
};

enum class ChapmanForm {
  original,  ///< (5.12)-(5.13): inertial u-bar and gamma
  rotating   ///< (5.30)-(5.32): u-bar and gamma relative to the rotating atmosphere
};
enum class JunctionRule {
  r_tilde,  ///< the stated rule (5.27)-(5.29): r-tilde = -u sin(g) / (sqrt(beta r) z) falls to r_m
  u_offset  ///< the rule the author's tables follow: u_m = u_i - 0.005 (docs/tr651.md, item 32)
};

struct ChapmanInput {
  double lift_to_drag = 0.19;
  double ballistic_coefficient_m2_kg = 1.46045e-3;  ///< B = C_D S / (2m)
  double entry_altitude_m = 90.0e3;                 ///< H_i
  double u_bar_i = 1.0020;       ///< at H_i; inertial (original) or relative (rotating), as the report
  double gamma_i_rad = -1.3821 * kDeg;
  ChapmanForm form = ChapmanForm::original;
  double inclination_rad = 30.0 * kDeg;      ///< for w-bar (5.32) and the Earth-relative range
  JunctionRule junction = JunctionRule::u_offset;
  double r_tilde_m = 0.2;
  double u_offset = 0.005;
  double end_altitude_m = 15.0e3;
  /// Where the report's time, range and heat load start (t_90-15): 90 km, or the entry
  /// altitude if that is lower.
  double report_start_altitude_m = 90.0e3;
  double nose_radius_m = 3.658;  ///< R_s: not given in ch. 3-5; the Gemini heat shield's sphere
  double emissivity = 0.8;       ///< not given in ch. 3-5; an assumption
  ChapmanConstants constants;
  ChapmanHeating heating;
  /// The inertial Kepler arc through the entry point: the time and range above the junction
  /// (sec. 5.2). Without it they come from Chapman's own integrals (5.17)-(5.18) from u_i.
  std::optional<KeplerArc> upper_arc;
  double relative_tolerance = 1e-10;
  double output_step_u = 0.002;  ///< spacing of the history in u-bar (plus the events)

  /// Throws capsule::InputError naming the flag: L/D in [-2, 2], B in (1e-5, 1) m^2/kg, u_i in
  /// (0.1, 1.5), gamma_i in (-30, 0) deg, H_i above the end altitude, R_s and emissivity positive.
  void validate() const;
};

struct ChapmanSample {
  double u_bar = 0.0, z = 0.0, gamma_rad = 0.0;
  double altitude_m = 0.0;          ///< (5.16)
  double time_s = 0.0;              ///< from H_i: the Kepler arc above the junction, (5.17) below
  double range_inertial_m = 0.0;    ///< r_E times the central angle from H_i
  double range_earth_m = 0.0;       ///< the same on the rotating Earth
  double speed_m_s = 0.0;           ///< u-bar sqrt(g r) / cos(gamma); relative in the rotating form
  double deceleration_m_s2 = 0.0;   ///< (5.19)
  double dynamic_pressure_Pa = 0.0; ///< (5.20)
  double reynolds_per_m = 0.0;      ///< (5.21)
  double heat_flux_W_m2 = 0.0;      ///< (5.22)
  double heat_load_J_m2 = 0.0;      ///< (5.23) over k2 S: the integral of (5.22) in time from H_i
  double wall_temperature_K = 0.0;  ///< (5.24)
};
std::ostream& operator<<(std::ostream& os, const ChapmanSample& s);

struct ChapmanResult {
  std::vector<ChapmanSample> history;  ///< descending u-bar, from u_i to the end altitude
  ChapmanSample start;  ///< at report_start_altitude_m (the entry point when that is lower)
  ChapmanSample junction, max_q, max_deceleration, max_heat_flux, end;
  double r_tilde_at_junction = 0.0;    ///< (5.28), exact
  double z_i = 0.0;                    ///< B sqrt(r/beta) rho_i u_i
  double w_bar = 0.0;                  ///< (5.32); 0 in the original form
  /// t_90-15 and R_90-15 as the report defines them (sec. 5.2): from `start` to `end`, along
  /// the Kepler arc above the junction and Chapman's integrals (5.17)-(5.18) below it; and the
  /// heat load (5.23) over k2 S from `start` to `end`, J/m^2.
  double time_s = 0.0;
  double range_inertial_m = 0.0;
  double range_earth_m = 0.0;
  double heat_load_J_m2 = 0.0;
  /// The range in the frame the report tabulates for the form: inertial for the original
  /// (Table 5.1), on the rotating Earth for the rotating form (Table 5.2).
  double range_report_m() const;
  ChapmanForm form = ChapmanForm::original;
};

/// Integrates (5.12)-(5.13) or (5.30)-(5.31) from u_i down to the end altitude (adaptive
/// Dormand-Prince, Boost.Odeint), with the quadratures (5.17), (5.18) and (5.23) carried along,
/// the maxima refined on the dense output (Brent), and the junction and the end found by
/// TOMS 748 on it.
ChapmanResult solve_chapman(const ChapmanInput& input);

/// The report's initial values from the coast at H_i (sec. 5.2): u_i = V / V_c and the path angle,
/// inertial for the original form, relative to the air (4.15) for the rotating form.
struct ChapmanInitialValues {
  double u_bar = 0.0;
  double gamma_rad = 0.0;
};
ChapmanInitialValues chapman_initial_values(const KeplerArc& arc, double entry_altitude_m, ChapmanForm form,
                                            double inclination_rad);
/// The inertial Kepler arc through a point given as the report gives it (u_i = V / V_c, gamma_i),
/// inertial or relative to the air.
KeplerArc arc_through_entry_point(double entry_altitude_m, double u_bar, double gamma_rad, ChapmanForm form,
                                  double inclination_rad, const Planet& planet = kReportEarth);

}  // namespace capsule::dynamics
