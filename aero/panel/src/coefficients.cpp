#include "capsule/aero/coefficients.hpp"

#include <string>
#include <sstream>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include "capsule/common/error.hpp"
#include "capsule/geometry/transform.hpp"

namespace capsule::aero {

double LeewardLaw::cp(const FlowCondition& flow) const {
  switch (kind) {
    case Kind::zero: return 0.0;
    case Kind::vacuum: return std::isinf(flow.mach) ? 0.0 : -2.0 / (flow.gamma * flow.mach * flow.mach);
    case Kind::base: return cp_base;
  }
  return 0.0;
}

LeewardLaw parse_leeward_law(std::string_view text) {
  if (text == "zero") return {};
  if (text == "vacuum") return {LeewardLaw::Kind::vacuum, 0.0};
  constexpr std::string_view prefix = "base:";
  if (text.starts_with(prefix)) {
    const std::string_view v = text.substr(prefix.size());
    double cp = 0.0;
    const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), cp);
    if (ec == std::errc() && ptr == v.data() + v.size() && std::isfinite(cp)) return {LeewardLaw::Kind::base, cp};
  }
  throw InputError("leeward", "must be 'zero', 'vacuum' or 'base:CP' (got '" + std::string(text) + "')");
}

std::string to_string(const LeewardLaw& law) {
  switch (law.kind) {
    case LeewardLaw::Kind::zero: return "zero";
    case LeewardLaw::Kind::vacuum: return "vacuum";
    case LeewardLaw::Kind::base: return "base:" + std::to_string(law.cp_base);
  }
  return "zero";
}

PressureModel PressureModel::uniform(const LeewardLaw& law) {
  PressureModel m;
  m.leeward.fill(law);
  return m;
}

void Reference::validate() const {
  if (!std::isfinite(area_m2) || !(area_m2 > 0.0))
    throw InputError("ref_area", "must be a positive area in m^2 (got " + number_text(area_m2) + ")");
  if (!std::isfinite(length_m) || !(length_m > 0.0))
    throw InputError("ref_length", "must be a positive length in m (got " + number_text(length_m) + ")");
  if (!point_B.allFinite()) throw InputError("cg", "must be three finite numbers X,Y,Z in metres");
}

Reference parse_reference_line(const std::string& line, const std::string& at_line) {
  std::string s = line.rfind("# ", 0) == 0 ? line.substr(2) : line;
  std::replace(s.begin(), s.end(), ',', ' ');
  std::istringstream is(s);
  std::string k1, eq1, k2, eq2, k3, eq3;
  Reference ref;
  if (!(is >> k1 >> eq1 >> ref.area_m2 >> k2 >> eq2 >> ref.length_m >> k3 >> eq3 >> ref.point_B.x() >> ref.point_B.y() >>
        ref.point_B.z()) ||
      k1 != "ref_area_m2" || k2 != "ref_length_m" || k3 != "moment_ref_m")
    throw InputError(at_line + ": malformed reference line");
  return ref;
}

void TableComments::read(const std::string& line, std::string_view magic_line, const std::string& at_line) {
  if (line.rfind(magic_line, 0) == 0) magic = true;
  if (line.rfind("# ref_area_m2 = ", 0) == 0) {
    ref = parse_reference_line(line, at_line);
    have_ref = true;
  }
  if (line.rfind("# description = ", 0) == 0) description = line.substr(16);
}

void TableComments::check_reference(const std::string& where) const {
  if (!(ref.area_m2 > 0.0) || !(ref.length_m > 0.0) || !std::isfinite(ref.area_m2) || !std::isfinite(ref.length_m) ||
      !ref.point_B.allFinite())
    throw InputError(where + ": the reference area and length must be positive and the moment reference finite");
}

Eigen::Vector3d transfer_moment(const Eigen::Vector3d& M_o, const Eigen::Vector3d& F, const Eigen::Vector3d& o,
                                const Eigen::Vector3d& p) {
  return M_o + (o - p).cross(F);
}

