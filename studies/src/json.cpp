#include "capsule/studies/json.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "capsule/common/angles.hpp"
#include "capsule/common/units.hpp"

namespace capsule::studies {

nlohmann::json vector_json(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json parts_json(const geometry::Mesh& mesh) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [part, n] : mesh.part_counts()) j[std::string(geometry::to_string(part))] = n;
  return j;
}

nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

nlohmann::json coefficients_json(const aero::Coefficients& c) {
  return {{"CA", c.CA}, {"CY", c.CY}, {"CN", c.CN}, {"Cl", c.Cl}, {"Cm", c.Cm}, {"Cn", c.Cn},
          {"CL", c.CL}, {"CD", c.CD}, {"CC", c.CC}, {"L_over_D", number_or_null(c.L_over_D)},
          {"x_cp_m", number_or_null(c.x_cp_m)}, {"delta_cp_deg", c.delta_cp_rad / kDeg}};
}

nlohmann::json result_json(const aero::AeroResult& r) {
  nlohmann::json j = coefficients_json(r.total);
  j["mach"] = number_or_null(r.mach);  // null with mach_infinite for M -> infinity
  j["mach_infinite"] = std::isinf(r.mach);
  j["alpha_deg"] = degrees_as_given(r.attitude.alpha_rad);  // as the user wrote it
  j["beta_deg"] = degrees_as_given(r.attitude.beta_rad);
  j["cp_max"] = r.cp_max;
  j["wetted_fraction"] = r.wetted_fraction;
  nlohmann::json parts = nlohmann::json::object();
  for (std::size_t k = 0; k < aero::kNumParts; ++k)
    if (r.parts[k]) parts[std::string(geometry::to_string(geometry::kAllParts[k]))] = coefficients_json(*r.parts[k]);
  j["parts"] = parts;
  return j;
}

nlohmann::json trim_json(const aero::TrimPoint& p) {
  nlohmann::json j = result_json(p.result);
  j["stable"] = p.stable;
  j["Cm_alpha_per_rad"] = p.derivatives.Cm_alpha;
  j["CL_alpha_per_rad"] = p.derivatives.CL_alpha;
  j["CN_alpha_per_rad"] = p.derivatives.CN_alpha;
  j["CA_alpha_per_rad"] = p.derivatives.CA_alpha;
  j["Cm_alpha_error_per_rad"] = p.derivatives.Cm_alpha_error;
  j["derivative_step_deg"] = p.derivatives.step_rad / kDeg;
  j["x_cp_minus_cg_m"] = number_or_null(p.x_cp_minus_ref_m);
  return j;
}

nlohmann::json mesh_check_json(const geometry::MeshCheck& c) {
  return {{"triangles", c.triangles},
          {"vertices", c.vertices},
          {"closed", c.closed()},
          {"manifold", c.manifold()},
          {"consistently_oriented", c.consistently_oriented()},
          {"outward_oriented", c.outward_oriented()},
          {"self_intersections", c.self_intersections},
          {"degenerate_faces", c.degenerate_faces},
          {"duplicate_faces", c.duplicate_faces},
          {"boundary_edges", c.boundary_edges},
          {"non_manifold_edges", c.non_manifold_edges},
          {"non_manifold_vertices", c.non_manifold_vertices},
          {"inconsistent_edges", c.inconsistent_edges},
          {"connected_components", c.connected_components},
          {"valid_solid", c.valid_solid()}};
}

std::string aero_results_csv(const std::vector<aero::AeroResult>& results) {
  {
    std::ostringstream out;
    out.precision(10);
    out << "mach,alpha_deg,beta_deg,part,CA,CY,CN,Cl,Cm,Cn,CL,CD,CC,L_over_D,x_cp_m,wetted_fraction\n";
    auto row = [&](const aero::AeroResult& r, const std::string& part, const aero::Coefficients& c) {
      out << aero::mach_text(r.mach) << "," << degrees_as_given(r.attitude.alpha_rad) << ","
          << degrees_as_given(r.attitude.beta_rad) << "," << part
          << "," << c.CA << "," << c.CY << "," << c.CN << "," << c.Cl << "," << c.Cm << "," << c.Cn << "," << c.CL << ","
          << c.CD << "," << c.CC << "," << c.L_over_D << "," << c.x_cp_m << "," << r.wetted_fraction << "\n";
    };
    for (const auto& r : results) {
      row(r, "total", r.total);
      for (std::size_t k = 0; k < aero::kNumParts; ++k)
        if (r.parts[k]) row(r, std::string(geometry::to_string(geometry::kAllParts[k])), *r.parts[k]);
    }
    return out.str();
  }
}

}  // namespace capsule::studies
