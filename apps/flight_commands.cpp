// capsule deorbit | coast | entry | atmosphere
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
#include "plot.hpp"

namespace capsule::cli {
namespace {

using namespace capsule::dynamics;
constexpr double km = 1e3;

nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

// ---- the orbit and the burn, shared by deorbit, coast and entry ------------------------------

struct OrbitArgs {
  std::optional<double> apogee_km, perigee_km, altitude_km;
  double dv_mps = 97.6;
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

  ReferenceOrbit orbit() const {
    if (altitude_km && (apogee_km || perigee_km))
      throw UsageError("give either --altitude-km or --apogee-km and --perigee-km, not both");
    if (apogee_km.has_value() != perigee_km.has_value())
      throw UsageError("--apogee-km and --perigee-km go together");
    if (altitude_km) return circular_orbit(*altitude_km * km);
    if (apogee_km) return orbit_from_apsides(*apogee_km * km, *perigee_km * km);
    return orbit_from_apsides(287.06 * km, 260.76 * km);
  }
  double inclination_rad() const {
    if (!(std::isfinite(inclination_deg) && std::abs(inclination_deg) <= 180.0))
      throw InputError("--inclination-deg: must lie in [-180, 180], got " + fmt::format("{}", inclination_deg));
    return inclination_deg * kDeg;
  }
  /// The burn: phi as given or phi*; empty when no phi* exists and none is given.
  std::optional<RetroBurn> burn(const ReferenceOrbit& o) const {
    RetroBurn b{dv_mps, 0.0};
    if (!(std::isfinite(dv_mps) && dv_mps > 0))
      throw InputError("--dv-mps: the retro increment must be a positive speed, got " + fmt::format("{}", dv_mps));
    if (phi_deg) {
      b.phi_rad = *phi_deg * kDeg;
    } else {
      const auto phi = optimal_phi_rad(o, dv_mps);
      if (!phi) return std::nullopt;
      b.phi_rad = *phi;
    }
    validate(b);
    return b;
  }
};

std::string not_reaching(const ReferenceOrbit& o, double dv) {
  return fmt::format("does not reach the ground: dV {:.4g} m/s is below the minimum n H / 4 = {:.4g} m/s (3.11)", dv,
                     minimum_deorbit_dv_m_s(o));
}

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

  nlohmann::json j;
  j["orbit"] = {{"a_km", o.semi_major_axis_m / km}, {"e", o.eccentricity}, {"n_rad_s", o.mean_motion_rad_s},
                {"H_km", o.height_m / km}, {"Vc_kmps", o.circular_speed_m_s / km}};
  j["dv_mps"] = a.orbit.dv_mps;
  j["k_nH_over_dV"] = euler_hill_k(o, a.orbit.dv_mps);
  j["dv_min_mps"] = minimum_deorbit_dv_m_s(o);
  j["phi_opt_deg"] = phi_opt ? nlohmann::json(*phi_opt / kDeg) : nlohmann::json(nullptr);
  j["phi_limit_deg"] = phi_lim ? nlohmann::json(*phi_lim / kDeg) : nlohmann::json(nullptr);
  j["phi_deg"] = burn ? nlohmann::json(burn->phi_rad / kDeg) : nlohmann::json(nullptr);
  j["reaches_ground"] = eh.reaches_ground;
  auto if_reached = [&](double v) { return eh.reaches_ground ? number_or_null(v) : nlohmann::json(nullptr); };
  j["nT_rad"] = if_reached(eh.nT_rad);
  j["T_min"] = if_reached(eh.T_s / 60);
  j["yT_km"] = if_reached(eh.y_T_m / km);
  j["range_km"] = if_reached(eh.range_m / km);
  j["dT_dV_eps_rad"] = if_reached(eh.dnT_d_eps_rad);
  j["dT_dV_eps_min"] = if_reached(eh.dT_d_eps_s / 60);
  j["dRange_dV_eps_km"] = if_reached(eh.dRange_d_eps_m / km);

