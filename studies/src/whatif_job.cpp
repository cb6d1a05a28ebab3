#include "capsule/studies/whatif_job.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <functional>
#include <limits>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include <fmt/core.h>

#include "capsule/aero/cases.hpp"
#include "capsule/aero/flow.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/atomic_file.hpp"
#include "capsule/aero/database.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/fingerprint.hpp"
#include "capsule/common/input_file.hpp"
#include "capsule/studies/job.hpp"
#include "capsule/studies/json.hpp"
#include "capsule/studies/plot.hpp"
#include "capsule/common/source_identity.hpp"
#include "capsule/version.hpp"

namespace capsule::studies {

std::vector<std::size_t> spread(std::size_t size, std::size_t n) {
  std::vector<std::size_t> out;
  if (size <= n) {
    for (std::size_t i = 0; i < size; ++i) out.push_back(i);
    return out;
  }
  if (n == 1) return {(size - 1) / 2};  // one of many: the middle
  for (std::size_t k = 0; k < n; ++k) out.push_back(k * (size - 1) / (n - 1));
  return out;
}

namespace {

namespace fs = std::filesystem;
constexpr double km = 1e3;


// ---- the effective case as JSON --------------------------------------------------------------

nlohmann::json case_json(const Case& pc) {
  const WhatIfCase& c = pc.whatif;
  nlohmann::json j;
  j["title"] = pc.name;
  j["case"] = pc.preset.empty() ? nlohmann::json(nullptr) : nlohmann::json(pc.preset);
  if (pc.body) {
    nlohmann::json params = nlohmann::json::object();
    for (const auto& [k, v] : c.body.parameters) params[sweep_key(k)] = v;
    j["body"] = {{"shape", c.body.shape.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.body.shape)},
                 {"mesh", c.body.mesh_file.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.body.mesh_file.string())},
                 {"parameters", params},
                 {"segments", c.body.resolution.azimuthal_segments},
                 {"max_edge_m", c.body.resolution.max_edge_m > 0 ? nlohmann::json(c.body.resolution.max_edge_m) : nlohmann::json(nullptr)}};
    j["reference"] = {{"area_m2", c.aero.ref.area_m2}, {"length_m", c.aero.ref.length_m},
                      {"cg_m", vector_json(c.aero.ref.point_B)}};
    j["flow"] = {{"mach", std::isfinite(c.aero.flow.mach) ? nlohmann::json(c.aero.flow.mach) : nlohmann::json("inf")},
                 {"gamma", c.aero.flow.gamma},
                 {"cp_max_law", aero::to_string(c.aero.flow.cp_max_law)},
                 {"cp_max", aero::cp_max(c.aero.flow)},
                 {"leeward", pc.leeward_text},
                 {"shadow", aero::to_string(c.shadow)}};
    j["trim"] = {{"alpha_min_deg", c.trim.alpha_min_rad / kDeg}, {"alpha_max_deg", c.trim.alpha_max_rad / kDeg},
                 {"scan_step_deg", c.trim.scan_step_rad / kDeg}, {"tolerance_deg", c.trim.tolerance_rad / kDeg},
                 {"beta_deg", 0.0}};
    j["damping"] = {{"enabled", c.damping.enabled}, {"afterbody", aero::to_string(c.damping.afterbody)},
                    {"vbar_ratio", c.damping.options.vbar_ratio}, {"step_deg", c.damping.options.step_rad / kDeg},
                    {"rates", "c/V"}};
    nlohmann::json ca = nlohmann::json::array();
    for (double a : c.curve_alpha_rad) ca.push_back(a / kDeg);
    j["curves"] = {{"alpha_deg", ca}};
    j["entry"] = {{"enabled", c.entry.enabled}};
    if (c.entry.enabled)
      j["entry"].update({{"mass_kg", c.entry.mass_kg},
                         {"altitude_km", c.entry.entry_altitude_m / km},
                         {"end_altitude_km", c.entry.end_altitude_m / km},
                         {"initial_state", fmt::format("Gemini XII: Kepler coast after dV {:g} m/s at phi* (dynamics::gemini_xii_entry_state)",
                                                       aero::GeminiCase::deorbit_dv_m_s)},
                         {"bank", "lift up throughout"},
                         {"atmosphere", c.entry.atmosphere},
                         {"inclination_deg", c.entry.inclination_rad / kDeg},
                         {"heating", c.entry.heating == dynamics::HeatingLaw::chapman ? "chapman" : "sutton-graves"},
                         {"nose_radius_m", c.entry.nose_radius_m ? nlohmann::json(*c.entry.nose_radius_m) : nlohmann::json("the shape's")},
                         {"mach", c.entry.mach}});
    if (c.pitch.enabled)  // absent without [pitch]: the files of a case without it stay as they were
      j["pitch"] = {{"enabled", true},
                    {"model", "linear (TR-651 (6.7)-(6.9)) along each point's entry, its derivatives held"},
                    {"amplitude0_deg", c.pitch.amplitude0_deg},
                    {"Iy_kg_m2", c.pitch.inertia_kg_m2(c.entry.mass_kg, c.aero.ref.length_m)},
                    {"Iy_source", c.pitch.Iy_kg_m2 ? "vehicle.Iy_kg_m2" : "m c^2"},
                    {"control", c.pitch.control},
                    {"control_period_s", c.pitch.control_period_s},
                    {"output_interval_s", c.pitch.output_interval_s},
                    {"fit_window_s", c.pitch.fit_window_s}};
    nlohmann::json sw = nlohmann::json::object();
    for (const auto& a : c.sweep) sw[a.key] = a.values;
    j["sweep"] = sw;
  }
  if (pc.deorbit) {
    const auto& d = *pc.deorbit;
    j["deorbit"] = {{"orbit", {{"a_km", d.orbit.semi_major_axis_m / km}, {"e", d.orbit.eccentricity},
                               {"H_km", d.orbit.height_m / km}, {"n_rad_s", d.orbit.mean_motion_rad_s}}},
                    {"dv_mps", d.dv_m_s},
                    {"phi_deg", pc.phi_text},
                    {"interface_altitude_km", d.interface_altitude_m / km},
                    {"inclination_deg", d.inclination_rad / kDeg}};
  }
  return j;
}

// ---- outputs -----------------------------------------------------------------------------------

std::string fnum(double x) { return std::isfinite(x) ? fmt::format("{:.10g}", x) : std::string("nan"); }

std::string axis_label(const SweepAxis& a) {
  if (a.kind == SweepAxis::Kind::cg_x) return "CG x_B (m)";
  if (a.kind == SweepAxis::Kind::cg_z) return "CG z_B (m)";
  std::string n = a.parameter;
  const bool deg = n.ends_with("-deg");
  if (deg) n.resize(n.size() - 4);
  std::replace(n.begin(), n.end(), '-', ' ');
  return n + (deg ? " (deg)" : " (m)");
}

std::string csv_text(const WhatIfResult& r, const WhatIfCase& c) {
  std::ostringstream o;
  o << "point";
  for (const auto& a : r.axes)
    if (a.kind == SweepAxis::Kind::shape_parameter) o << ',' << a.key;
  o << ",cg_x_m,cg_y_m,cg_z_m,trims_found,trimmed,stable,alpha_trim_deg,CL,CD,L_over_D,Cm_alpha_per_rad,CL_alpha_per_rad,"
       "Cm_alpha_error_per_rad,x_cp_minus_cg_m,Cmq_cV,Cmalphadot_cV,Cmq_plus_Cmalphadot_cV";
  if (c.entry.enabled)
    o << ",entry_reached_end,ballistic_coefficient_m2_kg,lift_up_L_over_D,max_deceleration_g,max_load_factor_g,"
         "t_max_deceleration_s,max_q_Pa,t_max_q_s,altitude_max_q_km,max_heat_flux_W_m2,heat_load_J_m2,entry_duration_s,"
         "range_earth_km";
  if (c.pitch.enabled)
    o << ",pitch_omega_n_at_max_q_rad_s,pitch_zeta_at_max_q,pitch_alpha_amplitude_at_max_q_deg,"
         "pitch_alpha_amplitude_at_end_deg,pitch_alpha_amplitude_max_after_max_q_deg,pitch_equivalent_zeta_after_max_q,"
         "pitch_divergent,pitch_thruster_on_time_s,pitch_thruster_angular_impulse_Nms";
  o << '\n';
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const auto& p = r.points[i];
    o << i;
    for (std::size_t k = 0; k < r.axes.size(); ++k)
      if (r.axes[k].kind == SweepAxis::Kind::shape_parameter) o << ',' << fnum(r.axes[k].values[p.index[k]]);
    o << ',' << fnum(p.cg_B.x()) << ',' << fnum(p.cg_B.y()) << ',' << fnum(p.cg_B.z()) << ',' << p.trims_found << ','
      << int(p.trimmed) << ',' << int(p.stable) << ',' << fnum(p.alpha_trim_rad / kDeg) << ',' << fnum(p.CL) << ','
      << fnum(p.CD) << ',' << fnum(p.L_over_D) << ',' << fnum(p.Cm_alpha) << ',' << fnum(p.CL_alpha) << ','
      << fnum(p.Cm_alpha_error) << ',' << fnum(p.x_cp_minus_cg_m) << ',' << fnum(p.Cmq_cV) << ',' << fnum(p.Cmalphadot_cV)
      << ',' << fnum(p.Cmq_plus_Cmalphadot_cV());
    if (c.entry.enabled) {
      if (p.entry) {
        const auto& e = *p.entry;
        o << ',' << int(e.reached_end) << ',' << fnum(e.ballistic_coefficient_m2_kg) << ',' << fnum(e.lift_up_L_over_D) << ','
          << fnum(e.max_deceleration_g) << ',' << fnum(e.max_load_factor_g) << ',' << fnum(e.t_max_deceleration_s) << ','
          << fnum(e.max_q_Pa) << ',' << fnum(e.t_max_q_s) << ',' << fnum(e.altitude_max_q_m / km) << ','
          << fnum(e.max_heat_flux_W_m2) << ',' << fnum(e.heat_load_J_m2) << ',' << fnum(e.duration_s) << ','
          << fnum(e.range_earth_m / km);
      } else {
        o << ",0";
        for (int k = 0; k < 12; ++k) o << ",nan";
      }
    }
    if (c.pitch.enabled) {
      if (p.pitch) {
        const auto& q = *p.pitch;
        o << ',' << fnum(q.omega_n_at_max_q_rad_s) << ',' << fnum(q.zeta_at_max_q) << ','
          << fnum(q.alpha_amplitude_at_max_q_rad / kDeg) << ',' << fnum(q.alpha_amplitude_at_end_rad / kDeg) << ','
          << fnum(q.alpha_amplitude_max_after_max_q_rad / kDeg) << ',' << fnum(q.equivalent_zeta_after_max_q) << ','
          << int(q.divergent) << ',' << fnum(q.thruster_on_time_s) << ',' << fnum(q.thruster_angular_impulse_Nms);
      } else {
        for (int k = 0; k < 6; ++k) o << ",nan";
        o << ",0,nan,nan";
      }
    }
    o << '\n';
  }
  return o.str();
}

