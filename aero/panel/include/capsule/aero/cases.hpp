#pragma once
// Named cases: reference quantities and moment reference of known vehicles, so that
// `capsule trim --shape gemini --case gemini --mach 20` works as is.
#include <string>
#include <string_view>
#include <vector>

#include "capsule/aero/trim.hpp"

namespace capsule::aero {

/// "gemini": S = 4.1043 m^2 (pi 1.143^2, the heat shield's projected area), c = 1.143 m
/// (the maximum radius), CG 1.145 m aft of the nose and 0.038 m toward +z_B (TR-651 sec.
/// 6.2-6.3; the 1/10 model of its ref. 10); modified Newtonian, M = 20, gamma = 1.4.
/// Throws capsule::InputError listing the known cases otherwise.
AeroCase case_preset(std::string_view name);
std::vector<std::string> case_names();

}  // namespace capsule::aero
