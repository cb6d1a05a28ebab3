// capsule aero | trim
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>

#include <fmt/core.h>

#include "capsule/common/budget.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/units.hpp"
#include "capsule/aero/afterbody.hpp"
#include "capsule/aero/calibration.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/aero/table.hpp"
#include "capsule/aero/trim.hpp"
#include "capsule/aero/vtk.hpp"
#include "capsule/common/atomic_file.hpp"
#include "capsule/common/error.hpp"
#include "capsule/studies/json.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace capsule::cli {
namespace {

namespace fs = std::filesystem;
using studies::number_or_null;

nlohmann::json case_json(const AeroOptions& o, const aero::AeroCase& c) {
  return {{"body", o.body_name()},
          {"gamma", c.flow.gamma},
          {"cp_max_law", aero::to_string(c.flow.cp_max_law)},
          {"ref_area_m2", c.ref.area_m2},
          {"ref_length_m", c.ref.length_m},
          {"moment_reference_m", vector_json(c.ref.point_B)},
          {"moment_reference", o.moments_about_nose() ? "nose" : "given"},
          {"shadow", o.shadow},
          {"leeward", o.leeward}};
}


// ---- aero -------------------------------------------------------------------------------

struct AeroArgs {
  AeroOptions in;
  std::string alpha_deg = "0";
  std::string beta_deg = "0";
  std::string csv;
  std::string vtk_dir;
  std::string table;
  std::string table_mach;
  std::string afterbody = "newtonian";
  bool derivatives = false;
  bool json = false;
};

// A separated-flow afterbody model other than the whole-body Newtonian solver's (--afterbody).
std::optional<aero::AfterbodyModel> separated_flow_model(const std::string& text) {
  aero::AfterbodyModel m = aero::parse_afterbody_model(text);
  if (m.kind == aero::AfterbodyModel::Kind::newtonian) return std::nullopt;
  return m;
}

// The aerodynamic table (docs/aero.md) over --table-mach x --alpha-deg x --beta-deg: the
// contract that `entry --aero-table` and the later flight and tunnel modules read.
void write_table(const AeroArgs& a, const aero::NewtonianSolver& solver, const aero::AeroCase& c,
                 std::vector<double> alphas, std::vector<double> betas) {
  std::vector<double> machs;
  if (a.table_mach.empty()) machs = {c.flow.mach};
  else machs = parse_number_list(a.table_mach, "--table-mach", "Mach numbers");
  for (double m : machs)
    if (!std::isfinite(m) || m <= 1.0)
      throw InputError("--table-mach: table axes are finite Mach numbers above 1 (tabulate M -> infinity at a large "
                       "finite Mach such as 1e6), got " + fmt::format("{:g}", m));
  auto ascending = [](std::vector<double> v, const std::string& flag) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    if (v.empty()) throw InputError(flag + ": empty list");
    return v;
  };
  machs = ascending(machs, "--table-mach");
  check_budget(BudgetKind::rows, static_cast<double>(machs.size()) * static_cast<double>(alphas.size()) *
                                     static_cast<double>(betas.size()),
               "table_mach", "--table-mach x --alpha-deg x --beta-deg");
  const aero::AeroTable t = aero::build_table(solver, machs, ascending(std::move(alphas), "--alpha-deg"),
                                              ascending(std::move(betas), "--beta-deg"), c);
  t.write(a.table);
}

