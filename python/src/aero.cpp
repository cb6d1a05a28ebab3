// capsule.aero: the modified-Newtonian panel solver (built once per mesh, queried many times),
// its coefficients over arrays of attitudes, Mach numbers and CGs, per-panel Cp, trims with
// their stability, static derivatives and the aerodynamic table.
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/flow.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/aero/table.hpp"
#include "capsule/aero/trim.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/budget.hpp"
#include "capsule/common/error.hpp"
#include "capsule/studies/json.hpp"
#include "aero_case.hpp"

namespace capsule::python {

aero::AeroCase make_aero_case(const CaseArgs& a, bool reference_required) {
  aero::AeroCase c;
  if (a.case_name) c = aero::case_preset(*a.case_name);
  if (a.mach) c.flow.mach = *a.mach;
  else if (!a.case_name) throw InputError("mach", "is required (or a case=)");
  if (a.gamma) c.flow.gamma = *a.gamma;
  if (a.cp_max) c.flow = aero::with_cp_max_law(c.flow, *a.cp_max);
  c.flow.validate();
  if (a.ref_area_m2) c.ref.area_m2 = *a.ref_area_m2;
  if (a.ref_length_m) c.ref.length_m = *a.ref_length_m;
  if (reference_required && !a.case_name && (!a.ref_area_m2 || !a.ref_length_m))
    throw InputError("ref_area_m2", "ref_area_m2 and ref_length_m are required (or a case=): reference quantities are "
                                    "never guessed");
  if (reference_required) c.ref.validate();
  c.model = aero::PressureModel::uniform(aero::parse_leeward_law(a.leeward));
  return c;
}

namespace {

using aero::NewtonianSolver;

// The moment reference points: cg_m, else the named case's CG, else the nose.
std::vector<Eigen::Vector3d> reference_points(py::handle cg_m, const aero::AeroCase& c, bool& many) {
  many = false;
  if (cg_m.is_none()) return {c.ref.point_B};
  return as_points(cg_m, "cg_m", many);
}

// The shape of alpha and beta broadcast together, and their flattened values in radians.
struct Attitudes {
  std::vector<py::ssize_t> shape;
  std::vector<double> alpha_deg, beta_deg;
  std::vector<aero::Attitude> list;
};

Attitudes attitudes(py::handle alpha_deg, py::handle beta_deg) {
  const auto a = as_doubles(alpha_deg, "alpha_deg");
  const auto b = as_doubles(beta_deg, "beta_deg");
  py::tuple both;
  try {
    both = py::module_::import("numpy").attr("broadcast_arrays")(a, b);
  } catch (const py::error_already_set&) {
    throw InputError("beta_deg", "alpha_deg and beta_deg do not broadcast to one shape");
  }
  const auto A = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(both[0]);
  const auto B = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(both[1]);
  Attitudes out;
  for (py::ssize_t d = 0; d < A.ndim(); ++d) out.shape.push_back(A.shape(d));
  out.alpha_deg.assign(A.data(), A.data() + A.size());
  out.beta_deg.assign(B.data(), B.data() + B.size());
  check_budget(BudgetKind::rows, static_cast<double>(out.alpha_deg.size()), "alpha_deg", "attitudes in one call");
  for (std::size_t i = 0; i < out.alpha_deg.size(); ++i) {
    const double al = out.alpha_deg[i], be = out.beta_deg[i];
    if (!std::isfinite(al) || std::abs(al) > 180.0)
      throw InputError("alpha_deg", number_text(al) + " deg is outside -180..180");
    if (!std::isfinite(be) || std::abs(be) > 90.0) throw InputError("beta_deg", number_text(be) + " deg is outside -90..90");
    out.list.push_back({al * kDeg, be * kDeg});
  }
  return out;
}

struct Solver {
  std::unique_ptr<NewtonianSolver> solver;
  geometry::Bounds bounds;
  std::size_t triangles = 0;
  std::string shadow;
};

py::object coefficients(const Solver& s, py::handle alpha_deg, py::handle beta_deg, py::handle mach_in,
                        py::handle cg_m, const CaseArgs& args_in) {
  CaseArgs args = args_in;
  std::vector<double> machs;
  bool many_machs = false;
  if (!mach_in.is_none()) {
    const auto m = as_doubles(mach_in, "mach");
    many_machs = m.ndim() > 0;
    if (m.ndim() > 1) throw InputError("mach", "a number or a 1-D array of Mach numbers is needed");
    machs.assign(m.data(), m.data() + m.size());
    if (machs.empty()) throw InputError("mach", "no Mach number given (an empty array)");
    args.mach = machs.front();
  }
  const aero::AeroCase c = make_aero_case(args, true);
  if (machs.empty()) machs = {c.flow.mach};
  std::vector<aero::FlowCondition> flows;
  for (double m : machs) {
    aero::FlowCondition f = c.flow;
    f.mach = m;
    f.validate();
    flows.push_back(f);
  }
  bool many_cgs = false;
  const std::vector<Eigen::Vector3d> points = reference_points(cg_m, c, many_cgs);
  std::vector<aero::Reference> refs;
  for (const auto& p : points) {
    aero::Reference r = c.ref;
    r.point_B = p;
    r.validate();
    refs.push_back(r);
  }
  Attitudes att = attitudes(alpha_deg, beta_deg);
  check_budget(BudgetKind::rows,
               static_cast<double>(att.list.size()) * static_cast<double>(flows.size()) * static_cast<double>(refs.size()),
               "alpha_deg", "attitudes x Mach numbers x CGs in one call");
  std::vector<aero::AeroResult> results;
  {
    py::gil_scoped_release release;
    results = aero::sweep(*s.solver, att.list, flows, c.model, refs);
  }
  std::vector<py::ssize_t> shape = att.shape;
  if (many_machs) shape.push_back(static_cast<py::ssize_t>(flows.size()));
  if (many_cgs) shape.push_back(static_cast<py::ssize_t>(refs.size()));
  return coefficient_results(results, shape, att.alpha_deg, att.beta_deg, flows.size() * refs.size(), "coefficients");
}

py::dict panel_cp(const Solver& s, double alpha_deg, double beta_deg, const CaseArgs& args) {
  const aero::AeroCase c = make_aero_case(args, false);
  const Attitudes att = attitudes(py::float_(alpha_deg), py::float_(beta_deg));
  std::vector<double> cp, wetted;
  {
    py::gil_scoped_release release;
    const aero::Panels& panels = s.solver->panels();
    const aero::ShadowMask mask = s.solver->shadow(att.list.front());
    const std::vector<double> cp_panel = aero::panel_cp(panels, mask, c.flow, c.model);
    const std::vector<float> w = mask.wetted_fraction(panels);
    cp.assign(s.triangles, 0.0);
    wetted.assign(s.triangles, 0.0);
    for (std::size_t i = 0; i < panels.size(); ++i) {
      cp[panels.triangle[i]] = cp_panel[i];
      wetted[panels.triangle[i]] = w[i];
    }
  }
  py::dict d;
  d["cp"] = adopt(std::move(cp));
  d["wetted_fraction"] = adopt(std::move(wetted));
  d["cp_max"] = aero::cp_max(c.flow);
  return d;
}

py::list trims(const Solver& s, py::handle cg_m, double beta_deg, std::pair<double, double> range_deg,
               const CaseArgs& args) {
  aero::AeroCase c = make_aero_case(args, true);
  if (!cg_m.is_none()) c.ref.point_B = as_vec3(cg_m, "cg_m");
  c.ref.validate();
  if (!std::isfinite(beta_deg) || std::abs(beta_deg) > 90.0)
    throw InputError("beta_deg", "must lie in -90..90 (got " + number_text(beta_deg) + ")");
  aero::TrimOptions opt;
  opt.alpha_min_rad = range_deg.first * kDeg;
  opt.alpha_max_rad = range_deg.second * kDeg;
  opt.validate();
  aero::TrimAnalysis t;
  {
    py::gil_scoped_release release;
    t = aero::find_trims(*s.solver, beta_deg * kDeg, c, opt);
  }
  py::list out;
  for (std::size_t i = 0; i < t.trims.size(); ++i) {
    py::dict d = from_json(studies::trim_json(t.trims[i]));
    d["primary"] = t.primary && *t.primary == i;
    out.append(d);
  }
  return out;
}

py::object derivatives(const Solver& s, py::handle alpha_deg, py::handle beta_deg, py::handle cg_m, double step_deg,
                       const CaseArgs& args) {
  aero::AeroCase c = make_aero_case(args, true);
  if (!cg_m.is_none()) c.ref.point_B = as_vec3(cg_m, "cg_m");
  c.ref.validate();
  if (!std::isfinite(step_deg) || step_deg <= 0.0 || step_deg > 10.0)
    throw InputError("step_deg", "must lie in (0, 10] deg (got " + number_text(step_deg) + ")");
  const Attitudes att = attitudes(alpha_deg, beta_deg);
  std::vector<aero::StaticDerivatives> d(att.list.size());
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = aero::static_derivatives(*s.solver, att.list[i], c, step_deg * kDeg);
  }
  std::vector<double> cm, cl, cn, ca, err;
  for (const auto& x : d) {
    cm.push_back(x.Cm_alpha);
    cl.push_back(x.CL_alpha);
    cn.push_back(x.CN_alpha);
    ca.push_back(x.CA_alpha);
    err.push_back(x.Cm_alpha_error);
  }
  py::dict v;
  v["alpha_deg"] = adopt(std::vector<double>(att.alpha_deg), att.shape);
  v["beta_deg"] = adopt(std::vector<double>(att.beta_deg), att.shape);
  v["Cm_alpha_per_rad"] = adopt(std::move(cm), att.shape);
  v["CL_alpha_per_rad"] = adopt(std::move(cl), att.shape);
  v["CN_alpha_per_rad"] = adopt(std::move(cn), att.shape);
  v["CA_alpha_per_rad"] = adopt(std::move(ca), att.shape);
  v["Cm_alpha_error_per_rad"] = adopt(std::move(err), att.shape);
  v["derivative_step_deg"] = step_deg;
  return results_object(v, py::dict(), "static derivatives", att.shape);
}

std::vector<double> ascending(std::vector<double> v, const char* what) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  if (v.empty()) throw InputError(what, "empty list");
  return v;
}

