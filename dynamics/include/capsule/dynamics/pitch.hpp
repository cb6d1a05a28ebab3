#pragma once
// The capsule's pitching motion along its entry, free and controlled (TR-651 sec. 6.3,
// eqs. (6.1)-(6.24) with the corrected sign of (6.8): docs/tr651.md, docs/pitch.md).
//
// Two models share one integrator (Dormand-Prince 5(4) with dense output, Boost.Odeint):
//
//  * linear: the unreduced perturbation equations about trim, (6.7) with (6.8) corrected and
//    (6.9), integrated along a given flight path q(t), V(t), rho(t):
//        d(Delta Gamma)/dt = a Delta alpha,                a = (S q/(m V)) C_L_alpha
//        (1 - k4) theta-ddot = k1 Delta alpha + k2 Delta alpha-dot + k3 theta-dot + M_c/I_y
//    with theta = Delta alpha + Delta Gamma. Eliminating Delta Gamma gives the third-order
//    system the report reduces to (6.10); it is not reduced here, so a time-varying a(t)
//    carries the (6.20) terms exactly and the attitude feedback of (6.17) has its theta.
//  * nonlinear: the planar point mass of point_mass.hpp (same equations, same rotating
//    atmosphere, same scaled state) coupled with I_y theta-ddot = M_y (6.3), the
//    aerodynamics read at the instantaneous alpha and Mach from tables.
//
// Signs (docs/notation.md): alpha > 0 trims a Gemini with its CG toward +z_B, C_L < 0 is lift
// toward +z_B, a positive pitch rate (about +y_B) raises alpha. The pitch plane is the
// (x_B, z_B) plane; bank sigma rotates it about the velocity, sigma = 0 puts +z_B (the lift)
// away from the Earth. Angles of the velocity in that plane are measured about +y_B, so in
// lift-up flight they are minus the flight-path angle; alpha = theta - Gamma_p exactly as the
// report's theta = alpha + Gamma (its alpha and Gamma are minus ours: its lift-up alpha < 0).
// SI units throughout; rate derivatives non-dimensional with c/V (TR-651), suffix _cV.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "capsule/aero/damping.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/table.hpp"
#include "capsule/dynamics/atmosphere.hpp"
#include "capsule/dynamics/constants.hpp"
#include "capsule/dynamics/point_mass.hpp"

