#include "capsule/studies/flight_json.hpp"

#include <cmath>

#include <fmt/core.h>

#include "capsule/aero/cases.hpp"
#include "capsule/aero/rate_derivatives.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/dynamics/constants.hpp"
#include "capsule/studies/json.hpp"

namespace capsule::studies {
namespace {

using namespace capsule::dynamics;
using json = nlohmann::json;
constexpr double km = 1e3;

}  // namespace

// ---- the mission orbit and the retro burn ----------------------------------------------------

void check_orbit_inputs(const std::optional<double>& apogee_m, const std::optional<double>& perigee_m,
                        const std::optional<double>& altitude_m, const OrbitInputNames& names) {
  if (altitude_m && (apogee_m || perigee_m))
    throw InputError(names.altitude, "give either " + names.altitude + " or " + names.apogee + " and " + names.perigee +
                                         ", not both");
  if (apogee_m.has_value() != perigee_m.has_value())
    throw InputError(names.apogee, names.apogee + " and " + names.perigee + " go together");
}

ReferenceOrbit mission_orbit(const std::optional<double>& apogee_m, const std::optional<double>& perigee_m,
                             const std::optional<double>& altitude_m, const OrbitInputNames& names) {
  check_orbit_inputs(apogee_m, perigee_m, altitude_m, names);
  if (altitude_m) return circular_orbit(*altitude_m);
  if (apogee_m) return orbit_from_apsides(*apogee_m, *perigee_m);
  return orbit_from_apsides(aero::GeminiCase::apogee_height_m, aero::GeminiCase::perigee_height_m);
}

std::optional<RetroBurn> retro_burn(const ReferenceOrbit& orbit, double dv_m_s, const std::optional<double>& phi_rad) {
  RetroBurn b{dv_m_s, 0.0};
  if (phi_rad) {
    b.phi_rad = *phi_rad;
  } else {
    const auto phi = optimal_phi_rad(orbit, dv_m_s);
    if (!phi) return std::nullopt;
    b.phi_rad = *phi;
  }
  validate(b);
  return b;
}

std::string not_reaching_text(const ReferenceOrbit& orbit, double dv_m_s) {
  return fmt::format("does not reach the ground: dV {:.4g} m/s is below the minimum n H / 4 = {:.4g} m/s (3.11)", dv_m_s,
                     minimum_deorbit_dv_m_s(orbit));
}

// ---- deorbit and coast ------------------------------------------------------------------------

json deorbit_json(const ReferenceOrbit& o, double dv_m_s, const std::optional<double>& phi_opt,
                  const std::optional<double>& phi_lim, const std::optional<RetroBurn>& burn,
                  const EulerHillArrival& eh, const std::optional<KeplerArc>& arc,
                  const std::vector<double>& alts) {
  json j;
  j["orbit"] = {{"a_km", o.semi_major_axis_m / km}, {"e", o.eccentricity}, {"n_rad_s", o.mean_motion_rad_s},
                {"H_km", o.height_m / km}, {"Vc_kmps", o.circular_speed_m_s / km}};
  j["dv_mps"] = dv_m_s;
  j["k_nH_over_dV"] = euler_hill_k(o, dv_m_s);
  j["dv_min_mps"] = minimum_deorbit_dv_m_s(o);
  j["phi_opt_deg"] = phi_opt ? json(*phi_opt / kDeg) : json(nullptr);
  j["phi_limit_deg"] = phi_lim ? json(*phi_lim / kDeg) : json(nullptr);
  j["phi_deg"] = burn ? json(burn->phi_rad / kDeg) : json(nullptr);
  j["reaches_ground"] = eh.reaches_ground;
  auto if_reached = [&](double v) { return eh.reaches_ground ? number_or_null(v) : json(nullptr); };
  j["nT_rad"] = if_reached(eh.nT_rad);
  j["T_min"] = if_reached(eh.T_s / 60);
  j["yT_km"] = if_reached(eh.y_T_m / km);
  j["range_km"] = if_reached(eh.range_m / km);
  j["dT_dV_eps_rad"] = if_reached(eh.dnT_d_eps_rad);
  j["dT_dV_eps_min"] = if_reached(eh.dT_d_eps_s / 60);
  j["dRange_dV_eps_km"] = if_reached(eh.dRange_d_eps_m / km);

  json kep = nullptr;
  if (arc) {
    const auto ground = arc->at_altitude(0.0);
    kep = {{"e", arc->eccentricity()},
           {"apogee_radius_km", arc->apogee_radius_m() / km},
           {"perigee_radius_km", arc->perigee_radius_m() / km},
           {"reaches_ground", ground.has_value()},
           {"T_min", ground ? json(ground->time_s / 60) : json(nullptr)},
           {"range_km", ground ? json(ground->range_m / km) : json(nullptr)}};
    json t = json::object();
    for (double h : alts) {
      const auto p = arc->at_altitude(h);
      t[fmt::format("{:g}", h / km)] = p ? json(p->time_s / 60) : json(nullptr);
    }
    kep["t_to_altitude_min"] = t;
  }
  j["kepler"] = kep;
  return j;
}

const std::vector<std::string>& coast_row_keys() {
  static const std::vector<std::string> keys = {"H_km",         "V_kmps",    "Vc_kmps",       "w_kmps",
                                                "V_over_Vc",    "Vrel_kmps", "Vrel_over_Vc",  "gamma_deg",
                                                "gamma_rel_deg", "Hdot_mps", "t_min",         "range_km"};
  return keys;
}

std::optional<json> coast_row_json(const KeplerArc& arc, double h, double inc) {
  const auto p = arc.at_altitude(h);
  if (!p) return std::nullopt;
  const double r = kReportEarth.radius_m + h;
  const double vc = std::sqrt(kReportEarth.mu_m3_s2 / r);
  const RelativeVelocity rel = relative_velocity(r, p->speed_m_s, p->flight_path_rad, inc);
  return json{{"H_km", h / km},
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
              {"range_km", p->range_m / km}};
}

std::string coast_not_passing_text(const KeplerArc& arc, double h) {
  return fmt::format("the coast does not pass {:g} km (it descends from the burn at {:.2f} km; perigee height {:.1f} km)",
                     h / km, arc.start().radius_m / km - kReportEarth.radius_m / km,
                     (arc.perigee_radius_m() - kReportEarth.radius_m) / km);
}

json coast_json(const RetroBurn& burn, const KeplerArc& arc, json rows, const CorrectedInitialState& j2) {
  return {{"phi_deg", burn.phi_rad / kDeg},
          {"e", arc.eccentricity()},
          {"rows", std::move(rows)},
          {"j2_correction", {{"x_km", j2.correction.x_m / km}, {"vy_mps", j2.correction.vy_m_s}}}};
}

json two_burn_json(const TwoBurnResult& r) {
  return {{"retro_pack_mass_kg", r.retro_pack_mass_kg},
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
          {"reaches_ground", r.reaches_ground}};
}

// ---- entry ------------------------------------------------------------------------------------

namespace {

json entry_head(const EntryJsonInputs& in) {
  json j;
  j["model"] = in.model;
  j["entry_altitude_km"] = in.entry_altitude_km;
  j["end_altitude_km"] = in.end_altitude_km;
  j["ld"] = in.ld;
  j["ballistic_coefficient_m2_kg"] = in.ballistic_coefficient_m2_kg;
  j["aero_source"] = in.aero_from_table ? "table" : "constant";
  j["u_bar_i"] = in.u_bar_i;
  j["gamma_i_deg"] = in.gamma_i_rad / kDeg;
  j["nose_radius_m"] = in.nose_radius_m;
  j["emissivity"] = in.emissivity;
  return j;
}

// The heating of both entry models: the peak heat flux (a ChapmanSample or EntrySample: where, and
// the wall temperature there) and the heat load.
template <class Sample>
void put_heating(json& j, const Sample& max_heat_flux, double heat_load_J_m2) {
  j["max_heat_flux_kcal_m2s"] = max_heat_flux.heat_flux_W_m2 / kJoulePerKcal;
  j["max_heat_flux_W_m2"] = max_heat_flux.heat_flux_W_m2;
  j["h_max_heat_flux_km"] = max_heat_flux.altitude_m / km;
  j["total_heat_over_k2S_kcal"] = heat_load_J_m2 / kJoulePerKcal;
  j["heat_load_J_m2"] = heat_load_J_m2;
  j["max_wall_temperature_K"] = max_heat_flux.wall_temperature_K;
}

}  // namespace

json entry_json(const EntryJsonInputs& in, const ChapmanResult& c, ChapmanForm form, const std::string& junction) {
  json j = entry_head(in);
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
  j["junction"] = junction;
  j["z_i"] = c.z_i;
  j["w_bar"] = c.w_bar;
  j["max_decel_g"] = c.max_deceleration.deceleration_m_s2 / kStandardGravity_m_s2;
  j["h_max_decel_km"] = c.max_deceleration.altitude_m / km;
  put_heating(j, c.max_heat_flux, c.heat_load_J_m2);
  return j;
}

json entry_json(const EntryJsonInputs& in, const EntryResult& r, const ReportSegment& seg, const std::string& atmosphere,
                const std::string& heating, const EntryTrims* trims) {
  json j = entry_head(in);
  if (trims && trims->rows) {
    json t = json::array();
    for (const TrimmedRow& row : *trims->rows)
      t.push_back({{"mach", row.mach}, {"alpha_trim_deg", row.alpha_trim_rad / kDeg}, {"CD", row.CD}, {"CL", row.CL},
                   {"ld", row.lift_to_drag}, {"ballistic_coefficient_m2_kg", row.ballistic_coefficient_m2_kg}});
    j["aero_table"] = {{"file", trims->file ? json(*trims->file) : json(nullptr)}, {"mass_kg", trims->mass_kg}, {"trim", t}};
    // The top-level L/D and B are then the table's at its highest Mach.
    if (!trims->rows->empty()) j["ld"] = trims->rows->back().lift_to_drag;
    if (!trims->rows->empty()) j["ballistic_coefficient_m2_kg"] = trims->rows->back().ballistic_coefficient_m2_kg;
  }
  j["atmosphere"] = atmosphere;
  j["heating"] = heating;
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
  put_heating(j, r.max_heat_flux, seg.heat_load_J_m2);
  j["steps"] = r.steps;
  return j;
}

std::vector<EntryHistoryRow> entry_history_rows(const ChapmanResult& c, ChapmanForm form) {
  std::vector<EntryHistoryRow> rows;
  rows.reserve(c.history.size());
  for (const ChapmanSample& s : c.history)
    rows.push_back({s.time_s, s.altitude_m, s.speed_m_s, s.gamma_rad, s.dynamic_pressure_Pa, s.deceleration_m_s2,
                    s.reynolds_per_m, s.heat_flux_W_m2, s.wall_temperature_K,
                    form == ChapmanForm::original ? s.range_inertial_m : s.range_earth_m, s.heat_load_J_m2});
  return rows;
}

std::vector<EntryHistoryRow> entry_history_rows(const EntryResult& r) {
  std::vector<EntryHistoryRow> rows;
  rows.reserve(r.history.size());
  for (const EntrySample& s : r.history)
    rows.push_back({s.time_s, s.altitude_m, s.relative_speed_m_s, s.relative_flight_path_rad, s.dynamic_pressure_Pa,
                    s.drag_deceleration_m_s2, s.reynolds_per_m, s.heat_flux_W_m2, s.wall_temperature_K, s.range_earth_m,
                    s.heat_load_J_m2});
  return rows;
}

// ---- pitch ------------------------------------------------------------------------------------

json pitch_summary_json(const PitchJsonInputs& in, const GeminiXiiPitchRun& flown, const PitchAnalysis& an,
                        const std::vector<double>& fixed_times) {
  const PitchRun& run = flown.run;
  const BankProgram& bank = flown.bank;
  const PitchVehicle& vehicle = in.vehicle;
  const ControlLaw& control = in.control;
  const PitchSample* mq = &run.history[an.max_q_index];
  const auto& fit = an.fit;
  json amp = json::object();
  for (std::size_t i = 0; i < fixed_times.size(); ++i)
    amp[fmt::format("{:g}", fixed_times[i])] =
        an.amplitude_at_fixed_rad[i] ? json(*an.amplitude_at_fixed_rad[i] / kDeg) : json(nullptr);
  json wkb_json = nullptr;
  if (an.anchor) {
    json at = json::object();
    for (const AmplitudePoint& p : an.slowly_varying_at_fixed) at[fmt::format("{:g}", p.time_s)] = number_or_null(p.amplitude_rad / kDeg);
    wkb_json = {{"anchor_time_s", an.anchor->time_s}, {"anchor_amplitude_deg", an.anchor->amplitude_rad / kDeg},
                {"alpha_amplitude_deg", at}};
  }
  json peaks = json::array();
  for (const Extremum& e : an.extrema)
    if (e.time_s >= mq->time_s) peaks.push_back({{"t_s", e.time_s}, {"alpha_deg", e.alpha_rad / kDeg}, {"max", e.maximum}});

  const PitchDerivatives dmq = flown.derivatives(mq->mach);
  json j;
  j["scenario"] = in.scenario;
  j["model"] = in.model;
  j["derivatives_source"] = in.tables_source ? "tables" : "report";
  j["tables"] = in.tables_source ? json(*in.tables_source) : json(nullptr);
  j["control"] = to_string(control);
  j["vehicle"] = {{"mass_kg", vehicle.mass_kg}, {"Iy_kg_m2", vehicle.Iy_kg_m2}, {"ref_area_m2", vehicle.ref_area_m2},
                  {"ref_length_m", vehicle.ref_length_m}, {"D_m", in.diameter_m}, {"D_source", in.diameter_source}};
  j["derivatives_at_max_q"] = {
      {"alpha_trim_deg", dmq.alpha_trim_rad / kDeg}, {"Cm_alpha_per_rad", dmq.Cm_alpha},
      {"CL_alpha_per_rad", dmq.CL_alpha}, {"Cmq_cV", dmq.Cmq_cV}, {"Cmalphadot_cV", dmq.Cmalphadot_cV},
      {"Cmq_plus_Cmalphadot_2VD", aero::cmq_2VD_from_cV(dmq.Cmq_cV + dmq.Cmalphadot_cV, vehicle.ref_length_m, in.diameter_m)}};
  j["frequency_constant_rad_s_per_sqrtPa"] = number_or_null(frequency_constant(vehicle, dmq));
  j["damping_constant_per_sqrt_kg_m3"] = number_or_null(damping_constant(vehicle, dmq));
  j["bank"] = {{"sigma0_deg", bank.sigma0_rad / kDeg}, {"roll_start_s", bank.roll_start_s},
               {"roll_rate_deg_s", in.roll_rate_deg_s}, {"ld", in.ld}, {"ld_at_trim", flown.ld_at_trim}};
  j["amplitude0_deg"] = in.amplitude0_deg;
  j["max_q_Pa"] = mq->dynamic_pressure_Pa;
  j["t_max_q_s"] = mq->time_s;
  j["h_max_q_km"] = mq->altitude_m / km;
  j["V_max_q_m_s"] = mq->speed_m_s;
  j["rho_max_q_kg_m3"] = mq->density_kg_m3;
  j["mach_max_q"] = mq->mach;
  j["omega_n_at_max_q_rad_s"] = number_or_null(mq->omega_n_rad_s);
  j["zeta_at_max_q"] = number_or_null(mq->zeta);
  if (control.kind == ControlLaw::Kind::pd && std::isfinite(mq->omega_n_rad_s)) {
    const ClosedLoop cl = closed_loop(mq->omega_n_rad_s, mq->zeta, control.K0_Nm_per_rad / vehicle.Iy_kg_m2,
                                      control.K1_Nms_per_rad / vehicle.Iy_kg_m2);
    j["closed_loop_at_max_q"] = {{"omega_n_rad_s", cl.omega_n_rad_s}, {"zeta", cl.zeta}};
  }
  j["alpha_amplitude_deg"] = amp;
  j["alpha_amplitude_at_max_q_deg"] = an.amplitude_at_max_q_rad / kDeg;
  j["alpha_amplitude_at_end_deg"] = an.amplitude_at_end_rad / kDeg;
  j["equivalent_zeta_after_max_q"] = fit ? number_or_null(fit->zeta_eq) : json(nullptr);
  if (fit)
    j["omega_n_fit_after_max_q"] = {{"t0_s", fit->t0_s}, {"t1_s", fit->t1_s}, {"omega_rad_s", fit->omega_rad_s},
                                    {"slope_rad_s2", fit->slope_rad_s2}};
  j["slowly_varying_envelope"] = wkb_json;
  j["peaks_after_max_q"] = peaks;
  j["divergent"] = an.divergent;
  // On-time means pulses: for the continuous pd law it is null (the torque is never off).
  j["thruster_on_time_s"] = control.kind == ControlLaw::Kind::pd ? json(nullptr) : json(run.thruster_on_time_s);
  j["thruster_angular_impulse_Nms"] = run.thruster_angular_impulse_Nms;
  j["propellant_kg"] = run.propellant_kg ? json(*run.propellant_kg) : json(nullptr);
  j["clamped"] = {{"mach", run.clamped_mach.any ? json({run.clamped_mach.min, run.clamped_mach.max}) : json(nullptr)},
                  {"damping_mach", run.clamped_damping_mach.any
                                       ? json({run.clamped_damping_mach.min, run.clamped_damping_mach.max})
                                       : json(nullptr)},
                  {"alpha_deg", run.clamped_alpha_rad.any
                                    ? json({run.clamped_alpha_rad.min / kDeg, run.clamped_alpha_rad.max / kDeg})
                                    : json(nullptr)}};
  j["final"] = {{"t_s", run.final.time_s}, {"altitude_km", run.final.altitude_m / km},
                {"V_m_s", run.final.speed_m_s}, {"mach", run.final.mach}};
  j["reached_end"] = run.reached_end;
  j["steps"] = run.steps;
  return j;
}

}  // namespace capsule::studies
