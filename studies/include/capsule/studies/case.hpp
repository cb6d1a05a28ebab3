#pragma once
// The case layer (issue 15, point 1): one case, as typed values, read from one TOML dialect by
// one reader, and used by `capsule database` and `capsule whatif` alike (docs/database.md,
// docs/whatif.md give the files' keys).
//
// The dialect is the union of the two the programs had: the named case at the top level
// (`case = "gemini"`) or under [reference]; the laws under [laws] or, as the what-if had them,
// the leeward and shadow laws under [flow] and the afterbody under [damping]. A key given in
// both places is an error; every file of either form reads as before. Which sections a file
// may have depends on the job that reads it (a database has [outputs], a what-if [sweep],
// [trim], [curves], [entry], [deorbit]); any other key is an error naming its line.
//
// Units: SI inside (m, m^2, rad, kg); the file's degrees (keys ending in _deg) are converted
// here, except the database's alpha_deg and beta_deg, kept as given for its files' labels.
// Body axes B of docs/notation.md (x_B forward from the nose, a CG aft has x < 0).
//
// Errors: the reader throws capsule::InputError naming the file, the line of the offending
// node and its key ("case.toml:12: flow.mach: ..."). The libraries below report a value's
// field ("mach", "cg_m"); the reader relabels it as the key it read the value from.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "capsule/aero/afterbody.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/aero/trim.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/dynamics/orbit.hpp"
#include "capsule/geometry/mesh.hpp"
#include "capsule/studies/whatif.hpp"

namespace capsule::studies {

/// The body: a shape preset with parameters and resolution, or a mesh file (whatif.hpp).
using Body = BodySpec;

/// The body's mesh: the preset generated with its overrides and resolution, or the file read.
geometry::Mesh build_mesh(const Body& body);
/// The body as the outputs name it: the preset, else the mesh file's path.
std::string body_name(const Body& body);

/// The afterbody's separated-flow model (aero::parse_afterbody_model), parsed once when the case
/// is read (a table file is read then), with the text it was given as.
struct Afterbody {
  std::string text = "newtonian";
  aero::AfterbodyModel model;
};

/// The vehicle: its mass and its pitch moment of inertia about the CG; the Gemini module's by
/// default (aero::GeminiCase, TR-651 secs. 5.2, 6.3). Read from [vehicle] (mass_kg, Iy_kg_m2);
/// a what-if's [entry] mass_kg is the same value.
struct Vehicle {
  double mass_kg = aero::GeminiCase::mass_kg;
  /// I_y about the CG, kg m^2; empty: m c^2 with the reference length c (the report's estimate,
  /// sec. 6.3).
  std::optional<double> Iy_kg_m2;
  /// I_y, or m c^2 for the reference length `ref_length_m` when none is given.
  double pitch_inertia_kg_m2(double ref_length_m) const;
  /// InputError about the field "mass_kg" or "Iy_kg_m2" for a value that is not positive and finite.
  void validate() const;
};

/// The mission: the orbit the module leaves and its retro burn (TR-651 ch. 3); Gemini XII's by
/// default (aero::GeminiCase). Read from [mission] (apogee_km and perigee_km, or altitude_km;
/// dv_mps, phi_deg, interface_altitude_km, inclination_deg); a what-if's [deorbit] varies its
/// dV and phi.
struct Mission {
  dynamics::ReferenceOrbit orbit;                     ///< default: Gemini XII, 287.06 x 260.76 km
  double dv_m_s = aero::GeminiCase::deorbit_dv_m_s;   ///< the retro increment
  std::optional<double> phi_rad;                      ///< below retrograde; empty: phi* of dV (3.10)
  double interface_altitude_m = 90.0e3;               ///< the entry interface
  double inclination_rad = 30.0 * kDeg;               ///< the orbit's inclination (the report's 30 deg)
  Mission();
  /// InputError about the field "dv_m_s", "phi_rad", "interface_altitude_m" or "inclination_rad".
  void validate() const;
};

/// The deorbit study of one mission: its orbit, interface and inclination, its one dV and phi.
DeorbitStudy deorbit_study(const Mission& m);

/// Which program reads the case: it decides the sections a file may have. `command` is a
/// single command's --config file (read_command_config).
enum class CaseJob { database, whatif, command };

/// The outputs of a database ([outputs]).
struct DatabaseOutputs {
  bool csv = true, daveml = true, jsbsim = true, tables = true;
  std::optional<std::size_t> chunk_attitudes;  ///< attitudes per chunk, >= 1
};

/// A case as read. `aero` is resolved: the named case's values, replaced by every value the
/// file gives; `given` says which of the reference quantities and the flow the file (or the
/// named case) set, for the jobs' own requirements.
struct Case {
  std::string file;              ///< the case file, as named to the reader
  std::string name;              ///< database: name; what-if: title
  std::string description;       ///< database
  std::string preset;            ///< the named case ("gemini") or empty
  std::optional<Body> body;      ///< [body]
  aero::AeroCase aero;           ///< flow (at the first Mach), pressure model, reference (first CG)
  struct Given {
    bool area = false, length = false, cg = false, mach = false;
    bool mass = false, inertia = false, mission = false;  ///< [vehicle] or [entry] mass_kg; Iy_kg_m2; [mission]
  } given;
  std::vector<Eigen::Vector3d> cgs_m;      ///< every CG the file gives, body axes, m
  std::vector<double> mach;                ///< as given: a database's list, or the what-if's one Mach
  std::vector<double> alpha_deg, beta_deg; ///< a database's angles as given (degrees)
  std::optional<std::string> cp_max_text;  ///< the Cp_max law as given
  std::string shadow_text = "centroid", leeward_text = "zero";
  aero::ShadowOptions shadow;
  Afterbody afterbody;
  Vehicle vehicle;                         ///< [vehicle] (a what-if's [entry] mass_kg too)
  Mission mission;                         ///< [mission] (a what-if's [deorbit] orbit too)
  std::optional<bool> damping;             ///< [laws] damping or [damping] enabled
  DatabaseOutputs outputs;                 ///< a database's [outputs]

