// capsule derivs | calibrate
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <vector>

#include <fmt/core.h>

#include "capsule/common/angles.hpp"
#include "capsule/common/units.hpp"
#include "capsule/aero/afterbody.hpp"
#include "capsule/aero/calibration.hpp"
#include "capsule/aero/damping.hpp"
#include "capsule/aero/dynamic_derivatives.hpp"
#include "capsule/aero/rate_derivatives.hpp"
#include "capsule/common/error.hpp"
#include "capsule/studies/json.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace capsule::cli {
namespace {


using studies::number_or_null;

struct DerivsArgs {
  AeroOptions in;
  std::optional<double> alpha0_deg;
  bool at_trim = false;
  std::string afterbody = "newtonian";
  double vbar_ratio = 1.0;
  double step_deg = aero::kDefaultSplitStepRad / kDeg;
  std::optional<double> diameter_m;
  std::string split_table;
  std::string split_range_deg = "-15:15:1";
  std::string damping_table;
  std::string table_mach;
  std::optional<double> q_Pa, rho, mass, Iy;
  bool json = false;
};

// The Mach numbers of the damping table: --table-mach, or the case's --mach; finite, above 1,
// sorted, duplicates dropped.
std::vector<double> damping_table_machs(const DerivsArgs& a, const aero::AeroCase& c) {
  std::vector<double> machs =
      a.table_mach.empty() ? std::vector<double>{c.flow.mach} : parse_number_list(a.table_mach, "--table-mach", "Mach numbers");
  for (double m : machs)
    if (!std::isfinite(m) || m <= 1.0)
      throw InputError("--table-mach: the damping table's Mach numbers must be finite and above 1 (the default is --mach; "
                       "tabulate M -> infinity at a large finite Mach such as 1e6), got " + fmt::format("{:g}", m));
  std::sort(machs.begin(), machs.end());
  machs.erase(std::unique(machs.begin(), machs.end()), machs.end());
  return machs;
}

// The split table's offsets from alpha0 (--split-range-deg), which must straddle 0.
std::vector<double> split_offsets(const DerivsArgs& a) {
  const std::vector<double> rel = parse_angle_list_deg(a.split_range_deg, "--split-range-deg", 30.0);
  const auto [lo, hi] = std::minmax_element(rel.begin(), rel.end());
  if (!(*lo < 0 && *hi > 0))
    throw InputError(fmt::format("--split-range-deg: the offsets must straddle alpha0 (some below 0, some above), got "
                                 "{:g} to {:g} deg", *lo / kDeg, *hi / kDeg));
  return rel;
}

void run_derivs(const DerivsArgs& a) {
  const aero::AeroCase c = a.in.aero_case();
  split_offsets(a);  // checked up front, with or without --split-table
  if (a.alpha0_deg.has_value() == a.at_trim) throw UsageError("give exactly one of --alpha0-deg A and --at-trim");
  const aero::AfterbodyModel model = aero::parse_afterbody_model(a.afterbody);
  if (!(std::isfinite(a.vbar_ratio) && a.vbar_ratio > 0))
    throw InputError(fmt::format("--vbar-ratio: V_bar / V must be positive, got {}", a.vbar_ratio));
  const std::vector<double> table_machs = a.damping_table.empty() ? std::vector<double>{} : damping_table_machs(a, c);
  const geometry::Mesh mesh = a.in.mesh();
  aero::SplitBody body(mesh, a.in.shadow_options());

  double a0 = 0.0;
  nlohmann::json trim_json = nullptr;
  if (a.at_trim) {
    const auto t = aero::find_model_trim(body, c.flow, model, c.ref);
    if (!t) throw InputError("--at-trim: no stable trim in 0..40 deg with --afterbody " + a.afterbody);
    a0 = t->alpha_rad;
    trim_json = {{"alpha_deg", a0 / kDeg}, {"CL", t->at_trim.CL}, {"CD", t->at_trim.CD},
                 {"L_over_D", t->at_trim.L_over_D}, {"stable", t->stable}};
  } else {
    a0 = *a.alpha0_deg * kDeg;
    if (!(std::isfinite(a0) && std::abs(a0) < 60 * kDeg))
      throw InputError(fmt::format("--alpha0-deg: must lie in (-60, 60), got {}", *a.alpha0_deg));
  }
  aero::DampingOptions opt;
  opt.step_rad = a.step_deg * kDeg;
  opt.vbar_ratio = a.vbar_ratio;
  const aero::DampingDerivatives dd = aero::damping_derivatives(body, a0, c, model, opt);
  const aero::SplitDerivatives& s = dd.split;
  const aero::EricssonDerivatives& e = dd.ericsson;
  const double CLbar = dd.CLbar_alpha, Cmbar = dd.Cmbar_alpha, forebody_Cmq = dd.forebody_Cmq_cV;
  const double Cmq = dd.Cmq_cV, Cmad = dd.Cmalphadot_cV;
  const double cref = c.ref.length_m;
  const Diameter D = rate_diameter(a.diameter_m, mesh);

  auto partial = [](const aero::SplitPartial& p) {
    return nlohmann::json{{"value", p.value}, {"error", p.error}, {"forward", p.forward}, {"backward", p.backward}};
  };
  nlohmann::json j = {{"body", a.in.body_name()},
                      {"afterbody", aero::to_string(model)},
                      {"mach", number_or_null(c.flow.mach)},
                      {"alpha0_deg", capsule::degrees_as_given(a0)},
                      {"trim", trim_json},
                      {"vbar_ratio", a.vbar_ratio},
                      {"step_deg", a.step_deg},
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
                      {"CLbar_alpha_per_rad", CLbar},
                      {"Cmbar_alpha_per_rad", Cmbar},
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

  const bool flight = a.q_Pa || a.rho || a.mass || a.Iy;
  if (flight) {
    if (!(a.q_Pa && a.rho && a.mass && a.Iy)) throw UsageError("a flight condition needs all of --q-Pa, --rho, --mass, --Iy");
    aero::FlightCondition f{*a.q_Pa, *a.rho, std::sqrt(2 * *a.q_Pa / *a.rho), *a.mass, *a.Iy};
    const aero::StabilityPicture p = aero::stability(f, c.ref.area_m2, cref, dd.CL_alpha, dd.Cm_alpha, Cmq, Cmad);
    j["stability"] = {{"V_mps", f.V_m_s},
                      {"omega_n_rad_s", number_or_null(p.omega_n_rad_s)},
                      {"zeta", number_or_null(p.zeta)},
                      {"two_zeta_omega_n_per_s", p.two_zeta_omega_n},
                      {"static_stable", p.static_stable},
                      {"dynamic_stable", p.dynamic_stable}};
  }
  if (!a.split_table.empty()) {
    const std::vector<double> rel = split_offsets(a);
    std::vector<double> grid;
    for (double r : rel) grid.push_back(a0 + r);
    aero::split_table(body, grid, grid, c.flow, model, c.ref).write(a.split_table);
    j["split_table"] = a.split_table;
  }
  std::optional<aero::DampingTable> damping;
  if (!a.damping_table.empty()) {
    damping = aero::build_damping_table(body, c, model, table_machs, opt);
    damping->description = a.in.body_name() + "; " + damping->description;
    damping->diameter_m = D.m;
    damping->diameter_source = D.source;
    damping->write(a.damping_table);
    j["damping_table"] = a.damping_table;
  }
  if (a.json) {
    print_json(j);
    return;
  }
  fmt::print("{} at alpha0 {:.3f} deg, afterbody {} (M {}):\n", a.in.body_name(), a0 / kDeg, aero::to_string(model),
             std::isinf(c.flow.mach) ? std::string("inf") : fmt::format("{:g}", c.flow.mach));
  fmt::print("  split model: C_S {:.5f}, x_S {:.4f} m (xi_S {:.4f}), x_N {:.4f} m (xi_N {:.4f})\n", s.CS0, s.xS_m, s.xi_S,
             s.x_N_m, s.xi_N);
  fmt::print("  dC_S/dalpha_S {:.5f} +- {:.2g}, dC_S/dalpha_N {:.5f} +- {:.2g} /rad (step {} deg)\n", s.CS_aS.value,
             s.CS_aS.error, s.CS_aN.value, s.CS_aN.error, a.step_deg);
  fmt::print("  afterbody C_m about the CG {:.5f}: dC_m/dalpha_S {:.5f} +- {:.2g}, dC_m/dalpha_N {:.5f} +- {:.2g} /rad\n",
             s.afterbody.Cm, s.Cm_aS.value, s.Cm_aS.error, s.Cm_aN.value, s.Cm_aN.error);
  fmt::print("  C_S_alpha {:.4f}, C_S_q {:.4f}, C_S_alphadot {:.4f} (c/V; V_bar/V {})\n", e.CS_alpha, e.CS_q_cV,
             e.CS_alphadot_cV, a.vbar_ratio);
  fmt::print("  C_L_alpha {:.4f} /rad (front panel {:.4f}), C_m_alpha {:.4f} /rad (front panel {:.4f})\n", dd.CL_alpha,
             CLbar, dd.Cm_alpha, Cmbar);
  fmt::print("  C_mq {:.4f} (afterbody {:.4f} + forebody {:.4f}), C_malphadot {:.4f}; sum {:.4f} +- {:.2g} (c/V), {:.4f} "
             "(qD/2V, D {:.4g} m)\n",
             Cmq, dd.afterbody_Cm.q_cV, forebody_Cmq, Cmad, Cmq + Cmad, dd.Cmq_plus_Cmalphadot_error_cV,
             aero::cmq_2VD_from_cV(Cmq + Cmad, cref, D.m), D.m);
  fmt::print("  (6.31) as printed: C_L_alpha {:.4f}, C_m_alpha {:.4f}, C_mq {:.4f}, C_malphadot {:.4f}; it drops {:+.2e}, "
             "{:+.2e}, {:+.2e}, {:+.2e}\n",
             e.CL_alpha, e.Cm_alpha, e.Cmq_cV + forebody_Cmq, e.Cmalphadot_cV, dd.dropped.CL_alpha, dd.dropped.Cm_alpha,
             dd.dropped.Cmq_cV, dd.dropped.Cmalphadot_cV);
  if (flight)
    fmt::print("  at q {} Pa, rho {} kg/m^3: omega_n {:.4f} rad/s, zeta {:.5f}; {}, {}\n", *a.q_Pa, *a.rho,
               j["stability"]["omega_n_rad_s"].is_null() ? NAN : j["stability"]["omega_n_rad_s"].get<double>(),
               j["stability"]["zeta"].is_null() ? NAN : j["stability"]["zeta"].get<double>(),
               j["stability"]["static_stable"].get<bool>() ? "statically stable" : "statically UNSTABLE",
               j["stability"]["dynamic_stable"].get<bool>() ? "dynamically stable" : "dynamically UNSTABLE");
  if (damping) {
    fmt::print("  damping table {} (c/V, per rad):\n", a.damping_table);
    for (const aero::DampingRow& r : damping->rows())
      fmt::print("    M {:<8g} trim {:7.3f} deg  C_L_alpha {:8.4f}  C_m_alpha {:8.4f}  C_mq {:8.4f}  C_malphadot {:8.4f}  "
                 "sum {:8.4f}\n",
                 r.mach, r.alpha_trim_rad / kDeg, r.CL_alpha, r.Cm_alpha, r.Cmq_cV, r.Cmalphadot_cV,
                 r.Cmq_plus_Cmalphadot_cV());
  }
}

struct CalibrateArgs {
  AeroOptions in;
  double target_trim_deg = 14.0;
  std::optional<double> target_ld;
  double turn_deg = 25.0;
  bool json = false;
};

void run_calibrate(const CalibrateArgs& a) {
  const aero::AeroCase c = a.in.aero_case();
  if (!(std::isfinite(a.turn_deg) && a.turn_deg > 0 && a.turn_deg < 90))
    throw InputError(fmt::format("--turn-deg: must lie in (0, 90), got {}", a.turn_deg));
  const geometry::Mesh mesh = a.in.mesh();
  aero::SplitBody body(mesh, a.in.shadow_options());
  const auto newt = aero::find_model_trim(body, c.flow, aero::parse_afterbody_model("newtonian"), c.ref);
  const aero::Calibration cal =
      aero::calibrate_reattachment(body, c.flow, c.ref, a.target_trim_deg * kDeg, a.target_ld, a.turn_deg * kDeg);
  auto state = [](const aero::ModelTrim& t) {
    return nlohmann::json{{"alpha_deg", t.alpha_rad / kDeg}, {"CL", t.at_trim.CL},          {"CD", t.at_trim.CD},
                          {"L_over_D", t.at_trim.L_over_D},  {"Cm_alpha_per_rad", t.Cm_alpha}, {"stable", t.stable}};
  };
  nlohmann::json j = {{"body", a.in.body_name()},
                      {"target_trim_deg", a.target_trim_deg},
                      {"target_ld", a.target_ld ? nlohmann::json(*a.target_ld) : nlohmann::json(nullptr)},
                      {"turn_deg", cal.turn_rad / kDeg},
                      {"q_ratio", cal.q_ratio},
                      {"afterbody", aero::to_string(cal.model)},
                      {"ld_target_met", a.target_ld ? nlohmann::json(cal.ld_target_met) : nlohmann::json(nullptr)},
                      {"ld_range_scanned", a.target_ld ? nlohmann::json::array({cal.ld_min, cal.ld_max}) : nlohmann::json(nullptr)},
                      {"calibrated", state(cal.trim)},
                      {"newtonian", newt ? state(*newt) : nlohmann::json(nullptr)}};
  if (a.json) {
    print_json(j);
    return;
  }
  fmt::print("reattachment calibrated to trim {} deg: --afterbody {}\n", a.target_trim_deg, aero::to_string(cal.model));
  if (a.target_ld && !cal.ld_target_met)
    fmt::print("  |L/D| {} is out of reach: with the trim held at {} deg, the turns 2..60 deg that trim give |L/D| "
               "{:.4f} to {:.4f}; the turn stays at {} deg\n",
               *a.target_ld, a.target_trim_deg, cal.ld_min, cal.ld_max, a.turn_deg);
  auto line = [](const char* what, const aero::ModelTrim& t) {
    fmt::print("  {:<10} trim {:7.3f} deg  C_L {:8.4f}  C_D {:7.4f}  L/D {:8.4f}  C_m_alpha {:8.4f} /rad\n", what,
               t.alpha_rad / kDeg, t.at_trim.CL, t.at_trim.CD, t.at_trim.L_over_D, t.Cm_alpha);
  };
  if (newt) line("newtonian", *newt);
  line("calibrated", cal.trim);
}

}  // namespace

void add_stability_commands(CLI::App& app) {
  auto da = std::make_shared<DerivsArgs>();
  CLI::App* d = app.add_subcommand("derivs", "dynamic derivatives: the split-model experiment, Ericsson's time lag and the "
                                             "forebody's rotational damping (TR-651 sec. 6.4)");
  da->in.add_to(*d);
  d->add_option("--alpha0-deg", da->alpha0_deg, "angle of attack of the expansion, deg");
  d->add_flag("--at-trim", da->at_trim, "expand about the stable trim under the afterbody model");
  d->add_option("--afterbody", da->afterbody, "newtonian | reattachment[:turn_deg=N,q_ratio=E,...] | table:FILE")
      ->capture_default_str();
  d->add_option("--vbar-ratio", da->vbar_ratio, "V_bar / V: the mean convective speed past the shoulder")->capture_default_str();
  d->add_option("--step-deg", da->step_deg, "split-model difference step, deg [0.01, 5]")->capture_default_str();
  d->add_option("--diameter", da->diameter_m, "D of NASA's rate convention, m (default: the mesh's maximum diameter)");
  d->add_option("--split-table", da->split_table, "write C_S over (alpha_S, alpha_N) as CSV (the table model's format)");
  d->add_option("--split-range-deg", da->split_range_deg, "offsets from alpha0 of the split table's grid, deg")
      ->capture_default_str();
  CLI::Option* dt = d->add_option("--damping-table", da->damping_table,
                                  "write the damping table (per Mach: the stable trim under the afterbody model and the "
                                  "dynamic derivatives there, docs/dynamic_stability.md) to this CSV");
  d->add_option("--table-mach", da->table_mach,
                "Mach numbers of the damping table: a,b,c or start:stop:step (default: --mach)")
      ->needs(dt);
  d->add_option("--q-Pa", da->q_Pa, "flight condition: dynamic pressure, Pa");
  d->add_option("--rho", da->rho, "flight condition: density, kg/m^3");
  d->add_option("--mass", da->mass, "flight condition: mass, kg");
  d->add_option("--Iy", da->Iy, "flight condition: pitch inertia about the CG, kg m^2");
  d->add_flag("--json", da->json, "one JSON object on stdout");
  d->callback([da] { run_derivs(*da); });

  auto ca = std::make_shared<CalibrateArgs>();
  CLI::App* c = app.add_subcommand("calibrate", "fit the reattachment model to a trim angle (and |L/D|)");
  ca->in.add_to(*c);
  c->add_option("--target-trim-deg", ca->target_trim_deg, "trim angle to reproduce, deg")->capture_default_str();
  c->add_option("--target-ld", ca->target_ld, "|L/D| at trim to reproduce (then the turn is fitted too)");
  c->add_option("--turn-deg", ca->turn_deg, "the shear layer's turn when --target-ld is not given, deg")->capture_default_str();
  c->add_flag("--json", ca->json, "one JSON object on stdout");
  c->callback([ca] { run_calibrate(*ca); });
}

}  // namespace capsule::cli
