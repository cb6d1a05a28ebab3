#include "cli.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <utility>

#include <fmt/core.h>
#include <tbb/global_control.h>

#include "capsule/common/angles.hpp"
#include "capsule/common/budget.hpp"
#include "capsule/common/error.hpp"
#include "capsule/geometry/mesh_check.hpp"
#include "capsule/geometry/mesh_io.hpp"
#include "capsule/studies/case.hpp"
#include "capsule/studies/json.hpp"
#include "capsule/studies/stability_json.hpp"

namespace capsule::cli {

void ShapeOptions::add_to(CLI::App& cmd) {
  for (const auto& name : geometry::all_shape_parameter_names()) {
    std::string unit = name.size() > 4 && name.ends_with("-deg") ? "deg" : "m";
    cmd.add_option("--" + name, values[name], "shape parameter (" + unit + "); see 'capsule mesh shapes'")
        ->group("Shape parameters");
  }
  auto* seg = cmd.add_option("--segments", segments, "azimuthal segments (default 180)")
                  ->check(CLI::Range(3, 1'000'000))
                  ->group("Resolution");
  auto* edge = cmd.add_option("--max-edge", max_edge_m, "bound on every triangle edge, m")->group("Resolution");
  seg->excludes(edge);
}

geometry::ShapeValues ShapeOptions::overrides_for(const std::string& preset) const {
  const geometry::ShapePreset& p = geometry::shape_preset(preset);
  geometry::ShapeValues out;
  for (const auto& [name, value] : values) {
    if (!value) continue;
    bool known = false;
    for (const auto& param : p.parameters) known = known || param.name == name;
    if (!known) {
      std::string list;
      for (const auto& param : p.parameters) list += (list.empty() ? "--" : ", --") + param.name;
      throw UsageError("--" + name + " does not apply to shape '" + preset + "' (its parameters: " + list + ")");
    }
    out[name] = *value;
  }
  return out;
}

geometry::Resolution ShapeOptions::resolution() const {
  geometry::Resolution r;
  if (segments) r.azimuthal_segments = *segments;
  // Given, it is a length: 0 is not "the default" (Resolution's own 0 means "by segments").
  if (max_edge_m && !(std::isfinite(*max_edge_m) && *max_edge_m > 0))
    throw InputError("max_edge", "must be a positive length in metres (got " + number_text(*max_edge_m) + ")");
  if (max_edge_m) r.max_edge_m = *max_edge_m;
  return r;
}

nlohmann::json parts_json(const geometry::Mesh& mesh) { return studies::parts_json(mesh); }

nlohmann::json vector_json(const Eigen::Vector3d& v) { return studies::vector_json(v); }

nlohmann::json matrix_json(const Eigen::Matrix3d& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) j.push_back(nlohmann::json::array({m(i, 0), m(i, 1), m(i, 2)}));
  return j;
}

namespace {
std::unique_ptr<tbb::global_control>& thread_limit() {
  static std::unique_ptr<tbb::global_control> limit;
  return limit;
}
bool& parallel_command() {
  static bool running = false;
  return running;
}
}  // namespace

void add_threads_option(CLI::App& cmd) {
  cmd.preparse_callback([](std::size_t) { parallel_command() = true; });
  cmd.add_option_function<int>(
         "--threads",
         [](const int& n) {
           if (!(n >= 1 && n <= 4096)) throw InputError(fmt::format("--threads: must lie in [1, 4096], got {}", n));
           thread_limit() = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                                  static_cast<std::size_t>(n));
         },
         "worker threads of the parallel loops (default: all cores)");
}

int active_threads() {
  return static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

namespace {
std::vector<std::string>& warnings() {
  static std::vector<std::string> w;
  return w;
}
}  // namespace

void refuse_empty_and_nan_values(CLI::App& app) {
  for (CLI::Option* o : app.get_options([](const CLI::Option* o) { return o->get_expected_min() > 0; })) {
    const std::string name = o->get_name();
    // An impossible value is invalid input (exit 3), as the flags' own checks report it.
    o->check(CLI::Validator(
        [name](std::string& text) -> std::string {
          if (text.empty()) throw InputError(name + ": an empty value");
          const std::optional<double> x = number_from_text(text);
          if (x && std::isnan(*x)) throw InputError(name + ": NaN is not a value ('" + text + "')");
          return "";
        },
        "", "value"));
  }
  for (CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) refuse_empty_and_nan_values(*sub);
}

void add_budget_options(CLI::App& app) {
  for (BudgetKind kind : {BudgetKind::rows, BudgetKind::files, BudgetKind::samples, BudgetKind::points}) {
    const std::string name(to_string(kind));
    app.add_option_function<double>(
           "--max-" + name,
           [kind, name](double v) {
             if (!(std::isfinite(v) && v > 0)) throw InputError("max_" + name, "must be a positive number, got " + number_text(v));
             run_budget()[kind] = v;
           },
           fmt::format("raise (or lower) the run's limit on {} (default {:g}; README, Limits)", name, RunBudget{}[kind]))
        ->type_name("N")
        ->group("Run budget");
  }
}

void EntryAltitudes::add_to(CLI::App& cmd, const std::string& entry_description, const std::string& end_description) {
  cmd.add_option("--entry-altitude-km", entry_km, entry_description)->capture_default_str();
  cmd.add_option("--end-altitude-km", end_km, end_description)->capture_default_str();
}

void add_json_flag(CLI::App& cmd, bool& json, const std::string& description) {
  cmd.add_flag("--json", json, description);
}

void warn(const std::string& message) {
  if (std::find(warnings().begin(), warnings().end(), message) != warnings().end()) return;
  warnings().push_back(message);
  std::cerr << "warning: " << message << "\n";
}

void print_json(const nlohmann::json& j) {
  nlohmann::json k = j;
  if (parallel_command() && k.is_object() && !k.contains("threads")) k["threads"] = active_threads();
  if (!warnings().empty() && k.is_object() && !k.contains("warnings")) k["warnings"] = warnings();
  std::cout << k.dump(2) << std::endl;
}

}  // namespace capsule::cli

