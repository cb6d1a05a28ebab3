// What-if studies (issue 8): shape and CG sweeps, and the deorbit's dV and phi.
#include "capsule/common/budget.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/studies/whatif.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>

#include <boost/math/tools/roots.hpp>
#include <fmt/core.h>
#include <tbb/parallel_for.h>

#include "capsule/aero/table.hpp"
#include "capsule/dynamics/atmosphere.hpp"
#include "capsule/dynamics/constants.hpp"
#include "capsule/dynamics/pitch.hpp"
#include "capsule/common/error.hpp"

namespace capsule::studies {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// More points than this is a mistake in a case file, not a study.
constexpr std::size_t kMaxPoints = 1'000'000;


/// The field of a swept axis: "sweep.<key>" (the case reader shows it as "[sweep] <key>").
std::string axis_field(const SweepAxis& a) { return "sweep." + a.key; }

/// Mixed-radix digits of `i` over `sizes` (the last fastest).
std::vector<std::size_t> digits(std::size_t i, const std::vector<std::size_t>& sizes) {
  std::vector<std::size_t> d(sizes.size());
  for (std::size_t k = sizes.size(); k-- > 0;) {
    d[k] = i % sizes[k];
    i /= sizes[k];
  }
  return d;
}

bool leeward_depends_on_mach(const aero::PressureModel& m) {
  for (const auto& l : m.leeward)
    if (l.kind == aero::LeewardLaw::Kind::vacuum) return true;
  return false;
}

/// The shape axes in the case's order, then the CG axes in the case's order.
std::vector<SweepAxis> ordered_axes(const std::vector<SweepAxis>& sweep) {
  std::vector<SweepAxis> out;
  for (const auto& a : sweep)
    if (a.kind == SweepAxis::Kind::shape_parameter) out.push_back(a);
  for (const auto& a : sweep)
    if (a.kind != SweepAxis::Kind::shape_parameter) out.push_back(a);
  return out;
}

}  // namespace

// ---- keys ----------------------------------------------------------------------------------------

std::string sweep_key(const std::string& parameter) {
  std::string k = parameter;
  std::replace(k.begin(), k.end(), '-', '_');
  if (!k.ends_with("_deg")) k += "_m";
  return k;
}

std::optional<std::string> parameter_of_key(const geometry::ShapePreset& preset, const std::string& key) {
  for (const auto& p : preset.parameters)
    if (key == p.name || key == sweep_key(p.name)) return p.name;
  return std::nullopt;
}

// ---- the case ------------------------------------------------------------------------------------

WhatIfCase::WhatIfCase() {
  // Below zero too: a CG on the axis trims at alpha = 0 exactly, where the scan of 0..60 deg
  // would start on the root (C_m(0) is +-1e-17, not 0) and miss it; a CG toward -z_B trims below.
  trim.alpha_min_rad = -10.0 * kDeg;
  for (int d = 0; d <= 40; ++d) curve_alpha_rad.push_back(d * kDeg);
}

std::size_t WhatIfCase::num_points() const {
  std::size_t n = 1;
  for (const auto& a : sweep) n *= std::max<std::size_t>(1, a.values.size());
  return n;
}

