#include "capsule/aero/panels.hpp"

#include <array>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "capsule/common/error.hpp"

namespace capsule::aero {

Panels make_panels(const geometry::Mesh& mesh) {
  if (mesh.empty()) throw InputError("the mesh has no triangles: nothing to integrate");
  const std::string why = geometry::validate_arrays(mesh);
  if (!why.empty()) throw InputError("invalid mesh: " + why);

  // Order: grouped by part, stable within a part (a counting sort).
  Panels p;
  const std::size_t n = mesh.num_triangles();
  std::array<std::uint32_t, geometry::kAllParts.size() + 1> next{};
  for (std::uint32_t f = 0; f < n; ++f) ++next[part_index(mesh.parts[f]) + 1];
  for (std::size_t k = 0; k < geometry::kAllParts.size(); ++k) next[k + 1] += next[k];
  p.part_begin = next;
  std::vector<std::uint32_t> order(n);
  for (std::uint32_t f = 0; f < n; ++f) order[next[part_index(mesh.parts[f])]++] = f;

  p.centroid_B.resize(n);
  p.normal_B.resize(n);
  p.area_m2.resize(n);
  p.part.resize(n);
  p.vertices_B = mesh.vertices_B;
  p.corner_index.resize(n);
  for (auto* v : {&p.nx, &p.ny, &p.nz, &p.area, &p.rxn_x, &p.rxn_y, &p.rxn_z}) v->resize(n);
  for (auto& v : p.total_area_vector_B) v.setZero();
  for (auto& v : p.total_area_moment_B) v.setZero();

  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1 << 14), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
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
      p.corner_index[i] = mesh.triangles[f];
      p.nx[i] = float(normal.x());
      p.ny[i] = float(normal.y());
      p.nz[i] = float(normal.z());
      p.area[i] = float(0.5 * len);
      p.rxn_x[i] = float(rxn.x());
      p.rxn_y[i] = float(rxn.y());
      p.rxn_z[i] = float(rxn.z());
    }
  });
  // The totals in panel order, one thread: the same sums whatever the thread count.
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = part_index(p.part[i]);
    const Eigen::Vector3d rxn = p.centroid_B[i].cross(p.normal_B[i]);
    p.total_area_vector_B[k] += p.area_m2[i] * p.normal_B[i];
    p.total_area_moment_B[k] += p.area_m2[i] * rxn;
    p.total_area_m2 += p.area_m2[i];
  }
  if (!(p.total_area_m2 > 0.0))
    throw InputError("the mesh's " + std::to_string(n) + " triangles all have zero area (coincident or collinear corners): "
                     "nothing to integrate");
  p.triangle = std::move(order);
  return p;
}

}  // namespace capsule::aero