std::string curves_csv_text(const WhatIfResult& r) {
  std::ostringstream o;
  o << "point,alpha_deg,Cm\n";
  for (std::size_t i = 0; i < r.points.size(); ++i)
    for (std::size_t a = 0; a < r.curve_alpha_rad.size(); ++a)
      o << i << ',' << fnum(r.curve_alpha_rad[a] / kDeg) << ',' << fnum(r.points[i].Cm_curve[a]) << '\n';
  return o.str();
}

nlohmann::json point_json(const WhatIfResult& r, std::size_t i, bool pitch = false) {
  const auto& p = r.points[i];
  nlohmann::json j;
  j["point"] = i;
  nlohmann::json at = nlohmann::json::object();
  for (std::size_t k = 0; k < r.axes.size(); ++k) at[r.axes[k].key] = r.axes[k].values[p.index[k]];
  j["at"] = at;
  j["cg_m"] = vector_json(p.cg_B);
  j["trims_found"] = p.trims_found;
  j["trimmed"] = p.trimmed;
  j["stable"] = p.stable;
  j["alpha_trim_deg"] = number_or_null(p.alpha_trim_rad / kDeg);
  j["CL"] = number_or_null(p.CL);
  j["CD"] = number_or_null(p.CD);
  j["L_over_D"] = number_or_null(p.L_over_D);
  j["Cm_alpha_per_rad"] = number_or_null(p.Cm_alpha);
  j["CL_alpha_per_rad"] = number_or_null(p.CL_alpha);
  j["Cm_alpha_error_per_rad"] = number_or_null(p.Cm_alpha_error);
  j["x_cp_minus_cg_m"] = number_or_null(p.x_cp_minus_cg_m);
  j["Cmq_cV"] = number_or_null(p.Cmq_cV);
  j["Cmalphadot_cV"] = number_or_null(p.Cmalphadot_cV);
  j["Cmq_plus_Cmalphadot_cV"] = number_or_null(p.Cmq_plus_Cmalphadot_cV());
  if (p.entry) {
    const auto& e = *p.entry;
    j["entry"] = {{"reached_end", e.reached_end},
                  {"ballistic_coefficient_m2_kg", e.ballistic_coefficient_m2_kg},
                  {"lift_up_L_over_D", e.lift_up_L_over_D},
                  {"max_deceleration_g", e.max_deceleration_g},
                  {"max_load_factor_g", e.max_load_factor_g},
                  {"t_max_deceleration_s", e.t_max_deceleration_s},
                  {"max_q_Pa", e.max_q_Pa},
                  {"t_max_q_s", e.t_max_q_s},
                  {"altitude_max_q_km", e.altitude_max_q_m / km},
                  {"max_heat_flux_W_m2", e.max_heat_flux_W_m2},
                  {"heat_load_J_m2", e.heat_load_J_m2},
                  {"duration_s", e.duration_s},
                  {"range_earth_km", e.range_earth_m / km}};
  } else {
    j["entry"] = nullptr;
  }
  if (p.pitch) {  // the names of `capsule pitch --json`
    const auto& q = *p.pitch;
    j["pitch"] = {{"omega_n_at_max_q_rad_s", number_or_null(q.omega_n_at_max_q_rad_s)},
                  {"zeta_at_max_q", number_or_null(q.zeta_at_max_q)},
                  {"alpha_amplitude_at_max_q_deg", number_or_null(q.alpha_amplitude_at_max_q_rad / kDeg)},
                  {"alpha_amplitude_at_end_deg", number_or_null(q.alpha_amplitude_at_end_rad / kDeg)},
                  {"alpha_amplitude_max_after_max_q_deg", number_or_null(q.alpha_amplitude_max_after_max_q_rad / kDeg)},
                  {"equivalent_zeta_after_max_q", number_or_null(q.equivalent_zeta_after_max_q)},
                  {"divergent", q.divergent},
                  {"thruster_on_time_s", number_or_null(q.thruster_on_time_s)},
                  {"thruster_angular_impulse_Nms", number_or_null(q.thruster_angular_impulse_Nms)}};
  } else if (pitch) {
    j["pitch"] = nullptr;
  }
  nlohmann::json cm = nlohmann::json::array();
  for (double v : p.Cm_curve) cm.push_back(number_or_null(v));
  j["Cm_curve"] = cm;
  return j;
}

std::string deorbit_csv_text(const std::vector<DeorbitPoint>& d, double interface_km) {
  std::ostringstream o;
  const std::string h = fmt::format("{:g}km", interface_km);
  o << "dv_mps,phi_deg,phi_is_optimal,phi_opt_deg,phi_limit_deg,k_nH_over_dV,eh_reaches_ground,eh_T_min,eh_yT_km,eh_range_km,"
       "eh_dRange_per_eps_km,kepler_reaches_ground,kepler_T_min,kepler_range_km,t_"
    << h << "_min,range_" << h << "_km,V_" << h << "_mps,gamma_" << h << "_deg,V_rel_" << h << "_mps,gamma_rel_" << h << "_deg\n";
  for (const auto& p : d) {
    const bool eh = p.euler_hill.reaches_ground;
    o << fnum(p.dv_m_s) << ',' << fnum(p.phi_rad / kDeg) << ',' << int(p.optimal) << ',' << fnum(p.phi_opt_rad / kDeg) << ','
      << fnum(p.phi_limit_rad / kDeg) << ',' << fnum(p.k) << ',' << int(eh) << ',' << fnum(eh ? p.euler_hill.T_s / 60 : NAN)
      << ',' << fnum(eh ? p.euler_hill.y_T_m / km : NAN) << ',' << fnum(eh ? p.euler_hill.range_m / km : NAN) << ','
      << fnum(eh ? p.euler_hill.dRange_d_eps_m / km : NAN) << ',' << int(p.kepler_reaches_ground) << ','
      << fnum(p.kepler_T_s / 60) << ',' << fnum(p.kepler_range_m / km) << ',' << fnum(p.t_interface_s / 60) << ','
      << fnum(p.range_interface_m / km) << ',' << fnum(p.V_interface_m_s) << ',' << fnum(p.gamma_interface_rad / kDeg) << ','
      << fnum(p.V_rel_interface_m_s) << ',' << fnum(p.gamma_rel_interface_rad / kDeg) << '\n';
  }
  return o.str();
}

nlohmann::json deorbit_json(const std::vector<DeorbitPoint>& d) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : d) {
    const bool eh = p.euler_hill.reaches_ground;
    a.push_back({{"dv_mps", p.dv_m_s},
                 {"phi_deg", number_or_null(p.phi_rad / kDeg)},
                 {"phi_is_optimal", p.optimal},
                 {"phi_opt_deg", number_or_null(p.phi_opt_rad / kDeg)},
                 {"phi_limit_deg", number_or_null(p.phi_limit_rad / kDeg)},
                 {"k_nH_over_dV", p.k},
                 {"euler_hill", {{"reaches_ground", eh},
                                 {"T_min", eh ? number_or_null(p.euler_hill.T_s / 60) : nullptr},
                                 {"yT_km", eh ? number_or_null(p.euler_hill.y_T_m / km) : nullptr},
                                 {"range_km", eh ? number_or_null(p.euler_hill.range_m / km) : nullptr},
                                 {"dRange_per_eps_km", eh ? number_or_null(p.euler_hill.dRange_d_eps_m / km) : nullptr}}},
                 {"kepler", {{"reaches_ground", p.kepler_reaches_ground},
                             {"T_min", number_or_null(p.kepler_T_s / 60)},
                             {"range_km", number_or_null(p.kepler_range_m / km)},
                             {"reaches_interface", p.reaches_interface},
                             {"t_interface_min", number_or_null(p.t_interface_s / 60)},
                             {"range_interface_km", number_or_null(p.range_interface_m / km)},
                             {"V_interface_mps", number_or_null(p.V_interface_m_s)},
                             {"gamma_interface_deg", number_or_null(p.gamma_interface_rad / kDeg)},
                             {"V_rel_interface_mps", number_or_null(p.V_rel_interface_m_s)},
                             {"gamma_rel_interface_deg", number_or_null(p.gamma_rel_interface_rad / kDeg)}}}});
  }
  return a;
}

// ---- figures ---------------------------------------------------------------------------------

std::string axis_value_text(const SweepAxis& a, double v) { return fmt::format("{} = {:g}", a.key, v); }

/// True if column `col` (1-based) of any row of `data` is finite: gnuplot stops on a panel whose
/// every point is undefined, so such a panel is drawn as `empty_panel()` instead.
bool any_finite(const std::vector<PlotData>& data, int col) {
  for (const auto& d : data)
    for (const auto& row : d.rows)
      if (static_cast<int>(row.size()) >= col && std::isfinite(row[col - 1])) return true;
  return false;
}

std::string empty_panel(const std::string& ylabel, const std::string& why) {
  return "set ylabel '" + ylabel + "'\nset label 9 '" + gnuplot_text(why) +
         "' at graph 0.5,0.5 center\nplot [0:1][0:1] NaN notitle\nunset label 9\n";
}

/// The points of one line along axis `ax` through the grid, the other axes at `fixed`.
std::vector<std::size_t> line_points(const WhatIfResult& r, std::size_t ax, const std::vector<std::size_t>& fixed) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    bool on = true;
    for (std::size_t k = 0; k < r.axes.size() && on; ++k)
      if (k != ax && r.points[i].index[k] != fixed[k]) on = false;
    if (on) out.push_back(i);
  }
  return out;
}

// ---- a campaign's figures: families and maps at the nominal point (issue 18) -------------------

