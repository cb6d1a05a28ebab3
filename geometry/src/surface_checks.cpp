// The checks an aerodynamic command makes before it integrates (mesh_check.hpp): one pass, no CGAL.
#include <cmath>

#include <fmt/core.h>

#include "capsule/geometry/mesh_check.hpp"

namespace capsule::geometry {

std::vector<std::string> surface_warnings(const Mesh& mesh) {
  std::vector<std::string> out;
  Eigen::Vector3d area_vector = Eigen::Vector3d::Zero();
  double area = 0.0, volume = 0.0;
  std::size_t zero_area = 0;
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
    const Eigen::Vector3d doubled = mesh.doubled_area_normal(f);
    const double a = 0.5 * doubled.norm();
    if (a == 0.0) ++zero_area;
    area_vector += 0.5 * doubled;
    area += a;
    volume += mesh.corner(f, 0).dot(doubled) / 6.0;
  }
  if (zero_area > 0)
    out.push_back(fmt::format("{} of the {} triangles have zero area (coincident or collinear corners) and carry no load",
                              zero_area, mesh.num_triangles()));
  if (area > 0.0 && area_vector.norm() > 1e-9 * area)
    out.push_back(fmt::format("the surface is not closed: its area vectors sum to {:.3g} m^2 ({:.3g} of its area), where "
                              "a closed surface's sum to zero, so the loads are not a body's (see `capsule mesh check`)",
                              area_vector.norm(), area_vector.norm() / area));
  else if (volume < 0.0)
    out.push_back(fmt::format("the surface encloses a negative volume ({:.4g} m^3): it is inside out (its normals point "
                              "inward) and the pressures push outward (see `capsule mesh check`)", volume));
  return out;
}

std::optional<std::string> outside_body_warning(const Bounds& b, const Eigen::Vector3d& point_B, std::string_view what) {
  const double slack = 1e-9 * (b.max_B - b.min_B).norm();
  if (((point_B.array() >= b.min_B.array() - slack) && (point_B.array() <= b.max_B.array() + slack)).all()) return std::nullopt;
  return fmt::format("the {} ({:.6g}, {:.6g}, {:.6g}) m lies outside the body (its box: x {:.4g}..{:.4g}, y {:.4g}..{:.4g}, "
                     "z {:.4g}..{:.4g} m)", what, point_B.x(), point_B.y(), point_B.z(), b.min_B.x(), b.max_B.x(),
                     b.min_B.y(), b.max_B.y(), b.min_B.z(), b.max_B.z());
}

}  // namespace capsule::geometry
