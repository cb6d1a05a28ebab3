#include "capsule/common/angles.hpp"
#include "capsule/geometry/mesh_check.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <sstream>

#include <catch2/catch.hpp>

#include "capsule/common/error.hpp"
#include "expected_check.hpp"
#include "simple_meshes.hpp"

namespace {

using capsule::geometry::check_mesh;
using capsule::geometry::Mesh;
using capsule::geometry::MeshCheck;
using capsule::geometry::Part;
using capsule::geometry::repair_mesh;
using capsule::geometry::RepairReport;
using capsule::geometry::Triangle;
using capsule::test::check_expected;
using capsule::test::require_clean_solid;

// Signed volume of a few thousand unit-size tetrahedra: round-off ~ n * eps ~ 1e-13.
constexpr double kVolumeRelTol = 1e-12;
using capsule::kPi;

/// Unit icosahedron subdivided `levels` times, vertices projected on the unit sphere:
/// 20 * 4^levels outward triangles, closed, one part.
Mesh icosphere(int levels) {
  Mesh m;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  for (const auto& v : {Eigen::Vector3d(-1, t, 0), Eigen::Vector3d(1, t, 0), Eigen::Vector3d(-1, -t, 0),
                        Eigen::Vector3d(1, -t, 0), Eigen::Vector3d(0, -1, t), Eigen::Vector3d(0, 1, t),
                        Eigen::Vector3d(0, -1, -t), Eigen::Vector3d(0, 1, -t), Eigen::Vector3d(t, 0, -1),
                        Eigen::Vector3d(t, 0, 1), Eigen::Vector3d(-t, 0, -1), Eigen::Vector3d(-t, 0, 1)})
    m.vertices_B.push_back(v.normalized());
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = midpoint.try_emplace({key.first, key.second}, std::uint32_t(m.vertices_B.size()));
      if (inserted) m.vertices_B.push_back((m.vertices_B[a] + m.vertices_B[b]).normalized());
      return it->second;
    };
    std::vector<Triangle> finer;
    for (const Triangle& f : m.triangles) {
      const std::uint32_t ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      finer.insert(finer.end(), {Triangle{f[0], ab, ca}, Triangle{f[1], bc, ab}, Triangle{f[2], ca, bc},
                                 Triangle{ab, bc, ca}});
    }
    m.triangles = std::move(finer);
  }
  m.parts.assign(m.triangles.size(), Part::other);
  return m;
}

/// Smallest distance from the origin to a triangle's plane: the polyhedron contains the
/// ball of that radius.
double inscribed_radius(const Mesh& m) {
  double r = 1.0;
  for (std::size_t f = 0; f < m.num_triangles(); ++f)
    r = std::min(r, m.doubled_area_normal(f).normalized().dot(m.corner(f, 0)));
  return r;
}

Triangle flipped(const Triangle& t) { return {t[0], t[2], t[1]}; }

Mesh inverted(Mesh m) {
  for (Triangle& t : m.triangles) t = flipped(t);
  return m;
}

Mesh without_triangle(Mesh m, std::size_t f) {
  m.triangles.erase(m.triangles.begin() + static_cast<std::ptrdiff_t>(f));
  m.parts.erase(m.parts.begin() + static_cast<std::ptrdiff_t>(f));
  return m;
}

std::uint32_t add_vertex(Mesh& m, const Eigen::Vector3d& v) {
  m.vertices_B.push_back(v);
  return static_cast<std::uint32_t>(m.vertices_B.size() - 1);
}

void add_triangle(Mesh& m, const Triangle& t, Part part = Part::other) {
  m.triangles.push_back(t);
  m.parts.push_back(part);
}

