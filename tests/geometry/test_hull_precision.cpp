// The hull cull on meshes read from files (issue 14): the coordinates' rounding recognised
// from their values, the cull of a mesh written and re-read in every format against the
// in-memory mesh's and against casting every ray, and the caps that keep it safe whatever
// the rounding looks like.
#include "capsule/common/angles.hpp"
#include "capsule/geometry/convex_hull.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "capsule/geometry/mesh_io.hpp"
#include "capsule/geometry/ray_scene.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/geometry/transform.hpp"
#include "simple_meshes.hpp"
#include "../support/mesh_text.hpp"
#include "../support/run_program.hpp"

using capsule::kDeg;
namespace fs = std::filesystem;
using namespace capsule::geometry;
using capsule::LengthUnit;
using Kind = CoordinatePrecision::Kind;

namespace {


/// A fresh folder under the system temporary folder, removed with its contents at scope end.
struct TempDir : capsule::test::ScratchDir {
  TempDir() : ScratchDir("hull_precision") {}
};

/// How a mesh reaches the reader: write_mesh in a format, or text printed by another tool.
struct FileFormat {
  std::string name;
  std::string file;               ///< file name, its extension the format
  const char* printf_format;      ///< nullptr: write_mesh
};

const std::vector<FileFormat>& file_formats() {
  static const std::vector<FileFormat> formats = {
      {"STL (binary)", "m.stl", nullptr},
      {"OBJ", "m.obj", nullptr},
      {"PLY (binary)", "m.ply", nullptr},
      {"GLB", "m.glb", nullptr},
      {"ASCII STL, %.9g (every float digit)", "a9.stl", "%.9g"},
      {"ASCII STL, %e (7 digits, as CAD tools write it)", "ae.stl", "%e"},
      {"OBJ, %.6f (6 decimals, as Blender writes it)", "f6.obj", "%.6f"},
  };
  return formats;
}

Mesh write_and_read(const Mesh& mesh, const TempDir& dir, const FileFormat& format) {
  const fs::path path = dir / format.file;
  if (format.printf_format) capsule::test::write_text_mesh(mesh, path, format.printf_format);
  else write_mesh(mesh, path);
  return read_mesh(path);
}

Eigen::Vector3d centroid(const Mesh& m, std::size_t f) { return (m.corner(f, 0) + m.corner(f, 1) + m.corner(f, 2)) / 3.0; }

// Matching a re-read triangle to the original: rounding moves a centroid by at most a few
// 1e-7 m here (5e-7 m for 7-digit text), distinct centroids of these meshes are millimetres
// apart; the nearest within 1e-5 m is the same triangle.
constexpr double kMatchDistanceM = 1e-5;

/// For each triangle of `other`, the index of the triangle of `ref` with the nearest
/// centroid (within kMatchDistanceM; otherwise ref.num_triangles()).
std::vector<std::size_t> match_triangles(const Mesh& ref, const Mesh& other) {
  const auto centroids = [](const Mesh& m) {
    std::vector<Eigen::Vector3d> c(m.num_triangles());
    for (std::size_t f = 0; f < c.size(); ++f) c[f] = centroid(m, f);
    return c;
  };
  return capsule::test::nearest_points(centroids(ref), centroids(other), kMatchDistanceM);
}

std::size_t count_ones(const std::vector<std::uint8_t>& v) { return static_cast<std::size_t>(std::count(v.begin(), v.end(), 1)); }

/// x rounded to float32. Through a volatile: GCC 12 -O2/-O3 compiles adjacent
/// `a[i] = double(float(a[i]))` to nothing (its SLP vectorizer), which this test hit.
double to_float(double x) {
  volatile float f = static_cast<float>(x);
  return f;
}

/// The mesh as float32 values in `unit_m`, multiplied back in double (what read_mesh
/// gives for a file in that unit).
Mesh rounded_to_float(Mesh m, double unit_m = 1.0) {
  for (Eigen::Vector3d& v : m.vertices_B)
    for (int k = 0; k < 3; ++k) v[k] = to_float(v[k] / unit_m) * unit_m;
  return m;
}

}  // namespace

