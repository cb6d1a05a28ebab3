#pragma once
// The triangle mesh every module works on.
//
// Frame and units: vertices are in body axes B of docs/notation.md (origin at the
// heat-shield apex, x_B forward out of the heat shield, afterbody at negative x_B), in
// metres. Triangles are counter-clockwise seen from outside, so the right-hand normal
// (v1 - v0) x (v2 - v0) points out of the body.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace capsule::geometry {

/// Which part of the capsule a triangle belongs to. The separated-flow model needs the
/// heat-shield (front panel) force and the afterbody force apart.
enum class Part : std::uint8_t { heat_shield = 0, shoulder = 1, afterbody = 2, base = 3, other = 4 };
inline constexpr std::array<Part, 5> kAllParts = {Part::heat_shield, Part::shoulder, Part::afterbody,
                                                  Part::base, Part::other};

/// "heat_shield", "shoulder", "afterbody", "base", "other".
std::string_view to_string(Part part);
/// The inverse of to_string; nullopt for an unknown name.
std::optional<Part> part_from_string(std::string_view name);

using Triangle = std::array<std::uint32_t, 3>;

struct Mesh {
  std::vector<Eigen::Vector3d> vertices_B;  ///< #V positions, metres, body axes B
  std::vector<Triangle> triangles;          ///< #F vertex indices, outward (CCW from outside)
  std::vector<Part> parts;                  ///< #F part tag per triangle

  std::size_t num_vertices() const { return vertices_B.size(); }
  std::size_t num_triangles() const { return triangles.size(); }
  bool empty() const { return triangles.empty(); }

  /// Corner k (0..2) of triangle f.
  const Eigen::Vector3d& corner(std::size_t f, int k) const { return vertices_B[triangles[f][k]]; }
  /// (v1 - v0) x (v2 - v0) of triangle f: outward, length twice the area, m^2.
  Eigen::Vector3d doubled_area_normal(std::size_t f) const;
  /// Triangle count per part, only parts that occur.
  std::map<Part, std::size_t> part_counts() const;
};

/// Axis-aligned bounds of the vertices, metres, body axes.
struct Bounds {
  Eigen::Vector3d min_B;
  Eigen::Vector3d max_B;
};
/// Throws capsule::InputError for a mesh without vertices.
Bounds bounds(const Mesh& mesh);
/// bounds() of a mesh whose vertices must all be finite: capsule::InputError "WHAT: vertex I has a
/// non-finite coordinate" at the first that is not (`what` names the consumer).
Bounds finite_bounds(const Mesh& mesh, const std::string& what);

/// The body's maximum diameter normal to x_B, metres: twice the largest distance of a vertex from
/// the x_B axis (the symmetry axis of a capsule stored in body axes; for an axisymmetric mesh the
/// diameter of its largest section, which a polygonal section attains at its vertices). The D of
/// NASA's rate-derivative convention. Throws capsule::InputError for a mesh without vertices.
double max_diameter_normal_to_x_m(const Mesh& mesh);

/// Length of the longest triangle edge, metres.
double max_edge_length(const Mesh& mesh);

/// Structural validity of the arrays (indices in range, one part per triangle, finite
/// coordinates). Returns an empty string when valid, otherwise what is wrong.
std::string validate_arrays(const Mesh& mesh);

/// Appends `other` to `mesh` (vertex indices of `other` shifted).
void append(Mesh& mesh, const Mesh& other);

std::ostream& operator<<(std::ostream& os, const Mesh& mesh);

}  // namespace capsule::geometry
