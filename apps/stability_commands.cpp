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
#include "capsule/studies/stability_json.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace capsule::cli {
namespace {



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
  std::optional<aero::ModelTrim> trim;
  if (a.at_trim) {
    trim = aero::find_model_trim(body, c.flow, model, c.ref);
    if (!trim) throw InputError("--at-trim: no stable trim in 0..40 deg with --afterbody " + a.afterbody);
    a0 = trim->alpha_rad;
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

  nlohmann::json j = studies::derivs_json(a.in.body_name(), model, c.flow.mach, a0, trim, a.vbar_ratio, a.step_deg, dd,
                                         cref, studies::RateDiameter{D.m, D.source});

  const bool flight = a.q_Pa || a.rho || a.mass || a.Iy;
  if (flight) {
    if (!(a.q_Pa && a.rho && a.mass && a.Iy)) throw UsageError("a flight condition needs all of --q-Pa, --rho, --mass, --Iy");
    j["stability"] = studies::flight_stability_json(*a.q_Pa, *a.rho, *a.mass, *a.Iy, c.ref, dd);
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
  const nlohmann::json j = studies::calibration_json(a.in.body_name(), a.target_trim_deg, a.target_ld, cal, newt);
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
  const auto [d, da] = add_command(app, "derivs",
                                   "dynamic derivatives: the split-model experiment, Ericsson's time lag and the "
                                   "forebody's rotational damping (TR-651 sec. 6.4)",
                                   run_derivs);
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
  add_json_flag(*d, da->json);

  const auto [c, ca] =
      add_command(app, "calibrate", "fit the reattachment model to a trim angle (and |L/D|)", run_calibrate);
  ca->in.add_to(*c);
  c->add_option("--target-trim-deg", ca->target_trim_deg, "trim angle to reproduce, deg")->capture_default_str();
  c->add_option("--target-ld", ca->target_ld, "|L/D| at trim to reproduce (then the turn is fitted too)");
  c->add_option("--turn-deg", ca->turn_deg, "the shear layer's turn when --target-ld is not given, deg")->capture_default_str();
  add_json_flag(*c, ca->json);
}

}  // namespace capsule::cli
