#pragma once
// Mesh checks and repair through CGAL's Polygon_mesh_processing.
//
// CGAL is confined to mesh_check.cpp: it is slow and memory-hungry to compile.
//
// Vocabulary. An edge is an unordered pair of distinct vertex indices; a triangle uses the
// three edges between its corners. Triangles with a repeated vertex index use no edge and
// take no part in the edge and vertex counts. Vertices are compared by index, never by
// position: two coincident vertices with different indices are not welded.
#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "capsule/geometry/mesh.hpp"

namespace capsule::geometry {

/// What check_mesh found. Counts are of the input as given (before any repair); a defect
/// can show in several counts (a duplicated face also makes its three edges non-manifold).
struct MeshCheck {
  std::size_t triangles = 0;
  std::size_t vertices = 0;
  /// validate_arrays(mesh). When it is not empty nothing else was checked: every count is
  /// zero and no predicate below holds.
  std::string array_error;
  std::size_t boundary_edges = 0;        ///< edges used by exactly one triangle (holes)
  std::size_t non_manifold_edges = 0;    ///< edges used by three or more triangles
  /// Vertices where the triangles around it fall into two or more fans that share no edge
  /// at that vertex (a pinch, like two cones touching at their tips). A vertex on a
  /// non-manifold edge is counted there, not here.
  std::size_t non_manifold_vertices = 0;
  /// Edges used by exactly two triangles that traverse it in the same direction.
  std::size_t inconsistent_edges = 0;
  /// Zero-area triangles: a repeated vertex index, or three collinear or coincident
  /// corners by CGAL's exact collinear predicate (the one is_degenerate_triangle_face uses).
  std::size_t degenerate_faces = 0;
  /// Triangles with three distinct vertex indices, the same three as an earlier triangle,
  /// in either winding.
  std::size_t duplicate_faces = 0;
  /// Pairs of triangles that intersect, touching included, other than in the vertex or edge
  /// they share (CGAL's definition: two neighbours folded onto each other in one plane do
  /// intersect, and so does a T-junction, a vertex lying on another triangle's edge). The
  /// degenerate faces and the later copies of duplicate faces are left out of this test.
  std::size_t self_intersections = 0;
  /// False when the self-intersection test could not run (array_error, or CGAL could not
  /// make a polygon mesh of the triangles); self_intersections is then zero.
  bool self_intersections_checked = false;
  /// Edge-connected components of the surface CGAL builds from the non-degenerate,
  /// non-duplicate triangles; non-manifold edges and vertices separate components.
  std::size_t connected_components = 0;
  /// Closed components (as above) whose triangles enclose a negative signed volume: inside
  /// out, or a cavity inside another component. Counted only when the mesh is closed and
  /// consistently oriented, otherwise zero.
  std::size_t inward_components = 0;
  /// Sum over all triangles of the signed tetrahedra (origin, v0, v1, v2), v0 . (v1 x v2) / 6.
  /// The enclosed volume, > 0, for a closed outward surface.
  double signed_volume_m3 = 0.0;

  bool closed() const { return array_error.empty() && boundary_edges == 0; }
  bool manifold() const { return array_error.empty() && non_manifold_edges == 0 && non_manifold_vertices == 0; }
  bool consistently_oriented() const { return array_error.empty() && inconsistent_edges == 0; }
  /// Closed, consistently oriented, enclosing a positive volume, and no closed component
  /// inside out (inward_components == 0).
  bool outward_oriented() const;
  /// Everything an aerodynamic panel method needs: closed, manifold, outward, checked for
  /// and free of self-intersections, no degenerate or duplicate faces. False for an empty mesh.
  bool valid_solid() const;
};

/// One line per finding, ending in "valid solid" or "NOT a valid solid".
std::ostream& operator<<(std::ostream& os, const MeshCheck& check);

/// Runs every check. Never throws for a defective mesh: defects are what it reports (an
/// empty mesh gives all counts zero and is not a valid solid). The self-intersection test
/// runs on both cores when CGAL is built with TBB.
MeshCheck check_mesh(const Mesh& mesh);

/// What repair_mesh changed.
struct RepairReport {
  std::size_t removed_degenerate_faces = 0;
  std::size_t removed_duplicate_faces = 0;  ///< later copies removed; the first one is kept
  /// Degenerate faces left in place because removing them would open the surface (an edge
  /// they share with exactly one other triangle would become a boundary edge).
  std::size_t kept_degenerate_faces = 0;
  std::size_t reoriented_faces = 0;  ///< kept triangles whose winding was flipped
  /// Triangles were flipped and the result is closed, consistently oriented and outward.
  bool orientation_fixed_outward = false;
  std::vector<std::string> notes;  ///< what it did not dare to change, and why
};

/// What was changed, then the notes, one per line.
std::ostream& operator<<(std::ostream& os, const RepairReport& report);

/// Repairs where that is safe, in this order:
///  1. removes degenerate faces with a repeated vertex index;
///  2. removes the later copies of duplicate faces (check_mesh's definition);
///  3. removes collinear faces whose removal opens no edge (see kept_degenerate_faces);
///  4. orients every component consistently (CGAL orient_polygon_soup), then outward: a
///     closed, self-intersection-free result with CGAL orient_to_bound_a_volume (nested
///     components alternate), otherwise each component so that its signed volume is
///     positive (meaningful for a component with small holes, arbitrary for an open sheet).
/// Vertices keep their indices (none is added, moved or dropped); part tags follow their
/// triangles, and the surviving triangles keep their relative order. Holes, non-manifold
/// edges and vertices, and self-intersections are not changed; what remains of them is
/// named in the report's notes (from check_mesh of the result).
/// Throws capsule::InputError when validate_arrays(mesh) fails.
Mesh repair_mesh(const Mesh& mesh, RepairReport* report = nullptr);

/// What an aerodynamic command should say about a surface before it integrates pressures on
/// it, found in one pass without CGAL (check_mesh is the full check): one sentence each, empty
/// for a closed, outward surface. A surface is taken as open when its triangles' area vectors
/// do not sum to zero (the sum is zero for any closed surface, whatever its vertices' positions,
/// so only rounding, about 1e-16 of the area per triangle, separates it from zero; the bound is
/// 1e-9 of the area); as inside out when it encloses a negative signed volume; and zero-area
/// triangles are counted.
std::vector<std::string> surface_warnings(const Mesh& mesh);

/// A sentence when `point_B` lies outside the body's bounding box `body` (a CG that cannot be
/// the body's own; `what` names the point); nullopt otherwise.
std::optional<std::string> outside_body_warning(const Bounds& body, const Eigen::Vector3d& point_B, std::string_view what);

}  // namespace capsule::geometry
