#include "capsule/dynamics/atmosphere.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "capsule/aero/flow.hpp"
#include "capsule/common/error.hpp"

namespace capsule::dynamics {
namespace {
// Air below 86 km (US76): R* / M0 and the ratio of specific heats.
constexpr double kAirGasConstant_J_kgK = 8314.32 / 28.9644;
constexpr double kAirGamma = 1.4;
}  // namespace

double sutherland_viscosity_Pa_s(double temperature_K) { return aero::sutherland_viscosity_Pa_s(temperature_K); }

ExponentialAtmosphere::ExponentialAtmosphere(double rho0_kg_m3, double scale_height_m, double gravity_m_s2)
    : rho0_(rho0_kg_m3), scale_height_m_(scale_height_m),
      temperature_K_(gravity_m_s2 * scale_height_m / kAirGasConstant_J_kgK) {
  if (!(std::isfinite(rho0_kg_m3) && rho0_kg_m3 > 0))
    throw InputError("exponential atmosphere: rho0 must be a positive density in kg/m^3, got " +
                     std::to_string(rho0_kg_m3));
  if (!(std::isfinite(scale_height_m) && scale_height_m > 0))
    throw InputError("exponential atmosphere: the scale height must be positive, got " +
                     std::to_string(scale_height_m) + " m");
  if (!(std::isfinite(gravity_m_s2) && gravity_m_s2 > 0))
    throw InputError("exponential atmosphere: gravity must be positive");
}

double ExponentialAtmosphere::density_kg_m3(double altitude_m) const {
  return rho0_ * std::exp(-altitude_m / scale_height_m_);
}

AtmosphereState ExponentialAtmosphere::state(double altitude_m) const {
  AtmosphereState s;
  s.density_kg_m3 = density_kg_m3(altitude_m);
  s.temperature_K = temperature_K_;
  s.pressure_Pa = s.density_kg_m3 * kAirGasConstant_J_kgK * temperature_K_;
  s.speed_of_sound_m_s = std::sqrt(kAirGamma * kAirGasConstant_J_kgK * temperature_K_);
  s.dynamic_viscosity_Pa_s = sutherland_viscosity_Pa_s(temperature_K_);
  return s;
}

double ExponentialAtmosphere::ceiling_m() const { return std::numeric_limits<double>::infinity(); }

std::unique_ptr<Atmosphere> make_atmosphere(std::string_view name, std::string_view field) {
  if (name == "exponential") return std::make_unique<ExponentialAtmosphere>();
  if (name == "us76") return std::make_unique<StandardAtmosphere1976>();
  throw InputError(field, "unknown atmosphere '" + std::string(name) + "' (expected exponential or us76)");
}

}  // namespace capsule::dynamics
