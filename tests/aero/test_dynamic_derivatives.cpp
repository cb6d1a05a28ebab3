// Ericsson's relations (6.30)-(6.31), the stability picture (6.11)'-(6.14) with the corrected
// signs, and the rate conventions (TR-651 secs. 6.3-6.4; docs/tr651.md).
#include <catch2/catch.hpp>

#include <cmath>

#include "capsule/aero/dynamic_derivatives.hpp"
#include "capsule/common/error.hpp"

using namespace capsule;
using namespace capsule::aero;

namespace {

// The split-model afterbody both (6.30)-(6.31) tests use: C_S,aS = 0.30 and C_S,aN = 0.20 per
// rad, xi_S = -1.2 (aft of the CG), xi_N = 0.85; the front panel's own slopes and V_bar as given.
EricssonInput split_afterbody(double alpha0_rad, double CLbar_alpha, double Cmbar_alpha, double vbar_ratio) {
  return {.dCS_dalphaS = 0.30, .dCS_dalphaN = 0.20, .xi_S = -1.2, .xi_N = 0.85, .alpha0_rad = alpha0_rad,
          .CLbar_alpha = CLbar_alpha, .Cmbar_alpha = Cmbar_alpha, .vbar_ratio = vbar_ratio};
}

}  // namespace

TEST_CASE("ericsson: the relations (6.30)-(6.31)", "[ericsson]") {
  EricssonInput in = split_afterbody(0.25, -1.5, -0.15, 1.0);
  const EricssonDerivatives d = ericsson(in);
  // Written out by hand from (6.30)-(6.31) with V_bar = V: exact to rounding.
  CHECK(d.CS_alpha == Approx(0.50).epsilon(1e-15));
  CHECK(d.CS_q_cV == Approx(-(-1.2 * 0.30 + 0.85 * 0.20)).epsilon(1e-15));
  CHECK(d.CS_alphadot_cV == Approx(-(0.85 + 1.2) * 0.20).epsilon(1e-15));
  CHECK(d.CL_alpha == Approx(-1.5 + 0.5 * std::cos(0.25)).epsilon(1e-15));
  CHECK(d.Cm_alpha == Approx(-0.15 - 0.5 * 1.2).epsilon(1e-15));
  CHECK(d.Cmq_cV == Approx(-d.CS_q_cV * 1.2).epsilon(1e-15));
  CHECK(d.Cmalphadot_cV == Approx(-d.CS_alphadot_cV * 1.2).epsilon(1e-15));
  // A stabilising afterbody force that arrives late (C_S,aN > 0, x_S aft of the CG) is undamping:
  // C_m_alphadot > 0 (sec. 6.4).
  CHECK(d.Cmalphadot_cV > 0.0);
  // V_bar -> infinity removes the lag; V_bar = V/2 doubles it.
  in.vbar_ratio = 1e12;
  CHECK(std::abs(ericsson(in).CS_alphadot_cV) < 1e-12);
  CHECK(ericsson(in).Cmq_cV == Approx(d.Cmq_cV).epsilon(1e-15));
  in.vbar_ratio = 0.5;
  CHECK(ericsson(in).Cmalphadot_cV == Approx(2 * d.Cmalphadot_cV).epsilon(1e-15));
  // An afterbody that feels nothing gives nothing.
  EricssonInput none;
  none.CLbar_alpha = -1.4;
  none.Cmbar_alpha = -0.2;
  const EricssonDerivatives z = ericsson(none);
  CHECK(z.CS_alpha == 0.0);
  CHECK(z.Cmq_cV == 0.0);
  CHECK(z.Cmalphadot_cV == 0.0);
  CHECK(z.CL_alpha == -1.4);
  CHECK(z.Cm_alpha == -0.2);
  // V_bar <= 0 is bad input.
  none.vbar_ratio = 0.0;
  CHECK_THROWS_AS(ericsson(none), InputError);
  none.vbar_ratio = -1.0;
  CHECK_THROWS_AS(ericsson(none), InputError);
}