/// `b` appended to `a`, with b's vertex i welded onto a's vertex weld[i] where given.
Mesh welded(const Mesh& a, const Mesh& b, const std::map<std::uint32_t, std::uint32_t>& weld) {
  Mesh m = a;
  std::vector<std::uint32_t> index(b.num_vertices());
  for (std::uint32_t i = 0; i < b.num_vertices(); ++i) {
    auto it = weld.find(i);
    index[i] = it != weld.end() ? it->second : add_vertex(m, b.vertices_B[i]);
  }
  for (std::size_t f = 0; f < b.num_triangles(); ++f) {
    const Triangle& t = b.triangles[f];
    add_triangle(m, {index[t[0]], index[t[1]], index[t[2]]}, b.parts[f]);
  }
  return m;
}

/// The unit box with edge 0-1 split at its midpoint m on one side: triangle (0,3,1) becomes
/// (0,3,m) and (m,3,1), and the zero-area triangle (0,m,1) seals the T-junction. Closed,
/// manifold, consistently oriented; triangle 12 is the degenerate one.
Mesh box_with_sealing_sliver() {
  Mesh m = capsule::test::box();
  const auto split = std::find(m.triangles.begin(), m.triangles.end(), Triangle{0, 3, 1});
  REQUIRE(split != m.triangles.end());
  const std::uint32_t mid = add_vertex(m, Eigen::Vector3d(0.5, 0, 0));
  *split = {0, 3, mid};
  add_triangle(m, {mid, 3, 1});
  add_triangle(m, {0, mid, 1});
  return m;
}

std::array<std::uint32_t, 3> sorted(Triangle t) {
  std::sort(t.begin(), t.end());
  return t;
}

// repair_mesh's mesh and its report.
struct Repaired {
  Mesh mesh;
  RepairReport report;
};
Repaired repair(const Mesh& m) {
  Repaired r;
  r.mesh = repair_mesh(m, &r.report);
  return r;
}

bool contains_note(const RepairReport& report, const std::string& word) {
  return std::any_of(report.notes.begin(), report.notes.end(),
                     [&](const std::string& n) { return n.find(word) != std::string::npos; });
}

}  // namespace

TEST_CASE("mesh_check: clean closed meshes are valid solids with their exact volume") {
  SECTION("box") {
    const double a = 1.0, b = 2.0, c = 3.0;
    const Mesh m = capsule::test::box(a, b, c, Eigen::Vector3d(-0.5, 0.25, 4.0));
    const MeshCheck check = check_mesh(m);
    CAPTURE(check);
    require_clean_solid(check);
    check_expected(check, {.triangles = 12, .vertices = 8});
    CHECK(check.signed_volume_m3 == Approx(a * b * c).epsilon(kVolumeRelTol));
  }
  SECTION("tetrahedron") {
    const MeshCheck check = check_mesh(capsule::test::tetrahedron());
    CAPTURE(check);
    require_clean_solid(check);
    CHECK(check.signed_volume_m3 == Approx(1.0 / 6.0).epsilon(kVolumeRelTol));
  }
  SECTION("icosphere") {
    const int levels = GENERATE(0, 1, 3);
    CAPTURE(levels);
    const Mesh m = icosphere(levels);
    const MeshCheck check = check_mesh(m);
    CAPTURE(check);
    require_clean_solid(check);
    const std::size_t expected_triangles = std::size_t{20} << (2 * levels);
    CHECK(check.triangles == expected_triangles);
    // The polyhedron lies between its inscribed ball and the unit ball.
    const double ball = 4.0 / 3.0 * kPi;
    CHECK(check.signed_volume_m3 < ball);
    CHECK(check.signed_volume_m3 > ball * std::pow(inscribed_radius(m), 3));
  }
}

TEST_CASE("mesh_check: an empty mesh has all counts zero and is not a valid solid") {
  const MeshCheck check = check_mesh(Mesh{});
  CAPTURE(check);
  check_expected(check, {.triangles = 0, .vertices = 0, .boundary_edges = 0, .self_intersections = 0,
                         .connected_components = 0, .outward_oriented = false, .valid_solid = false});
  CHECK(check.signed_volume_m3 == 0.0);
}

