#pragma once
// The test section of a hypersonic blow-down tunnel: free-stream state from the Mach number,
// the dynamic pressure and the stagnation (or static) temperature, for a calorically perfect
// gas. SI.
#include <optional>
#include <ostream>

#include "capsule/aero/flow.hpp"

namespace capsule::windtunnel {

struct TestSectionSpec {
  double mach = 10.0;
  double gamma = 1.4;
  double q_Pa = 0.0;                  ///< free-stream dynamic pressure
  double T0_K = 500.0;                ///< stagnation temperature (used unless T_K is given)
  std::optional<double> T_K;          ///< static temperature instead
  double gas_constant_J_kgK = 287.05; ///< air
  /// Throws capsule::InputError of field "mach", "q_Pa", "T0_K", "gamma" for impossible values.
  void validate() const;
};

struct TestSection {
  double mach = 0, gamma = 0;
  double q_Pa = 0, p_Pa = 0;          ///< dynamic and static pressure
  double T_K = 0, T0_K = 0;           ///< static and stagnation temperature
  double a_m_s = 0, V_m_s = 0;        ///< speed of sound, flow speed
  double rho_kg_m3 = 0;
  double mu_Pa_s = 0;                 ///< Sutherland's law at T (below its range at a few tens of K: said in the output)
  double reynolds_per_m = 0;          ///< rho V / mu
};
std::ostream& operator<<(std::ostream& os, const TestSection& s);

/// T = T0 / (1 + (gamma-1)/2 M^2), a = sqrt(gamma R T), V = M a, p = q / (gamma M^2 / 2),
/// rho = p / (R T), Re/m = rho V / mu.
TestSection test_section(const TestSectionSpec& spec);
/// The test section running `flow`'s Mach number and gamma at dynamic pressure `q_Pa` and the
/// stagnation temperature `T0_K` (or the static temperature `T_K`, when given), in air: the tunnel
/// of a run of the program and of the Python module (TestSectionSpec's checks).
TestSection test_section(const aero::FlowCondition& flow, double q_Pa, double T0_K, const std::optional<double>& T_K);

}  // namespace capsule::windtunnel
