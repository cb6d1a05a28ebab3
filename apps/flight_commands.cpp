// capsule deorbit | coast | atmosphere (entry: entry_command.cpp)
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

namespace capsule::cli {
namespace {

using namespace capsule::dynamics;

std::vector<double> altitude_list_m(const std::string& text, const std::string& flag) {
  std::vector<double> h;
  for (double v : parse_number_list(text, flag, "km")) {
    if (v < 0) throw InputError(flag + ": altitude " + fmt::format("{}", v) + " km is below the ground");
    h.push_back(v * km);
  }
  return h;
}

// ---- deorbit -----------------------------------------------------------------------------

struct DeorbitArgs {
  OrbitArgs orbit;
  std::string altitudes_km = "120,90";
  bool json = false;
};

void run_deorbit(const DeorbitArgs& a) {
  const ReferenceOrbit o = a.orbit.orbit();
  const auto phi_opt = optimal_phi_rad(o, a.orbit.dv_mps);
  const auto phi_lim = phi_limit_rad(o, a.orbit.dv_mps);
  const auto burn = a.orbit.burn(o);
  const auto alts = altitude_list_m(a.altitudes_km, "--altitudes-km");
  EulerHillArrival eh;
  if (burn) eh = euler_hill_arrival(o, *burn);

  std::optional<KeplerArc> arc;
  if (burn) arc = kepler_after_burn(o, *burn);
  const nlohmann::json j = studies::deorbit_json(o, a.orbit.dv_mps, phi_opt, phi_lim, burn, eh, arc, alts);

  if (a.json) {
    print_json(j);
    return;
  }
  fmt::print("orbit: a {:.2f} km, H {:.2f} km, n {:.6e} rad/s; dV {} m/s, dV/(nH) {:.5f}\n", o.semi_major_axis_m / km,
             o.height_m / km, o.mean_motion_rad_s, a.orbit.dv_mps, 1 / euler_hill_k(o, a.orbit.dv_mps));
  if (!burn) {
    fmt::print("{}\n", not_reaching(o, a.orbit.dv_mps));
    return;
  }
  if (phi_opt) fmt::print("optimal phi* {:.4f} deg below retrograde; ground not reached beyond {:.2f} deg\n",
                          *phi_opt / kDeg, phi_lim ? *phi_lim / kDeg : NAN);
  if (!eh.reaches_ground) {
    fmt::print("phi {:.4f} deg: does not reach the ground (beyond the phi limit)\n", burn->phi_rad / kDeg);
    return;
  }
  fmt::print("Euler-Hill, phi {:.4f} deg: nT {:.6f} rad, T {:.4f} min, y_T {:.3f} km, range {:.1f} km\n",
             burn->phi_rad / kDeg, eh.nT_rad, eh.T_s / 60, eh.y_T_m / km, eh.range_m / km);
  fmt::print("  dV error eps: d(nT) = {:.4f} eps, dT = {:.3f} min x eps, dR = {:.1f} km x eps\n", eh.dnT_d_eps_rad,
             eh.dT_d_eps_s / 60, eh.dRange_d_eps_m / km);
  if (arc) {
    if (const auto g = arc->at_altitude(0.0))
      fmt::print("Kepler: e {:.6f}, apogee radius {:.2f} km; T {:.3f} min, range {:.1f} km\n", arc->eccentricity(),
                 arc->apogee_radius_m() / km, g->time_s / 60, g->range_m / km);
    for (double h : alts)
      if (const auto p = arc->at_altitude(h)) fmt::print("  to {:g} km: {:.3f} min, {:.1f} km\n", h / km, p->time_s / 60, p->range_m / km);
  }
}

// ---- coast -------------------------------------------------------------------------------

struct CoastArgs {
  OrbitArgs orbit;
  std::string altitudes_km;
  bool two_burn = false;
  // The report's two burns (sec. 4.1b): dynamics::TwoBurnInput's values.
  double impulse_Ns = TwoBurnInput{}.total_impulse_Ns, mass_kg = TwoBurnInput{}.capsule_mass_kg,
         propellant_kg = TwoBurnInput{}.propellant_kg;
  bool json = false;
};

void run_two_burn(const CoastArgs& a) {
  TwoBurnInput in;
  if (a.orbit.altitude_km) in.height_m = *a.orbit.altitude_km * km;
  if (a.orbit.apogee_km || a.orbit.perigee_km)
    throw UsageError("--two-burn starts from a circular orbit: give --altitude-km, not --apogee-km/--perigee-km");
  in.total_impulse_Ns = a.impulse_Ns;
  in.capsule_mass_kg = a.mass_kg;
  in.propellant_kg = a.propellant_kg;
  in.single_burn_dv_m_s = a.orbit.dv_mps;
  const ReferenceOrbit o = circular_orbit(in.height_m);
  const auto burn = a.orbit.burn(o);
  if (!burn) throw InputError("--dv-mps: " + not_reaching(o, a.orbit.dv_mps) + "; the single-burn arc does not exist");
  in.single_burn_phi_rad = burn->phi_rad;
  const TwoBurnResult r = two_burn(in);
  if (a.json) {
    print_json(studies::two_burn_json(r));
    return;
  }
  fmt::print("two burns of {:.0f} N s each from {:.2f} km (retro pack {:.2f} kg):\n", in.total_impulse_Ns / 2,
             in.height_m / km, r.retro_pack_mass_kg);
  fmt::print("  burn 1 retrograde: dV1 {:.3f} m/s -> perigee {:.2f} km (e {:.6f})\n", r.dv1_m_s, r.perigee_height_m / km,
             r.eccentricity);
  fmt::print("  burn 2 at perigee: dV2 {:.3f} m/s; circularising takes {:.2f} m/s, leaving {:.2f} m/s\n", r.dv2_m_s,
             r.dv2a_m_s, r.dv2_left_m_s);
  fmt::print("  the minimum deorbit dV there is {:.2f} m/s: {}\n", r.dv_min_m_s,
             r.reaches_ground ? "reaches the ground" : "does not reach the ground");
  fmt::print("  joining the single-burn arc there would take {:.1f} m/s at {:.2f} deg from retrograde\n", r.dv2b_m_s,
             r.phi2_rad / kDeg);
}

void run_coast(const CoastArgs& a) {
  if (a.two_burn) {
    run_two_burn(a);
    return;
  }
  const ReferenceOrbit o = a.orbit.orbit();
  const auto burn = a.orbit.burn(o);
  if (!burn) throw InputError("--dv-mps: " + not_reaching(o, a.orbit.dv_mps));
  const KeplerArc arc = kepler_after_burn(o, *burn);
  const double inc = a.orbit.inclination_rad();
  const std::string list = a.altitudes_km.empty() ? fmt::format("{:.6g},120,110,100,90,80,0", o.height_m / km) : a.altitudes_km;
  nlohmann::json rows = nlohmann::json::array();
  for (double h : altitude_list_m(list, "--altitudes-km")) {
    auto row = studies::coast_row_json(arc, h, inc);
    if (!row) throw InputError("--altitudes-km: " + studies::coast_not_passing_text(arc, h));
    rows.push_back(std::move(*row));
  }
  const auto j2 = j2_corrected_initial_state(arc, inc);
  if (a.json) {
    print_json(studies::coast_json(*burn, arc, rows, j2));
    return;
  }
  fmt::print("Kepler coast after dV {} m/s at phi {:.4f} deg (e {:.6f}; i {} deg)\n", a.orbit.dv_mps,
             burn->phi_rad / kDeg, arc.eccentricity(), a.orbit.inclination_deg);
  fmt::print("{:>8} {:>8} {:>8} {:>7} {:>7} {:>8} {:>9} {:>9} {:>8} {:>9}\n", "H km", "V km/s", "Vc km/s", "w km/s",
             "V/Vc", "Vrel/Vc", "gamma deg", "grel deg", "t min", "range km");
  for (const auto& r : rows)
    fmt::print("{:8.2f} {:8.4f} {:8.4f} {:7.4f} {:7.4f} {:8.4f} {:9.4f} {:9.4f} {:8.3f} {:9.1f}\n", r["H_km"].get<double>(),
               r["V_kmps"].get<double>(), r["Vc_kmps"].get<double>(), r["w_kmps"].get<double>(),
               r["V_over_Vc"].get<double>(), r["Vrel_over_Vc"].get<double>(), r["gamma_deg"].get<double>(),
               r["gamma_rel_deg"].get<double>(), r["t_min"].get<double>(), r["range_km"].get<double>());
  fmt::print("J2 (4.16) at the burn: x-bar {:.4f} km, v-bar_y {:.4f} m/s\n", j2.correction.x_m / km, j2.correction.vy_m_s);
}

// ---- atmosphere ----------------------------------------------------------------------------

struct AtmosphereArgs {
  std::string model = "us76";
  std::string altitudes_km = "0,11,20,32,47,51,71,86,100,120,200,500,1000";
  bool json = false;
};

void run_atmosphere(const AtmosphereArgs& a) {
  const auto atm = make_atmosphere(a.model, "model");
  nlohmann::json rows = nlohmann::json::array();
  for (double h : altitude_list_m(a.altitudes_km, "--altitudes-km")) {
    if (h > atm->ceiling_m())
      throw InputError(fmt::format("--altitudes-km: {:g} km is above the {} model's ceiling of {:g} km", h / km,
                                   atm->name(), atm->ceiling_m() / km));
    const AtmosphereState s = atm->state(h);
    rows.push_back({{"H_km", h / km},
                    {"T_K", s.temperature_K},
                    {"p_Pa", s.pressure_Pa},
                    {"rho_kg_m3", s.density_kg_m3},
                    {"a_mps", s.speed_of_sound_m_s},
                    {"mu_Pa_s", s.dynamic_viscosity_Pa_s}});
  }
  if (a.json) {
    print_json({{"model", atm->name()}, {"rows", rows}});
    return;
  }
  fmt::print("{} atmosphere\n{:>8} {:>9} {:>12} {:>12} {:>9} {:>11}\n", atm->name(), "H km", "T K", "p Pa",
             "rho kg/m3", "a m/s", "mu Pa s");
  for (const auto& r : rows)
    fmt::print("{:8.2f} {:9.3f} {:12.5e} {:12.5e} {:9.3f} {:11.4e}\n", r["H_km"].get<double>(), r["T_K"].get<double>(),
               r["p_Pa"].get<double>(), r["rho_kg_m3"].get<double>(), r["a_mps"].get<double>(),
               r["mu_Pa_s"].get<double>());
}

}  // namespace

void add_flight_commands(CLI::App& app) {
  const auto [d, da] = add_command(
      app, "deorbit", "deorbit by the Euler-Hill equations, checked against Kepler (TR-651 ch. 3)", run_deorbit);
  da->orbit.add_to(*d);
  d->add_option("--altitudes-km", da->altitudes_km, "altitudes for the Kepler times to altitude, km")->capture_default_str();
  add_json_flag(*d, da->json);

  const auto [c, ca] = add_command(
      app, "coast", "the Kepler coast after the burn, air-relative speed, J2 and two burns (ch. 4)", run_coast);
  ca->orbit.add_to(*c);
  c->add_option("--altitudes-km", ca->altitudes_km, "altitudes of the table rows, km (default: burn,120,110,100,90,80,0)");
  c->add_flag("--two-burn", ca->two_burn, "the retro impulse split in two burns (sec. 4.1b)");
  c->add_option("--impulse-Ns", ca->impulse_Ns, "total retro impulse, N s (two-burn)")->capture_default_str();
  c->add_option("--mass-kg", ca->mass_kg, "re-entry module mass, kg (two-burn)")->capture_default_str();
  c->add_option("--propellant-kg", ca->propellant_kg, "retro propellant, kg (two-burn)")->capture_default_str();
  add_json_flag(*c, ca->json);

  add_entry_command(app);  // between coast and atmosphere, as before

  const auto [at, aa] = add_command(
      app, "atmosphere", "atmosphere models: U.S. Standard 1976 and the report's exponential", run_atmosphere);
  at->add_option("--model", aa->model, "us76 | exponential")->capture_default_str();
  at->add_option("--altitudes-km", aa->altitudes_km, "geometric altitudes, km")->capture_default_str();
  add_json_flag(*at, aa->json);
}

}  // namespace capsule::cli