TEST_CASE("hull precision: the coordinates' rounding is recognised from their values", "[convex_hull][precision]") {
  const Mesh gemini = generate_shape("gemini", {}, Resolution{48, 0.0});
  // Its largest coordinate is the tail station, 3.35 m (docs/shapes.md): decimal exponent 0.
  const double largest = bounds(gemini).min_B.cwiseAbs().maxCoeff();
  REQUIRE(largest == Approx(3.35));

  const CoordinatePrecision exact = coordinate_precision(gemini);
  CHECK(exact.kind == Kind::exact);
  CHECK(exact.bound_m(largest) == 0.0);

  // Float32 values, plain and times each length unit read_mesh scales by.
  for (const double unit : {1.0, 0.001, 0.01, 0.0254, 0.3048}) {
    CAPTURE(unit);
    const CoordinatePrecision p = coordinate_precision(rounded_to_float(gemini, unit));
    CHECK(p.kind == Kind::float32);
    CHECK(p.unit_m == unit);
    CHECK(p.relative == std::ldexp(1.0, -22));  // half an ulp of storage plus one of parsing
    CHECK(p.absolute_m == 0.0);
  }
  // One coordinate that is no float makes the whole mesh doubles.
  Mesh mixed = rounded_to_float(gemini);
  mixed.vertices_B[7].y() += 1e-12;
  CHECK(coordinate_precision(mixed).kind == Kind::exact);

  // What the files give back: float32 from write_mesh's formats and a 9-digit text; the
  // digits of a text printed with fewer (half a unit of the last digit at 3.35 m, by hand).
  TempDir dir;
  struct Expected {
    Kind kind;
    int digits;
    double absolute_m;
  };
  const std::vector<Expected> expected = {
      {Kind::float32, 0, 0.0}, {Kind::float32, 0, 0.0}, {Kind::float32, 0, 0.0}, {Kind::float32, 0, 0.0},
      {Kind::float32, 0, 0.0},
      {Kind::decimal, 7, 0.5e-6},  // "%e": d.dddddd, 7 digits
      {Kind::decimal, 7, 0.5e-6},  // "%.6f" on 3.35: 3.350000, 7 digits
  };
  REQUIRE(expected.size() == file_formats().size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    CAPTURE(file_formats()[i].name);
    const CoordinatePrecision p = coordinate_precision(write_and_read(gemini, dir, file_formats()[i]));
    CHECK(p.kind == expected[i].kind);
    CHECK(p.digits == expected[i].digits);
    CHECK(p.absolute_m == Approx(expected[i].absolute_m).margin(1e-20));
    CHECK(p.bound_m(-2.0) == Approx(2.0 * p.relative + p.absolute_m));
  }
  // Coarser text: "%.4f" has 5 digits on 3.35 (half a unit 5e-5 m), "%g" 6 (5e-6 m).
  for (const auto& [format, digits, absolute] : {std::tuple{"%.4f", 5, 0.5e-4}, std::tuple{"%g", 6, 0.5e-5}}) {
    CAPTURE(format);
    const fs::path path = dir / "coarse.obj";
    capsule::test::write_text_mesh(gemini, path, format);
    const CoordinatePrecision p = coordinate_precision(read_mesh(path));
    CHECK(p.kind == Kind::decimal);
    CHECK(p.digits == digits);
    CHECK(p.absolute_m == Approx(absolute));
  }
  // A file in millimetres read with --units mm.
  Mesh in_mm = gemini;
  for (Eigen::Vector3d& v : in_mm.vertices_B) v *= 1000.0;
  write_mesh(in_mm, dir / "mm.stl");
  const CoordinatePrecision mm = coordinate_precision(read_mesh(dir / "mm.stl", ReadOptions{LengthUnit::mm, false}));
  CHECK(mm.kind == Kind::float32);
  CHECK(mm.unit_m == 0.001);
  // The hull keeps what it detected.
  CHECK(ConvexHull(rounded_to_float(gemini)).precision().kind == Kind::float32);
  CHECK(ConvexHull(gemini).precision().kind == Kind::exact);
}

