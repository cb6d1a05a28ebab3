#pragma once
// The project's one definition of pi and of the degree: every file that converts angles takes
// them from here. Computations are in radians (docs/notation.md); degrees live at the edges
// (flags, case files, printed tables), converted with these.
#include <numbers>

namespace capsule {

inline constexpr double kPi = std::numbers::pi;
/// Radians per degree: `deg * kDeg` is radians, `rad / kDeg` degrees.
inline constexpr double kDeg = std::numbers::pi / 180.0;

constexpr double deg_to_rad(double deg) { return deg * kDeg; }
constexpr double rad_to_deg(double rad) { return rad * (180.0 / std::numbers::pi); }

}  // namespace capsule
