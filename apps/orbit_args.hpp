#pragma once
// The mission orbit and the retro burn of deorbit, coast and entry (TR-651 ch. 3-4): their flags,
// read into the library's dynamics::ReferenceOrbit and dynamics::RetroBurn.
#include <cmath>
#include <optional>
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/dynamics/orbit.hpp"
#include "cli.hpp"

namespace capsule::cli {

inline constexpr double km = 1e3;

inline nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

struct OrbitArgs {
  std::optional<double> apogee_km, perigee_km, altitude_km;
  double dv_mps = aero::GeminiCase::deorbit_dv_m_s;
  std::optional<double> phi_deg;
  double inclination_deg = 30.0;

  void add_to(CLI::App& cmd, bool altitude_flag = true) {
    cmd.add_option("--apogee-km", apogee_km, "apogee height of the mission orbit, km (default: Gemini XII, 287.06)");
    cmd.add_option("--perigee-km", perigee_km, "perigee height, km (default: Gemini XII, 260.76)");
    if (altitude_flag) cmd.add_option("--altitude-km", altitude_km, "height of a circular mission orbit, km");
    cmd.add_option("--dv-mps", dv_mps, "retro increment dV, m/s (Gemini: 97.6)")->capture_default_str();
    cmd.add_option("--phi-deg", phi_deg, "burn angle below the retrograde direction, deg (default: the optimal phi*)");
    cmd.add_option("--inclination-deg", inclination_deg, "orbit inclination, deg (report: 30)")->capture_default_str();
  }

  dynamics::ReferenceOrbit orbit() const {
    if (altitude_km && (apogee_km || perigee_km))
      throw UsageError("give either --altitude-km or --apogee-km and --perigee-km, not both");
    if (apogee_km.has_value() != perigee_km.has_value())
      throw UsageError("--apogee-km and --perigee-km go together");
    if (altitude_km) return dynamics::circular_orbit(*altitude_km * km);
    if (apogee_km) return dynamics::orbit_from_apsides(*apogee_km * km, *perigee_km * km);
    return dynamics::orbit_from_apsides(aero::GeminiCase::apogee_height_m, aero::GeminiCase::perigee_height_m);
  }
  double inclination_rad() const {
    if (!(std::isfinite(inclination_deg) && std::abs(inclination_deg) <= 180.0))
      throw InputError("--inclination-deg: must lie in [-180, 180], got " + fmt::format("{}", inclination_deg));
    return inclination_deg * kDeg;
  }
  /// The burn: phi as given or phi*; empty when no phi* exists and none is given.
  std::optional<dynamics::RetroBurn> burn(const dynamics::ReferenceOrbit& o) const {
    dynamics::RetroBurn b{dv_mps, 0.0};
    if (!(std::isfinite(dv_mps) && dv_mps > 0))
      throw InputError("--dv-mps: the retro increment must be a positive speed, got " + fmt::format("{}", dv_mps));
    if (phi_deg) {
      b.phi_rad = *phi_deg * kDeg;
    } else {
      const auto phi = dynamics::optimal_phi_rad(o, dv_mps);
      if (!phi) return std::nullopt;
      b.phi_rad = *phi;
    }
    dynamics::validate(b);
    return b;
  }
};

inline std::string not_reaching(const dynamics::ReferenceOrbit& o, double dv) {
  return fmt::format("does not reach the ground: dV {:.4g} m/s is below the minimum n H / 4 = {:.4g} m/s (3.11)", dv,
                     dynamics::minimum_deorbit_dv_m_s(o));
}

}  // namespace capsule::cli