/// Per axis, the index of the grid value nearest the case's own (the nominal point): the preset's
/// default of a swept shape parameter, the case's CG for a CG axis (`case_j` is case_json's).
std::vector<std::size_t> nominal_indices(const WhatIfResult& r, const nlohmann::json& case_j) {
  std::vector<std::size_t> out(r.axes.size(), 0);
  const geometry::ShapePreset* preset = nullptr;
  if (case_j.contains("body") && case_j["body"].value("shape", nlohmann::json()).is_string())
    preset = &geometry::shape_preset(case_j["body"]["shape"].get<std::string>());
  std::optional<Eigen::Vector3d> cg;
  if (case_j.contains("reference") && case_j["reference"].contains("cg_m")) {
    const auto& v = case_j["reference"]["cg_m"];
    cg = Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  }
  for (std::size_t k = 0; k < r.axes.size(); ++k) {
    const SweepAxis& a = r.axes[k];
    std::optional<double> v0;
    if (a.kind == SweepAxis::Kind::cg_x && cg) v0 = cg->x();
    if (a.kind == SweepAxis::Kind::cg_z && cg) v0 = cg->z();
    if (a.kind == SweepAxis::Kind::shape_parameter && preset)
      for (const auto& p : preset->parameters)
        if (p.name == a.parameter) v0 = p.default_value;
    if (!v0) {
      out[k] = (a.values.size() - 1) / 2;  // none known: the middle
      continue;
    }
    for (std::size_t i = 1; i < a.values.size(); ++i)
      if (std::abs(a.values[i] - *v0) < std::abs(a.values[out[k]] - *v0)) out[k] = i;
  }
  return out;
}

/// The point at the grid index `idx` (row-major, the last axis fastest).
const WhatIfPoint& point_at(const WhatIfResult& r, const std::vector<std::size_t>& idx) {
  std::size_t i = 0;
  for (std::size_t k = 0; k < r.axes.size(); ++k) i = i * r.axes[k].values.size() + idx[k];
  return r.points[i];
}

/// "key = value, ..." of the swept axes other than `skip`, at `idx`.
std::string held_text(const WhatIfResult& r, const std::vector<std::size_t>& idx, const std::vector<std::size_t>& skip) {
  std::string s;
  for (std::size_t k = 0; k < r.axes.size(); ++k)
    if (r.axes[k].values.size() > 1 && std::find(skip.begin(), skip.end(), k) == skip.end())
      s += (s.empty() ? "" : ", ") + axis_value_text(r.axes[k], r.axes[k].values[idx[k]]);
  return s;
}

/// The quantities of a campaign's families and maps, per point (NaN where a point has none).
struct CampaignField {
  const char* label;
  double (*value)(const WhatIfPoint&);
  const char* none;  ///< why a panel may have no value at all
};
constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();
const std::vector<CampaignField>& campaign_fields() {
  static const std::vector<CampaignField> f = {
      {"trim alpha (deg)", [](const WhatIfPoint& p) { return p.alpha_trim_rad / kDeg; }, "no trim in the range"},
      {"L/D at trim (C_L/C_D, signed)", [](const WhatIfPoint& p) { return p.L_over_D; }, "no trim in the range"},
      {"C_m_alpha at trim (1/rad)", [](const WhatIfPoint& p) { return p.Cm_alpha; }, "no trim in the range"},
      {"C_mq + C_malphadot (c/V)", [](const WhatIfPoint& p) { return p.Cmq_plus_Cmalphadot_cV(); }, "damping off or no trim"},
      {"entry: max deceleration (g)", [](const WhatIfPoint& p) { return p.entry ? p.entry->max_deceleration_g : kNoValue; },
       "no entry flown"},
      {"entry: heat load (MJ/m^2)", [](const WhatIfPoint& p) { return p.entry ? p.entry->heat_load_J_m2 / 1e6 : kNoValue; },
       "no entry flown"},
      {"pitch: amplitude at the end (deg)",
       [](const WhatIfPoint& p) { return p.pitch ? p.pitch->alpha_amplitude_at_end_rad / kDeg : kNoValue; }, "no pitch motion flown"},
      {"pitch: zeta at max q", [](const WhatIfPoint& p) { return p.pitch ? p.pitch->zeta_at_max_q : kNoValue; },
       "no pitch motion flown"}};
  return f;
}

/// The partner of axis `ax` in a family (one line per its value): the radial CG (the sensitive
/// one, TR-651 sec. 6.2), else the first other swept shape parameter, else any other swept axis.
std::optional<std::size_t> family_partner(const WhatIfResult& r, std::size_t ax) {
  std::optional<std::size_t> shape, any;
  for (std::size_t k = 0; k < r.axes.size(); ++k) {
    if (k == ax || r.axes[k].values.size() < 2) continue;
    if (r.axes[k].kind == SweepAxis::Kind::cg_z) return k;
    if (r.axes[k].kind == SweepAxis::Kind::shape_parameter && !shape) shape = k;
    if (!any) any = k;
  }
  return shape ? shape : any;
}

/// Every campaign field against axis `ax`, one line per value of its partner (at most 8), the
/// other axes at the nominal point.
void plot_family(const fs::path& png, const WhatIfResult& r, std::size_t ax, const std::vector<std::size_t>& nominal,
                 const std::string& title) {
  const auto& fields = campaign_fields();
  const std::optional<std::size_t> partner = family_partner(r, ax);
  const std::vector<std::size_t> lines = partner ? spread(r.axes[*partner].values.size(), 8) : std::vector<std::size_t>{0};
  std::vector<PlotData> data;
  std::vector<std::string> names;
  for (std::size_t l = 0; l < lines.size(); ++l) {
    PlotData d{"f" + std::to_string(l), {}};
    std::vector<std::size_t> idx = nominal;
    if (partner) idx[*partner] = lines[l];
    for (std::size_t i = 0; i < r.axes[ax].values.size(); ++i) {
      idx[ax] = i;
      const WhatIfPoint& p = point_at(r, idx);
      std::vector<double> row = {r.axes[ax].values[i]};
      for (const auto& f : fields) row.push_back(f.value(p));
      d.rows.push_back(row);
    }
    data.push_back(d);
    names.push_back(partner ? axis_value_text(r.axes[*partner], r.axes[*partner].values[lines[l]]) : std::string("the case"));
  }
  std::vector<std::size_t> skip = {ax};
  if (partner) skip.push_back(*partner);
  const std::string held = held_text(r, nominal, skip);
  std::string script = "set termoption noenhanced\nset multiplot layout 2,4 title '" +
                       gnuplot_text(title + (held.empty() ? "" : " (" + held + ")")) + "'\nset grid\n";
  script += "set xlabel '" + gnuplot_text(axis_label(r.axes[ax])) + "'\nset key top left font ',7'\n";
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const int col = static_cast<int>(f) + 2;
    if (!any_finite(data, col)) {
      script += empty_panel(fields[f].label, fields[f].none);
      continue;
    }
    script += std::string("set ylabel '") + fields[f].label + "'\nplot ";
    for (std::size_t l = 0; l < lines.size(); ++l)
      script += fmt::format("{}$f{} using 1:{} with linespoints lw 2 pt 7 ps 0.8 lc {} title '{}'", l ? ", " : "", l, col,
                            l + 1, gnuplot_text(names[l]));
    script += "\nunset key\n";  // the key once, in the first panel drawn
  }
  script += "unset multiplot\n";
  draw_gnuplot_png(png, data, script, 1900, 950, "output");
}

/// Every campaign field over the plane of axes `ax_x` and `ax_y`, the other axes at `fixed`:
/// each point's cell coloured by its value and labelled with it; a cell without a value is left
/// white; the nominal point's cell is outlined in black.
void plot_field_map(const fs::path& png, const WhatIfResult& r, std::size_t ax_x, std::size_t ax_y,
                    const std::vector<std::size_t>& fixed, const std::string& title) {
  const auto& fields = campaign_fields();
  const SweepAxis &X = r.axes[ax_x], &Y = r.axes[ax_y];
  auto half = [](const std::vector<double>& v, std::size_t i) {
    const double lo = i > 0 ? 0.5 * (v[i] - v[i - 1]) : 0.5 * (v[1] - v[0]);
    const double hi = i + 1 < v.size() ? 0.5 * (v[i + 1] - v[i]) : lo;
    return std::pair{lo, hi};
  };
  PlotData g{"g", {}};  // x, y, x-, x+, y-, y+, then the fields
  for (std::size_t ix = 0; ix < X.values.size(); ++ix)
    for (std::size_t iy = 0; iy < Y.values.size(); ++iy) {
      std::vector<std::size_t> idx = fixed;
      idx[ax_x] = ix;
      idx[ax_y] = iy;
      const WhatIfPoint& p = point_at(r, idx);
      const auto [xl, xh] = half(X.values, ix);
      const auto [yl, yh] = half(Y.values, iy);
      const double x = X.values[ix], y = Y.values[iy];
      std::vector<double> row = {x, y, x - xl, x + xh, y - yl, y + yh};
      for (const auto& f : fields) row.push_back(f.value(p));
      g.rows.push_back(row);
    }
  PlotData nom{"n", {}};  // the nominal point's cell, outlined
  {
    const std::size_t ix = fixed[ax_x], iy = fixed[ax_y];
    const auto [xl, xh] = half(X.values, ix);
    const auto [yl, yh] = half(Y.values, iy);
    nom.rows.push_back({X.values[ix], Y.values[iy], X.values[ix] - xl, X.values[ix] + xh, Y.values[iy] - yl, Y.values[iy] + yh});
  }
  const double x0 = X.values.front() - half(X.values, 0).first, x1 = X.values.back() + half(X.values, X.values.size() - 1).second;
  const double y0 = Y.values.front() - half(Y.values, 0).first, y1 = Y.values.back() + half(Y.values, Y.values.size() - 1).second;
  const std::string held = held_text(r, fixed, {ax_x, ax_y});
  std::string script = fmt::format(
      "set termoption noenhanced\nset multiplot layout 2,4 title '{}'\nset xrange [{}:{}]\nset yrange [{}:{}]\n"
      "set xlabel '{}'\nset ylabel '{}'\nset palette defined (0 '#3b4cc0', 1 '#8db0fe', 2 '#dddddd', 3 '#f49a7b', 4 '#b40426')\n"
      "set style textbox opaque noborder\nset colorbox\nunset key\nset tics front\n",
      gnuplot_text(title + (held.empty() ? "" : " (" + held + ")")), x0, x1, y0, y1, gnuplot_text(axis_label(X)),
      gnuplot_text(axis_label(Y)));
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const int col = static_cast<int>(f) + 7;
    script += std::string("set title '") + fields[f].label + "'\n";
    if (!any_finite({g}, col)) {
      script += "set label 9 '" + gnuplot_text(fields[f].none) + "' at graph 0.5,0.5 center\nplot NaN notitle\nunset label 9\n";
      continue;
    }
    script += fmt::format("plot $g using 1:2:3:4:5:6:{0} with boxxyerror fs solid 1.0 noborder lc palette, "
                          "$g using 1:2:(sprintf('%.3g', ${0})) with labels boxed font ',7', "
                          "$n using 1:2:3:4:5:6 with boxxyerror fs empty lw 3 lc rgb 'black'\n",
                          col);
  }
  script += "unset multiplot\n";
  draw_gnuplot_png(png, {g, nom}, script, 1900, 900, "output");
}

