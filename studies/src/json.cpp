#include "capsule/studies/json.hpp"

#include <string>

namespace capsule::studies {

nlohmann::json vector_json(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json parts_json(const geometry::Mesh& mesh) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [part, n] : mesh.part_counts()) j[std::string(geometry::to_string(part))] = n;
  return j;
}

}  // namespace capsule::studies
