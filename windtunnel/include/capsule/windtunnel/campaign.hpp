#pragma once
// A tunnel campaign (TR-651 sec. 6.4): a scaled model on its sting in one test section, held at a
// mean attitude, oscillated free (6.35) or forced (6.38) at each of a list of amplitudes, several
// noisy runs each; the tables of the separated-flow model built about the attitude (widened when the
// static equilibrium on the sting lies off it), the model's own linearisation there, the mount
// identified from a wind-off tare, and the flight's reduced frequency for the similarity check.
// SI throughout: angles in rad, frequencies in rad/s, lengths at the model's scale where stated.
#include <optional>
#include <vector>

#include "capsule/aero/afterbody.hpp"
#include "capsule/windtunnel/tunnel.hpp"

namespace capsule::windtunnel {

enum class Method { free, forced };

struct CampaignSpec {
  Method method = Method::free;
  double alpha_neutral_rad = 0.0;     ///< the attitude at the spring's neutral (the tables' centre)
  std::vector<double> amplitudes_rad;  ///< one sweep row each; not empty
  int runs = 1;                        ///< runs per amplitude, seeds seed, seed + 1, ...
  unsigned seed = 1;
  RunOptions run;                      ///< noise, cycles, sampling, forcing; amplitude and seed set per run
  double scale = 0.1;                  ///< F: model lengths over full-scale lengths
  double vbar_ratio = 1.0;             ///< V_bar / V of the afterbody's lag
  double table_step_rad = 0.5 * kDeg;  ///< the tables' grid step
  int check_points = 0;                ///< > 0: check_tables at that many random points
};

/// The mean and its standard error (the sample standard deviation over sqrt(n); 0 for one run).
struct MeanAndError {
  double mean = 0.0, std_error = 0.0;
};
MeanAndError mean_and_error(const std::vector<double>& v);

/// One amplitude's results: the means over the runs, and the first run's fits.
struct AmplitudeResult {
  double amplitude_rad = 0.0;
  double k = 0.0;
  MeanAndError Cm_alpha_minus_k2_Cmqdot, Cmq_plus_Cmalphadot_cV;
  // free: the first run's wind-on and wind-off fits
  double omega_on_rad_s = 0.0, omega_off_rad_s = 0.0, mu_on_1_s = 0.0, mu_off_1_s = 0.0;
  // forced: the first run's response
  double omega_rad_s = 0.0, amplitude_ratio = 0.0, phase_deg = 0.0;
};

struct CampaignResult {
  SeparatedFlowTables tables;
  double theta_static_rad = 0.0;      ///< the static equilibrium on the sting, from the neutral attitude
  double delay_s = 0.0;               ///< the afterbody's lag
  std::vector<AmplitudeResult> sweep;
  std::optional<FreeResult> first_free;      ///< the first amplitude's first run (free)
  std::optional<ForcedResult> first_forced;  ///< the first amplitude's first run (forced)
  /// The model's own linearisation at the equilibrium: quasi-steady (omega -> 0, what capsule
  /// derivs gives) and at the test's frequency (the lag turned by e^{-i omega dt}: what (6.35)
  /// and (6.38) measure), with that frequency's reduced frequency c omega / V.
  double Cm_alpha = 0.0, Cmq_plus_Cmalphadot_cV = 0.0;
  LinearResponse at_test_frequency;
  double k_test = 0.0;
  /// The mount from two wind-off forced runs at 0.8 and 1.2 of the wind-off resonance; empty when
  /// the mount has no mechanical damping.
  std::optional<Mount> mount_from_tare;
  std::optional<TableCheck> table_check;
};

/// Runs the campaign on the full-scale split body (coefficients do not depend on scale; `model`
/// carries the scaled lengths). Throws what the runs throw (tunnel.hpp).
CampaignResult run_campaign(const aero::SplitBody& body, const aero::AeroCase& c, const aero::AfterbodyModel& afterbody,
                            const TestSection& section, const ModelScale& model, const Mount& mount,
                            const CampaignSpec& spec);

/// The flight's reduced frequency k_a = c omega_a / V with omega_a^2 = -S q c C_m_alpha / I_y
/// (0 for a statically unstable C_m_alpha), for the similarity of tunnel and flight.
double flight_reduced_frequency(const aero::Reference& ref, double Cm_alpha, double q_Pa, double V_m_s,
                                double Iy_kg_m2);

}  // namespace capsule::windtunnel