TEST_CASE("mesh_check: unusable arrays are reported, not thrown") {
  Mesh m = capsule::test::box();
  SECTION("index out of range") { m.triangles[4][1] = 99; }
  SECTION("non-finite coordinate") { m.vertices_B[2].y() = std::nan(""); }
  SECTION("part tags missing") { m.parts.pop_back(); }
  MeshCheck check;
  REQUIRE_NOTHROW(check = check_mesh(m));
  CAPTURE(check);
  check_expected(check, {.usable_arrays = false, .closed = false, .valid_solid = false});
  CHECK_THROWS_AS(repair_mesh(m), capsule::InputError);
}

TEST_CASE("mesh_check: a missing triangle is a hole of three boundary edges") {
  const bool sphere = GENERATE(false, true);
  const Mesh closed = sphere ? icosphere(2) : capsule::test::box();
  const std::size_t f = GENERATE(0u, 5u, 11u);
  CAPTURE(sphere, f);
  const MeshCheck check = check_mesh(without_triangle(closed, f));
  CAPTURE(check);
  check_expected(check, {.boundary_edges = 3, .self_intersections = 0, .closed = false, .manifold = true,
                         .consistently_oriented = true, .outward_oriented = false, .valid_solid = false});
}

TEST_CASE("mesh_check: a flipped face gives three inconsistent edges") {
  const bool sphere = GENERATE(false, true);
  Mesh m = sphere ? icosphere(2) : capsule::test::box();
  const std::size_t f = GENERATE(0u, 7u, 11u);
  CAPTURE(sphere, f);
  m.triangles[f] = flipped(m.triangles[f]);
  const MeshCheck check = check_mesh(m);
  CAPTURE(check);
  check_expected(check, {.inconsistent_edges = 3, .self_intersections = 0, .closed = true, .manifold = true,
                         .consistently_oriented = false, .outward_oriented = false, .valid_solid = false});
}

TEST_CASE("mesh_check: an inverted mesh is consistent but not outward") {
  const Mesh box = capsule::test::box(2.0, 1.0, 0.5);
  const MeshCheck check = check_mesh(inverted(box));
  CAPTURE(check);
  check_expected(check, {.inward_components = 1, .closed = true, .manifold = true, .consistently_oriented = true,
                         .outward_oriented = false, .valid_solid = false});
  CHECK(check.signed_volume_m3 == Approx(-1.0).epsilon(kVolumeRelTol));

  SECTION("a small inverted box beside a large outward one: total volume positive, one component inward") {
    Mesh two = capsule::test::box(3.0, 3.0, 3.0);
    capsule::geometry::append(two, inverted(capsule::test::box(1.0, 1.0, 1.0, Eigen::Vector3d(5, 0, 0))));
    const MeshCheck two_check = check_mesh(two);
    CAPTURE(two_check);
    check_expected(two_check, {.connected_components = 2, .inward_components = 1, .outward_oriented = false});
    CHECK(two_check.signed_volume_m3 == Approx(26.0).epsilon(kVolumeRelTol));
  }
}

TEST_CASE("mesh_check: a duplicated face is counted once, in either winding") {
  Mesh m = capsule::test::box();
  const bool reversed = GENERATE(false, true);
  CAPTURE(reversed);
  add_triangle(m, reversed ? flipped(m.triangles[3]) : m.triangles[3]);
  const MeshCheck check = check_mesh(m);
  CAPTURE(check);
  check_expected(check, {.non_manifold_edges = 3, .degenerate_faces = 0, .duplicate_faces = 1, .self_intersections = 0,
                         .valid_solid = false});
}

