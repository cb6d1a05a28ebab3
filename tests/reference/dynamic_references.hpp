#pragma once
// References for the dynamic derivatives that do not go through the program's own split-model
// experiment, lag relations, tables or tunnel: closed forms derived by hand below. Shared by the
// aero, windtunnel and CLI tests.
//
// 1. A sphere's rotation about a point P (the heat shield of a sharp-shouldered capsule is a
//    spherical segment). On a sphere of centre O, rotation about O moves no surface point along
//    its normal (n . (omega x (r - O)) = 0), so pitching at q about P is, point by point, the
//    sphere translating with its centre's velocity: the stream
//      u / V = v_hat + q_hat g,   g = (y_B x l) / c,   l = O - P,   q_hat = q c / V,
//    and Cp = Cp_max (n . u)^2 / V^2 = |u/V|^2 Cp(u_hat). Hence CF(q_hat) = |u/V|^2 CF(alpha(u)),
//    and at beta = 0 (g lies in the x-z plane spanned by v_hat and z_W = d v_hat / d alpha)
//      dCF/dq_hat = 2 (v_hat . g) CF + (z_W . g) dCF/dalpha,
//    with every pressure force through O: C_m_q = (l_z dCF_x - l_x dCF_z) / c.
//
// 2. A manufactured afterbody: C_S(alpha_S, alpha_N) = C_S0 + a (alpha_S - alpha0) + b (alpha_N -
//    alpha0), a normal force at a fixed station x_S (a bilinear table reproduces it exactly). By
//    hand, with the lumped hypothesis (TR-651 (6.26)-(6.29) with the corrected sign of (6.26), docs/tr651.md):
//    the afterbody's moment about the CG is C_m = xi_S C_S, xi = (x - x_CG)/c; its local incidence
//    now is alpha_S = alpha - xi_S q_hat, and the front panel's edge, Delta t = (x_N - x_S)/V_bar
//    ago, was at alpha_N = alpha - (V Delta t/c) alphadot_hat - xi_N q_hat (theta'' ~ 0). So
//      C_m = xi_S [C_S0 + (a + b) Delta alpha - (a xi_S + b xi_N) q_hat - b (V Delta t / c) alphadot_hat]
//    and C_m_alpha = xi_S (a + b), C_m_q = -xi_S (a xi_S + b xi_N), C_m_alphadot = -xi_S b (V Delta t/c),
//    V Delta t / c = (xi_N - xi_S) / (V_bar / V). Its lift C_L = C_S cos(alpha) (a force normal to
//    the afterbody's axis) gives C_L_alpha = (a + b) cos(alpha0) - C_S(alpha0) sin(alpha0).
#include <cmath>
#include <memory>

#include <Eigen/Core>

#include "capsule/common/angles.hpp"
#include "capsule/aero/afterbody.hpp"
#include "capsule/aero/reference/newtonian.hpp"

namespace capsule::test_reference {

/// Rate derivatives (per unit q c/V) of a body whose every pressure force passes through O, from
/// its C_A, C_N (reference area S, body axes) and their alpha derivatives, pitching about P with
/// l = O - P (identity 1).
struct SphereCentreRate {
  double Cm_q, CN_q, CA_q;
};
inline SphereCentreRate sphere_centre_rate(double alpha, double CA, double CN, double CA_a, double CN_a,
                                           const Eigen::Vector3d& l, double c) {
  const Eigen::Vector3d v(std::cos(alpha), 0, std::sin(alpha)), zW(-std::sin(alpha), 0, std::cos(alpha));
  const Eigen::Vector3d g = Eigen::Vector3d::UnitY().cross(l) / c;
  const Eigen::Vector3d CF(-CA, 0, -CN), CF_a(-CA_a, 0, -CN_a);
  const Eigen::Vector3d dCF = 2 * v.dot(g) * CF + zW.dot(g) * CF_a;
  return {(l.z() * dCF.x() - l.x() * dCF.z()) / c, -dCF.z(), -dCF.x()};
}

/// A fully wetted spherical cap (sphere radius Rn, base radius Rb, apex at the origin, axis -x_B)
/// pitching about P: its closed-form C_A, C_N (reference/newtonian.hpp, on its base area) and their
/// alpha derivatives
///   C_A_a = Cp cos a sin a [sin^2 t / 2 - (1 + cos^2 t)],  C_N_a = Cp cos 2a sin^2 t / 2,
/// rescaled to the reference area S, through identity 1.
inline SphereCentreRate spherical_cap_rate(double cp_max, double Rn, double Rb, double alpha, const Eigen::Vector3d& P,
                                           double S, double c) {
  const double t = std::asin(Rb / Rn), st2 = std::pow(std::sin(t), 2), ct2 = std::pow(std::cos(t), 2);
  const double sa = std::sin(alpha), ca = std::cos(alpha);
  const double area_ratio = kPi * Rb * Rb / S;
  const auto k = aero::reference::spherical_cap(cp_max, t, alpha);
  const double CA_a = cp_max * ca * sa * (st2 / 2 - (1 + ct2)), CN_a = cp_max * std::cos(2 * alpha) * st2 / 2;
  return sphere_centre_rate(alpha, k.CA * area_ratio, k.CN * area_ratio, CA_a * area_ratio, CN_a * area_ratio,
                            Eigen::Vector3d(-Rn, 0, 0) - P, c);
}

/// The manufactured afterbody of identity 2.
struct LinearAfterbody {
  double alpha0_rad = 0.0;
  double CS0 = 0.0;
  double a = 0.0, b = 0.0;  ///< dC_S/dalpha_S, dC_S/dalpha_N, per rad
  double xS_m = 0.0;

