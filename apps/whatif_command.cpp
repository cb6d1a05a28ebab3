// capsule whatif CASE.toml [-o DIR] [--json]: shape and CG what-if sweeps and the deorbit's dV and
// phi variations (issue 8; docs/whatif.md has the case file's schema). The library
// (capsule/studies/whatif.hpp) computes; this file reads the case, writes the CSV, the JSON and
// the gnuplot figures.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <toml++/toml.h>

#include "capsule/common/angles.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/common/atomic_file.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/units.hpp"
#include "capsule/studies/whatif.hpp"
#include "capsule/common/source_identity.hpp"
#include "capsule/version.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "plot.hpp"

namespace capsule::cli {
namespace {

namespace fs = std::filesystem;
using studies::SweepAxis;
constexpr double km = 1e3;

nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

// ---- reading the case file ---------------------------------------------------------------------

/// The case file's reader: every complaint names the file and, where the node exists, its line
/// (toml++'s source positions).
class CaseReader {
 public:
  explicit CaseReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const toml::source_region& where, const std::string& what) const {
    if (where.begin.line > 0) throw InputError(fmt::format("{}:{}: {}", file_, where.begin.line, what));
    throw InputError(file_ + ": " + what);
  }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(file_ + ": " + what); }
  const std::string& file() const { return file_; }

  /// Every key of `t` must be one of `known`.
  void check_keys(const toml::table& t, const std::string& section, const std::vector<std::string>& known) const {
    for (const auto& [k, v] : t) {
      if (std::find(known.begin(), known.end(), std::string(k.str())) != known.end()) continue;
      std::string list;
      for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
      const toml::source_region& where = k.source().begin.line > 0 ? k.source() : v.source();
      fail(where, fmt::format("unknown key '{}' in {} (known: {})", k.str(), section, list));
    }
  }

  const toml::table* table(const toml::table& parent, const std::string& key, const std::string& section) const {
    const toml::node* n = parent.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(n->source(), fmt::format("{}{}: must be a table", section, key));
    return n->as_table();
  }

  double number(const toml::node& n, const std::string& what) const {
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    if (const auto* f = n.as_floating_point()) {
      if (!std::isfinite(f->get())) fail(n.source(), what + ": must be a finite number");
      return f->get();
    }
    fail(n.source(), what + ": must be a number");
  }
  std::optional<double> number(const toml::table& t, const std::string& key, const std::string& section) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    return number(*n, section.empty() ? key : section + " " + key);
  }
  std::optional<std::string> string(const toml::table& t, const std::string& key, const std::string& section) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) fail(n->source(), (section.empty() ? key : section + " " + key) + ": must be a string");
    return n->as_string()->get();
  }
  std::optional<bool> boolean(const toml::table& t, const std::string& key, const std::string& section) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_boolean()) fail(n->source(), section + " " + key + ": must be true or false");
    return n->as_boolean()->get();
  }
  std::optional<int> integer(const toml::table& t, const std::string& key, const std::string& section) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_integer()) fail(n->source(), section + " " + key + ": must be an integer");
    const auto v = n->as_integer()->get();
    if (v < 1 || v > 100'000'000) fail(n->source(), section + " " + key + ": out of range");
    return static_cast<int>(v);
  }

  /// A list: a single number, a range { start, stop, step } (stop included when it falls on the
  /// grid) or { start, stop, count } (count values, ends included), or an array of numbers and
  /// ranges.
  std::vector<double> range(const toml::node& n, const std::string& what) const {
    std::vector<double> v;
    if (const auto* a = n.as_array()) {
      for (const auto& e : *a) {
        if (e.is_table()) {
          const auto part = range(e, what);
          v.insert(v.end(), part.begin(), part.end());
        } else {
          v.push_back(number(e, what));
        }
      }
      if (v.empty()) fail(n.source(), what + ": empty range (no values)");
      return v;
    }
    if (const auto* t = n.as_table()) {
      check_keys(*t, what, {"start", "stop", "step", "count"});
      const auto start = number(*t, "start", what), stop = number(*t, "stop", what);
      const auto step = number(*t, "step", what);
      const toml::node* count_node = t->get("count");
      if (!start || !stop) fail(n.source(), what + ": a range needs start and stop");
      if (step.has_value() == (count_node != nullptr)) fail(n.source(), what + ": a range needs either step or count");
      if (count_node) {
        if (!count_node->is_integer()) fail(count_node->source(), what + ": count must be an integer");
        const auto c = count_node->as_integer()->get();
        if (c < 1) fail(count_node->source(), what + ": empty range (count " + std::to_string(c) + ")");
        if (c > 1'000'000) fail(count_node->source(), what + ": more than a million values");
        if (c == 1) {
          if (*start != *stop) fail(n.source(), what + ": count 1 needs start = stop");
          return {*start};
        }
        for (std::int64_t i = 0; i < c; ++i) v.push_back(*start + (*stop - *start) * static_cast<double>(i) / static_cast<double>(c - 1));
        return v;
      }
      if (*step == 0.0) fail(n.source(), what + ": the step must not be zero");
      if ((*stop - *start) * *step < 0.0)
        fail(n.source(), fmt::format("{}: empty range (start {:g} to stop {:g} with step {:g})", what, *start, *stop, *step));
      const double count = std::floor((*stop - *start) / *step + 1e-9);
      if (count > 1e6) fail(n.source(), what + ": more than a million values");
      for (int i = 0; i <= static_cast<int>(count); ++i) v.push_back(*start + i * *step);
      return v;
    }
    return {number(n, what)};
  }

 private:
  std::string file_;
};