TEST_CASE("mesh_check: non-manifold edges and vertices") {
  SECTION("a fin on a box edge") {
    Mesh m = capsule::test::box();
    const std::uint32_t tip = add_vertex(m, Eigen::Vector3d(0.5, -1.0, -1.0));
    add_triangle(m, {0, 1, tip});
    const MeshCheck check = check_mesh(m);
    CAPTURE(check);
    check_expected(check, {.boundary_edges = 2, .non_manifold_edges = 1, .non_manifold_vertices = 0,
                           .self_intersections = 0, .manifold = false, .valid_solid = false});
  }
  SECTION("two boxes sharing an edge") {
    // Box B = [1,2] x [1,2] x [0,1]; its corners 0 = (1,1,0) and 4 = (1,1,1) are A's 3 and 7.
    const Mesh m = welded(capsule::test::box(), capsule::test::box(1, 1, 1, Eigen::Vector3d(1, 1, 0)), {{0, 3}, {4, 7}});
    const MeshCheck check = check_mesh(m);
    CAPTURE(check);
    check_expected(check, {.boundary_edges = 0, .non_manifold_edges = 1, .non_manifold_vertices = 0,
                           .inconsistent_edges = 0, .self_intersections = 0, .connected_components = 2,
                           .self_intersections_checked = true, .manifold = false, .valid_solid = false});
    CHECK(check.signed_volume_m3 == Approx(2.0).epsilon(kVolumeRelTol));
  }
  SECTION("two boxes sharing a corner") {
    // Box B = [1,2]^3; its corner 0 = (1,1,1) is A's 7.
    const Mesh m = welded(capsule::test::box(), capsule::test::box(1, 1, 1, Eigen::Vector3d(1, 1, 1)), {{0, 7}});
    const MeshCheck check = check_mesh(m);
    CAPTURE(check);
    check_expected(check, {.boundary_edges = 0, .non_manifold_edges = 0, .non_manifold_vertices = 1,
                           .self_intersections = 0, .connected_components = 2, .manifold = false,
                           .valid_solid = false});
  }
}

TEST_CASE("mesh_check: degenerate triangles") {
  Mesh m = capsule::test::box();
  SECTION("a repeated vertex index uses no edge") {
    add_triangle(m, {2, 2, 6});
    const MeshCheck check = check_mesh(m);
    CAPTURE(check);
    check_expected(check, {.boundary_edges = 0, .non_manifold_edges = 0, .degenerate_faces = 1, .duplicate_faces = 0,
                           .valid_solid = false});
  }
  SECTION("collinear corners, hung on a box edge") {
    const std::uint32_t mid = add_vertex(m, Eigen::Vector3d(0.5, 0, 0));
    add_triangle(m, {0, 1, mid});
    const MeshCheck check = check_mesh(m);
    CAPTURE(check);
    check_expected(check, {.boundary_edges = 2, .non_manifold_edges = 1, .degenerate_faces = 1,
                           .self_intersections = 0});
  }
  SECTION("two coincident corners") {
    const std::uint32_t twin = add_vertex(m, m.vertices_B[5]);
    add_triangle(m, {5, twin, 6});
    const MeshCheck check = check_mesh(m);
    CAPTURE(check);
    CHECK(check.degenerate_faces == 1);
  }
  SECTION("a zero-area triangle sealing a T-junction") {
    const MeshCheck check = check_mesh(box_with_sealing_sliver());
    CAPTURE(check);
    check_expected(check, {.degenerate_faces = 1, .closed = true, .manifold = true, .consistently_oriented = true,
                           .outward_oriented = true});
    // With the sliver left out of the test, the T-junction vertex m touches triangle
    // (0,1,5) inside its edge 0-1: both triangles at m, (0,3,m) and (m,3,1), meet it there.
    check_expected(check, {.self_intersections = 2, .valid_solid = false});
  }
}

