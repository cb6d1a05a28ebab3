// The panel method against closed-form Newtonian results, with the error falling at a
// measured order under refinement; furnace tests.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "capsule/common/angles.hpp"
#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/reference/newtonian.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/geometry/shapes.hpp"

using capsule::kPi;
using capsule::kDeg;
using namespace capsule;
using namespace capsule::aero;

namespace {

FlowCondition newtonian() {
  FlowCondition f;
  f.cp_max_law = CpMaxLaw::newtonian;
  return f;
}

AeroResult solve(const geometry::Mesh& mesh, Attitude att, const Reference& ref, const FlowCondition& flow = newtonian()) {
  const NewtonianSolver solver(mesh);
  return evaluate(solver.geometry(att), flow, PressureModel{}, ref);
}

const Coefficients& part(const AeroResult& r, geometry::Part p) { return *r.parts[part_index(p)]; }

// Observed order of convergence from errors at h, h/2, h/4.
double order(double e1, double e2) { return std::log2(e1 / e2); }

// Faceting error of a panel sum is second order (inscribed facets lose area and tilt
// normals by O(h^2)); we accept a measured order in [1.7, 2.3]: at the coarse end of the
// ladder the ratio is not yet asymptotic.
constexpr double kOrderLo = 1.7, kOrderHi = 2.3;

// Panel centroids of inscribed facets lie O(h^2) inside a curved surface, so the panel
// forces miss the centre of curvature by O(h^2): a moment bound of the size of the
// faceting error at n azimuthal segments, (pi/n)^2, with a factor 0.2 measured margin.
double faceting_moment_tol(int n) { return 0.2 * std::pow(kPi / n, 2); }

// The errors in C_A and C_N of preset `shape`'s heat shield at alpha_deg, at n = 32, 64, 128
// azimuthal segments (h, h/2, h/4): `error(n, heat_shield)` gives the pair at one n (and checks
// what holds there).
template <typename Error>
std::pair<std::vector<double>, std::vector<double>> heat_shield_errors(const std::string& shape, double alpha_deg,
                                                                       const Reference& ref, Error error) {
  std::vector<double> eA, eN;
  for (int n : {32, 64, 128}) {
    const auto mesh = geometry::generate_shape(shape, {}, geometry::Resolution{n, 0.0});
    const AeroResult r = solve(mesh, {alpha_deg * kDeg, 0.0}, ref);
    const std::pair<double, double> e = error(n, part(r, geometry::Part::heat_shield));
    eA.push_back(e.first);
    eN.push_back(e.second);
  }
  return {eA, eN};
}

// The errors at h/2 and h/4 fall at second order.
void check_second_order(const std::vector<double>& e) {
  CHECK(order(e[1], e[2]) > kOrderLo);
  CHECK(order(e[1], e[2]) < kOrderHi);
}

}  // namespace

TEST_CASE("newtonian: sphere C_D = Cp_max/2 at any attitude, second-order convergence", "[newtonian]") {
  const double R = 1.0;
  const Reference ref{kPi * R * R, R, Eigen::Vector3d(-R, 0, 0)};  // moments about the centre
  for (auto [a, b] : {std::pair{0.0, 0.0}, {30.0, 0.0}, {77.0, 10.0}, {150.0, -20.0}}) {
    std::vector<double> err;
    for (int n : {32, 64, 128}) {
      const auto mesh = geometry::generate_shape("sphere", {{"radius", R}}, geometry::Resolution{n, 0.0});
      const AeroResult r = solve(mesh, {a * kDeg, b * kDeg}, ref);
      CAPTURE(a, b, n, r.total);
      err.push_back(std::abs(r.total.CD - reference::sphere_CD(2.0)));
      // No lift, no crosswind, no moment about the centre: symmetric to float rounding.
      constexpr double kSymmetryTol = 2e-3;  // faceting breaks the sphere's symmetry at O(h^2)
      CHECK(std::abs(r.total.CL) < kSymmetryTol);
      CHECK(std::abs(r.total.CC) < kSymmetryTol);
      CHECK(r.total.CM_B.norm() < faceting_moment_tol(n));  // panel forces pass near the centre
    }
    CAPTURE(a, b, err[0], err[1], err[2]);
    CHECK(err[2] < 2e-3);  // 128 segments: ~(pi/128)^2 scale
    CHECK(order(err[0], err[1]) > kOrderLo);
    CHECK(order(err[1], err[2]) > kOrderLo);
    CHECK(order(err[1], err[2]) < kOrderHi);
  }
}