/// A campaign's figures (a case of three swept axes or more, or with the pitch motion): the
/// families against each swept axis (whatif_family_KEY.png), the map over the CG plane at the
/// nominal shape (whatif_map_cg.png) and over the first two swept shape parameters at the
/// nominal CG (whatif_map_shape.png). `stage` gives each figure's path.
void plot_campaign(const std::function<fs::path(const std::string&)>& stage, const WhatIfResult& r,
                   const std::vector<std::size_t>& nominal, const std::string& title) {
  std::vector<std::size_t> swept, shape;
  std::optional<std::size_t> ax_x, ax_z;
  for (std::size_t k = 0; k < r.axes.size(); ++k) {
    if (r.axes[k].values.size() < 2) continue;
    swept.push_back(k);
    if (r.axes[k].kind == SweepAxis::Kind::shape_parameter) shape.push_back(k);
    if (r.axes[k].kind == SweepAxis::Kind::cg_x) ax_x = k;
    if (r.axes[k].kind == SweepAxis::Kind::cg_z) ax_z = k;
  }
  for (std::size_t k : swept)
    plot_family(stage("whatif_family_" + r.axes[k].key + ".png"), r, k, nominal, title + ": against " + r.axes[k].key);
  if (ax_x && ax_z) plot_field_map(stage("whatif_map_cg.png"), r, *ax_x, *ax_z, nominal, title + ": CG plane");
  if (shape.size() >= 2) plot_field_map(stage("whatif_map_shape.png"), r, shape[0], shape[1], nominal, title + ": shape plane");
}

/// The families of curves along axis `ax`: one per combination of the other axes (at most
/// kMaxCurves, spread evenly over each other axis). With two other swept axes or more and the
/// nominal point given: one per value of the partner axis (family_partner), the rest at nominal.
constexpr std::size_t kMaxCurves = 8;
std::vector<std::pair<std::string, std::vector<std::size_t>>> families(const WhatIfResult& r, std::size_t ax,
                                                                       const std::vector<std::size_t>* nominal = nullptr) {
  std::size_t others = 0;
  for (std::size_t k = 0; k < r.axes.size(); ++k) others += k != ax && r.axes[k].values.size() > 1;
  if (nominal && others >= 2) {
    const std::size_t partner = *family_partner(r, ax);
    std::vector<std::pair<std::string, std::vector<std::size_t>>> out;
    for (std::size_t v : spread(r.axes[partner].values.size(), kMaxCurves)) {
      std::vector<std::size_t> fixed = *nominal;
      fixed[partner] = v;
      out.push_back({axis_value_text(r.axes[partner], r.axes[partner].values[v]), line_points(r, ax, fixed)});
    }
    return out;
  }
  std::vector<std::vector<std::size_t>> combos = {std::vector<std::size_t>(r.axes.size(), 0)};
  for (std::size_t k = 0; k < r.axes.size(); ++k) {
    if (k == ax) continue;
    const std::size_t budget = std::max<std::size_t>(1, kMaxCurves / combos.size());
    std::vector<std::vector<std::size_t>> next;
    for (const auto& c : combos)
      for (std::size_t v : spread(r.axes[k].values.size(), budget)) {
        auto d = c;
        d[k] = v;
        next.push_back(d);
      }
    combos = next;
  }
  std::vector<std::pair<std::string, std::vector<std::size_t>>> out;
  for (const auto& c : combos) {
    std::string label;
    for (std::size_t k = 0; k < r.axes.size(); ++k)
      if (k != ax && r.axes[k].values.size() > 1) label += (label.empty() ? "" : ", ") + axis_value_text(r.axes[k], r.axes[k].values[c[k]]);
    out.push_back({label.empty() ? std::string("trim") : label, line_points(r, ax, c)});
  }
  return out;
}

void plot_trim(const fs::path& png, const WhatIfResult& r, std::size_t ax, const std::string& title,
               const std::vector<std::size_t>* nominal = nullptr) {
  const auto fam = families(r, ax, nominal);
  std::string title_held = title;  // a campaign's families: the axes held at the nominal point
  std::size_t others = 0;
  for (std::size_t k = 0; k < r.axes.size(); ++k) others += k != ax && r.axes[k].values.size() > 1;
  if (nominal && others >= 2) {
    const std::string held = held_text(r, *nominal, {ax, *family_partner(r, ax)});
    if (!held.empty()) title_held += " (" + held + ")";
  }
  std::vector<PlotData> data;
  PlotData unstable{"u", {}};
  for (std::size_t f = 0; f < fam.size(); ++f) {
    PlotData d{fmt::format("c{}", f), {}};
    for (std::size_t i : fam[f].second) {
      const auto& p = r.points[i];
      const double x = r.axes[ax].values[p.index[ax]];
      d.rows.push_back({x, p.alpha_trim_rad / kDeg, p.L_over_D, p.CD, p.Cm_alpha, p.Cmq_plus_Cmalphadot_cV()});
      if (p.trimmed && !p.stable) unstable.rows.push_back({x, p.alpha_trim_rad / kDeg, p.L_over_D, p.CD, p.Cm_alpha, p.Cmq_plus_Cmalphadot_cV()});
    }
    data.push_back(d);
  }
  const bool any_unstable = !unstable.rows.empty();
  if (any_unstable) data.push_back(unstable);
  auto panel = [&](int col, const std::string& ylabel) {
    if (!any_finite(data, col)) return empty_panel(ylabel, "no trim in the range at any point");
    std::string s = "set ylabel '" + ylabel + "'\nplot ";
    for (std::size_t f = 0; f < fam.size(); ++f)
      s += fmt::format("{}$c{} using 1:{} with linespoints lw 2 pt 7 ps 0.8 title '{}'", f ? ", " : "", f, col,
                       gnuplot_text(fam[f].first));
    if (any_unstable)
      s += fmt::format(", $u using 1:{} with points pt 6 ps 2 lw 2 lc rgb 'red' title 'statically unstable trim'", col);
    return s + "\n";
  };
  std::string script = "set termoption noenhanced\nset multiplot layout 2,2 title '" + gnuplot_text(title_held) + "'\nset grid\n";
  script += "set key outside right top font ',8'\nset xlabel '" + axis_label(r.axes[ax]) + "'\n";
  script += panel(2, "trim alpha (deg)");
  script += panel(3, "L/D at trim (C_L/C_D, signed)");
  script += panel(4, "C_D at trim");
  script += panel(5, "C_m_alpha at trim (1/rad)");
  script += "unset multiplot\n";
  draw_gnuplot_png(png, data, script, 1500, 950, "output");
}

void plot_cg_map(const fs::path& png, const WhatIfResult& r, std::size_t ax_x, std::size_t ax_z,
                 const std::vector<std::size_t>& fixed, const std::string& title) {
  const SweepAxis &X = r.axes[ax_x], &Z = r.axes[ax_z];
  auto half = [](const std::vector<double>& v, std::size_t i) {
    const double lo = i > 0 ? 0.5 * (v[i] - v[i - 1]) : (v.size() > 1 ? 0.5 * (v[1] - v[0]) : 0.005);
    const double hi = i + 1 < v.size() ? 0.5 * (v[i + 1] - v[i]) : lo;
    return std::pair{lo, hi};
  };
  PlotData g{"g", {}};
  // splot grid order: x outer, z inner, a blank line after each x. The cell of a point reaches
  // halfway to its neighbours (boxxyerror with x, y, xlow, xhigh, ylow, yhigh).
  for (std::size_t ix = 0; ix < X.values.size(); ++ix) {
    for (std::size_t iz = 0; iz < Z.values.size(); ++iz) {
      auto key = fixed;
      key[ax_x] = ix;
      key[ax_z] = iz;
      const auto it = std::find_if(r.points.begin(), r.points.end(), [&](const auto& p) { return p.index == key; });
      const auto& p = *it;
      const auto [xl, xh] = half(X.values, ix);
      const auto [zl, zh] = half(Z.values, iz);
      const double x = X.values[ix], z = Z.values[iz];
      const double state = p.trimmed ? (p.stable ? 2.0 : 1.0) : 0.0;
      g.rows.push_back({x, z, p.alpha_trim_rad / kDeg, p.L_over_D, state, x - xl, x + xh, z - zl, z + zh});
    }
    g.rows.push_back({});
  }
  const double x0 = X.values.front() - half(X.values, 0).first, x1 = X.values.back() + half(X.values, X.values.size() - 1).second;
  const double z0 = Z.values.front() - half(Z.values, 0).first, z1 = Z.values.back() + half(Z.values, Z.values.size() - 1).second;
  // The cells: stable trim (C_m_alpha < 0) green, unstable trim pink, no trim in the range grey.
  std::string cells;
  const char* fill[3][2] = {{"#dddddd", "no trim in the range"}, {"#f4c7c7", "statically unstable trim"},
                            {"#cdeccd", "statically stable trim (C_m_alpha < 0)"}};
  for (int state = 0; state < 3; ++state) {
    bool any = false;
    for (const auto& row : g.rows) any = any || (!row.empty() && row[4] == state);
    if (any)
      cells += fmt::format("$g using ($5 == {} ? $1 : NaN):2:6:7:8:9 with boxxyerror fs solid 1.0 noborder lc rgb '{}' title '{}', ",
                           state, fill[state][0], fill[state][1]);
  }
  // Contours where the field has values: gnuplot stops on a field that is undefined everywhere.
  std::size_t finite_alpha = 0, finite_ld = 0;
  for (const auto& row : g.rows)
    if (!row.empty()) finite_alpha += std::isfinite(row[2]), finite_ld += std::isfinite(row[3]);
  std::string tables = "$ca << EOD\nEOD\n$cl << EOD\nEOD\n";
  if (finite_alpha >= 3) tables += "set table $ca\nsplot $g using 1:2:3\nunset table\n";
  if (finite_ld >= 3) tables += "set table $cl\nsplot $g using 1:2:4\nunset table\n";
  const std::string script = fmt::format(R"(set termoption noenhanced
set contour base
unset surface
set view map
set cntrparam levels auto 10
{8}unset contour
set surface
set multiplot layout 1,2 title '{0}'
set grid front
set xrange [{1}:{2}]
set yrange [{3}:{4}]
set xlabel '{5}'
set ylabel '{6}'
set key outside bottom center horizontal
set title 'trim alpha (deg)'
plot {7} \
     $ca using 1:2 with lines lw 2 lc rgb 'black' notitle, \
     $ca using 1:2:(sprintf('%.3g', $3)) every 6::2 with labels boxed font ',8' notitle, \
     $g using 1:2 with points pt 7 ps 0.4 lc rgb 'gray50' title 'points'
set title 'L/D at trim (C_L/C_D, signed: negative is lift toward +z_B)'
plot {7} \
     $cl using 1:2 with lines lw 2 lc rgb 'blue' notitle, \
     $cl using 1:2:(sprintf('%.3g', $3)) every 6::2 with labels boxed font ',8' notitle, \
     $g using 1:2 with points pt 7 ps 0.4 lc rgb 'gray50' title 'points'
unset multiplot)",
                                         gnuplot_text(title), x0, x1, z0, z1, axis_label(X), axis_label(Z), cells, tables);
  draw_gnuplot_png(png, {g}, script, 1400, 650, "output");
}

