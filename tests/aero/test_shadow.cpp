// Shadowing: culling against casting every ray, hidden bodies, a partly shadowed body
// against its exact wetted area; two paths for integration and moment transfer; meshes
// read from files against the in-memory mesh (issue 14).
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <unordered_map>

#include "capsule/common/angles.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/aero/trim.hpp"
#include "capsule/geometry/mesh_io.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/geometry/transform.hpp"
#include "../support/mesh_text.hpp"
#include "../support/run_program.hpp"

using capsule::kPi;
using capsule::kDeg;
using namespace capsule;
using namespace capsule::aero;

namespace {

FlowCondition modified(double mach = 20.0) {
  FlowCondition f;
  f.mach = mach;
  return f;
}

geometry::Mesh retagged(geometry::Mesh m, geometry::Part p) {
  m.parts.assign(m.num_triangles(), p);
  return m;
}

// A disc of radius R, thickness t at the nose, and a coaxial cylinder of radius r and
// length L starting a gap g behind it, tagged afterbody.
geometry::Mesh disc_and_cylinder(double R, double t, double r, double L, double g, int n) {
  geometry::Mesh m = geometry::generate_shape("disc", {{"radius", R}, {"thickness", t}}, geometry::Resolution{n, 0.0});
  geometry::Mesh cyl = retagged(
      geometry::generate_shape("disc", {{"radius", r}, {"thickness", L}}, geometry::Resolution{n, 0.0}),
      geometry::Part::afterbody);
  geometry::RigidTransform X = geometry::RigidTransform::Identity();
  X.translate(Eigen::Vector3d(-(t + g), 0, 0));
  geometry::append(m, geometry::transformed(cyl, X));
  return m;
}

// Exact wetted area of that cylinder's side at angle of attack a (front face hidden, back
// face leeward): a side point at azimuth phi (facing for 0 < phi < pi) and distance s' aft
// of the disc's back plane is shadowed while s' tan a <= sqrt(R^2 - r^2 cos^2 phi) - r sin phi.
double exact_cylinder_wetted_area(double R, double r, double L, double g, double a) {
  const int n = 200000;  // midpoint rule on a smooth integrand: error ~1e-10
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double phi = kPi * (i + 0.5) / n;
    const double s_star = (std::sqrt(R * R - r * r * std::cos(phi) * std::cos(phi)) - r * std::sin(phi)) / std::tan(a);
    const double shadowed = std::clamp(s_star - g, 0.0, L);
    sum += r * (L - shadowed) * kPi / n;
  }
  return sum;
}

/// A fresh folder under the system temporary folder, removed with its contents at scope end.
struct TempDir : capsule::test::ScratchDir {
  TempDir() : ScratchDir("shadow") {}
};

/// The mesh written in every format a user's file comes in and read back: write_mesh's
/// four, and ASCII STL with all of a float's digits and with 7 ("%e").
std::vector<std::pair<std::string, geometry::Mesh>> written_and_read(const geometry::Mesh& mesh, const TempDir& dir) {
  std::vector<std::pair<std::string, geometry::Mesh>> out;
  for (const char* name : {"m.stl", "m.obj", "m.ply", "m.glb"}) {
    geometry::write_mesh(mesh, dir / name);
    out.emplace_back(name, geometry::read_mesh(dir / name));
  }
  for (const auto& [name, format] : {std::pair{"ascii %.9g.stl", "%.9g"}, std::pair{"ascii %e.stl", "%e"}}) {
    capsule::test::write_text_mesh(mesh, dir / name, format);
    out.emplace_back(name, geometry::read_mesh(dir / name));
  }
  return out;
}

// A re-read panel is the in-memory panel of nearest centroid: rounding moves centroids by
// at most ~1e-6 m here (5e-7 m for 7-digit text), distinct ones are millimetres apart.
constexpr double kMatchDistanceM = 1e-5;

/// For each panel of `other`, the index of the panel of `ref` with the nearest centroid
/// (within kMatchDistanceM; otherwise ref.size()).
std::vector<std::size_t> match_panels(const Panels& ref, const Panels& other) {
  return capsule::test::nearest_points(ref.centroid_B, other.centroid_B, kMatchDistanceM);
}

