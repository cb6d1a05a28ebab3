#include "capsule/aero/cases.hpp"

#include "capsule/common/error.hpp"

namespace capsule::aero {

std::vector<std::string> case_names() { return {"gemini"}; }

AeroCase case_preset(std::string_view name) {
  if (name == "gemini") {
    AeroCase c;
    c.flow.mach = GeminiCase::mach;
    c.flow.gamma = 1.4;
    c.flow.cp_max_law = CpMaxLaw::modified;
    c.ref.area_m2 = GeminiCase::area_m2;
    c.ref.length_m = GeminiCase::length_m;
    c.ref.point_B = Eigen::Vector3d(GeminiCase::cg_x_m, 0.0, GeminiCase::cg_z_m);
    return c;
  }
  std::string known;
  for (const auto& n : case_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("case", "unknown case '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace capsule::aero
