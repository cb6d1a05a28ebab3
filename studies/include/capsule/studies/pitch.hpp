#pragma once
// The pitching motion along the Gemini XII entry as `capsule pitch` and capsule.flight.pitch fly
// it (TR-651 sec. 6.3; docs/pitch.md): the linear model (6.7)-(6.9) about trim along the point
// mass's path, with the report's derivatives (C_m_alpha -0.2, C_L_alpha -1.4, damping bracket -2,
// trim 13 deg, or the ones given) or the tables' own, or the nonlinear model (6.3) flown with the
// point mass on the tables; free or under a control law; then the analysis of the run (max q, the
// amplitude envelope, the (6.24) frequency fit after max q, the slowly-varying envelope). One flow
// for both callers (fly_pitch); they print (or return) the JSON and the rows it gives.
//
// Units: SI (m, s, kg, rad, N m) unless a name says otherwise (*_deg, *_deg_s: degrees as given,
// echoed in the JSON and named in the messages as given). Frames: the pitch angles are about the
// body's pitch axis relative to the air-relative velocity (alpha) and to trim (delta alpha); the
// path is that of dynamics::fly_gemini_xii_pitch (air-relative speed and flight-path angle).
// Errors about the scenario's values are PitchInputErrors naming the field (the names below, the
// Python keywords); the program relabels them as its flags (apps/pitch_command.cpp). The tables'
// loader's messages name the fields "tables" and "afterbody", which the flags spell the same way.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "capsule/aero/cases.hpp"
#include "capsule/aero/table.hpp"
#include "capsule/common/error.hpp"
#include "capsule/dynamics/pitch.hpp"
#include "capsule/dynamics/pitch_scenario.hpp"
#include "capsule/studies/stability_json.hpp"

namespace capsule::studies {

/// The static table and the damping table of the pitching motion, with where they came from.
struct PitchTableSet {
  std::unique_ptr<dynamics::PitchTables> tables;
  aero::AeroTable statics;  ///< the static coefficients (the trim per Mach)
  std::string source;       ///< the folder as given, or the in-process preset's description
  /// The damping table's D (its header's, with its source) or the in-process mesh's
  /// (studies::rate_diameter); nullopt when a damping table carries none.
  std::optional<RateDiameter> diameter;
};

/// folder given: folder/aero_table.csv (`capsule aero ... --table`) and folder/damping_table.csv
/// (`capsule derivs ... --damping-table`), InputError (field "tables") when the folder or a file
/// is missing, the readers' errors naming the file. Without a folder: built in process from the
/// gemini preset (geometry::generate_shape, default resolution) under the gemini case at Mach 20,
/// centroid shadowing: the Newtonian statics over alpha -10..45 deg by 1 deg and the damping of
/// the separated-flow model `afterbody` (aero::parse_afterbody_model, field "afterbody") at each
/// Mach's trim, Mach 1.5, 2, 3, 5, 10, 20, 30 (dynamics::build_pitch_tables).
PitchTableSet load_pitch_tables(const std::optional<std::string>& folder, const std::string& afterbody);

/// The D of the rates q D/(2V), m: given_m (the caller has checked it is a positive length; its
/// source given_source names the flag or keyword), else the tables' (when loaded and carrying
/// one), else 2 ref_length_m with source "2 x ref_length_m (the report's c is the maximum radius)".
RateDiameter pitch_rate_diameter(const std::optional<double>& given_m, const std::string& given_source,
                                 const PitchTableSet* tables, double ref_length_m);

/// An error about a value of a PitchScenario (its checks, and the nonlinear run that does not come
/// down: field "ld"), field as below. The errors met inside the library stay plain InputErrors with
/// the library's own fields (load_pitch_tables' "tables", PitchVehicle::validate's, parse_control's
/// "control", make_atmosphere's "atmosphere", ...), which a caller relabelling the scenario's
/// fields leaves as they are.
class PitchInputError : public InputError {
 public:
  using InputError::InputError;
};

/// One pitch run: the scenario, the model and its derivatives, the control law, the vehicle, the
/// entry's bank program and path, the integrator's sampling and the analysis's fit window.
struct PitchScenario {
  std::string scenario = "gemini-xii";  ///< gemini-xii (field "scenario")
  std::string model = "linear";         ///< linear | nonlinear (field "model")
  std::string derivatives = "report";   ///< report | computed (from the tables; field "derivatives")

  // The linear model's derivatives given instead of the report's (dynamics::GivenDerivatives):
  // not with the nonlinear model nor the computed derivatives (field "derivatives"); at most one of
  // damping_bracket, cmq_sum and cmq_sum_2VD (field "damping_bracket").
  std::optional<double> damping_bracket;  ///< the report's damping bracket (-2), field "damping_bracket"
  std::optional<double> cm_alpha;         ///< C_m_alpha, per rad (field "cm_alpha")
  std::optional<double> cl_alpha;         ///< C_L_alpha, per rad (field "cl_alpha")
  std::optional<double> cmq_sum;          ///< C_mq + C_malphadot, rates q c/V (field "cmq_plus_cmalphadot")
  std::optional<double> cmq_sum_2VD;      ///< the same in NASA's q D/(2V), S D (field "cmq_plus_cmalphadot_2VD")
  std::optional<double> alpha_trim_deg;   ///< the trim the motion is about, deg, in (-60, 60) (field "alpha_trim_deg")