void run_aero(const AeroArgs& a) {
  const aero::AeroCase c = a.in.aero_case();
  const auto alphas = parse_angle_list_deg(a.alpha_deg, "--alpha-deg");
  const auto betas = parse_angle_list_deg(a.beta_deg, "--beta-deg", 90.0);
  const double attitudes = static_cast<double>(alphas.size()) * static_cast<double>(betas.size());
  check_budget(BudgetKind::rows, attitudes, "alpha_deg", "--alpha-deg x --beta-deg attitudes");
  if (!a.vtk_dir.empty()) check_budget(BudgetKind::files, attitudes, "vtk", "one surface file per attitude");
  const std::optional<aero::AfterbodyModel> model = separated_flow_model(a.afterbody);
  if (model) {
    for (double b : betas)
      if (b != 0.0) throw InputError("--afterbody: the separated-flow models are pitch-plane models: give --beta-deg 0");
    if (!a.table.empty() || !a.vtk_dir.empty())
      throw InputError(std::string(a.table.empty() ? "--vtk" : "--table") +
                       ": not available with a separated-flow --afterbody (the panel model's pressures only)");
  }
  const aero::ShadowOptions shadow = a.in.shadow_options();
  const geometry::Mesh mesh = a.in.mesh();
  std::vector<aero::Attitude> atts;
  for (double al : alphas)
    for (double be : betas) atts.push_back({al, be});
  std::vector<aero::AeroResult> results;
  std::vector<aero::StaticDerivatives> derivs;
  std::optional<aero::NewtonianSolver> solver;
  if (model) {
    // The front panel Newtonian, the afterbody under the model (aero::SplitBody, about the CG).
    const aero::SplitBody body(mesh, shadow);
    for (const auto& att : atts) {
      results.push_back(body.result(att.alpha_rad, c.flow, *model, c.ref));
      if (a.derivatives) derivs.push_back(aero::model_static_derivatives(body, att.alpha_rad, c.flow, *model, c.ref));
    }
  } else {
    solver.emplace(mesh, shadow);
    const auto geo = solver->geometry(atts);
    for (const auto& g : geo) results.push_back(aero::evaluate(g, c.flow, c.model, c.ref));
    if (a.derivatives)
      for (const auto& att : atts) derivs.push_back(aero::static_derivatives(*solver, att, c));
  }
  if (!a.csv.empty()) capsule::write_file_atomically(a.csv, studies::aero_results_csv(results));
  if (!a.vtk_dir.empty()) aero::write_vtk_cases(a.vtk_dir, mesh, *solver, c, atts);
  if (!a.table.empty()) write_table(a, *solver, c, alphas, betas);

  if (a.json) {
    nlohmann::json cases = nlohmann::json::array();
    for (std::size_t i = 0; i < results.size(); ++i) {
      nlohmann::json j = studies::result_json(results[i]);
      if (a.derivatives) {
        j["Cm_alpha_per_rad"] = derivs[i].Cm_alpha;
        j["CL_alpha_per_rad"] = derivs[i].CL_alpha;
        j["CN_alpha_per_rad"] = derivs[i].CN_alpha;
        j["CA_alpha_per_rad"] = derivs[i].CA_alpha;
        j["derivative_step_deg"] = derivs[i].step_rad / kDeg;
      }
      cases.push_back(j);
    }
    nlohmann::json j = case_json(a.in, c);
    j["afterbody"] = model ? aero::to_string(*model) : "newtonian";
    j["cases"] = cases;
    print_json(j);
    return;
  }
  fmt::print("{}: {} panels, M {}, Cp_max {:.5f} ({}), S {:g} m^2, c {:g} m, afterbody {}\n", a.in.body_name(),
             mesh.num_triangles(), aero::mach_text(c.flow.mach), aero::cp_max(c.flow), aero::to_string(c.flow.cp_max_law),
             c.ref.area_m2, c.ref.length_m, model ? aero::to_string(*model) : "newtonian");
  if (a.in.moments_about_nose())
    fmt::print("moments about the nose (no --cg given)\n");
  else
    fmt::print("moments about ({:g}, {:g}, {:g}) m\n", c.ref.point_B.x(), c.ref.point_B.y(), c.ref.point_B.z());
  fmt::print("{:>8} {:>7} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>9} {:>7}\n", "alpha", "beta", "CA", "CN", "CY",
             "Cm", "CL", "CD", "L/D", "x_cp_m", "wetted");
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    fmt::print("{:8.2f} {:7.2f} {:9.5f} {:9.5f} {:9.5f} {:9.5f} {:9.5f} {:9.5f} {:8.4f} {:9.4f} {:7.4f}",
               r.attitude.alpha_rad / kDeg, r.attitude.beta_rad / kDeg, r.total.CA, r.total.CN, r.total.CY, r.total.Cm,
               r.total.CL, r.total.CD, r.total.L_over_D, r.total.x_cp_m, r.wetted_fraction);
    if (a.derivatives)
      fmt::print("  Cm_a {:+.4f} CL_a {:+.4f} CN_a {:+.4f} CA_a {:+.4f} /rad", derivs[i].Cm_alpha, derivs[i].CL_alpha,
                 derivs[i].CN_alpha, derivs[i].CA_alpha);
    fmt::print("\n");
  }
}

