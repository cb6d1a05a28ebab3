#pragma once
// Closed-form Newtonian results (sphere, flat disc, spherical cap, sharp cone), as library
// code shared by tests, apps and docs. All use Cp = Cp_max sin^2(theta) and Cp = 0 where
// the surface is hidden from the flow; coefficients in the body axes of docs/notation.md
// (C_A along -x_B, C_N along -z_B; positive C_N at positive alpha).
#include <cmath>
#include "capsule/common/angles.hpp"

namespace capsule::aero::reference {

struct AxialNormal {
  double CA = 0.0;
  double CN = 0.0;
};

/// Sphere, reference area pi R^2: C_D = Cp_max / 2 at any attitude, no lift, no moment.
inline double sphere_CD(double cp_max) { return cp_max / 2.0; }

/// Flat disc facing the flow with its axis tilted alpha from the free stream (one face
/// wetted, |alpha| < 90 deg), reference its area: C_A = Cp_max cos^2 alpha, C_N = 0,
/// so C_L = -Cp_max cos^2 a sin a, C_D = Cp_max cos^3 a.
inline AxialNormal flat_disc(double cp_max, double alpha_rad) {
  const double c = std::cos(alpha_rad);
  return {cp_max * c * c, 0.0};
}

/// Spherical cap of half-angle th_c, reference its base area, valid while the whole cap is
/// wetted (alpha <= 90 deg - th_c): C_A = Cp_max [cos^2 a (1 + cos^2 th)/2 + sin^2 a sin^2 th / 4],
/// C_N = Cp_max cos a sin a sin^2 th / 2; the moment about the sphere's centre is zero.
inline AxialNormal spherical_cap(double cp_max, double half_angle_rad, double alpha_rad) {
  const double ca = std::cos(alpha_rad), sa = std::sin(alpha_rad);
  const double ct = std::cos(half_angle_rad), st = std::sin(half_angle_rad);
  return {cp_max * (ca * ca * (1 + ct * ct) / 2 + sa * sa * st * st / 4), cp_max * ca * sa * st * st / 2};
}

/// Sharp cone of half-angle d (reference base area pi L^2 tan^2 d), any alpha in [0, pi/2):
/// a = cos(alpha) sin(d), b = sin(alpha) cos(d), beta0 = pi if alpha <= d else
/// arccos(-tan d / tan alpha); I0 = 2 [a^2 beta0 + 2 a b sin beta0 + b^2 (beta0/2 + sin(2 beta0)/4)],
/// I1 = 2 [a^2 sin beta0 + 2 a b (beta0/2 + sin(2 beta0)/4) + b^2 (sin beta0 - sin^3 beta0 / 3)];
/// C_A = Cp_max I0 / (2 pi), C_N = Cp_max I1 / (2 pi tan d).
inline AxialNormal sharp_cone(double cp_max, double half_angle_rad, double alpha_rad) {
  constexpr double pi = kPi;
  const double d = half_angle_rad;
  const double a = std::cos(alpha_rad) * std::sin(d), b = std::sin(alpha_rad) * std::cos(d);
  const double beta0 = alpha_rad <= d ? pi : std::acos(-std::tan(d) / std::tan(alpha_rad));
  const double sb = std::sin(beta0), s2b = std::sin(2 * beta0);
  const double I0 = 2 * (a * a * beta0 + 2 * a * b * sb + b * b * (beta0 / 2 + s2b / 4));
  const double I1 = 2 * (a * a * sb + 2 * a * b * (beta0 / 2 + s2b / 4) + b * b * (sb - sb * sb * sb / 3));
  return {cp_max * I0 / (2 * pi), cp_max * I1 / (2 * pi * std::tan(d))};
}

/// Centre of pressure of a sharp cone (fully wetted), distance from the apex:
/// 2 L / (3 cos^2 d), reference length L.
inline double sharp_cone_x_cp_from_apex(double length_m, double half_angle_rad) {
  const double c = std::cos(half_angle_rad);
  return 2 * length_m / (3 * c * c);
}

}  // namespace capsule::aero::reference
