#pragma once
// A mesh written as text the way other tools write it (write_mesh writes binary STL and PLY,
// OBJ and GLB with every digit): the tests that read such files back (geometry/test_mesh_io,
// geometry/test_hull_precision, aero/test_shadow) write them with this.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <Eigen/Core>

#include "capsule/geometry/mesh.hpp"

namespace capsule::test {

/// `mesh` (metres) as an ASCII STL (".stl": facets with zero normals) or an OBJ of v/f lines
/// (any other extension), each coordinate printed with printf's `format` (e.g. "%e" as CAD tools
/// write it, "%.6f" as Blender does, "%.9g" for every digit of a float).
inline void write_text_mesh(const geometry::Mesh& mesh, const std::filesystem::path& path, const char* format) {
  std::ofstream out(path);
  const auto coords = [&](const Eigen::Vector3d& v) {
    std::string s;
    char buf[64];
    for (int k = 0; k < 3; ++k) {
      std::snprintf(buf, sizeof buf, format, v[k]);
      if (k > 0) s += ' ';
      s += buf;
    }
    return s;
  };
  if (path.extension() == ".stl") {
    out << "solid capsule\n";
    for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
      out << " facet normal 0 0 0\n  outer loop\n";
      for (int k = 0; k < 3; ++k) out << "   vertex " << coords(mesh.corner(f, k)) << "\n";
      out << "  endloop\n endfacet\n";
    }
    out << "endsolid capsule\n";
  } else {
    for (const Eigen::Vector3d& v : mesh.vertices_B) out << "v " << coords(v) << "\n";
    for (const geometry::Triangle& t : mesh.triangles) out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  }
}

}  // namespace capsule::test