void WhatIfCase::validate() const {
  double points = 1;
  for (const SweepAxis& a : sweep) points *= static_cast<double>(a.values.size());
  check_budget(BudgetKind::points, points, "sweep", "the product of the swept values");
  if (body.shape.empty() == body.mesh_file.empty())
    throw InputError("body", "give either shape = \"PRESET\" or mesh = \"FILE\" (exactly one)");
  const geometry::ShapePreset* preset = nullptr;
  if (!body.shape.empty()) {
    try {
      preset = &geometry::shape_preset(body.shape);
    } catch (const InputError& e) {
      throw InputError("body.shape", e.what());
    }
    for (const auto& [name, value] : body.parameters) {
      if (!parameter_of_key(*preset, name))
        throw InputError("body.parameters." + sweep_key(name), "shape '" + body.shape + "' has no parameter '" + name + "'");
      if (!std::isfinite(value)) throw InputError("body.parameters." + sweep_key(name), "must be finite");
    }
  } else if (!body.parameters.empty()) {
    throw InputError("body.parameters", "shape parameters apply only to a shape preset, not to a mesh file");
  }
  if (body.resolution.azimuthal_segments < 3 || body.resolution.azimuthal_segments > 1'000'000)
    throw InputError("body.segments", "must lie in 3..1000000, got " + std::to_string(body.resolution.azimuthal_segments));
  if (!(body.resolution.max_edge_m >= 0.0) || !std::isfinite(body.resolution.max_edge_m))
    throw InputError("body.max_edge_m", "must be positive");

  try {
    aero.flow.validate();
  } catch (const InputError& e) {
    throw InputError("flow", e.what());
  }
  try {
    aero.ref.validate();
  } catch (const InputError& e) {
    throw InputError("reference", e.what());
  }
  try {
    trim.validate();
  } catch (const InputError& e) {
    throw InputError("trim", e.what());
  }
  try {
    shadow.validate();
  } catch (const InputError& e) {
    throw InputError("flow.shadow", e.what());
  }
  for (double a : curve_alpha_rad)
    if (!std::isfinite(a) || std::abs(a) > kPi) throw InputError("curves", "every alpha must lie within -180..180 deg");
  if (damping.enabled) {
    if (!(damping.options.vbar_ratio > 0.0) || !std::isfinite(damping.options.vbar_ratio))
      throw InputError("damping.vbar_ratio", "must be positive");
    if (!(damping.options.step_rad > 0.0 && damping.options.step_rad <= 5.0 * kDeg))
      throw InputError("damping.step_deg", "must lie in (0, 5]");
    if (damping.afterbody.kind == aero::AfterbodyModel::Kind::table && !damping.afterbody.table)
      throw InputError("damping.afterbody", "the table model needs its table");
  }

  std::set<std::string> seen;
  std::size_t total = 1;
  for (const auto& a : sweep) {
    if (!seen.insert(a.kind == SweepAxis::Kind::shape_parameter ? a.parameter : a.key).second)
      throw InputError(axis_field(a), "swept twice");
    if (a.values.empty()) throw InputError(axis_field(a), "empty range (no values)");
    for (double v : a.values)
      if (!std::isfinite(v)) throw InputError(axis_field(a), "every value must be finite");
    if (a.kind == SweepAxis::Kind::shape_parameter) {
      if (!preset) throw InputError(axis_field(a), "shape parameters can be swept only for a shape preset, not a mesh file");
      if (!parameter_of_key(*preset, a.parameter)) {
        std::string list;
        for (const auto& p : preset->parameters) list += (list.empty() ? "" : ", ") + sweep_key(p.name);
        throw InputError(axis_field(a), "shape '" + body.shape + "' has no parameter '" + a.parameter + "' (its parameters: " +
                         list + ")");
      }
    }
    total *= a.values.size();
    if (total > kMaxPoints) throw InputError("sweep", "more than " + std::to_string(kMaxPoints) + " points");
  }

  if (entry.enabled) {
    if (!(entry.mass_kg > 0.0) || !std::isfinite(entry.mass_kg)) throw InputError("entry.mass_kg", "must be positive");
    if (!(entry.entry_altitude_m > 20e3 && entry.entry_altitude_m <= 200e3))
      throw InputError("entry.altitude_km", "must lie in (20, 200] km");
    if (!(entry.end_altitude_m >= 0.0 && entry.end_altitude_m < entry.entry_altitude_m))
      throw InputError("entry.end_altitude_km", "must lie in [0, altitude_km)");
    if (!(std::isfinite(entry.inclination_rad) && std::abs(entry.inclination_rad) <= kPi))
      throw InputError("entry.inclination_deg", "must lie in [-180, 180]");
    if (entry.nose_radius_m && !(*entry.nose_radius_m > 0.0 && std::isfinite(*entry.nose_radius_m)))
      throw InputError("entry.nose_radius_m", "must be positive");
    if (entry.mach.empty()) throw InputError("entry.mach", "empty list");
    for (std::size_t i = 0; i < entry.mach.size(); ++i) {
      const double m = entry.mach[i];
      if (!(std::isfinite(m) && m > (aero.flow.cp_max_law == aero::CpMaxLaw::modified ? 1.0 : 0.0)))
        throw InputError("entry.mach", "every Mach number must be finite and above 1 (the modified law), got " + rounded_text(m));
      if (i > 0 && !(m > entry.mach[i - 1])) throw InputError("entry.mach", "must ascend strictly");
    }
    (void)dynamics::make_atmosphere(entry.atmosphere, "entry.atmosphere");
  }

  if (pitch.enabled) {
    if (!entry.enabled) throw InputError("pitch", "flies along each point's entry: needs [entry] (or set [pitch] enabled = false)");
    if (!damping.enabled)
      throw InputError("pitch", "needs each point's C_mq + C_malphadot: needs [damping] enabled (or set [pitch] enabled = false)");
    if (!(std::isfinite(pitch.amplitude0_deg) && std::abs(pitch.amplitude0_deg) <= 45.0))
      throw InputError("pitch.amplitude0_deg", "must lie in [-45, 45], got " + rounded_text(pitch.amplitude0_deg));
    if (pitch.Iy_kg_m2 && !(std::isfinite(*pitch.Iy_kg_m2) && *pitch.Iy_kg_m2 > 0.0))
      throw InputError("pitch.Iy_kg_m2", "must be positive, got " + rounded_text(*pitch.Iy_kg_m2));
    if (!(std::isfinite(pitch.control_period_s) && pitch.control_period_s > 0.0))
      throw InputError("pitch.control_period_s", "must be positive, got " + rounded_text(pitch.control_period_s));
    // The extrema are found between samples: 0.5 s still resolves the fastest Gemini-like
    // oscillation (omega_n about 3 rad/s, a period of 2 s) with four samples per period.
    if (!(std::isfinite(pitch.output_interval_s) && pitch.output_interval_s > 0.0 && pitch.output_interval_s <= 0.5))
      throw InputError("pitch.output_interval_s", "must lie in (0, 0.5], got " + rounded_text(pitch.output_interval_s));
    if (!(std::isfinite(pitch.fit_window_s) && pitch.fit_window_s > 0.0))
      throw InputError("pitch.fit_window_s", "must be positive, got " + rounded_text(pitch.fit_window_s));
    (void)dynamics::parse_control(pitch.control, "pitch.control");
  }

  // Every shape point must make a body: cheap (profiles only), and it fails before any work.
  if (preset) {
    std::vector<const SweepAxis*> shape_axes;
    std::vector<std::size_t> sizes;
    for (const auto& a : sweep)
      if (a.kind == SweepAxis::Kind::shape_parameter) shape_axes.push_back(&a), sizes.push_back(a.values.size());
    std::size_t n = 1;
    for (auto s : sizes) n *= s;
    for (std::size_t i = 0; i < n; ++i) {
      geometry::ShapeValues v;
      for (const auto& [name, value] : body.parameters) v[*parameter_of_key(*preset, name)] = value;
      const auto d = digits(i, sizes);
      std::string where;
      for (std::size_t k = 0; k < shape_axes.size(); ++k) {
        v[shape_axes[k]->parameter] = shape_axes[k]->values[d[k]];
        where += (where.empty() ? "" : ", ") + shape_axes[k]->key + " = " + rounded_text(shape_axes[k]->values[d[k]]);
      }
      try {
        (void)geometry::make_profile(body.shape, v);
      } catch (const InputError& e) {
        // The parameter's error as the case file's key ("shoulder_radius_m: ...").
        const std::string why = e.field().empty() ? e.what() : sweep_key(e.field()) + ": " + e.message();
        if (where.empty()) throw InputError("body", "no valid '" + body.shape + "' body: " + why);
        throw InputError("sweep", "at " + where + ": no valid '" + body.shape + "' body: " + why);
      }
    }
  }
}

