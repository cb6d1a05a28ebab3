#pragma once
// Panels of a mesh for the panel method: per triangle centroid, unit outward normal, area
// and part, in body axes B (metres).
//
// Layout: panels are grouped by part (the permutation to the mesh's triangle order is
// kept), and the hot fields are stored as float structure-of-arrays so a pass over 1e6
// panels streams 28 bytes each.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "capsule/geometry/mesh.hpp"

namespace capsule::aero {

using geometry::Part;

struct Panels {
  // Double precision, by panel (in part-grouped order).
  std::vector<Eigen::Vector3d> centroid_B;  ///< m
  std::vector<Eigen::Vector3d> normal_B;    ///< unit, outward
  std::vector<double> area_m2;
  std::vector<Part> part;
  std::vector<std::uint32_t> triangle;       ///< index of the mesh triangle of each panel
  /// The corners of each panel, for sub-sampling: the mesh's vertices (m) and each panel's three
  /// indices into them (12 bytes a panel instead of three stored corners' 72).
  std::vector<Eigen::Vector3d> vertices_B;
  std::vector<std::array<std::uint32_t, 3>> corner_index;
  std::array<Eigen::Vector3d, 3> corners_B(std::size_t i) const {
    const auto& t = corner_index[i];
    return {vertices_B[t[0]], vertices_B[t[1]], vertices_B[t[2]]};
  }

  /// Panels [part_begin[p], part_begin[p+1]) belong to part p (index of geometry::kAllParts).
  std::array<std::uint32_t, geometry::kAllParts.size() + 1> part_begin{};

  // Float structure-of-arrays for the fast integration pass.
  std::vector<float> nx, ny, nz;        ///< unit normal
  std::vector<float> area;              ///< m^2
  std::vector<float> rxn_x, rxn_y, rxn_z;  ///< centroid x normal, m (moment arm about the nose)

  std::size_t size() const { return area_m2.size(); }
  /// Sum of A n over the panels of part p, and of A (c x n), about the nose (double).
  std::array<Eigen::Vector3d, geometry::kAllParts.size()> total_area_vector_B{};
  std::array<Eigen::Vector3d, geometry::kAllParts.size()> total_area_moment_B{};
  double total_area_m2 = 0.0;
};

/// Builds the panels of `mesh`. Degenerate (zero-area) triangles give panels of zero area
/// and an arbitrary unit normal; they carry no force. Throws capsule::InputError for an
/// empty mesh.
Panels make_panels(const geometry::Mesh& mesh);

inline std::size_t part_index(Part p) { return static_cast<std::size_t>(p); }

/// The one facing test every pass uses: n . v > 0 in float, on the float normals, with the
/// float velocity direction `v` (the integration pass evaluates exactly this expression, so
/// shadow masks, pictures and integrals agree on which panels face the flow even at
/// grazing incidence).
inline bool faces_flow(const Panels& p, std::size_t i, const Eigen::Vector3f& v) {
  return p.nx[i] * v.x() + p.ny[i] * v.y() + p.nz[i] * v.z() > 0.0f;
}

}  // namespace capsule::aero
