#include "capsule/aero/flow.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <sstream>

#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/names.hpp"

namespace capsule::aero {

double rayleigh_pitot_cp_max(double mach, double gamma) {
  if (!(gamma > 1.0) || !std::isfinite(gamma)) throw InputError("gamma", "must be finite and > 1");
  if (!(mach > 1.0))
    throw InputError("mach", "modified Newtonian Cp_max needs M > 1 (Rayleigh pitot formula), got M = " + number_text(mach));
  if (std::isinf(mach)) {
    // M -> infinity: Cp_max -> (2/gamma) [ (gamma+1)^2 / (4 gamma) ]^(gamma/(gamma-1)) * 2 gamma/(gamma+1) / 1
    // i.e. the limit of the bracket divided by M^2.
    const double g = gamma;
    return (2.0 / g) * std::pow((g + 1) * (g + 1) / (4 * g), g / (g - 1)) * (2 * g / (g + 1));
  }
  if (mach > 1e4) {
    // The same formula in x = 1/M^2, which does not overflow (M^2 does above 1e154):
    // Cp_max = (2/g) ( [ (g+1)^2 / (4 g - 2(g-1) x) ]^(g/(g-1)) (2 g + (1 - g) x)/(g+1) - x ).
    const double g = gamma, x = 1.0 / (mach * mach);
    return (2.0 / g) * (std::pow((g + 1) * (g + 1) / (4 * g - 2 * (g - 1) * x), g / (g - 1)) * (2 * g + (1 - g) * x) / (g + 1) - x);
  }
  const double g = gamma, M2 = mach * mach;
  // Rayleigh pitot: Cp_max = 2/(g M^2) ( [ (g+1)^2 M^2 / (4 g M^2 - 2(g-1)) ]^(g/(g-1))
  //                                 * (1 - g + 2 g M^2)/(g+1) - 1 )
  const double bracket = std::pow((g + 1) * (g + 1) * M2 / (4 * g * M2 - 2 * (g - 1)), g / (g - 1));
  return 2.0 / (g * M2) * (bracket * (1 - g + 2 * g * M2) / (g + 1) - 1);
}

double sutherland_viscosity_Pa_s(double temperature_K) {
  constexpr double kBetaS = 1.458e-6;  // kg / (m s K^1/2)
  constexpr double kS = 110.4;         // K
  return kBetaS * std::pow(temperature_K, 1.5) / (temperature_K + kS);
}

void FlowCondition::validate() const {
  if (!std::isfinite(mach) && !(std::isinf(mach) && mach > 0))
    throw InputError("mach", "must be a number > 0 (got " + number_text(mach) + ")");
  if (!(mach > 0.0)) throw InputError("mach", "must be > 0 (got " + number_text(mach) + ")");
  if (!std::isfinite(gamma) || !(gamma > 1.0)) throw InputError("gamma", "must be finite and > 1 (got " + number_text(gamma) + ")");
  if (cp_max_law == CpMaxLaw::modified && !(mach > 1.0))
    throw InputError("mach", "must be > 1 for the modified Newtonian law (got " + number_text(mach) + ")");
  if (cp_max_law == CpMaxLaw::given && (!std::isfinite(cp_max_given) || !(cp_max_given > 0.0)))
    throw InputError("cp_max", "must be 'newtonian', 'modified' or a positive number");
}

double cp_max(const FlowCondition& flow) {
  switch (flow.cp_max_law) {
    case CpMaxLaw::newtonian: return 2.0;
    case CpMaxLaw::modified: return rayleigh_pitot_cp_max(flow.mach, flow.gamma);
    case CpMaxLaw::given: return flow.cp_max_given;
  }
  return 2.0;
}

FlowCondition with_cp_max_law(FlowCondition flow, std::string_view text) {
  if (text == "newtonian") {
    flow.cp_max_law = CpMaxLaw::newtonian;
  } else if (text == "modified") {
    flow.cp_max_law = CpMaxLaw::modified;
  } else {
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v) || !(v > 0.0))
      throw InputError("cp_max", "must be 'newtonian', 'modified' or a positive number (got '" + std::string(text) + "')");
    flow.cp_max_law = CpMaxLaw::given;
    flow.cp_max_given = v;
  }
  return flow;
}

std::string mach_text(double mach) { return std::isinf(mach) ? "inf" : rounded_text(mach); }

std::string to_string(CpMaxLaw law) {
  static constexpr std::array<Named<CpMaxLaw>, 3> kNames{
      {{CpMaxLaw::newtonian, "newtonian"}, {CpMaxLaw::modified, "modified"}, {CpMaxLaw::given, "given"}}};
  return name_of(law, kNames, "given");
}

std::ostream& operator<<(std::ostream& os, const FlowCondition& f) {
  os << "FlowCondition{M " << f.mach << ", gamma " << f.gamma << ", Cp_max " << to_string(f.cp_max_law);
  if (f.cp_max_law == CpMaxLaw::given) os << " " << f.cp_max_given;
  return os << "}";
}

std::ostream& operator<<(std::ostream& os, const Attitude& a) {
  return os << "Attitude{alpha " << a.alpha_rad / kDeg << " deg, beta "
            << a.beta_rad / kDeg << " deg}";
}

}  // namespace capsule::aero