TEST_CASE("hull precision: meshes read from files cull like the in-memory mesh", "[convex_hull][precision]") {
  // Convex bodies, each with the lever arm that defeated a double-sized tolerance: a long
  // cone generator (gemini), a flat base (sphere-cone), a long cylinder with flat ends
  // (disc 0.1 m x 3 m), and a tangent rear cap (apollo). Every panel's plane supports a
  // convex body: the reference is geometry, all ones.
  struct Body {
    std::string name;
    Mesh mesh;
  };
  std::vector<Body> convex;
  for (const int segments : {48, 160}) {
    const Resolution res{segments, 0.0};
    // (Names by +=: GCC 12 warns falsely, -Wrestrict, on "literal" + std::string.)
    const auto named = [&](std::string base) {
      base += '/';
      base += std::to_string(segments);
      return base;
    };
    convex.push_back({named("gemini"), generate_shape("gemini", {}, res)});
    convex.push_back({named("sphere-cone"), generate_shape("sphere-cone", {}, res)});
    convex.push_back({named("long cylinder"), generate_shape("disc", {{"radius", 0.1}, {"thickness", 3.0}}, res)});
  }
  convex.push_back({"apollo/96", generate_shape("apollo", {}, Resolution{96, 0.0})});
  TempDir dir;
  for (const auto& [name, mesh] : convex) {
    const ConvexHull memory_hull(mesh);
    REQUIRE(count_ones(memory_hull.supporting_triangles(mesh)) == mesh.num_triangles());
    for (const FileFormat& format : file_formats()) {
      CAPTURE(name, format.name);
      const Mesh read = write_and_read(mesh, dir, format);
      const ConvexHull hull(read);
      REQUIRE(read.num_triangles() == mesh.num_triangles());
      CHECK(count_ones(hull.supporting_triangles(read)) == read.num_triangles());
    }
  }
  // What went wrong before: on the re-read Gemini the plain test at the old tolerance (1e-9
  // of the diagonal) leaves most panels to rays.
  {
    const Mesh read = write_and_read(convex[3].mesh, dir, file_formats()[0]);  // gemini/160, STL
    const double diagonal = (bounds(read).max_B - bounds(read).min_B).norm();
    const std::size_t plain = count_ones(ConvexHull(read).supporting_triangles(read, 1e-9 * diagonal));
    CAPTURE(plain, read.num_triangles());
    CHECK(plain < read.num_triangles() / 2);
  }

  // The concave gemini-stepped: the re-read mesh culls exactly the in-memory mesh's panels
  // (that mask is checked against casting every ray in test_ray_scene.cpp).
  for (const int segments : {48, 160}) {
    const Mesh mesh = generate_shape("gemini-stepped", {}, Resolution{segments, 0.0});
    const std::vector<std::uint8_t> reference = ConvexHull(mesh).supporting_triangles(mesh);
    for (const FileFormat& format : file_formats()) {
      CAPTURE(segments, format.name);
      const Mesh read = write_and_read(mesh, dir, format);
      const std::vector<std::uint8_t> culled = ConvexHull(read).supporting_triangles(read);
      const std::vector<std::size_t> match = match_triangles(mesh, read);
      std::size_t differ = 0, unmatched = 0;
      for (std::size_t f = 0; f < read.num_triangles(); ++f) {
        if (match[f] >= mesh.num_triangles()) ++unmatched;
        else differ += culled[f] != reference[match[f]];
      }
      CHECK(unmatched == 0);
      CHECK(differ == 0);
      CHECK(count_ones(culled) == count_ones(reference));
    }
  }
}