// ---- trims for many references ------------------------------------------------------------------

std::vector<aero::TrimAnalysis> find_trims_at(const aero::NewtonianSolver& solver, double beta,
                                              const aero::FlowCondition& flow, const aero::PressureModel& model,
                                              std::span<const aero::Reference> refs, const aero::TrimOptions& o,
                                              std::size_t* attitudes_evaluated) {
  o.validate();
  flow.validate();
  for (const auto& r : refs) r.validate();
  // The scan of aero::find_trims, its geometry once for every reference.
  const std::vector<double> alpha = aero::trim_scan_alphas(o.alpha_min_rad, o.alpha_max_rad, o.scan_step_rad);
  const std::size_t n = alpha.size();
  std::vector<aero::Attitude> scan(n);
  for (std::size_t i = 0; i < n; ++i) scan[i] = {alpha[i], beta};
  const auto geo = solver.geometry(scan);
  std::atomic<std::size_t> evaluated{n};

  std::vector<aero::TrimAnalysis> out(refs.size());
  tbb::parallel_for(std::size_t(0), refs.size(), [&](std::size_t r) {
    const aero::AeroCase c{flow, model, refs[r]};
    std::vector<double> cm(n);
    for (std::size_t i = 0; i < n; ++i) cm[i] = aero::evaluate(geo[i], flow, model, refs[r]).total.Cm;
    std::size_t own = 0;
    out[r] = aero::trims_on_scan(solver, beta, c, o, alpha, cm, &own);
    evaluated += own;
  });
  if (attitudes_evaluated) *attitudes_evaluated = evaluated;
  return out;
}