  /// D of NASA's rate convention, m, > 0 (field "diameter_m"): given, else the tables', else 2 c
  /// (pitch_rate_diameter); diameter_source names the given one in the JSON (the flag, the keyword).
  std::optional<double> diameter_m;
  std::string diameter_source = "diameter_m";

  /// The control law (dynamics::parse_control: none | pd:K0:K1 | rate-deadband:DEG_S:TORQUE_NM)
  /// with the rate gyro's sampling period (s), the thrusters' moment arm (m) and specific impulse (s).
  std::string control = "none";
  double control_period_s = 0.01, moment_arm_m = 0.0, isp_s = 0.0;

  double amplitude0_deg = 10.0;  ///< release offset from trim at the entry, deg, in [-45, 45]

  /// The tables (load_pitch_tables) when the nonlinear model or the computed derivatives need
  /// them: the folder, unset for the gemini preset built in process with damping under afterbody.
  std::optional<std::string> tables;
  std::string afterbody = "newtonian";

  double ld = 0.19;               ///< vertical L/D of the lift-up phase, in [-1, 1] (field "ld")
  double roll_start_s = 170.0;    ///< the roll starts (mean L/D 0), s, >= 0
  double roll_rate_deg_s = 15.0;  ///< roll rate, deg/s, in [-360, 360]; 0: held at 90 deg bank
  double ballistic_coefficient_m2_kg = 1.46045e-3;  ///< B of the report's path, (1e-5, 1) m^2/kg
  double mass_kg = aero::GeminiCase::mass_kg;
  std::optional<double> Iy_kg_m2;  ///< pitch moment of inertia; unset: m c^2 (c the reference length)

  double entry_altitude_m = 90e3;  ///< start (t = 0), in (20e3, 200e3] m (field "entry_altitude_m")
  double end_altitude_m = 15e3;    ///< end (drogue), in [0, entry_altitude_m) (field "end_altitude_m")
  /// The altitudes as the program's flags give them, km (both or neither): when set, the checks
  /// are on them ((20, 200] km; [0, entry altitude)), the errors name the fields
  /// "entry_altitude_km" and "end_altitude_km" and the messages show them as given.
  std::optional<double> entry_altitude_km_given, end_altitude_km_given;
  double inclination_deg = 30.0;  ///< orbit inclination, deg, in [-180, 180]
  std::string atmosphere = "us76";  ///< dynamics::make_atmosphere (us76 | exponential)
  dynamics::PitchOptions options;   ///< output_interval_s, max_time_s (the nonlinear run's limit)
  double fit_window_s = 80.0;       ///< the omega_n fit after max q for (6.24), s, > 0

  /// How the messages show a value: capsule::number_text (the Python module's) unless the
  /// caller shows its values otherwise (the program: fmt's "{}").
  std::string (*value_text)(double) = &capsule::number_text;

  /// The nonlinear model or the computed derivatives: the run needs the tables.
  bool tabulated() const { return model == "nonlinear" || derivatives == "computed"; }
  /// The checks of the values before any work, in the order fly_pitch meets them, each a
  /// PitchInputError naming its field: scenario, model, derivatives (its name, then given
  /// derivatives with the tables), amplitude0_deg, ld, roll_start_s, roll_rate_deg_s, the entry and
  /// end altitudes, ballistic_coefficient_m2_kg, fit_window_s, inclination_deg. fly_pitch checks
  /// the rest where it meets them: the vehicle, the control law, the tables, diameter_m, the
  /// atmosphere, then (without tables) the given derivatives (damping_bracket; cm_alpha, cl_alpha,
  /// cmq_plus_cmalphadot(_2VD) finite; alpha_trim_deg).
  void validate() const;
};

/// What both callers print: the JSON of `capsule pitch --json` (pitch_summary_json's), the run
/// (its history: the rows of --csv, dynamics::pitch_history_csv) and its analysis.
struct PitchRun {
  nlohmann::json json;
  dynamics::PitchRun run;
  dynamics::PitchAnalysis analysis;
  std::vector<double> fixed_times_s;  ///< the report's times of the amplitudes, s: 0, 100, 170, 280, 360
  dynamics::ControlLaw control;       ///< the law flown (parsed, with its period, arm and Isp)
  bool tabulated = false;             ///< the tables' derivatives (else the report's or the given)
  /// The clamps of the tables' lookups, each "Mach a to b lies outside the table's c to d" (the
  /// damping table's, the alpha range in deg); the callers warn "tables: ...; clamped".
  std::vector<std::string> clamps;
};

/// Flies the scenario: validates it (in its order, interleaved with the work so that the first
/// error is the one the program has always reported), builds the vehicle (the tables' reference
/// area and length when loaded), the control law and the tables, flies dynamics::fly_gemini_xii_pitch,
/// then analyses the run (dynamics::analyse_pitch at fixed_times_s, over fit_window_s) and builds
/// the JSON. PitchInputError "ld" when the nonlinear run does not come down to the end altitude
/// within options.max_time_s.
PitchRun fly_pitch(const PitchScenario& s);

}  // namespace capsule::studies
