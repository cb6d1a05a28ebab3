#include "capsule/windtunnel/test_section.hpp"

#include <cmath>
#include <string>

#include "capsule/aero/flow.hpp"
#include "capsule/common/error.hpp"

namespace capsule::windtunnel {

void TestSectionSpec::validate() const {
  auto bad = [](const char* field, const std::string& what, double v) {
    throw InputError(field, what + ", got " + std::to_string(v));
  };
  if (!(std::isfinite(mach) && mach > 0 && mach < 100)) bad("mach", "the tunnel Mach number must lie in (0, 100)", mach);
  if (!(std::isfinite(gamma) && gamma > 1 && gamma < 2)) bad("gamma", "must lie in (1, 2)", gamma);
  if (!(std::isfinite(q_Pa) && q_Pa > 0)) bad("q_Pa", "the dynamic pressure must be positive", q_Pa);
  if (T_K) {
    if (!(std::isfinite(*T_K) && *T_K > 0)) bad("T_K", "the static temperature must be positive", *T_K);
  } else if (!(std::isfinite(T0_K) && T0_K > 0)) {
    bad("T0_K", "the stagnation temperature must be positive", T0_K);
  }
  if (!(std::isfinite(gas_constant_J_kgK) && gas_constant_J_kgK > 0)) throw InputError("gas constant: must be positive, got " + std::to_string(gas_constant_J_kgK));
}

TestSection test_section(const TestSectionSpec& spec) {
  spec.validate();
  TestSection s;
  s.mach = spec.mach;
  s.gamma = spec.gamma;
  s.q_Pa = spec.q_Pa;
  const double g = spec.gamma, M = spec.mach, R = spec.gas_constant_J_kgK;
  const double ratio = 1 + 0.5 * (g - 1) * M * M;
  s.T_K = spec.T_K ? *spec.T_K : spec.T0_K / ratio;
  s.T0_K = s.T_K * ratio;
  s.a_m_s = std::sqrt(g * R * s.T_K);
  s.V_m_s = M * s.a_m_s;
  s.p_Pa = spec.q_Pa / (0.5 * g * M * M);
  s.rho_kg_m3 = s.p_Pa / (R * s.T_K);
  s.mu_Pa_s = aero::sutherland_viscosity_Pa_s(s.T_K);
  s.reynolds_per_m = s.rho_kg_m3 * s.V_m_s / s.mu_Pa_s;
  return s;
}

TestSection test_section(const aero::FlowCondition& flow, double q_Pa, double T0_K, const std::optional<double>& T_K) {
  TestSectionSpec spec;
  spec.mach = flow.mach;
  spec.gamma = flow.gamma;
  spec.q_Pa = q_Pa;
  spec.T0_K = T0_K;
  spec.T_K = T_K;
  return test_section(spec);
}

std::ostream& operator<<(std::ostream& os, const TestSection& s) {
  return os << "TestSection{M " << s.mach << ", q " << s.q_Pa << " Pa, p " << s.p_Pa << " Pa, T " << s.T_K << " K, V "
            << s.V_m_s << " m/s, rho " << s.rho_kg_m3 << " kg/m^3, Re/m " << s.reynolds_per_m << "}";
}

}  // namespace capsule::windtunnel