// ---- the what-if ---------------------------------------------------------------------------------

namespace {

struct ShapePoint {
  geometry::ShapeValues values;          ///< the overrides (fixed and swept)
  std::vector<std::size_t> index;        ///< per shape axis
};

/// The entry's outcome and the aerodynamics it was flown with (the pitch study's path).
struct FlownEntry {
  EntryOutcome outcome;
  std::optional<dynamics::TabulatedAerodynamics> aero;
};

FlownEntry fly_entry(const WhatIfCase& c, const aero::NewtonianSolver& solver, const aero::Reference& ref,
                     double alpha_trim, const geometry::ShapeValues& shape, std::size_t& evaluated) {
  const EntryStudy& e = c.entry;
  const aero::AttitudeGeometry g = solver.geometry(aero::Attitude{alpha_trim, 0.0});
  ++evaluated;
  const bool by_mach = c.aero.flow.cp_max_law == aero::CpMaxLaw::modified || leeward_depends_on_mach(c.aero.model);
  std::vector<double> mach, B, LD;
  auto row = [&](const aero::FlowCondition& f) {
    const aero::AeroResult r = aero::evaluate(g, f, c.aero.model, ref);
    B.push_back(r.total.CD * ref.area_m2 / (2.0 * e.mass_kg));
    LD.push_back(-r.total.CL / r.total.CD);
  };
  if (by_mach) {
    for (double m : e.mach) {
      aero::FlowCondition f = c.aero.flow;
      f.mach = m;
      mach.push_back(m);
      row(f);
    }
  } else {
    mach.push_back(std::isfinite(c.aero.flow.mach) ? c.aero.flow.mach : 1e6);
    row(c.aero.flow);
  }
  EntryOutcome out;
  {
    const aero::AeroResult r = aero::evaluate(g, c.aero.flow, c.aero.model, ref);
    out.ballistic_coefficient_m2_kg = r.total.CD * ref.area_m2 / (2.0 * e.mass_kg);
    out.lift_up_L_over_D = -r.total.CL / r.total.CD;
  }
  for (std::size_t i = 0; i < B.size(); ++i)
    if (!(std::isfinite(B[i]) && B[i] > 0.0 && std::abs(LD[i]) <= 5.0))
      throw InputError("entry", "the trimmed drag at M " + rounded_text(mach[i]) + " gives no usable ballistic coefficient");
  const dynamics::TabulatedAerodynamics aero(mach, B, LD);
  const auto atm = dynamics::make_atmosphere(e.atmosphere, "entry.atmosphere");
  dynamics::EntryOptions o;
  o.atmosphere = atm.get();
  o.inclination_rad = e.inclination_rad;
  o.end_altitude_m = e.end_altitude_m;
  o.output_interval_s = 0.0;
  o.heating = e.heating;
  if (e.nose_radius_m) {
    o.nose_radius_m = *e.nose_radius_m;
  } else if (!c.body.shape.empty()) {
    if (const auto it = shape.find("nose-radius"); it != shape.end()) {
      o.nose_radius_m = it->second;
    } else {
      for (const auto& p : geometry::shape_preset(c.body.shape).parameters)
        if (p.name == "nose-radius") o.nose_radius_m = p.default_value;
    }
  }
  const dynamics::EntryResult r = dynamics::simulate_entry(dynamics::gemini_xii_entry_state(e.entry_altitude_m), aero, o);
  out.reached_end = r.reached_end_altitude;
  out.max_deceleration_g = r.max_deceleration.drag_deceleration_m_s2 / dynamics::kStandardGravity_m_s2;
  out.max_load_factor_g = r.max_deceleration.load_factor_g;
  out.t_max_deceleration_s = r.max_deceleration.time_s;
  out.max_q_Pa = r.max_q.dynamic_pressure_Pa;
  out.t_max_q_s = r.max_q.time_s;
  out.altitude_max_q_m = r.max_q.altitude_m;
  out.max_heat_flux_W_m2 = r.max_heat_flux.heat_flux_W_m2;
  out.heat_load_J_m2 = r.final.heat_load_J_m2;
  out.duration_s = r.final.time_s - r.history.front().time_s;
  out.range_earth_m = r.final.range_earth_m;
  return {out, aero};
}

double pitch_amplitude_max_after(const dynamics::PitchAnalysis& an, double t_max_q_s) {
  double m = std::max(an.amplitude_at_max_q_rad, an.amplitude_at_end_rad);
  for (const dynamics::AmplitudePoint& e : an.envelope)
    if (e.time_s >= t_max_q_s) m = std::max(m, e.amplitude_rad);
  return m;
}

void set_nan(WhatIfPoint& p) {
  p.alpha_trim_rad = p.CL = p.CD = p.L_over_D = kNaN;
  p.Cm_alpha = p.CL_alpha = p.Cm_alpha_error = p.x_cp_minus_cg_m = kNaN;
  p.Cmq_cV = p.Cmalphadot_cV = kNaN;
}

}  // namespace

