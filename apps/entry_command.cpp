// capsule entry: Chapman's equations (original and with the Earth's rotation) and the point mass
// (TR-651 ch. 5).
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

#include <fmt/core.h>

#include "capsule/common/angles.hpp"
#include "capsule/aero/table.hpp"
#include "capsule/dynamics/aero_tables.hpp"
#include "capsule/dynamics/atmosphere.hpp"
#include "capsule/dynamics/chapman.hpp"
#include "capsule/dynamics/orbit.hpp"
#include "capsule/dynamics/point_mass.hpp"
#include "capsule/common/atomic_file.hpp"
#include "capsule/common/error.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "orbit_args.hpp"
#include "capsule/studies/flight_json.hpp"
#include "capsule/studies/flight_outputs.hpp"

namespace capsule::cli {
namespace {

using namespace capsule::dynamics;

// ---- entry -------------------------------------------------------------------------------

struct EntryArgs {
  OrbitArgs orbit;
  std::string model = "chapman";
  double ld = 0.19;
  double ballistic_coefficient = 1.46045e-3;
  double entry_altitude_km = 90.0;
  double end_altitude_km = 15.0;
  std::optional<double> u_bar, gamma_deg;
  std::string junction = "u-offset";
  std::string atmosphere = "exponential";
  std::string heating = "chapman";
  double nose_radius_m = 3.658;
  double emissivity = 0.8;
  double bank_deg = 0.0;
  std::string aero_table;
  double mass_kg = aero::GeminiCase::mass_kg;
  std::string csv, plot;
  bool json = false;
};

void run_entry(const EntryArgs& a) {
  const ReferenceOrbit o = a.orbit.orbit();
  const double inc = a.orbit.inclination_rad();
  const double H_i = a.entry_altitude_km * km, H_end = a.end_altitude_km * km;
  if (!(std::isfinite(a.entry_altitude_km) && a.entry_altitude_km > 0 && a.entry_altitude_km <= 200))
    throw InputError(fmt::format("--entry-altitude-km: must lie in (0, 200] km, got {}", a.entry_altitude_km));
  if (!(std::isfinite(a.end_altitude_km) && a.end_altitude_km >= 0 && a.end_altitude_km < a.entry_altitude_km))
    throw InputError(fmt::format("--end-altitude-km: must lie in [0, entry altitude), got {}", a.end_altitude_km));
  if (a.u_bar.has_value() != a.gamma_deg.has_value()) throw UsageError("--u-bar and --gamma-deg go together");
  if (a.junction != "u-offset" && a.junction != "r-tilde")
    throw UsageError("--junction: expected r-tilde or u-offset, got '" + a.junction + "'");
  if (!(std::isfinite(a.ld) && std::abs(a.ld) <= 2.0))
    throw InputError(fmt::format("--ld: L/D must lie in [-2, 2] (a capsule has |L/D| < 0.5), got {}", a.ld));
  if (!(std::isfinite(a.ballistic_coefficient) && a.ballistic_coefficient > 1e-5 && a.ballistic_coefficient < 1.0))
    throw InputError(fmt::format("--ballistic-coefficient: B = C_D S/(2m) must lie in (1e-5, 1) m^2/kg (Gemini: "
                                 "1.46e-3), got {}",
                                 a.ballistic_coefficient));

  const bool point_mass = a.model == "point-mass";
  const ChapmanForm form = a.model == "chapman-rotating" ? ChapmanForm::rotating : ChapmanForm::original;
  if (!point_mass && a.model != "chapman" && a.model != "chapman-rotating")
    throw UsageError("--model: expected chapman, chapman-rotating or point-mass, got '" + a.model + "'");

  // The entry point: from the coast (Table 4.1) unless --u-bar/--gamma-deg give it.
  double u_i = 0, g_i = 0;
  if (a.u_bar) {
    u_i = *a.u_bar;
    g_i = *a.gamma_deg * kDeg;
    if (!(std::isfinite(u_i) && u_i > 0.1 && u_i < 1.5))
      throw InputError(fmt::format("--u-bar: must lie in (0.1, 1.5), got {}", u_i));
    if (!(std::isfinite(g_i) && g_i < 0 && g_i > -30 * kDeg))
      throw InputError(fmt::format("--gamma-deg: must lie in (-30, 0), got {}", *a.gamma_deg));
  } else {
    const auto burn = a.orbit.burn(o);
    if (!burn) throw InputError("--dv-mps: " + not_reaching(o, a.orbit.dv_mps));
    const KeplerArc coast = kepler_after_burn(o, *burn);
    const auto iv = chapman_initial_values(coast, H_i, point_mass ? ChapmanForm::original : form, inc);
    u_i = iv.u_bar;
    g_i = iv.gamma_rad;
  }
  const ChapmanForm start_form = point_mass ? ChapmanForm::original : form;
  const KeplerArc upper = arc_through_entry_point(H_i, u_i, g_i, start_form, inc);

  const studies::EntryJsonInputs echo{a.model, a.entry_altitude_km, a.end_altitude_km, a.ld, a.ballistic_coefficient,
                                      !a.aero_table.empty(), u_i, g_i, a.nose_radius_m, a.emissivity};
  nlohmann::json j;
  std::vector<studies::EntryHistoryRow> rows;

  if (!point_mass) {
    ChapmanInput in;
    in.lift_to_drag = a.ld;
    in.ballistic_coefficient_m2_kg = a.ballistic_coefficient;
    in.entry_altitude_m = H_i;
    in.end_altitude_m = H_end;
    in.u_bar_i = u_i;
    in.gamma_i_rad = g_i;
    in.form = form;
    in.inclination_rad = inc;
    in.junction = a.junction == "r-tilde" ? JunctionRule::r_tilde : JunctionRule::u_offset;
    in.nose_radius_m = a.nose_radius_m;
    in.emissivity = a.emissivity;
    in.upper_arc = upper;
    if (a.atmosphere != "exponential")
      throw UsageError("--atmosphere: Chapman's equations assume the exponential atmosphere; use --model point-mass for " +
                       a.atmosphere);
    const ChapmanResult c = solve_chapman(in);
    j = studies::entry_json(echo, c, form, a.junction);
    rows = studies::entry_history_rows(c, form);
  } else {
    const auto atm = make_atmosphere(a.atmosphere);
    std::unique_ptr<EntryAerodynamics> aerodynamics;
    std::vector<TrimmedRow> trims;
    if (a.aero_table.empty()) {
      aerodynamics = std::make_unique<ConstantAerodynamics>(a.ballistic_coefficient, a.ld);
    } else {
      // Trimmed B and L/D per Mach from the table (B and --ld are then not used).
      trims = trimmed_rows(aero::AeroTable::read(a.aero_table), a.mass_kg);
      aerodynamics = std::make_unique<TabulatedAerodynamics>(trimmed_aerodynamics(trims));
    }
    EntryOptions opt;
    opt.atmosphere = atm.get();
    opt.inclination_rad = inc;
    opt.end_altitude_m = H_end;
    opt.nose_radius_m = a.nose_radius_m;
    opt.emissivity = a.emissivity;
    if (a.heating == "sutton-graves") opt.heating = HeatingLaw::sutton_graves;
    else if (a.heating != "chapman") throw UsageError("--heating: expected chapman or sutton-graves, got '" + a.heating + "'");
    if (!(std::isfinite(a.bank_deg) && std::abs(a.bank_deg) <= 180))
      throw InputError(fmt::format("--bank-deg: must lie in [-180, 180], got {}", a.bank_deg));
    if (a.bank_deg != 0.0) {
      const double bank = a.bank_deg * kDeg;
      opt.bank_angle_rad = [bank](double, const PlanarState&) { return bank; };
    }
    const double H90 = std::min(90.0 * km, H_i);
    if (H90 < H_i) opt.altitude_events_m = {H90};
    const PlanarState s0 = planar_state_from(H_i, upper.start().speed_m_s, upper.start().flight_path_rad);
    const EntryResult r = simulate_entry(s0, *aerodynamics, opt);
    if (!r.reached_end_altitude)
      throw InputError(fmt::format("--ld: the capsule does not come down to {:g} km within {:g} s (it skips out or "
                                   "stays in orbit)",
                                   a.end_altitude_km, opt.max_time_s));
    const ReportSegment seg = report_segment(r, H90);
    const studies::EntryTrims table{&trims, a.aero_table, a.mass_kg};
    j = studies::entry_json(echo, r, seg, a.atmosphere, a.heating, a.aero_table.empty() ? nullptr : &table);
    rows = studies::entry_history_rows(r);
  }

  // The plot first: a failing plot (no gnuplot, a bad path) then leaves no CSV behind either.
  if (!a.csv.empty()) {
    std::error_code ec;
    const std::filesystem::path p(a.csv);
    if (p.has_parent_path() && !std::filesystem::is_directory(p.parent_path(), ec))
      throw InputError("--csv: the folder of '" + a.csv + "' does not exist");
  }
  if (!a.plot.empty())
    studies::draw_entry_figure(a.plot, rows, fmt::format("{} entry, L/D {:g}, B {:g} m2/kg", a.model, a.ld, a.ballistic_coefficient));
  if (!a.csv.empty()) capsule::write_file_atomically(a.csv, studies::entry_history_csv(rows));
  if (a.json) {
    print_json(j);
    return;
  }
  const std::string source =
      a.aero_table.empty() ? fmt::format("L/D {:g}, B {:g} m^2/kg", a.ld, a.ballistic_coefficient)
                           : fmt::format("trimmed aerodynamics of {} (at the top Mach: L/D {:.4f}, B {:.5g} m^2/kg)",
                                         a.aero_table, j["ld"].get<double>(), j["ballistic_coefficient_m2_kg"].get<double>());
  fmt::print("{} entry from {:g} km (u-bar {:.5f}, gamma {:.4f} deg), {}, to {:g} km\n", a.model, a.entry_altitude_km,
             u_i, g_i / kDeg, source, a.end_altitude_km);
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
             a.nose_radius_m, a.emissivity, j["max_heat_flux_kcal_m2s"].get<double>(),
             j["total_heat_over_k2S_kcal"].get<double>(), j["max_wall_temperature_K"].get<double>());
}

}  // namespace