// ---- trim -------------------------------------------------------------------------------

struct TrimArgs {
  AeroOptions in;
  double beta_deg = 0.0;
  std::string alpha_range_deg = "-60:60";
  std::string afterbody = "newtonian";
  bool json = false;
};

void run_trim(const TrimArgs& a) {
  const aero::AeroCase c = a.in.aero_case();
  if (!std::isfinite(a.beta_deg) || std::abs(a.beta_deg) > 90.0) throw InputError("--beta-deg must lie in -90..90");
  aero::TrimOptions opt;
  {
    const auto colon = a.alpha_range_deg.find(':');
    if (colon == std::string::npos) throw InputError("--alpha-range-deg must be A:B in degrees");
    const auto lo = parse_angle_list_deg(a.alpha_range_deg.substr(0, colon), "--alpha-range-deg");
    const auto hi = parse_angle_list_deg(a.alpha_range_deg.substr(colon + 1), "--alpha-range-deg");
    if (lo.size() != 1 || hi.size() != 1) throw InputError("--alpha-range-deg must be A:B in degrees");
    opt.alpha_min_rad = lo[0];
    opt.alpha_max_rad = hi[0];
    opt.validate();
  }
  const std::optional<aero::AfterbodyModel> model = separated_flow_model(a.afterbody);
  aero::TrimAnalysis t;
  if (model) {
    // The stable trim nearest alpha = 0 under the model (aero::find_model_trim), pitch plane only.
    if (a.beta_deg != 0.0)
      throw InputError("--afterbody: the separated-flow models are pitch-plane models: give --beta-deg 0");
    const aero::SplitBody body(a.in.mesh(), a.in.shadow_options());
    if (const auto m = aero::find_model_trim(body, c.flow, *model, c.ref, opt.alpha_min_rad, opt.alpha_max_rad)) {
      aero::TrimPoint p;
      p.alpha_rad = m->alpha_rad;
      p.stable = m->stable;
      p.result = body.result(m->alpha_rad, c.flow, *model, c.ref);
      p.derivatives = m->derivatives;
      p.x_cp_minus_ref_m = p.result.total.x_cp_m - c.ref.point_B.x();
      t.trims.push_back(p);
      t.primary = 0;
    }
  } else {
    const aero::NewtonianSolver solver(a.in.mesh(), a.in.shadow_options());
    t = aero::find_trims(solver, a.beta_deg * kDeg, c, opt);
  }

  if (a.json) {
    nlohmann::json trims = nlohmann::json::array();
    for (const auto& p : t.trims) {
      nlohmann::json j = studies::trim_json(p);
      trims.push_back(j);
    }
    nlohmann::json j = case_json(a.in, c);
    j["afterbody"] = model ? aero::to_string(*model) : "newtonian";
    j["mach"] = number_or_null(c.flow.mach);
    j["mach_infinite"] = std::isinf(c.flow.mach);
    j["beta_deg"] = a.beta_deg;
    j["trims"] = trims;
    j["trim_alpha_deg"] = t.primary ? nlohmann::json(t.trims[*t.primary].alpha_rad / kDeg) : nlohmann::json(nullptr);
    print_json(j);
    return;
  }
  fmt::print("{}: M {}, Cp_max {:.5f} ({}), beta {:g} deg, CG ({:g}, {:g}, {:g}) m, S {:g} m^2, c {:g} m\n",
             a.in.body_name(), aero::mach_text(c.flow.mach), aero::cp_max(c.flow), aero::to_string(c.flow.cp_max_law),
             a.beta_deg, c.ref.point_B.x(), c.ref.point_B.y(), c.ref.point_B.z(), c.ref.area_m2, c.ref.length_m);
  if (model) fmt::print("afterbody {}: the stable trim nearest alpha 0\n", aero::to_string(*model));
  if (t.trims.empty()) fmt::print("no {}trim (C_m = 0) in alpha {}\n", model ? "stable " : "", a.alpha_range_deg);
  for (const auto& p : t.trims) {
    const auto& r = p.result.total;
    fmt::print("trim alpha {:7.3f} deg ({}): CL {:+.4f} CD {:.4f} L/D {:+.4f}  Cm_alpha {:+.4f} /rad  CL_alpha {:+.4f} /rad"
               "  x_cp {:.4f} m (x_cp - x_cg {:+.4f} m)\n",
               p.alpha_rad / kDeg, p.stable ? "stable" : "UNSTABLE", r.CL, r.CD, r.L_over_D, p.derivatives.Cm_alpha,
               p.derivatives.CL_alpha, r.x_cp_m, p.x_cp_minus_ref_m);
  }
  fmt::print("lift: C_L < 0 means lift toward +z_B (the CG-offset side; up in lift-up flight)\n");
}

}  // namespace

