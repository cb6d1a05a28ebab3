#pragma once
// Dynamic derivatives by Ericsson's lumped time-lag model (TR-651 sec. 6.4, (6.26)-(6.31), with
// the corrections of docs/tr651.md: the minus sign of (6.26), the partial of C_S_q, the V/V_bar
// of C_S_alphadot), the capsule's stability at a flight condition (sec. 6.3, (6.9)-(6.14) with
// the corrected sign of (6.8)), and the rate conventions (docs/dynamic_stability.md).
//
// Rates are non-dimensional with c/V (the report: C_m_q = (V/c) dC_m/d(theta-dot)); names
// ending in _cV carry that convention, _2VD NASA's (moment reference length D, rate q D/(2V)).
#include <ostream>

namespace capsule::aero {

struct EricssonInput {
  double dCS_dalphaS = 0.0;  ///< C_S,aS per rad, at alpha0 (split-model experiment)
  double dCS_dalphaN = 0.0;  ///< C_S,aN per rad
  double xi_S = 0.0;         ///< (x_S - x_CG)/c, < 0 (afterbody force aft of the CG)
  double xi_N = 0.0;         ///< (x_N - x_CG)/c, > 0 (front-panel edge ahead of the CG)
  double alpha0_rad = 0.0;
  double CLbar_alpha = 0.0;  ///< the front panel's own C_L_alpha, per rad
  double Cmbar_alpha = 0.0;  ///< the front panel's own C_m_alpha about the CG, per rad
  double vbar_ratio = 1.0;   ///< V_bar / V_inf, the mean convective speed past the shoulder; > 0
  /// Throws capsule::InputError of field "vbar_ratio" for V_bar/V <= 0 or NaN.
  void validate() const;
};

struct EricssonDerivatives {
  double CS_alpha = 0.0;        ///< (6.30): C_S,aS + C_S,aN
  double CS_q_cV = 0.0;         ///< (6.30): -(xi_S C_S,aS + xi_N C_S,aN)  (the report's C_S_thetadot)
  double CS_alphadot_cV = 0.0;  ///< (6.30): -(V/V_bar)(xi_N - xi_S) C_S,aN
  double lag_V_over_c = 0.0;    ///< V Delta t / c = (V/V_bar)(xi_N - xi_S): the convective lag
  double CL_alpha = 0.0;        ///< (6.31): CLbar_alpha + C_S_alpha cos(alpha0)
  double Cm_alpha = 0.0;        ///< (6.31): Cmbar_alpha - C_S_alpha (xi_CG - xi_S), xi_CG = 0
  double Cmq_cV = 0.0;          ///< (6.31): -C_S_q (xi_CG - xi_S)
  double Cmalphadot_cV = 0.0;   ///< (6.31): -C_S_alphadot (xi_CG - xi_S)
};
std::ostream& operator<<(std::ostream& os, const EricssonDerivatives& d);
EricssonDerivatives ericsson(const EricssonInput& in);

/// The lumped time-lag hypothesis of (6.26)-(6.29) applied to one of the afterbody's own
/// coefficients X (its C_m about the CG, its C_L) instead of to C_S at the fixed arm of (6.31):
/// Delta X(t) = X,aS Delta alpha_S(t) + X,aN Delta alpha_N(t - Delta t), with the local incidences
/// Delta alpha_S = Delta alpha - xi_S q_hat and Delta alpha_N(t - dt) = Delta alpha - (V dt/c)
/// alphadot_hat - xi_N q_hat, gives
///   X_alpha = X,aS + X,aN,   X_q = -(xi_S X,aS + xi_N X,aN),   X_alphadot = -(V dt/c) X,aN,
/// V dt / c = (xi_N - xi_S) / (V_bar / V). With X = xi_S C_S (the action point fixed, no axial
/// force) this is (6.31); the difference is what (6.31) drops: the motion of x_S with the
/// attitudes, the moment of the afterbody's axial force about a CG off the axis, and in C_L the
/// terms -C_S0 sin(alpha0) and the axial force's lift. It is the linearisation of the time-domain
/// model the virtual tunnel runs (windtunnel/tunnel.hpp). Throws InputError of field "vbar_ratio".
struct LaggedCoefficient {
  double alpha = 0.0;        ///< per rad
  double q_cV = 0.0;         ///< per unit q c/V
  double alphadot_cV = 0.0;  ///< per unit alphadot c/V
};
LaggedCoefficient lagged(double X_aS, double X_aN, double xi_S, double xi_N, double vbar_ratio);

/// Force rate derivatives from the report's convention (rate c/V) to NASA's (rate D/(2V); the same
/// S): x_2VD = x_cV * 2c / D. (Moment rate derivatives: cmq_2VD_from_cV, rate_derivatives.hpp.)
double force_rate_2VD_from_cV(double x_cV, double c_m, double D_m);

/// A flight condition for the stability picture.
struct FlightCondition {
  double q_Pa = 0.0, rho_kg_m3 = 0.0, V_m_s = 0.0, mass_kg = 0.0, Iy_kg_m2 = 0.0;
  /// Throws capsule::InputError of field "q_Pa", "rho", "mass", "Iy" for non-positive values (V: naming both flags).
  void validate() const;
};

/// The pitching motion about trim at one flight condition, with the corrected signs (docs/tr651.md):
///   Delta alpha'' + (a - k2 - k3) Delta alpha' - (k1 + a k3) Delta alpha = 0,
///   a = (S q/(m V)) C_L_alpha, k1 = (S q c/I) C_m_alpha, k2 = (c/V)(S q c/I) C_m_alphadot,
///   k3 = (c/V)(S q c/I) C_m_q;
///   omega_n^2 = -(k1 + a k3)  (6.13),   2 zeta omega_n = (S q/(m V)) [C_L_alpha - (m c^2/I)(C_mq + C_malphadot)]  (6.14 corrected);
///   static stability (6.11)': k1 + a k3 < 0;  dynamic stability (6.12)': a - k2 - k3 > 0.
struct StabilityPicture {
  double omega_n_rad_s = 0.0;  ///< NaN when statically unstable
  double zeta = 0.0;           ///< NaN when statically unstable
  double two_zeta_omega_n = 0.0;
  double a = 0.0, k1 = 0.0, k2 = 0.0, k3 = 0.0;
  bool static_stable = false;
  bool dynamic_stable = false;
};
StabilityPicture stability(const FlightCondition& flight, double S_m2, double c_m, double CL_alpha, double Cm_alpha,
                           double Cmq_cV, double Cmalphadot_cV);

}  // namespace capsule::aero
