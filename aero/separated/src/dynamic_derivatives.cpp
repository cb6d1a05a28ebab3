#include "capsule/aero/dynamic_derivatives.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "capsule/common/error.hpp"

namespace capsule::aero {

void EricssonInput::validate() const {
  if (!(std::isfinite(vbar_ratio) && vbar_ratio > 0))
    throw InputError("vbar_ratio", "V_bar / V must be a positive number, got " + std::to_string(vbar_ratio));
}

EricssonDerivatives ericsson(const EricssonInput& in) {
  in.validate();
  EricssonDerivatives d;
  const double aS = in.dCS_dalphaS, aN = in.dCS_dalphaN;
  d.CS_alpha = aS + aN;
  d.CS_q_cV = -(in.xi_S * aS + in.xi_N * aN);
  d.lag_V_over_c = (in.xi_N - in.xi_S) / in.vbar_ratio;
  d.CS_alphadot_cV = -d.lag_V_over_c * aN;
  const double arm = 0.0 - in.xi_S;  // xi_CG - xi_S
  d.CL_alpha = in.CLbar_alpha + d.CS_alpha * std::cos(in.alpha0_rad);
  d.Cm_alpha = in.Cmbar_alpha - d.CS_alpha * arm;
  d.Cmq_cV = -d.CS_q_cV * arm;
  d.Cmalphadot_cV = -d.CS_alphadot_cV * arm;
  return d;
}

LaggedCoefficient lagged(double X_aS, double X_aN, double xi_S, double xi_N, double vbar_ratio) {
  EricssonInput check;
  check.vbar_ratio = vbar_ratio;
  check.validate();
  LaggedCoefficient x;
  x.alpha = X_aS + X_aN;
  x.q_cV = -(xi_S * X_aS + xi_N * X_aN);
  x.alphadot_cV = -(xi_N - xi_S) / vbar_ratio * X_aN;
  return x;
}

std::ostream& operator<<(std::ostream& os, const EricssonDerivatives& d) {
  return os << "EricssonDerivatives{CS_alpha " << d.CS_alpha << ", CS_q " << d.CS_q_cV << ", CS_alphadot "
            << d.CS_alphadot_cV << ", CL_alpha " << d.CL_alpha << ", Cm_alpha " << d.Cm_alpha << ", Cmq " << d.Cmq_cV
            << ", Cmalphadot " << d.Cmalphadot_cV << "}";
}

double force_rate_2VD_from_cV(double x, double c, double D) { return x * 2.0 * c / D; }

void FlightCondition::validate() const {
  auto ok = [](double v) { return std::isfinite(v) && v > 0; };
  auto positive = [&](double v, const char* field) {
    if (!ok(v)) throw InputError(field, "must be a positive number, got " + std::to_string(v));
  };
  positive(q_Pa, "q_Pa");
  positive(rho_kg_m3, "rho");
  // V follows from two fields: the message names both.
  if (!ok(V_m_s))
    throw InputError("q_Pa", "with rho, V = sqrt(2 q / rho) must be a positive number, got " + number_text(V_m_s));
  positive(mass_kg, "mass");
  positive(Iy_kg_m2, "Iy");
}

StabilityPicture stability(const FlightCondition& f, double S, double c, double CL_alpha, double Cm_alpha, double Cmq,
                           double Cmad) {
  f.validate();
  StabilityPicture p;
  const double q = f.q_Pa, V = f.V_m_s, m = f.mass_kg, I = f.Iy_kg_m2;
  p.a = S * q / (m * V) * CL_alpha;
  p.k1 = S * q * c / I * Cm_alpha;
  p.k2 = c / V * S * q * c / I * Cmad;
  p.k3 = c / V * S * q * c / I * Cmq;
  const double w2 = -(p.k1 + p.a * p.k3);
  p.two_zeta_omega_n = p.a - p.k2 - p.k3;
  p.static_stable = w2 > 0;
  p.dynamic_stable = p.two_zeta_omega_n > 0;
  if (p.static_stable) {
    p.omega_n_rad_s = std::sqrt(w2);
    p.zeta = p.two_zeta_omega_n / (2 * p.omega_n_rad_s);
  } else {
    p.omega_n_rad_s = p.zeta = std::numeric_limits<double>::quiet_NaN();
  }
  return p;
}

}  // namespace capsule::aero