void plot_cm_curves(const fs::path& png, const WhatIfResult& r, const std::string& title) {
  constexpr std::size_t kMaxFamily = 24;
  const auto pick = spread(r.points.size(), kMaxFamily);
  std::vector<PlotData> data;
  std::string plot = "plot ";
  for (std::size_t k = 0; k < pick.size(); ++k) {
    const auto& p = r.points[pick[k]];
    PlotData d{fmt::format("m{}", k), {}};
    for (std::size_t a = 0; a < r.curve_alpha_rad.size(); ++a) d.rows.push_back({r.curve_alpha_rad[a] / kDeg, p.Cm_curve[a]});
    data.push_back(d);
    std::string label;
    for (std::size_t ax = 0; ax < r.axes.size(); ++ax)
      if (r.axes[ax].values.size() > 1) label += (label.empty() ? "" : ", ") + axis_value_text(r.axes[ax], r.axes[ax].values[p.index[ax]]);
    if (label.empty()) label = "the case";
    plot += fmt::format("$m{} using 1:2 with lines lw 2 title '{}', ", k, gnuplot_text(label));
  }
  plot += "0 with lines lc rgb 'black' dt 2 notitle\n";
  std::string t = title + (pick.size() < r.points.size() ? fmt::format(" ({} of {} points)", pick.size(), r.points.size()) : "");
  const std::string script = "set termoption noenhanced\nset title '" + gnuplot_text(t) +
                             "'\nset grid\nset key outside right font ',8'\nset xlabel 'alpha (deg)'\n"
                             "set ylabel 'C_m about the CG (positive nose-up)'\n" + plot;
  draw_gnuplot_png(png, data, script, 1300, 700, "output");
}

void plot_deorbit(const fs::path& png, const std::vector<DeorbitPoint>& d, double interface_km, const std::string& title) {
  // One curve per dV over the numeric phi values; phi* of each dV marked.
  std::map<double, std::vector<const DeorbitPoint*>> by_dv;
  for (const auto& p : d) by_dv[p.dv_m_s].push_back(&p);
  std::vector<PlotData> data;
  PlotData opt{"o", {}};
  std::string t_plot = "plot ", r_plot = "plot ", g_plot = "plot ", k_plot = "plot ";
  std::size_t k = 0;
  for (auto& [dv, pts] : by_dv) {
    std::sort(pts.begin(), pts.end(), [](auto* a, auto* b) { return a->phi_rad < b->phi_rad; });
    PlotData c{"d" + std::to_string(k), {}};
    for (const auto* p : pts) {
      const bool eh = p->euler_hill.reaches_ground;
      const std::vector<double> row = {p->phi_rad / kDeg, eh ? p->euler_hill.T_s / 60 : NAN, eh ? p->euler_hill.range_m / km : NAN,
                                       p->kepler_T_s / 60, p->kepler_range_m / km, p->gamma_interface_rad / kDeg,
                                       p->gamma_rel_interface_rad / kDeg, p->t_interface_s / 60};
      if (p->optimal) opt.rows.push_back(row);
      else c.rows.push_back(row);
    }
    if (c.rows.empty()) c.rows.push_back(std::vector<double>(8, NAN));
    data.push_back(c);
    const std::string lab = fmt::format("dV {:g} m/s", dv);
    const std::size_t lc = k + 1;  // one colour per dV in every panel
    t_plot += fmt::format("$d{0} using 1:2 with linespoints lw 2 pt 7 ps 0.7 lc {2} title '{1}, Euler-Hill', $d{0} using 1:4 with lines dt 2 lw 2 lc {2} title '{1}, Kepler', ", k, lab, lc);
    r_plot += fmt::format("$d{0} using 1:3 with linespoints lw 2 pt 7 ps 0.7 lc {2} title '{1}, Euler-Hill', $d{0} using 1:5 with lines dt 2 lw 2 lc {2} title '{1}, Kepler', ", k, lab, lc);
    g_plot += fmt::format("$d{0} using 1:6 with linespoints lw 2 pt 7 ps 0.7 lc {2} title '{1}, inertial', $d{0} using 1:7 with lines dt 2 lw 2 lc {2} title '{1}, relative to the air', ", k, lab, lc);
    k_plot += fmt::format("$d{0} using 1:8 with linespoints lw 2 pt 7 ps 0.7 lc {2} title '{1}', ", k, lab, lc);
    ++k;
  }
  if (opt.rows.empty()) opt.rows.push_back(std::vector<double>(8, NAN));
  data.push_back(opt);
  t_plot += "$o using 1:2 with points pt 4 ps 2 lw 2 lc rgb 'black' title 'phi* (optimal)'\n";
  r_plot += "$o using 1:3 with points pt 4 ps 2 lw 2 lc rgb 'black' title 'phi* (optimal)'\n";
  g_plot += "$o using 1:6 with points pt 4 ps 2 lw 2 lc rgb 'black' title 'phi* (optimal)'\n";
  k_plot += "$o using 1:8 with points pt 4 ps 2 lw 2 lc rgb 'black' title 'phi* (optimal)'\n";
  const std::string h = fmt::format("{:g}", interface_km);
  auto panel = [&](std::initializer_list<int> cols, const std::string& ylabel, const std::string& plot) {
    bool any = false;
    for (int col : cols) any = any || any_finite(data, col);
    if (!any) return empty_panel(ylabel, "not reached at any dV and phi");
    return "set ylabel '" + ylabel + "'\n" + plot;
  };
  const std::string script = "set termoption noenhanced\nset multiplot layout 2,2 title '" + gnuplot_text(title) +
                             "'\nset grid\nset key top right font ',8'\nset xlabel 'burn angle phi below retrograde (deg)'\n" +
                             panel({2, 4}, "time from the burn to the ground (min)", t_plot) +
                             panel({3, 5}, "range to the ground (km)", r_plot) + "set key bottom right\n" +
                             panel({6, 7}, "flight-path angle at " + h + " km (deg)", g_plot) +
                             panel({8}, "Kepler time to " + h + " km (min)", k_plot) + "unset multiplot\n";
  draw_gnuplot_png(png, data, script, 1300, 950, "output");
}


// ---- the job: chunks of points, serialised exactly ------------------------------------------------

constexpr const char* kManifestFormat = "capsule whatif manifest 1";
constexpr const char* kChunkFormat = "capsule whatif chunk 1";
constexpr const char* kDeorbitFormat = "capsule whatif deorbit 1";

/// A double as the shortest decimal that reads back as the same double (fmt's "{}"); "nan",
/// "inf" and "-inf" for the others. std::from_chars reads it back exactly.
std::string exact(double x) { return fmt::format("{}", x); }
double exact_value(const nlohmann::json& j) {
  const std::string s = j.get<std::string>();
  if (s == "nan" || s == "-nan") return std::numeric_limits<double>::quiet_NaN();
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) throw InputError("not a number: '" + s + "'");
  return v;
}
nlohmann::json exact_list(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(exact(x));
  return a;
}
std::vector<double> exact_values(const nlohmann::json& a) {
  std::vector<double> v;
  for (const auto& x : a) v.push_back(exact_value(x));
  return v;
}

/// The doubles of a result struct by name: one line per field, read and written by the same table.
template <class T>
struct Field {
  const char* name;
  double T::*member;
};
constexpr Field<WhatIfPoint> kPointFields[] = {
    {"alpha_trim_rad", &WhatIfPoint::alpha_trim_rad}, {"CL", &WhatIfPoint::CL}, {"CD", &WhatIfPoint::CD},
    {"L_over_D", &WhatIfPoint::L_over_D}, {"Cm_alpha", &WhatIfPoint::Cm_alpha}, {"CL_alpha", &WhatIfPoint::CL_alpha},
    {"Cm_alpha_error", &WhatIfPoint::Cm_alpha_error}, {"x_cp_minus_cg_m", &WhatIfPoint::x_cp_minus_cg_m},
    {"Cmq_cV", &WhatIfPoint::Cmq_cV}, {"Cmalphadot_cV", &WhatIfPoint::Cmalphadot_cV}};
