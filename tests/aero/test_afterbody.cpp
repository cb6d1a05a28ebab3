// The afterbody's separated-flow models and the virtual split-model experiment (TR-651 sec.
// 6.2 and 6.4, Fig. 6.13; docs/dynamic_stability.md), against closed forms, symmetry, the
// whole-body Newtonian solver (a second path), and central differences.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <vector>

#include "capsule/common/angles.hpp"
#include "capsule/aero/afterbody.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/damping.hpp"
#include "capsule/common/error.hpp"
#include "capsule/geometry/shapes.hpp"
#include "../support/run_program.hpp"

using capsule::kDeg;
using namespace capsule;
using namespace capsule::aero;
namespace {

SplitBody& gemini_split() {
  static SplitBody body(geometry::generate_shape("gemini"));
  return body;
}
AeroCase gemini() { return case_preset("gemini"); }  // M 20, modified Newtonian, the report's CG and reference
AfterbodyModel reattachment(double turn_deg, double q_ratio) {
  return parse_afterbody_model("reattachment:turn_deg=" + std::to_string(turn_deg) + ",q_ratio=" + std::to_string(q_ratio));
}
}  // namespace

TEST_CASE("afterbody: Prandtl-Meyer function", "[afterbody]") {
  // nu(2) = 26.3798 deg, nu(3) = 49.7573 deg at gamma 1.4 (NACA 1135, Table II); nu(1) = 0;
  // nu_max = 90 (sqrt(6) - 1) = 130.454 deg. Half a unit of the printed digits.
  CHECK(prandtl_meyer_rad(1.0, 1.4) == 0.0);
  CHECK(prandtl_meyer_rad(2.0, 1.4) / kDeg == Approx(26.3798).epsilon(0).margin(5e-5));
  CHECK(prandtl_meyer_rad(3.0, 1.4) / kDeg == Approx(49.7573).epsilon(0).margin(5e-5));
  CHECK(prandtl_meyer_rad(1e9, 1.4) / kDeg == Approx(90 * (std::sqrt(6.0) - 1)).epsilon(1e-6));
  for (double M : {1.2, 2.0, 4.97, 12.0}) CHECK(prandtl_meyer_mach(prandtl_meyer_rad(M, 1.4), 1.4) == Approx(M).epsilon(1e-10));
  CHECK_THROWS_AS(prandtl_meyer_mach(131 * kDeg, 1.4), InputError);
}

TEST_CASE("afterbody: the shear layer of the expansion to the base pressure", "[afterbody]") {
  FlowCondition f;
  f.mach = 20;
  const ShearLayer s = shear_layer(ReattachmentParams{}, f);
  // Independently: p02/p_inf = 1 + (gamma/2) M^2 Cp_max; M_b from the isentropic relation to p_b = p_inf;
  // eta = M_b^2 / M^2; nu = nu(M_b) - nu(1).
  const double p02 = 1 + 0.7 * 400 * rayleigh_pitot_cp_max(20, 1.4);
  const double Mb = std::sqrt(5 * (std::pow(p02, 0.4 / 1.4) - 1));
  CHECK(s.base_mach == Approx(Mb).epsilon(1e-12));
  CHECK(s.eta == Approx(Mb * Mb / 400).epsilon(1e-12));
  CHECK(s.turn_rad == Approx(prandtl_meyer_rad(Mb, 1.4)).epsilon(1e-12));
  CHECK(s.base_mach == Approx(4.97).epsilon(0).margin(0.01));  // the number quoted in docs
  // Given parameters pass through, with the Newtonian stagnation coefficient.
  const ShearLayer g = shear_layer(reattachment(95, 0.3).reattachment, f);
  CHECK(g.turn_rad == Approx(95 * kDeg).epsilon(1e-12));
  CHECK(g.eta == 0.3);
  CHECK(g.cp_stagnation == 2.0);
  // At M -> infinity the expansion gives eta -> 0: a clear error asks for q_ratio.
  FlowCondition inf = f;
  inf.mach = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(shear_layer(ReattachmentParams{}, inf), InputError);
}

