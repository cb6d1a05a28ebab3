#include "capsule/aero/cases.hpp"

#include "capsule/common/error.hpp"

namespace capsule::aero {

std::vector<std::string> case_names() { return {"gemini"}; }

AeroCase case_preset(std::string_view name) {
  if (name == "gemini") {
    AeroCase c;
    c.flow.mach = 20.0;
    c.flow.gamma = 1.4;
    c.flow.cp_max_law = CpMaxLaw::modified;
    c.ref.area_m2 = 4.1043;
    c.ref.length_m = 1.143;
    c.ref.point_B = Eigen::Vector3d(-1.145, 0.0, 0.038);
    return c;
  }
  std::string known;
  for (const auto& n : case_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("case", "unknown case '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace capsule::aero
