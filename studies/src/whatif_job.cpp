#include "capsule/studies/whatif_job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/core.h>

#include "capsule/aero/cases.hpp"
#include "capsule/aero/flow.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/atomic_file.hpp"
#include "capsule/common/error.hpp"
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

nlohmann::json point_json(const WhatIfResult& r, std::size_t i) {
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

/// The families of curves along axis `ax`: one per combination of the other axes (at most
/// kMaxCurves, spread evenly over each other axis).
constexpr std::size_t kMaxCurves = 8;
std::vector<std::pair<std::string, std::vector<std::size_t>>> families(const WhatIfResult& r, std::size_t ax) {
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

void plot_trim(const fs::path& png, const WhatIfResult& r, std::size_t ax, const std::string& title) {
  const auto fam = families(r, ax);
  std::vector<PlotData> data;
  PlotData unstable{"u", {}};
  for (std::size_t f = 0; f < fam.size(); ++f) {
    PlotData d{"c" + std::to_string(f), {}};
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
  std::string script = "set termoption noenhanced\nset multiplot layout 2,2 title '" + gnuplot_text(title) + "'\nset grid\n";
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
    PlotData d{"m" + std::to_string(k), {}};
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


/// Creates `dir` if needed and proves that a file can be written there; InputError about the field
/// "output".
void prepare_output_dir(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError("output", "'" + dir.string() + "' exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw InputError("output", "cannot create the folder '" + dir.string() + "': " + ec.message());
  const fs::path probe = capsule::temporary_beside(dir / "whatif.csv");
  {
    std::ofstream f(probe, std::ios::binary);
    if (!f || !(f << "probe") || !f.flush()) {
      fs::remove(probe, ec);
      throw InputError("output", "the folder '" + dir.string() + "' is not writable");
    }
  }
  fs::remove(probe, ec);
}


}  // namespace

WhatIfComputation compute_whatif(const Case& c, const WhatIfProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string& file = c.file;
  WhatIfComputation w;
  if (c.body) {
    try {
      w.result = run_whatif(c.whatif, progress);
    } catch (const InputError& e) {
      const std::string m = whatif_message(e);
      if (m.starts_with(file)) throw InputError(m);
      throw InputError(file + ": " + m);
    }
  }
  try {
    if (c.deorbit) w.deorbit = run_deorbit_study(*c.deorbit);
  } catch (const InputError& e) {
    throw InputError(file + ": " + whatif_message(e));
  }
  w.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return w;
}

WhatIfRun run_whatif_job(const WhatIfRequest& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path case_path(a.case_file);
  WhatIfRun run;
  run.c = read_case(case_path, case_path.has_parent_path() ? case_path.parent_path() : fs::path("."), CaseJob::whatif);
  const Case& pc = run.c;
  const fs::path dir = a.out_dir.empty() ? fs::path(case_path.stem()) : fs::path(a.out_dir);
  prepare_output_dir(dir);

  WhatIfComputation computed = compute_whatif(pc, a.progress);
  std::optional<WhatIfResult>& res = run.result;
  res = std::move(computed.result);
  std::vector<DeorbitPoint>& deorbit = run.deorbit;
  deorbit = std::move(computed.deorbit);
  // The job's time counts the reading and the folder too (whatif.json's elapsed_s, as before).
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::string title = pc.name.empty() ? case_path.stem().string() : pc.name;
  nlohmann::json& j = run.json;
  j["program"] = "capsule";
  j["version"] = kVersion;
  j["source_identity"] = source_identity();
  j["threads"] = a.threads;
  j["command"] = a.command;
  j["case_file"] = case_path.string();
  j["conventions"] = {{"axes", "body axes B: origin at the nose, x_B forward along the axis, z_B toward the CG offset "
                               "(docs/notation.md)"},
                      {"L_over_D", "C_L/C_D with its sign: negative is lift toward +z_B; the entry flies the lift-up "
                                   "L/D = -C_L/C_D"},
                      {"rates", "C_mq, C_malphadot with c/V"},
                      {"units", "SI unless the key names the unit"}};
  j["case"] = case_json(pc);
  std::vector<std::string>& outputs = run.outputs;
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
    for (std::size_t i = 0; i < res->points.size(); ++i) pts.push_back(point_json(*res, i));
    j["curve_alpha_deg"] = nlohmann::json::array();
    for (double al : res->curve_alpha_rad) j["curve_alpha_deg"].push_back(al / kDeg);
    j["points"] = pts;
  }
  if (pc.deorbit) j["deorbit"] = deorbit_json(deorbit);

  // Data first, then the figures (each file complete or absent: temporary and rename).
  if (res) {
    capsule::write_file_atomically(dir / "whatif.csv", csv_text(*res, pc.whatif));
    outputs.push_back("whatif.csv");
    if (!res->curve_alpha_rad.empty()) {
      capsule::write_file_atomically(dir / "whatif_cm_alpha.csv", curves_csv_text(*res));
      outputs.push_back("whatif_cm_alpha.csv");
    }
  }
  if (pc.deorbit) {
    capsule::write_file_atomically(dir / "whatif_deorbit.csv", deorbit_csv_text(deorbit, pc.deorbit->interface_altitude_m / km));
    outputs.push_back("whatif_deorbit.csv");
  }
  std::vector<std::string> figures;
  if (a.plots) {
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
      if (first) {
        plot_trim(dir / "whatif_trim.png", *res, *first, title + ": trim against " + res->axes[*first].key);
        figures.push_back("whatif_trim.png");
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
          plot_cg_map(dir / name, *res, *ax_x, *ax_z, fixed, title + ": CG map" + (label.empty() ? "" : " (" + label + ")"));
          figures.push_back(name);
        }
      }
      if (!res->curve_alpha_rad.empty()) {
        plot_cm_curves(dir / "whatif_cm_alpha.png", *res, title + ": C_m(alpha) per point");
        figures.push_back("whatif_cm_alpha.png");
      }
    }
    if (pc.deorbit) {
      plot_deorbit(dir / "whatif_deorbit.png", deorbit, pc.deorbit->interface_altitude_m / km, title + ": deorbit dV and phi");
      figures.push_back("whatif_deorbit.png");
    }
  }
  outputs.insert(outputs.end(), figures.begin(), figures.end());
  outputs.push_back("whatif.json");
  j["outputs"] = outputs;
  j["output_dir"] = dir.string();
  capsule::write_file_atomically(dir / "whatif.json", j.dump(2) + "\n");
  run.dir = dir;
  run.title = title;
  run.elapsed_s = elapsed;
  return run;
}

}  // namespace capsule::studies
