// Shadowing: culling against casting every ray, hidden bodies, a partly shadowed body
// against its exact wetted area; two paths for integration and moment transfer.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/aero/trim.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/geometry/transform.hpp"

using namespace capsule;
using namespace capsule::aero;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;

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
