#pragma once
// The atmospheric entry as `capsule entry` and capsule.flight.entry fly it (TR-651 ch. 5): the
// entry point from the deorbit and coast (sec. 5.2, Table 4.1) or as given, then Chapman's
// equations (5.12)-(5.13), with the Earth's rotation (5.30)-(5.32), or the planar point mass over
// the rotating Earth (dynamics/point_mass.hpp) with constant or trimmed-table aerodynamics. One
// flow for both callers; they print (or return) the JSON and the history rows it gives.
//
// Units: SI (m, s, rad, m/s, kg, m^2/kg) unless a name says otherwise (*_deg: degrees as given,
// echoed and named in messages as given). Frames: u_bar and gamma are inertial for the original
// Chapman form and the point mass's start, relative to the air for chapman-rotating (4.15).
// Errors are capsule::InputError naming the field (the names below, the Python keywords); the
// program relabels them as its flags (apps/entry_command.cpp).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "capsule/aero/cases.hpp"
#include "capsule/aero/table.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/dynamics/orbit.hpp"
#include "capsule/studies/flight_outputs.hpp"

namespace capsule::studies {

/// An error about a value of an EntryScenario (its checks, the burn that does not reach the
/// ground, the point mass that does not come down), field as below; the errors met inside the
/// solvers stay plain InputErrors with the library's own fields (dynamics::ChapmanInput::validate's
/// "junction", "entry_altitude_km", ...), which a caller relabelling the scenario's fields leaves
/// as they are.
class EntryInputError : public InputError {
 public:
  using InputError::InputError;
};

/// One entry: the model, where it starts, the vehicle, the atmosphere and the heating.
struct EntryScenario {
  std::string model = "chapman";  ///< chapman | chapman-rotating | point-mass (field "model")

  // The entry point: from the coast after the retro burn (orbit, dv_m_s at phi_rad or phi*,
  // studies::retro_burn), unless u_bar and gamma_deg give it (they go together).
  dynamics::ReferenceOrbit orbit;  ///< the mission orbit (the caller's studies::mission_orbit)
  double inclination_rad = 30.0 * kDeg;  ///< checked by the caller, whose message names its input
  double dv_m_s = aero::GeminiCase::deorbit_dv_m_s;  ///< retro increment, m/s (field "dv_m_s")
  std::optional<double> phi_rad;  ///< burn angle below retrograde; unset: the optimal phi* (3.13)
  std::optional<double> u_bar;  ///< V / V_c at the entry altitude, in (0.1, 1.5) (field "u_bar")
  std::optional<double> gamma_deg;  ///< flight-path angle there, deg, in (-30, 0) (field "gamma_deg")

  double entry_altitude_m = 90e3;  ///< entry interface H_i, (0, 200e3] m (field "entry_altitude_m")
  double end_altitude_m = 15e3;  ///< end (drogue), [0, H_i) m (field "end_altitude_m")
  /// The altitudes as the JSON echoes them (entry_altitude_km, end_altitude_km) and the messages
  /// show them: the program's flags as typed (km x 1e3 / 1e3 need not give back the km typed);
  /// unset, the metres / 1e3.
  std::optional<double> entry_altitude_km_given, end_altitude_km_given;

  double ld = 0.19;  ///< L/D, [-2, 2] (field "ld"); a rolling capsule: 0
  double ballistic_coefficient_m2_kg = 1.46045e-3;  ///< B = C_D S / (2 m), (1e-5, 1) m^2/kg
  std::string junction = "u-offset";  ///< Kepler/Chapman junction: r-tilde | u-offset (Chapman only)
  std::string atmosphere = "exponential";  ///< exponential; us76 for the point mass only
  std::string heating = "chapman";  ///< chapman | sutton-graves (point mass; Chapman's is (5.23))
  double nose_radius_m = 3.658;  ///< stagnation-point radius R_s (Gemini heat shield)
  double emissivity = 0.8;  ///< heat-shield emissivity for T_ws (assumed)
  double bank_deg = 0.0;  ///< constant bank, deg, [-180, 180], 0 = lift up (point mass)

  /// The point mass's trimmed aerodynamics (B and L/D per Mach at trim, dynamics::trimmed_rows
  /// with mass_kg; ld and the B above are then not used): the table object when given (not
  /// owned), else the one read from aero_table_file. aero_table_file is also the file the JSON
  /// names (nullopt: a table object). A table object with a Chapman model is an InputError
  /// (field "aero_table"); a file name alone with a Chapman model is not read, only echoed
  /// (aero_source "table"), as the program has always done with --aero-table.
  const aero::AeroTable* aero_table = nullptr;
  std::optional<std::string> aero_table_file;
  double mass_kg = aero::GeminiCase::mass_kg;

  /// How the messages show a value: capsule::number_text (the shortest text that reads back, the
  /// Python module's) unless the caller shows its values otherwise (the program: fmt's "{}").
  std::string (*value_text)(double) = &capsule::number_text;

  bool point_mass() const { return model == "point-mass"; }
  /// Every check of the values, in the order fly_entry meets them, each an EntryInputError naming its
  /// field: the altitudes, u_bar with gamma_deg, junction, ld, B, model, aero_table, the entry
  /// point (u_bar and gamma_deg ranges, or dv_m_s positive), then per model: the exponential
  /// atmosphere for Chapman; heating and bank_deg for the point mass. The atmosphere's name is
  /// checked where it is made (dynamics::make_atmosphere, field "atmosphere"), the burn's angle by
  /// studies::retro_burn.
  void validate() const;
};

/// What both callers print: the JSON of `capsule entry --json` (entry_json's) and the rows of its
/// --csv, with the entry point used.
struct EntryRun {
  nlohmann::json json;
  std::vector<EntryHistoryRow> rows;
  double u_bar_i = 0.0;  ///< V / V_c at H_i (relative to the air for chapman-rotating)
  double gamma_i_rad = 0.0;  ///< flight-path angle at H_i, rad
};

/// Flies the scenario: validates it (in its order, interleaved with the work so that the first
/// error is the one the program has always reported), finds the entry point, then solves
/// Chapman's equations (solve_chapman; the upper arc through the entry point, the junction rule)
/// or integrates the point mass from H_i (simulate_entry, with an event at min(90 km, H_i) for
/// the report's 90-15 km segment). EntryInputError "dv_m_s" when the burn does not reach the ground,
/// "ld" when the point mass does not come down to the end altitude within its time limit.
EntryRun fly_entry(const EntryScenario& s);

}  // namespace capsule::studies
