#include "capsule/geometry/mesh_io.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "capsule/common/error.hpp"
#include "simple_meshes.hpp"
#include "../support/run_program.hpp"

namespace fs = std::filesystem;
using capsule::InputError;
using namespace capsule::geometry;
using capsule::LengthUnit;

namespace {

/// A fresh folder under the system temporary folder, removed with its contents at scope end.
struct TempDir : capsule::test::ScratchDir {
  TempDir() : ScratchDir("mesh_io") {}
};

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

void write_bytes(const fs::path& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::vector<char> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Unit icosphere: the icosahedron with each triangle split in four `levels` times and
/// the vertices pushed onto the sphere. 10 * 4^levels + 2 vertices, 20 * 4^levels
/// outward triangles, all tagged `other`.
Mesh icosphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Mesh m;
  m.vertices_B = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                  {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& v : m.vertices_B) v.normalize();
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto [it, inserted] = midpoints.try_emplace(key, static_cast<std::uint32_t>(m.vertices_B.size()));
      if (inserted) m.vertices_B.push_back((m.vertices_B[a] + m.vertices_B[b]).normalized());
      return it->second;
    };
    std::vector<Triangle> finer;
    for (const Triangle& tri : m.triangles) {
      const std::uint32_t ab = midpoint(tri[0], tri[1]);
      const std::uint32_t bc = midpoint(tri[1], tri[2]);
      const std::uint32_t ca = midpoint(tri[2], tri[0]);
      finer.push_back({tri[0], ab, ca});
      finer.push_back({tri[1], bc, ab});
      finer.push_back({tri[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    m.triangles = std::move(finer);
  }
  m.parts.assign(m.triangles.size(), Part::other);
  return m;
}

double centroid_x(const Mesh& m, std::size_t f) { return (m.corner(f, 0).x() + m.corner(f, 1).x() + m.corner(f, 2).x()) / 3.0; }

/// The icosphere scaled and shifted off the origin, with a part per band of centroid x.
Mesh tagged_icosphere() {
  Mesh m = icosphere(3);
  for (auto& v : m.vertices_B) v = Eigen::Vector3d(0.7, 1.3, 0.9).cwiseProduct(v) + Eigen::Vector3d(-0.4, 0.1, 0.2);
  for (std::size_t f = 0; f < m.num_triangles(); ++f) {
    const double x = centroid_x(m, f);
    m.parts[f] = x > 0.0 ? Part::heat_shield : x > -0.3 ? Part::shoulder : x > -0.9 ? Part::afterbody : Part::base;
  }
  return m;
}

/// An asymmetric box with a part per pair of faces (+x heat shield, -x base, y shoulder, z afterbody).
Mesh tagged_box() {
  Mesh m = capsule::test::box(1.0, 2.0, 3.0, Eigen::Vector3d(-2.0, 0.5, 0.25));
  for (std::size_t f = 0; f < m.num_triangles(); ++f) {
    const Eigen::Vector3d n = m.doubled_area_normal(f);
    m.parts[f] = n.x() > 0 ? Part::heat_shield : n.x() < 0 ? Part::base : n.y() != 0 ? Part::shoulder : Part::afterbody;
  }
  return m;
}

/// Surface of revolution about x_B of the profile (x, r), `n` segments around; the
/// profile starts and ends on the axis, so the body is closed and each end is a fan.
Mesh revolve(const std::vector<std::pair<double, double>>& profile, int n) {
  Mesh m;
  std::vector<std::uint32_t> ring_start;
  for (const auto& [x, r] : profile) {
    ring_start.push_back(static_cast<std::uint32_t>(m.vertices_B.size()));
    const int count = r == 0.0 ? 1 : n;
    for (int k = 0; k < count; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / n;
      m.vertices_B.emplace_back(x, r * std::cos(phi), r * std::sin(phi));
    }
  }
  const auto at = [&](std::size_t ring, int k) {
    return profile[ring].second == 0.0 ? ring_start[ring] : ring_start[ring] + static_cast<std::uint32_t>(k % n);
  };
  for (std::size_t ring = 0; ring + 1 < profile.size(); ++ring) {
    for (int k = 0; k < n; ++k) {
      const std::uint32_t a = at(ring, k), b = at(ring, k + 1), c = at(ring + 1, k + 1), d = at(ring + 1, k);
      // Profile runs from +x to -x, outward normals: (a, d, c) and (a, c, b).
      if (a != d && d != c && a != c) m.triangles.push_back({a, d, c});
      if (a != c && c != b && a != b) m.triangles.push_back({a, c, b});
    }
  }
  m.parts.assign(m.triangles.size(), Part::other);
  return m;
}

double signed_volume(const Mesh& m) {
  double six_v = 0.0;
  for (std::size_t f = 0; f < m.num_triangles(); ++f) six_v += m.corner(f, 0).dot(m.corner(f, 1).cross(m.corner(f, 2)));
  return six_v / 6.0;
}

/// `m` with its coordinates rounded to float32, as the files store them.
Mesh rounded_to_float(Mesh m) {
  // Through volatile floats: g++ 12 -O2 drops the double -> float -> double round trip of
  // both v.cast<float>().cast<double>() and Vector3d(static_cast<float>(x), ...) (seen in
  // a Release build), which would compare the file against unrounded values.
  for (auto& v : m.vertices_B) {
    volatile float x = static_cast<float>(v.x()), y = static_cast<float>(v.y()), z = static_cast<float>(v.z());
    v = Eigen::Vector3d(x, y, z);
  }
  return m;
}

using TaggedTriangle = std::pair<Triangle, Part>;

/// The triangles of `read` in the vertex numbering of `ref`, each rotated to start at its
/// smallest index (the cycle, hence the orientation, kept), sorted. Every vertex of
/// `read` must lie within `tol` of exactly one vertex of `ref`, and no two on the same.
std::vector<TaggedTriangle> in_reference_numbering(const Mesh& read, const Mesh& ref, double tol) {
  std::vector<std::uint32_t> to_ref(read.num_vertices());
  std::vector<int> hits(ref.num_vertices(), 0);
  for (std::size_t i = 0; i < read.num_vertices(); ++i) {
    std::size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < ref.num_vertices(); ++j) {
      const double d = (read.vertices_B[i] - ref.vertices_B[j]).cwiseAbs().maxCoeff();
      if (d < best_d) best_d = d, best = j;
    }
    CAPTURE(i, best_d, tol);
    REQUIRE(best_d <= tol);
    to_ref[i] = static_cast<std::uint32_t>(best);
    ++hits[best];
  }
  REQUIRE(std::all_of(hits.begin(), hits.end(), [](int h) { return h <= 1; }));
  std::vector<TaggedTriangle> out;
  for (std::size_t f = 0; f < read.num_triangles(); ++f) {
    Triangle t{to_ref[read.triangles[f][0]], to_ref[read.triangles[f][1]], to_ref[read.triangles[f][2]]};
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    out.emplace_back(t, read.parts[f]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<TaggedTriangle> canonical(const Mesh& m) { return in_reference_numbering(m, m, 0.0); }

/// The message of the InputError `f` throws; fails the test if it throws nothing or else.
template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("threw a non-InputError: " << e.what());
  }
  FAIL("did not throw");
  return {};
}

constexpr std::array<const char*, 4> kWritableExtensions = {".stl", ".ply", ".obj", ".glb"};

std::string ascii_stl(const Mesh& m) {
  std::ostringstream out;
  out.precision(17);
  out << "solid test\n";
  for (std::size_t f = 0; f < m.num_triangles(); ++f) {
    const Eigen::Vector3d n = m.doubled_area_normal(f).normalized();
    out << "  facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n    outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& v = m.corner(f, k);
      out << "      vertex " << v.x() << ' ' << v.y() << ' ' << v.z() << "\n";
    }
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid test\n";
  return out.str();
}

}  // namespace

// OBJ is written with 9 significant digits, enough to name every float32, and read back by
// assimp's fast_atof, which is not correctly rounded (measured: 1 ulp off for 1 of 90,000
// random coordinates): allow 4 float32 ulps at the largest |coordinate| here (< 2.5, ulp
// 2.4e-7).
constexpr double kObjCoordinateTol = 1e-6;
// STL, PLY and GLB store float32 bits: the rounded coordinates come back bit for bit.
constexpr double kBinaryCoordinateTol = 0.0;

double coordinate_tol(const std::string& ext) { return ext == ".obj" ? kObjCoordinateTol : kBinaryCoordinateTol; }

TEST_CASE("mesh_io: round trip through every written format keeps triangles, orientation and parts") {
  TempDir dir;
  const std::string ext = GENERATE(from_range(kWritableExtensions.begin(), kWritableExtensions.end()));
  const bool carries_parts = ext == ".obj" || ext == ".glb";
  const auto [name, original] = GENERATE(table<std::string, Mesh>({{"box", tagged_box()}, {"icosphere", tagged_icosphere()}}));
  CAPTURE(ext, name);
  const fs::path path = dir / (name + ext);
  write_mesh(original, path);

  ReadReport report;
  const Mesh read = read_mesh(path, {}, &report);
  CAPTURE(read);
  REQUIRE(validate_arrays(read).empty());
  CHECK(read.num_vertices() == original.num_vertices());
  CHECK(read.num_triangles() == original.num_triangles());
  CHECK(report.parts_from_file == carries_parts);
  if (ext == ".stl") CHECK(report.welded_vertices == 3 * original.num_triangles() - original.num_vertices());

  Mesh expected = rounded_to_float(original);
  if (!carries_parts) tag_parts_by_geometry(expected);
  CHECK(in_reference_numbering(read, expected, coordinate_tol(ext)) == canonical(expected));
  CHECK(signed_volume(read) > 0.0);
}

TEST_CASE("mesh_io: writing leaves no temporary file and replaces an existing file") {
  TempDir dir;
  const std::string ext = GENERATE(from_range(kWritableExtensions.begin(), kWritableExtensions.end()));
  CAPTURE(ext);
  const fs::path path = dir / ("out" + ext);
  write_mesh(capsule::test::tetrahedron(), path);
  write_mesh(tagged_box(), path);
  std::vector<fs::path> entries(fs::directory_iterator(dir.path()), fs::directory_iterator{});
  CAPTURE(entries);
  REQUIRE(entries.size() == 1);
  CHECK(entries.front().filename() == path.filename());
  CHECK(read_mesh(path).num_triangles() == tagged_box().num_triangles());
}

TEST_CASE("mesh_io: extensions are checked case-insensitively") {
  for (const char* name : {"a.stl", "b.STL", "c.obj", "d.Ply", "e.off", "f.gltf", "g.GLB"}) {
    CAPTURE(name);
    CHECK(is_readable_extension(name));
  }
  for (const char* name : {"a.stl", "b.StL", "c.OBJ", "d.ply", "g.glb"}) {
    CAPTURE(name);
    CHECK(is_writable_extension(name));
  }
  for (const char* name : {"e.off", "f.gltf"}) {
    CAPTURE(name);
    CHECK_FALSE(is_writable_extension(name));
  }
  for (const char* name : {"a", "a.3ds", "a.stl.bak", "stl", "a.fbx", ".stl"}) {
    CAPTURE(name);
    CHECK_FALSE(is_readable_extension(name));
    CHECK_FALSE(is_writable_extension(name));
  }
}

TEST_CASE("mesh_io: a hand-written ASCII STL is read and welded") {
  TempDir dir;
  const fs::path path = dir / "tetra.stl";
  const Mesh tetra = capsule::test::tetrahedron();
  write_text(path, ascii_stl(tetra));
  ReadReport report;
  const Mesh read = read_mesh(path, {}, &report);
  CAPTURE(read);
  CHECK(read.num_vertices() == 4);
  CHECK(read.num_triangles() == 4);
  CHECK(report.welded_vertices == 12 - 4);
  CHECK_FALSE(report.parts_from_file);
  Mesh expected = tetra;
  tag_parts_by_geometry(expected);
  CHECK(in_reference_numbering(read, expected, kBinaryCoordinateTol) == canonical(expected));
}

TEST_CASE("mesh_io: ASCII STL with loose formatting (CRLF, tabs, exponents, '+', one line, two solids)") {
  TempDir dir;
  const fs::path path = dir / "loose.STL";
  write_text(path,
             "  solid  one facet\r\n"
             "facet normal 0 0 -1\r\n\touter loop\r\n\t\tvertex 0 0 0\r\n\t\tvertex 0 +1e0 0\r\n"
             "\t\tvertex 1.0E+00 0 -0\r\n\tendloop\r\nendfacet\r\nendsolid one\r\n"
             "solid two\nfacet normal 0 -1 0 outer loop vertex 0 0 0 vertex 100e-2 0 0 vertex 0 0 .1e1 "
             "endloop endfacet\nendsolid\n");
  const Mesh read = read_mesh(path);
  CAPTURE(read);
  Mesh expected;
  expected.vertices_B = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}};
  expected.triangles = {{0, 1, 2}, {0, 2, 3}};
  expected.parts.assign(2, Part::other);
  tag_parts_by_geometry(expected);
  CHECK(in_reference_numbering(read, expected, kBinaryCoordinateTol) == canonical(expected));
}

