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

/// The Gemini re-entry module and its mission, TR-651, SI units: the reference quantities and
/// CG of case_preset("gemini") (sec. 6.3), the mass 2178 kg (secs. 5.2, 6.3) and the pitch
/// inertia I_y = m c^2 (the report's estimate, sec. 6.3), the Gemini XII orbit 287.06 x
/// 260.76 km (apogee x perigee height) and its deorbit burn of 97.6 m/s (ch. 3, sec. 6.1).
struct GeminiCase {
  static constexpr double area_m2 = 4.1043;    ///< pi 1.143^2, the heat shield's projected area
  static constexpr double length_m = 1.143;    ///< the maximum radius
  static constexpr double cg_x_m = -1.145;     ///< 1.145 m aft of the nose (x_B forward)
  static constexpr double cg_z_m = 0.038;      ///< toward +z_B
  static constexpr double mach = 20.0;
  static constexpr double mass_kg = 2178.0;
  static constexpr double pitch_inertia_kg_m2 = mass_kg * length_m * length_m;
  /// m c^2 as the report prints it (sec. 6.3), the tunnel's flight condition for similarity.
  static constexpr double pitch_inertia_printed_kg_m2 = 2845.0;
  static constexpr double apogee_height_m = 287.06e3;
  static constexpr double perigee_height_m = 260.76e3;
  static constexpr double deorbit_dv_m_s = 97.6;
};

}  // namespace capsule::aero