/// Panels of a mask (facing and not fully wetted), as the reference mesh's panel indices.
std::set<std::uint32_t> not_wetted_in_ref(const ShadowMask& mask, const std::vector<std::size_t>& match) {
  std::set<std::uint32_t> out;
  for (const auto& p : mask.not_wetted) out.insert(static_cast<std::uint32_t>(match[p.panel]));
  return out;
}

// Incidence below which a panel's facing test (n . v > 0 on float normals) may differ
// between a mesh and its rounded copy: rounding the coordinates (2.4e-7 relative, 5e-7 m for
// 7-digit text) turns a normal by ~1e-7 / edge ~1e-5 rad on these meshes; 1e-4 is a margin of
// ten. Only such grazing panels may appear in one mask and not the other.
constexpr double kGrazingFacing = 1e-4;

}  // namespace

TEST_CASE("shadow: hull culling gives the same masks as casting every ray", "[shadow]") {
  const std::vector<std::pair<std::string, geometry::ShapeValues>> bodies = {
      {"gemini-stepped", {}}, {"apollo", {}}, {"gemini", {{"shoulder-radius", 0.1}}}};
  for (const auto& [name, values] : bodies) {
    const auto mesh = geometry::generate_shape(name, values, geometry::Resolution{48, 0.0});
    for (const ShadowMode mode : {ShadowMode::centroid, ShadowMode::subsample}) {
      ShadowOptions with{mode, 3, true}, without{mode, 3, false};
      const NewtonianSolver culled(mesh, with), full(mesh, without);
      CHECK(culled.num_shadow_candidates() < full.num_shadow_candidates());
      for (double a : {0.0, 10.0, 20.0, 45.0, 90.0, 135.0, 170.0}) {
        for (double b : {0.0, 15.0}) {
          const Attitude att{a * kDeg, b * kDeg};
          const ShadowMask m1 = culled.shadow(att), m2 = full.shadow(att);
          CAPTURE(name, a, b, m1.rays_cast, m2.rays_cast);
          REQUIRE(m1.not_wetted.size() == m2.not_wetted.size());
          for (std::size_t i = 0; i < m1.not_wetted.size(); ++i) {
            CHECK(m1.not_wetted[i].panel == m2.not_wetted[i].panel);
            CHECK(m1.not_wetted[i].wetted == m2.not_wetted[i].wetted);
          }
          CHECK(m1.rays_cast <= m2.rays_cast);
        }
      }
    }
  }
}

TEST_CASE("shadow: the convex Gemini preset casts no ray at all", "[shadow]") {
  const NewtonianSolver solver(geometry::generate_shape("gemini", {}, geometry::Resolution{64, 0.0}));
  CHECK(solver.num_shadow_candidates() == 0);
  CHECK(solver.shadow({20 * kDeg, 5 * kDeg}).rays_cast == 0);
}

TEST_CASE("shadow: a body hidden behind a plate is fully shadowed", "[shadow]") {
  // Cylinder radius 0.3 behind a disc of radius 1: at alpha = 0 and 10 deg it is hidden.
  const auto mesh = disc_and_cylinder(1.0, 0.02, 0.3, 1.0, 0.05, 48);
  const NewtonianSolver solver(mesh, ShadowOptions{ShadowMode::subsample, 2, true});
  for (double a : {0.0, 10.0}) {
    const AttitudeGeometry g = solver.geometry({a * kDeg, 0.0});
    const PartGeometry& cyl = g.parts[part_index(geometry::Part::afterbody)];
    CAPTURE(a, cyl.wetted_area_m2);
    // The facing pass sums in float and the shadow correction subtracts in double: what is
    // left is float rounding of the part's facing area.
    constexpr double kFloatPassTol = 1e-6;
    CHECK(std::abs(cyl.wetted_area_m2) < kFloatPassTol * cyl.area_m2);
    CHECK(cyl.pressure_vector.norm() < kFloatPassTol * cyl.area_m2);
  }
}

