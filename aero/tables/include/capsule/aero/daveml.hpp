#pragma once
// Aerodynamic tables for other flight-dynamics tools: DAVE-ML 2.0 (AIAA S-119-2011) gridded
// tables with checkData, a reader for them (the flight and tunnel modules read DAVE-ML through
// AeroTable::read), and JSBSim <aerodynamics> function tables.
//
// The DAVE-ML document the writer produces (root <DAVEfunc xmlns="http://daveml.org/2010/DAVEML">):
//   fileHeader       name, author (creator, organisation), creationDate, fileVersion, description, a
//                    reference to NAL TR-651 (H. Mori, 1981);
//   variableDef      constants REF_AREA (m2), REF_LENGTH (m), MRC_X, MRC_Y, MRC_Z (m; the moment
//                    reference point in body axes B, from the heat-shield apex), each with its
//                    initialValue; inputs MACH (nd), ALPHA (deg), BETA (deg); outputs, units "nd":
//                    the totals CA CY CN Cl Cm Cn CL CD CC (the varIDs are the names of
//                    kCoefNames and are case-sensitive: CN is the normal force, Cn the yawing
//                    moment, CL the lift, Cl the rolling moment) and, per part present, the same
//                    with "_<part>" appended (CA_heat_shield, Cm_afterbody, ...). Each output's
//                    <description> states its sign convention (docs/notation.md);
//   breakpointDef    MACH_PTS, ALPHA_PTS (deg), BETA_PTS (deg): the table's axes, always all three
//                    (an axis of one point is a breakpoint set of one value);
//   griddedTableDef  <varID>_table per output on (MACH_PTS, ALPHA_PTS, BETA_PTS), the dataTable
//                    with the last breakpoint (beta) varying fastest, then alpha, then Mach;
//   function         <varID>_fn per output: independentVarRefs MACH, ALPHA, BETA (the
//                    breakpoint order; linear, extrapolate="neither", i.e. clamped at the ends),
//                    the dependentVarRef and a griddedTableRef;
//   checkData        one staticShot per check point: inputs by signalName (mach, angleOfAttack,
//                    angleOfSideslip) with their units, every output with the table's own
//                    multilinear interpolation (AeroTable::lookup) at that point and its tol.
// Numbers carry 17 significant digits, so every double survives the round trip exactly.
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "capsule/aero/table.hpp"

namespace capsule::aero {

struct DaveMLOptions {
  std::string name;         ///< fileHeader name; empty = "capsule aerodynamic table"
  std::string description;  ///< fileHeader description; empty = the table's description
  std::string creator = "capsule";       ///< the fileHeader's author (name)
  std::string organisation = "capsule";  ///< the author's org (required by the DTD)
  /// staticShot points (Mach, alpha rad, beta rad); points outside the table are allowed and
  /// checked clamped. Empty = three shots: the first node, the centre of the middle cell and
  /// the last node.
  std::vector<std::array<double, 3>> check_points_mach_alpha_rad_beta_rad;
  /// The tol of every check output (absolute). 17-digit numbers round-trip exactly, so a
  /// double-precision multilinear reader differs from AeroTable::lookup only by rounding in
  /// the degree-radian conversion and the summation order, a few ulps (~1e-15 for |C| < 10);
  /// 1e-12 leaves three decades for that and still fails a wrong index order or interpolation,
  /// whose errors are of the size of the table's cell-to-cell differences.
  double check_tolerance = 1e-12;
  /// creationDate as YYYY-MM-DD; empty = today (UTC). Set it for byte-identical reruns.
  std::string creation_date;
};

/// Writes `t` as DAVE-ML 2.0 (see the top of this file) through a temporary file beside
/// `path` and a rename. Throws capsule::InputError naming the file for an empty table, a
/// non-positive reference area or length, a non-finite value or check point, or a write error.
void write_daveml(const AeroTable& t, const std::filesystem::path& path, const DaveMLOptions& o = {});

/// A DAVE-ML model of gridded functions of one to three of the inputs Mach, alpha and beta.
/// Read: DAVE-ML 2.0 (and 1.x files of the same form) with
///  - inputs recognised by varID MACH / ALPHA / BETA or by the AIAA names mach /
///    angleOfAttack / angleOfSideslip; Mach units "nd" (or none), angles "deg" or "rad";
///    breakpointDef units (if given) may differ from the variable's and are converted;
///  - functions as independentVarRef + dependentVarRef + functionDefn with a griddedTableRef
///    or an inline griddedTableDef, or the simple form independentVarPts + dependentVarPts;
///    interpolate "linear" (the default), "discrete" (nearest; a midpoint rounds up), "floor"
///    or "ceiling"; extrapolate "neither" (the default: clamped at the table's ends), "min",
///    "max" or "both" (linear extrapolation on that side, linear interpolation only); the
///    independentVarRef's min/max and the variableDef's minValue/maxValue limit the input;
///  - constants: variableDefs with an initialValue and no function (REF_AREA, ...);
///  - checkData staticShots with signals named by <signalName> (the variableDef's name, or
///    failing that its varID) or by <varID>.
/// Not read (each an InputError naming the file and the element): MathML calculations of an
/// input, ungridded tables, spline interpolations, inputs other than Mach, alpha and beta.
class DaveMLModel {
 public:
  /// Throws capsule::InputError naming the file for: a missing or unreadable file, text that
  /// is not XML (pugixml's message, byte offset and line), a root other than DAVEfunc, a
  /// reference to an undefined varID / bpID / gtID, a table whose size does not match the
  /// product of its breakpoint counts, breakpoints not strictly ascending, a number that does
  /// not parse, an output defined by two functions, and the unsupported forms above.
  static DaveMLModel read(const std::filesystem::path& path);