TEST_CASE("mesh_check: self-intersections are found") {
  SECTION("two overlapping boxes as one mesh") {
    Mesh m = capsule::test::box();
    capsule::geometry::append(m, capsule::test::box(1, 1, 1, Eigen::Vector3d(0.5, 0.5, 0.5)));
    const MeshCheck check = check_mesh(m);
    CAPTURE(check);
    check_expected(check, {.connected_components = 2, .self_intersections_checked = true, .closed = true,
                           .manifold = true, .consistently_oriented = true, .valid_solid = false});
    CHECK(check.self_intersections > 0);
  }
  SECTION("a vertex pushed through the opposite side of a sphere") {
    Mesh m = icosphere(2);
    m.vertices_B[0] = -1.5 * m.vertices_B[0];
    const MeshCheck check = check_mesh(m);
    CAPTURE(check);
    check_expected(check, {.closed = true, .manifold = true, .valid_solid = false});
    CHECK(check.self_intersections > 0);
  }
  SECTION("two neighbours folded onto each other in one plane (CGAL's rule)") {
    Mesh m;
    m.vertices_B = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.4, 0.5, 0}};
    add_triangle(m, {0, 1, 2});
    add_triangle(m, {1, 0, 3});
    const MeshCheck check = check_mesh(m);
    CAPTURE(check);
    check_expected(check, {.inconsistent_edges = 0, .self_intersections = 1});
  }
  SECTION("neighbours across a non-manifold edge, folded onto each other") {
    // A fin lying in the box's bottom face z = 0, on the edge 0-1: it overlaps the bottom
    // triangles, a case the surface CGAL builds would otherwise have cut apart.
    Mesh m = capsule::test::box();
    const std::uint32_t tip = add_vertex(m, Eigen::Vector3d(0.5, 0.3, 0.0));
    add_triangle(m, {0, 1, tip});
    const MeshCheck check = check_mesh(m);
    CAPTURE(check);
    CHECK(check.non_manifold_edges == 1);
    CHECK(check.self_intersections > 0);
  }
}

TEST_CASE("mesh_check: repair flips a wrongly wound face back") {
  const bool sphere = GENERATE(false, true);
  const Mesh original = sphere ? icosphere(2) : capsule::test::box();
  const std::size_t f = GENERATE(0u, 4u, 11u);
  CAPTURE(sphere, f);
  Mesh m = original;
  m.triangles[f] = flipped(m.triangles[f]);
  const auto [repaired, report] = repair(m);
  CAPTURE(report);
  CHECK(report.reoriented_faces == 1);
  CHECK(report.orientation_fixed_outward);
  CHECK(report.removed_degenerate_faces == 0);
  CHECK(report.removed_duplicate_faces == 0);
  CHECK(report.notes.empty());
  CHECK(repaired.triangles == original.triangles);
  const MeshCheck check = check_mesh(repaired);
  CAPTURE(check);
  CHECK(check.valid_solid());
}

TEST_CASE("mesh_check: repair turns an inverted mesh outward") {
  SECTION("one box") {
    const Mesh original = capsule::test::box(1.0, 2.0, 3.0);
    const auto [repaired, report] = repair(inverted(original));
    CAPTURE(report);
    CHECK(report.reoriented_faces == 12);
    CHECK(report.orientation_fixed_outward);
    CHECK(repaired.triangles == original.triangles);
    CHECK(check_mesh(repaired).valid_solid());
  }
  SECTION("a sphere and an inverted box beside it") {
    Mesh m = icosphere(1);
    capsule::geometry::append(m, inverted(capsule::test::box(1, 1, 1, Eigen::Vector3d(3, 0, 0))));
    const auto [repaired, report] = repair(m);
    CAPTURE(report);
    CHECK(report.reoriented_faces == 12);
    const MeshCheck check = check_mesh(repaired);
    CAPTURE(check);
    check_expected(check, {.inward_components = 0, .outward_oriented = true});
  }
}