TEST_CASE("shadow: a disc in front of a cylinder at incidence matches the exact wetted area", "[shadow]") {
  const double R = 1.0, t = 0.02, r = 0.5, L = 2.0, g = 0.01;
  for (double a : {20.0, 35.0}) {
    const double exact = exact_cylinder_wetted_area(R, r, L, g, a * kDeg);
    double err_centroid = 0.0;
    for (int k : {1, 4, 8}) {
      const auto mesh = disc_and_cylinder(R, t, r, L, g, 128);
      const NewtonianSolver solver(mesh, ShadowOptions{ShadowMode::subsample, k, true});
      const double wetted = solver.geometry({a * kDeg, 0.0}).parts[part_index(geometry::Part::afterbody)].wetted_area_m2;
      const double err = std::abs(wetted - exact) / exact;
      CAPTURE(a, k, wetted, exact, err);
      // Centroid sampling (k = 1) is right to about a panel row along the shadow line;
      // sub-sampling converges toward the faceting error (~(pi/128)^2 relative).
      CHECK(err < (k == 1 ? 2e-2 : 2e-3));
      if (k == 1) err_centroid = err;
      if (k == 8) CHECK(err < err_centroid);
    }
  }
}

TEST_CASE("shadow: the fast integration equals the per-panel path", "[shadow][two-paths]") {
  // Float accumulation (~1e-7 relative per term, block sums in double) against double.
  constexpr double kFloatPassTol = 2e-6;
  const auto mesh = geometry::generate_shape("gemini-stepped", {}, geometry::Resolution{96, 0.0});
  const NewtonianSolver solver(mesh);
  const PressureModel model = PressureModel::uniform(LeewardLaw{LeewardLaw::Kind::vacuum, 0.0});
  for (double a : {0.0, 16.0, 40.0}) {
    const FlowCondition f = modified(6.0);
    const ShadowMask mask = solver.shadow({a * kDeg, 3 * kDeg});
    const AeroResult r = evaluate(solver.integrate(mask), f, model, Reference{1.0, 1.0, Eigen::Vector3d::Zero()});
    const auto [F, M] = integrate_panel_cp(solver.panels(), panel_cp(solver.panels(), mask, f, model));
    CAPTURE(a, r.F_over_q_B.transpose(), F.transpose());
    CHECK((r.F_over_q_B - F).norm() < kFloatPassTol * (1 + F.norm()));
    CHECK((r.M_nose_over_q_B - M).norm() < kFloatPassTol * (1 + M.norm()));
  }
}

TEST_CASE("shadow: moving the reference point transfers the moment", "[shadow][two-paths]") {
  constexpr double kFloatPassTol = 2e-6;
  const auto mesh = geometry::generate_shape("gemini-stepped", {}, geometry::Resolution{64, 0.0});
  const NewtonianSolver solver(mesh);
  const Attitude att{18 * kDeg, 4 * kDeg};
  const ShadowMask mask = solver.shadow(att);
  const AttitudeGeometry g = solver.integrate(mask);
  const Eigen::Vector3d cg(-1.145, 0.01, 0.038);
  const Reference ref{4.1043, 1.143, cg};
  const AeroResult r = evaluate(g, modified(), PressureModel{}, ref);
  // Direct: moments of the panel forces about the CG.
  const std::vector<double> cp = panel_cp(solver.panels(), mask, modified(), PressureModel{});
  Eigen::Vector3d M = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < cp.size(); ++i)
    M += (solver.panels().centroid_B[i] - cg).cross(-cp[i] * solver.panels().area_m2[i] * solver.panels().normal_B[i]);
  const Eigen::Vector3d CM_direct = M / (ref.area_m2 * ref.length_m);
  CAPTURE(r.total.CM_B.transpose(), CM_direct.transpose());
  CHECK((r.total.CM_B - CM_direct).norm() < kFloatPassTol);
}

TEST_CASE("shadow: C_m_alpha from the derivative routine against central differences", "[shadow][two-paths]") {
  const auto mesh = geometry::generate_shape("gemini", {}, geometry::Resolution{96, 0.0});
  const NewtonianSolver solver(mesh);
  const AeroCase c{modified(), PressureModel{}, Reference{4.1043, 1.143, Eigen::Vector3d(-1.145, 0, 0.038)}};
  for (double a : {5.0, 13.0, 25.0}) {
    const StaticDerivatives d = static_derivatives(solver, {a * kDeg, 0.0}, c);
    const double h = 0.1 * kDeg;  // a different step: a second, plainer path
    auto cm = [&](double x) { return evaluate(solver.geometry({x, 0.0}), c.flow, c.model, c.ref).total; };
    const double Cm_fd = (cm(a * kDeg + h).Cm - cm(a * kDeg - h).Cm) / (2 * h);
    const double CL_fd = (cm(a * kDeg + h).CL - cm(a * kDeg - h).CL) / (2 * h);
    CAPTURE(a, d.Cm_alpha, Cm_fd, d.CL_alpha, CL_fd, d.Cm_alpha_error);
    // Both are O(h^2)-accurate on a smooth C_m; float rounding / (2h) ~ 1e-5 at h = 0.1 deg.
    CHECK(d.Cm_alpha == Approx(Cm_fd).epsilon(2e-3).margin(1e-4));
    CHECK(d.CL_alpha == Approx(CL_fd).epsilon(2e-3).margin(1e-4));
  }
}

