#pragma once
// The mission orbit and the retro burn of deorbit, coast and entry (TR-651 ch. 3-4): their flags,
// read into the library's dynamics::ReferenceOrbit and dynamics::RetroBurn by the choice that
// capsule.flight shares (studies::mission_orbit, studies::retro_burn in studies/flight_json.hpp).
#include <cmath>
#include <optional>
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/dynamics/orbit.hpp"
#include "capsule/studies/flight_json.hpp"
#include "cli.hpp"

namespace capsule::cli {

inline constexpr double km = 1e3;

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

  /// The orbit of the flags (studies::mission_orbit); inconsistent flags are a UsageError.
  dynamics::ReferenceOrbit orbit() const {
    const auto m = [](const std::optional<double>& x_km) {
      return x_km ? std::optional<double>(*x_km * km) : std::optional<double>();
    };
    const studies::OrbitInputNames names{"--altitude-km", "--apogee-km", "--perigee-km"};
    try {
      studies::check_orbit_inputs(m(apogee_km), m(perigee_km), m(altitude_km), names);
    } catch (const InputError& e) {
      throw UsageError(e.message());
    }
    return studies::mission_orbit(m(apogee_km), m(perigee_km), m(altitude_km), names);
  }
  double inclination_rad() const {
    if (!(std::isfinite(inclination_deg) && std::abs(inclination_deg) <= 180.0))
      throw InputError("--inclination-deg: must lie in [-180, 180], got " + fmt::format("{}", inclination_deg));
    return inclination_deg * kDeg;
  }
  /// The burn (studies::retro_burn): phi as given or phi*; empty when no phi* exists and none is given.
  std::optional<dynamics::RetroBurn> burn(const dynamics::ReferenceOrbit& o) const {
    if (!(std::isfinite(dv_mps) && dv_mps > 0))
      throw InputError("--dv-mps: the retro increment must be a positive speed, got " + fmt::format("{}", dv_mps));
    return studies::retro_burn(o, dv_mps, phi_deg ? std::optional<double>(*phi_deg * kDeg) : std::optional<double>());
  }
};

inline std::string not_reaching(const dynamics::ReferenceOrbit& o, double dv) { return studies::not_reaching_text(o, dv); }

}  // namespace capsule::cli
