#pragma once
#include "capsule/common/angles.hpp"
// The Earth and the physical constants of the flight models, SI. The values are the report's
// (TR-651 chs. 3-5; docs/tr651.md, "The report's constants") so that its worked numbers can be
// reproduced; a study that wants WGS-84 passes its own Planet.

namespace capsule::dynamics {

/// A spherical, rotating planet with a J2 term (for the Euler-Hill correction only).
struct Planet {
  double mu_m3_s2 = 398604.0e9;   ///< gravitational parameter (report: 398604 km^3/s^2)
  double radius_m = 6378.16e3;    ///< spherical radius (report: equatorial 6378.16 km)
  double omega_rad_s = 7.2921e-5; ///< sidereal rotation rate. [SLIP 8] Sec. 4.1a prints
                                  ///< 7.2722e-5 (2 pi / solar day); Table 4.1 needs this one.
  double j2 = 0.001082;
};

/// The report's Earth.
inline constexpr Planet kReportEarth{};
/// The rotation rate the report prints in sec. 4.1a by mistake (2 pi / 86400 s); kept only so
/// that a test can show it does not reproduce Table 4.1.
inline constexpr double kSolarDayRate_rad_s = 7.2722e-5;

inline constexpr double kStandardGravity_m_s2 = 9.80665;        ///< g0, exact by definition
inline constexpr double kStefanBoltzmann_W_m2K4 = 5.670374419e-8;  ///< CODATA 2018, exact
/// International Table kilocalorie. The report's heat fluxes are in kcal/(m^2 s); its
/// sigma = 13.54e-12 kcal/(m^2 s K^4) is 5.669e-8 W/(m^2 K^4) in this unit (0.03 % from CODATA).
inline constexpr double kJoulePerKcal = 4186.8;

}  // namespace capsule::dynamics
