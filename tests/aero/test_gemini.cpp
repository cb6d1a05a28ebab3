// The Gemini preset against the report's Newtonian results (TR-651 sec. 6.2, Fig. 6.9;
// docs/tr651.md): trim 17 deg; at 13 deg L/D = 0.22 (magnitude),
// C_D = 1.63, C_L_alpha = -1.4 /rad, C_m_alpha = -0.2 /rad. The geometry is the prescribed
// `gemini` preset; it is not tuned toward these numbers.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

#include "capsule/common/angles.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/trim.hpp"
#include "capsule/geometry/shapes.hpp"

using capsule::kDeg;
using namespace capsule;
using namespace capsule::aero;

namespace {

AeroCase gemini_case(CpMaxLaw law) {
  AeroCase c = case_preset("gemini");
  c.flow.mach = std::numeric_limits<double>::infinity();  // the report's M -> infinity picture
  c.flow.cp_max_law = law;
  return c;
}

const NewtonianSolver& gemini_solver() {
  static const NewtonianSolver solver(geometry::generate_shape("gemini"));
  return solver;
}

}  // namespace

TEST_CASE("gemini: trim within 1 deg of the report's 17 deg, stable", "[gemini]") {
  const TrimAnalysis t = find_trims(gemini_solver(), 0.0, gemini_case(CpMaxLaw::modified));
  REQUIRE(t.primary);
  const TrimPoint& p = t.trims[*t.primary];
  CAPTURE(p.alpha_rad / kDeg, p.result.total, p.derivatives);
  constexpr double kTrimTolDeg = 1.0;  // issue 3: the afterbody is derived, not drawn (docs/shapes.md)
  CHECK(std::abs(p.alpha_rad / kDeg - 17.0) < kTrimTolDeg);
  CHECK(p.stable);
  CHECK(p.result.total.CL < 0.0);  // CG at +z, trimmed at alpha > 0: C_L < 0 (DESIGN.md)
}

TEST_CASE("gemini: L/D, C_D, C_L_alpha and C_m_alpha at 13 deg", "[gemini]") {
  const AeroCase c = gemini_case(CpMaxLaw::modified);
  const Attitude at{13 * kDeg, 0.0};
  const AeroResult r = evaluate(gemini_solver().geometry(at), c.flow, c.model, c.ref);
  const StaticDerivatives d = static_derivatives(gemini_solver(), at, c);
  CAPTURE(r.total, d);
  constexpr double kLoverDTol = 0.01;  // issue 3
  CHECK(std::abs(std::abs(r.total.L_over_D) - 0.22) < kLoverDTol);
  CHECK(r.total.L_over_D < 0.0);  // lift toward +z_B at a > 0 is C_L < 0 in this convention
  constexpr double kDerivativeRelTol = 0.10;  // issue 3: within 10 %
  CHECK(d.CL_alpha == Approx(-1.4).epsilon(kDerivativeRelTol));
  CHECK(d.Cm_alpha == Approx(-0.2).epsilon(kDerivativeRelTol));
  // C_D: the report's 1.63 is matched by the modified law; Newtonian Cp_max = 2 is ~8 % high.
  const AeroCase cn = gemini_case(CpMaxLaw::newtonian);
  const AeroResult rn = evaluate(gemini_solver().geometry(at), cn.flow, cn.model, cn.ref);
  CAPTURE(rn.total.CD);
  CHECK(std::abs(r.total.CD - 1.63) < 0.02);  // the report prints 3 digits
  CHECK(std::abs(rn.total.CD - 1.63) > 5 * std::abs(r.total.CD - 1.63));
  CHECK(rn.total.CD / r.total.CD == Approx(2.0 / 1.8393710511306676).epsilon(1e-9));
}

TEST_CASE("gemini: below the 13.2 deg hull-line angle only the heat shield is loaded", "[gemini]") {
  const AeroCase c = gemini_case(CpMaxLaw::modified);
  for (double a : {5.0, 13.0}) {
    const AeroResult r = evaluate(gemini_solver().geometry({a * kDeg, 0.0}), c.flow, c.model, c.ref);
    const Coefficients& aft = *r.parts[part_index(geometry::Part::afterbody)];
    CAPTURE(a, aft);
    CHECK(aft.CF_B.norm() == 0.0);
    // F alone: its line of action passes through the centre of curvature, 3.658 m aft.
    CHECK(r.total.x_cp_m == Approx(-3.658).epsilon(2e-3));
  }
  const AeroResult r17 = evaluate(gemini_solver().geometry({17 * kDeg, 0.0}), c.flow, c.model, c.ref);
  CHECK(r17.parts[part_index(geometry::Part::afterbody)]->CF_B.norm() > 0.0);
}