TEST_CASE("mesh_io: --units scales coordinates to metres exactly") {
  TempDir dir;
  const fs::path path = dir / "box.stl";
  write_mesh(tagged_box(), path);
  const Mesh in_m = read_mesh(path);
  const auto [unit, metres] = GENERATE(table<LengthUnit, double>({{LengthUnit::in, 0.0254}, {LengthUnit::mm, 0.001}}));
  CAPTURE(to_string(unit));
  ReadOptions options;
  options.units = unit;
  const Mesh scaled = read_mesh(path, options);
  REQUIRE(scaled.num_vertices() == in_m.num_vertices());
  for (std::size_t i = 0; i < in_m.num_vertices(); ++i) {
    CAPTURE(i);
    CHECK(scaled.vertices_B[i] == in_m.vertices_B[i] * metres);
  }
  CHECK(scaled.triangles == in_m.triangles);
}

TEST_CASE("mesh_io: OBJ groups and objects named after parts tag triangles, other names do not") {
  TempDir dir;
  const std::string vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  const fs::path grouped = dir / "grouped.obj";
  write_text(grouped, vertices + "g heat_shield\nf 1 3 2\nf 1 2 4\ng afterbody\nf 1 4 3\no base\nf 2 3 4\n");
  ReadReport report;
  const Mesh read = read_mesh(grouped, {}, &report);
  CAPTURE(read);
  CHECK(report.parts_from_file);
  CHECK(read.num_vertices() == 4);
  CHECK(read.part_counts() == std::map<Part, std::size_t>{{Part::heat_shield, 2}, {Part::afterbody, 1}, {Part::base, 1}});

  ReadOptions retag;
  retag.retag_parts = true;
  const Mesh retagged = read_mesh(grouped, retag, &report);
  CHECK_FALSE(report.parts_from_file);
  Mesh expected = retagged;
  tag_parts_by_geometry(expected);
  CHECK(retagged.parts == expected.parts);

  const fs::path other_names = dir / "other_names.obj";
  write_text(other_names, vertices + "g heat_shield\nf 1 3 2\nf 1 2 4\ng nose\nf 1 4 3\nf 2 3 4\n");
  const Mesh untagged = read_mesh(other_names, {}, &report);
  CHECK_FALSE(report.parts_from_file);
  expected = untagged;
  tag_parts_by_geometry(expected);
  CHECK(untagged.parts == expected.parts);
}