Coefficients make_coefficients(const Eigen::Vector3d& F, const Eigen::Vector3d& M0, const Attitude& att,
                               const Reference& ref) {
  Coefficients c;
  const double S = ref.area_m2, L = ref.length_m;
  c.CF_B = F / S;
  c.CM_B = transfer_moment(M0, F, Eigen::Vector3d::Zero(), ref.point_B) / (S * L);
  c.CA = -c.CF_B.x();
  c.CY = c.CF_B.y();
  c.CN = -c.CF_B.z();
  c.Cl = c.CM_B.x();
  c.Cm = c.CM_B.y();
  c.Cn = c.CM_B.z();
  const Eigen::Matrix3d W = geometry::body_from_wind(att.alpha_rad, att.beta_rad);
  c.CD = -c.CF_B.dot(W.col(0));
  c.CC = c.CF_B.dot(W.col(1));
  c.CL = -c.CF_B.dot(W.col(2));
  c.L_over_D = c.CD != 0.0 ? c.CL / c.CD : std::numeric_limits<double>::quiet_NaN();
  // Line of action crossing the axis: the x minimising the normal moment about (x, 0, 0),
  // M_x(P) = M_0 + x (0, F_z, -F_y): x = -(M0_y F_z - M0_z F_y) / (F_y^2 + F_z^2).
  // Below 1e-6 of the resultant, the normal force is float-rounding noise of the
  // integration pass (an axisymmetric body at zero incidence) and x_cp is undefined.
  constexpr double kNormalForceFloor = 1e-6;
  const double Fn2 = F.y() * F.y() + F.z() * F.z();
  c.x_cp_m = Fn2 > kNormalForceFloor * kNormalForceFloor * F.squaredNorm() && Fn2 > 0.0
                 ? -(M0.y() * F.z() - M0.z() * F.y()) / Fn2
                 : std::numeric_limits<double>::quiet_NaN();
  c.delta_cp_rad = std::atan2(std::sqrt(Fn2), std::abs(F.x()));
  return c;
}

std::ostream& operator<<(std::ostream& os, const Coefficients& c) {
  return os << "Coefficients{CA " << c.CA << ", CY " << c.CY << ", CN " << c.CN << ", Cl " << c.Cl << ", Cm " << c.Cm
            << ", Cn " << c.Cn << ", CL " << c.CL << ", CD " << c.CD << ", CC " << c.CC << ", L/D " << c.L_over_D
            << ", x_cp " << c.x_cp_m << " m}";
}

AeroResult evaluate(const AttitudeGeometry& g, const FlowCondition& flow, const PressureModel& model,
                    const Reference& ref) {
  AeroResult r;
  r.attitude = g.attitude;
  r.mach = flow.mach;
  r.cp_max = cp_max(flow);
  double wetted = 0.0, area = 0.0;
  for (std::size_t k = 0; k < kNumParts; ++k) {
    const PartGeometry& p = g.parts[k];
    if (p.panels == 0) continue;
    const double cp_lee = model.leeward[k].cp(flow);
    const Eigen::Vector3d F = -(r.cp_max * p.pressure_vector + cp_lee * (p.total_vector - p.wetted_vector));
    const Eigen::Vector3d M = -(r.cp_max * p.pressure_moment + cp_lee * (p.total_moment - p.wetted_moment));
    r.parts[k] = make_coefficients(F, M, g.attitude, ref);
    r.F_over_q_B += F;
    r.M_nose_over_q_B += M;
    wetted += p.wetted_area_m2;
    area += p.area_m2;
  }
  r.total = make_coefficients(r.F_over_q_B, r.M_nose_over_q_B, g.attitude, ref);
  r.wetted_fraction = area > 0.0 ? wetted / area : 0.0;
  return r;
}

std::vector<double> panel_cp(const Panels& panels, const ShadowMask& mask, const FlowCondition& flow,
                             const PressureModel& model) {
  const Eigen::Vector3d v = geometry::velocity_direction_B(mask.attitude.alpha_rad, mask.attitude.beta_rad);
  const Eigen::Vector3f vf = v.cast<float>();
  const std::vector<float> w = mask.wetted_fraction(panels);
  const double cpm = cp_max(flow);
  std::vector<double> cp(panels.size());
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const double s = faces_flow(panels, i, vf) ? std::max(0.0, panels.normal_B[i].dot(v)) : 0.0;
    const double lee = model.leeward[part_index(panels.part[i])].cp(flow);
    cp[i] = w[i] * cpm * s * s + (1.0 - w[i]) * lee;
  }
  return cp;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> integrate_panel_cp(const Panels& panels, const std::vector<double>& cp) {
  Eigen::Vector3d F = Eigen::Vector3d::Zero(), M = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const Eigen::Vector3d f = -cp[i] * panels.area_m2[i] * panels.normal_B[i];
    F += f;
    M += panels.centroid_B[i].cross(f);
  }
  return {F, M};
}

}  // namespace capsule::aero