// ---- aerodynamic inputs ---------------------------------------------------------------

namespace capsule::cli {

void AeroOptions::add_to(CLI::App& cmd) {
  add_threads_option(cmd);  // every command on a body runs the panel method's parallel loops
  cmd.add_option("mesh", mesh_file, "mesh file (or --shape)");
  cmd.add_option("--shape", shape, "parametric shape preset instead of a mesh file (see 'capsule mesh shapes')");
  cmd.add_option("--units", units, "unit of the mesh file's coordinates: m, cm, mm, in, ft")->capture_default_str();
  shape_options.add_to(cmd);
  cmd.add_option("--case", case_name, "named case for the reference quantities, CG and flow: gemini");
  cmd.add_option("--mach", mach, "free-stream Mach number (inf allowed)");
  cmd.add_option("--gamma", gamma, "ratio of specific heats (default 1.4)");
  cmd.add_option("--cp-max", cp_max, "Cp_max law: newtonian, modified (default) or a number");
  cmd.add_option("--cg", cg, "moment reference point X,Y,Z in metres, body axes (default: the nose)");
  cmd.add_option("--ref-area", ref_area_m2, "reference area, m^2");
  cmd.add_option("--ref-length", ref_length_m, "reference length, m");
  cmd.add_option("--shadow", shadow, "shadowing: centroid or subsample:K")->capture_default_str();
  cmd.add_option("--leeward", leeward, "Cp on leeward and shadowed surface: zero, vacuum or base:CP")
      ->capture_default_str();
}

geometry::Mesh AeroOptions::mesh() const {
  if (mesh_file.empty() == shape.empty()) throw UsageError("give either a mesh file or --shape SHAPE (exactly one)");
  geometry::Mesh m;
  if (!shape.empty()) {
    m = geometry::generate_shape(shape, shape_options.overrides_for(shape), shape_options.resolution());
  } else {
    for (const auto& [name, value] : shape_options.values)
      if (value) throw UsageError("--" + name + " only applies with --shape");
    if (shape_options.segments || shape_options.max_edge_m) throw UsageError("--segments/--max-edge only apply with --shape");
    geometry::ReadOptions ro;
    ro.units = capsule::parse_length_unit(units);
    m = geometry::read_mesh(mesh_file, ro);
  }
  for (const std::string& w : geometry::surface_warnings(m)) warn(body_name() + ": " + w);
  bounds_ = geometry::bounds(m);
  warn_if_reference_outside();
  return m;
}

void AeroOptions::warn_if_reference_outside() const {
  if (!bounds_ || !reference_point_) return;
  if (const auto w = geometry::outside_body_warning(*bounds_, *reference_point_, "moment reference (--cg)")) warn(*w);
}

std::string AeroOptions::body_name() const { return shape.empty() ? mesh_file : shape; }

bool AeroOptions::moments_about_nose() const { return !cg && case_name.empty(); }

aero::AeroCase AeroOptions::aero_case() const {
  aero::AeroCase c;
  if (!case_name.empty()) c = aero::case_preset(case_name);
  if (mach) c.flow.mach = *mach;
  else if (case_name.empty() && mach_required) throw UsageError("--mach is required (or a --case)");
  if (gamma) c.flow.gamma = *gamma;
  if (cp_max) c.flow = aero::with_cp_max_law(c.flow, *cp_max);
  c.flow.validate();
  if (ref_area_m2) c.ref.area_m2 = *ref_area_m2;
  if (ref_length_m) c.ref.length_m = *ref_length_m;
  if (cg) c.ref.point_B = parse_vector3(*cg, "--cg");
  if (reference_required && case_name.empty() && (!ref_area_m2 || !ref_length_m))
    throw UsageError("--ref-area and --ref-length are required (or a --case): reference quantities are never guessed");
  if (reference_required) c.ref.validate();
  c.model = aero::PressureModel::uniform(aero::parse_leeward_law(leeward));
  if (!moments_about_nose()) {
    reference_point_ = c.ref.point_B;
    warn_if_reference_outside();
  }
  return c;
}

aero::ShadowOptions AeroOptions::shadow_options() const { return aero::parse_shadow_options(shadow); }

std::vector<double> parse_number_list(const std::string& text, const std::string& flag, const std::string& unit) {
  try {
    return studies::parse_number_list(text, "list", unit);
  } catch (const InputError& e) {
    throw InputError(flag + ": " + e.message());
  }
}

Diameter rate_diameter(const std::optional<double>& given_m, const geometry::Mesh& mesh) {
  if (given_m) {
    if (!(std::isfinite(*given_m) && *given_m > 0))
      throw InputError(fmt::format("--diameter: must be a positive length in metres, got {}", *given_m));
  }
  // The one kernel, shared with the Python module (studies/stability_json.hpp).
  studies::RateDiameter d = studies::rate_diameter(given_m, mesh, "--diameter");
  return {d.m, std::move(d.source)};
}

}  // namespace capsule::cli