TEST_CASE("afterbody: the shoulder edge of the Gemini preset", "[afterbody]") {
  const SplitBody& b = gemini_split();
  // One edge per azimuthal segment (180 by default), all at the sphere segment's rim:
  // x_N = -(R_s - sqrt(R_s^2 - 1.143^2)) = -0.1832 m (docs/shapes.md), radius 1.143 m
  // (edge midpoints of a 180-gon lie at cos(1 deg) of it: 2e-4 m).
  CHECK(b.rim().size() == 180);
  const double Rs = 3.658;
  CHECK(b.x_N_m() == Approx(-(Rs - std::sqrt(Rs * Rs - 1.143 * 1.143))).epsilon(0).margin(1e-6));
  for (const RimStation& s : b.rim()) {
    CHECK(std::hypot(s.point_B.y(), s.point_B.z()) == Approx(1.143 * std::cos(std::numbers::pi / 180)).epsilon(1e-6));
    // The front panel's normal there: the sphere's, 18.2 deg off the axis (sin = 1.143 / 3.658).
    CHECK(std::acos(s.normal_B.x()) == Approx(std::asin(1.143 / Rs)).epsilon(0).margin(0.02));
  }
}

TEST_CASE("afterbody: the newtonian model is the whole-body solver's afterbody", "[afterbody]") {
  SplitBody& b = gemini_split();
  const AeroCase c = gemini();
  const AfterbodyModel newtonian = parse_afterbody_model("newtonian");
  for (double a_deg : {10.0, 20.0, 30.0}) {
    CAPTURE(a_deg);
    const double a = a_deg * kDeg;
    const AfterbodyLoad L = b.load(a, a, c.flow, newtonian);
    const AttitudeGeometry g = b.solver().geometry(Attitude{a, 0.0});
    const double cpm = cp_max(c.flow);
    Eigen::Vector3d F = Eigen::Vector3d::Zero();
    for (Part p : {Part::afterbody, Part::base}) F -= cpm * g.parts[part_index(p)].pressure_vector;
    // Same centroid rays, same facing test; the solver sums in float lanes (1e-6 relative of the
    // afterbody's area, 20 m^2): 1e-4 m^2.
    CHECK((L.F_over_q() - F).norm() < 1e-4);
    if (a_deg == 10.0) CHECK(L.F_over_q().norm() == 0.0);  // hidden behind the heat shield below 13 deg
  }
}

TEST_CASE("afterbody: reattachment, symmetry at zero incidence and restoring force at trim", "[afterbody]") {
  SplitBody& b = gemini_split();
  const AeroCase c = gemini();
  const AfterbodyModel m = reattachment(25, 0.3);
  // At alpha 0 the turned stream is axisymmetric: no normal force (only the facet seam breaks it:
  // 1e-6 of the afterbody's axial force).
  const AfterbodyLoad L0 = b.load(0.0, 0.0, c.flow, m);
  REQUIRE(L0.reached_area_m2 > 0.0);
  CHECK(std::abs(L0.F_over_q().z()) < 1e-6 * std::abs(L0.F_over_q().x()) + 1e-9);
  // At 14 deg the windward afterbody feels more of it: C_S > 0, acting aft of the CG (xi_S < 0),
  // hence restoring (Fig. 6.8), and growing with alpha_S.
  const AfterbodyForce f = afterbody_force(b.load(14 * kDeg, 14 * kDeg, c.flow, m), c.ref);
  CHECK(f.CS > 0.0);
  CHECK(f.xi_S < 0.0);
  CHECK(f.coefficients.Cm < 0.0);
  CHECK(afterbody_force(b.load(15 * kDeg, 14 * kDeg, c.flow, m), c.ref).CS > f.CS);
}