  const std::filesystem::path& path() const { return path_; }
  const std::string& description() const { return description_; }  ///< fileHeader description
  /// The functions' dependent varIDs, in the order of the file.
  std::vector<std::string> outputs() const;
  /// The output (or constant variableDef) `varID` at (Mach, alpha, beta); inputs a function does
  /// not depend on are ignored. Multilinear on the gridded table, clamped at the ends (unless
  /// the file asks to extrapolate). Throws capsule::InputError naming the file for an unknown
  /// varID or a non-finite input.
  double evaluate(const std::string& varID, double mach, double alpha_deg, double beta_deg) const;

  struct CheckShot {
    std::string name;
    std::map<std::string, double> inputs;      ///< by varID; Mach nd, angles in degrees
    std::map<std::string, double> outputs;     ///< expected values by varID
    std::map<std::string, double> tolerances;  ///< by varID, where the file gives a tol
  };
  const std::vector<CheckShot>& check_shots() const { return shots_; }
  /// max over shots and their outputs of |evaluate - expected|; 0 if there are no shots.
  double max_check_error() const;

  /// The gridded data back as an AeroTable: the nine total coefficients (varIDs kCoefNames)
  /// are required, a part's nine ("<coef>_<part>") all or none; the reference quantities from
  /// the constants REF_AREA (m2 or f2), REF_LENGTH and MRC_X/Y/Z (m or f). Each axis is the
  /// union of the breakpoints of those functions (radians for the angles); an input none of
  /// them depends on becomes an axis of the single value 0. Values at the file's own
  /// breakpoints are copied exactly. Throws capsule::InputError naming the file and what is
  /// missing.
  AeroTable to_aero_table() const;

 private:
  DaveMLModel() = default;
  enum class Interpolation { linear, discrete, floor, ceiling };
  struct Dim {
    int input = 0;              // 0 Mach, 1 alpha, 2 beta
    std::vector<double> bp;     // Mach nd, angles rad
    double lo = 0.0, hi = 0.0;  // input limits (same units); +-inf when none
    bool extrapolate_below = false, extrapolate_above = false;
    Interpolation interpolation = Interpolation::linear;
  };
  struct Function {
    std::string name, output;
    std::vector<Dim> dims;      // table order: the last varies fastest in `data`
    std::vector<double> data;
  };
  const Function* find(const std::string& varID) const;
  static double eval(const Function& f, const std::array<double, 3>& x_mach_rad_rad);

  std::filesystem::path path_;
  std::string description_;
  std::vector<Function> functions_;
  std::map<std::string, double> constants_;              // varID -> initialValue, file units
  std::map<std::string, std::string> constant_units_;    // varID -> units
  std::vector<CheckShot> shots_;
  std::vector<std::array<double, 3>> shot_inputs_;       // per shot: Mach, alpha rad, beta rad
};

/// True if `path` ends in ".dml" (any case) or its text begins (after a byte-order mark and
/// white space) with "<?xml", "<!DOCTYPE DAVEfunc" or "<DAVEfunc". False for a file that
/// cannot be opened (the caller's reader reports that).
bool is_daveml_file(const std::filesystem::path& path);

struct JSBSimOptions {
  std::string name;         ///< shown in the header comment; empty = "capsule aerodynamic table"
  std::string description;  ///< ditto; empty = the table's description
};

/// Writes `t`'s total coefficients as a JSBSim <aerodynamics> element (the root of the file;
/// include it from an aircraft config with <aerodynamics file="..."/> or paste it), through a
/// temporary file and a rename. Six axes, each one function qbar S C (forces) or qbar S ref C
/// (moments), the coefficient a <table> over velocities/mach (row), aero/alpha-deg (column)
/// and aero/beta-deg (table, if beta has more than one value); an axis of a single value is
/// left out of the table (the coefficient does not vary along it), and a table of one point is
/// a <value>.
///
/// Sign mapping (no sign changes): JSBSim's body axes are X forward, Y right, Z down, its
/// alpha = atan2(w, u) and beta = asin(v / V), and its wind axes (FGAuxiliary Tb2w) equal
/// capsule's W, so capsule's body axes B are taken as JSBSim's (x_B = X, y_B = Y, z_B = Z),
/// and JSBSim's wind-axis forces F_W = (-DRAG, SIDE, -LIFT) give
///   DRAG = qbar S C_D,  SIDE = qbar S C_C,  LIFT = qbar S C_L,
///   ROLL = qbar S b C_l,  PITCH = qbar S cbar C_m,  YAW = qbar S b C_n  (body axes, about AERORP).
/// A Gemini-type capsule trimmed at alpha > 0 has C_L < 0: its LIFT is negative, toward +Z of
/// the vehicle ("down" in an aircraft's sense), and lift-up flight (capsule's bank sigma = 0,
/// +z_B away from the Earth) is JSBSim roll phi = 180 deg. Flipping LIFT's sign instead would
/// break the consistency with the moments and with alpha. The file's comments say how to set
/// <metrics>: wingarea = S, chord = wingspan = c (capsule uses one reference length for all
/// three moments) and AERORP at the moment reference point, in JSBSim's structural frame
/// (X aft, Y right, Z up) (-x_B, y_B, -z_B) from the nose. Units: the coefficients are
/// non-dimensional, so qbar-psf x Sw-sqft (x ft) gives lbf (lbf ft) as JSBSim expects.
/// Throws capsule::InputError naming the file for an empty table, a non-finite value or a
/// write error.
void write_jsbsim_aerodynamics(const AeroTable& t, const std::filesystem::path& path, const JSBSimOptions& o = {});

}  // namespace capsule::aero