WhatIfResult run_whatif(const WhatIfCase& c, const WhatIfProgress& progress) {
  c.validate();
  WhatIfResult res;
  res.axes = ordered_axes(c.sweep);
  res.curve_alpha_rad = c.curve_alpha_rad;

  std::vector<std::size_t> shape_sizes, cg_sizes;
  std::vector<const SweepAxis*> shape_axes, cg_axes;
  for (const auto& a : res.axes) {
    if (a.kind == SweepAxis::Kind::shape_parameter) shape_axes.push_back(&a), shape_sizes.push_back(a.values.size());
    else cg_axes.push_back(&a), cg_sizes.push_back(a.values.size());
  }
  std::size_t n_shape = 1, n_cg = 1;
  for (auto s : shape_sizes) n_shape *= s;
  for (auto s : cg_sizes) n_cg *= s;

  // The CG of every CG point (the same for every shape point).
  std::vector<aero::Reference> refs(n_cg, c.aero.ref);
  std::vector<std::vector<std::size_t>> cg_index(n_cg);
  for (std::size_t j = 0; j < n_cg; ++j) {
    cg_index[j] = digits(j, cg_sizes);
    for (std::size_t k = 0; k < cg_axes.size(); ++k) {
      const double v = cg_axes[k]->values[cg_index[j][k]];
      if (cg_axes[k]->kind == SweepAxis::Kind::cg_x) refs[j].point_B.x() = v;
      else refs[j].point_B.z() = v;
    }
  }

  std::vector<ShapePoint> shapes(n_shape);
  const geometry::ShapePreset* preset = c.body.shape.empty() ? nullptr : &geometry::shape_preset(c.body.shape);
  for (std::size_t i = 0; i < n_shape; ++i) {
    shapes[i].index = digits(i, shape_sizes);
    if (preset)
      for (const auto& [name, value] : c.body.parameters) shapes[i].values[*parameter_of_key(*preset, name)] = value;
    for (std::size_t k = 0; k < shape_axes.size(); ++k)
      shapes[i].values[shape_axes[k]->parameter] = shape_axes[k]->values[shapes[i].index[k]];
  }

  // A mesh file is read once (it is the only shape point).
  std::optional<geometry::Mesh> file_mesh;
  if (!preset) file_mesh = geometry::read_mesh(c.body.mesh_file, c.body.read);

  res.points.resize(n_shape * n_cg);
  res.triangles.assign(n_shape, 0);
  res.meshes_built = n_shape;
  std::atomic<std::size_t> done{0}, evaluated{0};
  const std::size_t total = res.points.size();
  std::vector<aero::Attitude> curve_atts;
  for (double a : c.curve_alpha_rad) curve_atts.push_back({a, 0.0});
  const std::array<aero::FlowCondition, 1> flows = {c.aero.flow};

  tbb::parallel_for(std::size_t(0), n_shape, std::size_t(1), [&](std::size_t s) {
    const geometry::Mesh mesh = preset ? geometry::generate_shape(c.body.shape, shapes[s].values, c.body.resolution) : *file_mesh;
    res.triangles[s] = mesh.triangles.size();
    const aero::NewtonianSolver solver(mesh, c.shadow);
    std::size_t scan_count = 0;
    const auto trims = find_trims_at(solver, 0.0, c.aero.flow, c.aero.model, refs, c.trim, &scan_count);
    evaluated += scan_count;
    std::vector<aero::AeroResult> curves;
    if (!curve_atts.empty()) {
      curves = aero::sweep(solver, curve_atts, flows, c.aero.model, refs);
      evaluated += curve_atts.size();
    }
    tbb::parallel_for(std::size_t(0), n_cg, std::size_t(1), [&](std::size_t j) {
      WhatIfPoint& p = res.points[s * n_cg + j];
      p.index = shapes[s].index;
      p.index.insert(p.index.end(), cg_index[j].begin(), cg_index[j].end());
      if (preset) p.shape = shapes[s].values;
      p.cg_B = refs[j].point_B;
      set_nan(p);
      p.Cm_curve.resize(curve_atts.size());
      for (std::size_t a = 0; a < curve_atts.size(); ++a) p.Cm_curve[a] = curves[a * n_cg + j].total.Cm;

      const aero::TrimAnalysis& A = trims[j];
      p.trims_found = A.trims.size();
      std::optional<std::size_t> pick = A.primary;
      if (!pick) {
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < A.trims.size(); ++i)
          if (std::abs(A.trims[i].alpha_rad) < best) best = std::abs(A.trims[i].alpha_rad), pick = i;
      }
      std::size_t own = 0;
      if (pick) {
        const aero::TrimPoint& t = A.trims[*pick];
        p.trimmed = true;
        p.stable = t.stable;
        p.alpha_trim_rad = t.alpha_rad;
        p.CL = t.result.total.CL;
        p.CD = t.result.total.CD;
        p.L_over_D = t.result.total.L_over_D;
        p.Cm_alpha = t.derivatives.Cm_alpha;
        p.CL_alpha = t.derivatives.CL_alpha;
        p.Cm_alpha_error = t.derivatives.Cm_alpha_error;
        p.x_cp_minus_cg_m = t.x_cp_minus_ref_m;
        const aero::AeroCase here{c.aero.flow, c.aero.model, refs[j]};
        if (c.damping.enabled) {
          // The split body takes the CG from each call's reference (here refs[j]); it is built
          // per point only so that the parallel points share no lazily built state.
          std::optional<aero::SplitBody> body;
          try {
            body.emplace(mesh, c.shadow);
          } catch (const InputError& e) {
            throw InputError("damping", std::string(e.what()) + " (or set [damping] enabled = false)");
          }
          const aero::DampingDerivatives d = aero::damping_derivatives(*body, t.alpha_rad, here, c.damping.afterbody,
                                                                       c.damping.options);
          p.Cmq_cV = d.Cmq_cV;
          p.Cmalphadot_cV = d.Cmalphadot_cV;
        }
        if (c.entry.enabled && t.stable) {
          FlownEntry flown = fly_entry(c, solver, refs[j], t.alpha_rad, shapes[s].values, own);
          p.entry = flown.outcome;
          if (c.pitch.enabled && flown.outcome.reached_end && std::isfinite(p.Cmq_plus_Cmalphadot_cV()))
            p.pitch = fly_point_pitch(c.pitch, c.entry, refs[j], *flown.aero, pitch_derivatives(p));
        }
      }
      evaluated += own;
      const std::size_t k = ++done;
      if (progress) progress(k, total);
    });
  });
  res.attitudes_evaluated = evaluated;
  return res;
}

