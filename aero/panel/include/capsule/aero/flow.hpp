#pragma once
// Flow conditions: Mach number, ratio of specific heats, attitude, and the stagnation
// pressure coefficient Cp_max of the (modified) Newtonian law.
#include <ostream>
#include <string>
#include <string_view>

namespace capsule::aero {

/// Angle of attack and sideslip, radians. The capsule's velocity relative to the air in
/// body axes is V (cos a cos b, sin b, sin a cos b) (docs/notation.md).
struct Attitude {
  double alpha_rad = 0.0;
  double beta_rad = 0.0;
};

/// How Cp_max is chosen: Newtonian (2), modified Newtonian (Rayleigh pitot formula), or given.
enum class CpMaxLaw { newtonian, modified, given };

struct FlowCondition {
  double mach = 20.0;
  double gamma = 1.4;
  CpMaxLaw cp_max_law = CpMaxLaw::modified;
  double cp_max_given = 0.0;  ///< used when cp_max_law == given

  /// Throws capsule::InputError unless: Mach finite and > 0 (> 1 for the modified law),
  /// gamma finite and > 1, a given Cp_max finite and > 0.
  void validate() const;
};

/// Stagnation-pressure coefficient behind a normal shock (Rayleigh pitot formula;
/// Lees' modified Newtonian): 1.8316709773875 at M = 10, gamma = 1.4; 1.8394 as M -> inf.
/// Throws capsule::InputError for M <= 1 or gamma <= 1. `mach` may be +infinity.
double rayleigh_pitot_cp_max(double mach, double gamma);

/// Sutherland's law for air (the U.S. Standard Atmosphere's constants): mu = 1.458e-6 T^1.5 /
/// (T + 110.4 K), Pa s.
double sutherland_viscosity_Pa_s(double temperature_K);

/// The Cp_max of a validated condition.
double cp_max(const FlowCondition& flow);

/// Parses "newtonian", "modified" or a positive number (a given Cp_max).
FlowCondition with_cp_max_law(FlowCondition flow, std::string_view text);
std::string to_string(CpMaxLaw law);
/// A Mach number as file names and summaries show it: "inf", or six significant digits ("20").
std::string mach_text(double mach);

std::ostream& operator<<(std::ostream& os, const FlowCondition& flow);
std::ostream& operator<<(std::ostream& os, const Attitude& att);

}  // namespace capsule::aero