struct ParsedCase {
  std::string title;
  std::string case_name;
  bool aero = false;                 ///< a [body]: the shape/CG what-if runs
  studies::WhatIfCase whatif;
  std::string afterbody_text = "newtonian";
  std::string cp_max_text, leeward_text = "zero", shadow_text = "centroid";
  std::optional<studies::DeorbitStudy> deorbit;
  std::vector<std::string> phi_text;  ///< as given ("optimal" or the number)
  nlohmann::json echo;               ///< the effective case, for whatif.json
};

std::string known_list(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

ParsedCase read_case(const fs::path& path) {
  const CaseReader R(path.string());
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) R.fail("no such case file (or not a regular file)");
  toml::table root;
  try {
    root = toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    R.fail(e.source(), std::string("TOML syntax error: ") + std::string(e.description()));
  }
  R.check_keys(root, "the case file's top level",
               {"title", "case", "body", "reference", "flow", "trim", "damping", "curves", "entry", "sweep", "deorbit"});
  ParsedCase pc;
  studies::WhatIfCase& c = pc.whatif;
  if (auto t = R.string(root, "title", "")) pc.title = *t;
  c.title = pc.title;
  const fs::path base = path.has_parent_path() ? path.parent_path() : fs::path(".");

  // The named case.
  if (auto name = R.string(root, "case", "")) {
    try {
      c.aero = aero::case_preset(*name);
    } catch (const InputError&) {
      R.fail(root.get("case")->source(),
             "case: unknown case '" + *name + "' (known: " + known_list(aero::case_names()) + ")");
    }
    pc.case_name = *name;
  }
  const bool named = !pc.case_name.empty();

  // [body]
  const toml::table* body = R.table(root, "body", "");
  const toml::table* sweep = R.table(root, "sweep", "");
  pc.aero = body != nullptr;
  if (!body && sweep) R.fail(root.get("sweep")->source(), "[sweep] needs a [body] (shape = \"PRESET\" or mesh = \"FILE\")");
  const geometry::ShapePreset* preset = nullptr;
  if (body) {
    R.check_keys(*body, "[body]", {"shape", "mesh", "units", "segments", "max_edge_m", "parameters"});
    const auto shape = R.string(*body, "shape", "[body]");
    const auto mesh = R.string(*body, "mesh", "[body]");
    if (shape.has_value() == mesh.has_value())
      R.fail(body->source(), "[body]: give either shape = \"PRESET\" or mesh = \"FILE\" (exactly one)");
    if (shape) {
      try {
        preset = &geometry::shape_preset(*shape);
      } catch (const InputError&) {
        std::vector<std::string> names;
        for (const auto& p : geometry::shape_presets()) names.push_back(p.name);
        R.fail(body->get("shape")->source(), "[body] shape: unknown shape '" + *shape + "' (known: " + known_list(names) + ")");
      }
      c.body.shape = *shape;
      if (body->get("units")) R.fail(body->get("units")->source(), "[body] units: applies only to a mesh file");
    } else {
      const fs::path m = fs::path(*mesh).is_absolute() ? fs::path(*mesh) : base / *mesh;
      if (!fs::is_regular_file(m, ec))
        R.fail(body->get("mesh")->source(), "[body] mesh: no such mesh file '" + m.string() + "'");
      c.body.mesh_file = m;
      if (auto u = R.string(*body, "units", "[body]")) {
        try {
          c.body.read.units = capsule::parse_length_unit(*u, "[body] units");
        } catch (const InputError& e) {
          R.fail(body->get("units")->source(), e.what());
        }
      }
      for (const char* k : {"segments", "max_edge_m", "parameters"})
        if (body->get(k)) R.fail(body->get(k)->source(), std::string("[body] ") + k + ": applies only to a shape preset");
    }
    if (auto s = R.integer(*body, "segments", "[body]")) c.body.resolution.azimuthal_segments = *s;
    if (auto e = R.number(*body, "max_edge_m", "[body]")) {
      if (!(*e > 0.0)) R.fail(body->get("max_edge_m")->source(), "[body] max_edge_m: must be positive");
      if (body->get("segments")) R.fail(body->get("max_edge_m")->source(), "[body]: give segments or max_edge_m, not both");
      c.body.resolution.max_edge_m = *e;
    }
    if (const toml::table* params = R.table(*body, "parameters", "[body] ")) {
      for (const auto& [k, v] : *params) {
        const auto name = studies::parameter_of_key(*preset, std::string(k.str()));
        if (!name) {
          std::vector<std::string> keys;
          for (const auto& p : preset->parameters) keys.push_back(studies::sweep_key(p.name));
          R.fail(k.source(), fmt::format("unknown key '{}' in [body.parameters]: shape '{}' has no such parameter (known keys: {})",
                                         k.str(), c.body.shape, known_list(keys)));
        }
        c.body.parameters[*name] = R.number(v, "[body.parameters] " + std::string(k.str()));
      }
    }
  }

  // [reference] and [flow]
  bool have_area = named, have_length = named, have_cg = named, have_mach = named;
  if (const toml::table* ref = R.table(root, "reference", "")) {
    R.check_keys(*ref, "[reference]", {"area_m2", "length_m", "cg_m"});
    if (auto a = R.number(*ref, "area_m2", "[reference]")) c.aero.ref.area_m2 = *a, have_area = true;
    if (auto l = R.number(*ref, "length_m", "[reference]")) c.aero.ref.length_m = *l, have_length = true;
    if (const toml::node* cg = ref->get("cg_m")) {
      const auto* a = cg->as_array();
      if (!a || a->size() != 3) R.fail(cg->source(), "[reference] cg_m: must be [x, y, z] in metres, body axes");
      for (std::size_t i = 0; i < 3; ++i) c.aero.ref.point_B[static_cast<int>(i)] = R.number(*a->get(i), "[reference] cg_m");
      have_cg = true;
    }
  }
  const toml::table* flow = R.table(root, "flow", "");
  if (flow) {
    R.check_keys(*flow, "[flow]", {"mach", "gamma", "cp_max", "leeward", "shadow"});
    if (const toml::node* m = flow->get("mach")) {
      if (m->is_string() && (m->as_string()->get() == "inf" || m->as_string()->get() == "infinity")) {
        c.aero.flow.mach = std::numeric_limits<double>::infinity();
      } else if (const auto* f = m->as_floating_point(); f && std::isinf(f->get()) && f->get() > 0) {
        c.aero.flow.mach = f->get();
      } else {
        c.aero.flow.mach = R.number(*m, "[flow] mach");
      }
      have_mach = true;
    }
    if (auto g = R.number(*flow, "gamma", "[flow]")) c.aero.flow.gamma = *g;
    if (const toml::node* cp = flow->get("cp_max")) {
      pc.cp_max_text = cp->is_string() ? cp->as_string()->get() : fmt::format("{}", R.number(*cp, "[flow] cp_max"));
      try {
        c.aero.flow = aero::with_cp_max_law(c.aero.flow, pc.cp_max_text);
      } catch (const InputError&) {
        R.fail(cp->source(), "[flow] cp_max: expected \"newtonian\", \"modified\" or a positive number, got '" + pc.cp_max_text + "'");
      }
    }
    if (auto l = R.string(*flow, "leeward", "[flow]")) {
      try {
        c.aero.model = aero::PressureModel::uniform(aero::parse_leeward_law(*l));
      } catch (const InputError&) {
        R.fail(flow->get("leeward")->source(), "[flow] leeward: expected zero, vacuum or base:CP, got '" + *l + "'");
      }
      pc.leeward_text = *l;
    }
    if (auto s = R.string(*flow, "shadow", "[flow]")) {
      try {
        c.shadow = aero::parse_shadow_options(*s);
      } catch (const InputError&) {
        R.fail(flow->get("shadow")->source(), "[flow] shadow: expected centroid or subsample:K, got '" + *s + "'");
      }
      pc.shadow_text = *s;
    }
  }
  if (pc.aero) {
    if (!have_mach) R.fail("[flow] mach: required (or a named case = \"gemini\")");
    if (!have_area || !have_length)
      R.fail("[reference] area_m2 and length_m: required (or a named case): reference quantities are never guessed");
    if (!have_cg) R.fail("[reference] cg_m: required (or a named case)");
    try {
      c.aero.flow.validate();
    } catch (const InputError& e) {
      R.fail(flow && flow->get("mach") ? flow->get("mach")->source() : toml::source_region{}, std::string("[flow]: ") + e.what());
    }
  }

  // [trim]
  if (const toml::table* t = R.table(root, "trim", "")) {
    R.check_keys(*t, "[trim]", {"alpha_min_deg", "alpha_max_deg", "scan_step_deg", "tolerance_deg"});
    if (auto v = R.number(*t, "alpha_min_deg", "[trim]")) c.trim.alpha_min_rad = *v * kDeg;
    if (auto v = R.number(*t, "alpha_max_deg", "[trim]")) c.trim.alpha_max_rad = *v * kDeg;
    if (auto v = R.number(*t, "scan_step_deg", "[trim]")) {
      if (!(*v > 0)) R.fail(t->get("scan_step_deg")->source(), "[trim] scan_step_deg: must be positive");
      c.trim.scan_step_rad = *v * kDeg;
    }
    if (auto v = R.number(*t, "tolerance_deg", "[trim]")) {
      if (!(*v > 0)) R.fail(t->get("tolerance_deg")->source(), "[trim] tolerance_deg: must be positive");
      c.trim.tolerance_rad = *v * kDeg;
    }
    try {
      c.trim.validate();
    } catch (const InputError& e) {
      R.fail(t->source(), std::string("[trim]: ") + e.what());
    }
  }

  // [damping]
  if (const toml::table* d = R.table(root, "damping", "")) {
    R.check_keys(*d, "[damping]", {"enabled", "afterbody", "vbar_ratio", "step_deg"});
    if (auto e = R.boolean(*d, "enabled", "[damping]")) c.damping.enabled = *e;
    if (auto a = R.string(*d, "afterbody", "[damping]")) {
      try {
        c.damping.afterbody = aero::parse_afterbody_model(*a);
      } catch (const InputError& e) {
        R.fail(d->get("afterbody")->source(), std::string("[damping] afterbody: ") + e.what());
      }
      pc.afterbody_text = *a;
    }
    if (auto v = R.number(*d, "vbar_ratio", "[damping]")) {
      if (!(*v > 0)) R.fail(d->get("vbar_ratio")->source(), "[damping] vbar_ratio: must be positive");
      c.damping.options.vbar_ratio = *v;
    }
    if (auto v = R.number(*d, "step_deg", "[damping]")) {
      if (!(*v > 0 && *v <= 5)) R.fail(d->get("step_deg")->source(), "[damping] step_deg: must lie in (0, 5]");
      c.damping.options.step_rad = *v * kDeg;
    }
  }

  // [curves]
  if (const toml::table* t = R.table(root, "curves", "")) {
    R.check_keys(*t, "[curves]", {"enabled", "alpha_deg"});
    if (const toml::node* a = t->get("alpha_deg")) {
      c.curve_alpha_rad.clear();
      for (double v : R.range(*a, "[curves] alpha_deg")) {
        if (std::abs(v) > 180) R.fail(a->source(), "[curves] alpha_deg: every alpha must lie within -180..180");
        c.curve_alpha_rad.push_back(v * kDeg);
      }
    }
    if (auto e = R.boolean(*t, "enabled", "[curves]"); e && !*e) c.curve_alpha_rad.clear();
  }

  // [entry]
  if (const toml::table* t = R.table(root, "entry", "")) {
    R.check_keys(*t, "[entry]", {"enabled", "mass_kg", "altitude_km", "end_altitude_km", "atmosphere", "inclination_deg",
                                 "nose_radius_m", "heating", "mach"});
    studies::EntryStudy& e = c.entry;
    e.enabled = R.boolean(*t, "enabled", "[entry]").value_or(true);
    if (auto v = R.number(*t, "mass_kg", "[entry]")) {
      if (!(*v > 0)) R.fail(t->get("mass_kg")->source(), "[entry] mass_kg: must be positive");
      e.mass_kg = *v;
    } else if (e.enabled && pc.case_name != "gemini") {
      R.fail(t->source(), "[entry] mass_kg: required (the gemini case's default is 2178 kg)");
    }
    if (auto v = R.number(*t, "altitude_km", "[entry]")) e.entry_altitude_m = *v * km;
    if (auto v = R.number(*t, "end_altitude_km", "[entry]")) e.end_altitude_m = *v * km;
    if (auto v = R.string(*t, "atmosphere", "[entry]")) {
      if (*v != "us76" && *v != "exponential")
        R.fail(t->get("atmosphere")->source(), "[entry] atmosphere: expected us76 or exponential, got '" + *v + "'");
      e.atmosphere = *v;
    }
    if (auto v = R.number(*t, "inclination_deg", "[entry]")) e.inclination_rad = *v * kDeg;
    if (auto v = R.number(*t, "nose_radius_m", "[entry]")) e.nose_radius_m = *v;
    if (auto v = R.string(*t, "heating", "[entry]")) {
      if (*v == "chapman") e.heating = dynamics::HeatingLaw::chapman;
      else if (*v == "sutton-graves") e.heating = dynamics::HeatingLaw::sutton_graves;
      else R.fail(t->get("heating")->source(), "[entry] heating: expected chapman or sutton-graves, got '" + *v + "'");
    }
    if (const toml::node* m = t->get("mach")) e.mach = R.range(*m, "[entry] mach");
    if (e.enabled && !pc.aero) R.fail(t->source(), "[entry] needs a [body]: it flies the trim of each what-if point");
  }

  // [sweep]: in the file's order.
  if (sweep) {
    std::vector<std::pair<std::string, const toml::node*>> entries;
    for (const auto& [k, v] : *sweep) entries.push_back({std::string(k.str()), &v});
    std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
      return a.second->source().begin.line < b.second->source().begin.line;
    });
    for (const auto& [k, v] : entries) {
      SweepAxis a;
      a.key = k;
      if (k == "cg_x_m") {
        a.kind = SweepAxis::Kind::cg_x;
      } else if (k == "cg_z_m") {
        a.kind = SweepAxis::Kind::cg_z;
      } else if (k == "cg_y_m") {
        R.fail(v->source(), "[sweep] cg_y_m: a lateral CG is not swept (the trims are at zero sideslip); sweep cg_x_m and cg_z_m");
      } else {
        std::vector<std::string> keys = {"cg_x_m", "cg_z_m"};
        if (preset)
          for (const auto& p : preset->parameters) keys.push_back(studies::sweep_key(p.name));
        const auto name = preset ? studies::parameter_of_key(*preset, k) : std::nullopt;
        if (!name) {
          if (!preset)
            R.fail(v->source(), fmt::format("unknown key '{}' in [sweep]: a mesh file's body sweeps only cg_x_m and cg_z_m", k));
          R.fail(v->source(), fmt::format("unknown key '{}' in [sweep]: shape '{}' has no such parameter (known keys: {})", k,
                                          c.body.shape, known_list(keys)));
        }
        a.parameter = *name;
        a.key = studies::sweep_key(*name);
      }
      a.values = R.range(*v, "[sweep] " + k);
      for (const auto& b : c.sweep)
        if (b.key == a.key) R.fail(v->source(), "[sweep] " + k + ": swept twice");
      c.sweep.push_back(std::move(a));
    }
  }

  // [deorbit]
  if (const toml::table* t = R.table(root, "deorbit", "")) {
    R.check_keys(*t, "[deorbit]", {"apogee_km", "perigee_km", "altitude_km", "dv_mps", "phi_deg", "interface_altitude_km",
                                   "inclination_deg"});
    studies::DeorbitStudy d;
    const auto ha = R.number(*t, "apogee_km", "[deorbit]"), hp = R.number(*t, "perigee_km", "[deorbit]");
    const auto h = R.number(*t, "altitude_km", "[deorbit]");
    try {
      if (h && (ha || hp)) R.fail(t->source(), "[deorbit]: give either altitude_km or apogee_km and perigee_km, not both");
      if (ha.has_value() != hp.has_value()) R.fail(t->source(), "[deorbit]: apogee_km and perigee_km go together");
      if (h) d.orbit = dynamics::circular_orbit(*h * km);
      if (ha) d.orbit = dynamics::orbit_from_apsides(*ha * km, *hp * km);
    } catch (const InputError& e) {
      if (std::string(e.what()).starts_with(R.file())) throw;
      R.fail(t->source(), std::string("[deorbit]: ") + e.what());
    }
    if (const toml::node* v = t->get("dv_mps")) {
      d.dv_m_s = R.range(*v, "[deorbit] dv_mps");
      for (double x : d.dv_m_s)
        if (!(x > 0)) R.fail(v->source(), fmt::format("[deorbit] dv_mps: every dV must be a positive speed, got {:g}", x));
    }
    if (const toml::node* v = t->get("phi_deg")) {
      d.phi_rad.clear();
      auto item = [&](const toml::node& n) {
        if (n.is_string()) {
          const std::string s = n.as_string()->get();
          if (s != "optimal")
            R.fail(n.source(), "[deorbit] phi_deg: a string item must be \"optimal\" (phi* of each dV), got '" + s + "'");
          d.phi_rad.push_back(std::nullopt);
          pc.phi_text.push_back("optimal");
        } else {
          for (double x : R.range(n, "[deorbit] phi_deg")) {
            if (!(std::abs(x) < 90)) R.fail(n.source(), fmt::format("[deorbit] phi_deg: {:g} is not within (-90, 90)", x));
            d.phi_rad.push_back(x * kDeg);
            pc.phi_text.push_back(fmt::format("{:g}", x));
          }
        }
      };
      if (const auto* a = v->as_array()) {
        if (a->empty()) R.fail(v->source(), "[deorbit] phi_deg: empty range (no values)");
        for (const auto& e : *a) item(e);
      } else {
        item(*v);
      }
    } else {
      pc.phi_text = {"optimal"};
    }
    if (auto v = R.number(*t, "interface_altitude_km", "[deorbit]")) d.interface_altitude_m = *v * km;
    if (auto v = R.number(*t, "inclination_deg", "[deorbit]")) d.inclination_rad = *v * kDeg;
    try {
      d.validate();
    } catch (const InputError& e) {
      R.fail(t->source(), e.what());
    }
    pc.deorbit = d;
  }
  if (!pc.aero && !pc.deorbit) R.fail("nothing to do: give a [body] (with a [sweep]) or a [deorbit] sweep");

  if (pc.aero) {
    try {
      c.validate();
    } catch (const InputError& e) {
      R.fail(e.what());
    }
  }
  return pc;
}

