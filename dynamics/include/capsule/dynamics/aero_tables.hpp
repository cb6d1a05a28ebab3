#pragma once
// The trimmed aerodynamics of a capsule from an aerodynamic table of `aero` (the contract
// between the modules, DESIGN.md): per Mach, the stable trim at zero sideslip and the drag
// and lift there, as the point-mass entry needs them.
#include <vector>

#include "capsule/aero/table.hpp"
#include "capsule/dynamics/point_mass.hpp"

namespace capsule::dynamics {

struct TrimmedRow {
  double mach = 0.0;
  double alpha_trim_rad = 0.0;
  double CD = 0.0, CL = 0.0;
  /// Lift away from the Earth over drag in lift-up flight: -C_L / C_D, because lift-up flight
  /// points +z_B away from the Earth and C_L < 0 is lift toward +z_B (docs/notation.md).
  double lift_to_drag = 0.0;
  double ballistic_coefficient_m2_kg = 0.0;  ///< C_D S / (2 m), S the table's reference area
};

/// For each Mach of the table: the trim C_m(alpha) = 0 at beta = 0 with C_m decreasing through
/// zero (statically stable), the one nearest alpha = 0, found as the root of the table's own
/// linear interpolant (aero::find_trims). Throws capsule::InputError of `field` (the table) when a Mach has no stable trim
/// in the table's alpha range, and of field "mass_kg" for a non-positive mass.
std::vector<TrimmedRow> trimmed_rows(const aero::AeroTable& table, double mass_kg, const std::string& field = "aero_table");

/// The rows as the point mass's Mach-dependent aerodynamics.
TabulatedAerodynamics trimmed_aerodynamics(const std::vector<TrimmedRow>& rows);

}  // namespace capsule::dynamics
