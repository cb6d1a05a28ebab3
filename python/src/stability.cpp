// capsule.stability: the afterbody models and the split body (front panel + afterbody), the
// calibration of the reattachment model, the split-model table, the dynamic derivatives in both
// rate conventions (c/V and NASA's D/(2V)), the damping table, and the virtual wind tunnel's
// free- and forced-oscillation campaigns with their time histories (docs/dynamic_stability.md,
// docs/windtunnel.md). The computations are the library's, called as `capsule derivs`,
// `capsule calibrate`, `capsule aero --afterbody` and `capsule tunnel` call them; the dicts
// carry the keys of those commands' --json.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "aero_case.hpp"
#include "capsule/aero/afterbody.hpp"
#include "capsule/aero/calibration.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/damping.hpp"
#include "capsule/aero/dynamic_derivatives.hpp"
#include "capsule/aero/rate_derivatives.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/budget.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/units.hpp"
#include "capsule/geometry/mesh.hpp"
#include "capsule/studies/json.hpp"
#include "capsule/studies/stability_json.hpp"
#include "capsule/windtunnel/campaign.hpp"
#include "capsule/windtunnel/signal_fit.hpp"
#include "capsule/windtunnel/test_section.hpp"

namespace capsule::python {
namespace {

namespace wt = capsule::windtunnel;
using nlohmann::json;

// ---- the case keywords -------------------------------------------------------------------

// The case keywords every query takes (aero_case.hpp's CAPSULE_CASE_PARAMS, CAPSULE_CASE_ARGS)
// and the call that makes the case of them.
#define CAPSULE_CASE_CALL case_of(mach, cg_m, ref_area_m2, ref_length_m, case_name, gamma, cp_max, leeward)

aero::AeroCase case_of(std::optional<double> mach, py::handle cg_m, std::optional<double> area,
                       std::optional<double> length, std::optional<std::string> case_name, std::optional<double> gamma,
                       std::optional<std::string> cp_max, std::string leeward) {
  const CaseArgs a = case_args(std::move(case_name), mach, gamma, std::move(cp_max), area, length, std::move(leeward));
  aero::AeroCase c = make_aero_case(a, true);
  if (!cg_m.is_none()) c.ref.point_B = as_vec3(cg_m, "cg_m");
  c.ref.validate();
  return c;
}

void require_finite(double v, const char* name) {
  if (!std::isfinite(v)) throw InputError(name, "must be a finite number, got " + number_text(v));
}
void require_positive(double v, const char* name, const std::string& what = "must be a positive number") {
  if (!(std::isfinite(v) && v > 0)) throw InputError(name, what + ", got " + number_text(v));
}

// The afterbody keyword: a model's text (parse_afterbody_model) or an AfterbodyModel.
aero::AfterbodyModel afterbody_of(py::handle h) {
  if (py::isinstance<py::str>(h)) return aero::parse_afterbody_model(h.cast<std::string>());
  try {
    return h.cast<aero::AfterbodyModel>();
  } catch (const py::cast_error&) {
    throw InputError("afterbody", "a model text (\"newtonian\", \"reattachment[:...]\", \"table:FILE\") or an "
                                  "AfterbodyModel is needed");
  }
}

const char* kind_name(aero::AfterbodyModel::Kind k) {
  switch (k) {
    case aero::AfterbodyModel::Kind::newtonian: return "newtonian";
    case aero::AfterbodyModel::Kind::reattachment: return "reattachment";
    default: return "table";
  }
}

// ---- the split body ------------------------------------------------------------------------

struct Body {
  std::unique_ptr<aero::SplitBody> body;
  geometry::Mesh mesh;  // for the rate convention's diameter and the tunnel model's inertia
  std::string name, shadow;
};

py::object body_coefficients(const Body& b, py::handle alpha_deg, py::handle afterbody, const aero::AeroCase& c) {
  const aero::AfterbodyModel model = afterbody_of(afterbody);
  const auto a = as_doubles(alpha_deg, "alpha_deg");
  std::vector<py::ssize_t> shape;
  for (py::ssize_t d = 0; d < a.ndim(); ++d) shape.push_back(a.shape(d));
  std::vector<double> alphas(a.data(), a.data() + a.size());
  check_budget(BudgetKind::rows, static_cast<double>(alphas.size()), "alpha_deg", "attitudes in one call");
  for (double x : alphas)
    if (!std::isfinite(x) || std::abs(x) > 180.0) throw InputError("alpha_deg", number_text(x) + " deg is outside -180..180");
  std::vector<aero::AeroResult> results;
  {
    py::gil_scoped_release release;
    for (double x : alphas) results.push_back(b.body->result(x * kDeg, c.flow, model, c.ref));
  }
  const std::vector<double> beta(alphas.size(), 0.0);  // the split model is a pitch-plane model
  return coefficient_results(results, shape, alphas, beta, 1, "coefficients, afterbody " + aero::to_string(model));
}

// The D of NASA's rate convention: diameter_m, else the mesh's maximum diameter normal to x_B
// (studies::rate_diameter, as the command line's; D_source names the keyword, "diameter_m").
std::pair<double, std::string> rate_diameter(const Body& b, std::optional<double> diameter_m) {
  if (diameter_m) require_positive(*diameter_m, "diameter_m", "must be a positive length in metres");
  studies::RateDiameter D = studies::rate_diameter(diameter_m, b.mesh, "diameter_m");
  return {D.m, std::move(D.source)};
}

double check_step_deg(double step_deg) {
  if (!(std::isfinite(step_deg) && step_deg >= aero::kMinSplitStepRad / kDeg && step_deg <= 5.0))
    throw InputError("step_deg", "the split-model step must lie in [0.01, 5] deg, got " + number_text(step_deg));
  return step_deg * kDeg;
}

void check_vbar(double vbar_ratio) {
  if (!(std::isfinite(vbar_ratio) && vbar_ratio > 0))
    throw InputError("vbar_ratio", "V_bar / V must be positive, got " + number_text(vbar_ratio));
}

// `capsule derivs --json`, key for key (apps/stability_commands.cpp run_derivs).
py::object body_derivatives(const Body& b, std::optional<double> alpha0_deg, bool at_trim, py::handle afterbody,
                            double vbar_ratio, double step_deg, std::optional<double> diameter_m,
                            std::optional<double> q_Pa, std::optional<double> rho, std::optional<double> mass,
                            std::optional<double> Iy, const aero::AeroCase& c) {
  if (alpha0_deg.has_value() == at_trim)
    throw InputError("alpha0_deg", "give exactly one of alpha0_deg and at_trim=True");
  const aero::AfterbodyModel model = afterbody_of(afterbody);
  check_vbar(vbar_ratio);
  aero::DampingOptions opt;
  opt.step_rad = check_step_deg(step_deg);
  opt.vbar_ratio = vbar_ratio;
  const bool flight = q_Pa || rho || mass || Iy;
  if (flight && !(q_Pa && rho && mass && Iy))
    throw InputError(!q_Pa ? "q_Pa" : !rho ? "rho_kg_m3" : !mass ? "mass_kg" : "Iy_kg_m2",
                     "a flight condition needs all of q_Pa, rho_kg_m3, mass_kg, Iy_kg_m2");
  if (alpha0_deg && !(std::isfinite(*alpha0_deg) && std::abs(*alpha0_deg) < 60))
    throw InputError("alpha0_deg", "must lie in (-60, 60), got " + number_text(*alpha0_deg));
  const auto [D_m, D_source] = rate_diameter(b, diameter_m);

  double a0 = 0.0;
  std::optional<aero::ModelTrim> trim;
  aero::DampingDerivatives dd;
  {
    py::gil_scoped_release release;
    if (at_trim) {
      trim = aero::find_model_trim(*b.body, c.flow, model, c.ref);
      if (!trim) throw InputError("at_trim", "no stable trim in 0..40 deg with afterbody " + aero::to_string(model));
      a0 = trim->alpha_rad;
    } else {
      a0 = *alpha0_deg * kDeg;
    }
    dd = aero::damping_derivatives(*b.body, a0, c, model, opt);
  }
  json j = studies::derivs_json(b.name, model, c.flow.mach, a0, trim, vbar_ratio, step_deg, dd, c.ref.length_m,
                                studies::RateDiameter{D_m, D_source});
  if (flight) j["stability"] = studies::flight_stability_json(*q_Pa, *rho, *mass, *Iy, c.ref, dd);
  return from_json(j);
}

// `capsule calibrate --json` (apps/stability_commands.cpp run_calibrate).
py::object body_calibrate(const Body& b, double target_trim_deg, std::optional<double> target_ld, double turn_deg,
                          const aero::AeroCase& c) {
  if (!(std::isfinite(turn_deg) && turn_deg > 0 && turn_deg < 90))
    throw InputError("turn_deg", "must lie in (0, 90), got " + number_text(turn_deg));
  require_finite(target_trim_deg, "target_trim_deg");
  if (target_ld) require_finite(*target_ld, "target_ld");
  std::optional<aero::ModelTrim> newt;
  aero::Calibration cal;
  {
    py::gil_scoped_release release;
    newt = aero::find_model_trim(*b.body, c.flow, aero::parse_afterbody_model("newtonian"), c.ref);
    cal = aero::calibrate_reattachment(*b.body, c.flow, c.ref, target_trim_deg * kDeg, target_ld, turn_deg * kDeg);
  }
  const json j = studies::calibration_json(b.name, target_trim_deg, target_ld, cal, newt);
  return from_json(j);
}

std::vector<double> grid_rad(py::handle h, const char* name) {
  std::vector<double> v = as_vector(h, name);
  if (v.empty()) throw InputError(name, "no angle given (an empty array)");
  for (double x : v)
    if (!std::isfinite(x) || std::abs(x) > 90.0) throw InputError(name, number_text(x) + " deg is outside -90..90");
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  for (double& x : v) x *= kDeg;
  return v;
}

// ---- the tunnel ----------------------------------------------------------------------------

struct TunnelRun {
  py::object summary;     // the keys of `capsule tunnel --json`
  wt::Record theta;       // the wind-on record of the first run, rad
  std::optional<wt::Record> torque;
  std::optional<wt::FreeFit> fit;  // free: the first run's wind-on fit
  std::string method;
};

py::array_t<double> record_times(const wt::Record& r) {
  std::vector<double> t(r.values.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = r.t0_s + static_cast<double>(i) * r.dt_s;
  return adopt(std::move(t));
}

py::dict fit_dict(const wt::FreeFit& f) {
  py::dict d;
  d["offset"] = f.offset;
  d["amplitude"] = f.amplitude;
  d["mu_1_s"] = f.mu_1_s;
  d["omega_rad_s"] = f.omega_rad_s;
  d["phase_rad"] = f.phase_rad;
  d["rms_residual"] = f.rms_residual;
  d["mu_std"] = f.mu_std;
  d["omega_std"] = f.omega_std;
  d["cycles"] = f.cycles;
  d["iterations"] = f.iterations;
  return d;
}

struct TunnelKw {
  std::string method;
  double q_Pa = 0, spring = 0, damping = 0, T0_K = 500;
  std::optional<double> T_K;
  double scale = 0.1;
  std::optional<double> inertia, model_mass_kg, alpha_deg;
  std::vector<double> amplitude_deg;
  std::optional<double> frequency_hz, sample_rate_hz;
  double noise_deg = 0;
  unsigned seed = 1;
  int runs = 1, cycles = 20;
  py::object afterbody;
  double vbar_ratio = 1, flight_q_Pa = studies::TunnelFlight{}.q_Pa, flight_V_mps = studies::TunnelFlight{}.V_mps,
         flight_Iy = studies::TunnelFlight{}.Iy_kg_m2;
  std::optional<int> check_tables;
};

// `capsule tunnel free|forced --json` (apps/tunnel_command.cpp run_tunnel).
TunnelRun run_tunnel(const Body& b, const TunnelKw& a, aero::AeroCase c) {
  if (a.method != "free" && a.method != "forced") throw InputError("method", "is 'free' or 'forced', got '" + a.method + "'");
  if (!(std::isfinite(a.scale) && a.scale > 0 && a.scale <= 1))
    throw InputError("scale", "the model scale F must lie in (0, 1], got " + number_text(a.scale));
  if (!(a.runs >= 1 && a.runs <= 1000)) throw InputError("runs", "must lie in [1, 1000], got " + std::to_string(a.runs));
  const wt::TestSection s = wt::test_section(c.flow, a.q_Pa, a.T0_K, a.T_K);
  const aero::AfterbodyModel model = afterbody_of(a.afterbody);
  if (a.alpha_deg && !(std::isfinite(*a.alpha_deg) && std::abs(*a.alpha_deg) < 60))
    throw InputError("alpha_deg", "must lie in (-60, 60), got " + number_text(*a.alpha_deg));
  if (a.amplitude_deg.empty()) throw InputError("amplitude_deg", "no amplitude given (an empty array)");
  std::vector<double> amplitudes;
  for (double x : a.amplitude_deg) {
    if (!std::isfinite(x) || std::abs(x) > 30.0) throw InputError("amplitude_deg", number_text(x) + " deg is outside -30..30");
    amplitudes.push_back(x * kDeg);
  }
  for (auto [v, name] : {std::pair{a.flight_q_Pa, "flight_q_Pa"}, std::pair{a.flight_V_mps, "flight_V_mps"},
                         std::pair{a.flight_Iy, "flight_Iy_kg_m2"}})
    require_positive(v, name);
  if (a.frequency_hz) require_positive(*a.frequency_hz, "frequency_hz");
  if (!(std::isfinite(a.noise_deg) && a.noise_deg >= 0))
    throw InputError("noise_deg", "must be zero or positive, got " + number_text(a.noise_deg));
  if (a.sample_rate_hz) require_positive(*a.sample_rate_hz, "sample_rate_hz", "must be a positive rate in Hz");
  if (a.check_tables && *a.check_tables < 1)
    throw InputError("check_tables", "must be at least 1 point (leave it out for no check), got " +
                                         std::to_string(*a.check_tables));
  if (a.model_mass_kg) require_positive(*a.model_mass_kg, "model_mass_kg");
  check_vbar(a.vbar_ratio);
  const wt::ModelScale ms{c.ref.area_m2 * a.scale * a.scale, c.ref.length_m * a.scale};

  wt::Mount mount{a.spring, a.damping, 0.0};
  if (a.inertia) {
    mount.inertia_kg_m2 = *a.inertia;
  } else {
    // As the program: a uniform solid of the scaled mesh, mass 2178 kg F^3 unless given, about the scaled CG.
    mount.inertia_kg_m2 = studies::default_model_inertia_kg_m2(b.mesh, a.scale, a.model_mass_kg, c.ref.point_B);
  }
  mount.validate();

  wt::CampaignSpec campaign;
  campaign.method = a.method == "free" ? wt::Method::free : wt::Method::forced;
  campaign.amplitudes_rad = amplitudes;
  campaign.runs = a.runs;
  campaign.seed = a.seed;
  campaign.run.noise_rad = a.noise_deg * kDeg;
  campaign.run.cycles = a.cycles;
  if (a.sample_rate_hz) campaign.run.sample_rate_hz = *a.sample_rate_hz;
  if (a.frequency_hz) campaign.run.forcing_omega_rad_s = 2 * kPi * *a.frequency_hz;
  campaign.scale = a.scale;
  campaign.vbar_ratio = a.vbar_ratio;
  campaign.check_points = a.check_tables.value_or(0);

  double alpha_m = 0.0;
  wt::CampaignResult cr;
  {
    py::gil_scoped_release release;
    if (a.alpha_deg) {
      alpha_m = *a.alpha_deg * kDeg;
    } else {
      const auto t = aero::find_model_trim(*b.body, c.flow, model, c.ref);
      if (!t) throw InputError("alpha_deg", "no stable trim to hold the model at; give the mean attitude");
      alpha_m = t->alpha_rad;
    }
    campaign.alpha_neutral_rad = alpha_m;
    cr = wt::run_campaign(*b.body, c, model, s, ms, mount, campaign);
  }
  const json j = studies::tunnel_json(campaign, cr, model, s, mount, c.ref,
                                     studies::TunnelFlight{a.flight_q_Pa, a.flight_V_mps, a.flight_Iy});
  TunnelRun out;
  out.summary = from_json(j);
  out.method = a.method;
  if (cr.first_free) {
    out.theta = cr.first_free->theta_on;
    out.fit = cr.first_free->wind_on;
  } else {
    out.theta = cr.first_forced->theta_on;
    out.torque = cr.first_forced->torque_on;
  }
  return out;
}

wt::Record record_of(py::handle values, double dt_s, double t0_s, const char* name) {
  wt::Record r;
  r.t0_s = t0_s;
  r.dt_s = dt_s;
  r.values = as_vector(values, name);
  return r;
}

std::string fmt_g(double v) { return rounded_text(v); }

}  // namespace

void bind_stability(py::module_& m) {
  py::module_ area = make_area(m, "stability", R"doc(Dynamic stability and the virtual wind tunnel.

The afterbody's separated-flow models (AfterbodyModel), the capsule split into front panel and
afterbody (SplitBody: its coefficients under a model, trims, the split-model table, the
dynamic derivatives of `capsule derivs`, the calibration of `capsule calibrate`, the damping
table), and the free- and forced-oscillation campaigns of `capsule tunnel` with their time
histories (SplitBody.tunnel). Rates are non-dimensional with c/V (names ending in _cV) or with
D/(2V) (NASA's convention, _2VD); derivatives per rad; SI and degrees where a name ends in _deg
(docs/dynamic_stability.md, docs/windtunnel.md).)doc");

  // ---- afterbody models ----
  py::class_<aero::AfterbodyModel>(area, "AfterbodyModel", R"doc(An afterbody model.

AfterbodyModel(text="newtonian"): "newtonian"; "reattachment" (Prandtl-Meyer turn and
dynamic-pressure ratio); "reattachment:turn_deg=N,q_ratio=E,edge_mach=M,base_cp=C" (any
subset); "table:FILE" (C_S and x_S from a CSV). str() gives the model's text, as the JSON's
"afterbody" key and the --afterbody flag read it.)doc")
      .def(py::init([](const std::string& text) { return aero::parse_afterbody_model(text); }),
           py::arg("text") = "newtonian")
      .def_property_readonly("kind", [](const aero::AfterbodyModel& a) { return kind_name(a.kind); },
                             "'newtonian', 'reattachment' or 'table'.")
      .def_property_readonly(
          "turn_deg",
          [](const aero::AfterbodyModel& a) -> std::optional<double> {
            if (a.kind != aero::AfterbodyModel::Kind::reattachment || !a.reattachment.turn_rad) return std::nullopt;
            return *a.reattachment.turn_rad / kDeg;
          },
          "The given turn nu of the shear layer, deg (None: Prandtl-Meyer, or not a reattachment model).")
      .def_property_readonly(
          "q_ratio",
          [](const aero::AfterbodyModel& a) -> std::optional<double> {
            if (a.kind != aero::AfterbodyModel::Kind::reattachment) return std::nullopt;
            return a.reattachment.q_ratio;
          },
          "The given dynamic-pressure ratio eta (None: from the expansion, or not a reattachment model).")
      .def_property_readonly("edge_mach", [](const aero::AfterbodyModel& a) { return a.reattachment.edge_mach; },
                             "Local Mach number at the shoulder edge of the expansion (reattachment).")
      .def_property_readonly("base_cp", [](const aero::AfterbodyModel& a) { return a.reattachment.base_cp; },
                             "Base pressure coefficient of the expansion (reattachment).")
      .def("__str__", [](const aero::AfterbodyModel& a) { return aero::to_string(a); })
      .def("__repr__", [](const aero::AfterbodyModel& a) { return "<capsule.AfterbodyModel " + aero::to_string(a) + ">"; });

  area.def("parse_afterbody_model", &aero::parse_afterbody_model, py::arg("text"),
           "The AfterbodyModel a text names (as --afterbody): capsule.InputError naming 'afterbody' otherwise.");
  area.def(
      "prandtl_meyer_deg",
      [](double mach, double gamma) {
        if (!(std::isfinite(mach) && mach >= 1)) throw InputError("mach", "must be at least 1, got " + number_text(mach));
        if (!(std::isfinite(gamma) && gamma > 1)) throw InputError("gamma", "must exceed 1, got " + number_text(gamma));
        return aero::prandtl_meyer_rad(mach, gamma) / kDeg;
      },
      py::arg("mach"), py::arg("gamma") = 1.4, "The Prandtl-Meyer function nu(M), deg (M >= 1).");
  area.def(
      "prandtl_meyer_mach",
      [](double nu_deg, double gamma) {
        require_finite(nu_deg, "nu_deg");
        if (!(std::isfinite(gamma) && gamma > 1)) throw InputError("gamma", "must exceed 1, got " + number_text(gamma));
        return aero::prandtl_meyer_mach(nu_deg * kDeg, gamma);
      },
      py::arg("nu_deg"), py::arg("gamma") = 1.4, "The Mach number whose Prandtl-Meyer angle is nu_deg.");

  // ---- rate conventions, Ericsson's relations, stability at a flight condition ----
  area.def("cmq_2VD_from_cV", &aero::cmq_2VD_from_cV, py::arg("cmq_cV"), py::arg("ref_length_m"), py::arg("diameter_m"),
           "A moment rate derivative from the c/V convention (length c) to NASA's D/(2V) (length D): x 2 c^2 / D^2.");
  area.def("force_rate_2VD_from_cV", &aero::force_rate_2VD_from_cV, py::arg("x_cV"), py::arg("ref_length_m"), py::arg("diameter_m"),
           "A force rate derivative from the c/V convention to NASA's D/(2V): x 2 c / D.");
  area.def(
      "ericsson",
      [](double dCS_dalphaS, double dCS_dalphaN, double xi_S, double xi_N, double alpha0_deg, double CLbar_alpha,
         double Cmbar_alpha, double vbar_ratio) {
        aero::EricssonInput in{dCS_dalphaS, dCS_dalphaN, xi_S, xi_N, alpha0_deg * kDeg, CLbar_alpha, Cmbar_alpha, vbar_ratio};
        in.validate();
        const aero::EricssonDerivatives e = aero::ericsson(in);
        py::dict d;
        d["CS_alpha"] = e.CS_alpha;
        d["CS_q_cV"] = e.CS_q_cV;
        d["CS_alphadot_cV"] = e.CS_alphadot_cV;
        d["lag_V_dt_over_c"] = e.lag_V_over_c;
        d["CL_alpha_per_rad"] = e.CL_alpha;
        d["Cm_alpha_per_rad"] = e.Cm_alpha;
        d["Cmq_cV"] = e.Cmq_cV;
        d["Cmalphadot_cV"] = e.Cmalphadot_cV;
        return d;
      },
      py::arg("dCS_dalphaS"), py::arg("dCS_dalphaN"), py::arg("xi_S"), py::arg("xi_N"), py::kw_only(),
      py::arg("alpha0_deg") = 0.0, py::arg("CLbar_alpha") = 0.0, py::arg("Cmbar_alpha") = 0.0,
      py::arg("vbar_ratio") = 1.0,
      "Ericsson's (6.30)-(6.31) with the corrections of docs/tr651.md: C_S_alpha, C_S_q and C_S_alphadot (c/V), the "
      "lag V dt/c and the afterbody's C_L_alpha, C_m_alpha, C_mq, C_malphadot.");
  area.def(
      "lagged",
      [](double X_aS, double X_aN, double xi_S, double xi_N, double vbar_ratio) {
        const aero::LaggedCoefficient l = aero::lagged(X_aS, X_aN, xi_S, xi_N, vbar_ratio);
        py::dict d;
        d["alpha"] = l.alpha;
        d["q_cV"] = l.q_cV;
        d["alphadot_cV"] = l.alphadot_cV;
        return d;
      },
      py::arg("X_aS"), py::arg("X_aN"), py::arg("xi_S"), py::arg("xi_N"), py::arg("vbar_ratio") = 1.0,
      "The lumped time lag applied to one afterbody coefficient X: X_alpha = X_aS + X_aN, X_q = -(xi_S X_aS + xi_N "
      "X_aN), X_alphadot = -(V dt/c) X_aN (c/V).");
  area.def(
      "flight_stability",
      [](double q_Pa, double rho, double mass, double Iy, double ref_area_m2, double ref_length_m, double CL_alpha,
         double Cm_alpha, double Cmq_cV, double Cmalphadot_cV) {
        require_positive(ref_area_m2, "ref_area_m2");
        require_positive(ref_length_m, "ref_length_m");
        aero::FlightCondition f{q_Pa, rho, (q_Pa > 0 && rho > 0) ? std::sqrt(2 * q_Pa / rho) : 0.0, mass, Iy};
        f.validate();
        const aero::StabilityPicture p =
            aero::stability(f, ref_area_m2, ref_length_m, CL_alpha, Cm_alpha, Cmq_cV, Cmalphadot_cV);
        json j = studies::stability_picture_json(f, p);
        j["a"] = p.a;
        j["k1"] = p.k1;
        j["k2"] = p.k2;
        j["k3"] = p.k3;
        return from_json(j);
      },
      py::kw_only(), py::arg("q_Pa"), py::arg("rho_kg_m3"), py::arg("mass_kg"), py::arg("Iy_kg_m2"), py::arg("ref_area_m2"),
      py::arg("ref_length_m"), py::arg("CL_alpha"), py::arg("Cm_alpha"), py::arg("Cmq_cV"), py::arg("Cmalphadot_cV"),
      "The pitching motion about trim at a flight condition (sec. 6.3, corrected signs): the keys of `capsule derivs "
      "--json`'s 'stability' (V_mps, omega_n_rad_s, zeta (None when statically unstable), two_zeta_omega_n_per_s, "
      "static_stable, dynamic_stable) and the coefficients a, k1, k2, k3.");

  // ---- tables ----
  py::class_<aero::SplitTable>(area, "SplitTable", R"doc(The split-model table: C_S and x_S over (alpha_S, alpha_N).

From SplitBody.split_table. CS, xS_m and Cm are (nS, nN) arrays; write(path) writes the CSV of
`capsule derivs --split-table` (the table afterbody model's 2-D format).)doc")
      .def_property_readonly(
          "alpha_S_deg", [](const aero::SplitTable& t) { return adopt_degrees(t.alpha_S_rad); },
          "The shear layer's separation-side angle axis alpha_S, deg.")
      .def_property_readonly(
          "alpha_N_deg", [](const aero::SplitTable& t) { return adopt_degrees(t.alpha_N_rad); },
          "The nose-side (heat shield) angle axis alpha_N, deg.")
      .def_property_readonly("CS",
                             [](const aero::SplitTable& t) {
                               return adopt(std::vector<double>(t.CS), {static_cast<py::ssize_t>(t.alpha_S_rad.size()),
                                                                        static_cast<py::ssize_t>(t.alpha_N_rad.size())});
                             },
                             "C_S (the afterbody's C_N in its own axes), (nS, nN).")
      .def_property_readonly("xS_m",
                             [](const aero::SplitTable& t) {
                               return adopt(std::vector<double>(t.xS_m), {static_cast<py::ssize_t>(t.alpha_S_rad.size()),
                                                                          static_cast<py::ssize_t>(t.alpha_N_rad.size())});
                             },
                             "The action point along x_B, m (NaN where C_S = 0), (nS, nN).")
      .def_property_readonly("Cm",
                             [](const aero::SplitTable& t) {
                               return adopt(std::vector<double>(t.Cm), {static_cast<py::ssize_t>(t.alpha_S_rad.size()),
                                                                        static_cast<py::ssize_t>(t.alpha_N_rad.size())});
                             },
                             "The afterbody's C_m about the CG, (nS, nN) (not in the CSV).")
      .def(
          "write",
          [](const aero::SplitTable& t, const std::string& path) {
            py::gil_scoped_release release;
            t.write(path);
          },
          py::arg("path"), "Writes the CSV alpha_S_deg,alpha_N_deg,CS,xS_m (atomically).")
      .def("__repr__", [](const aero::SplitTable& t) {
        return "<capsule.SplitTable: " + std::to_string(t.alpha_S_rad.size()) + " alpha_S x " +
               std::to_string(t.alpha_N_rad.size()) + " alpha_N>";
      });

  static constexpr std::array<const char*, 7> kDampingKeys = {"mach",          "alpha_trim_deg",     "CL_alpha_per_rad",
                                                              "Cm_alpha_per_rad", "Cmq_cV",          "Cmalphadot_cV",
                                                              "Cmq_plus_Cmalphadot_cV"};
  auto damping_row_values = [](const aero::DampingRow& r) {
    return std::array<double, 7>{r.mach,     r.alpha_trim_rad / kDeg, r.CL_alpha, r.Cm_alpha,
                                 r.Cmq_cV,   r.Cmalphadot_cV,         r.Cmq_plus_Cmalphadot_cV()};
  };
  py::class_<aero::DampingTable> damping_table(area, "DampingTable", R"doc(The damping table: per Mach number, the stable trim and the
dynamic derivatives there (c/V, per rad), as `capsule derivs --damping-table` writes it and
`capsule pitch` reads it.

From SplitBody.damping_table or DampingTable.read(path). rows is a Results with the CSV's
columns (mach, alpha_trim_deg, CL_alpha_per_rad, Cm_alpha_per_rad, Cmq_cV, Cmalphadot_cV,
Cmq_plus_Cmalphadot_cV); at(mach) interpolates linearly in Mach (held beyond the ends).)doc");
  def_file_io<aero::DampingTable>(damping_table,
                                  "Reads a damping table CSV (capsule.InputError naming the file and line otherwise).",
                                  "Writes the documented CSV, 17 significant digits (atomically).")
      .def_property_readonly("rows",
                             [damping_row_values](const aero::DampingTable& t) {
                               std::vector<std::vector<double>> cols(kDampingKeys.size());
                               for (const aero::DampingRow& r : t.rows()) {
                                 const auto v = damping_row_values(r);
                                 for (std::size_t k = 0; k < v.size(); ++k) cols[k].push_back(v[k]);
                               }
                               py::dict d;
                               for (std::size_t k = 0; k < kDampingKeys.size(); ++k)
                                 d[kDampingKeys[k]] = adopt(std::move(cols[k]));
                               return results_object(d, py::dict(), "damping table",
                                                     {static_cast<py::ssize_t>(t.rows().size())});
                             }, "The table's rows: a Results keyed by the CSV's columns.")
      .def(
          "at",
          [damping_row_values](const aero::DampingTable& t, double mach) {
            bool clamped = false;
            const auto v = damping_row_values(t.at(mach, &clamped));
            py::dict d;
            for (std::size_t k = 0; k < v.size(); ++k) d[kDampingKeys[k]] = v[k];
            d["clamped"] = clamped;
            return d;
          },
          py::arg("mach"), "The row at a Mach number, linear in Mach; 'clamped' says whether the end row was held.")
      .def_property_readonly("ref_area_m2", [](const aero::DampingTable& t) { return t.reference().area_m2; }, "Reference area S, m^2.")
      .def_property_readonly("ref_length_m", [](const aero::DampingTable& t) { return t.reference().length_m; }, "Reference length c, m.")
      .def_property_readonly("cg_m", [](const aero::DampingTable& t) { return to_numpy(t.reference().point_B); }, "The moment reference point (CG), m, body axes.")
      .def_property_readonly("afterbody", &aero::DampingTable::afterbody, "The afterbody model's text.")
      .def_readwrite("description", &aero::DampingTable::description, "One line of free text for the file.")
      .def_readwrite("diameter_m", &aero::DampingTable::diameter_m, "The D of NASA's rate convention, m (or None).")
      .def_readwrite("diameter_source", &aero::DampingTable::diameter_source, "Where D came from.")
      .def("__repr__", [](const aero::DampingTable& t) {
        return "<capsule.DampingTable: " + std::to_string(t.rows().size()) + " Mach numbers, afterbody " + t.afterbody() +
               ">";
      });

  // ---- the tunnel's run ----
  py::class_<TunnelRun>(area, "TunnelRun", R"doc(A virtual wind-tunnel campaign (SplitBody.tunnel).

summary is the dict of `capsule tunnel --json` (the first amplitude's results, the model's
own linearisation, the test section, the mount, the similarity; 'sweep' for several
amplitudes); run["key"] reads it. The wind-on record of the first run: t_s, theta_deg and, for a
forced run, torque_Nm (numpy arrays, the program's --csv columns); fit (free runs) the fitted
wind-on oscillation theta = offset + amplitude e^(mu t) cos(omega t + phase), rad, t from the
record's start.)doc")
      .def_property_readonly("summary", [](const TunnelRun& r) { return r.summary; }, "The run's summary: the dict of `capsule tunnel --json`.")
      .def_property_readonly("method", [](const TunnelRun& r) { return r.method; }, "\"free\" or \"forced\".")
      .def_property_readonly("t_s", [](const TunnelRun& r) { return record_times(r.theta); }, "Sample times, s.")
      .def_property_readonly(
          "theta_deg", [](const TunnelRun& r) { return adopt_degrees(r.theta.values); },
          "The model's pitch from the spring's neutral attitude, deg.")
      .def_property_readonly("torque_Nm",
                             [](const TunnelRun& r) -> py::object {
                               if (!r.torque) return py::none();
                               return adopt(std::vector<double>(r.torque->values));
                             },
                             "The forcing torque, N m (forced runs; None for free ones).")
      .def_property_readonly("fit",
                             [](const TunnelRun& r) -> py::object {
                               if (!r.fit) return py::none();
                               return fit_dict(*r.fit);
                             },
                             "The free run's wind-on fit (offset, amplitude, mu_1_s, omega_rad_s, phase_rad, ...), rad; "
                             "None for forced runs.")
      .def("__getitem__", [](const TunnelRun& r, const std::string& key) { return py::object(r.summary[py::str(key)]); })
      .def("keys", [](const TunnelRun& r) { return r.summary.attr("keys")(); })
      .def("__repr__", [](const TunnelRun& r) {
        const py::dict s = r.summary.cast<py::dict>();
        return "<capsule.TunnelRun " + r.method + ": " + std::to_string(r.theta.values.size()) + " samples, k " +
               fmt_g(s["k"].cast<double>()) + ", Cm_alpha_minus_k2_Cmqdot " +
               fmt_g(s["Cm_alpha_minus_k2_Cmqdot"].cast<double>()) + ", Cmq_plus_Cmalphadot_cV " +
               fmt_g(s["Cmq_plus_Cmalphadot_cV"].cast<double>()) + ">";
      });

  // ---- the split body ----
  py::class_<Body>(area, "SplitBody", R"doc(The capsule split into front panel and afterbody (TR-651 sec. 6.2).

SplitBody(mesh, shadow="centroid", name="mesh"): the front panel is the mesh's heat_shield and
shoulder parts, the afterbody its afterbody and base parts (capsule.InputError when either is
missing or they share no edge). Built once (panels, the shoulder edge, the ray scenes); every
query takes the afterbody model (afterbody=, a text or an AfterbodyModel) and the case keywords
of capsule.Solver (mach, cg_m, ref_area_m2, ref_length_m, case=, gamma, cp_max, leeward). name
is the "body" the results carry (the command line prints the shape's name there). The queries
release the GIL.)doc")
      .def(py::init([](const geometry::Mesh& mesh, const std::string& shadow, const std::string& name) {
             const aero::ShadowOptions options = aero::parse_shadow_options(shadow);
             Body b;
             b.mesh = mesh;
             b.name = name;
             b.shadow = shadow;
             py::gil_scoped_release release;
             b.body = std::make_unique<aero::SplitBody>(b.mesh, options);
             return b;
           }),
           py::arg("mesh"), py::arg("shadow") = "centroid", py::arg("name") = "mesh")
      .def_property_readonly("name", [](const Body& b) { return b.name; }, "The body's name as the results show it.")
      .def_property_readonly("x_N_m", [](const Body& b) { return b.body->x_N_m(); },
                             "The station of the shoulder edge along x_B, m.")
      .def_property_readonly("num_afterbody_panels", [](const Body& b) { return b.body->afterbody_panels().size(); }, "The number of afterbody panels (behind the heat shield's rim).")
      .def_property_readonly("diameter_m", [](const Body& b) { return geometry::max_diameter_normal_to_x_m(b.mesh); },
                             "The mesh's maximum diameter normal to x_B, m: the default D of the D/(2V) convention.")
      .def_property_readonly(
          "rim",
          [](const Body& b) {
            std::vector<Eigen::Vector3d> p, n;
            std::vector<double> az;
            for (const aero::RimStation& s : b.body->rim()) {
              p.push_back(s.point_B);
              n.push_back(s.normal_B);
              az.push_back(s.azimuth_rad / kDeg);
            }
            py::dict d;
            d["point_B"] = adopt_vec3(std::move(p));
            d["normal_B"] = adopt_vec3(std::move(n));
            d["azimuth_deg"] = adopt(std::move(az));
            return d;
          },
          "The shoulder edge's stations, by azimuth: point_B (n, 3) m, normal_B (n, 3) (the front panel's), azimuth_deg (n,).")
      .def(
          "coefficients",
          [](const Body& b, py::handle alpha_deg, py::handle afterbody, CAPSULE_CASE_PARAMS) {
            return body_coefficients(b, alpha_deg, afterbody, CAPSULE_CASE_CALL);
          },
          py::arg("alpha_deg"), py::kw_only(), py::arg("afterbody") = "newtonian", CAPSULE_CASE_ARGS,
          R"doc(The whole capsule's coefficients under an afterbody model (beta 0), as `capsule aero --afterbody
MODEL --json`'s cases: the front panel Newtonian, the afterbody under the model. alpha_deg any
shape S; a Results with the keys of capsule.Solver.coefficients (arrays of shape S) and parts
heat_shield, shoulder (the front panel) and afterbody (the model's load).)doc")
      .def(
          "afterbody_force",
          [](const Body& b, double alpha_S_deg, std::optional<double> alpha_N_deg, py::handle afterbody,
             CAPSULE_CASE_PARAMS) {
            const aero::AeroCase c = CAPSULE_CASE_CALL;
            const aero::AfterbodyModel model = afterbody_of(afterbody);
            require_finite(alpha_S_deg, "alpha_S_deg");
            if (alpha_N_deg) require_finite(*alpha_N_deg, "alpha_N_deg");
            aero::AfterbodyForce f;
            {
              py::gil_scoped_release release;
              f = aero::afterbody_force(*b.body, alpha_S_deg * kDeg, alpha_N_deg.value_or(alpha_S_deg) * kDeg, c.flow,
                                        model, c.ref);
            }
            py::dict d = from_json(studies::coefficients_json(f.coefficients));  // the JSON's keys (null: None)
            d["CS"] = f.CS;
            d["xS_m"] = f.xS_m;
            d["xi_S"] = f.xi_S;
            return d;
          },
          py::arg("alpha_S_deg"), py::arg("alpha_N_deg") = py::none(), py::kw_only(), py::arg("afterbody") = "newtonian",
          CAPSULE_CASE_ARGS,
          "The afterbody's force at its own attitude alpha_S_deg with the front panel's flow of alpha_N_deg (default "
          "alpha_S_deg): CS, xS_m (NaN when C_S = 0), xi_S and the afterbody's coefficients (its own axes, about the CG).")
      .def(
          "trim",
          [](const Body& b, py::handle afterbody, std::pair<double, double> range, CAPSULE_CASE_PARAMS) -> py::object {
            const aero::AeroCase c = CAPSULE_CASE_CALL;
            const aero::AfterbodyModel model = afterbody_of(afterbody);
            if (!(std::isfinite(range.first) && std::isfinite(range.second) && range.first < range.second &&
                  std::abs(range.first) <= 90 && std::abs(range.second) <= 90))
              throw InputError("alpha_range_deg", "needs two finite angles lo < hi in -90..90 deg");
            std::optional<aero::ModelTrim> t;
            {
              py::gil_scoped_release release;
              t = aero::find_model_trim(*b.body, c.flow, model, c.ref, range.first * kDeg, range.second * kDeg);
            }
            if (!t) return py::none();
            return from_json(studies::model_trim_json(*t));
          },
          py::kw_only(), py::arg("afterbody") = "newtonian",
          py::arg("alpha_range_deg") = std::make_pair(0.0, 0.7 / kDeg), CAPSULE_CASE_ARGS,
          "The stable trim under the model nearest alpha 0 in alpha_range_deg (default 0..40.1 deg): alpha_deg, CL, CD, "
          "L_over_D, Cm_alpha_per_rad, stable (the keys of `capsule calibrate --json`'s trims); None when there is none.")
      .def(
          "derivatives",
          [](const Body& b, std::optional<double> alpha0_deg, bool at_trim, py::handle afterbody, double vbar_ratio,
             double step_deg, std::optional<double> diameter_m, std::optional<double> q_Pa, std::optional<double> rho,
             std::optional<double> mass, std::optional<double> Iy, CAPSULE_CASE_PARAMS) {
            return body_derivatives(b, alpha0_deg, at_trim, afterbody, vbar_ratio, step_deg, diameter_m, q_Pa, rho, mass,
                                    Iy, CAPSULE_CASE_CALL);
          },
          py::arg("alpha0_deg") = py::none(), py::kw_only(), py::arg("at_trim") = false,
          py::arg("afterbody") = "newtonian", py::arg("vbar_ratio") = 1.0,
          py::arg("step_deg") = aero::kDefaultSplitStepRad / kDeg, py::arg("diameter_m") = py::none(),
          py::arg("q_Pa") = py::none(), py::arg("rho_kg_m3") = py::none(), py::arg("mass_kg") = py::none(),
          py::arg("Iy_kg_m2") = py::none(), CAPSULE_CASE_ARGS,
          R"doc(The dynamic derivatives at alpha0_deg (or at_trim=True: the stable trim under the model), as
`capsule derivs --json`, key for key: the split-model partials and arms, Ericsson's (6.30)-(6.31)
as printed and what they drop, the complete linearisation (CL_alpha_per_rad, Cm_alpha_per_rad,
Cmq_cV, Cmalphadot_cV, their sum and its uncertainty), the same in NASA's D/(2V) convention
(D = diameter_m, default the mesh's maximum diameter), and with q_Pa, rho, mass and Iy the
stability at that flight condition ('stability').)doc")
      .def(
          "rate_derivatives",
          [](const Body& b, double alpha_deg, double beta_deg, std::optional<double> diameter_m, CAPSULE_CASE_PARAMS) {
            const aero::AeroCase c = CAPSULE_CASE_CALL;
            if (!std::isfinite(alpha_deg) || std::abs(alpha_deg) > 180)
              throw InputError("alpha_deg", number_text(alpha_deg) + " deg is outside -180..180");
            if (!std::isfinite(beta_deg) || std::abs(beta_deg) > 90)
              throw InputError("beta_deg", number_text(beta_deg) + " deg is outside -90..90");
            const auto [D_m, D_source] = rate_diameter(b, diameter_m);
            aero::RateDerivatives r;
            {
              py::gil_scoped_release release;
              r = aero::rate_derivatives(b.body->solver(), aero::Attitude{alpha_deg * kDeg, beta_deg * kDeg}, c);
            }
            const double cref = c.ref.length_m;
            // D a copy of D_m: clang 14 captures no structured binding.
            auto one = [&, D = D_m](const aero::RateCoefficients& x) {
              py::dict d;
              d["Cm_q_cV"] = x.Cm_q;
              d["CN_q_cV"] = x.CN_q;
              d["CA_q_cV"] = x.CA_q;
              d["CL_q_cV"] = x.CL_q;
              d["CD_q_cV"] = x.CD_q;
              d["CF_B_q_cV"] = to_numpy(x.CF_B_q);
              d["CM_B_q_cV"] = to_numpy(x.CM_B_q);
              d["Cm_q_2VD"] = aero::cmq_2VD_from_cV(x.Cm_q, cref, D);
              d["CN_q_2VD"] = aero::force_rate_2VD_from_cV(x.CN_q, cref, D);
              d["CL_q_2VD"] = aero::force_rate_2VD_from_cV(x.CL_q, cref, D);
              return d;
            };
            py::dict d = one(r);
            d["alpha_deg"] = alpha_deg;
            d["beta_deg"] = beta_deg;
            d["cp_max"] = r.cp_max;
            d["D_m"] = D_m;
            d["D_source"] = D_source;
            py::dict parts;
            for (std::size_t k = 0; k < aero::kNumParts; ++k)
              if (r.parts[k]) parts[py::str(std::string(geometry::to_string(geometry::kAllParts[k])))] = one(*r.parts[k]);
            d["parts"] = parts;
            return d;
          },
          py::arg("alpha_deg"), py::arg("beta_deg") = 0.0, py::kw_only(), py::arg("diameter_m") = py::none(),
          CAPSULE_CASE_ARGS,
          "The whole mesh's quasi-steady pitch-rate derivatives of the modified-Newtonian model at one attitude "
          "(rate_derivatives.hpp; no separated flow): Cm_q, CN_q, CA_q, CL_q, CD_q per unit q c/V (_cV) and in NASA's "
          "D/(2V) convention (_2VD, D = diameter_m or the mesh's), CF_B_q_cV and CM_B_q_cV (3,), and 'parts' of the same.")
      .def(
          "split_table",
          [](const Body& b, py::handle alpha_S_deg, py::handle alpha_N_deg, py::handle afterbody, CAPSULE_CASE_PARAMS) {
            const aero::AeroCase c = CAPSULE_CASE_CALL;
            const aero::AfterbodyModel model = afterbody_of(afterbody);
            const std::vector<double> S = grid_rad(alpha_S_deg, "alpha_S_deg");
            const std::vector<double> N = alpha_N_deg.is_none() ? S : grid_rad(alpha_N_deg, "alpha_N_deg");
            check_budget(BudgetKind::rows, static_cast<double>(S.size()) * static_cast<double>(N.size()), "alpha_S_deg",
                         "alpha_S_deg x alpha_N_deg split-table points");
            py::gil_scoped_release release;
            return aero::split_table(*b.body, S, N, c.flow, model, c.ref);
          },
          py::arg("alpha_S_deg"), py::arg("alpha_N_deg") = py::none(), py::kw_only(), py::arg("afterbody") = "newtonian",
          CAPSULE_CASE_ARGS,
          "The split-model experiment over a grid (degrees, sorted, duplicates dropped; alpha_N_deg defaults to "
          "alpha_S_deg): a SplitTable. `capsule derivs --split-table` uses alpha0 + --split-range-deg for both.")
      .def(
          "damping_table",
          [](const Body& b, py::handle mach_list, py::handle afterbody, double vbar_ratio, double step_deg,
             std::optional<double> diameter_m, CAPSULE_REFERENCE_PARAMS) {
            std::vector<double> machs = as_vector(mach_list, "mach");
            if (machs.empty()) throw InputError("mach", "no Mach number given (an empty array)");
            for (double x : machs)
              if (!std::isfinite(x) || x <= 1.0)
                throw InputError("mach", "the damping table's Mach numbers must be finite and above 1 (tabulate M -> "
                                         "infinity at a large finite Mach such as 1e6), got " + number_text(x));
            std::sort(machs.begin(), machs.end());
            machs.erase(std::unique(machs.begin(), machs.end()), machs.end());
            const aero::AeroCase c = case_of(machs.front(), cg_m, ref_area_m2, ref_length_m, case_name, gamma, cp_max,
                                             leeward);
            const aero::AfterbodyModel model = afterbody_of(afterbody);
            check_vbar(vbar_ratio);
            aero::DampingOptions opt;
            opt.step_rad = check_step_deg(step_deg);
            opt.vbar_ratio = vbar_ratio;
            const auto [D_m, D_source] = rate_diameter(b, diameter_m);
            std::optional<aero::DampingTable> t;
            {
              py::gil_scoped_release release;
              t = aero::build_damping_table(*b.body, c, model, machs, opt);
            }
            t->description = b.name + "; " + t->description;
            t->diameter_m = D_m;
            t->diameter_source = D_source;
            return std::move(*t);
          },
          py::arg("mach"), py::kw_only(), py::arg("afterbody") = "newtonian", py::arg("vbar_ratio") = 1.0,
          py::arg("step_deg") = aero::kDefaultSplitStepRad / kDeg, py::arg("diameter_m") = py::none(),
          CAPSULE_REFERENCE_ARGS,
          "The damping table over Mach numbers (finite, > 1; sorted, duplicates dropped): per Mach the stable trim under "
          "the model and the derivatives there, as `capsule derivs --damping-table --table-mach` writes it.")
      .def(
          "calibrate",
          [](const Body& b, double target_trim_deg, std::optional<double> target_ld, double turn_deg,
             CAPSULE_CASE_PARAMS) { return body_calibrate(b, target_trim_deg, target_ld, turn_deg, CAPSULE_CASE_CALL); },
          py::kw_only(), py::arg("target_trim_deg") = 14.0, py::arg("target_ld") = py::none(),
          py::arg("turn_deg") = 25.0, CAPSULE_CASE_ARGS,
          "Fits the reattachment model to a trim angle (and, with target_ld, to |L/D| at trim, the turn then fitted "
          "too), as `capsule calibrate --json`: turn_deg, q_ratio, afterbody (the model's text), calibrated and "
          "newtonian trims, ld_target_met, ld_range_scanned.")
      .def(
          "tunnel",
          [](const Body& b, const std::string& method, double q_Pa, double spring, double damping, double T0_K,
             std::optional<double> T_K, double scale, std::optional<double> inertia, std::optional<double> model_mass_kg,
             std::optional<double> alpha_deg, py::handle amplitude_deg, std::optional<double> frequency_hz,
             std::optional<double> sample_rate_hz, double noise_deg, unsigned seed, int runs, int cycles,
             py::object afterbody, double vbar_ratio, double flight_q_Pa, double flight_V_mps, double flight_Iy,
             std::optional<int> check_tables, CAPSULE_CASE_PARAMS) {
            const aero::AeroCase c = CAPSULE_CASE_CALL;
            TunnelKw k;
            k.method = method;
            k.q_Pa = q_Pa;
            k.spring = spring;
            k.damping = damping;
            k.T0_K = T0_K;
            k.T_K = T_K;
            k.scale = scale;
            k.inertia = inertia;
            k.model_mass_kg = model_mass_kg;
            k.alpha_deg = alpha_deg;
            k.amplitude_deg = as_vector(amplitude_deg, "amplitude_deg");
            k.frequency_hz = frequency_hz;
            k.sample_rate_hz = sample_rate_hz;
            k.noise_deg = noise_deg;
            k.seed = seed;
            k.runs = runs;
            k.cycles = cycles;
            k.afterbody = std::move(afterbody);
            k.vbar_ratio = vbar_ratio;
            k.flight_q_Pa = flight_q_Pa;
            k.flight_V_mps = flight_V_mps;
            k.flight_Iy = flight_Iy;
            k.check_tables = check_tables;
            return run_tunnel(b, k, c);
          },
          py::arg("method"), py::kw_only(), py::arg("q_Pa"), py::arg("spring_Nm_per_rad"), py::arg("damping_Nms_per_rad"),
          py::arg("T0_K") = 500.0, py::arg("T_K") = py::none(), py::arg("scale") = 0.1, py::arg("inertia_kg_m2") = py::none(),
          py::arg("model_mass_kg") = py::none(), py::arg("alpha_deg") = py::none(), py::arg("amplitude_deg") = 2.0,
          py::arg("frequency_hz") = py::none(), py::arg("sample_rate_hz") = py::none(), py::arg("noise_deg") = 0.0,
          py::arg("seed") = 1u, py::arg("runs") = 1, py::arg("cycles") = 20, py::arg("afterbody") = "newtonian",
          py::arg("vbar_ratio") = 1.0, py::arg("flight_q_Pa") = studies::TunnelFlight{}.q_Pa,
          py::arg("flight_V_mps") = studies::TunnelFlight{}.V_mps, py::arg("flight_Iy_kg_m2") = studies::TunnelFlight{}.Iy_kg_m2, py::arg("check_tables") = py::none(), CAPSULE_CASE_ARGS,
          R"doc(A virtual wind-tunnel campaign, as `capsule tunnel free|forced --json` (docs/windtunnel.md).

method "free" or "forced"; the test section from mach (or case=), q_Pa and T0_K (or T_K); the
model at scale F on a sting of spring (N m/rad), damping (N m s/rad) and inertia (kg m^2, default
a uniform solid of model_mass_kg, 2178 kg F^3); held at alpha_deg (default the trim under the
afterbody model), released (free) or forced to amplitude_deg (a number or a list: a sweep) at
frequency_hz (default the wind-on resonance); noise_deg, seed, runs, cycles, sample_rate_hz as
the flags. Returns a TunnelRun: its summary and the first run's wind-on time history.)doc")
      .def("__repr__", [](const Body& b) {
        return "<capsule.SplitBody " + b.name + ": " + std::to_string(b.body->afterbody_panels().size()) +
               " afterbody panels, " + std::to_string(b.body->rim().size()) + " rim stations, x_N " +
               fmt_g(b.body->x_N_m()) + " m, shadow " + b.shadow + ">";
      });

  // ---- the tunnel's pieces ----
  area.def(
      "test_section",
      [](double mach, double q_Pa, double gamma, double T0_K, std::optional<double> T_K) {
        aero::FlowCondition flow;
        flow.mach = mach;
        flow.gamma = gamma;
        const wt::TestSection s = wt::test_section(flow, q_Pa, T0_K, T_K);
        py::dict d;
        d["mach"] = s.mach;
        d["gamma"] = s.gamma;
        d["q_Pa"] = s.q_Pa;
        d["p_Pa"] = s.p_Pa;
        d["T_K"] = s.T_K;
        d["T0_K"] = s.T0_K;
        d["a_mps"] = s.a_m_s;
        d["V_mps"] = s.V_m_s;
        d["rho_kg_m3"] = s.rho_kg_m3;
        d["mu_Pa_s"] = s.mu_Pa_s;
        d["reynolds_per_m"] = s.reynolds_per_m;
        return d;
      },
      py::arg("mach"), py::arg("q_Pa"), py::kw_only(), py::arg("gamma") = 1.4, py::arg("T0_K") = 500.0,
      py::arg("T_K") = py::none(),
      "The free stream of a blow-down tunnel's test section (calorically perfect air): the keys of `capsule tunnel "
      "--json`'s test_section, with gamma, a_mps and mu_Pa_s (Sutherland).");
  area.def(
      "flight_reduced_frequency",
      [](double Cm_alpha, double q_Pa, double V_mps, double Iy, double ref_area_m2, double ref_length_m) {
        for (auto [v, name] : {std::pair{q_Pa, "q_Pa"}, std::pair{V_mps, "V_mps"}, std::pair{Iy, "Iy_kg_m2"},
                               std::pair{ref_area_m2, "ref_area_m2"}, std::pair{ref_length_m, "ref_length_m"}})
          require_positive(v, name);
        require_finite(Cm_alpha, "Cm_alpha");
        aero::Reference ref;
        ref.area_m2 = ref_area_m2;
        ref.length_m = ref_length_m;
        return wt::flight_reduced_frequency(ref, Cm_alpha, q_Pa, V_mps, Iy);
      },
      py::arg("Cm_alpha"), py::kw_only(), py::arg("q_Pa"), py::arg("V_mps"), py::arg("Iy_kg_m2"), py::arg("ref_area_m2"),
      py::arg("ref_length_m"),
      "The flight's reduced frequency k = c omega / V, omega^2 = -S q c C_m_alpha / I_y (0 when statically unstable).");
  area.def(
      "fit_free_oscillation",
      [](py::handle theta, double dt_s, double t0_s) {
        const wt::Record r = record_of(theta, dt_s, t0_s, "theta");
        wt::FreeFit f;
        {
          py::gil_scoped_release release;
          f = wt::fit_free_oscillation(r);
        }
        return fit_dict(f);
      },
      py::arg("theta"), py::arg("dt_s"), py::arg("t0_s") = 0.0,
      "Fits theta = offset + amplitude e^(mu tau) cos(omega tau + phase), tau = t - t0_s, to a uniformly sampled "
      "record (Levenberg-Marquardt, signal_fit.hpp): offset, amplitude, mu_1_s, omega_rad_s, phase_rad, rms_residual, "
      "mu_std, omega_std, cycles, iterations (in theta's unit).");
  area.def(
      "demodulate",
      [](py::handle x, double dt_s, double omega_rad_s, double settle_s, double t0_s) {
        const wt::Record r = record_of(x, dt_s, t0_s, "x");
        const wt::Demodulated d = wt::demodulate(r, omega_rad_s, settle_s);
        py::dict out;
        out["amplitude"] = d.amplitude;
        out["phase_rad"] = d.phase_rad;
        out["cycles"] = d.cycles;
        out["window_start_s"] = d.window_start_s;
        out["window_s"] = d.window_s;
        out["end_fraction"] = d.end_fraction;
        return out;
      },
      py::arg("x"), py::arg("dt_s"), py::arg("omega_rad_s"), py::kw_only(), py::arg("settle_s") = 0.0,
      py::arg("t0_s") = 0.0,
      "Synchronous demodulation at omega over the whole cycles after settle_s: x ~ mean + amplitude sin(omega t + "
      "phase_rad), t absolute.");
  area.def(
      "forced_response",
      [](py::handle torque, py::handle theta, double dt_s, double omega_rad_s, double settle_s, double t0_s) {
        const wt::Record T = record_of(torque, dt_s, t0_s, "torque");
        const wt::Record th = record_of(theta, dt_s, t0_s, "theta");
        const wt::ForcedResponse f = wt::forced_response(T, th, omega_rad_s, settle_s);
        py::dict d;
        d["T_over_Theta"] = f.T_over_Theta;
        d["eta_deg"] = f.eta_rad / kDeg;
        d["in_phase"] = f.in_phase;
        d["quadrature_over_omega"] = f.quadrature_over_omega;
        d["cycles"] = f.cycles;
        d["torque_amplitude"] = f.torque_amplitude;
        d["theta_amplitude"] = f.theta_amplitude;
        return d;
      },
      py::arg("torque"), py::arg("theta"), py::arg("dt_s"), py::arg("omega_rad_s"), py::kw_only(),
      py::arg("settle_s") = 0.0, py::arg("t0_s") = 0.0,
      "The forced-oscillation measurement (6.36): T/Theta, eta_deg (the torque's lead), in_phase = (T/Theta) cos eta, "
      "quadrature_over_omega = (T/(omega Theta)) sin eta.");
}

}  // namespace capsule::python
