// capsule entry: Chapman's equations (original and with the Earth's rotation) and the point mass
// (TR-651 ch. 5): the flags as a studies::EntryScenario, flown by studies::fly_entry, printed.
#include <cmath>
#include <filesystem>
#include <optional>

#include <fmt/core.h>

#include "capsule/common/angles.hpp"
#include "capsule/common/atomic_file.hpp"
#include "capsule/common/error.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "orbit_args.hpp"
#include "capsule/studies/entry.hpp"
#include "capsule/studies/flight_outputs.hpp"

namespace capsule::cli {
namespace {

using namespace capsule::dynamics;

// ---- entry -------------------------------------------------------------------------------

// The flags: most are the scenario's own fields (studies::fly_entry's names), read into it directly.
struct EntryArgs {
  OrbitArgs orbit;
  studies::EntryScenario s;
  EntryAltitudes altitudes;
  std::string aero_table;
  std::string csv, plot;
  bool json = false;
};

// The flags' scenario (studies::fly_entry). The flags' own checks come first, in km and as usage
// errors where the library's (in metres, for the Python keywords) would not say what was typed.
studies::EntryScenario scenario_of(const EntryArgs& a) {
  studies::EntryScenario s = a.s;
  s.orbit = a.orbit.orbit();
  s.inclination_rad = a.orbit.inclination_rad();
  if (!(std::isfinite(a.altitudes.entry_km) && a.altitudes.entry_km > 0 && a.altitudes.entry_km <= 200))
    throw InputError(fmt::format("--entry-altitude-km: must lie in (0, 200] km, got {}", a.altitudes.entry_km));
  if (!(std::isfinite(a.altitudes.end_km) && a.altitudes.end_km >= 0 && a.altitudes.end_km < a.altitudes.entry_km))
    throw InputError(fmt::format("--end-altitude-km: must lie in [0, entry altitude), got {}", a.altitudes.end_km));
  if (a.s.u_bar.has_value() != a.s.gamma_deg.has_value()) throw UsageError("--u-bar and --gamma-deg go together");
  s.dv_m_s = a.orbit.dv_mps;
  if (a.orbit.phi_deg) s.phi_rad = *a.orbit.phi_deg * kDeg;
  a.altitudes.set_on(s);
  if (!a.aero_table.empty()) s.aero_table_file = a.aero_table;
  s.value_text = [](double x) { return fmt::format("{}", x); };
  return s;
}

// The scenario's errors under this command's flags: a value that is not one of a flag's choices
// is a usage error (exit 2), as CLI11's own.
[[noreturn]] void throw_as_flags(const studies::EntryInputError& e, const EntryArgs& a) {
  const std::string& f = e.field();
  if (f == "junction" || f == "model" || f == "heating") throw UsageError(field_as_flag(f) + ": " + e.message());
  if (f == "atmosphere" && a.s.model != "point-mass")
    throw UsageError("--atmosphere: Chapman's equations assume the exponential atmosphere; use --model point-mass for " +
                     a.s.atmosphere);
  if (f == "ballistic_coefficient_m2_kg") throw InputError("--ballistic-coefficient: " + e.message());
  if (f == "dv_m_s") throw InputError("--dv-mps: " + e.message());
  throw InputError(field_as_flag(f) + ": " + e.message());  // --ld, --u-bar, --gamma-deg, --bank-deg
}

void run_entry(const EntryArgs& a) {
  studies::EntryRun run;
  {
    const studies::EntryScenario s = scenario_of(a);
    try {
      run = studies::fly_entry(s);
    } catch (const studies::EntryInputError& e) {
      throw_as_flags(e, a);
    }
  }
  const nlohmann::json& j = run.json;
  const std::vector<studies::EntryHistoryRow>& rows = run.rows;
  const double u_i = run.u_bar_i, g_i = run.gamma_i_rad;

  // The plot first: a failing plot (no gnuplot, a bad path) then leaves no CSV behind either.
  if (!a.csv.empty()) {
    std::error_code ec;
    const std::filesystem::path p(a.csv);
    if (p.has_parent_path() && !std::filesystem::is_directory(p.parent_path(), ec))
      throw InputError("--csv: the folder of '" + a.csv + "' does not exist");
  }
  if (!a.plot.empty())
    studies::draw_entry_figure(
        a.plot, rows,
        fmt::format("{} entry, L/D {:g}, B {:g} m2/kg", a.s.model, a.s.ld, a.s.ballistic_coefficient_m2_kg));
  if (!a.csv.empty()) capsule::write_file_atomically(a.csv, studies::entry_history_csv(rows));
  if (a.json) {
    print_json(j);
    return;
  }
  const std::string source =
      a.aero_table.empty() ? fmt::format("L/D {:g}, B {:g} m^2/kg", a.s.ld, a.s.ballistic_coefficient_m2_kg)
                           : fmt::format("trimmed aerodynamics of {} (at the top Mach: L/D {:.4f}, B {:.5g} m^2/kg)",
                                         a.aero_table, j["ld"].get<double>(), j["ballistic_coefficient_m2_kg"].get<double>());
  fmt::print("{} entry from {:g} km (u-bar {:.5f}, gamma {:.4f} deg), {}, to {:g} km\n", a.s.model,
             a.altitudes.entry_km, u_i, g_i / kDeg, source, a.altitudes.end_km);
  if (j["range_frame"] == "inertial")
    fmt::print("  t 90-15 {:.4f} min, range {:.1f} km (inertial)\n", j["t_90_15_min"].get<double>(),
               j["range_90_15_km"].get<double>());
  else
    fmt::print("  t 90-15 {:.4f} min, range {:.1f} km on the rotating Earth ({:.1f} km inertial)\n",
               j["t_90_15_min"].get<double>(), j["range_90_15_km"].get<double>(),
               j["range_90_15_inertial_km"].get<double>());
  fmt::print("  max q {:.1f} Pa at {:.3f} km; max deceleration {:.2f} g\n", j["max_q_Pa"].get<double>(),
             j["h_max_q_km"].get<double>(), j["max_decel_g"].get<double>());
  if (!j["h_junction_km"].is_null()) fmt::print("  Kepler/Chapman junction at {:.3f} km\n", j["h_junction_km"].get<double>());
  fmt::print("  stagnation heating (R_s {:g} m, eps {:g}): max {:.2f} kcal/(m^2 s), Q/(k2 S) {:.0f} kcal/m^2, max "
             "T_ws {:.0f} K\n",
             a.s.nose_radius_m, a.s.emissivity, j["max_heat_flux_kcal_m2s"].get<double>(),
             j["total_heat_over_k2S_kcal"].get<double>(), j["max_wall_temperature_K"].get<double>());
}

}  // namespace

void add_entry_command(CLI::App& app) {
  const auto [e, ea] = add_command(
      app, "entry", "atmospheric entry: Chapman, Chapman with Earth rotation, point mass (ch. 5)", run_entry);
  ea->orbit.add_to(*e, true);
  e->add_option("--model", ea->s.model, "chapman | chapman-rotating | point-mass")->capture_default_str();
  e->add_option("--ld", ea->s.ld, "lift-to-drag ratio (Gemini: 0.19; 0 for a rolling capsule)")->capture_default_str();
  e->add_option("--ballistic-coefficient", ea->s.ballistic_coefficient_m2_kg, "B = C_D S / (2 m), m^2/kg")
      ->capture_default_str();
  ea->altitudes.add_to(*e, "entry interface, km (90 or 120)", "end of the entry (drogue), km");
  e->add_option("--u-bar", ea->s.u_bar, "initial u-bar = V/V_c (relative for chapman-rotating); with --gamma-deg");
  e->add_option("--gamma-deg", ea->s.gamma_deg, "initial flight-path angle, deg (negative down)");
  e->add_option("--junction", ea->s.junction, "Kepler/Chapman junction: r-tilde (r_m = 0.2) | u-offset (u_i - 0.005)")
      ->capture_default_str();
  e->add_option("--atmosphere", ea->s.atmosphere, "exponential | us76 (point-mass)")->capture_default_str();
  e->add_option("--heating", ea->s.heating, "chapman | sutton-graves (point-mass)")->capture_default_str();
  e->add_option("--nose-radius-m", ea->s.nose_radius_m, "stagnation-point radius R_s, m (Gemini heat shield: 3.658)")
      ->capture_default_str();
  e->add_option("--emissivity", ea->s.emissivity, "heat-shield emissivity for T_ws (assumed)")->capture_default_str();
  e->add_option("--bank-deg", ea->s.bank_deg, "constant bank angle, deg, 0 = lift up (point-mass)")
      ->capture_default_str();
  e->add_option("--aero-table", ea->aero_table,
                "point-mass: B and L/D at trim per Mach from an aero table (capsule aero table 1)");
  e->add_option("--mass-kg", ea->s.mass_kg, "capsule mass with --aero-table, kg (Gemini: 2178)")->capture_default_str();
  e->add_option("--csv", ea->csv, "write the time history as CSV");
  e->add_option("--plot", ea->plot, "draw altitude-velocity, altitude-time, q-time and heating-time panels (PNG)");
  add_json_flag(*e, ea->json);

}

}  // namespace capsule::cli
