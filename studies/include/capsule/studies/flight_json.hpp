#pragma once
// The JSON of the flight results (TR-651 ch. 3-6): `capsule deorbit --json`, `coast --json`,
// `coast --two-burn --json`, `entry --json` and `pitch --json`, which capsule.flight returns as
// dicts. One builder per result, called by both (docs/flight.md and docs/pitch.md give the keys).
// Keys carry their units (km, min, deg, kmps, ...); every argument is SI (m, s, rad, m/s) unless
// its name says otherwise (the *_km and *_deg values a JSON echoes as the user gave them).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "capsule/dynamics/aero_tables.hpp"
#include "capsule/dynamics/chapman.hpp"
#include "capsule/dynamics/orbit.hpp"
#include "capsule/dynamics/pitch_scenario.hpp"
#include "capsule/dynamics/point_mass.hpp"
#include "capsule/studies/flight_outputs.hpp"

namespace capsule::studies {

// ---- the mission orbit and the retro burn (TR-651 ch. 3) ------------------------------------

/// The names of the orbit's inputs in the caller's vocabulary (flags, keywords), for the errors.
struct OrbitInputNames {
  std::string altitude, apogee, perigee;
};

/// The checks of the orbit's inputs: altitude_m excludes the apsides, which go together. InputError
/// (field names.altitude or names.apogee) naming the inputs by `names`.
void check_orbit_inputs(const std::optional<double>& apogee_m, const std::optional<double>& perigee_m,
                        const std::optional<double>& altitude_m, const OrbitInputNames& names);
/// The mission orbit: circular at altitude_m, else from the apsides' heights (m), else Gemini XII's
/// (aero::GeminiCase); check_orbit_inputs first.
dynamics::ReferenceOrbit mission_orbit(const std::optional<double>& apogee_m, const std::optional<double>& perigee_m,
                                       const std::optional<double>& altitude_m, const OrbitInputNames& names);

/// The retro burn: dv_m_s (the caller has checked it is a positive speed) at phi_rad as given, or
/// at the optimal phi* (3.13); nullopt when no phi* exists and none is given. dynamics::validate'd.
std::optional<dynamics::RetroBurn> retro_burn(const dynamics::ReferenceOrbit& orbit, double dv_m_s,
                                              const std::optional<double>& phi_rad);

/// "does not reach the ground: dV ... is below the minimum n H / 4 = ... m/s (3.11)".
std::string not_reaching_text(const dynamics::ReferenceOrbit& orbit, double dv_m_s);

// ---- deorbit and coast (ch. 3-4) --------------------------------------------------------------

/// `capsule deorbit --json`: orbit, dv_mps, k_nH_over_dV, dv_min_mps, phi_opt_deg, phi_limit_deg,
/// phi_deg, reaches_ground, the Euler-Hill arrival (nT_rad, T_min, yT_km, range_km and the dV
/// error sensitivities; null unless it reaches the ground) and kepler (null without a burn; the
/// times to kepler_altitudes_m keyed by km as "{:g}").
nlohmann::json deorbit_json(const dynamics::ReferenceOrbit& orbit, double dv_m_s, const std::optional<double>& phi_opt_rad,
                            const std::optional<double>& phi_limit_rad, const std::optional<dynamics::RetroBurn>& burn,
                            const dynamics::EulerHillArrival& arrival, const std::optional<dynamics::KeplerArc>& arc,
                            const std::vector<double>& kepler_altitudes_m);

/// The keys of a row of `capsule coast --json`'s "rows", in the program's column order.
const std::vector<std::string>& coast_row_keys();
/// One row: the coast `arc` where it passes altitude_m, with the air-relative speed for the orbit's
/// inclination (rad); nullopt when the coast does not pass that altitude.
std::optional<nlohmann::json> coast_row_json(const dynamics::KeplerArc& arc, double altitude_m, double inclination_rad);
/// "the coast does not pass ... km (it descends from the burn at ... km; perigee height ... km)".
std::string coast_not_passing_text(const dynamics::KeplerArc& arc, double altitude_m);
/// `capsule coast --json`: phi_deg, e, rows (coast_row_json's) and j2_correction (x_km, vy_mps of (4.16)).
nlohmann::json coast_json(const dynamics::RetroBurn& burn, const dynamics::KeplerArc& arc, nlohmann::json rows,
                          const dynamics::CorrectedInitialState& j2);

/// `capsule coast --two-burn --json` (sec. 4.1b).
nlohmann::json two_burn_json(const dynamics::TwoBurnResult& r);

// ---- entry (ch. 5) ------------------------------------------------------------------------------

/// What `capsule entry --json` echoes of its inputs.
struct EntryJsonInputs {
  std::string model;               ///< chapman | chapman-rotating | point-mass
  double entry_altitude_km = 0.0;  ///< as given
  double end_altitude_km = 0.0;    ///< as given
  double ld = 0.0;
  double ballistic_coefficient_m2_kg = 0.0;
  bool aero_from_table = false;    ///< aero_source "table" (else "constant")
  double u_bar_i = 0.0;
  double gamma_i_rad = 0.0;
  double nose_radius_m = 0.0;
  double emissivity = 0.0;
};

/// The entry by Chapman's equations: the inputs and the result (range_frame inertial for the
/// original form, rotating-earth for the rotating one; junction as given).
nlohmann::json entry_json(const EntryJsonInputs& in, const dynamics::ChapmanResult& c, dynamics::ChapmanForm form,
                          const std::string& junction);

/// The trimmed aerodynamics of a point-mass entry: aero_table {file (null when none: Python's
/// table object), mass_kg, trim rows}, to add_entry_trims.
struct EntryTrims {
  const std::vector<dynamics::TrimmedRow>* rows = nullptr;  ///< not owned
  std::optional<std::string> file;
  double mass_kg = 0.0;
};
/// The point-mass entry: the inputs, the result, its report segment from 90 km; with trims, the
/// aero_table object and the top-level ld and B the table's at its highest Mach.
nlohmann::json entry_json(const EntryJsonInputs& in, const dynamics::EntryResult& r, const dynamics::ReportSegment& seg,
                          const std::string& atmosphere, const std::string& heating, const EntryTrims* trims = nullptr);

/// The history rows of `capsule entry --csv` (range in the result's frame: inertial for the original form).
std::vector<EntryHistoryRow> entry_history_rows(const dynamics::ChapmanResult& c, dynamics::ChapmanForm form);
std::vector<EntryHistoryRow> entry_history_rows(const dynamics::EntryResult& r);

// ---- pitch (sec. 6.3) ---------------------------------------------------------------------------

/// What `capsule pitch --json` echoes of its inputs.
struct PitchJsonInputs {
  std::string scenario, model;
  std::optional<std::string> tables_source;  ///< the tables' source; nullopt: the report's derivatives
  dynamics::ControlLaw control;
  dynamics::PitchVehicle vehicle;
  double diameter_m = 0.0;  ///< D of NASA's rate convention
  std::string diameter_source;
  double roll_rate_deg_s = 0.0, ld = 0.0, amplitude0_deg = 0.0;  ///< as given
};

/// `capsule pitch --json`: the scenario, the vehicle, the derivatives at max q, the bank program,
/// the state at max q, the amplitudes at fixed_times_s (keyed "{:g}"), the fit after max q, the
/// slowly-varying envelope, the peaks after max q, the thrusters, the clamps and the final state.
nlohmann::json pitch_summary_json(const PitchJsonInputs& in, const dynamics::GeminiXiiPitchRun& flown,
                                  const dynamics::PitchAnalysis& an, const std::vector<double>& fixed_times_s);

}  // namespace capsule::studies