// ---- the effective case as JSON --------------------------------------------------------------

nlohmann::json case_json(const ParsedCase& pc) {
  const studies::WhatIfCase& c = pc.whatif;
  nlohmann::json j;
  j["title"] = pc.title;
  j["case"] = pc.case_name.empty() ? nlohmann::json(nullptr) : nlohmann::json(pc.case_name);
  if (pc.aero) {
    nlohmann::json params = nlohmann::json::object();
    for (const auto& [k, v] : c.body.parameters) params[studies::sweep_key(k)] = v;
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
                         {"initial_state", "Gemini XII: Kepler coast after dV 97.6 m/s at phi* (dynamics::gemini_xii_entry_state)"},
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

std::string csv_text(const studies::WhatIfResult& r, const studies::WhatIfCase& c) {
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

std::string curves_csv_text(const studies::WhatIfResult& r) {
  std::ostringstream o;
  o << "point,alpha_deg,Cm\n";
  for (std::size_t i = 0; i < r.points.size(); ++i)
    for (std::size_t a = 0; a < r.curve_alpha_rad.size(); ++a)
      o << i << ',' << fnum(r.curve_alpha_rad[a] / kDeg) << ',' << fnum(r.points[i].Cm_curve[a]) << '\n';
  return o.str();
}

nlohmann::json point_json(const studies::WhatIfResult& r, std::size_t i) {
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

std::string deorbit_csv_text(const std::vector<studies::DeorbitPoint>& d, double interface_km) {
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

nlohmann::json deorbit_json(const std::vector<studies::DeorbitPoint>& d) {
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

std::string gp_text(std::string s) {
  for (char& ch : s)
    if (ch == '\'' || ch == '"' || ch == '\n') ch = ' ';
  return s;
}

std::string axis_value_text(const SweepAxis& a, double v) { return fmt::format("{} = {:g}", a.key, v); }

/// True if column `col` (1-based) of any row of `data` is finite: gnuplot stops on a panel whose
/// every point is undefined, so such a panel is drawn as `placeholder()` instead.
bool any_finite(const std::vector<PlotData>& data, int col) {
  for (const auto& d : data)
    for (const auto& row : d.rows)
      if (static_cast<int>(row.size()) >= col && std::isfinite(row[col - 1])) return true;
  return false;
}

std::string placeholder(const std::string& ylabel, const std::string& why) {
  return "set ylabel '" + ylabel + "'\nset label 9 '" + gp_text(why) +
         "' at graph 0.5,0.5 center\nplot [0:1][0:1] NaN notitle\nunset label 9\n";
}

/// Up to `n` indices spread evenly over 0..size-1.
std::vector<std::size_t> spread(std::size_t size, std::size_t n) {
  std::vector<std::size_t> out;
  if (size <= n) {
    for (std::size_t i = 0; i < size; ++i) out.push_back(i);
    return out;
  }
  for (std::size_t k = 0; k < n; ++k) out.push_back(k * (size - 1) / (n - 1));
  return out;
}

/// The points of one line along axis `ax` through the grid, the other axes at `fixed`.
std::vector<std::size_t> line_points(const studies::WhatIfResult& r, std::size_t ax, const std::vector<std::size_t>& fixed) {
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
std::vector<std::pair<std::string, std::vector<std::size_t>>> families(const studies::WhatIfResult& r, std::size_t ax) {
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

void plot_trim(const fs::path& png, const studies::WhatIfResult& r, std::size_t ax, const std::string& title) {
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
    if (!any_finite(data, col)) return placeholder(ylabel, "no trim in the range at any point");
    std::string s = "set ylabel '" + ylabel + "'\nplot ";
    for (std::size_t f = 0; f < fam.size(); ++f)
      s += fmt::format("{}$c{} using 1:{} with linespoints lw 2 pt 7 ps 0.8 title '{}'", f ? ", " : "", f, col,
                       gp_text(fam[f].first));
    if (any_unstable)
      s += fmt::format(", $u using 1:{} with points pt 6 ps 2 lw 2 lc rgb 'red' title 'statically unstable trim'", col);
    return s + "\n";
  };
  std::string script = "set termoption noenhanced\nset multiplot layout 2,2 title '" + gp_text(title) + "'\nset grid\n";
  script += "set key outside right top font ',8'\nset xlabel '" + axis_label(r.axes[ax]) + "'\n";
  script += panel(2, "trim alpha (deg)");
  script += panel(3, "L/D at trim (C_L/C_D, signed)");
  script += panel(4, "C_D at trim");
  script += panel(5, "C_m_alpha at trim (1/rad)");
  script += "unset multiplot\n";
  render_gnuplot_png(png, data, script, 1500, 950, "-o");
}

void plot_cg_map(const fs::path& png, const studies::WhatIfResult& r, std::size_t ax_x, std::size_t ax_z,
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
                                         gp_text(title), x0, x1, z0, z1, axis_label(X), axis_label(Z), cells, tables);
  render_gnuplot_png(png, {g}, script, 1400, 650, "-o");
}

void plot_cm_curves(const fs::path& png, const studies::WhatIfResult& r, const std::string& title) {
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
    plot += fmt::format("$m{} using 1:2 with lines lw 2 title '{}', ", k, gp_text(label));
  }
  plot += "0 with lines lc rgb 'black' dt 2 notitle\n";
  std::string t = title + (pick.size() < r.points.size() ? fmt::format(" ({} of {} points)", pick.size(), r.points.size()) : "");
  const std::string script = "set termoption noenhanced\nset title '" + gp_text(t) +
                             "'\nset grid\nset key outside right font ',8'\nset xlabel 'alpha (deg)'\n"
                             "set ylabel 'C_m about the CG (positive nose-up)'\n" + plot;
  render_gnuplot_png(png, data, script, 1300, 700, "-o");
}

void plot_deorbit(const fs::path& png, const std::vector<studies::DeorbitPoint>& d, double interface_km, const std::string& title) {
  // One curve per dV over the numeric phi values; phi* of each dV marked.
  std::map<double, std::vector<const studies::DeorbitPoint*>> by_dv;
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
    if (!any) return placeholder(ylabel, "not reached at any dV and phi");
    return "set ylabel '" + ylabel + "'\n" + plot;
  };
  const std::string script = "set termoption noenhanced\nset multiplot layout 2,2 title '" + gp_text(title) +
                             "'\nset grid\nset key top right font ',8'\nset xlabel 'burn angle phi below retrograde (deg)'\n" +
                             panel({2, 4}, "time from the burn to the ground (min)", t_plot) +
                             panel({3, 5}, "range to the ground (km)", r_plot) + "set key bottom right\n" +
                             panel({6, 7}, "flight-path angle at " + h + " km (deg)", g_plot) +
                             panel({8}, "Kepler time to " + h + " km (min)", k_plot) + "unset multiplot\n";
  render_gnuplot_png(png, data, script, 1300, 950, "-o");
}

// ---- the command -------------------------------------------------------------------------------

struct WhatIfArgs {
  std::string case_file;
  std::string out_dir;
  bool json = false;
  bool no_plots = false;
};

/// The command line as the process got it (Linux /proc), for the JSON's provenance.
std::vector<std::string> command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::vector<std::string> args;
  std::string a;
  while (std::getline(in, a, '\0')) args.push_back(a);
  return args;
}

/// Creates `dir` if needed and proves that a file can be written there; InputError naming -o.
void prepare_output_dir(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError("-o: '" + dir.string() + "' exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw InputError("-o: cannot create the folder '" + dir.string() + "': " + ec.message());
  const fs::path probe = capsule::temporary_beside(dir / "whatif.csv");
  {
    std::ofstream f(probe, std::ios::binary);
    if (!f || !(f << "probe") || !f.flush()) {
      fs::remove(probe, ec);
      throw InputError("-o: the folder '" + dir.string() + "' is not writable");
    }
  }
  fs::remove(probe, ec);
}

class Progress {
 public:
  Progress() : tty_(isatty(STDERR_FILENO) == 1) {}
  void operator()(std::size_t done, std::size_t total) {
    if (!tty_) return;
    const std::lock_guard<std::mutex> lock(m_);
    const auto now = std::chrono::steady_clock::now();
    if (done < total && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double s = std::chrono::duration<double>(now - start_).count();
    const double left = done > 0 ? s * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
    fmt::print(stderr, "\rwhatif: {}/{} points, {:.1f} s, about {:.0f} s left   ", done, total, s, left);
    if (done == total) fmt::print(stderr, "\r{:70}\r", "");
    std::fflush(stderr);
  }

 private:
  bool tty_;
  std::mutex m_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
};

void run_whatif_command(const WhatIfArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path case_path(a.case_file);
  const ParsedCase pc = read_case(case_path);
  const fs::path dir = a.out_dir.empty() ? fs::path(case_path.stem()) : fs::path(a.out_dir);
  prepare_output_dir(dir);

  std::optional<studies::WhatIfResult> res;
  if (pc.aero) {
    Progress progress;
    try {
      res = studies::run_whatif(pc.whatif, [&](std::size_t d, std::size_t t) { progress(d, t); });
    } catch (const InputError& e) {
      const std::string m = e.what();
      if (m.starts_with(case_path.string())) throw;
      throw InputError(case_path.string() + ": " + m);
    }
  }
  std::vector<studies::DeorbitPoint> deorbit;
  if (pc.deorbit) deorbit = studies::run_deorbit_study(*pc.deorbit);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::string title = pc.title.empty() ? case_path.stem().string() : pc.title;
  nlohmann::json j;
  j["program"] = "capsule";
  j["version"] = kVersion;
  j["source_identity"] = source_identity();
  j["threads"] = active_threads();
  j["command"] = command_line();
  j["case_file"] = case_path.string();
  j["conventions"] = {{"axes", "body axes B: origin at the nose, x_B forward along the axis, z_B toward the CG offset "
                               "(docs/notation.md)"},
                      {"L_over_D", "C_L/C_D with its sign: negative is lift toward +z_B; the entry flies the lift-up "
                                   "L/D = -C_L/C_D"},
                      {"rates", "C_mq, C_malphadot with c/V"},
                      {"units", "SI unless the key names the unit"}};
  j["case"] = case_json(pc);
  std::vector<std::string> outputs;
  nlohmann::json summary;
  if (res) {
    nlohmann::json axes = nlohmann::json::array();
    for (std::size_t k = 0; k < res->axes.size(); ++k) {
      const auto& ax = res->axes[k];
      const double slope = studies::trim_slope(*res, k);  // rad per unit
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
  if (!a.no_plots) {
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

  if (a.json) {
    print_json(j);
    return;
  }
  fmt::print("{} ({})\n", title, case_path.string());
  if (res) {
    const auto& c = pc.whatif;
    fmt::print("  body {}{}, M {}, Cp_max {:.4f}, CG ({:.4f}, {:.4f}, {:.4f}) m unless swept; {} points on {} mesh(es) of {} "
               "triangles\n",
               c.body.shape.empty() ? c.body.mesh_file.string() : c.body.shape,
               c.body.shape.empty() ? "" : fmt::format(" ({} segments)", c.body.resolution.azimuthal_segments),
               std::isfinite(c.aero.flow.mach) ? fmt::format("{:g}", c.aero.flow.mach) : "inf", aero::cp_max(c.aero.flow),
               c.aero.ref.point_B.x(), c.aero.ref.point_B.y(), c.aero.ref.point_B.z(), res->points.size(), res->meshes_built,
               res->triangles.empty() ? 0 : res->triangles.front());
    for (std::size_t k = 0; k < res->axes.size(); ++k) {
      const auto& ax = res->axes[k];
      const double slope = studies::trim_slope(*res, k) / kDeg;
      if (ax.values.size() > 1 && std::isfinite(slope))
        fmt::print("  d(trim alpha)/d({}) = {:.4g} deg per {}{}\n", ax.key, slope, ax.parameter.ends_with("-deg") ? "deg" : "m",
                   ax.parameter.ends_with("-deg") ? "" : fmt::format(" ({:.4g} deg/cm)", slope / 100));
    }
    std::string head = "  ";
    for (const auto& ax : res->axes) head += fmt::format("{:>18}", ax.key);
    fmt::print("{}{:>10}{:>9}{:>8}{:>10}{:>10}{:>7}{}\n", head, "trim_deg", "L/D", "C_D", "Cm_a/rad", "Cmq+Cmad", "stable",
               c.entry.enabled ? "   max_g   max_q_Pa  heat_MJ_m2" : "");
    constexpr std::size_t kShown = 40;
    for (std::size_t i : spread(res->points.size(), kShown)) {
      const auto& p = res->points[i];
      std::string row = "  ";
      for (std::size_t k = 0; k < res->axes.size(); ++k) row += fmt::format("{:>18.6g}", res->axes[k].values[p.index[k]]);
      std::string e;
      if (p.entry)
        e = fmt::format("{:>8.2f}{:>11.0f}{:>12.2f}{}", p.entry->max_deceleration_g, p.entry->max_q_Pa, p.entry->heat_load_J_m2 / 1e6,
                        p.entry->reached_end ? "" : " (no end)");
      fmt::print("{}{:>10.3f}{:>9.4f}{:>8.4f}{:>10.4f}{:>10.4f}{:>7}{}\n", row, p.alpha_trim_rad / kDeg, p.L_over_D, p.CD,
                 p.Cm_alpha, p.Cmq_plus_Cmalphadot_cV(), p.trimmed ? (p.stable ? "yes" : "no") : "none", e);
    }
    if (res->points.size() > kShown) fmt::print("  ({} of {} points shown; all in whatif.csv)\n", kShown, res->points.size());
  }
  if (pc.deorbit) {
    fmt::print("  deorbit (Euler-Hill to the ground; Kepler to {:g} km):\n", pc.deorbit->interface_altitude_m / km);
    fmt::print("  {:>8}{:>9}{:>10}{:>11}{:>12}{:>11}{:>11}\n", "dV_mps", "phi_deg", "EH_T_min", "EH_R_km", "t_90_min", "gam_90_deg",
               "R_90_km");
    for (const auto& p : deorbit)
      fmt::print("  {:>8.4g}{:>9.4f}{:>10.4f}{:>11.1f}{:>12.4f}{:>11.4f}{:>11.1f}{}\n", p.dv_m_s, p.phi_rad / kDeg,
                 p.euler_hill.reaches_ground ? p.euler_hill.T_s / 60 : NAN,
                 p.euler_hill.reaches_ground ? p.euler_hill.range_m / km : NAN, p.t_interface_s / 60,
                 p.gamma_interface_rad / kDeg, p.range_interface_m / km, p.optimal ? "  (phi*)" : "");
  }
  fmt::print("  wrote {} into {} in {:.2f} s\n", known_list(outputs), dir.string(), elapsed);
}

}  // namespace

void add_whatif_command(CLI::App& app) {
  auto wa = std::make_shared<WhatIfArgs>();
  CLI::App* w = app.add_subcommand("whatif", "what-if sweeps over shape parameters and CG, and the deorbit's dV and phi "
                                             "(TOML case file; docs/whatif.md)");
  add_threads_option(*w);
  w->add_option("case", wa->case_file, "the case file (TOML)")->required();
  w->add_option("-o,--output", wa->out_dir, "output folder (default: the case file's name, in the current folder)");
  w->add_flag("--json", wa->json, "one JSON object on stdout (the whatif.json written)");
  w->add_flag("--no-plots", wa->no_plots, "write the tables and the JSON only");
  w->callback([wa] { run_whatif_command(*wa); });
}

}  // namespace capsule::cli