// ---- the pitch motion along a point's entry ------------------------------------------------------

dynamics::PitchDerivatives pitch_derivatives(const WhatIfPoint& p) {
  dynamics::PitchDerivatives d;
  d.alpha_trim_rad = p.alpha_trim_rad;
  d.Cm_alpha = p.Cm_alpha;
  d.CL_alpha = p.CL_alpha;
  d.Cmq_cV = p.Cmq_plus_Cmalphadot_cV();
  d.Cmalphadot_cV = 0.0;
  d.Cm_thetaddot = 0.0;
  return d;
}

PitchOutcome fly_point_pitch(const PitchStudy& s, const EntryStudy& e, const aero::Reference& ref,
                             const dynamics::EntryAerodynamics& path_aero, const dynamics::PitchDerivatives& d,
                             dynamics::PitchRun* run_out, dynamics::PitchAnalysis* analysis_out) {
  // The flow of dynamics::fly_gemini_xii_pitch's linear model (capsule pitch), along this
  // point's own path: the same entry options, state, path sampling and analysis.
  dynamics::PitchVehicle vehicle;
  vehicle.mass_kg = e.mass_kg;
  vehicle.ref_area_m2 = ref.area_m2;
  vehicle.ref_length_m = ref.length_m;
  vehicle.Iy_kg_m2 = s.inertia_kg_m2(e.mass_kg, ref.length_m);
  vehicle.validate();
  dynamics::ControlLaw control = dynamics::parse_control(s.control, "pitch.control");
  control.period_s = s.control_period_s;
  const auto atm = dynamics::make_atmosphere(e.atmosphere, "entry.atmosphere");
  dynamics::EntryOptions o;
  o.atmosphere = atm.get();
  o.inclination_rad = e.inclination_rad;
  o.end_altitude_m = e.end_altitude_m;
  dynamics::BankProgram lift_up;  // bank 0 throughout, as the point's entry flies
  lift_up.roll_start_s = std::numeric_limits<double>::infinity();
  const dynamics::EntryResult path =
      dynamics::entry_trajectory(dynamics::gemini_xii_entry_state(e.entry_altitude_m), path_aero, lift_up, o);
  dynamics::PitchOptions po;
  po.output_interval_s = s.output_interval_s;
  const double A0 = s.amplitude0_deg * kDeg;
  dynamics::PitchRun run = dynamics::simulate_linear_pitch(dynamics::FlightPath::from_entry(path), vehicle,
                                                           [d](double) { return d; }, A0, control, po);
  dynamics::PitchAnalysis an = dynamics::analyse_pitch(run, A0, s.fit_window_s, {});
  const dynamics::PitchSample& mq = run.history[an.max_q_index];
  PitchOutcome out;
  out.omega_n_at_max_q_rad_s = mq.omega_n_rad_s;
  out.zeta_at_max_q = mq.zeta;
  out.alpha_amplitude_at_max_q_rad = an.amplitude_at_max_q_rad;
  out.alpha_amplitude_at_end_rad = an.amplitude_at_end_rad;
  out.alpha_amplitude_max_after_max_q_rad = pitch_amplitude_max_after(an, mq.time_s);
  out.equivalent_zeta_after_max_q = an.fit ? an.fit->zeta_eq : kNaN;
  out.divergent = an.divergent;
  out.thruster_on_time_s = control.kind == dynamics::ControlLaw::Kind::pd ? kNaN : run.thruster_on_time_s;
  out.thruster_angular_impulse_Nms = run.thruster_angular_impulse_Nms;
  if (run_out) *run_out = std::move(run);
  if (analysis_out) *analysis_out = std::move(an);
  return out;
}