namespace capsule::dynamics {

// ---- the vehicle and its derivatives ---------------------------------------------------------

/// Mass properties and reference quantities. Defaults: the report's Gemini (sec. 6.3):
/// m = 2178 kg, S = 4.1043 m^2, c = 1.143 m (maximum radius), I_y = m c^2 = 2845 kg m^2.
struct PitchVehicle {
  double mass_kg = aero::GeminiCase::mass_kg;
  double Iy_kg_m2 = aero::GeminiCase::pitch_inertia_kg_m2;
  double ref_area_m2 = aero::GeminiCase::area_m2;
  double ref_length_m = aero::GeminiCase::length_m;
  /// Throws capsule::InputError of field "mass_kg", "Iy", "ref_area" or "ref_length" for a
  /// non-finite or non-positive value.
  void validate() const;
};

/// Derivatives about trim, per rad; rates non-dimensional with c/V (the report's (6.9)).
struct PitchDerivatives {
  double alpha_trim_rad = 13.0 * kDeg;
  double Cm_alpha = -0.2;
  double CL_alpha = -1.4;
  double Cmq_cV = 0.0;         ///< C_m_q (k3, multiplies theta-dot)
  double Cmalphadot_cV = 0.0;  ///< C_m_alphadot (k2, multiplies Delta alpha-dot)
  double Cm_thetaddot = 0.0;   ///< (V/c)^2 dC_m/d(theta-ddot) (k4); empirically small
};

/// The report's Gemini derivatives of sec. 6.3: C_m_alpha = -0.2, C_L_alpha = -1.4 /rad at
/// alpha0 = 13 deg, and the damping bracket fixed at -2. The report writes the bracket as
/// C_L_alpha + (m c^2/I_y)(C_m_q + C_m_alphadot) and damps with 2 zeta omega_n = -(S q/(m V))
/// x bracket; the corrected sign of (6.8) makes the damping (S q/(m V))[C_L_alpha - (m c^2/I_y)
/// (C_m_q + C_m_alphadot)] ((6.14 corrected) of docs/tr651.md). The report's numbers (6.16), (6.21)
/// and (6.24) come from the value of that damping, so the scenario keeps it: the corrected
/// bracket is +2, which with C_L_alpha = -1.4 and I_y = m c^2 needs C_m_q + C_m_alphadot =
/// -3.4 (all of it put in C_m_q). `damping_bracket` = -2 reproduces the report; another value
/// B sets C_m_q = (I_y/(m c^2)) (C_L_alpha + B).
PitchDerivatives report_gemini_derivatives(const PitchVehicle& v, double damping_bracket = -2.0);

/// The coefficients of (6.9)' and the corrected (6.8)' at one flight condition.
struct PitchCoefficients {
  double k1 = 0, k2 = 0, k3 = 0, k4 = 0;  ///< 1/s^2, 1/s, 1/s, - ((6.9)')
  double a = 0;                           ///< 1/s: (S q/(m V)) C_L_alpha, the report's c1
};
PitchCoefficients pitch_coefficients(const PitchVehicle& v, const PitchDerivatives& d, double q_Pa, double V_m_s);

/// (6.13): omega_n^2 = -k1 = -(S q c/I_y) C_m_alpha. NaN when C_m_alpha >= 0 (no oscillation).
double natural_frequency_rad_s(const PitchVehicle& v, const PitchDerivatives& d, double q_Pa);
/// (6.14 corrected): 2 zeta omega_n = a - k2 - k3 (the Delta alpha-dot coefficient of the
/// corrected (6.10)); returned in 1/s. Positive = damped.
double two_zeta_omega_n_per_s(const PitchVehicle& v, const PitchDerivatives& d, double q_Pa, double V_m_s);
double damping_ratio(const PitchVehicle& v, const PitchDerivatives& d, double q_Pa, double V_m_s);
/// (6.15): omega_n / sqrt(q) [rad/s/sqrt(Pa)] = sqrt(-S c C_m_alpha / I_y).
double frequency_constant(const PitchVehicle& v, const PitchDerivatives& d);
/// (6.16): zeta / sqrt(rho) [sqrt(m^3/kg)], which does not depend on V:
/// S X / (4 m sqrt(-S c C_m_alpha / (2 I_y))), X = C_L_alpha - (m c^2/I_y)(C_m_q + C_m_alphadot).
double damping_constant(const PitchVehicle& v, const PitchDerivatives& d);

/// (6.18)-(6.19): the closed loop's frequency and damping under M_c = -K0 theta - K1 theta-dot.
struct ClosedLoop {
  double omega_n_rad_s = 0.0;
  double zeta = 0.0;
};
ClosedLoop closed_loop(double omega_n_rad_s, double zeta, double K0_over_Iy_per_s2, double K1_over_Iy_per_s);

/// (6.24): the equivalent damping of a frequency omega_n(t) = omega + (eps omega_0) t, valid
/// while |eps omega_0| t << omega: zeta_eq = eps omega_0 / (2 omega^2). Negative = divergent.
double equivalent_damping_ratio(double omega_rad_s, double slope_rad_s2);

// ---- control ---------------------------------------------------------------------------------

/// The control law, parsed from --control:
///   none;
///   pd:K0:K1 (6.17), M_c = -K0 theta - K1 theta-dot, K0 in N m/rad, K1 in N m s/rad; continuous;
///   rate-deadband:DEG_S:TORQUE_NM, on-off rate damping as Gemini flew it below 90 km: when
///     |theta-dot| > deadband the thrusters give -TORQUE sign(theta-dot), else nothing. The
///     rate gyro is sampled every `period_s` and the torque held (a zero-order hold), which
///     is what gives a thruster pulse its length and keeps the relay from chattering.
struct ControlLaw {
  enum class Kind { none, pd, rate_deadband } kind = Kind::none;
  double K0_Nm_per_rad = 0.0;
  double K1_Nms_per_rad = 0.0;
  double deadband_rad_s = 0.0;
  double torque_Nm = 0.0;
  double period_s = 0.01;  ///< rate-deadband sampling; > 0
  /// Propellant bookkeeping: the thrusters' moment arm [m] and specific impulse [s]; 0 = not given.
  double moment_arm_m = 0.0;
  double isp_s = 0.0;
};
/// Throws capsule::InputError of `field` for an unknown law, a malformed or negative
/// number, a deadband or torque that is not positive.
ControlLaw parse_control(const std::string& spec, const std::string& field = "control");
std::string to_string(const ControlLaw& c);

// ---- the flight path of the linear model -----------------------------------------------------

struct FlightPoint {
  double altitude_m = 0.0;
  double speed_m_s = 0.0;  ///< air-relative
  double dynamic_pressure_Pa = 0.0;
  double density_kg_m3 = 0.0;
  double mach = 0.0;
};

/// q(t), V(t), rho(t), Mach(t) on [start_s, end_s].
struct FlightPath {
  double start_s = 0.0, end_s = 0.0;
  std::function<FlightPoint(double time_s)> at;
  /// Linear interpolation in time between the samples of a point-mass entry (its history).
  static FlightPath from_entry(const EntryResult& entry);
  /// A constant condition for `duration_s` (wind-tunnel-like; used by the energy check).
  static FlightPath constant(const FlightPoint& p, double duration_s);
};

// ---- aerodynamic tables of the nonlinear model -----------------------------------------------

/// C_A, C_N, C_m of the whole capsule over (Mach, alpha) at beta = 0, from an aero table
/// (its own grid; beta = 0 interpolated if it is not a node), and C_m_q + C_m_alphadot (c/V)
/// over Mach from a damping table. Multilinear interpolation, clamped outside the grid; the
/// clamped ranges are recorded (PitchRun::clamped_*) rather than warned about per call. A damping
/// table that carries a reference must share the aero table's S, c and CG (InputError of field
/// "tables" otherwise).
class PitchTables {
 public:
  PitchTables(const aero::AeroTable& statics, aero::DampingTable damping);