  nlohmann::json kep = nullptr;
  std::optional<KeplerArc> arc;
  if (burn) {
    arc = kepler_after_burn(o, *burn);
    const auto ground = arc->at_altitude(0.0);
    kep = {{"e", arc->eccentricity()},
           {"apogee_radius_km", arc->apogee_radius_m() / km},
           {"perigee_radius_km", arc->perigee_radius_m() / km},
           {"reaches_ground", ground.has_value()},
           {"T_min", ground ? nlohmann::json(ground->time_s / 60) : nlohmann::json(nullptr)},
           {"range_km", ground ? nlohmann::json(ground->range_m / km) : nlohmann::json(nullptr)}};
    nlohmann::json t = nlohmann::json::object();
    for (double h : alts) {
      const auto p = arc->at_altitude(h);
      t[fmt::format("{:g}", h / km)] = p ? nlohmann::json(p->time_s / 60) : nlohmann::json(nullptr);
    }
    kep["t_to_altitude_min"] = t;
  }
  j["kepler"] = kep;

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
  double impulse_Ns = 252663.0, mass_kg = 2177.56, propellant_kg = 100.0;
  bool json = false;
};

void run_two_burn(const CoastArgs& a) {
  TwoBurnInput in;
  in.height_m = a.orbit.altitude_km ? *a.orbit.altitude_km * km : 273.91 * km;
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
    print_json({{"retro_pack_mass_kg", r.retro_pack_mass_kg},
                {"dv1_mps", r.dv1_m_s},
                {"dv2_mps", r.dv2_m_s},
                {"perigee_km", r.perigee_height_m / km},
                {"perigee_speed_kmps", r.perigee_speed_m_s / km},
                {"e", r.eccentricity},
                {"dv2a_mps", r.dv2a_m_s},
                {"dv2_left_mps", r.dv2_left_m_s},
                {"dv_min_mps", r.dv_min_m_s},
                {"dv2b_mps", number_or_null(r.dv2b_m_s)},
                {"phi2_deg", number_or_null(r.phi2_rad / kDeg)},
                {"reaches_ground", r.reaches_ground}});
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
    const auto p = arc.at_altitude(h);
    if (!p)
      throw InputError(fmt::format("--altitudes-km: the coast does not pass {:g} km (it descends from the burn at "
                                   "{:.2f} km; perigee height {:.1f} km)",
                                   h / km, arc.start().radius_m / km - kReportEarth.radius_m / km,
                                   (arc.perigee_radius_m() - kReportEarth.radius_m) / km));
    const double r = kReportEarth.radius_m + h;
    const double vc = std::sqrt(kReportEarth.mu_m3_s2 / r);
    const RelativeVelocity rel = relative_velocity(r, p->speed_m_s, p->flight_path_rad, inc);
    rows.push_back({{"H_km", h / km},
                    {"V_kmps", p->speed_m_s / km},
                    {"Vc_kmps", vc / km},
                    {"w_kmps", rel.air_speed_m_s / km},
                    {"V_over_Vc", p->speed_m_s / vc},
                    {"Vrel_kmps", rel.speed_m_s / km},
                    {"Vrel_over_Vc", rel.speed_m_s / vc},
                    {"gamma_deg", p->flight_path_rad / kDeg},
                    {"gamma_rel_deg", rel.flight_path_rad / kDeg},
                    {"Hdot_mps", p->speed_m_s * std::sin(p->flight_path_rad)},
                    {"t_min", p->time_s / 60},
                    {"range_km", p->range_m / km}});
  }
  const auto j2 = j2_corrected_initial_state(arc, inc);
  if (a.json) {
    print_json({{"phi_deg", burn->phi_rad / kDeg},
                {"e", arc.eccentricity()},
                {"rows", rows},
                {"j2_correction", {{"x_km", j2.correction.x_m / km}, {"vy_mps", j2.correction.vy_m_s}}}});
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
  double mass_kg = 2178.0;
  std::string csv, plot;
  bool json = false;
};

// One row of the time history, in the units of the CSV header.
struct HistoryRow {
  double t_s, H_m, V_m_s, gamma_rad, q_Pa, decel_m_s2, Re_per_m, qs_W_m2, Tws_K, range_m, Q_J_m2;
};

constexpr const char* kHistoryHeader =
    "t_s,H_km,V_mps,gamma_deg,q_Pa,decel_g,Re_per_m,q_s_kcal_m2s,T_ws_K,range_km,Q_over_k2S_kcal_m2\n";

void write_history_csv(const std::string& path, const std::vector<HistoryRow>& rows) {
  std::ostringstream out;
  out.precision(9);
  out << kHistoryHeader;
  for (const HistoryRow& r : rows)
    out << r.t_s << ',' << r.H_m / km << ',' << r.V_m_s << ',' << r.gamma_rad / kDeg << ',' << r.q_Pa << ','
        << r.decel_m_s2 / kStandardGravity_m_s2 << ',' << r.Re_per_m << ',' << r.qs_W_m2 / kJoulePerKcal << ','
        << r.Tws_K << ',' << r.range_m / km << ',' << r.Q_J_m2 / kJoulePerKcal << '\n';
  capsule::write_file_atomically(path, out.str());
}

void plot_history(const std::string& path, const std::vector<HistoryRow>& rows, const std::string& title) {
  PlotData d{"h", {}};
  for (const HistoryRow& r : rows)
    d.rows.push_back({r.t_s, r.H_m / km, r.V_m_s / km, r.q_Pa / 1e3, r.qs_W_m2 / 1e6, r.Tws_K});
  std::string t = title;
  for (char& c : t)
    if (c == '\'' || c == '"') c = ' ';
  const std::string script = fmt::format(R"(set multiplot layout 2,2 title '{}'
set grid
unset key
set xlabel 'V (km/s)'
set ylabel 'altitude (km)'
plot $h using 3:2 with lines lw 2
set xlabel 't (s)'
set ylabel 'altitude (km)'
plot $h using 1:2 with lines lw 2
set xlabel 't (s)'
set ylabel 'dynamic pressure (kPa)'
plot $h using 1:4 with lines lw 2
set xlabel 't (s)'
set ylabel 'stagnation heat flux (MW/m^2)'
set y2label 'T_{{ws}} (K)'
set y2tics
set key top right
plot $h using 1:5 with lines lw 2 title 'q_s', $h using 1:6 axes x1y2 with lines lw 2 dt 2 title 'T_{{ws}}'
unset multiplot)",
                                         t);
  render_gnuplot_png(path, {d}, script, 1200, 900);
}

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

  nlohmann::json j;
  j["model"] = a.model;
  j["entry_altitude_km"] = a.entry_altitude_km;
  j["end_altitude_km"] = a.end_altitude_km;
  j["ld"] = a.ld;
  j["ballistic_coefficient_m2_kg"] = a.ballistic_coefficient;
  j["aero_source"] = a.aero_table.empty() ? "constant" : "table";
  j["u_bar_i"] = u_i;
  j["gamma_i_deg"] = g_i / kDeg;
  j["nose_radius_m"] = a.nose_radius_m;
  j["emissivity"] = a.emissivity;
  std::vector<HistoryRow> rows;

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
    j["atmosphere"] = "exponential";
    j["range_frame"] = form == ChapmanForm::original ? "inertial" : "rotating-earth";
    j["t_90_15_min"] = c.time_s / 60;
    j["range_90_15_km"] = c.range_report_m() / km;
    j["range_90_15_inertial_km"] = c.range_inertial_m / km;
    j["range_90_15_earth_km"] = c.range_earth_m / km;
    j["h_max_q_km"] = c.max_q.altitude_m / km;
    j["max_q_Pa"] = c.max_q.dynamic_pressure_Pa;
    j["t_max_q_s"] = c.max_q.time_s;
    j["h_junction_km"] = c.junction.altitude_m / km;
    j["u_bar_junction"] = c.junction.u_bar;
    j["r_tilde_junction"] = c.r_tilde_at_junction;
    j["junction"] = a.junction;
    j["z_i"] = c.z_i;
    j["w_bar"] = c.w_bar;
    j["max_decel_g"] = c.max_deceleration.deceleration_m_s2 / kStandardGravity_m_s2;
    j["h_max_decel_km"] = c.max_deceleration.altitude_m / km;
    j["max_heat_flux_kcal_m2s"] = c.max_heat_flux.heat_flux_W_m2 / kJoulePerKcal;
    j["max_heat_flux_W_m2"] = c.max_heat_flux.heat_flux_W_m2;
    j["h_max_heat_flux_km"] = c.max_heat_flux.altitude_m / km;
    j["total_heat_over_k2S_kcal"] = c.heat_load_J_m2 / kJoulePerKcal;
    j["heat_load_J_m2"] = c.heat_load_J_m2;
    j["max_wall_temperature_K"] = c.max_heat_flux.wall_temperature_K;
    for (const ChapmanSample& s : c.history)
      rows.push_back({s.time_s, s.altitude_m, s.speed_m_s, s.gamma_rad, s.dynamic_pressure_Pa, s.deceleration_m_s2,
                      s.reynolds_per_m, s.heat_flux_W_m2, s.wall_temperature_K,
                      form == ChapmanForm::original ? s.range_inertial_m : s.range_earth_m, s.heat_load_J_m2});
  } else {
    const auto atm = make_atmosphere(a.atmosphere, "--atmosphere");
    std::unique_ptr<EntryAerodynamics> aerodynamics;
    if (a.aero_table.empty()) {
      aerodynamics = std::make_unique<ConstantAerodynamics>(a.ballistic_coefficient, a.ld);
    } else {
      // Trimmed B and L/D per Mach from the table (B and --ld are then not used).
      const auto trims = trimmed_rows(aero::AeroTable::read(a.aero_table), a.mass_kg);
      nlohmann::json t = nlohmann::json::array();
      for (const TrimmedRow& r : trims)
        t.push_back({{"mach", r.mach}, {"alpha_trim_deg", r.alpha_trim_rad / kDeg}, {"CD", r.CD}, {"CL", r.CL},
                     {"ld", r.lift_to_drag}, {"ballistic_coefficient_m2_kg", r.ballistic_coefficient_m2_kg}});
      j["aero_table"] = {{"file", a.aero_table}, {"mass_kg", a.mass_kg}, {"trim", t}};
      // The top-level L/D and B are then the table's at its highest Mach.
      j["ld"] = trims.back().lift_to_drag;
      j["ballistic_coefficient_m2_kg"] = trims.back().ballistic_coefficient_m2_kg;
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
    j["atmosphere"] = a.atmosphere;
    j["heating"] = a.heating;
    j["range_frame"] = "rotating-earth";
    j["t_90_15_min"] = seg.time_s / 60;
    j["range_90_15_km"] = seg.range_earth_m / km;
    j["range_90_15_inertial_km"] = seg.range_inertial_m / km;
    j["range_90_15_earth_km"] = j["range_90_15_km"];
    j["h_max_q_km"] = r.max_q.altitude_m / km;
    j["max_q_Pa"] = r.max_q.dynamic_pressure_Pa;
    j["t_max_q_s"] = r.max_q.time_s;
    j["h_junction_km"] = nullptr;
    j["max_decel_g"] = r.max_deceleration.drag_deceleration_m_s2 / kStandardGravity_m_s2;
    j["h_max_decel_km"] = r.max_deceleration.altitude_m / km;
    j["max_load_factor_g"] = r.max_deceleration.load_factor_g;
    j["max_heat_flux_kcal_m2s"] = r.max_heat_flux.heat_flux_W_m2 / kJoulePerKcal;
    j["max_heat_flux_W_m2"] = r.max_heat_flux.heat_flux_W_m2;
    j["h_max_heat_flux_km"] = r.max_heat_flux.altitude_m / km;
    j["total_heat_over_k2S_kcal"] = seg.heat_load_J_m2 / kJoulePerKcal;
    j["heat_load_J_m2"] = seg.heat_load_J_m2;
    j["max_wall_temperature_K"] = r.max_heat_flux.wall_temperature_K;
    j["steps"] = r.steps;
    for (const EntrySample& s : r.history)
      rows.push_back({s.time_s, s.altitude_m, s.relative_speed_m_s, s.relative_flight_path_rad, s.dynamic_pressure_Pa,
                      s.drag_deceleration_m_s2, s.reynolds_per_m, s.heat_flux_W_m2, s.wall_temperature_K,
                      s.range_earth_m, s.heat_load_J_m2});
  }

  // The plot first: a failing plot (no gnuplot, a bad path) then leaves no CSV behind either.
  if (!a.csv.empty()) {
    std::error_code ec;
    const std::filesystem::path p(a.csv);
    if (p.has_parent_path() && !std::filesystem::is_directory(p.parent_path(), ec))
      throw InputError("--csv: the folder of '" + a.csv + "' does not exist");
  }
  if (!a.plot.empty())
    plot_history(a.plot, rows, fmt::format("{} entry, L/D {:g}, B {:g} m2/kg", a.model, a.ld, a.ballistic_coefficient));
  if (!a.csv.empty()) write_history_csv(a.csv, rows);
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

// ---- atmosphere ----------------------------------------------------------------------------

struct AtmosphereArgs {
  std::string model = "us76";
  std::string altitudes_km = "0,11,20,32,47,51,71,86,100,120,200,500,1000";
  bool json = false;
};

void run_atmosphere(const AtmosphereArgs& a) {
  const auto atm = make_atmosphere(a.model, "--model");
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
  auto da = std::make_shared<DeorbitArgs>();
  CLI::App* d = app.add_subcommand("deorbit", "deorbit by the Euler-Hill equations, checked against Kepler (TR-651 ch. 3)");
  da->orbit.add_to(*d);
  d->add_option("--altitudes-km", da->altitudes_km, "altitudes for the Kepler times to altitude, km")->capture_default_str();
  d->add_flag("--json", da->json, "one JSON object on stdout");
  d->callback([da] { run_deorbit(*da); });

  auto ca = std::make_shared<CoastArgs>();
  CLI::App* c = app.add_subcommand("coast", "the Kepler coast after the burn, air-relative speed, J2 and two burns (ch. 4)");
  ca->orbit.add_to(*c);
  c->add_option("--altitudes-km", ca->altitudes_km, "altitudes of the table rows, km (default: burn,120,110,100,90,80,0)");
  c->add_flag("--two-burn", ca->two_burn, "the retro impulse split in two burns (sec. 4.1b)");
  c->add_option("--impulse-Ns", ca->impulse_Ns, "total retro impulse, N s (two-burn)")->capture_default_str();
  c->add_option("--mass-kg", ca->mass_kg, "re-entry module mass, kg (two-burn)")->capture_default_str();
  c->add_option("--propellant-kg", ca->propellant_kg, "retro propellant, kg (two-burn)")->capture_default_str();
  c->add_flag("--json", ca->json, "one JSON object on stdout");
  c->callback([ca] { run_coast(*ca); });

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

  auto aa = std::make_shared<AtmosphereArgs>();
  CLI::App* at = app.add_subcommand("atmosphere", "atmosphere models: U.S. Standard 1976 and the report's exponential");
  at->add_option("--model", aa->model, "us76 | exponential")->capture_default_str();
  at->add_option("--altitudes-km", aa->altitudes_km, "geometric altitudes, km")->capture_default_str();
  at->add_flag("--json", aa->json, "one JSON object on stdout");
  at->callback([aa] { run_atmosphere(*aa); });
}

}  // namespace capsule::cli