  // The what-if's own sections, as studies::run_whatif and run_deorbit_study take them.
  WhatIfCase whatif;                       ///< [trim], [damping], [curves], [entry], [sweep]
  std::optional<DeorbitStudy> deorbit;     ///< [deorbit]: the mission's orbit and burns
  std::vector<std::string> phi_text;       ///< [deorbit] phi_deg as given ("optimal" or the number)
  std::optional<std::size_t> chunk_points; ///< [sweep] chunk_points: what-if points per chunk (whatif_job.hpp)
};

/// Reads `file`; a relative mesh path is taken relative to `folder`. Throws capsule::InputError
/// naming the file, line and key for a syntax error, an unknown key, a value of the wrong type
/// or out of range, and the job's missing requirements.
Case read_case(const std::filesystem::path& file, const std::filesystem::path& folder, CaseJob job);
/// Reads a case from its TOML text, as read_case reads a file: `name` stands for the file in the
/// messages ("NAME:LINE: key: ...") and in Case::file; a relative mesh path is taken relative to
/// `folder`. The same reader and checks as read_case (the Python module's dicts and texts).
Case read_case_text(std::string_view text, const std::string& name, const std::filesystem::path& folder, CaseJob job);

/// One value a --config file gives (`capsule --config FILE COMMAND ...`): the case-layer field it
/// sets, as text for the program to hand to the field's flag (field_as_flag) or positional
/// argument of that name. Flags given on the command line override it.
struct ConfigSetting {
  std::vector<std::string> command;  ///< the command section it came from ({"aero"}, {"mesh", "generate"}); empty for the shared sections
  std::string key;                   ///< the file's key ("flow.mach", "aero.alpha-deg")
  std::string field;                 ///< the case-layer field ("mach", "alpha_deg", "nose_radius")
  std::vector<std::string> values;   ///< one text per value (an array's elements); a flag's is "true" or "false"
  std::string where;                 ///< "FILE:LINE", for messages
};

/// A --config file as read: the shared sections as typed, validated values, and every value
/// as a setting, in the file's order.
struct CommandConfig {
  Case shared;
  std::vector<ConfigSetting> settings;
};

/// Reads a --config file. It holds the shared sections of the case dialect (case, [body],
/// [reference] with one CG, [flow] with one Mach, [laws], [damping] afterbody), read and
/// checked as read_case does, and a section per command, named as the command is ([aero],
/// [mesh.generate]), whose keys are the command's flags without their dashes (alpha-deg or
/// alpha_deg). `commands` lists every command's path; any other top-level key is an error, and
/// so is a value of a type no flag takes. A relative body.mesh is taken relative to the file's
/// folder. Whether the command has the flag is the program's check.
CommandConfig read_command_config(const std::filesystem::path& file, const std::vector<std::vector<std::string>>& commands);

/// The key of the case file a library field was read from ("mach" -> "flow.mach"); the field
/// itself when the file has no such key.
std::string case_key(std::string_view field);

/// The what-if's spelling of a field of studies::WhatIfCase or DeorbitStudy: "sweep.cg_z_m" ->
/// "[sweep] cg_z_m", "body.parameters.nose_radius_m" -> "[body.parameters] nose_radius_m",
/// "flow" -> "[flow]".
std::string whatif_key(std::string_view field);
/// A what-if library error as the case file's words: "[section] key: message" for a field's
/// error, what() otherwise.
std::string whatif_message(const InputError& e);

/// Parses "X,Y,Z" (three finite numbers); InputError whose message begins with `what` (a flag
/// or key) otherwise.
Eigen::Vector3d parse_vector3(std::string_view text, std::string_view what);
/// Parses an angle list in degrees (parse_number_list), returned in radians; InputError whose
/// message begins with `what` for a bad list or |angle| > `limit_deg`.
std::vector<double> parse_angle_list_deg(std::string_view text, std::string_view what, double limit_deg = 180.0);

/// Parses a list of numbers: comma-separated items, each a number or a range "start:stop:step"
/// (inclusive of stop when it falls on the grid). InputError about `field` (its message with
/// `unit` in the hint) for NaN, an empty list or item, a zero or wrong-signed step, or more than
/// a million values.
std::vector<double> parse_number_list(std::string_view text, std::string_view field, const std::string& unit);

}  // namespace capsule::studies