  double CS(double aS, double aN) const { return CS0 + a * (aS - alpha0_rad) + b * (aN - alpha0_rad); }
  /// As the table model's data on [lo, hi]^2 (one bilinear cell reproduces a linear function).
  aero::AfterbodyModel model(double lo_rad, double hi_rad) const {
    auto t = std::make_shared<aero::AfterbodyTable>();
    t->alpha_S_rad = {lo_rad, hi_rad};
    t->alpha_N_rad = {lo_rad, hi_rad};
    for (double s : t->alpha_S_rad)
      for (double n : t->alpha_N_rad) {
        t->CS.push_back(CS(s, n));
        t->xS_m.push_back(xS_m);
      }
    aero::AfterbodyModel m;
    m.kind = aero::AfterbodyModel::Kind::table;
    m.table = std::move(t);
    return m;
  }
  /// The same as the table model's 2-D CSV (docs/dynamic_stability.md), angles in degrees.
  std::string csv(double lo_deg, double hi_deg) const {
    const double d = kDeg;
    std::string out = "# a manufactured afterbody: C_S linear in alpha_S and alpha_N at a fixed x_S\n"
                      "alpha_S_deg,alpha_N_deg,CS,xS_m\n";
    char line[160];
    for (double s : {lo_deg, hi_deg})
      for (double n : {lo_deg, hi_deg}) {
        std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g\n", s, n, CS(s * d, n * d), xS_m);
        out += line;
      }
    return out;
  }
};

/// The afterbody the identity-2 tests share: trim at 14 deg, C_S0 = 0.05, a = 0.2 and b = 0.4 per
/// rad (a strong dependence on the front panel: a large lag term), x_S = -2.5 m (aft of the CG).
inline LinearAfterbody gemini_linear_afterbody() {
  return {.alpha0_rad = 14 * kDeg, .CS0 = 0.05, .a = 0.2, .b = 0.4, .xS_m = -2.5};
}

/// Identity 2's derivatives at alpha0 for a reference (CG ref.point_B, length c), the front panel's
/// edge at x_N and V_bar / V.
struct LinearAfterbodyDerivatives {
  double xi_S, xi_N, lag_V_dt_over_c;
  double Cm_alpha, Cmq_cV, Cmalphadot_cV;
  double CL_alpha;                 ///< the afterbody's own
  double CL_alpha_dropped_by_6_31; ///< -C_S0 sin(alpha0): what (6.31)'s C_S_alpha cos(alpha0) leaves out
};
inline LinearAfterbodyDerivatives linear_afterbody_derivatives(const LinearAfterbody& m, const aero::Reference& ref,
                                                               double x_N_m, double vbar_ratio) {
  LinearAfterbodyDerivatives d{};
  d.xi_S = (m.xS_m - ref.point_B.x()) / ref.length_m;
  d.xi_N = (x_N_m - ref.point_B.x()) / ref.length_m;
  d.lag_V_dt_over_c = (d.xi_N - d.xi_S) / vbar_ratio;
  d.Cm_alpha = d.xi_S * (m.a + m.b);
  d.Cmq_cV = -d.xi_S * (m.a * d.xi_S + m.b * d.xi_N);
  d.Cmalphadot_cV = -d.xi_S * m.b * d.lag_V_dt_over_c;
  d.CL_alpha = (m.a + m.b) * std::cos(m.alpha0_rad) - m.CS0 * std::sin(m.alpha0_rad);
  d.CL_alpha_dropped_by_6_31 = -m.CS0 * std::sin(m.alpha0_rad);
  return d;
}

/// The Gemini preset's heat shield (TR-651's Gemini: R_n = 3.658 m, D = 2.286 m, sharp shoulder)
/// and its edge: x_N = -(R_n - sqrt(R_n^2 - R_b^2)).
inline constexpr double kGeminiRn = 3.658, kGeminiRb = 1.143;
inline double gemini_x_N_m() { return -(kGeminiRn - std::sqrt(kGeminiRn * kGeminiRn - kGeminiRb * kGeminiRb)); }

/// The faceting scale of a panel sum at n azimuthal segments (errors fall as (pi/n)^2).
inline double faceting(int n) { return std::pow(kPi / n, 2); }
/// Measured: a cap's C_m_q errs by 1.8 (pi/n)^2 relative at n = 45..180 (tests/aero/
/// test_rate_derivatives.cpp, "spherical cap"); 3 leaves a margin of 1.6.
inline constexpr double kCapRateTol = 3.0;

}  // namespace capsule::test_reference
