#pragma once
// Meshes through files, for the tests that read them back (geometry/test_hull_precision,
// aero/test_shadow): a mesh written as text the way other tools write it (write_mesh writes
// binary STL and PLY, OBJ and GLB with every digit), and the re-read triangles matched to the
// originals by their centroids.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unordered_map>
#include <vector>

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

/// For each point of `other`, the index of the nearest point of `ref` within `max_distance_m`
/// (ref.size() where there is none), on a grid of 1-mm cells searched in the 27 around: for
/// centroids that rounding moves by far less than a millimetre, of meshes whose distinct
/// centroids are millimetres apart (max_distance_m below the 1-mm cell).
inline std::vector<std::size_t> nearest_points(const std::vector<Eigen::Vector3d>& ref,
                                               const std::vector<Eigen::Vector3d>& other, double max_distance_m) {
  constexpr double kCell = 1e-3;
  const auto cell = [&](const Eigen::Vector3d& c) {
    return std::array<long, 3>{std::lround(std::floor(c.x() / kCell)), std::lround(std::floor(c.y() / kCell)),
                               std::lround(std::floor(c.z() / kCell))};
  };
  const auto hash = [](const std::array<long, 3>& k) {
    return static_cast<std::size_t>(k[0] * 73856093L ^ k[1] * 19349663L ^ k[2] * 83492791L);
  };
  std::unordered_multimap<std::size_t, std::size_t> grid;
  for (std::size_t i = 0; i < ref.size(); ++i) grid.emplace(hash(cell(ref[i])), i);
  std::vector<std::size_t> out(other.size(), ref.size());
  for (std::size_t i = 0; i < other.size(); ++i) {
    const Eigen::Vector3d& c = other[i];
    const auto k = cell(c);
    double best = max_distance_m;
    for (long a = -1; a <= 1; ++a)
      for (long b = -1; b <= 1; ++b)
        for (long d = -1; d <= 1; ++d) {
          const auto range = grid.equal_range(hash({k[0] + a, k[1] + b, k[2] + d}));
          for (auto it = range.first; it != range.second; ++it) {
            const double dist = (ref[it->second] - c).norm();
            if (dist < best) {
              best = dist;
              out[i] = it->second;
            }
          }
        }
  }
  return out;
}

}  // namespace capsule::test