  struct Sample {
    double CA = 0, CN = 0, Cm = 0, CL = 0, CD = 0;
    double Cmq_plus_Cmalphadot_cV = 0;
  };
  /// `clamped_mach` / `clamped_alpha` / `clamped_damping_mach` are set true when that coordinate
  /// was clamped (the damping table has its own Mach range).
  Sample at(double mach, double alpha_rad, bool* clamped_mach = nullptr, bool* clamped_alpha = nullptr,
            bool* clamped_damping_mach = nullptr) const;

  /// The local derivatives at a Mach: the stable trim nearest alpha = 0 of the interpolated C_m
  /// (root of the piecewise-linear interpolant), C_m_alpha and C_L_alpha as the secant over the
  /// alpha cell that holds it, the damping at that Mach (all in Cmq_cV). Empty without a trim.
  std::optional<PitchDerivatives> derivatives(double mach) const;

  const std::vector<double>& mach() const { return mach_; }
  const std::vector<double>& alpha_rad() const { return alpha_; }
  const aero::Reference& reference() const { return ref_; }
  const aero::DampingTable& damping() const { return damping_; }

 private:
  std::vector<double> mach_, alpha_;
  std::vector<double> CA_, CN_, Cm_;  // [im * n_alpha + ia]
  aero::Reference ref_;
  aero::DampingTable damping_;
};

// ---- runs ------------------------------------------------------------------------------------

/// Bank angle program sigma(t) [rad]: sigma0 until roll_start_s, then sigma0 + roll rate x
/// (t - roll_start_s) (a capsule rolling at constant rate: its mean lift is zero, as Gemini
/// XII flew from about 170 s, rolling at about 15 deg/s; sec. 6.1). roll_rate 0 with
/// rolling_bank_rad set holds that bank instead (90 deg: no lift in the vertical plane).
struct BankProgram {
  double sigma0_rad = 0.0;
  double roll_start_s = 170.0;
  double roll_rate_rad_s = 15.0 * kDeg;
  std::optional<double> rolling_bank_rad;
  double at(double time_s) const;
};

struct PitchOptions {
  double relative_tolerance = 1e-9;
  double absolute_tolerance = 1e-12;
  double output_interval_s = 0.02;  ///< history sampling; > 0
  double max_time_s = 3600.0;
};

/// One instant of a run.
struct PitchSample {
  double time_s = 0.0;
  double altitude_m = 0.0;
  double speed_m_s = 0.0;  ///< air-relative
  double flight_path_rad = 0.0;  ///< air-relative, nonlinear model only (0 for linear)
  double dynamic_pressure_Pa = 0.0;
  double density_kg_m3 = 0.0;
  double mach = 0.0;
  double alpha_rad = 0.0;        ///< alpha_trim + Delta alpha (linear), the state (nonlinear)
  double alpha_trim_rad = 0.0;   ///< the local static trim
  double delta_alpha_rad = 0.0;  ///< alpha - alpha_trim
  double alpha_dot_rad_s = 0.0;
  double pitch_rate_rad_s = 0.0;  ///< theta-dot: the rate gyro's reading
  double omega_n_rad_s = 0.0;     ///< (6.13) with the local C_m_alpha; NaN if not restoring
  double zeta = 0.0;              ///< (6.14 corrected) with the local derivatives
  double control_torque_Nm = 0.0;
  double bank_rad = 0.0;
};

/// Which coordinates of a table lookup were clamped, and over what range.
struct ClampedRange {
  bool any = false;
  double min = 0.0, max = 0.0;
  void add(double x);
};

struct PitchRun {
  std::vector<PitchSample> history;  ///< every output_interval_s, and the final point
  PitchSample final;
  bool reached_end = false;  ///< false: max_time_s ran out
  double thruster_on_time_s = 0.0;
  double thruster_angular_impulse_Nms = 0.0;  ///< integral of |M_c| dt
  std::optional<double> propellant_kg;        ///< impulse / (arm Isp g0), with arm and Isp given
  ClampedRange clamped_mach, clamped_alpha_rad;  ///< nonlinear: aero table coordinates clamped
  ClampedRange clamped_damping_mach;             ///< nonlinear: damping table's Mach clamped
  std::size_t steps = 0;
};

/// The linear model along `path` (from path.start_s to path.end_s). `derivatives(mach)` gives
/// the derivatives at each instant (constant for the report's numbers, from tables for the
/// toolkit's own). Released at Delta alpha = `delta_alpha0_rad` with Delta alpha-dot = 0 and
/// Delta Gamma = 0. Throws capsule::InputError for an invalid vehicle, control or options.
PitchRun simulate_linear_pitch(const FlightPath& path, const PitchVehicle& vehicle,
                               const std::function<PitchDerivatives(double mach)>& derivatives,
                               double delta_alpha0_rad, const ControlLaw& control, const PitchOptions& options = {});

/// The nonlinear planar model from `initial` (its time is t = 0 of the run) to
/// `end_altitude_m`. Released at alpha = local trim + `delta_alpha0_rad` with alpha-dot = 0.
/// The entry options give the atmosphere, planet, inclination and rotation (their bank
/// function and tolerances are not used). Throws capsule::InputError as above and when the
/// tables give no trim at the initial Mach. PitchRun::reached_end is false when the capsule does
/// not come down to the end altitude within options.max_time_s.
PitchRun simulate_nonlinear_pitch(const PlanarState& initial, const PitchVehicle& vehicle, const PitchTables& tables,
                                  const BankProgram& bank, double delta_alpha0_rad, const ControlLaw& control,
                                  const EntryOptions& entry, const PitchOptions& options = {});

/// The Gemini XII entry of sec. 6.1: from the Gemini XII orbit (287.06 x 260.76 km), dV 97.6 m/s at
/// phi*, the Kepler coast to 90 km, as an inertial planar state at t = 0.
PlanarState gemini_xii_entry_state(double entry_altitude_m = 90.0e3);

/// The flight path of the linear model: the point mass (simulate_entry) from `initial` with
/// `aero` under the bank program, sampled every 0.1 s (EntryOptions' other fields as given;
/// their bank function is replaced). Throws capsule::InputError of field "ld" when the capsule
/// does not come down to the end altitude.
EntryResult entry_trajectory(const PlanarState& initial, const EntryAerodynamics& aero, const BankProgram& bank,
                             const EntryOptions& entry);

}  // namespace capsule::dynamics