double trim_slope(const WhatIfResult& r, std::size_t axis) {
  if (axis >= r.axes.size()) return kNaN;
  // Lines along `axis`: the points sharing every other index.
  std::map<std::vector<std::size_t>, std::vector<std::pair<double, double>>> lines;
  for (const auto& p : r.points) {
    if (!(p.trimmed && p.stable)) continue;
    std::vector<std::size_t> key = p.index;
    key.erase(key.begin() + static_cast<std::ptrdiff_t>(axis));
    lines[key].push_back({r.axes[axis].values[p.index[axis]], p.alpha_trim_rad});
  }
  double sxy = 0.0, sxx = 0.0;
  for (const auto& [key, pts] : lines) {
    if (pts.size() < 2) continue;
    double mx = 0.0, my = 0.0;
    for (const auto& [x, y] : pts) mx += x, my += y;
    mx /= static_cast<double>(pts.size());
    my /= static_cast<double>(pts.size());
    for (const auto& [x, y] : pts) sxy += (x - mx) * (y - my), sxx += (x - mx) * (x - mx);
  }
  return sxx > 0.0 ? sxy / sxx : kNaN;
}

// ---- the deorbit ---------------------------------------------------------------------------------

DeorbitStudy::DeorbitStudy()
    : orbit(dynamics::orbit_from_apsides(aero::GeminiCase::apogee_height_m, aero::GeminiCase::perigee_height_m)) {}