TEST_CASE("afterbody: split-model partials against central differences of the table", "[afterbody][split]") {
  SplitBody& b = gemini_split();
  const AeroCase c = gemini();
  const AfterbodyModel m = reattachment(25, 0.3);
  const double a0 = 14 * kDeg, h = 1 * kDeg;
  const SplitDerivatives d = split_derivatives(b, a0, c.flow, m, c.ref, h);
  // An independent difference: a table at +-0.75 deg (neither of the steps h, h/2 that the
  // Richardson value is built from). The two estimates differ by truncation (O(h^2) of the
  // 0.75-deg difference, bounded like the reported error) and by the panel-step noise of the
  // 0.75-deg difference, e/(2h) with e ~ 1e-4 of C_S: 4e-3 /rad.
  const double g = 0.75 * kDeg;
  const SplitTable t = split_table(b, {a0 - g, a0, a0 + g}, {a0 - g, a0, a0 + g}, c.flow, m, c.ref);
  const double dS = (t.at(2, 1) - t.at(0, 1)) / (2 * g), dN = (t.at(1, 2) - t.at(1, 0)) / (2 * g);
  CAPTURE(d.CS_aS, d.CS_aN, dS, dN);
  CHECK(std::abs(d.CS_aS.value - dS) < 2 * d.CS_aS.error + 4e-3);
  CHECK(std::abs(d.CS_aN.value - dN) < 2 * d.CS_aN.error + 4e-3);
  CHECK(t.at(1, 1) == Approx(d.CS0).epsilon(1e-12));
  CHECK(d.xi_N > 0.0);
  CHECK(d.xi_S < 0.0);
  // Steps: none, too large.
  CHECK_THROWS_AS(split_derivatives(b, a0, c.flow, m, c.ref, 0.0), InputError);
  CHECK_THROWS_AS(split_derivatives(b, a0, c.flow, m, c.ref, 6 * kDeg), InputError);
}

// ---- the turned stream's geometry (issue 13) --------------------------------------------------

namespace {
// The calibrated reattachment model: trims the preset at 14 deg at M 20 (capsule calibrate --shape
// gemini --case gemini --target-trim-deg 14).
AfterbodyModel calibrated() { return parse_afterbody_model("reattachment:turn_deg=25,q_ratio=0.153219"); }

// Second-order one-sided slopes at a0 from loads at a0 + k s, k = -2..2, along one axis.
struct Slopes {
  double forward, backward;
};
template <class Get>
Slopes one_sided_slopes(const SplitBody& b, bool along_S, double a0, double s, const AeroCase& c, const AfterbodyModel& m,
                        Get get) {
  auto f = [&](int k) {
    const double a = a0 + k * s;
    return get(afterbody_force(b.load(along_S ? a : a0, along_S ? a0 : a, c.flow, m), c.ref));
  };
  const double f0 = f(0), f1 = f(1), f2 = f(2), fm1 = f(-1), fm2 = f(-2);
  return {(-3 * f0 + 4 * f1 - f2) / (2 * s), (3 * f0 - 4 * fm1 + fm2) / (2 * s)};
}
}  // namespace

TEST_CASE("afterbody: a shear layer is not shadowed by the edge it leaves", "[afterbody][split]") {
  // The turned stream's rays run from each panel back to the plane of the shoulder edge and no
  // further. On the preset's convex afterbody nothing lies between a panel and the edge, so no ray
  // may be blocked at any relative tilt of the two parts; the rays of the first design ran on
  // upstream into the tilted heat shield's own rim (alpha_N < alpha_S) and were.
  const SplitBody& b = gemini_split();
  const AeroCase c = gemini();
  for (double dN : {-3.0, -1.0, -0.25, 0.0, 0.25, 1.0, 3.0}) {
    const AfterbodyLoad L = b.load(14 * kDeg, (14 + dN) * kDeg, c.flow, calibrated());
    CAPTURE(dN, L.rays_cast, L.reached_area_m2);
    CHECK(L.reached_area_m2 > 0.5 * 20.0 * 0.5);  // more than half the windward half of the ~20 m^2 afterbody
    CHECK(L.turned_rays_blocked == 0);
  }
  // A concave afterbody still shades itself: gemini-stepped's RCS cylinder over its R&R frustum.
  const SplitBody stepped(geometry::generate_shape("gemini-stepped"));
  const AfterbodyLoad S = stepped.load(14 * kDeg, 14 * kDeg, c.flow, calibrated());
  CAPTURE(S.rays_cast, S.turned_rays_blocked);
  CHECK(S.turned_rays_blocked > 0);
}

