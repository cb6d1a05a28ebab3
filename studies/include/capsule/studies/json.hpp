#pragma once
// Small JSON forms the studies' outputs (and the program's) share.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "capsule/geometry/mesh.hpp"

namespace capsule::studies {

/// [x, y, z].
nlohmann::json vector_json(const Eigen::Vector3d& v);
/// Part name -> triangle count.
nlohmann::json parts_json(const geometry::Mesh& mesh);

}  // namespace capsule::studies