TEST_CASE("mesh_check: repair removes degenerate and duplicate faces") {
  const Mesh original = capsule::test::box();
  Mesh m = original;
  add_triangle(m, m.triangles[3]);
  add_triangle(m, flipped(m.triangles[5]));
  add_triangle(m, {2, 2, 6});
  const std::uint32_t mid = add_vertex(m, Eigen::Vector3d(0.5, 0, 0));
  add_triangle(m, {0, 1, mid});
  const MeshCheck before = check_mesh(m);
  CAPTURE(before);
  check_expected(before, {.degenerate_faces = 2, .duplicate_faces = 2});

  const auto [repaired, report] = repair(m);
  CAPTURE(report);
  CHECK(report.removed_degenerate_faces == 2);
  CHECK(report.removed_duplicate_faces == 2);
  CHECK(report.kept_degenerate_faces == 0);
  CHECK(report.reoriented_faces == 0);
  CHECK(report.notes.empty());
  CHECK(repaired.triangles == original.triangles);
  CHECK(repaired.vertices_B.size() == m.vertices_B.size());
  CHECK(check_mesh(repaired).valid_solid());
}

TEST_CASE("mesh_check: repair keeps a degenerate face that seals the surface") {
  const Mesh m = box_with_sealing_sliver();
  const auto [repaired, report] = repair(m);
  CAPTURE(report);
  CHECK(report.removed_degenerate_faces == 0);
  CHECK(report.kept_degenerate_faces == 1);
  CHECK(contains_note(report, "degenerate"));
  CHECK(repaired.triangles == m.triangles);
  CHECK(check_mesh(repaired).closed());
}

TEST_CASE("mesh_check: repair keeps part tags with their triangles") {
  Mesh m = icosphere(1);
  for (std::size_t f = 0; f < m.num_triangles(); ++f)
    m.parts[f] = capsule::geometry::kAllParts[f % capsule::geometry::kAllParts.size()];
  std::map<std::array<std::uint32_t, 3>, Part> part_of;
  for (std::size_t f = 0; f < m.num_triangles(); ++f) part_of[sorted(m.triangles[f])] = m.parts[f];
  for (std::size_t f : {0u, 9u, 33u}) m.triangles[f] = flipped(m.triangles[f]);
  const std::size_t n = m.num_triangles();
  add_triangle(m, m.triangles[17], Part::base);  // a later copy with another tag: removed
  add_triangle(m, {4, 4, 7}, Part::heat_shield);
  m.triangles.insert(m.triangles.begin() + 5, Triangle{1, 1, 2});
  m.parts.insert(m.parts.begin() + 5, Part::shoulder);

  const auto [repaired, report] = repair(m);
  CAPTURE(report);
  CHECK(report.reoriented_faces == 3);
  CHECK(report.removed_duplicate_faces == 1);
  CHECK(report.removed_degenerate_faces == 2);
  REQUIRE(repaired.num_triangles() == n);
  REQUIRE(repaired.parts.size() == n);
  for (std::size_t f = 0; f < n; ++f) {
    CAPTURE(f);
    const auto key = sorted(repaired.triangles[f]);
    REQUIRE(part_of.count(key) == 1);
    CHECK(repaired.parts[f] == part_of[key]);
  }
  const Mesh reference = icosphere(1);
  CHECK(repaired.triangles == reference.triangles);
  CHECK(check_mesh(repaired).valid_solid());
}

TEST_CASE("mesh_check: repair leaves a hole open and says so") {
  Mesh m = without_triangle(icosphere(2), 7);
  const bool with_flip = GENERATE(false, true);
  CAPTURE(with_flip);
  if (with_flip) m.triangles[20] = flipped(m.triangles[20]);
  const auto [repaired, report] = repair(m);
  CAPTURE(report);
  CHECK(report.reoriented_faces == (with_flip ? 1u : 0u));
  CHECK_FALSE(report.orientation_fixed_outward);
  CHECK(contains_note(report, "boundary edges"));
  CHECK(repaired.num_triangles() == m.num_triangles());
  const MeshCheck check = check_mesh(repaired);
  CAPTURE(check);
  check_expected(check, {.boundary_edges = 3, .consistently_oriented = true});
  CHECK(check.signed_volume_m3 > 0.0);
}

