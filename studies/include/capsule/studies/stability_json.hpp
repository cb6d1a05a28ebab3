#pragma once
// The JSON forms of the dynamic-stability commands, shared by the program (apps/
// stability_commands.cpp, apps/tunnel_command.cpp) and the Python module (python/src/
// stability.cpp), so that `capsule derivs|calibrate|tunnel --json` and capsule.stability's dicts
// carry the same keys from one builder. Units as the keys say: SI, angles in degrees where a key
// ends in _deg, derivatives per rad, rates non-dimensional with c/V (_cV) or with D/(2V) (_2VD);
// docs/dynamic_stability.md and docs/windtunnel.md give the keys' meaning, TR-651 sec. 6 the
// quantities.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "capsule/aero/afterbody.hpp"
#include "capsule/aero/calibration.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/damping.hpp"
#include "capsule/aero/dynamic_derivatives.hpp"
#include "capsule/aero/coefficients.hpp"
#include "capsule/geometry/mesh.hpp"
#include "capsule/windtunnel/campaign.hpp"
#include "capsule/windtunnel/test_section.hpp"
#include "capsule/windtunnel/tunnel.hpp"

namespace capsule::studies {

// ---- the rate convention's diameter ------------------------------------------------------

/// The D of NASA's rate convention D/(2V), m, and where it came from (the JSON's D_m, D_source).
struct RateDiameter {
  double m = 0.0;
  std::string source;
};

/// `given_m` (already checked positive by the caller, whose message names its flag or keyword)
/// with source `given_source` ("--diameter" on the command line, "diameter_m" in Python); else
/// the mesh's maximum diameter normal to x_B (geometry::max_diameter_normal_to_x_m), source
/// "mesh: twice the largest distance of a vertex from the x_B axis".
RateDiameter rate_diameter(const std::optional<double>& given_m, const geometry::Mesh& mesh,
                           const std::string& given_source);

// ---- derivs ---------------------------------------------------------------------------------

/// A trim under an afterbody model, as `capsule calibrate --json`'s "calibrated" and "newtonian"
/// and capsule.stability.SplitBody.trim: alpha_deg, CL, CD, L_over_D, Cm_alpha_per_rad, stable.
nlohmann::json model_trim_json(const aero::ModelTrim& t);

/// `capsule derivs --json` without its "stability", "split_table" and "damping_table" keys:
/// body (its name), afterbody (the model's text), mach (null for M -> infinity), alpha0_deg (as
/// given), trim (null unless expanded about one: alpha_deg, CL, CD, L_over_D, stable), vbar_ratio
/// and step_deg (as given), the split-model partials and arms, Ericsson's (6.30)-(6.31) and what
/// they drop, the complete linearisation (c/V), the same in the D/(2V) convention with D_m and
/// D_source, and "conventions". ref_length_m is the c of the c/V convention, m.
nlohmann::json derivs_json(const std::string& body, const aero::AfterbodyModel& model, double mach, double alpha0_rad,
                           const std::optional<aero::ModelTrim>& trim, double vbar_ratio, double step_deg,
                           const aero::DampingDerivatives& dd, double ref_length_m, const RateDiameter& D);

/// The stability picture's keys (derivs' "stability"): V_mps (the condition's), omega_n_rad_s and
/// zeta (null when undefined: statically unstable), two_zeta_omega_n_per_s, static_stable,
/// dynamic_stable.
nlohmann::json stability_picture_json(const aero::FlightCondition& f, const aero::StabilityPicture& p);

/// derivs' "stability" at a flight condition: q_Pa (Pa), rho_kg_m3, mass_kg, Iy_kg_m2 (about the
/// CG), V = sqrt(2 q / rho); aero::stability with the reference and dd's CL_alpha, Cm_alpha,
/// Cmq_cV, Cmalphadot_cV: V_mps, omega_n_rad_s and zeta (null when undefined),
/// two_zeta_omega_n_per_s, static_stable, dynamic_stable.
nlohmann::json flight_stability_json(double q_Pa, double rho_kg_m3, double mass_kg, double Iy_kg_m2,
                                     const aero::Reference& ref, const aero::DampingDerivatives& dd);

// ---- calibrate ------------------------------------------------------------------------------

/// `capsule calibrate --json`: body, target_trim_deg, target_ld (null when not given), turn_deg,
/// q_ratio, afterbody (the calibrated model's text), ld_target_met and ld_range_scanned (null
/// without target_ld), calibrated and newtonian (model_trim_json; newtonian null without a trim).
nlohmann::json calibration_json(const std::string& body, double target_trim_deg, const std::optional<double>& target_ld,
                                const aero::Calibration& cal, const std::optional<aero::ModelTrim>& newtonian);

// ---- tunnel ---------------------------------------------------------------------------------

/// The default pitch inertia of a tunnel model, kg m^2: a uniform solid of the mesh scaled by
/// `scale` (F), of mass `mass_kg` (default aero::GeminiCase::mass_kg F^3, 2178 kg F^3), about the
/// scaled CG (cg_m x F; cg_m the full-scale CG, m), its I_yy.
double default_model_inertia_kg_m2(const geometry::Mesh& mesh, double scale, const std::optional<double>& mass_kg,
                                   const Eigen::Vector3d& cg_m);

/// The flight condition of the tunnel summary's similarity: q (Pa), V (m/s), I_y (kg m^2).
struct TunnelFlight {
  double q_Pa = 20000.0;
  double V_mps = 3300.0;
  double Iy_kg_m2 = aero::GeminiCase::pitch_inertia_printed_kg_m2;
};

/// The campaign's rows, one per amplitude: amplitude_deg (as given); free: omega_on_rad_s,
/// omega_off_rad_s, mu_on_1_s, mu_off_1_s; forced: frequency_hz, amplitude_ratio (rad per N m),
/// phase_deg; then k, Cm_alpha_minus_k2_Cmqdot, Cmq_plus_Cmalphadot_cV (the runs' means) and,
/// with runs > 1, their _std_error.
nlohmann::json tunnel_sweep_json(const windtunnel::CampaignResult& cr, windtunnel::Method method, int runs);

/// `capsule tunnel free|forced --json`: the first sweep row's keys, method, runs,
/// alpha_spring_neutral_deg (as given), alpha_mean_deg (on the sting), afterbody, delay_s, model
/// (the model's own linearisation), mount_from_tare (with mechanical damping), test_section,
/// mount, scale, similarity (k_tunnel, k_flight at `flight` with the full-scale reference `ref`,
/// flight), sweep (for several amplitudes) and table_check (when the tables were checked).
/// campaign gives method, runs, alpha_neutral_rad and scale.
nlohmann::json tunnel_json(const windtunnel::CampaignSpec& campaign, const windtunnel::CampaignResult& cr,
                           const aero::AfterbodyModel& model, const windtunnel::TestSection& s,
                           const windtunnel::Mount& mount, const aero::Reference& ref, const TunnelFlight& flight);

}  // namespace capsule::studies