void DeorbitStudy::validate() const {
  if (dv_m_s.empty()) throw InputError("deorbit.dv_mps", "empty list");
  if (phi_rad.empty()) throw InputError("deorbit.phi_deg", "empty list");
  for (double v : dv_m_s)
    if (!(std::isfinite(v) && v > 0.0)) throw InputError("deorbit.dv_mps", "every dV must be a positive speed, got " + rounded_text(v));
  for (const auto& p : phi_rad)
    if (p && !(std::isfinite(*p) && std::abs(*p) < kPi / 2))
      throw InputError("deorbit.phi_deg", "every phi must lie within (-90, 90) deg, got " + rounded_text(*p / kDeg));
  if (!(std::isfinite(interface_altitude_m) && interface_altitude_m >= 0.0 && interface_altitude_m < orbit.height_m))
    throw InputError("deorbit.interface_altitude_km", "must lie between the ground and the orbit");
  if (!(std::isfinite(inclination_rad) && std::abs(inclination_rad) <= kPi))
    throw InputError("deorbit.inclination_deg", "must lie in [-180, 180]");
}

std::vector<DeorbitPoint> run_deorbit_study(const DeorbitStudy& s) {
  s.validate();
  std::vector<DeorbitPoint> out;
  for (double dv : s.dv_m_s) {
    const auto phi_opt = dynamics::optimal_phi_rad(s.orbit, dv);
    const auto phi_lim = dynamics::phi_limit_rad(s.orbit, dv);
    for (const auto& phi : s.phi_rad) {
      DeorbitPoint p;
      p.dv_m_s = dv;
      p.optimal = !phi;
      p.k = dynamics::euler_hill_k(s.orbit, dv);
      p.phi_opt_rad = phi_opt ? *phi_opt : kNaN;
      p.phi_limit_rad = phi_lim ? *phi_lim : kNaN;
      p.phi_rad = phi ? *phi : p.phi_opt_rad;
      p.kepler_T_s = p.kepler_range_m = kNaN;
      p.t_interface_s = p.range_interface_m = p.V_interface_m_s = p.gamma_interface_rad = kNaN;
      p.V_rel_interface_m_s = p.gamma_rel_interface_rad = kNaN;
      if (std::isfinite(p.phi_rad)) {
        const dynamics::RetroBurn burn{dv, p.phi_rad};
        p.euler_hill = dynamics::euler_hill_arrival(s.orbit, burn);
        const dynamics::KeplerArc arc = dynamics::kepler_after_burn(s.orbit, burn);
        if (const auto g = arc.at_altitude(0.0)) {
          p.kepler_reaches_ground = true;
          p.kepler_T_s = g->time_s;
          p.kepler_range_m = g->range_m;
        }
        if (const auto q = arc.at_altitude(s.interface_altitude_m)) {
          p.reaches_interface = true;
          p.t_interface_s = q->time_s;
          p.range_interface_m = q->range_m;
          p.V_interface_m_s = q->speed_m_s;
          p.gamma_interface_rad = q->flight_path_rad;
          const auto rel = dynamics::relative_velocity(q->radius_m, q->speed_m_s, q->flight_path_rad, s.inclination_rad,
                                                       s.orbit.planet);
          p.V_rel_interface_m_s = rel.speed_m_s;
          p.gamma_rel_interface_rad = rel.flight_path_rad;
        }
      }
      if (!p.euler_hill.reaches_ground) {
        p.euler_hill.T_s = p.euler_hill.range_m = p.euler_hill.y_T_m = p.euler_hill.nT_rad = kNaN;
      }
      out.push_back(p);
    }
  }
  return out;
}

}  // namespace capsule::studies