TEST_CASE("afterbody: the split model's load is smooth through alpha_N = alpha_S", "[afterbody][split]") {
  // A fine line across the diagonal along each axis, at 1/16 deg, for the calibrated model and the
  // newtonian afterbody (whose first design also kinked there: a tilted heat shield's overhanging
  // rim shaded a strip of the cone from the free stream, 0.025 /rad in C_S and ~16 m/rad in x_S on
  // one side only): the slopes from either side
  // (second-order one-sided differences over 1/8 deg) must agree. Tolerances: a smooth load's
  // slope drifts by ~1e-4 /rad per 1/8 deg along these lines (C_S'' ~ 0.05 /rad^2), and one
  // panel (8e-4 m^2, Cp ~ 0.3) switching within the stencil would move a slope by ~5e-3 /rad; the
  // kink of the first design was 0.07-0.09 /rad in C_S (0.003 above the diagonal against 0.07-0.09
  // below it) and ~7 m/rad in x_S. The bounds sit a decade above the smooth drift and a decade
  // and more below the kink.
  constexpr double kCSJumpTol = 2e-3;   // /rad
  constexpr double kXSJumpTol = 0.05;   // m/rad
  constexpr double kCmJumpTol = 1e-3;   // /rad (C_m = xi_S C_S, |xi_S| ~ 0.15, plus x_S's motion times C_S / c)
  const SplitBody& b = gemini_split();
  const AeroCase c = gemini();
  const double s = kDeg / 16;
  const AfterbodyModel newtonian = parse_afterbody_model("newtonian");
  for (const auto& [a0_deg, model] : {std::pair{14.0, calibrated()}, std::pair{16.0, calibrated()},
                                      std::pair{16.356, newtonian}, std::pair{20.0, newtonian}}) {
    for (bool along_S : {true, false}) {
      const double a0 = a0_deg * kDeg;
      const Slopes cs = one_sided_slopes(b, along_S, a0, s, c, model, [](const AfterbodyForce& f) { return f.CS; });
      const Slopes xs = one_sided_slopes(b, along_S, a0, s, c, model, [](const AfterbodyForce& f) { return f.xS_m; });
      const Slopes cm =
          one_sided_slopes(b, along_S, a0, s, c, model, [](const AfterbodyForce& f) { return f.coefficients.Cm; });
      CAPTURE(a0_deg, to_string(model), along_S, cs.forward, cs.backward, xs.forward, xs.backward, cm.forward, cm.backward);
      CHECK(std::abs(cs.forward - cs.backward) < kCSJumpTol);
      CHECK(std::abs(xs.forward - xs.backward) < kXSJumpTol);
      CHECK(std::abs(cm.forward - cm.backward) < kCmJumpTol);
    }
  }
}