TEST_CASE("shadow: meshes read from files cull and load like the in-memory mesh (convex Gemini)", "[shadow][files]") {
  // The convex Gemini casts no ray (its every panel supports it): the same from every file.
  // The coefficients differ only by the coordinates' rounding: 2.4e-7 relative (float32
  // plus parsing) or 5e-7 m (7-digit text) moves each panel's area and normal by about that
  // over its size, and the fast pass sums in float (~1e-7 relative per term, kFloatPassTol
  // of the tests above): 2e-6 on coefficients of order 1 leaves a margin of three over the
  // largest difference measured (7e-7, the 7-digit text).
  constexpr double kRoundingTol = 2e-6;
  const AeroCase c = case_preset("gemini");
  TempDir dir;
  for (const int segments : {48, 160}) {
    const geometry::Mesh mesh = geometry::generate_shape("gemini", {}, geometry::Resolution{segments, 0.0});
    const NewtonianSolver memory(mesh);
    REQUIRE(memory.num_shadow_candidates() == 0);
    for (const auto& [format, read] : written_and_read(mesh, dir)) {
      const NewtonianSolver file(read);
      CAPTURE(segments, format);
      CHECK(file.num_shadow_candidates() == 0);
      for (double a = 0.0; a <= 180.0; a += 10.0)
        for (double b : {0.0, 10.0}) {
          const Attitude att{a * kDeg, b * kDeg};
          const AttitudeGeometry gm = memory.geometry(att), gf = file.geometry(att);
          CAPTURE(a, b);
          CHECK(gf.rays_cast == 0);
          CHECK(gm.rays_cast == 0);
          const AeroResult rm = evaluate(gm, c.flow, c.model, c.ref), rf = evaluate(gf, c.flow, c.model, c.ref);
          CHECK(std::abs(rf.total.CD - rm.total.CD) < kRoundingTol);
          CHECK(std::abs(rf.total.CL - rm.total.CL) < kRoundingTol);
          CHECK(std::abs(rf.total.Cm - rm.total.Cm) < kRoundingTol);
        }
    }
  }
}

