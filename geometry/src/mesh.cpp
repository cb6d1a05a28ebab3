#include "capsule/geometry/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "capsule/common/error.hpp"

namespace capsule::geometry {

std::string_view to_string(Part part) {
  switch (part) {
    case Part::heat_shield: return "heat_shield";
    case Part::shoulder: return "shoulder";
    case Part::afterbody: return "afterbody";
    case Part::base: return "base";
    case Part::other: return "other";
  }
  return "other";
}

std::optional<Part> part_from_string(std::string_view name) {
  for (Part p : kAllParts)
    if (to_string(p) == name) return p;
  return std::nullopt;
}

Eigen::Vector3d Mesh::doubled_area_normal(std::size_t f) const {
  const Eigen::Vector3d& a = corner(f, 0);
  return (corner(f, 1) - a).cross(corner(f, 2) - a);
}

std::map<Part, std::size_t> Mesh::part_counts() const {
  std::map<Part, std::size_t> counts;
  for (Part p : parts) ++counts[p];
  return counts;
}

Bounds bounds(const Mesh& mesh) {
  if (mesh.vertices_B.empty()) throw InputError("mesh has no vertices: its bounds are undefined");
  Bounds b{mesh.vertices_B.front(), mesh.vertices_B.front()};
  for (const auto& v : mesh.vertices_B) {
    b.min_B = b.min_B.cwiseMin(v);
    b.max_B = b.max_B.cwiseMax(v);
  }
  return b;
}

Bounds finite_bounds(const Mesh& mesh, const std::string& what) {
  for (std::size_t i = 0; i < mesh.vertices_B.size(); ++i)
    if (!mesh.vertices_B[i].allFinite())
      throw InputError(what + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
  return bounds(mesh);
}

double max_diameter_normal_to_x_m(const Mesh& mesh) {
  if (mesh.vertices_B.empty()) throw InputError("mesh has no vertices: its diameter is undefined");
  double r2 = 0.0;
  for (const auto& v : mesh.vertices_B) r2 = std::max(r2, v.y() * v.y() + v.z() * v.z());
  return 2.0 * std::sqrt(r2);
}

double max_edge_length(const Mesh& mesh) {
  double longest = 0.0;
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f)
    for (int k = 0; k < 3; ++k)
      longest = std::max(longest, (mesh.corner(f, k) - mesh.corner(f, (k + 1) % 3)).norm());
  return longest;
}

std::string validate_arrays(const Mesh& mesh) {
  std::ostringstream why;
  if (mesh.parts.size() != mesh.triangles.size()) {
    why << "part tags (" << mesh.parts.size() << ") do not match triangles (" << mesh.triangles.size() << ")";
    return why.str();
  }
  for (std::size_t i = 0; i < mesh.vertices_B.size(); ++i) {
    if (!mesh.vertices_B[i].allFinite()) {
      why << "vertex " << i << " has a non-finite coordinate";
      return why.str();
    }
  }
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (auto idx : mesh.triangles[f]) {
      if (idx >= mesh.vertices_B.size()) {
        why << "triangle " << f << " refers to vertex " << idx << " of " << mesh.vertices_B.size();
        return why.str();
      }
    }
  }
  return {};
}

void append(Mesh& mesh, const Mesh& other) {
  const auto offset = static_cast<std::uint32_t>(mesh.vertices_B.size());
  mesh.vertices_B.insert(mesh.vertices_B.end(), other.vertices_B.begin(), other.vertices_B.end());
  for (const Triangle& t : other.triangles) mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  mesh.parts.insert(mesh.parts.end(), other.parts.begin(), other.parts.end());
}

std::ostream& operator<<(std::ostream& os, const Mesh& mesh) {
  os << "Mesh{" << mesh.num_vertices() << " vertices, " << mesh.num_triangles() << " triangles";
  for (const auto& [part, n] : mesh.part_counts()) os << ", " << to_string(part) << ": " << n;
  return os << "}";
}

}  // namespace capsule::geometry
