#include "capsule/aero/panels.hpp"

#include "capsule/geometry/error.hpp"

namespace capsule::aero {

Panels make_panels(const geometry::Mesh& mesh) {
  if (mesh.empty()) throw InputError("the mesh has no triangles: nothing to integrate");
  const std::string why = geometry::validate_arrays(mesh);
  if (!why.empty()) throw InputError("invalid mesh: " + why);

  // Order: grouped by part, stable within a part.
  std::vector<std::uint32_t> order;
  order.reserve(mesh.num_triangles());
  Panels p;
  for (std::size_t k = 0; k < geometry::kAllParts.size(); ++k) {
    p.part_begin[k] = static_cast<std::uint32_t>(order.size());
    for (std::uint32_t f = 0; f < mesh.num_triangles(); ++f)
      if (mesh.parts[f] == geometry::kAllParts[k]) order.push_back(f);
  }
  p.part_begin.back() = static_cast<std::uint32_t>(order.size());

  const std::size_t n = order.size();
  p.centroid_B.resize(n);
  p.normal_B.resize(n);
  p.area_m2.resize(n);
  p.part.resize(n);
  p.triangle = order;
  p.corners_B.resize(n);
  for (auto* v : {&p.nx, &p.ny, &p.nz, &p.area, &p.rxn_x, &p.rxn_y, &p.rxn_z}) v->resize(n);
  for (auto& v : p.total_area_vector_B) v.setZero();
  for (auto& v : p.total_area_moment_B) v.setZero();

  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t f = order[i];
    const Eigen::Vector3d &a = mesh.corner(f, 0), &b = mesh.corner(f, 1), &c = mesh.corner(f, 2);
    const Eigen::Vector3d doubled = (b - a).cross(c - a);
    const double len = doubled.norm();
    const Eigen::Vector3d normal = len > 0.0 ? Eigen::Vector3d(doubled / len) : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d centroid = (a + b + c) / 3.0;
    const Eigen::Vector3d rxn = centroid.cross(normal);
    p.centroid_B[i] = centroid;
    p.normal_B[i] = normal;
    p.area_m2[i] = 0.5 * len;
    p.part[i] = mesh.parts[f];
    p.corners_B[i] = {a, b, c};
    p.nx[i] = float(normal.x());
    p.ny[i] = float(normal.y());
    p.nz[i] = float(normal.z());
    p.area[i] = float(0.5 * len);
    p.rxn_x[i] = float(rxn.x());
    p.rxn_y[i] = float(rxn.y());
    p.rxn_z[i] = float(rxn.z());
    const std::size_t k = part_index(mesh.parts[f]);
    p.total_area_vector_B[k] += 0.5 * len * normal;
    p.total_area_moment_B[k] += 0.5 * len * rxn;
    p.total_area_m2 += 0.5 * len;
  }
  return p;
}

}  // namespace capsule::aero
