#pragma once
// The Gemini XII pitch scenario between its inputs and its report (TR-651 sec. 6.3; docs/pitch.md):
// the report's derivatives with the ones given instead, the tables' derivatives over Mach, the bank
// of the lift-up phase, and the analysis of a run (max q, the amplitude envelope and its values at
// fixed times, the (6.24) frequency fit after max q, the slowly-varying envelope).
// SI throughout: angles in rad, times in s, lengths in m.
#include <cstddef>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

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