// The case keywords every query takes, with their defaults (docs/python.md).
template <typename... Extra>
auto case_keywords(Extra... extra) {
  return std::make_tuple(extra...);
}

}  // namespace

void bind_aero(py::module_& m) {
  py::module_ a = make_area(
      m, "aero",
      "Static hypersonic aerodynamics by the modified-Newtonian panel method (shadowed panels by Embree rays): "
      "coefficients in body and wind axes (docs/notation.md), per part, centre of pressure, trims, derivatives and "
      "the aerodynamic table.");

  py::class_<aero::AeroTable> aero_table(a, "AeroTable",
                              "An aerodynamic table over (Mach, alpha, beta): coefficients of the total and each part, "
                              "multilinear between grid points (docs/aero.md).");
  def_file_io<aero::AeroTable>(aero_table, "Reads a table file (the CSV of `capsule aero --table`, or DAVE-ML).",
                               "Writes the documented CSV (a temporary file, then renamed into place).")
      .def_property_readonly(
          "mach", [](const aero::AeroTable& t) { return adopt(std::vector<double>(t.mach())); }, "The Mach axis.")
      .def_property_readonly(
          "alpha_deg", [](const aero::AeroTable& t) { return adopt_degrees(t.alpha_rad()); }, "The alpha axis, deg.")
      .def_property_readonly(
          "beta_deg", [](const aero::AeroTable& t) { return adopt_degrees(t.beta_rad()); }, "The beta axis, deg.")
      .def_property_readonly(
          "ref_area_m2", [](const aero::AeroTable& t) { return t.reference().area_m2; }, "Reference area S, m^2.")
      .def_property_readonly(
          "ref_length_m", [](const aero::AeroTable& t) { return t.reference().length_m; }, "Reference length c, m.")
      .def_property_readonly(
          "cg_m", [](const aero::AeroTable& t) { return to_numpy(t.reference().point_B); },
          "The moment reference point, m, body axes.")
      .def(
          "values",
          [](const aero::AeroTable& t, const std::string& coef, const std::string& part) {
            int c = -1;
            for (std::size_t k = 0; k < aero::kNumCoefs; ++k)
              if (coef == aero::kCoefNames[k]) c = static_cast<int>(k);
            if (c < 0) throw InputError("coefficient", "'" + coef + "' is none of CA CY CN Cl Cm Cn CL CD CC");
            int slot = 0;
            if (part != "total") {
              const auto p = geometry::part_from_string(part);
              if (!p || !t.parts_present()[static_cast<std::size_t>(*p)])
                throw InputError("part", "'" + part + "' is not in the table");
              slot = 1 + static_cast<int>(*p);
            }
            std::vector<double> v;
            for (std::size_t im = 0; im < t.mach().size(); ++im)
              for (std::size_t ia = 0; ia < t.alpha_rad().size(); ++ia)
                for (std::size_t ib = 0; ib < t.beta_rad().size(); ++ib)
                  v.push_back(t.at(im, ia, ib, slot, static_cast<aero::Coef>(c)));
            return adopt(std::move(v), {static_cast<py::ssize_t>(t.mach().size()),
                                        static_cast<py::ssize_t>(t.alpha_rad().size()),
                                        static_cast<py::ssize_t>(t.beta_rad().size())});
          },
          py::arg("coefficient"), py::arg("part") = "total",
          "The grid values of one coefficient (CA ... CC) of the total or a part: an array (mach, alpha, beta).")
      .def(
          "lookup",
          [](const aero::AeroTable& t, double mach, double alpha_deg, double beta_deg) {
            const aero::TableSample s = t.lookup(mach, alpha_deg * kDeg, beta_deg * kDeg);
            py::dict d;
            for (std::size_t k = 0; k < aero::kNumCoefs; ++k) d[aero::kCoefNames[k]] = s.values[0][k];
            d["clamped"] = s.clamped;
            return d;
          },
          py::arg("mach"), py::arg("alpha_deg"), py::arg("beta_deg") = 0.0,
          "The total's coefficients interpolated at one point (clamped to the axes, 'clamped' says so).")
      .def("__repr__", [](const aero::AeroTable& t) {
        return "<capsule.AeroTable: " + std::to_string(t.mach().size()) + " Mach x " +
               std::to_string(t.alpha_rad().size()) + " alpha x " + std::to_string(t.beta_rad().size()) + " beta>";
      });

  py::class_<Solver>(a, "Solver", R"doc(The modified-Newtonian panel solver of one mesh.

Solver(mesh, shadow="centroid"): builds the panels, the Embree scene and the convex-hull test
once; every query after that costs only its attitudes. shadow is "centroid" or "subsample:K"
(docs/aero.md). The queries release the GIL and run the library's parallel loops.

Every query takes the case keywords of the command line: mach (M -> infinity as numpy.inf),
gamma (1.4), cp_max ("modified", "newtonian" or a number), ref_area_m2 and ref_length_m
(required unless case= names a case such as "gemini", which also gives the flow and CG),
cg_m (the moment reference, m, body axes; the nose when neither it nor a case is given) and
leeward ("zero", "vacuum" or "base:CP").)doc")
      .def(py::init([](const geometry::Mesh& mesh, const std::string& shadow) {
             const aero::ShadowOptions options = aero::parse_shadow_options(shadow);
             Solver s;
             s.triangles = mesh.num_triangles();
             s.bounds = geometry::bounds(mesh);
             s.shadow = shadow;
             py::gil_scoped_release release;
             s.solver = std::make_unique<NewtonianSolver>(mesh, options);
             return s;
           }),
           py::arg("mesh"), py::arg("shadow") = "centroid")
      .def_property_readonly(
          "num_panels", [](const Solver& s) { return s.solver->panels().size(); }, "The number of panels (the mesh's triangles).")
      .def_property_readonly(
          "panels",
          [](py::object self) {
            const aero::Panels& p = self.cast<const Solver&>().solver->panels();
            static_assert(sizeof(geometry::Part) == 1);
            py::dict d;
            d["centroid_B"] = view_vec3(p.centroid_B, self);
            d["normal_B"] = view_vec3(p.normal_B, self);
            d["area_m2"] = view(std::span<const double>(p.area_m2), self);
            d["part"] = view(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(p.part.data()),
                                                           p.part.size()),
                             self);
            d["triangle"] = view(std::span<const std::uint32_t>(p.triangle), self);
            return d;
          },
          "The solver's panels as read-only views of its own arrays (no copy), grouped by part: centroid_B (n, 3) m, "
          "normal_B (n, 3) unit outward, area_m2 (n,), part (n,) codes of PART_NAMES, triangle (n,) the mesh "
          "triangle of each panel.")
      .def(
          "coefficients",
          [](const Solver& s, py::handle alpha_deg, py::handle beta_deg, py::handle mach, CAPSULE_REFERENCE_PARAMS) {
            return coefficients(s, alpha_deg, beta_deg, mach, cg_m,
                                case_args(case_name, std::nullopt, gamma, cp_max, ref_area_m2, ref_length_m, leeward));
          },
          py::arg("alpha_deg"), py::arg("beta_deg") = 0.0, py::kw_only(), py::arg("mach") = py::none(),
          CAPSULE_REFERENCE_ARGS,
          R"doc(Coefficients over arrays of attitudes, Mach numbers and CGs, in one call.

alpha_deg and beta_deg (degrees) broadcast together to the attitudes' shape S; mach may be a
number or a 1-D array (axis nM), cg_m a point or an (nK, 3) array of points (axis nK). The
result's arrays have shape S (+ (nM,) when mach is an array) (+ (nK,) for several CGs); each
attitude's shadowing is computed once and evaluated for every Mach and CG.

Returns a mapping with the keys of `capsule aero --json`: CA CY CN Cl Cm Cn (body axes), CL CD
CC (wind axes), L_over_D, x_cp_m (the centre of pressure on the axis, m; NaN where the JSON
says null), delta_cp_deg, mach, alpha_deg, beta_deg, cp_max, wetted_fraction; and CF_B, CM_B
(the coefficient vectors, body axes), F_over_q_B (m^2) and M_nose_over_q_B (m^3) with a last
axis of 3; r.parts[name] holds the same coefficients per part.)doc")
      .def(
          "panel_cp",
          [](const Solver& s, double alpha_deg, double beta_deg, std::optional<double> mach, CAPSULE_LAW_PARAMS) {
            return panel_cp(s, alpha_deg, beta_deg,
                            case_args(case_name, mach, gamma, cp_max, std::nullopt, std::nullopt, leeward));
          },
          py::arg("alpha_deg"), py::arg("beta_deg") = 0.0, py::kw_only(), py::arg("mach") = py::none(),
          CAPSULE_LAW_ARGS,
          "Per-triangle pressure coefficient and wetted fraction at one attitude, in the mesh's triangle order: "
          "{'cp': (m,), 'wetted_fraction': (m,), 'cp_max': float} (the pressure map of `capsule render`).")
      .def(
          "trim",
          [](const Solver& s, std::optional<double> mach, py::handle cg_m, std::optional<double> ref_area_m2,
             std::optional<double> ref_length_m, std::optional<std::string> case_name, double beta_deg,
             std::pair<double, double> alpha_range_deg, std::optional<double> gamma, std::optional<std::string> cp_max,
             std::string leeward) {
            return trims(s, cg_m, beta_deg, alpha_range_deg,
                         case_args(case_name, mach, gamma, cp_max, ref_area_m2, ref_length_m, leeward));
          },
          py::kw_only(), py::arg("mach") = py::none(), py::arg("cg_m") = py::none(), py::arg("ref_area_m2") = py::none(),
          py::arg("ref_length_m") = py::none(), py::arg("case") = py::none(), py::arg("beta_deg") = 0.0,
          py::arg("alpha_range_deg") = std::make_pair(-60.0, 60.0), py::arg("gamma") = py::none(),
          py::arg("cp_max") = py::none(), py::arg("leeward") = "zero",
          "Every trim (C_m = 0) in alpha_range_deg at beta_deg, ascending: a list of dicts with the keys of "
          "`capsule trim --json`'s trims (alpha_deg, stable, Cm_alpha_per_rad, CL, CD, L_over_D, x_cp_minus_cg_m, "
          "parts, ...) and primary (the stable trim nearest alpha 0).")
      .def(
          "derivatives",
          [](const Solver& s, py::handle alpha_deg, py::handle beta_deg, std::optional<double> mach, py::handle cg_m,
             std::optional<double> ref_area_m2, std::optional<double> ref_length_m, std::optional<std::string> case_name,
             double step_deg, std::optional<double> gamma, std::optional<std::string> cp_max, std::string leeward) {
            return derivatives(s, alpha_deg, beta_deg, cg_m, step_deg,
                               case_args(case_name, mach, gamma, cp_max, ref_area_m2, ref_length_m, leeward));
          },
          py::arg("alpha_deg"), py::arg("beta_deg") = 0.0, py::kw_only(), py::arg("mach") = py::none(),
          py::arg("cg_m") = py::none(), py::arg("ref_area_m2") = py::none(), py::arg("ref_length_m") = py::none(),
          py::arg("case") = py::none(), py::arg("step_deg") = 0.5, py::arg("gamma") = py::none(),
          py::arg("cp_max") = py::none(), py::arg("leeward") = "zero",
          "Static derivatives d/d(alpha) per rad at each attitude (Richardson-extrapolated central differences, "
          "step_deg and step_deg/2): Cm_alpha_per_rad, CL_alpha_per_rad, CN_alpha_per_rad, CA_alpha_per_rad and "
          "Cm_alpha_error_per_rad, as `capsule aero --derivatives`.")
      .def(
          "table",
          [](const Solver& s, py::handle mach, py::handle alpha_deg, py::handle beta_deg, CAPSULE_REFERENCE_PARAMS) {
            std::vector<double> machs = ascending(as_vector(mach, "mach"), "mach");
            CaseArgs args = case_args(case_name, machs.front(), gamma, cp_max, ref_area_m2, ref_length_m, leeward);
            aero::AeroCase c = make_aero_case(args, true);
            if (!cg_m.is_none()) c.ref.point_B = as_vec3(cg_m, "cg_m");
            c.ref.validate();
            for (double x : machs)
              if (!std::isfinite(x) || x <= 1.0)
                throw InputError("mach", "table axes are finite Mach numbers above 1, got " + number_text(x));
            std::vector<double> al, be;
            for (double x : ascending(as_vector(alpha_deg, "alpha_deg"), "alpha_deg")) al.push_back(x * kDeg);
            for (double x : ascending(as_vector(beta_deg, "beta_deg"), "beta_deg")) be.push_back(x * kDeg);
            check_budget(BudgetKind::rows,
                         static_cast<double>(machs.size()) * static_cast<double>(al.size()) *
                             static_cast<double>(be.size()),
                         "mach", "mach x alpha_deg x beta_deg table points");
            py::gil_scoped_release release;
            return aero::build_table(*s.solver, machs, al, be, c);
          },
          py::arg("mach"), py::arg("alpha_deg"), py::arg("beta_deg") = 0.0, py::kw_only(), CAPSULE_REFERENCE_ARGS,
          "The aerodynamic table over the given Mach numbers (finite, > 1), alphas and betas (degrees; sorted, "
          "duplicates dropped): an AeroTable, as `capsule aero --table` writes it.")
      .def("__repr__", [](const Solver& s) {
        return "<capsule.Solver: " + std::to_string(s.solver->panels().size()) + " panels, shadow " + s.shadow + ", " +
               std::to_string(s.solver->num_shadow_candidates()) + " shadow candidates>";
      });

  a.def("cases", &aero::case_names, "The named cases (case= of every query): their reference quantities and CG.");
  a.def(
      "case",
      [](const std::string& name) {
        const aero::AeroCase c = aero::case_preset(name);
        py::dict d;
        d["mach"] = c.flow.mach;
        d["gamma"] = c.flow.gamma;
        d["cp_max_law"] = aero::to_string(c.flow.cp_max_law);
        d["ref_area_m2"] = c.ref.area_m2;
        d["ref_length_m"] = c.ref.length_m;
        d["cg_m"] = to_numpy(c.ref.point_B);
        return d;
      },
      py::arg("name"), "A named case's values: mach, gamma, cp_max_law, ref_area_m2, ref_length_m, cg_m.");
  a.def(
      "cp_max",
      [](double mach, double gamma, const std::string& law) {
        aero::FlowCondition f;
        f.mach = mach;
        f.gamma = gamma;
        f = aero::with_cp_max_law(f, law);
        f.validate();
        return aero::cp_max(f);
      },
      py::arg("mach"), py::arg("gamma") = 1.4, py::arg("law") = "modified",
      "Cp_max of the (modified) Newtonian law: the Rayleigh pitot value behind a normal shock, or 2 (newtonian).");
}

}  // namespace capsule::python