TEST_CASE("mesh_io: OBJ polygons are triangulated, points and lines dropped, a backslash continues a line") {
  TempDir dir;
  const fs::path path = dir / "quad.obj";
  write_text(path, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 \\\n 0\nv 0.5 0.5 0.5\nf 1 2 3 4\nl 1 5\np 5\n");
  ReadReport report;
  const Mesh read = read_mesh(path, {}, &report);
  CAPTURE(read);
  CHECK(read.num_triangles() == 2);
  CHECK(read.num_vertices() == 4);
  CHECK(report.dropped_primitives == 2);
  for (std::size_t f = 0; f < read.num_triangles(); ++f) CHECK(read.doubled_area_normal(f).z() > 0.0);
}

TEST_CASE("mesh_io: glTF node transforms are applied without an axis change, mirrors keep outward normals") {
  TempDir dir;
  // The tetrahedron as float32 positions and uint16 indices in an external buffer.
  const Mesh tetra = capsule::test::tetrahedron();
  std::vector<char> buffer;
  for (const auto& v : tetra.vertices_B)
    for (int k = 0; k < 3; ++k) {
      const float c = static_cast<float>(v[k]);
      const char* bytes = reinterpret_cast<const char*>(&c);
      buffer.insert(buffer.end(), bytes, bytes + sizeof c);
    }
  for (const Triangle& t : tetra.triangles)
    for (std::uint32_t i : t) {
      const auto index = static_cast<std::uint16_t>(i);
      const char* bytes = reinterpret_cast<const char*>(&index);
      buffer.insert(buffer.end(), bytes, bytes + sizeof index);
    }
  write_bytes(dir / "tetra.bin", buffer);
  const std::string node = GENERATE(as<std::string>{}, R"("translation": [1, 2, 3])", R"("scale": [-1, 1, 1])");
  CAPTURE(node);
  const fs::path path = dir / "tetra.gltf";
  write_text(path, R"({"asset": {"version": "2.0"},
 "scene": 0, "scenes": [{"nodes": [0]}],
 "nodes": [{"mesh": 0, )" + node + R"(}],
 "meshes": [{"name": "heat_shield", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
 "buffers": [{"uri": "tetra.bin", "byteLength": 72}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 24}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 1]},
               {"bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR"}]})");
  ReadReport report;
  const Mesh read = read_mesh(path, {}, &report);
  CAPTURE(read);
  CHECK(report.parts_from_file);
  CHECK(read.part_counts() == std::map<Part, std::size_t>{{Part::heat_shield, 4}});
  Mesh expected = tetra;
  const bool mirror = node.find("scale") != std::string::npos;
  for (auto& v : expected.vertices_B) v = mirror ? Eigen::Vector3d(-v.x(), v.y(), v.z()) : Eigen::Vector3d(v + Eigen::Vector3d(1, 2, 3));
  if (mirror)
    for (auto& t : expected.triangles) std::swap(t[1], t[2]);
  expected.parts.assign(4, Part::heat_shield);
  CHECK(in_reference_numbering(read, expected, kBinaryCoordinateTol) == canonical(expected));
  constexpr double kVolumeTol = 1e-15;  // 1/6 from exact small coordinates, a few roundings
  CHECK(signed_volume(read) == Approx(1.0 / 6.0).margin(kVolumeTol));
}

