#pragma once
// Mesh files through assimp.
//
// Read: STL (ASCII and binary), OBJ, PLY, OFF, glTF 2 (.gltf, .glb).
// Write: STL (binary), PLY (binary), OBJ, glTF 2 binary (.glb).
//
// Parts. OBJ groups/objects and glTF mesh names carry part tags: a group or mesh named
// after a Part ("heat_shield", "shoulder", "afterbody", "base", "other") gives its
// triangles that tag. Formats that cannot carry them (STL, PLY, OFF; an STL solid name is
// not a tag), or a file where any triangle lies in a group or mesh not named after a
// part, are tagged by tag_parts_by_geometry() as a whole.
//
// Geometry. Polygons are triangulated; point and line primitives are dropped. Node
// transforms are applied (a mirroring transform reverses the triangles to keep them
// outward); no axis convention is imposed: glTF's "+Y up" is not rotated, coordinates
// are taken as body axes just as they are in the file. All formats go through float32
// (assimp's ai_real): STL, PLY and GLB store float32, OBJ is written with 9 significant
// digits.
//
// Vertices are welded: assimp splits STL vertices per facet (and OBJ/glTF per group), so
// after import, vertices at bit-identical positions (+0 and -0 alike) are merged into
// one; the mesh comes out indexed, with one vertex per distinct position, holding only
// vertices that some triangle uses.
//
// Every failure to read is a capsule::InputError whose message names the file and what
// is wrong: missing file, unsupported extension, empty file, truncated or malformed
// content, non-numeric, NaN or infinite coordinates, no triangles.
#include <filesystem>
#include <string>

#include "capsule/geometry/mesh.hpp"
#include "capsule/common/units.hpp"

namespace capsule::geometry {

struct ReadOptions {
  LengthUnit units = LengthUnit::m;  ///< unit the file's coordinates are in
  /// Force geometric part tagging even where the file carries parts.
  bool retag_parts = false;
};

/// What the reader found besides the mesh: whether the file carried part tags.
struct ReadReport {
  bool parts_from_file = false;
  std::size_t welded_vertices = 0;     ///< vertex records merged by welding
  std::size_t dropped_primitives = 0;  ///< point and line primitives skipped
};

/// Reads a mesh file into body axes, metres. Throws capsule::InputError.
Mesh read_mesh(const std::filesystem::path& path, const ReadOptions& options = {},
               ReadReport* report = nullptr);

/// Writes `mesh` (metres) in the format named by the extension (.stl, .ply, .obj, .glb),
/// case-insensitive; STL and PLY binary little-endian. Parts are kept by OBJ (one group
/// per part) and GLB (one mesh per part, named after it). The file is written to a
/// temporary beside `path` and renamed into place, so a failed write leaves no
/// half-written file. Throws capsule::InputError for an unsupported extension, an
/// unwritable place, a mesh that fails validate_arrays(), has no triangles, or has a
/// coordinate beyond the float32 range.
void write_mesh(const Mesh& mesh, const std::filesystem::path& path);

/// True if the extension is one read_mesh accepts.
bool is_readable_extension(const std::filesystem::path& path);
/// True if the extension is one write_mesh accepts.
bool is_writable_extension(const std::filesystem::path& path);

/// Geometric part rule for untagged meshes (body axes): the maximum-diameter station x_max
/// is where the vertices' radius sqrt(y^2 + z^2) is largest (radii within 1e-9 relative of
/// the largest tie, and the forward-most of them counts, so a cylinder behind the
/// shoulder does not move the station aft); a triangle whose centroid is ahead of it
/// (x >= x_max) and faces forward (outward unit normal with n_x > 0) is heat_shield; an
/// aft-facing triangle (n_x < -cos 1 deg) at the aft end of the body (centroid within 5 %
/// of the body's x extent of its aft-most vertex) is base; all others, and zero-area
/// triangles, are afterbody. Never assigns shoulder or other. Overwrites mesh.parts.
void tag_parts_by_geometry(Mesh& mesh);

}  // namespace capsule::geometry
