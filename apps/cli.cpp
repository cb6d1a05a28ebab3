#include "cli.hpp"

#include <iostream>

namespace capsule::cli {

void ShapeOptions::add_to(CLI::App& cmd) {
  for (const auto& name : geometry::all_shape_parameter_names()) {
    std::string unit = name.size() > 4 && name.ends_with("-deg") ? "deg" : "m";
    cmd.add_option("--" + name, values[name], "shape parameter (" + unit + "); see 'capsule mesh shapes'")
        ->group("Shape parameters");
  }
  auto* seg = cmd.add_option("--segments", segments, "azimuthal segments (default 180)")
                  ->check(CLI::Range(3, 1'000'000))
                  ->group("Resolution");
  auto* edge = cmd.add_option("--max-edge", max_edge_m, "bound on every triangle edge, m")->group("Resolution");
  seg->excludes(edge);
}

geometry::ShapeValues ShapeOptions::overrides_for(const std::string& preset) const {
  const geometry::ShapePreset& p = geometry::shape_preset(preset);
  geometry::ShapeValues out;
  for (const auto& [name, value] : values) {
    if (!value) continue;
    bool known = false;
    for (const auto& param : p.parameters) known = known || param.name == name;
    if (!known) {
      std::string list;
      for (const auto& param : p.parameters) list += (list.empty() ? "--" : ", --") + param.name;
      throw UsageError("--" + name + " does not apply to shape '" + preset + "' (its parameters: " + list + ")");
    }
    out[name] = *value;
  }
  return out;
}

geometry::Resolution ShapeOptions::resolution() const {
  geometry::Resolution r;
  if (segments) r.azimuthal_segments = *segments;
  if (max_edge_m) r.max_edge_m = *max_edge_m;
  return r;
}

nlohmann::json parts_json(const geometry::Mesh& mesh) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [part, n] : mesh.part_counts()) j[std::string(geometry::to_string(part))] = n;
  return j;
}

nlohmann::json vector_json(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json matrix_json(const Eigen::Matrix3d& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) j.push_back(nlohmann::json::array({m(i, 0), m(i, 1), m(i, 2)}));
  return j;
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

}  // namespace capsule::cli
