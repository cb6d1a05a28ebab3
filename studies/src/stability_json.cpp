// The JSON forms of the dynamic-stability commands (stability_json.hpp): the builders that
// apps/stability_commands.cpp, apps/tunnel_command.cpp and python/src/stability.cpp share.
#include "capsule/studies/stability_json.hpp"

#include <cmath>

#include "capsule/aero/cases.hpp"
#include "capsule/aero/rate_derivatives.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/units.hpp"
#include "capsule/geometry/mass_properties.hpp"
#include "capsule/geometry/transform.hpp"
#include "capsule/studies/json.hpp"

namespace capsule::studies {

namespace wt = capsule::windtunnel;
using nlohmann::json;

RateDiameter rate_diameter(const std::optional<double>& given_m, const geometry::Mesh& mesh,
                           const std::string& given_source) {
  if (given_m) return {*given_m, given_source};
  return {geometry::max_diameter_normal_to_x_m(mesh), "mesh: twice the largest distance of a vertex from the x_B axis"};
}

json model_trim_json(const aero::ModelTrim& t) {
  return json{{"alpha_deg", t.alpha_rad / kDeg}, {"CL", t.at_trim.CL},
              {"CD", t.at_trim.CD},              {"L_over_D", t.at_trim.L_over_D},
              {"Cm_alpha_per_rad", t.Cm_alpha},  {"stable", t.stable}};
}

json derivs_json(const std::string& body, const aero::AfterbodyModel& model, double mach, double alpha0_rad,
                 const std::optional<aero::ModelTrim>& trim, double vbar_ratio, double step_deg,
                 const aero::DampingDerivatives& dd, double ref_length_m, const RateDiameter& D) {
  const aero::SplitDerivatives& s = dd.split;
  const aero::EricssonDerivatives& e = dd.ericsson;
  const double forebody_Cmq = dd.forebody_Cmq_cV;
  const double Cmq = dd.Cmq_cV, Cmad = dd.Cmalphadot_cV;
  const double cref = ref_length_m;
  json trim_json = nullptr;
  if (trim)
    trim_json = {{"alpha_deg", trim->alpha_rad / kDeg}, {"CL", trim->at_trim.CL}, {"CD", trim->at_trim.CD},
                 {"L_over_D", trim->at_trim.L_over_D}, {"stable", trim->stable}};
  auto partial = [](const aero::SplitPartial& p) {
    return json{{"value", p.value}, {"error", p.error}, {"forward", p.forward}, {"backward", p.backward}};
  };
  return json{{"body", body},
              {"afterbody", aero::to_string(model)},
              {"mach", number_or_null(mach)},
              {"alpha0_deg", capsule::degrees_as_given(alpha0_rad)},
              {"trim", trim_json},
              {"vbar_ratio", vbar_ratio},
              {"step_deg", step_deg},
              {"x_N_m", s.x_N_m},
              {"x_S_m", number_or_null(s.xS_m)},
              {"xi_N", s.xi_N},
              {"xi_S", number_or_null(s.xi_S)},
              {"CS", s.CS0},
              {"afterbody_CA", s.afterbody.CA},
              {"afterbody_Cm", s.afterbody.Cm},
              {"dCS_dalphaS_per_rad", s.CS_aS.value},
              {"dCS_dalphaN_per_rad", s.CS_aN.value},
              {"dCS_dalphaS_error_per_rad", s.CS_aS.error},
              {"dCS_dalphaN_error_per_rad", s.CS_aN.error},
              {"split_partials_per_rad",
               {{"CS_alphaS", partial(s.CS_aS)}, {"CS_alphaN", partial(s.CS_aN)},
                {"Cm_alphaS", partial(s.Cm_aS)}, {"Cm_alphaN", partial(s.Cm_aN)},
                {"CL_alphaS", partial(s.CL_aS)}, {"CL_alphaN", partial(s.CL_aN)},
                {"CA_alphaS", partial(s.CA_aS)}, {"CA_alphaN", partial(s.CA_aN)}}},
              {"CS_alpha", e.CS_alpha},
              {"CS_q_cV", e.CS_q_cV},
              {"CS_alphadot_cV", e.CS_alphadot_cV},
              {"lag_V_dt_over_c", e.lag_V_over_c},
              {"CLbar_alpha_per_rad", dd.CLbar_alpha},
              {"Cmbar_alpha_per_rad", dd.Cmbar_alpha},
              {"CL_alpha_per_rad", dd.CL_alpha},
              {"Cm_alpha_per_rad", dd.Cm_alpha},
              {"afterbody_Cmq_cV", dd.afterbody_Cm.q_cV},
              {"afterbody_Cmalphadot_cV", dd.afterbody_Cm.alphadot_cV},
              {"forebody_Cmq_cV", forebody_Cmq},
              {"Cmq_cV", Cmq},
              {"Cmalphadot_cV", Cmad},
              {"Cmq_plus_Cmalphadot_cV", Cmq + Cmad},
              {"Cmq_plus_Cmalphadot_error_cV", dd.Cmq_plus_Cmalphadot_error_cV},
              {"ericsson_6_31",
               {{"CL_alpha_per_rad", e.CL_alpha},
                {"Cm_alpha_per_rad", e.Cm_alpha},
                {"afterbody_Cmq_cV", e.Cmq_cV},
                {"Cmalphadot_cV", e.Cmalphadot_cV},
                {"Cmq_plus_Cmalphadot_cV", e.Cmq_cV + forebody_Cmq + e.Cmalphadot_cV}}},
              {"dropped_by_6_31",
               {{"CL_alpha_per_rad", dd.dropped.CL_alpha},
                {"CL_alpha_CS0_sin_alpha0", dd.dropped.CL_alpha_CS0_sin_alpha0},
                {"Cm_alpha_per_rad", dd.dropped.Cm_alpha},
                {"Cmq_cV", dd.dropped.Cmq_cV},
                {"Cmalphadot_cV", dd.dropped.Cmalphadot_cV},
                {"CL_alpha_axial_per_rad", dd.dropped.CL_alpha_axial},
                {"Cm_alpha_axial_per_rad", dd.dropped.Cm_alpha_axial},
                {"Cmq_axial_cV", dd.dropped.Cmq_axial_cV},
                {"Cmalphadot_axial_cV", dd.dropped.Cmalphadot_axial_cV}}},
              {"D_m", D.m},
              {"D_source", D.source},
              {"forebody_Cmq_2VD", aero::cmq_2VD_from_cV(forebody_Cmq, cref, D.m)},
              {"Cmq_2VD", aero::cmq_2VD_from_cV(Cmq, cref, D.m)},
              {"Cmalphadot_2VD", aero::cmq_2VD_from_cV(Cmad, cref, D.m)},
              {"Cmq_plus_Cmalphadot_2VD", aero::cmq_2VD_from_cV(Cmq + Cmad, cref, D.m)},
              {"conventions",
               {{"cV", "rates non-dimensional with c/V, moments with S c (TR-651)"},
                {"2VD", "rates with D/(2V), moments with S D (NASA capsule literature)"}}}};
}

json stability_picture_json(const aero::FlightCondition& f, const aero::StabilityPicture& p) {
  return json{{"V_mps", f.V_m_s},
              {"omega_n_rad_s", number_or_null(p.omega_n_rad_s)},
              {"zeta", number_or_null(p.zeta)},
              {"two_zeta_omega_n_per_s", p.two_zeta_omega_n},
              {"static_stable", p.static_stable},
              {"dynamic_stable", p.dynamic_stable}};
}

json flight_stability_json(double q_Pa, double rho_kg_m3, double mass_kg, double Iy_kg_m2, const aero::Reference& ref,
                           const aero::DampingDerivatives& dd) {
  const aero::FlightCondition f{q_Pa, rho_kg_m3, std::sqrt(2 * q_Pa / rho_kg_m3), mass_kg, Iy_kg_m2};
  const aero::StabilityPicture p =
      aero::stability(f, ref.area_m2, ref.length_m, dd.CL_alpha, dd.Cm_alpha, dd.Cmq_cV, dd.Cmalphadot_cV);
  return stability_picture_json(f, p);
}

json calibration_json(const std::string& body, double target_trim_deg, const std::optional<double>& target_ld,
                      const aero::Calibration& cal, const std::optional<aero::ModelTrim>& newtonian) {
  return json{{"body", body},
              {"target_trim_deg", target_trim_deg},
              {"target_ld", target_ld ? json(*target_ld) : json(nullptr)},
              {"turn_deg", cal.turn_rad / kDeg},
              {"q_ratio", cal.q_ratio},
              {"afterbody", aero::to_string(cal.model)},
              {"ld_target_met", target_ld ? json(cal.ld_target_met) : json(nullptr)},
              {"ld_range_scanned", target_ld ? json::array({cal.ld_min, cal.ld_max}) : json(nullptr)},
              {"calibrated", model_trim_json(cal.trim)},
              {"newtonian", newtonian ? model_trim_json(*newtonian) : json(nullptr)}};
}

double default_model_inertia_kg_m2(const geometry::Mesh& mesh, double scale, const std::optional<double>& mass_kg,
                                   const Eigen::Vector3d& cg_m) {
  const geometry::Mesh scaled = geometry::scaled(mesh, scale);
  const double m = mass_kg ? *mass_kg : aero::GeminiCase::mass_kg * std::pow(scale, 3);
  const auto mp = geometry::solid_mass_properties(scaled, {m, 0.0});
  return mp.inertia_about(cg_m * scale)(1, 1);
}

json tunnel_sweep_json(const wt::CampaignResult& cr, wt::Method method, int runs) {
  json sweep = json::array();
  for (const wt::AmplitudeResult& r : cr.sweep) {
    json row = {{"amplitude_deg", capsule::degrees_as_given(r.amplitude_rad)}};
    if (method == wt::Method::free) {
      row["omega_on_rad_s"] = r.omega_on_rad_s;
      row["omega_off_rad_s"] = r.omega_off_rad_s;
      row["mu_on_1_s"] = r.mu_on_1_s;
      row["mu_off_1_s"] = r.mu_off_1_s;
    } else {
      row["frequency_hz"] = r.omega_rad_s / (2 * kPi);
      row["amplitude_ratio"] = r.amplitude_ratio;
      row["amplitude_ratio_unit"] = "rad per N m";
      row["phase_deg"] = r.phase_deg;
    }
    row["k"] = r.k;
    row["Cm_alpha_minus_k2_Cmqdot"] = r.Cm_alpha_minus_k2_Cmqdot.mean;
    row["Cmq_plus_Cmalphadot_cV"] = r.Cmq_plus_Cmalphadot_cV.mean;
    if (runs > 1) {
      row["Cm_alpha_minus_k2_Cmqdot_std_error"] = r.Cm_alpha_minus_k2_Cmqdot.std_error;
      row["Cmq_plus_Cmalphadot_cV_std_error"] = r.Cmq_plus_Cmalphadot_cV.std_error;
    }
    sweep.push_back(row);
  }
  return sweep;
}

json tunnel_json(const wt::CampaignSpec& campaign, const wt::CampaignResult& cr, const aero::AfterbodyModel& model,
                 const wt::TestSection& s, const wt::Mount& mount, const aero::Reference& ref,
                 const TunnelFlight& flight) {
  const json sweep = tunnel_sweep_json(cr, campaign.method, campaign.runs);
  const double alpha_m = campaign.alpha_neutral_rad, theta_s = cr.theta_static_rad;
  json j = sweep[0];
  j["method"] = campaign.method == wt::Method::free ? "free" : "forced";
  j["runs"] = campaign.runs;
  j["alpha_spring_neutral_deg"] = capsule::degrees_as_given(alpha_m);
  j["alpha_mean_deg"] = (alpha_m + theta_s) / kDeg;  // the static equilibrium on the sting
  j["afterbody"] = aero::to_string(model);
  j["delay_s"] = cr.delay_s;
  j["model"] = {{"Cm_alpha", cr.Cm_alpha},
                {"Cmq_plus_Cmalphadot_cV", cr.Cmq_plus_Cmalphadot_cV},
                {"Cm_alpha_minus_k2_Cmqdot", cr.at_test_frequency.in_phase},
                {"Cmq_plus_Cmalphadot_cV_at_k", cr.at_test_frequency.quadrature_cV},
                {"k", cr.k_test},
                {"at_alpha_deg", (alpha_m + theta_s) / kDeg}};
  if (cr.mount_from_tare)
    j["mount_from_tare"] = {{"spring_Nm_rad", cr.mount_from_tare->spring_Nm_rad},
                            {"damping_Nms_rad", cr.mount_from_tare->damping_Nms_rad},
                            {"inertia_kg_m2", cr.mount_from_tare->inertia_kg_m2}};
  j["test_section"] = {{"mach", s.mach}, {"q_Pa", s.q_Pa}, {"p_Pa", s.p_Pa}, {"T_K", s.T_K}, {"T0_K", s.T0_K},
                       {"V_mps", s.V_m_s}, {"rho_kg_m3", s.rho_kg_m3}, {"reynolds_per_m", s.reynolds_per_m}};
  j["mount"] = {{"spring_Nm_rad", mount.spring_Nm_rad}, {"damping_Nms_rad", mount.damping_Nms_rad},
                {"inertia_kg_m2", mount.inertia_kg_m2}};
  j["scale"] = campaign.scale;
  j["similarity"] = {{"k_tunnel", j["k"]},
                     {"k_flight", wt::flight_reduced_frequency(ref, cr.Cm_alpha, flight.q_Pa, flight.V_mps, flight.Iy_kg_m2)},
                     {"flight", {{"q_Pa", flight.q_Pa}, {"V_mps", flight.V_mps}, {"Iy_kg_m2", flight.Iy_kg_m2}}}};
  if (cr.sweep.size() > 1) j["sweep"] = sweep;
  if (const auto& tc = cr.table_check)
    j["table_check"] = {{"points", tc->samples},
                        {"max_front_Cm_error", tc->max_front_Cm_error},
                        {"max_afterbody_Cm_error", tc->max_afterbody_Cm_error},
                        {"front_Cm_range", tc->front_Cm_range},
                        {"afterbody_Cm_range", tc->afterbody_Cm_range}};
  return j;
}

}  // namespace capsule::studies