constexpr Field<EntryOutcome> kEntryFields[] = {
    {"ballistic_coefficient_m2_kg", &EntryOutcome::ballistic_coefficient_m2_kg},
    {"lift_up_L_over_D", &EntryOutcome::lift_up_L_over_D}, {"max_deceleration_g", &EntryOutcome::max_deceleration_g},
    {"max_load_factor_g", &EntryOutcome::max_load_factor_g}, {"t_max_deceleration_s", &EntryOutcome::t_max_deceleration_s},
    {"max_q_Pa", &EntryOutcome::max_q_Pa}, {"t_max_q_s", &EntryOutcome::t_max_q_s},
    {"altitude_max_q_m", &EntryOutcome::altitude_max_q_m}, {"max_heat_flux_W_m2", &EntryOutcome::max_heat_flux_W_m2},
    {"heat_load_J_m2", &EntryOutcome::heat_load_J_m2}, {"duration_s", &EntryOutcome::duration_s},
    {"range_earth_m", &EntryOutcome::range_earth_m}};
constexpr Field<PitchOutcome> kPitchFields[] = {
    {"omega_n_at_max_q_rad_s", &PitchOutcome::omega_n_at_max_q_rad_s}, {"zeta_at_max_q", &PitchOutcome::zeta_at_max_q},
    {"alpha_amplitude_at_max_q_rad", &PitchOutcome::alpha_amplitude_at_max_q_rad},
    {"alpha_amplitude_at_end_rad", &PitchOutcome::alpha_amplitude_at_end_rad},
    {"alpha_amplitude_max_after_max_q_rad", &PitchOutcome::alpha_amplitude_max_after_max_q_rad},
    {"equivalent_zeta_after_max_q", &PitchOutcome::equivalent_zeta_after_max_q},
    {"thruster_on_time_s", &PitchOutcome::thruster_on_time_s},
    {"thruster_angular_impulse_Nms", &PitchOutcome::thruster_angular_impulse_Nms}};
constexpr Field<DeorbitPoint> kDeorbitFields[] = {
    {"dv_m_s", &DeorbitPoint::dv_m_s}, {"phi_rad", &DeorbitPoint::phi_rad}, {"k", &DeorbitPoint::k},
    {"phi_opt_rad", &DeorbitPoint::phi_opt_rad}, {"phi_limit_rad", &DeorbitPoint::phi_limit_rad},
    {"kepler_T_s", &DeorbitPoint::kepler_T_s}, {"kepler_range_m", &DeorbitPoint::kepler_range_m},
    {"t_interface_s", &DeorbitPoint::t_interface_s}, {"range_interface_m", &DeorbitPoint::range_interface_m},
    {"V_interface_m_s", &DeorbitPoint::V_interface_m_s}, {"gamma_interface_rad", &DeorbitPoint::gamma_interface_rad},
    {"V_rel_interface_m_s", &DeorbitPoint::V_rel_interface_m_s},
    {"gamma_rel_interface_rad", &DeorbitPoint::gamma_rel_interface_rad}};
constexpr Field<dynamics::EulerHillArrival> kEulerHillFields[] = {
    {"k", &dynamics::EulerHillArrival::k}, {"nT_rad", &dynamics::EulerHillArrival::nT_rad},
    {"T_s", &dynamics::EulerHillArrival::T_s}, {"y_T_m", &dynamics::EulerHillArrival::y_T_m},
    {"range_m", &dynamics::EulerHillArrival::range_m}, {"dnT_d_eps_rad", &dynamics::EulerHillArrival::dnT_d_eps_rad},
    {"dT_d_eps_s", &dynamics::EulerHillArrival::dT_d_eps_s}, {"dRange_d_eps_m", &dynamics::EulerHillArrival::dRange_d_eps_m}};

template <class T, std::size_t N>
nlohmann::json fields_json(const T& x, const Field<T> (&fields)[N]) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : fields) j[f.name] = exact(x.*f.member);
  return j;
}
template <class T, std::size_t N>
T fields_of(const nlohmann::json& j, const Field<T> (&fields)[N]) {
  T x{};
  for (const auto& f : fields) x.*f.member = exact_value(j.at(f.name));
  return x;
}

nlohmann::json point_chunk_json(const WhatIfPoint& p) {
  nlohmann::json j = fields_json(p, kPointFields);
  j["trims_found"] = p.trims_found;
  j["trimmed"] = p.trimmed;
  j["stable"] = p.stable;
  j["cg_m"] = exact_list({p.cg_B.x(), p.cg_B.y(), p.cg_B.z()});
  nlohmann::json shape = nlohmann::json::object();
  for (const auto& [name, value] : p.shape) shape[name] = exact(value);
  j["shape"] = shape;
  j["Cm_curve"] = exact_list(p.Cm_curve);
  j["entry"] = nullptr;
  if (p.entry) {
    j["entry"] = fields_json(*p.entry, kEntryFields);
    j["entry"]["reached_end"] = p.entry->reached_end;
  }
  j["pitch"] = nullptr;
  if (p.pitch) {
    j["pitch"] = fields_json(*p.pitch, kPitchFields);
    j["pitch"]["divergent"] = p.pitch->divergent;
  }
  return j;
}

WhatIfPoint point_of_chunk(const nlohmann::json& j) {
  WhatIfPoint p = fields_of(j, kPointFields);
  p.trims_found = j.at("trims_found");
  p.trimmed = j.at("trimmed");
  p.stable = j.at("stable");
  const std::vector<double> cg = exact_values(j.at("cg_m"));
  p.cg_B = Eigen::Vector3d(cg.at(0), cg.at(1), cg.at(2));
  for (const auto& [name, value] : j.at("shape").items()) p.shape[name] = exact_value(value);
  p.Cm_curve = exact_values(j.at("Cm_curve"));
  if (!j.at("entry").is_null()) {
    p.entry = fields_of(j["entry"], kEntryFields);
    p.entry->reached_end = j["entry"].at("reached_end");
  }
  if (!j.at("pitch").is_null()) {
    p.pitch = fields_of(j["pitch"], kPitchFields);
    p.pitch->divergent = j["pitch"].at("divergent");
  }
  return p;
}

nlohmann::json deorbit_chunk_json(const std::vector<DeorbitPoint>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const DeorbitPoint& p : rows) {
    nlohmann::json j = fields_json(p, kDeorbitFields);
    j["optimal"] = p.optimal;
    j["kepler_reaches_ground"] = p.kepler_reaches_ground;
    j["reaches_interface"] = p.reaches_interface;
    j["euler_hill"] = fields_json(p.euler_hill, kEulerHillFields);
    j["euler_hill"]["reaches_ground"] = p.euler_hill.reaches_ground;
    a.push_back(j);
  }
  return {{"format", kDeorbitFormat}, {"rows", a}};
}

std::vector<DeorbitPoint> deorbit_of_chunk(const nlohmann::json& j) {
  if (j.at("format") != kDeorbitFormat) throw InputError("unknown format");
  std::vector<DeorbitPoint> rows;
  for (const auto& r : j.at("rows")) {
    DeorbitPoint p = fields_of(r, kDeorbitFields);
    p.optimal = r.at("optimal");
    p.kepler_reaches_ground = r.at("kepler_reaches_ground");
    p.reaches_interface = r.at("reaches_interface");
    p.euler_hill = fields_of(r.at("euler_hill"), kEulerHillFields);
    p.euler_hill.reaches_ground = r["euler_hill"].at("reaches_ground");
    rows.push_back(p);
  }
  return rows;
}

nlohmann::json axes_json(const std::vector<SweepAxis>& axes) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& x : axes) {
    const char* kind = x.kind == SweepAxis::Kind::cg_x ? "cg_x" : x.kind == SweepAxis::Kind::cg_z ? "cg_z" : "shape_parameter";
    a.push_back({{"kind", kind}, {"parameter", x.parameter}, {"key", x.key}, {"values", exact_list(x.values)}});
  }
  return a;
}

std::vector<SweepAxis> axes_of(const nlohmann::json& a) {
  std::vector<SweepAxis> axes;
  for (const auto& j : a) {
    SweepAxis x;
    const std::string kind = j.at("kind");
    x.kind = kind == "cg_x" ? SweepAxis::Kind::cg_x : kind == "cg_z" ? SweepAxis::Kind::cg_z : SweepAxis::Kind::shape_parameter;
    x.parameter = j.at("parameter");
    x.key = j.at("key");
    x.values = exact_values(j.at("values"));
    axes.push_back(std::move(x));
  }
  return axes;
}

/// The axes as the points run over them (run_whatif's order): the shape parameters, then the CG,
/// each group in the file's order.
std::vector<SweepAxis> point_axes(const std::vector<SweepAxis>& sweep) {
  std::vector<SweepAxis> axes = sweep;
  std::stable_partition(axes.begin(), axes.end(), [](const SweepAxis& x) { return x.kind == SweepAxis::Kind::shape_parameter; });
  return axes;
}

std::vector<std::size_t> axis_sizes(const std::vector<SweepAxis>& axes) {
  std::vector<std::size_t> n;
  for (const auto& x : axes) n.push_back(x.values.size());
  return n;
}

/// A sub-grid: per axis the index range [first, second).
using Box = std::vector<std::pair<std::size_t, std::size_t>>;

/// The points [b, e) of the row-major grid `sizes` (from axis `level` on, the axes before fixed
/// by `prefix`) as sub-grids in order: a partial first row, the whole rows, a partial last row.
void boxes_of(std::size_t b, std::size_t e, const std::vector<std::size_t>& sizes, std::size_t level, Box& prefix,
              std::vector<Box>& out) {
  if (level == sizes.size()) {
    out.push_back(prefix);
    return;
  }
  std::size_t stride = 1;
  for (std::size_t k = level + 1; k < sizes.size(); ++k) stride *= sizes[k];
  const std::size_t lo = b / stride, hi = (e - 1) / stride;
  auto row = [&](std::size_t i, std::size_t rb, std::size_t re) {
    prefix.emplace_back(i, i + 1);
    boxes_of(rb, re, sizes, level + 1, prefix, out);
    prefix.pop_back();
  };
  if (lo == hi) return row(lo, b - lo * stride, e - lo * stride);
  std::size_t full_begin = lo, full_end = hi + 1;
  if (b % stride != 0) row(lo, b - lo * stride, stride), full_begin = lo + 1;
  if (e % stride != 0) full_end = hi;
  if (full_begin < full_end) {
    Box box = prefix;
    box.emplace_back(full_begin, full_end);
    for (std::size_t k = level + 1; k < sizes.size(); ++k) box.emplace_back(0, sizes[k]);
    out.push_back(box);
  }
  if (e % stride != 0) row(hi, 0, e - hi * stride);
}