void add_aero_commands(CLI::App& app) {
  const auto [a, aa] =
      add_command(app, "aero", "static aerodynamic coefficients by the modified-Newtonian panel method", run_aero);
  aa->in.add_to(*a);
  a->add_option("--alpha-deg", aa->alpha_deg, "angles of attack: a,b,c or start:stop:step")->capture_default_str();
  a->add_option("--beta-deg", aa->beta_deg, "sideslip angles: a,b,c or start:stop:step")->capture_default_str();
  a->add_option("--csv", aa->csv, "write the coefficients (total and per part) as CSV");
  a->add_option("--afterbody", aa->afterbody,
                "afterbody model: newtonian (the panel solver) | reattachment[:turn_deg=N,q_ratio=E,...] | table:FILE "
                "(docs/dynamic_stability.md; beta 0)")
      ->capture_default_str();
  a->add_flag("--derivatives", aa->derivatives, "also C_m_alpha, C_L_alpha, C_N_alpha, C_A_alpha per rad at each case");
  a->add_option("--table", aa->table, "write an aerodynamic table (Mach x alpha x beta, docs/aero.md) to this CSV");
  a->add_option("--table-mach", aa->table_mach, "Mach numbers of the table: a,b,c or start:stop:step (default: --mach)");
  a->add_option("--vtk", aa->vtk_dir, "write one ParaView surface file (.vtp) per case into this folder");
  add_json_flag(*a, aa->json);

  const auto [t, ta] =
      add_command(app, "trim", "trim angles (C_m = 0), their stability and static derivatives", run_trim);
  ta->in.add_to(*t);
  t->add_option("--beta-deg", ta->beta_deg, "sideslip, deg")->capture_default_str();
  t->add_option("--alpha-range-deg", ta->alpha_range_deg, "alpha range A:B, deg")->capture_default_str();
  t->add_option("--afterbody", ta->afterbody,
                "afterbody model: newtonian (the panel solver) | reattachment[:turn_deg=N,q_ratio=E,...] | table:FILE "
                "(the stable trim nearest 0, beta 0)")
      ->capture_default_str();
  add_json_flag(*t, ta->json);
}

}  // namespace capsule::cli
