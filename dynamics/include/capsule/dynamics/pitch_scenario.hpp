#pragma once
// The Gemini XII pitch scenario between its inputs and its report (TR-651 sec. 6.3; docs/pitch.md):
// the report's derivatives with the ones given instead, the tables' derivatives over Mach, the bank
// of the lift-up phase, and the analysis of a run (max q, the amplitude envelope and its values at
// fixed times, the (6.24) frequency fit after max q, the slowly-varying envelope).
// SI throughout: angles in rad, times in s, lengths in m.
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <optional>
#include <utility>
#include <vector>

#include "capsule/aero/afterbody.hpp"
#include "capsule/aero/table.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/dynamics/atmosphere.hpp"
#include "capsule/dynamics/pitch.hpp"
#include "capsule/dynamics/pitch_analysis.hpp"

namespace capsule::dynamics {

/// Derivatives given instead of the report's (TR-651 sec. 6.3: C_m_alpha -0.2, C_L_alpha -1.4,
/// damping bracket -2, trim 13 deg). At most one of damping_bracket, Cmq_sum_cV and Cmq_sum_2VD.
struct GivenDerivatives {
  std::optional<double> damping_bracket;  ///< the report's -2 unless given
  std::optional<double> Cm_alpha;         ///< per rad
  std::optional<double> CL_alpha;         ///< per rad
  std::optional<double> Cmq_sum_cV;       ///< C_mq + C_malphadot, rates q c/V, moments S c
  std::optional<double> Cmq_sum_2VD;      ///< the same in NASA's convention, rates q D/(2V), moments S D
  std::optional<double> alpha_trim_rad;
  bool any() const {
    return damping_bracket || Cm_alpha || CL_alpha || Cmq_sum_cV || Cmq_sum_2VD || alpha_trim_rad;
  }
};

/// The report's derivatives (report_gemini_derivatives) with the given ones instead. A given
/// C_L_alpha keeps the damping bracket: C_mq c/V = Iy/(m c^2) (C_L_alpha + bracket) follows it,
/// unless C_mq + C_malphadot is given too. `diameter_m` converts Cmq_sum_2VD to c/V.
PitchDerivatives given_derivatives(const GivenDerivatives& given, const PitchVehicle& vehicle, double diameter_m);

/// The tables' derivatives (PitchTables::derivatives) at their Mach rows with a stable trim,
/// linear in Mach between them and held outside. InputError (field "tables") when no Mach row
/// has a stable trim.
std::function<PitchDerivatives(double)> tabulated_derivatives(const PitchTables& tables);

/// The lift-up phase's bank: the bank sigma_0 that gives the vertical L/D `ld` at the entry
/// point, L/D_trim cos sigma_0 = ld, from the tables' trim at the entry Mach. The Mach is that of
/// the air-relative speed: the inertial along-track speed less the Earth's rotation
/// omega cos(i) r. |ld| above |L/D_trim|: 0 (lift up) or pi (lift down).
struct LiftUpBank {
  double sigma0_rad = 0.0;
  double ld_at_trim = 0.0;  ///< -C_L/C_D at the entry Mach's trim
};
LiftUpBank lift_up_bank(const PlanarState& entry, double entry_altitude_m, double inclination_rad,
                        const Atmosphere& atmosphere, const PitchTables& tables,
                        const std::function<PitchDerivatives(double)>& derivatives, double ld);

/// The nonlinear model's tables built in process from the panel model: the statics of `solver`
/// over `mach` and `alpha_rad` at beta 0, and the damping of the split model under `afterbody`
/// at each Mach's trim (aero::build_damping_table), both about c.ref.
struct BuiltPitchTables {
  aero::AeroTable statics;
  std::unique_ptr<PitchTables> tables;
};
BuiltPitchTables build_pitch_tables(const aero::NewtonianSolver& solver, const aero::SplitBody& body,
                                    const aero::AeroCase& c, const aero::AfterbodyModel& afterbody,
                                    const std::vector<double>& mach, const std::vector<double>& alpha_rad);

/// The Gemini XII entry flown with its pitching motion (TR-651 sec. 6.3): from
/// gemini_xii_entry_state at the entry altitude to the end altitude, the bank program lift up
/// (the bank giving the vertical L/D `ld`, from the tables' trim when there are tables) until
/// roll_start_s, then rolling at roll_rate_rad_s (0: held at 90 deg, no lift in the vertical
/// plane). The linear model (6.7)-(6.9) flies the point mass's path (the tables' trimmed
/// aerodynamics, else constant B and L/D) with the tables' derivatives, else the report's with the
/// given ones; the nonlinear model (6.3) flies the tables along its own point mass.
struct GeminiXiiPitch {
  PitchVehicle vehicle;
  ControlLaw control;
  PitchOptions options;
  bool nonlinear = false;
  const PitchTables* tables = nullptr;      ///< required by the nonlinear model; not owned
  const aero::AeroTable* statics = nullptr;  ///< the tables' statics, with tables; not owned
  GivenDerivatives given;                    ///< without tables
  double diameter_m = 0.0;                   ///< D of NASA's rate convention (given.Cmq_sum_2VD)
  const Atmosphere* atmosphere = nullptr;    ///< required; not owned
  double inclination_rad = 30.0 * kDeg;
  double entry_altitude_m = 90.0e3, end_altitude_m = 15.0e3;
  double ld = 0.19;
  double roll_start_s = 170.0, roll_rate_rad_s = 15.0 * kDeg;
  double ballistic_coefficient_m2_kg = 1.46045e-3;  ///< without tables
  double amplitude0_rad = 10.0 * kDeg;              ///< the release offset from trim
};
struct GeminiXiiPitchRun {
  PitchRun run;
  BankProgram bank;
  double ld_at_trim = 0.0;  ///< the lift-up L/D at the entry Mach's trim (ld without tables)
  std::function<PitchDerivatives(double mach)> derivatives;
};
/// InputError of field "tables" for tables without a stable trim (tabulated_derivatives,
/// trimmed_rows); what the runs throw. A nonlinear run that does not reach the end altitude
/// returns with run.reached_end false.
GeminiXiiPitchRun fly_gemini_xii_pitch(const GeminiXiiPitch& scenario);

/// The history as CSV: t_s, altitude_km, V_m_s, q_Pa, rho_kg_m3, mach, alpha_deg, alpha_trim_deg,
/// delta_alpha_deg, alpha_dot_deg_s, pitch_rate_deg_s, omega_n_rad_s, zeta, control_torque_Nm,
/// bank_deg (in (-180, 180]); 10 significant digits.
std::string pitch_history_csv(const PitchRun& run);

/// A run's analysis (pitch_analysis.hpp applied to the scenario).
struct PitchAnalysis {
  std::size_t max_q_index = 0;          ///< into run.history: the largest dynamic pressure
  std::vector<Extremum> extrema;
  std::vector<AmplitudePoint> envelope;
  /// The envelope at each of the fixed times; empty past the run's end.
  std::vector<std::optional<double>> amplitude_at_fixed_rad;
  std::optional<FrequencyFit> fit;      ///< omega_n fitted over [t_max_q, t_max_q + fit window]
  double amplitude_at_max_q_rad = 0.0;
  double amplitude_at_end_rad = 0.0;
  bool divergent = false;               ///< the amplitude at the end exceeds that at max q
  /// The slowly-varying envelope's anchor: the first envelope point at or after the first sample
  /// where omega_n changes slowly, |d omega_n/dt| < 0.05 omega_n^2 (twenty cycles per e-fold of
  /// the frequency and more). Empty when none is.
  std::optional<AmplitudePoint> anchor;
  std::vector<AmplitudePoint> slowly_varying;  ///< every 2 s from the anchor to the end
  /// (t, A) at the fixed times within [anchor, end]; A is NaN where omega_n is not finite.
  std::vector<AmplitudePoint> slowly_varying_at_fixed;
};
/// `amplitude0_rad`: the release offset from trim (the envelope's start); `fit_window_s` > 0.
PitchAnalysis analyse_pitch(const PitchRun& run, double amplitude0_rad, double fit_window_s,
                            const std::vector<double>& fixed_times_s);

}  // namespace capsule::dynamics