/// Runs `f` (run_whatif or a validation) with its InputError under the case file's name and key.
template <class F>
auto as_case_error(const Case& c, F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    const std::string m = whatif_message(e);
    if (m.starts_with(c.file)) throw InputError(m);
    throw InputError(c.file + ": " + m);
  }
}

/// The chunk of points [b, e): run_whatif on each sub-grid of it (boxes_of), the points in
/// order. `tick` after each point.
std::string point_chunk(const Case& c, const std::vector<SweepAxis>& axes, std::size_t b, std::size_t e,
                        const std::function<void()>& tick) {
  std::vector<Box> boxes;
  Box prefix;
  boxes_of(b, e, axis_sizes(axes), 0, prefix, boxes);
  nlohmann::json points = nlohmann::json::array(), triangles = nlohmann::json::array();
  std::size_t meshes = 0, attitudes = 0;
  for (const Box& box : boxes) {
    WhatIfCase sub = c.whatif;
    for (SweepAxis& x : sub.sweep) {
      const std::size_t k = static_cast<std::size_t>(
          std::find_if(axes.begin(), axes.end(), [&x](const SweepAxis& y) { return y.key == x.key; }) - axes.begin());
      x.values.assign(axes[k].values.begin() + static_cast<std::ptrdiff_t>(box[k].first),
                      axes[k].values.begin() + static_cast<std::ptrdiff_t>(box[k].second));
    }
    const WhatIfResult r = as_case_error(c, [&] {
      return run_whatif(sub, [&tick](std::size_t, std::size_t) {
        if (tick) tick();
      });
    });
    for (const WhatIfPoint& p : r.points) points.push_back(point_chunk_json(p));
    meshes += r.meshes_built;
    for (std::size_t t : r.triangles) triangles.push_back(t);
    attitudes += r.attitudes_evaluated;
  }
  const nlohmann::json j = {{"format", kChunkFormat}, {"first_point", b},          {"points", points},
                            {"meshes_built", meshes},  {"triangles", triangles}, {"attitudes_evaluated", attitudes}};
  return j.dump() + "\n";
}

std::vector<std::string> whatif_task_files(const nlohmann::json& m) {
  const nlohmann::json& spec = m.at("spec");
  const std::size_t points = spec.at("points"), chunk = spec.at("chunk_points"), chunks = m.at("point_chunks");
  const std::size_t deorbit = m.at("deorbit_tasks");
  if (chunk == 0 || chunks != (points + chunk - 1) / chunk || deorbit > 1) throw InputError("its task counts do not match its grid");
  std::vector<std::string> names;
  for (std::size_t k = 0; k < chunks; ++k) names.push_back(fmt::format("p_{:06}.json", k));
  if (deorbit) names.push_back("deorbit.json");
  return names;
}

/// The what-if's folders for the job engine (capsule/studies/job.hpp).
const JobKind& whatif_kind() {
  static const JobKind kind{"what-if", kManifestFormat, "case, mesh, program version or source", "whatif.json",
                            [](const std::string& n) {
                              return n == "whatif.csv" || n == "whatif_cm_alpha.csv" || n == "whatif_deorbit.csv" ||
                                     (n.starts_with("whatif_") && n.ends_with(".png"));
                            },
                            whatif_task_files};
  return kind;
}

/// What a complete folder's outputs are made of: its manifest and its chunks, read back.
struct Assembled {
  nlohmann::json manifest;
  std::optional<WhatIfResult> result;
  std::vector<DeorbitPoint> deorbit;
  WhatIfCase columns;  ///< entry.enabled and pitch.enabled: the CSV's columns
  bool has_deorbit = false;
  double interface_km = 0.0;
};

Assembled assemble(const fs::path& dir, const nlohmann::json& manifest) {
  Assembled as;
  as.manifest = manifest;
  const nlohmann::json& spec = manifest.at("spec");
  as.columns.entry.enabled = spec.at("entry");
  as.columns.pitch.enabled = spec.at("pitch");
  as.has_deorbit = spec.at("deorbit");
  as.interface_km = exact_value(spec.at("interface_altitude_m")) / km;
  const std::vector<std::string> names = whatif_task_files(manifest);
  const std::size_t n_points = spec.at("points"), chunk = spec.at("chunk_points"), chunks = manifest.at("point_chunks");
  if (spec.at("body")) {
    WhatIfResult r;
    r.axes = axes_of(spec.at("axes"));
    r.curve_alpha_rad = exact_values(spec.at("curve_alpha_rad"));
    const std::vector<std::size_t> sizes = axis_sizes(r.axes);
    for (std::size_t k = 0; k < chunks; ++k) {
      const fs::path file = dir / "chunks" / names[k];
      try {
        const nlohmann::json j = nlohmann::json::parse(read_job_file(file, whatif_kind()));
        if (j.at("format") != kChunkFormat) throw InputError("unknown format");
        const std::size_t first = j.at("first_point"), count = std::min(chunk, n_points - k * chunk);
        if (first != k * chunk || j.at("points").size() != count) throw InputError("its points are not those of its chunk");
        for (std::size_t i = 0; i < count; ++i) {
          WhatIfPoint p = point_of_chunk(j["points"][i]);
          std::size_t rest = first + i;
          p.index.assign(sizes.size(), 0);
          for (std::size_t a = sizes.size(); a-- > 0; rest /= sizes[a]) p.index[a] = rest % sizes[a];
          r.points.push_back(std::move(p));
        }
        r.meshes_built += j.at("meshes_built").get<std::size_t>();
        for (const auto& t : j.at("triangles")) r.triangles.push_back(t);
        r.attitudes_evaluated += j.at("attitudes_evaluated").get<std::size_t>();
      } catch (const std::exception& e) {
        throw InputError(fmt::format("'{}': not a what-if chunk ({}); delete it and run again with --resume", file.string(), e.what()));
      }
    }
    as.result = std::move(r);
  }
  if (as.has_deorbit) {
    const fs::path file = dir / "chunks" / names.back();
    try {
      as.deorbit = deorbit_of_chunk(nlohmann::json::parse(read_job_file(file, whatif_kind())));
    } catch (const std::exception& e) {
      throw InputError(fmt::format("'{}': not a what-if chunk ({}); delete it and run again with --resume", file.string(), e.what()));
    }
  }
  return as;
}

/// Writes a complete folder's outputs (staged; whatif.json last) and returns whatif.json.
nlohmann::json write_outputs(const fs::path& dir, const Assembled& as, bool plots, int threads, double elapsed,
                             std::vector<std::string>& outputs) {
  const nlohmann::json& side = as.manifest.at("sidecar");
  const std::string title = side.at("title");
  const std::optional<WhatIfResult>& res = as.result;
  const std::vector<DeorbitPoint>& deorbit = as.deorbit;
  nlohmann::json j;
  j["program"] = "capsule";
  j["version"] = kVersion;
  j["source_identity"] = source_identity();
  j["threads"] = threads;
  j["command"] = side.at("command");
  j["case_file"] = side.at("case_file");
  j["conventions"] = {{"axes", "body axes B: origin at the nose, x_B forward along the axis, z_B toward the CG offset "
                               "(docs/notation.md)"},
                      {"L_over_D", "C_L/C_D with its sign: negative is lift toward +z_B; the entry flies the lift-up "
                                   "L/D = -C_L/C_D"},
                      {"rates", "C_mq, C_malphadot with c/V"},
                      {"units", "SI unless the key names the unit"}};
  j["case"] = as.manifest.at("spec").at("case");
  j["spec_hash"] = as.manifest.at("spec_hash");
  j["chunk_points"] = as.manifest.at("spec").at("chunk_points");
  nlohmann::json summary;
  if (res) {
    nlohmann::json axes = nlohmann::json::array();
    for (std::size_t k = 0; k < res->axes.size(); ++k) {
      const auto& ax = res->axes[k];
      const double slope = trim_slope(*res, k);  // rad per unit
      nlohmann::json e = {{"key", ax.key}, {"values", ax.values},
                          {"trim_slope_deg_per_unit", number_or_null(slope / kDeg)}};
      if (ax.kind != SweepAxis::Kind::shape_parameter || !ax.parameter.ends_with("-deg"))
        e["trim_slope_deg_per_cm"] = number_or_null(slope / kDeg / 100.0);
      axes.push_back(e);
    }
    std::size_t stable = 0, trimmed = 0;
    for (const auto& p : res->points) stable += p.trimmed && p.stable, trimmed += p.trimmed;
    summary = {{"points", res->points.size()},   {"trimmed", trimmed},
               {"stable", stable},               {"meshes_built", res->meshes_built},
               {"triangles_per_mesh", res->triangles}, {"attitudes_evaluated", res->attitudes_evaluated},
               {"elapsed_s", elapsed}};
    j["axes"] = axes;
    j["summary"] = summary;
    nlohmann::json pts = nlohmann::json::array();
    for (std::size_t i = 0; i < res->points.size(); ++i) pts.push_back(point_json(*res, i, as.columns.pitch.enabled));
    j["curve_alpha_deg"] = nlohmann::json::array();
    for (double al : res->curve_alpha_rad) j["curve_alpha_deg"].push_back(al / kDeg);
    j["points"] = pts;
  }
  if (as.has_deorbit) j["deorbit"] = deorbit_json(deorbit);

  // Data first, then the figures, all staged (each file complete or absent: temporary and rename).
  JobOutputs outs(dir);
  if (res) {
    outs.put("whatif.csv", csv_text(*res, as.columns));
    if (!res->curve_alpha_rad.empty()) {
      outs.put("whatif_cm_alpha.csv", curves_csv_text(*res));
    }
  }
  if (as.has_deorbit) {
    outs.put("whatif_deorbit.csv", deorbit_csv_text(deorbit, as.interface_km));
  }
  if (plots) {
    if (res) {
      // The trim figure's abscissa: the first swept shape parameter, else the radial CG (the
      // sensitive one, sec. 6.2), else the axial CG.
      std::optional<std::size_t> first, ax_x, ax_z;
      for (std::size_t k = 0; k < res->axes.size(); ++k) {
        if (res->axes[k].values.size() < 2) continue;
        if (res->axes[k].kind == SweepAxis::Kind::shape_parameter && !first) first = k;
        if (res->axes[k].kind == SweepAxis::Kind::cg_x) ax_x = k;
        if (res->axes[k].kind == SweepAxis::Kind::cg_z) ax_z = k;
      }
      if (!first) first = ax_z ? ax_z : ax_x;
      // A campaign (three swept axes or more, or the pitch motion): families and maps at the
      // nominal point too (plot_campaign).
      std::size_t n_swept = 0;
      for (const auto& ax : res->axes) n_swept += ax.values.size() > 1;
      const bool campaign = n_swept >= 3 || as.columns.pitch.enabled;
      const std::vector<std::size_t> nominal = nominal_indices(*res, as.manifest.at("spec").at("case"));
      if (first) {
        plot_trim(outs.stage("whatif_trim.png"), *res, *first, title + ": trim against " + res->axes[*first].key,
                  campaign ? &nominal : nullptr);
      }
      if (ax_x && ax_z) {
        // One map per shape point (at most 8).
        std::vector<std::size_t> shape_axes;
        std::size_t n_shape = 1;
        for (std::size_t k = 0; k < res->axes.size(); ++k)
          if (res->axes[k].kind == SweepAxis::Kind::shape_parameter) shape_axes.push_back(k), n_shape *= res->axes[k].values.size();
        for (std::size_t s : spread(n_shape, 8)) {
          std::vector<std::size_t> fixed(res->axes.size(), 0);
          std::size_t rest = s;
          std::string label;
          for (std::size_t q = shape_axes.size(); q-- > 0;) {
            const auto& ax = res->axes[shape_axes[q]];
            fixed[shape_axes[q]] = rest % ax.values.size();
            rest /= ax.values.size();
            label = axis_value_text(ax, ax.values[fixed[shape_axes[q]]]) + (label.empty() ? "" : ", ") + label;
          }
          const std::string name = n_shape == 1 ? "whatif_cg_map.png" : fmt::format("whatif_cg_map_{}.png", s);
          plot_cg_map(outs.stage(name), *res, *ax_x, *ax_z, fixed, title + ": CG map" + (label.empty() ? "" : " (" + label + ")"));
        }
      }
      if (!res->curve_alpha_rad.empty()) {
        plot_cm_curves(outs.stage("whatif_cm_alpha.png"), *res, title + ": C_m(alpha) per point");
      }
      if (campaign) plot_campaign([&outs](const std::string& name) { return outs.stage(name); }, *res, nominal, title);
    }
    if (as.has_deorbit) {
      plot_deorbit(outs.stage("whatif_deorbit.png"), deorbit, as.interface_km, title + ": deorbit dV and phi");
    }
  }
  j["output_dir"] = dir.string();
  // All complete: the earlier outputs go (whatif.json first), the new ones move in, whatif.json last.
  outputs = outs.commit(whatif_kind(), [&j](const std::vector<std::string>& files) {
    j["outputs"] = files;
    return j.dump(2) + "\n";
  });
  return j;
}