TEST_CASE("mesh_io: tag_parts_by_geometry on known shapes") {
  SECTION("box: +x face heat shield, -x face base, the rest afterbody") {
    Mesh box = capsule::test::box(1.0, 2.0, 3.0, Eigen::Vector3d(-1.0, -1.0, -1.5));
    tag_parts_by_geometry(box);
    CHECK(box.part_counts() == std::map<Part, std::size_t>{{Part::heat_shield, 2}, {Part::afterbody, 8}, {Part::base, 2}});
  }
  constexpr int kSegments = 48;
  SECTION("blunt cone, cylinder behind the shoulder (radius tie: forward-most ring is the station), flat base") {
    Mesh body = revolve({{0.0, 0.0}, {-0.3, 1.0}, {-1.0, 1.0}, {-1.0, 0.0}}, kSegments);
    REQUIRE(body.num_triangles() == 4 * kSegments);
    tag_parts_by_geometry(body);
    CHECK(body.part_counts() ==
          std::map<Part, std::size_t>{{Part::heat_shield, kSegments}, {Part::afterbody, 2 * kSegments}, {Part::base, kSegments}});
  }
  SECTION("blunt cone, conical afterbody, flat base") {
    Mesh body = revolve({{0.0, 0.0}, {-0.2, 0.9}, {-0.3, 1.0}, {-1.0, 0.6}, {-1.0, 0.0}}, kSegments);
    tag_parts_by_geometry(body);
    CHECK(body.part_counts() == std::map<Part, std::size_t>{
                                    {Part::heat_shield, 3 * kSegments}, {Part::afterbody, 2 * kSegments}, {Part::base, kSegments}});
  }
  SECTION("an aft-facing step ahead of the aft end is afterbody, not base") {
    Mesh body = revolve({{0.0, 0.0}, {-0.3, 1.0}, {-0.5, 1.0}, {-0.5, 0.8}, {-1.0, 0.8}, {-1.0, 0.0}}, kSegments);
    tag_parts_by_geometry(body);
    CHECK(body.part_counts() ==
          std::map<Part, std::size_t>{{Part::heat_shield, kSegments}, {Part::afterbody, 6 * kSegments}, {Part::base, kSegments}});
  }
}

