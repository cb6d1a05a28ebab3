#pragma once
// Pressure laws, force and moment integration, and the coefficients of DESIGN.md.
//
// Body axes B; forces in N/q (m^2) before normalisation; C_A = -F_x/(qS), C_Y = F_y/(qS),
// C_N = -F_z/(qS); C_l, C_m, C_n = M_ref/(qSc), C_m positive nose-up; wind axes
// x_W = v/|v|, y_W = (-cos a sin b, cos b, -sin a sin b), z_W = (-sin a, 0, cos a);
// C_D = -F.x_W/(qS), C_C = F.y_W/(qS), C_L = -F.z_W/(qS).
#include <array>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "capsule/aero/flow.hpp"
#include "capsule/aero/solver.hpp"

namespace capsule::aero {

/// Cp on leeward (back-facing) and shadowed surface.
struct LeewardLaw {
  enum class Kind { zero, vacuum, base } kind = Kind::zero;
  double cp_base = 0.0;  ///< for Kind::base
  /// 0; vacuum -2/(gamma M^2) (0 as M -> inf); or the given base-pressure coefficient.
  double cp(const FlowCondition& flow) const;
};
/// "zero", "vacuum" or "base:CP". Throws capsule::InputError naming --leeward.
LeewardLaw parse_leeward_law(std::string_view text);
std::string to_string(const LeewardLaw& law);

/// Pressure laws per part. Windward: Cp = Cp_max sin^2(theta) (Newtonian / modified
/// Newtonian). Leeward and shadowed: one LeewardLaw per part. Later laws (tangent cone,
/// Prandtl-Meyer, separated-flow afterbody) are added here per part.
struct PressureModel {
  std::array<LeewardLaw, kNumParts> leeward{};
  static PressureModel uniform(const LeewardLaw& law);
};

/// Reference quantities: always explicit.
struct Reference {
  double area_m2 = 0.0;
  double length_m = 0.0;
  Eigen::Vector3d point_B = Eigen::Vector3d::Zero();  ///< moment reference (usually the CG), m
  /// Throws capsule::InputError naming --ref-area / --ref-length / --cg.
  void validate() const;
};

/// The reference line of the project's table files (aero and damping tables), "# ref_area_m2 = S,
/// ref_length_m = c, moment_ref_m = x y z": S, c and the CG. Throws capsule::InputError
/// "<at_line>: malformed reference line" when it does not read so (keys included). Values are
/// not checked here (Reference::validate).
Reference parse_reference_line(const std::string& line, const std::string& at_line);

/// The comment lines ('#') both table files (aero and damping tables) have: the magic line that
/// names the kind of table, the reference line and "# description = ...". The other comment lines
/// are each table's own.
struct TableComments {
  bool magic = false;     ///< the magic line was read
  bool have_ref = false;  ///< the reference line was read, into `ref`
  Reference ref;
  std::string description;

  /// Takes in the comment line `line` (at `at_line`, for the errors) when it is one of these.
  void read(const std::string& line, std::string_view magic_line, const std::string& at_line);
  /// Throws capsule::InputError "<where>: the reference area and length must be positive and the
  /// moment reference finite" unless they are.
  void check_reference(const std::string& where) const;
};

struct Coefficients {
  Eigen::Vector3d CF_B = Eigen::Vector3d::Zero();  ///< F/(qS), body axes
  Eigen::Vector3d CM_B = Eigen::Vector3d::Zero();  ///< M_ref/(qSc), body axes
  double CA = 0, CY = 0, CN = 0, Cl = 0, Cm = 0, Cn = 0;
  double CL = 0, CD = 0, CC = 0;
  double L_over_D = 0;  ///< C_L / C_D with its sign (NaN if C_D = 0)
  /// Where the line of action of the resultant crosses the body axis, x_B (m; negative aft
  /// of the nose); NaN when the force has no component normal to the axis.
  double x_cp_m = 0;
  /// Angle between that line of action and the axis, rad.
  double delta_cp_rad = 0;
};
std::ostream& operator<<(std::ostream& os, const Coefficients& c);

/// Coefficients from a force F/q (m^2) and a moment about the nose M_0/q (m^3), body axes.
Coefficients make_coefficients(const Eigen::Vector3d& F_over_q_B, const Eigen::Vector3d& M_nose_over_q_B,
                               const Attitude& attitude, const Reference& ref);

/// Moment about p from the moment about o: M_p = M_o + (o - p) x F.
Eigen::Vector3d transfer_moment(const Eigen::Vector3d& M_o, const Eigen::Vector3d& F, const Eigen::Vector3d& o,
                                const Eigen::Vector3d& p);

struct AeroResult {
  Attitude attitude;
  double mach = 0.0;
  double cp_max = 0.0;
  Coefficients total;
  std::array<std::optional<Coefficients>, kNumParts> parts;  ///< parts present in the mesh
  double wetted_fraction = 0.0;  ///< wetted area / total area
  Eigen::Vector3d F_over_q_B = Eigen::Vector3d::Zero();       ///< m^2
  Eigen::Vector3d M_nose_over_q_B = Eigen::Vector3d::Zero();  ///< m^3
};

/// Turns an attitude's geometry into coefficients: O(parts), no panel is touched.
AeroResult evaluate(const AttitudeGeometry& g, const FlowCondition& flow, const PressureModel& model,
                    const Reference& ref);

/// Second path, per panel (pictures, files, and a check of evaluate()): Cp of each panel,
/// area-weighted over its wetted and unwetted shares.
std::vector<double> panel_cp(const Panels& panels, const ShadowMask& mask, const FlowCondition& flow,
                             const PressureModel& model);
/// F/q and M_0/q from per-panel Cp (arms at the panel centroids): F = -sum Cp A n.
std::pair<Eigen::Vector3d, Eigen::Vector3d> integrate_panel_cp(const Panels& panels, const std::vector<double>& cp);

}  // namespace capsule::aero