/// The spec a what-if folder's chunks depend on, and the manifest around it.
nlohmann::json whatif_manifest(const Case& pc, const std::vector<SweepAxis>& axes, std::size_t chunk_points,
                               const std::string& title, const std::vector<std::string>& command, const std::string& case_file,
                               bool plots) {
  const std::size_t points = pc.body ? pc.whatif.num_points() : 0;
  // A mesh file's and an afterbody table's contents matter, not only their names.
  std::string mesh_hash, afterbody_hash;
  if (pc.body && pc.whatif.body.shape.empty())
    mesh_hash = fnv1a64_hex(read_input_file(pc.whatif.body.mesh_file, "mesh file", kMaxTableFileBytes));
  if (pc.afterbody.text.starts_with("table:"))
    afterbody_hash = fnv1a64_hex(read_input_file(pc.afterbody.text.substr(6), "afterbody table", kMaxTableFileBytes));
  nlohmann::json spec = {{"case", case_json(pc)},
                         {"body", pc.body.has_value()},
                         {"axes", axes_json(axes)},
                         {"curve_alpha_rad", exact_list(pc.whatif.curve_alpha_rad)},
                         {"entry", pc.whatif.entry.enabled},
                         {"pitch", pc.whatif.pitch.enabled},
                         {"points", points},
                         {"chunk_points", chunk_points},
                         {"deorbit", pc.deorbit.has_value()},
                         {"interface_altitude_m", exact(pc.deorbit ? pc.deorbit->interface_altitude_m : 0.0)},
                         {"mesh_units", static_cast<int>(pc.whatif.body.read.units)},
                         {"mesh_retag_parts", pc.whatif.body.read.retag_parts},
                         {"mesh_file_fnv1a64", mesh_hash},
                         {"afterbody_table_fnv1a64", afterbody_hash}};
  add_build_identity(spec);
  const std::string hash = job_spec_hash(spec);
  return {{"format", kManifestFormat},
          {"spec", spec},
          {"spec_hash", hash},
          {"point_chunks", (points + chunk_points - 1) / chunk_points},
          {"deorbit_tasks", pc.deorbit ? 1 : 0},
          {"sidecar", {{"title", title}, {"command", command}, {"case_file", case_file}}},
          {"outputs", {{"plots", plots}}}};
}

}  // namespace

std::size_t whatif_chunk_points(const Case& c) {
  if (c.chunk_points) return *c.chunk_points;
  std::size_t cg = 1;
  for (const auto& a : c.whatif.sweep)
    if (a.kind != SweepAxis::Kind::shape_parameter) cg *= a.values.size();
  constexpr std::size_t kAtLeast = 16, kAtMost = 256;
  if (cg > kAtMost) return kAtMost;
  return cg * ((kAtLeast + cg - 1) / cg);
}

WhatIfComputation compute_whatif(const Case& c, const WhatIfProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  WhatIfComputation w;
  if (c.body) w.result = as_case_error(c, [&] { return run_whatif(c.whatif, progress); });
  try {
    if (c.deorbit) w.deorbit = run_deorbit_study(*c.deorbit);
  } catch (const InputError& e) {
    throw InputError(c.file + ": " + whatif_message(e));
  }
  w.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return w;
}

WhatIfRun run_whatif_job(const WhatIfRequest& a) {
  const auto t0 = std::chrono::steady_clock::now();
  (void)aero::shard_chunks(0, a.shard.index, a.shard.count);  // the shard's own check
  const fs::path case_path(a.case_file);
  WhatIfRun run;
  run.c = read_case(case_path, case_path.has_parent_path() ? case_path.parent_path() : fs::path("."), CaseJob::whatif);
  const Case& pc = run.c;
  // Every value is checked before the folder is touched (a chunk only checks its own points).
  if (pc.body) as_case_error(pc, [&] { pc.whatif.validate(); });
  if (pc.deorbit) {
    try {
      pc.deorbit->validate();
    } catch (const InputError& e) {
      throw InputError(pc.file + ": " + whatif_message(e));
    }
  }
  const fs::path dir = a.out_dir.empty() ? fs::path(case_path.stem()) : fs::path(a.out_dir);
  run.title = pc.name.empty() ? case_path.stem().string() : pc.name;
  const std::vector<SweepAxis> axes = point_axes(pc.whatif.sweep);
  const std::size_t chunk = whatif_chunk_points(pc);
  const std::size_t n_points = pc.body ? pc.whatif.num_points() : 0;

  JobRequest job;
  job.dir = dir;
  job.manifest = whatif_manifest(pc, axes, chunk, run.title, a.command, case_path.string(), a.plots);
  job.resume = a.resume;
  job.shard = a.shard;
  job.max_tasks = a.max_chunks;
  // Progress in points: those of the chunks this run computes.
  std::atomic<std::size_t> points_done{0};
  std::size_t points_to_do = 0;
  const std::size_t point_chunks = job.manifest.at("point_chunks");
  auto chunk_size = [&](std::size_t k) { return k < point_chunks ? std::min(chunk, n_points - k * chunk) : 0; };
  job.start = [&](const std::vector<std::size_t>& to_compute, std::size_t) {
    for (std::size_t k : to_compute) points_to_do += chunk_size(k);
  };
  const std::function<void()> tick = [&] {
    const std::size_t d = ++points_done;
    if (a.progress) a.progress(d, points_to_do);
  };
  job.compute = [&](std::size_t k, const fs::path& file) {
    if (k < point_chunks) {
      capsule::write_file_atomically(file, point_chunk(pc, axes, k * chunk, k * chunk + chunk_size(k), tick));
    } else {
      const std::vector<DeorbitPoint> rows = as_case_error(pc, [&] { return run_deorbit_study(*pc.deorbit); });
      capsule::write_file_atomically(file, deorbit_chunk_json(rows).dump() + "\n");
    }
  };
  const JobState state = run_job(whatif_kind(), job);
  run.dir = dir;
  run.complete = state.complete;
  run.tasks_total = state.total;
  run.tasks_done = state.done;
  run.tasks_computed = state.computed;
  run.tasks_pending = state.pending;
  // The job's time counts the reading and the folder too (whatif.json's elapsed_s, as before).
  run.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (run.complete) {
    Assembled as = assemble(dir, state.manifest);
    run.json = write_outputs(dir, as, a.plots, a.threads, run.elapsed_s, run.outputs);
    run.result = std::move(as.result);
    run.deorbit = std::move(as.deorbit);
  }
  run.summary = {{"output_dir", dir.string()},
                 {"complete", run.complete},
                 {"tasks_total", state.total},
                 {"tasks_done", state.done},
                 {"tasks_computed_now", state.computed},
                 {"shard", state.shard},
                 {"points_total", n_points},
                 {"chunk_points", chunk},
                 {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()},
                 {"files", run.outputs}};
  if (!run.complete) run.json = run.summary;
  return run;
}

WhatIfMerge merge_whatif(const WhatIfMergeRequest& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path out(a.out_dir);
  std::vector<std::string> command = {"capsule", "whatif", "merge", "-o", a.out_dir};
  command.insert(command.end(), a.dirs.begin(), a.dirs.end());
  const JobMerge merged =
      merge_job(whatif_kind(), a.dirs, out, [&command](nlohmann::json& m) { m["sidecar"]["command"] = command; });
  WhatIfMerge r;
  const Assembled as = assemble(out, merged.manifest);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.json = write_outputs(out, as, a.plots, a.threads, elapsed, r.outputs);
  r.title = merged.manifest.at("sidecar").at("title");
  r.tasks = merged.task_files.size();
  r.copied = merged.copied;
  r.summary = {{"output_dir", out.string()}, {"complete", true}, {"tasks_total", r.tasks}, {"copied", r.copied},
               {"files", r.outputs}};
  return r;
}

}  // namespace capsule::studies