TEST_CASE("shadow: gemini-stepped read from a file keeps its shadows (RCS cylinder, R&R frustum)", "[shadow][files]") {
  // The concave Gemini from every file: the same shadow candidates as in memory, and at
  // alpha 10 and 20 deg the same panels shadowed, the windward RCS cylinder and R&R frustum
  // among them; the file's culled mask equals casting every ray on the file's mesh.
  const geometry::Mesh mesh = geometry::generate_shape("gemini-stepped", {}, geometry::Resolution{64, 0.0});
  const NewtonianSolver memory(mesh);
  const Panels& P = memory.panels();
  // The RCS cylinder (normal _|_ x_B, aft of the heat shield) and the R&R frustum (aft of
  // the cylinder's end at 2.74 m, ahead of the tail at 3.35 m, normal tilted aft), by their
  // profile (docs/shapes.md).
  std::vector<std::uint8_t> rcs_or_frustum(P.size(), 0);
  for (std::size_t i = 0; i < P.size(); ++i) {
    const Eigen::Vector3d& cen = P.centroid_B[i];
    const Eigen::Vector3d& n = P.normal_B[i];
    const bool cylinder = std::abs(n.x()) < 1e-9 && cen.x() < -1.0;
    const bool frustum = cen.x() < -2.74 && cen.x() > -3.35 && n.x() > -0.5 && n.x() < -0.01;
    rcs_or_frustum[i] = cylinder || frustum;
  }
  REQUIRE(std::count(rcs_or_frustum.begin(), rcs_or_frustum.end(), 1) > 0);
  const std::set<std::uint32_t> memory_candidates(memory.shadow_candidates().begin(), memory.shadow_candidates().end());

  TempDir dir;
  for (const auto& [format, read] : written_and_read(mesh, dir)) {
    CAPTURE(format);
    const NewtonianSolver file(read);
    const std::vector<std::size_t> match = match_panels(P, file.panels());
    REQUIRE(std::count(match.begin(), match.end(), P.size()) == 0);
    std::set<std::uint32_t> file_candidates;
    for (const std::uint32_t i : file.shadow_candidates()) file_candidates.insert(static_cast<std::uint32_t>(match[i]));
    CHECK(file_candidates == memory_candidates);

    for (const ShadowMode mode : {ShadowMode::centroid, ShadowMode::subsample}) {
      const NewtonianSolver file_culled(read, ShadowOptions{mode, 3, true}), file_every(read, ShadowOptions{mode, 3, false});
      const NewtonianSolver memory_mode(mesh, ShadowOptions{mode, 3, true});
      for (const double a : {10.0, 20.0}) {
        CAPTURE(mode == ShadowMode::centroid, a);
        const Attitude att{a * kDeg, 0.0};
        const Eigen::Vector3d v = geometry::velocity_direction_B(att.alpha_rad, att.beta_rad);
        const ShadowMask mm = memory_mode.shadow(att), mf = file_culled.shadow(att), me = file_every.shadow(att);
        // The file's cull against every ray on the same mesh: the same mask.
        REQUIRE(mf.not_wetted.size() == me.not_wetted.size());
        for (std::size_t k = 0; k < mf.not_wetted.size(); ++k) {
          CHECK(mf.not_wetted[k].panel == me.not_wetted[k].panel);
          CHECK(mf.not_wetted[k].wetted == me.not_wetted[k].wetted);
        }
        // Against the in-memory mesh: only grazing panels may differ (their facing test).
        std::set<std::uint32_t> shadowed_memory;
        for (const auto& p : mm.not_wetted) shadowed_memory.insert(p.panel);
        const std::set<std::uint32_t> shadowed_file = not_wetted_in_ref(mf, match);
        std::size_t differ = 0, rcs_frustum_memory = 0, rcs_frustum_file = 0, rcs_frustum_facing = 0;
        for (std::uint32_t i = 0; i < P.size(); ++i) {
          const bool in_memory = shadowed_memory.count(i) > 0, in_file = shadowed_file.count(i) > 0;
          const bool clearly_facing = P.normal_B[i].dot(v) > kGrazingFacing;
          if (in_memory != in_file && std::abs(P.normal_B[i].dot(v)) > kGrazingFacing) ++differ;
          if (!rcs_or_frustum[i] || !clearly_facing) continue;
          ++rcs_frustum_facing;
          rcs_frustum_memory += in_memory;
          rcs_frustum_file += in_file;
        }
        CAPTURE(rcs_frustum_facing, rcs_frustum_memory, rcs_frustum_file);
        CHECK(differ == 0);
        // The windward RCS cylinder and frustum stay shadowed: as many of their facing panels
        // as in memory (the same ones: differ == 0). At 10 deg all of them, by geometry: an
        // upstream ray from r <= 0.5 m at s <= 3.35 m crosses the heat shield's rim station
        // (s < 0.5 m) at r <= 0.5 + 3.35 tan(10 deg) = 1.09 m, inside the rim's 1.143 m.
        CHECK(rcs_frustum_memory > 0);
        CHECK(rcs_frustum_file == rcs_frustum_memory);
        if (a == 10.0) CHECK(rcs_frustum_file == rcs_frustum_facing);
        // Rays: the same candidates, so the same count but for candidates at grazing
        // incidence, whose facing test rounding may flip.
        std::size_t grazing = 0;
        for (const std::uint32_t i : memory_candidates) grazing += std::abs(P.normal_B[i].dot(v)) <= kGrazingFacing;
        const std::size_t per_panel = mode == ShadowMode::centroid ? 1 : 9;
        CHECK(std::max(mm.rays_cast, mf.rays_cast) - std::min(mm.rays_cast, mf.rays_cast) <= grazing * per_panel);
      }
    }
  }
}
