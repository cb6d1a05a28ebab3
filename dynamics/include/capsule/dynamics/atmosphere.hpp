#pragma once
// Atmosphere models: density, pressure, temperature and speed of sound against geometric
// altitude above the spherical Earth. SI throughout.
#include <memory>
#include <string>
#include <string_view>

namespace capsule::dynamics {

struct AtmosphereState {
  double density_kg_m3 = 0.0;
  double pressure_Pa = 0.0;
  double temperature_K = 0.0;      ///< kinetic temperature
  double speed_of_sound_m_s = 0.0; ///< sqrt(gamma R T / M) with the local molar mass
  double dynamic_viscosity_Pa_s = 0.0;  ///< Sutherland's law on the temperature
};

/// An atmosphere as a function of geometric altitude h [m]. Implementations are immutable and
/// thread-safe. `density_kg_m3` is the hot path of the entry integrators.
class Atmosphere {
 public:
  virtual ~Atmosphere() = default;
  virtual double density_kg_m3(double altitude_m) const = 0;
  virtual AtmosphereState state(double altitude_m) const = 0;
  /// Highest altitude the model is defined to [m]; above it density_kg_m3 is 0 and state may
  /// throw capsule::InputError.
  virtual double ceiling_m() const = 0;
  virtual std::string name() const = 0;
};

/// The report's exponential model rho = rho0 exp(-beta h), (5.6): rho0 = 1.3906 kg/m^3,
/// 1/beta = 7.163 km. Valid (as the report's fit) from about 20 to 90 km; defined for h >= 0
/// and, as Chapman's theory assumes, continued above.
/// The other state variables are those of the isothermal atmosphere with this scale height:
/// T = g / (beta R_air) with the report's Chapman g = 9.587 m/s^2 (239.2 K), p = rho R_air T.
class ExponentialAtmosphere final : public Atmosphere {
 public:
  static constexpr double kReportRho0_kg_m3 = 1.3906;
  static constexpr double kReportScaleHeight_m = 7163.0;
  static constexpr double kReportGravity_m_s2 = 9.587;

  explicit ExponentialAtmosphere(double rho0_kg_m3 = kReportRho0_kg_m3,
                                 double scale_height_m = kReportScaleHeight_m,
                                 double gravity_m_s2 = kReportGravity_m_s2);
  double density_kg_m3(double altitude_m) const override;
  AtmosphereState state(double altitude_m) const override;
  double ceiling_m() const override;
  std::string name() const override { return "exponential"; }

  double rho0_kg_m3() const { return rho0_; }
  double beta_per_m() const { return 1.0 / scale_height_m_; }
  double scale_height_m() const { return scale_height_m_; }

 private:
  double rho0_;
  double scale_height_m_;
  double temperature_K_;
};

/// The U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562 = NASA-TM-X-74335), 0 to 1000 km
/// geometric altitude h [m].
///
/// Below 86 km: the standard's seven geopotential layers (Table 4; eqs 18, 33a/b, 42),
/// closed form and exact to its defining constants; h is converted to geopotential height
/// H = r0 h / (r0 + h) with r0 = 6356.766 km. temperature_K is the kinetic temperature
/// T = T_M M/M0, with M/M0 from Table 8 (linear in h between its 0.5 km rows) from 80 to
/// 86 km and 1 below; speed of sound is the standard's sqrt(gamma R* T_M / M0) (eq 50,
/// gamma = 1.4); viscosity is sutherland_viscosity_Pa_s(T).
///
/// 86 to 1000 km: the standard's model of the upper atmosphere (its section 1.3): the four
/// temperature segments in h (isothermal, elliptical, linear, exponential; Table 5), and the
/// number densities of N2, O, O2, Ar, He (from their 86 km values, with molecular and eddy
/// diffusion, thermal diffusion and the empirical flux terms of Tables 6 and 7) and of H
/// from 150 km (the standard's flux equation, anchored at 8.0e10 m^-3 at 500 km). The
/// diffusion equations are integrated once, at the first construction in the process, on a
/// 100 m grid (classical Runge-Kutta in ln n_i, converged to about 4e-9 against a 25 m grid;
/// H by Simpson and trapezoid quadrature); every later construction shares that immutable
/// table. A query is a cubic Hermite interpolation of ln(rho) (and ln(n) for state()) within
/// one 100 m cell, which is C1 except where the standard's own model has a kink (100 km,
/// where the mean molecular weight in the equations switches) or a step (150 km, where H
/// begins: relative steps of about 3e-7 in rho and 7e-6 in p). pressure_Pa = n k T;
/// temperature_K is the standard's kinetic temperature. Above 86 km the standard defines
/// neither speed of sound nor viscosity:
/// speed_of_sound_m_s is sqrt(gamma R* T / M) with the local mean molar mass M = rho N_A / n
/// and gamma = 1.4 (a continuum-gas quantity; not meaningful where the flow is free
/// molecular), and dynamic_viscosity_Pa_s is Sutherland's law at T, well outside its
/// validity (fitted to air near 100-1900 K at sea-level composition).
///
/// Defined from -5 km (the standard's tables begin there: the first layer continued below sea
/// level, so that an integrator's stages may dip below a zero end altitude) to ceiling_m() =
/// 1000 km. Above the ceiling density_kg_m3 is 0 (the Atmosphere contract); state throws
/// capsule::InputError, naming the altitude, outside [-5 km, 1000 km], and both throw for NaN
/// or below -5 km. Immutable and thread-safe after construction.
class StandardAtmosphere1976 final : public Atmosphere {
 public:
  /// The first construction in a process integrates the 86-1000 km model (about 20-40 ms);
  /// later ones share its tables.
  StandardAtmosphere1976();
  double density_kg_m3(double altitude_m) const override;
  AtmosphereState state(double altitude_m) const override;
  double ceiling_m() const override;
  std::string name() const override { return "us76"; }

 private:
  struct Tables;  // lower-layer base values and the 86-1000 km grid; defined in us76.cpp
  static std::shared_ptr<const Tables> shared_tables();
  std::shared_ptr<const Tables> tables_;
};

/// Sutherland's law of the standard (mu = beta_s T^1.5 / (T + S), beta_s = 1.458e-6, S = 110.4 K).
double sutherland_viscosity_Pa_s(double temperature_K);

/// "exponential" or "us76"; throws capsule::InputError about `field` otherwise.
std::unique_ptr<Atmosphere> make_atmosphere(std::string_view name, std::string_view field = "atmosphere");

}  // namespace capsule::dynamics