TEST_CASE("mesh_io: bad input throws InputError naming the file and the fault") {
  TempDir dir;
  const fs::path box_stl = dir / "box_source.stl";
  write_mesh(tagged_box(), box_stl);
  const std::vector<char> box_bytes = read_bytes(box_stl);
  const fs::path box_glb = dir / "box_source.glb";
  write_mesh(tagged_box(), box_glb);
  const fs::path box_ply = dir / "box_source.ply";
  write_mesh(tagged_box(), box_ply);
  const std::string tetra_stl = ascii_stl(capsule::test::tetrahedron());
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string text = tetra_stl;
    return text.replace(text.find(from), from.size(), to);
  };
  std::mt19937 random(12345);
  std::vector<char> garbage(1000);
  for (char& c : garbage) c = static_cast<char>(random());
  const auto binary_stl_with = [&](float value) {
    std::vector<char> bytes = box_bytes;
    std::memcpy(bytes.data() + 84 + 12 + 4, &value, sizeof value);  // y of the first vertex
    return bytes;
  };
  const auto cut = [](std::vector<char> bytes, std::size_t n) {
    bytes.resize(bytes.size() - n);
    return bytes;
  };
  std::vector<char> zero_count_stl = cut(box_bytes, box_bytes.size() - 84);
  std::fill(zero_count_stl.begin() + 80, zero_count_stl.end(), '\0');
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  // How the OBJ and OFF files that go wrong further on begin: the OBJ's three vertices of one
  // triangle; the OFF keyword, the counts (3 vertices, 1 face) and the first vertex.
  const std::string obj_triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n", off_one_face = "OFF\n3 1 0\n0 0 0\n";

  struct Case {
    std::string name;      // file name, extension included
    std::vector<char> bytes;
    std::string fault;     // part of the expected message
  };
  const auto text = [](const std::string& s) { return std::vector<char>(s.begin(), s.end()); };
  const std::vector<Case> cases = {
      {"empty.stl", {}, "is empty"},
      {"truncated_binary.stl", cut(box_bytes, 20), "truncated"},
      {"header_only.stl", cut(box_bytes, box_bytes.size() - 60), "not a valid STL"},
      {"garbage.stl", garbage, "not a valid STL"},
      {"non_numeric.stl", text(replaced("vertex 0 1 0", "vertex 0 abc 0")), "non-numeric value 'abc'"},
      {"trailing_garbage.stl", text(replaced("vertex 0 1 0", "vertex 0 1.5x 0")), "non-numeric value '1.5x'"},
      {"nan_ascii.stl", text(replaced("vertex 0 1 0", "vertex 0 nan 0")), "non-finite"},
      {"inf_ascii.stl", text(replaced("vertex 0 1 0", "vertex 0 -inf 0")), "non-finite"},
      {"overflow_ascii.stl", text(replaced("vertex 0 1 0", "vertex 0 1e999 0")), "non-finite"},
      {"nan_binary.stl", binary_stl_with(std::numeric_limits<float>::quiet_NaN()), "non-finite"},
      {"inf_binary.stl", binary_stl_with(std::numeric_limits<float>::infinity()), "non-finite"},
      {"two_vertex_facet.stl", text(replaced("      vertex 0 1 0\n", "")), "facet has 2 vertices"},
      {"truncated_ascii.stl", text(tetra_stl.substr(0, tetra_stl.find("endloop"))), "truncated"},
      {"no_triangles.stl", text("solid empty\nendsolid empty\n"), "no triangles"},
      {"zero_count_binary.stl", zero_count_stl, "no triangles"},
      {"uppercase.stl", text("solid x\nFACET NORMAL 0 0 1\n"), "unexpected 'FACET' in an ASCII STL"},
      {"only_vertices.obj", text(obj_triangle), "no triangles"},
      {"only_lines.obj", text(obj_triangle + "l 1 2 3\np 1\n"), "no triangles"},
      {"non_numeric.obj", text("v 0 0 0\nv 1 zz 0\nv 0 1 0\nf 1 2 3\n"), "line 2: non-numeric value 'zz'"},
      {"nan.obj", text("v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n"), "line 2: non-finite"},
      {"short_vertex.obj", text("v 0 0\nf 1 1 1\n"), "expected 'v x y z'"},
      {"short_face.obj", text(obj_triangle + "f 1 2 3\nf 1 2\n"), "line 5: a face needs at least 3"},
      {"bad_index.obj", text(obj_triangle + "f 1 2 7\n"), "cannot be read"},
      {"garbage.obj", garbage, ""},
      {"non_numeric.off", text(off_one_face + "1 q 0\n0 1 0\n3 0 1 2\n"), "line 4: non-numeric value 'q'"},
      {"inf.off", text(off_one_face + "1 inf 0\n0 1 0\n3 0 1 2\n"), "line 4: non-finite"},
      {"truncated.off", text(off_one_face + "1 0 0\n"), "truncated"},
      {"missing_face.off", text("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "truncated"},
      {"bad_index.off", text(off_one_face + "1 0 0\n0 1 0\n3 0 1 5\n"), "line 6: vertex index 5 out of range"},
      {"short_face.off", text(off_one_face + "1 0 0\n0 1 0\n0\n"), "face has 0 vertices"},
      {"no_faces.off", text("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), "no triangles"},
      {"not_off.off", text("PLY\n3 1 0\n"), "expected the 'OFF' keyword"},
      {"garbage.off", garbage, ""},
      {"non_numeric.ply", text(header + "0 0 0\n1 k 0\n0 1 0\n3 0 1 2\n"), "line 11: non-numeric value 'k'"},
      {"nan.ply", text(header + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"), "line 11: non-finite"},
      {"truncated_ascii.ply", text(header + "0 0 0\n1 0 0\n"), "truncated"},
      {"missing_face.ply", text(header + "0 0 0\n1 0 0\n0 1 0\n"), "truncated"},
      {"empty_face.ply", text(header + "0 0 0\n1 0 0\n0 1 0\n0\n"), "face 0 has 0 vertices"},
      {"bad_index.ply", text(header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"), "face 0 refers to vertex 3"},
      {"negative_index.ply", text(header + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"), "face 0 refers to vertex -1"},
      {"truncated_binary.ply", cut(read_bytes(box_ply), 30), "truncated"},
      {"short_line.ply", text(header + "0 0 0\n1 0\n0 1 0\n3 0 1 2\n"), "line 11: fewer values"},
      {"long_line.ply", text(header + "0 0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "line 10: more values"},
      {"stray_cr.ply", text(header + "0 0 0\n1 0\r0\n0 1 0\n3 0 1 2\n"), "line 11: carriage return inside a line"},
      {"stray_cr.obj", text("v 0 0 0\nv 1 0 0\nv 0 1\r0\nf 1 2 3\n"), "line 3: carriage return inside a line"},
      {"form_feed.stl", text(replaced("vertex 0 1 0", "vertex 0 1\f0")), "line 5: form feed inside a line"},
      {"bad_header.ply", text("ply\nformat ascii 1.0\nelement vertex\nend_header\n"), "expected 'element <name> <count>'"},
      {"garbage.ply", garbage, "not a PLY file"},
      {"truncated.glb", cut(read_bytes(box_glb), 40), "truncated"},
      {"garbage.glb", garbage, "not a GLB file"},
      {"garbage.gltf", garbage, "cannot be read"},
      {"unsupported.xyz", text("v 0 0 0\n"), "unsupported extension '.xyz'"},
      {"unsupported.3ds", garbage, "unsupported extension '.3ds'"},
  };
  SECTION("malformed files") {
    for (const Case& c : cases) {
      CAPTURE(c.name);
      const fs::path path = dir / c.name;
      write_bytes(path, c.bytes);
      const std::string message = input_error_of([&] { (void)read_mesh(path); });
      CAPTURE(message);
      CHECK_THAT(message, Catch::Contains(path.string()));
      CHECK_THAT(message, Catch::Contains(c.fault));
    }
  }

  SECTION("a file that does not exist") {
    const fs::path path = dir / "missing.stl";
    const std::string message = input_error_of([&] { (void)read_mesh(path); });
    CHECK_THAT(message, Catch::Contains(path.string()) && Catch::Contains("does not exist"));
  }
  SECTION("a directory given as a file") {
    const fs::path path = dir / "folder.stl";
    fs::create_directory(path);
    const std::string message = input_error_of([&] { (void)read_mesh(path); });
    CHECK_THAT(message, Catch::Contains(path.string()) && Catch::Contains("is a directory"));
  }
}

TEST_CASE("mesh_io: write failures throw InputError naming the file and leave nothing behind") {
  TempDir dir;
  SECTION("unsupported extension") {
    for (const char* name : {"out.off", "out.gltf", "out.xyz", "out"}) {
      CAPTURE(name);
      const fs::path path = dir / name;
      const std::string message = input_error_of([&] { write_mesh(tagged_box(), path); });
      CHECK_THAT(message, Catch::Contains(path.string()) && Catch::Contains("unsupported extension"));
    }
  }
  SECTION("missing folder") {
    const fs::path path = dir / "no_such_folder" / "out.stl";
    const std::string message = input_error_of([&] { write_mesh(tagged_box(), path); });
    CHECK_THAT(message, Catch::Contains(path.string()) && Catch::Contains("does not exist"));
  }
  SECTION("target is a directory") {
    const fs::path path = dir / "taken.obj";
    fs::create_directory(path);
    const std::string message = input_error_of([&] { write_mesh(tagged_box(), path); });
    CHECK_THAT(message, Catch::Contains(path.string()) && Catch::Contains("is a directory"));
  }
  SECTION("empty or invalid mesh") {
    const fs::path path = dir / "out.glb";
    CHECK_THAT(input_error_of([&] { write_mesh(Mesh{}, path); }), Catch::Contains("without triangles"));
    Mesh bad = tagged_box();
    bad.triangles[3][1] = 99;
    CHECK_THAT(input_error_of([&] { write_mesh(bad, path); }), Catch::Contains(path.string()) && Catch::Contains("invalid mesh"));
    bad = tagged_box();
    bad.vertices_B[0].x() = 1e300;
    CHECK_THAT(input_error_of([&] { write_mesh(bad, path); }), Catch::Contains("float32 range"));
  }
  const std::vector<fs::path> left(fs::directory_iterator(dir.path()), fs::directory_iterator{});
  CAPTURE(left);
  CHECK(std::all_of(left.begin(), left.end(), [](const fs::path& p) { return fs::is_directory(p); }));
}