TEST_CASE("mesh_check: repair names non-manifold edges and self-intersections it leaves") {
  Mesh m = capsule::test::box();
  capsule::geometry::append(m, capsule::test::box(1, 1, 1, Eigen::Vector3d(0.5, 0.5, 0.5)));
  const std::uint32_t tip = add_vertex(m, Eigen::Vector3d(0.5, -1.0, -1.0));
  add_triangle(m, {0, 1, tip});
  const auto [repaired, report] = repair(m);
  CAPTURE(report);
  CHECK(repaired.triangles == m.triangles);
  CHECK(contains_note(report, "non-manifold edges"));
  CHECK(contains_note(report, "self-intersecting"));
  CHECK(contains_note(report, "boundary edges"));
}

TEST_CASE("mesh_check: repair of a clean mesh changes nothing") {
  const Mesh m = icosphere(3);
  const auto [repaired, report] = repair(m);
  CAPTURE(report);
  CHECK(report.removed_degenerate_faces == 0);
  CHECK(report.removed_duplicate_faces == 0);
  CHECK(report.reoriented_faces == 0);
  CHECK_FALSE(report.orientation_fixed_outward);
  CHECK(report.notes.empty());
  CHECK(repaired.triangles == m.triangles);
  CHECK(repaired.parts == m.parts);
  CHECK(repaired.vertices_B == m.vertices_B);
}

TEST_CASE("mesh_check: repair of an empty or all-degenerate mesh returns no triangles") {
  Mesh m;
  m.vertices_B = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  const bool with_degenerate = GENERATE(false, true);
  CAPTURE(with_degenerate);
  if (with_degenerate) {
    add_triangle(m, {0, 1, 2});
    add_triangle(m, {0, 0, 1});
  }
  RepairReport report;
  Mesh repaired;
  REQUIRE_NOTHROW(repaired = repair_mesh(m, &report));
  CAPTURE(report);
  CHECK(repaired.empty());
  CHECK(report.removed_degenerate_faces == (with_degenerate ? 2u : 0u));
  CHECK(report.reoriented_faces == 0);
}

TEST_CASE("mesh_check: random triangle soups are reported and repaired without throwing") {
  // Corners on a 3 x 3 x 3 integer grid make collinear, coplanar and coincident cases common.
  std::mt19937 rng(20240611u);
  std::uniform_int_distribution<int> coordinate(0, 2);
  std::uniform_int_distribution<std::uint32_t> vertex(0, 11);
  for (int soup = 0; soup < 200; ++soup) {
    CAPTURE(soup);
    Mesh m;
    for (int v = 0; v < 12; ++v) m.vertices_B.emplace_back(coordinate(rng), coordinate(rng), coordinate(rng));
    for (int f = 0; f < 30; ++f) add_triangle(m, {vertex(rng), vertex(rng), vertex(rng)});
    MeshCheck check;
    REQUIRE_NOTHROW(check = check_mesh(m));
    RepairReport report;
    Mesh repaired;
    REQUIRE_NOTHROW(repaired = repair_mesh(m, &report));
    CHECK(repaired.num_triangles() + report.removed_degenerate_faces + report.removed_duplicate_faces == 30);
    CHECK(repaired.parts.size() == repaired.num_triangles());
    const MeshCheck after = check_mesh(repaired);
    check_expected(after, {.degenerate_faces = report.kept_degenerate_faces, .duplicate_faces = 0});
  }
}

TEST_CASE("mesh_check: the printed check names the defects") {
  std::ostringstream clean, broken;
  clean << check_mesh(capsule::test::box());
  broken << check_mesh(without_triangle(capsule::test::box(), 3));
  CAPTURE(clean.str(), broken.str());
  CHECK(clean.str().find("valid solid") != std::string::npos);
  CHECK(clean.str().find("NOT") == std::string::npos);
  CHECK(broken.str().find("3 boundary edges") != std::string::npos);
  CHECK(broken.str().find("NOT a valid solid") != std::string::npos);
}