TEST_CASE("newtonian: flat disc C_A = Cp_max cos^2(alpha), C_N = 0 (front face)", "[newtonian]") {
  // The front face is planar, so its panels have the exact normal: the only error is its
  // polygon's area, which cancels when the reference is that same area.
  constexpr double kFloatSumTol = 1e-6;  // float accumulation of the integration pass
  const auto mesh = geometry::generate_shape("disc", {{"radius", 1.0}}, geometry::Resolution{64, 0.0});
  const NewtonianSolver solver(mesh);
  const double front_area = solver.geometry(Attitude{}).parts[part_index(geometry::Part::heat_shield)].area_m2;
  for (double a : {0.0, 20.0, 45.0, 70.0, 85.0}) {
    const AeroResult r = evaluate(solver.geometry({a * kDeg, 0.0}), newtonian(), PressureModel{},
                                  Reference{front_area, 1.0, Eigen::Vector3d::Zero()});
    const auto exact = reference::flat_disc(2.0, a * kDeg);
    const Coefficients& f = part(r, geometry::Part::heat_shield);
    CAPTURE(a, f);
    CHECK(f.CA == Approx(exact.CA).margin(kFloatSumTol));
    CHECK(std::abs(f.CN) < kFloatSumTol);
    CHECK(f.CL == Approx(-2.0 * std::pow(std::cos(a * kDeg), 2) * std::sin(a * kDeg)).margin(kFloatSumTol));
    CHECK(f.CD == Approx(2.0 * std::pow(std::cos(a * kDeg), 3)).margin(kFloatSumTol));
  }
}

TEST_CASE("newtonian: spherical cap C_A, C_N and zero moment about its centre", "[newtonian]") {
  const double Rn = 3.658, a_base = 1.143, th = std::asin(a_base / Rn);
  const Reference ref{kPi * a_base * a_base, a_base, Eigen::Vector3d(-Rn, 0, 0)};
  for (double a : {0.0, 13.0, 40.0, 70.0}) {  // all within 90 - 18.2 deg: the cap stays wetted
    const auto exact = reference::spherical_cap(2.0, th, a * kDeg);
    const auto [eA, eN] = heat_shield_errors("spherical-cap", a, ref, [&](int n, const Coefficients& cap) {
      CAPTURE(a, n, cap, exact.CA, exact.CN);
      CHECK(std::abs(cap.Cm) < faceting_moment_tol(n));  // the resultant passes through the centre of curvature
      return std::pair{std::abs(cap.CA - exact.CA), std::abs(cap.CN - exact.CN)};
    });
    CAPTURE(a, eA[0], eA[1], eA[2], eN[0], eN[1], eN[2]);
    CHECK(eA[2] < 2e-3);
    CHECK(eN[2] < 2e-3);
    check_second_order(eA);
    if (a > 0) check_second_order(eN);
  }
}

TEST_CASE("newtonian: sharp cone below and above its half-angle (partly leeward)", "[newtonian]") {
  const double d = 15 * kDeg, L = 1.0, Rb = L * std::tan(d);
  const Reference ref{kPi * Rb * Rb, L, Eigen::Vector3d::Zero()};
  for (double a : {0.0, 8.0, 25.0, 40.0}) {
    const auto exact = reference::sharp_cone(2.0, d, a * kDeg);
    const auto [eA, eN] = heat_shield_errors("cone", a, ref, [&](int n, const Coefficients& cone) {
      CAPTURE(a, n, cone, exact.CA, exact.CN);
      if (a > 0 && a <= 15 && n == 128) {
        // Fully wetted: the centre of pressure is at 2L/(3 cos^2 d) from the apex.
        CHECK(cone.x_cp_m == Approx(-reference::sharp_cone_x_cp_from_apex(L, d)).epsilon(1e-3));
      }
      return std::pair{std::abs(cone.CA - exact.CA) / exact.CA, a > 0 ? std::abs(cone.CN - exact.CN) / exact.CN : 0.0};
    });
    CAPTURE(a, eA[0], eA[1], eA[2], eN[0], eN[1], eN[2]);
    CHECK(eA[2] < 2e-3);
    check_second_order(eA);
    if (a > 0) {
      CHECK(eN[2] < 3e-3);
      // Above the half-angle the wetted-azimuth edge cuts panels: convergence is at least
      // first order there, second below.
      CHECK(order(eN[1], eN[2]) > (a > 15 ? 0.9 : kOrderLo));
    }
  }
}

TEST_CASE("newtonian: furnace - uniform pressure on every closed preset gives no force or moment", "[newtonian][furnace]") {
  for (const auto& preset : geometry::shape_presets()) {
    const auto mesh = geometry::generate_shape(preset.name, {}, geometry::Resolution{64, 0.0});
    const Panels panels = make_panels(mesh);
    const std::vector<double> cp(panels.size(), 1.0);
    const auto [F, M] = integrate_panel_cp(panels, cp);
    CAPTURE(preset.name, F.transpose(), M.transpose(), panels.total_area_m2);
    // sum A n and sum A (c x n) vanish exactly for a closed polyhedron; rounding of ~1e5
    // terms of size A leaves ~1e-13 of the total area.
    constexpr double kFurnaceTol = 1e-12;
    CHECK(F.norm() < kFurnaceTol * panels.total_area_m2);
    CHECK(M.norm() < kFurnaceTol * panels.total_area_m2 * 10.0);  // 10 m: above any preset's size
    // The solver's leeward path integrates a uniform Cp_lee through the per-part totals.
    Eigen::Vector3d total = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < kNumParts; ++k) {
      total += panels.total_area_vector_B[k];
      moment += panels.total_area_moment_B[k];
    }
    CHECK(total.norm() < kFurnaceTol * panels.total_area_m2);
    CHECK(moment.norm() < kFurnaceTol * panels.total_area_m2 * 10.0);
  }
}