TEST_CASE("afterbody: the split-model partials converge as the step shrinks", "[afterbody][split]") {
  // The calibrated Gemini at its 14-deg trim and the newtonian afterbody at its 16.36-deg trim,
  // over h = 1, 0.5, 0.25, 0.125 deg. The value at each step, and its one-sided values, lie within
  // the uncertainty reported at that step of the finest step's central value (which uses loads at
  // 1/32 to 1/4 deg that the coarser stencils do not contain); the one-sided gap to it shrinks
  // with h (at least halving per halving until the load's floor below; a kink at alpha_N = alpha_S
  // would hold it at the slope jump); and the damping sum at each step lies within its propagated
  // uncertainty of the finest step's, its spread over the four steps under the 0.005 (c/V).
  constexpr double kRounding = 1e-9;
  constexpr double kSumSpreadTol = 5e-3;  // the bound on C_mq + C_malphadot (c/V)
  // The floor of the one-sided gap. Calibrated: panels whose n . d crosses 0 switch on with C^1
  // contact (their s^2 starts from 0), each a small jump in the load's second derivative;
  // measured, they hold the gap along alpha_S at 1.5e-5 of the slope from h = 0.25 deg down (C_S
  // itself is smooth to 5e-11 over 2e-5-rad steps). Newtonian: the free stream's shadow edge
  // crosses the windward cone's panels in sub-samples of 1/16 of a panel, each worth Cp A / (16 S)
  // ~ 0.0056 x 8e-4 / 16 / 4.1 ~ 7e-8 of C_S, ~2e-5 /rad over a 2h = 0.25-deg stencil (measured
  // 2.2e-5): floor 5e-5 /rad. A kink, 0.07 /rad in the first design, stays far above both.
  constexpr double kLoadFloorRel = 3e-5, kLoadFloorAbs = 1e-7, kSubsampleFloor = 5e-5;
  const SplitBody& b = gemini_split();
  const AeroCase c = gemini();
  for (const auto& [a0_deg, model] : {std::pair{14.0, calibrated()}, std::pair{16.356, parse_afterbody_model("newtonian")}}) {
    const double floor_abs = model.kind == AfterbodyModel::Kind::newtonian ? kSubsampleFloor : kLoadFloorAbs;
    const double a0 = a0_deg * kDeg;
    std::vector<SplitDerivatives> d;
    std::vector<double> sum, sum_error;
    for (double h : {1.0, 0.5, 0.25, 0.125}) {
      d.push_back(split_derivatives(b, a0, c.flow, model, c.ref, h * kDeg));
      DampingOptions o;
      o.step_rad = h * kDeg;
      const DampingDerivatives dd = damping_derivatives(b, a0, c, model, o);
      sum.push_back(dd.Cmq_plus_Cmalphadot_cV());
      sum_error.push_back(dd.Cmq_plus_Cmalphadot_error_cV);
    }
    auto check = [&](const char* name, SplitPartial SplitDerivatives::*p) {
      const double finest = (d.back().*p).value;
      double gap_prev = 0.0;
      for (std::size_t i = 0; i < d.size(); ++i) {
        const SplitPartial& x = d[i].*p;
        CAPTURE(a0_deg, name, i, x, finest);
        CHECK(std::abs(x.value - finest) <= x.error + kRounding);
        CHECK(std::abs(x.forward - finest) <= x.error + kRounding);
        CHECK(std::abs(x.backward - finest) <= x.error + kRounding);
        const double gap = std::max(std::abs(x.forward - finest), std::abs(x.backward - finest));
        if (i > 0) {
          CAPTURE(gap, gap_prev);
          CHECK((gap <= 0.5 * gap_prev || gap < kLoadFloorRel * std::abs(finest) + floor_abs));
        }
        gap_prev = gap;
      }
    };
    check("CS_aS", &SplitDerivatives::CS_aS);
    check("CS_aN", &SplitDerivatives::CS_aN);
    check("Cm_aS", &SplitDerivatives::Cm_aS);
    check("Cm_aN", &SplitDerivatives::Cm_aN);
    check("CL_aS", &SplitDerivatives::CL_aS);
    check("CL_aN", &SplitDerivatives::CL_aN);
    const auto [lo, hi] = std::minmax_element(sum.begin(), sum.end());
    CAPTURE(a0_deg, sum[0], sum[1], sum[2], sum[3], sum_error[0]);
    CHECK(*hi - *lo < kSumSpreadTol);
    for (std::size_t i = 0; i + 1 < sum.size(); ++i) CHECK(std::abs(sum[i] - sum.back()) <= sum_error[i] + kRounding);
  }
}

TEST_CASE("afterbody: with the newtonian model below the shadow onset there is no afterbody force", "[afterbody][split]") {
  SplitBody& b = gemini_split();
  const AeroCase c = gemini();
  const SplitDerivatives d = split_derivatives(b, 8 * kDeg, c.flow, parse_afterbody_model("newtonian"), c.ref);
  CHECK(d.CS0 == 0.0);
  CHECK(d.CS_aS.value == 0.0);
  CHECK(d.CS_aN.value == 0.0);
}

