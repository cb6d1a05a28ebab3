#pragma once
// Named cases: reference quantities and moment reference of known vehicles, so that
// `capsule trim --shape gemini --case gemini --mach 20` works as is. The Gemini case of
// TR-651 is defined here once (aerodynamics, vehicle and mission); every library and program
// reads it from here.
#include <string>
#include <string_view>
#include <vector>

#include "capsule/aero/trim.hpp"

namespace capsule::aero {

/// "gemini": S = 4.1043 m^2 (pi 1.143^2, the heat shield's projected area), c = 1.143 m
/// (the maximum radius), CG 1.145 m aft of the nose and 0.038 m toward +z_B (TR-651 sec.
/// 6.2-6.3; the 1/10 model of its ref. 10); modified Newtonian, M = 20, gamma = 1.4.
/// Throws capsule::InputError about the field "case" listing the known cases otherwise.
AeroCase case_preset(std::string_view name);
std::vector<std::string> case_names();

/// The Gemini re-entry module and its mission, TR-651: mass 2178 kg (secs. 5.2, 6.3), the
/// Gemini XII orbit 287.06 x 260.76 km (apogee x perigee height) and its deorbit burn of
/// 97.6 m/s (ch. 3, sec. 6.1). SI units.
struct GeminiCase {
  static constexpr double mass_kg = 2178.0;
  static constexpr double apogee_height_m = 287.06e3;
  static constexpr double perigee_height_m = 260.76e3;
  static constexpr double deorbit_dv_m_s = 97.6;
};

}  // namespace capsule::aero