TEST_CASE("ericsson: the lag applied to a coefficient is (6.31) for a fixed arm", "[ericsson]") {
  // lagged() with X = xi_S C_S (X,aS = xi_S C_S,aS, X,aN = xi_S C_S,aN) must give (6.31)'s C_m
  // terms; and by hand: X_q = -(xi_S X,aS + xi_N X,aN), X_alphadot = -(xi_N - xi_S)/(V_bar/V) X,aN.
  const EricssonInput in = split_afterbody(0.0, 0.0, 0.0, 0.8);
  const EricssonDerivatives e = ericsson(in);
  const LaggedCoefficient m = lagged(in.xi_S * in.dCS_dalphaS, in.xi_S * in.dCS_dalphaN, in.xi_S, in.xi_N, 0.8);
  CHECK(m.alpha == Approx(-1.2 * 0.5).epsilon(1e-15));
  CHECK(m.alpha == Approx(e.Cm_alpha - in.Cmbar_alpha).epsilon(1e-15));
  CHECK(m.q_cV == Approx(e.Cmq_cV).epsilon(1e-15));
  CHECK(m.alphadot_cV == Approx(e.Cmalphadot_cV).epsilon(1e-15));
  const LaggedCoefficient x = lagged(0.7, -0.3, -0.5, 0.9, 2.0);
  CHECK(x.alpha == Approx(0.4).epsilon(1e-15));
  CHECK(x.q_cV == Approx(-(-0.5 * 0.7 + 0.9 * -0.3)).epsilon(1e-15));
  CHECK(x.alphadot_cV == Approx(-(0.9 + 0.5) / 2.0 * -0.3).epsilon(1e-15));
  CHECK_THROWS_AS(lagged(1, 1, -1, 1, 0.0), InputError);
}

TEST_CASE("ericsson: rate conventions", "[ericsson]") {
  // x_2VD = (2V/D) dC/dq over x_cV = (V/c) dC/dq = 2c/D: 1 for D = 2c, 2 for D = c.
  CHECK(force_rate_2VD_from_cV(-1.0, 1.143, 2.286) == Approx(-1.0).epsilon(1e-15));
  CHECK(force_rate_2VD_from_cV(1.0, 1.0, 1.0) == 2.0);
}

TEST_CASE("stability: the report's Gemini numbers (6.15)-(6.16)", "[stability]") {
  // S 4.1043 m^2, c 1.143 m, m 2178 kg, I_y = m c^2, C_m_alpha -0.2: omega_n = 1.816e-2 sqrt(q),
  // 2.568 rad/s at q = 20000 Pa (6.15). With |C_L_alpha - (m c^2/I)(C_mq + C_malphadot)| = 2,
  // zeta = 0.07338 sqrt(rho): 4.45e-3 at rho = 3.68e-3 kg/m^3 (6.16). Print precision.
  const double S = 4.1043, c = 1.143, m = 2178, I = m * c * c;
  FlightCondition f{20000, 3.68e-3, std::sqrt(2 * 20000 / 3.68e-3), m, I};
  // C_L_alpha -1.4 and C_mq + C_malphadot = -3.4 make the corrected bracket +2 (stable).
  const StabilityPicture p = stability(f, S, c, -1.4, -0.2, -3.4, 0.0);
  CHECK(p.omega_n_rad_s == Approx(2.568).epsilon(0).margin(5e-4));
  CHECK(p.zeta == Approx(4.45e-3).epsilon(0).margin(5e-6));
  CHECK(p.static_stable);
  CHECK(p.dynamic_stable);
  // The corrected dynamic condition (6.12)': C_mq + C_malphadot < (I/(m c^2)) C_L_alpha = -1.4.
  CHECK_FALSE(stability(f, S, c, -1.4, -0.2, -1.3, 0.0).dynamic_stable);
  CHECK(stability(f, S, c, -1.4, -0.2, -1.5, 0.0).dynamic_stable);
  // A positive C_m_alpha is statically unstable: no frequency.
  const StabilityPicture u = stability(f, S, c, -1.4, +0.2, -3.4, 0.0);
  CHECK_FALSE(u.static_stable);
  CHECK(std::isnan(u.omega_n_rad_s));
  FlightCondition bad = f;
  bad.Iy_kg_m2 = 0;
  CHECK_THROWS_AS(stability(bad, S, c, -1.4, -0.2, -3.4, 0.0), InputError);
}