TEST_CASE("afterbody: the table law", "[afterbody][table]") {
  const std::filesystem::path& dir = capsule::test::scratch_dir("afterbody");
  const auto p1 = dir / "capsule_test_afterbody_1d.csv";
  std::ofstream(p1) << "# C_S from a tunnel\nalpha_deg,CS,xS_m\n0,0,-2\n10,0.05,-2.2\n20,0.15,-2.4\n";
  const AfterbodyModel m1 = parse_afterbody_model("table:" + p1.string());
  // Linear between rows, clamped beyond, independent of alpha_N.
  CHECK(m1.table->lookup(15 * kDeg, 3 * kDeg).first == Approx(0.10).epsilon(1e-12));
  CHECK(m1.table->lookup(15 * kDeg, 3 * kDeg).second == Approx(-2.3).epsilon(1e-12));
  CHECK(m1.table->lookup(30 * kDeg, 0).first == Approx(0.15).epsilon(1e-12));
  const auto p2 = dir / "capsule_test_afterbody_2d.csv";
  std::ofstream(p2) << "alpha_S_deg,alpha_N_deg,CS,xS_m\n0,0,0,-2\n0,10,0.1,-2\n10,0,0.2,-2\n10,10,0.4,-2\n";
  const AfterbodyModel m2 = parse_afterbody_model("table:" + p2.string());
  CHECK(m2.table->lookup(5 * kDeg, 5 * kDeg).first == Approx(0.175).epsilon(1e-12));  // bilinear mean
  // The split-model derivatives of a table are its slopes: 0.01 + 0.015 per deg... here
  // dC_S/dalpha_S at (5, 5) = (0.3 - 0.05)/10 per deg.
  SplitBody& b = gemini_split();
  const SplitDerivatives d = split_derivatives(b, 5 * kDeg, gemini().flow, m2, gemini().ref);
  CHECK(d.CS_aS.value == Approx(0.025 / kDeg).epsilon(1e-9));
  CHECK(d.CS_aN.value == Approx(0.015 / kDeg).epsilon(1e-9));
  // Bad files name themselves.
  const auto bad = dir / "capsule_test_afterbody_bad.csv";
  std::ofstream(bad) << "alpha_deg,CS\n0,0\n";
  CHECK_THROWS_WITH(parse_afterbody_model("table:" + bad.string()), Catch::Contains("capsule_test_afterbody_bad.csv"));
  std::ofstream(bad) << "alpha_S_deg,alpha_N_deg,CS,xS_m\n0,0,0,-2\n0,10,0.1,-2\n10,0,0.2,-2\n";
  CHECK_THROWS_WITH(parse_afterbody_model("table:" + bad.string()), Catch::Contains("full grid"));
  CHECK_THROWS_AS(parse_afterbody_model("table:/no/such/file.csv"), InputError);
}

TEST_CASE("afterbody: bad models and meshes", "[afterbody]") {
  CHECK_THROWS_AS(parse_afterbody_model("vortex"), InputError);
  CHECK_THROWS_AS(parse_afterbody_model("reattachment:turn=5"), InputError);
  CHECK_THROWS_AS(parse_afterbody_model("reattachment:turn_deg=200"), InputError);
  CHECK_THROWS_AS(parse_afterbody_model("reattachment:q_ratio=-1"), InputError);
  CHECK(to_string(parse_afterbody_model("reattachment:turn_deg=95,q_ratio=0.25")) == "reattachment:turn_deg=95,q_ratio=0.25");
  // A mesh without a heat-shield/afterbody split: the message says how to tag one.
  geometry::Mesh untagged = geometry::generate_shape("gemini", {}, geometry::Resolution{24, {}});
  for (auto& p : untagged.parts) p = Part::other;
  CHECK_THROWS_WITH(SplitBody(untagged), Catch::Contains("tag the parts"));
}