void add_entry_command(CLI::App& app) {
  auto ea = std::make_shared<EntryArgs>();
  CLI::App* e = app.add_subcommand("entry", "atmospheric entry: Chapman, Chapman with Earth rotation, point mass (ch. 5)");
  ea->orbit.add_to(*e, true);
  e->add_option("--model", ea->model, "chapman | chapman-rotating | point-mass")->capture_default_str();
  e->add_option("--ld", ea->ld, "lift-to-drag ratio (Gemini: 0.19; 0 for a rolling capsule)")->capture_default_str();
  e->add_option("--ballistic-coefficient", ea->ballistic_coefficient, "B = C_D S / (2 m), m^2/kg")->capture_default_str();
  e->add_option("--entry-altitude-km", ea->entry_altitude_km, "entry interface, km (90 or 120)")->capture_default_str();
  e->add_option("--end-altitude-km", ea->end_altitude_km, "end of the entry (drogue), km")->capture_default_str();
  e->add_option("--u-bar", ea->u_bar, "initial u-bar = V/V_c (relative for chapman-rotating); with --gamma-deg");
  e->add_option("--gamma-deg", ea->gamma_deg, "initial flight-path angle, deg (negative down)");
  e->add_option("--junction", ea->junction, "Kepler/Chapman junction: r-tilde (r_m = 0.2) | u-offset (u_i - 0.005)")
      ->capture_default_str();
  e->add_option("--atmosphere", ea->atmosphere, "exponential | us76 (point-mass)")->capture_default_str();
  e->add_option("--heating", ea->heating, "chapman | sutton-graves (point-mass)")->capture_default_str();
  e->add_option("--nose-radius-m", ea->nose_radius_m, "stagnation-point radius R_s, m (Gemini heat shield: 3.658)")
      ->capture_default_str();
  e->add_option("--emissivity", ea->emissivity, "heat-shield emissivity for T_ws (assumed)")->capture_default_str();
  e->add_option("--bank-deg", ea->bank_deg, "constant bank angle, deg, 0 = lift up (point-mass)")->capture_default_str();
  e->add_option("--aero-table", ea->aero_table,
                "point-mass: B and L/D at trim per Mach from an aero table (capsule aero table 1)");
  e->add_option("--mass-kg", ea->mass_kg, "capsule mass with --aero-table, kg (Gemini: 2178)")->capture_default_str();
  e->add_option("--csv", ea->csv, "write the time history as CSV");
  e->add_option("--plot", ea->plot, "draw altitude-velocity, altitude-time, q-time and heating-time panels (PNG)");
  e->add_flag("--json", ea->json, "one JSON object on stdout");
  e->callback([ea] { run_entry(*ea); });

}

}  // namespace capsule::cli
