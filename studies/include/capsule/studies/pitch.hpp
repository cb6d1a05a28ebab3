#pragma once
// The tables of `capsule pitch` and capsule.flight.pitch (TR-651 sec. 6.3) when the nonlinear
// model or the computed derivatives need them, and the D of NASA's rate convention the run uses.
// One loader for both callers; their messages name the fields below ("tables", "afterbody"),
// which the program's flags spell the same way (--tables, --afterbody).
#include <memory>
#include <optional>
#include <string>

#include "capsule/aero/table.hpp"
#include "capsule/dynamics/pitch.hpp"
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

}  // namespace capsule::studies