TEST_CASE("hull precision: culled panels of re-read meshes are never shadowed (against casting every ray)",
          "[convex_hull][precision]") {
  // The safety claim of convex_hull.hpp on rounded coordinates: a culled panel's rays (from
  // its centroid and four sub-sample points, lifted by the ray offset) are unobstructed at
  // every incidence whose sine is at least the tilt cap. Includes a body 40 m from the
  // origin, whose rounding (1e-5 m) is beyond the lift cap: fewer panels culled, none wrongly.
  struct Body {
    std::string name;
    Mesh mesh;
  };
  RigidTransform far = RigidTransform::Identity();
  far.translate(Eigen::Vector3d(-40.0, 3.0, 0.0));
  const std::vector<Body> bodies = {
      {"gemini-stepped", generate_shape("gemini-stepped", {}, Resolution{32, 0.0})},
      {"apollo", generate_shape("apollo", {}, Resolution{32, 0.0})},
      {"gemini-stepped 40 m away", transformed(generate_shape("gemini-stepped", {}, Resolution{32, 0.0}), far)},
  };
  std::vector<std::pair<double, double>> attitudes;
  for (double a = 0.0; a <= 180.0; a += 10.0)
    for (double b : {0.0, 15.0}) attitudes.emplace_back(a * kDeg, b * kDeg);
  TempDir dir;
  for (const auto& [name, mesh] : bodies) {
    for (const FileFormat& format : {file_formats()[0], file_formats()[5]}) {  // binary STL, %e text
      CAPTURE(name, format.name);
      const Mesh read = write_and_read(mesh, dir, format);
      const ConvexHull hull(read);
      const RayScene scene(read);
      const double offset = scene.ray_offset_m();
      const std::vector<std::uint8_t> culled = hull.supporting_triangles(read);
      std::size_t checked = 0;
      for (const auto& [alpha, beta] : attitudes) {
        const Eigen::Vector3d v = velocity_direction_B(alpha, beta);
        for (std::size_t f = 0; f < read.num_triangles(); ++f) {
          if (!culled[f]) continue;
          const Eigen::Vector3d n = read.doubled_area_normal(f).normalized();
          if (!(n.dot(v) >= kMaxCullTiltRad)) continue;  // within the tilt cap of grazing: see the header
          ++checked;
          for (const auto& [b0, b1] : {std::pair{1.0 / 3, 1.0 / 3}, std::pair{0.8, 0.1}, std::pair{0.1, 0.8},
                                       std::pair{0.1, 0.1}, std::pair{0.45, 0.45}}) {
            const Eigen::Vector3d p = b0 * read.corner(f, 0) + b1 * read.corner(f, 1) + (1.0 - b0 - b1) * read.corner(f, 2);
            CAPTURE(alpha / kDeg, beta / kDeg, f, b0, b1);
            CHECK_FALSE(scene.occluded(p + offset * n, v, offset));
          }
        }
      }
      CHECK(checked > 0);
      if (name == "apollo") CHECK(count_ones(culled) == read.num_triangles());  // convex: the whole body
    }
  }
}

TEST_CASE("hull precision: the caps hold whatever the coordinates look like", "[convex_hull][precision]") {
  // Grid coordinates look like two-digit decimals (1.5: a rounding of 0.05 m); the caps (lift
  // 2.5e-6 of the diagonal, tilt moving a panel's corners by as much) still see a recess.
  // box_with_recess: the notch's floor and inner walls (side quads 3, 4, 5: triangles
  // 18..23, by inspection) have body in front of them, every other panel supports it.
  const Mesh recess = capsule::test::box_with_recess();
  const ConvexHull hull(recess);
  CHECK(hull.precision().kind == Kind::decimal);
  CHECK(hull.precision().digits == 2);
  const std::vector<std::uint8_t> r = hull.supporting_triangles(recess);
  for (std::size_t f = 0; f < r.size(); ++f) {
    CAPTURE(f);
    CHECK(r[f] == ((f >= 18 && f <= 23) ? 0 : 1));
  }

  // A step 1e-4 m high on top of a unit cube (float coordinates, 5 digits: 1.0001): the
  // cube's top, which the step rises above from 0.23 m of its centroids on, keeps its
  // rays (so do the step's bottom, inside the cube, and its inner side); everything else
  // is coplanar with a hull facet. By inspection: triangles 2 and 3 are the cube's top
  // (box(): quad {4, 5, 7, 6}), 12 + 0/1 the step's bottom, 12 + 8/9 its side x = 0.9.
  Mesh step = capsule::test::box(1.0, 1.0, 1.0);
  append(step, capsule::test::box(0.1, 1.0, 1e-4, Eigen::Vector3d(0.9, 0.0, 1.0)));
  step = rounded_to_float(step);
  const ConvexHull step_hull(step);
  CHECK(step_hull.precision().kind == Kind::decimal);
  const std::vector<std::uint8_t> s = step_hull.supporting_triangles(step);
  for (std::size_t f = 0; f < s.size(); ++f) {
    CAPTURE(f);
    const bool in_front = f == 2 || f == 3 || f == 12 || f == 13 || f == 20 || f == 21;
    CHECK(s[f] == (in_front ? 0 : 1));
  }
  // An explicit tolerance is the plain test: the recess's floor is 1 m below the rim.
  CHECK(count_ones(hull.supporting_triangles(recess, 0.99)) == r.size() - 6);
}
