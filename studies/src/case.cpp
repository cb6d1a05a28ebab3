#include "capsule/studies/case.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include <fmt/core.h>
#include <toml++/toml.h>

#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/flow.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/input_file.hpp"
#include "capsule/common/units.hpp"
#include "capsule/geometry/mesh_io.hpp"
#include "capsule/geometry/shapes.hpp"

namespace capsule::studies {

namespace fs = std::filesystem;

geometry::Mesh build_mesh(const Body& body) {
  if (!body.shape.empty()) return geometry::generate_shape(body.shape, body.parameters, body.resolution);
  return geometry::read_mesh(body.mesh_file, body.read);
}

std::string body_name(const Body& body) { return body.shape.empty() ? body.mesh_file.string() : body.shape; }

double Vehicle::pitch_inertia_kg_m2(double ref_length_m) const {
  return Iy_kg_m2 ? *Iy_kg_m2 : mass_kg * ref_length_m * ref_length_m;
}

void Vehicle::validate() const {
  if (!(std::isfinite(mass_kg) && mass_kg > 0)) throw InputError("vehicle.mass_kg", fmt::format("must be positive, got {}", mass_kg));
  if (Iy_kg_m2 && !(std::isfinite(*Iy_kg_m2) && *Iy_kg_m2 > 0))
    throw InputError("vehicle.Iy_kg_m2", fmt::format("must be positive, got {}", *Iy_kg_m2));
}

Mission::Mission()
    : orbit(dynamics::orbit_from_apsides(aero::GeminiCase::apogee_height_m, aero::GeminiCase::perigee_height_m)) {}

void Mission::validate() const {
  // One set of checks, the deorbit study's, about the mission's own fields.
  try {
    deorbit_study(*this).validate();
  } catch (const InputError& e) {
    const std::string& f = e.field();
    throw InputError(f.starts_with("deorbit.") ? "mission." + f.substr(8) : f, e.message());
  }
}

DeorbitStudy deorbit_study(const Mission& m) {
  DeorbitStudy d;
  d.orbit = m.orbit;
  d.dv_m_s = {m.dv_m_s};
  d.phi_rad = {m.phi_rad};
  d.interface_altitude_m = m.interface_altitude_m;
  d.inclination_rad = m.inclination_rad;
  return d;
}

std::string case_key(std::string_view field) {
  static const std::map<std::string, std::string, std::less<>> keys = {
      {"case", "case"},           {"mach", "flow.mach"},       {"alpha_deg", "flow.alpha_deg"},
      {"beta_deg", "flow.beta_deg"}, {"gamma", "flow.gamma"},  {"cp_max", "flow.cp_max"},
      {"cg_m", "reference.cg_m"}, {"area_m2", "reference.area_m2"}, {"length_m", "reference.length_m"},
      {"ref_area", "reference.area_m2"}, {"ref_length", "reference.length_m"}, {"cg", "reference.cg_m"},
      {"shadow", "laws.shadow"},  {"leeward", "laws.leeward"}, {"afterbody", "laws.afterbody"},
      {"chunk_attitudes", "outputs.chunk_attitudes"}, {"segments", "body.segments"}, {"max_edge", "body.max_edge_m"},
      {"units", "body.units"}};
  const auto it = keys.find(field);
  return it == keys.end() ? std::string(field) : it->second;
}

std::string whatif_key(std::string_view field) {
  constexpr std::string_view params = "body.parameters.";
  const std::size_t dot = field.starts_with(params) ? params.size() - 1 : field.find('.');
  std::string key = "[";
  key.append(field.substr(0, dot));
  key.append("]");
  if (dot != std::string_view::npos) key.append(" ").append(field.substr(dot + 1));
  return key;
}

std::string whatif_message(const InputError& e) {
  if (e.field().empty()) return e.what();
  return whatif_key(e.field()) + ": " + e.message();
}

std::vector<double> parse_number_list(std::string_view text_view, std::string_view field, const std::string& unit) {
  const std::string text(text_view);
  auto number = [&](const std::string& s) {
    const std::optional<double> x = number_from_text(s);
    if (!x) throw InputError(field, "'" + s + "' is not a number (expected a,b,c or start:stop:step in " + unit + ")");
    if (!std::isfinite(*x)) throw InputError(field, "'" + s + "' is not a finite number");
    return *x;
  };
  std::vector<double> values;
  if (!text.empty() && (text.back() == ',' || text.front() == ',')) throw InputError(field, "empty item in '" + text + "'");
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    if (item.empty()) throw InputError(field, "empty item in '" + text + "'");
    if (item.find(':') == std::string::npos) {
      values.push_back(number(item));
      continue;
    }
    std::vector<std::string> parts;
    std::stringstream ss(item);
    std::string part;
    while (std::getline(ss, part, ':')) parts.push_back(part);
    if (parts.size() != 3) throw InputError(field, "a range is start:stop:step (got '" + item + "')");
    const double a = number(parts[0]), b = number(parts[1]), step = number(parts[2]);
    if (step == 0.0 || (b - a) * step < 0.0)
      throw InputError(field, "the step of '" + item + "' must be non-zero and point from start to stop");
    const double n = std::floor((b - a) / step + 1e-9);
    if (n > 1e6) throw InputError(field, "'" + item + "' has more than a million points");
    for (int i = 0; i <= static_cast<int>(n); ++i) values.push_back(a + i * step);
  }
  if (values.empty()) throw InputError(field, "empty list");
  return values;
}

Eigen::Vector3d parse_vector3(std::string_view text_sv, std::string_view flag_sv) {
  const std::string text(text_sv);
  const std::string flag(flag_sv);
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const std::optional<double> x = number_from_text(item);
    if (!x || !std::isfinite(*x)) throw InputError(flag + ": '" + item + "' is not a finite number (expected X,Y,Z in metres)");
    v.push_back(*x);
  }
  if (v.size() != 3)
    throw InputError(flag + " needs three numbers X,Y,Z in metres (got " + std::to_string(v.size()) + ")");
  return {v[0], v[1], v[2]};
}

std::vector<double> parse_angle_list_deg(std::string_view text, std::string_view flag_sv, double limit_deg) {
  const std::string flag(flag_sv);
  std::vector<double> rad;
  std::vector<double> deg;
  try {
    deg = parse_number_list(text, "list", "degrees");
  } catch (const InputError& e) {
    throw InputError(flag + ": " + e.message());
  }
  for (double d : deg) {
    if (std::abs(d) > limit_deg)
      throw InputError(flag + ": " + number_text(d) + " deg is outside -" + number_text(limit_deg) + ".." +
                       number_text(limit_deg));
    rad.push_back(d * kDeg);
  }
  return rad;
}

namespace {

constexpr double km = 1e3;

std::string known_list(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

/// The case file's reader: every complaint names the file and, where the node exists, its line
/// (toml++'s source positions).
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const toml::source_region& where, const std::string& what) const {
    if (where.begin.line > 0) throw InputError(fmt::format("{}:{}: {}", file_, where.begin.line, what));
    throw InputError(file_ + ": " + what);
  }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(file_ + ": " + what); }
  /// A library's error about a value read from `key` at `where`: relabelled as the key.
  [[noreturn]] void fail(const toml::source_region& where, const std::string& key, const InputError& e) const {
    fail(where, key + ": " + e.message());
  }
  const std::string& file() const { return file_; }

  /// The TOML document of `path` (a regular file of at most kMaxCaseFileBytes, `what` it is).
  toml::table parse(const fs::path& path, std::string_view what) const {
    return parse_text(read_input_file(path, what, kMaxCaseFileBytes), path.string());
  }
  /// The TOML document of `text`, its positions reported as in the file `source`.
  toml::table parse_text(std::string_view text, const std::string& source) const {
    if (text.size() > kMaxCaseFileBytes) fail(fmt::format("the case text is larger than {} bytes", kMaxCaseFileBytes));
    try {
      return toml::parse(text, source);
    } catch (const toml::parse_error& e) {
      fail(e.source(), std::string("TOML syntax error: ") + std::string(e.description()));
    }
  }

  /// Every key of `t` must be one of `known`.
  void check_keys(const toml::table& t, const std::string& section, const std::vector<std::string>& known) const {
    for (const auto& [k, v] : t) {
      if (std::find(known.begin(), known.end(), std::string(k.str())) != known.end()) continue;
      const toml::source_region& where = k.source().begin.line > 0 ? k.source() : v.source();
      fail(where, fmt::format("unknown key '{}' in {} (known: {})", k.str(), section, known_list(known)));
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
    return number(*n, label(section, key));
  }
  std::optional<std::string> string(const toml::table& t, const std::string& key, const std::string& section) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) fail(n->source(), label(section, key) + ": must be a string");
    return n->as_string()->get();
  }
  std::optional<bool> boolean(const toml::table& t, const std::string& key, const std::string& section) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_boolean()) fail(n->source(), label(section, key) + ": must be true or false");
    return n->as_boolean()->get();
  }
  std::optional<std::int64_t> integer(const toml::table& t, const std::string& key, const std::string& section,
                                      std::int64_t lo, std::int64_t hi) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_integer()) fail(n->source(), label(section, key) + ": must be an integer");
    const auto v = n->as_integer()->get();
    if (v < lo || v > hi) fail(n->source(), fmt::format("{}: must lie in {}..{}, got {}", label(section, key), lo, hi, v));
    return v;
  }

  /// "[flow] mach" for a what-if's own sections, "flow.mach" for the shared ones.
  static std::string label(const std::string& section, const std::string& key) {
    if (section.empty()) return key;
    if (section.front() == '[') return section + " " + key;
    return section + "." + key;
  }

  /// A list: a single number, a range { start, stop, step } (stop included when it falls on the
  /// grid) or { start, stop, count } (count values, ends included), or an array of numbers and
  /// ranges; a string is a list "a,b,start:stop:step" (parse_number_list).
  std::vector<double> range(const toml::node& n, const std::string& what, const std::string& unit = "") const {
    std::vector<double> v;
    if (const auto* s = n.as_string()) {
      try {
        return parse_number_list(s->get(), what, unit);
      } catch (const InputError& e) {
        fail(n.source(), what, e);
      }
    }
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

/// Sorted, without repeats: a database's axes.
std::vector<double> ascending(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

// ---- the shared sections ---------------------------------------------------------------------

void read_body(const Reader& R, const toml::table& body, const fs::path& folder, Body& b) {
  R.check_keys(body, "[body]", {"shape", "mesh", "units", "segments", "max_edge_m", "parameters"});
  const auto shape = R.string(body, "shape", "body");
  const auto mesh = R.string(body, "mesh", "body");
  if (shape.has_value() == mesh.has_value())
    R.fail(body.source(), "[body]: give either shape = \"PRESET\" or mesh = \"FILE\" (exactly one)");
  const geometry::ShapePreset* preset = nullptr;
  if (shape) {
    try {
      preset = &geometry::shape_preset(*shape);
    } catch (const InputError&) {
      std::vector<std::string> names;
      for (const auto& p : geometry::shape_presets()) names.push_back(p.name);
      R.fail(body.get("shape")->source(), "body.shape: unknown shape '" + *shape + "' (known: " + known_list(names) + ")");
    }
    b.shape = *shape;
    if (body.get("units")) R.fail(body.get("units")->source(), "body.units: applies only to a mesh file, not to a shape");
  } else {
    const fs::path m = fs::path(*mesh).is_absolute() ? fs::path(*mesh) : folder / *mesh;
    std::error_code ec;
    if (!fs::is_regular_file(m, ec)) R.fail(body.get("mesh")->source(), "body.mesh: no such mesh file '" + m.string() + "'");
    b.mesh_file = m;
    if (auto u = R.string(body, "units", "body")) {
      try {
        b.read.units = capsule::parse_length_unit(*u, "body.units");
      } catch (const InputError& e) {
        R.fail(body.get("units")->source(), e.what());
      }
    }
    for (const char* k : {"segments", "max_edge_m", "parameters"})
      if (body.get(k)) R.fail(body.get(k)->source(), std::string("body.") + k + ": applies only to a shape preset, not to a mesh file");
  }
  if (auto s = R.integer(body, "segments", "body", 3, 1'000'000)) b.resolution.azimuthal_segments = static_cast<int>(*s);
  if (auto e = R.number(body, "max_edge_m", "body")) {
    if (!(*e > 0.0)) R.fail(body.get("max_edge_m")->source(), "body.max_edge_m: must be positive");
    if (body.get("segments")) R.fail(body.get("max_edge_m")->source(), "[body]: give segments or max_edge_m, not both");
    b.resolution.max_edge_m = *e;
  }
  if (const toml::table* params = R.table(body, "parameters", "body.")) {
    for (const auto& [k, v] : *params) {
      const auto name = parameter_of_key(*preset, std::string(k.str()));
      if (!name) {
        std::vector<std::string> keys;
        for (const auto& p : preset->parameters) keys.push_back(sweep_key(p.name));
        R.fail(k.source(), fmt::format("unknown key '{}' in [body.parameters]: shape '{}' has no such parameter (known keys: {})",
                                       k.str(), b.shape, known_list(keys)));
      }
      b.parameters[*name] = R.number(v, "body.parameters." + std::string(k.str()));
    }
  }
}

/// The named case, at the top level or under [reference] (not both).
void read_preset(const Reader& R, const toml::table& root, const toml::table* ref, Case& c) {
  const toml::node* top = root.get("case");
  const toml::node* under = ref ? ref->get("case") : nullptr;
  if (top && under) R.fail(under->source(), "reference.case: the named case is given twice (case = and reference.case =)");
  const toml::node* n = top ? top : under;
  if (!n) return;
  const std::string key = top ? "case" : "reference.case";
  if (!n->is_string()) R.fail(n->source(), key + ": must be a string");
  c.preset = n->as_string()->get();
  try {
    c.aero = aero::case_preset(c.preset);
  } catch (const InputError& e) {
    R.fail(n->source(), key, e);
  }
  c.given = {true, true, true, true};
}

void read_reference(const Reader& R, const toml::table& ref, Case& c) {
  R.check_keys(ref, "[reference]", {"case", "area_m2", "length_m", "cg_m"});
  if (auto a = R.number(ref, "area_m2", "reference")) c.aero.ref.area_m2 = *a, c.given.area = true;
  if (auto l = R.number(ref, "length_m", "reference")) c.aero.ref.length_m = *l, c.given.length = true;
  const toml::node* n = ref.get("cg_m");
  if (!n) return;
  const auto* a = n->as_array();
  if (!a || a->empty()) R.fail(n->source(), "reference.cg_m: expected [x, y, z] or [[x, y, z], ...] in metres, body axes");
  auto point = [&](const toml::node& e) {
    const auto* p = e.as_array();
    if (!p || p->size() != 3) R.fail(e.source(), "reference.cg_m: a CG is [x, y, z] in metres, body axes");
    Eigen::Vector3d v;
    for (std::size_t i = 0; i < 3; ++i) v[static_cast<int>(i)] = R.number((*p)[i], "reference.cg_m");
    return v;
  };
  if ((*a)[0].is_array())
    for (const auto& e : *a) c.cgs_m.push_back(point(e));
  else
    c.cgs_m.push_back(point(*n));
  c.aero.ref.point_B = c.cgs_m.front();
  c.given.cg = true;
}

/// A law given under [laws] or (the what-if's spelling) under another section, not under both.
const toml::node* either(const Reader& R, const toml::table* laws, const toml::table* other, const std::string& key,
                         const std::string& other_label, std::string& label) {
  const toml::node* a = laws ? laws->get(key) : nullptr;
  const toml::node* b = other ? other->get(key) : nullptr;
  if (a && b) R.fail(b->source(), fmt::format("{}: given twice (laws.{} and {})", other_label, key, other_label));
  label = a ? "laws." + key : other_label;
  return a ? a : b;
}

void read_flow_and_laws(const Reader& R, const toml::table& root, CaseJob job, Case& c) {
  const toml::table* flow = R.table(root, "flow", "");
  const toml::table* laws = R.table(root, "laws", "");
  const toml::table* damping = R.table(root, "damping", "");
  if (flow) {
    std::vector<std::string> keys = {"mach", "gamma", "cp_max", "leeward", "shadow"};
    if (job != CaseJob::whatif) keys.insert(keys.begin() + 1, {"alpha_deg", "beta_deg"});
    R.check_keys(*flow, "[flow]", keys);
    if (const toml::node* m = flow->get("mach")) {
      const auto* s = m->as_string();
      if (s && (s->get() == "inf" || s->get() == "infinity"))
        c.mach = {std::numeric_limits<double>::infinity()};
      else if (const auto* f = m->as_floating_point(); f && std::isinf(f->get()) && f->get() > 0)
        c.mach = {f->get()};
      else if (const auto* a = m->as_array()) {
        // A database's list may hold inf: the flow's validation names it.
        for (const auto& e : *a) {
          const auto v = e.value<double>();
          if (!v) R.fail(e.source(), "flow.mach: every element must be a number");
          c.mach.push_back(*v);
        }
        if (c.mach.empty()) R.fail(m->source(), "flow.mach: the range is empty");
      } else {
        c.mach = R.range(*m, "flow.mach", "Mach numbers");
      }
      if (job == CaseJob::database) c.mach = ascending(c.mach);
      if (job == CaseJob::command && c.mach.size() != 1)
        R.fail(m->source(), "flow.mach: a command takes one Mach number (a list is for a database case)");
      c.aero.flow.mach = c.mach.front();
      c.given.mach = true;
    }
    for (const char* key : {"alpha_deg", "beta_deg"}) {
      const toml::node* n = flow->get(key);
      std::vector<double> deg = {0.0};
      if (n) {
        deg = R.range(*n, std::string("flow.") + key, "deg");
        for (double d : deg)
          if (!(std::abs(d) <= 180)) R.fail(n->source(), fmt::format("flow.{}: {} deg is outside [-180, 180]", key, d));
        if (job == CaseJob::database) deg = ascending(deg);
      }
      (std::string(key) == "alpha_deg" ? c.alpha_deg : c.beta_deg) = deg;
    }
    if (auto g = R.number(*flow, "gamma", "flow")) c.aero.flow.gamma = *g;
    if (const toml::node* cp = flow->get("cp_max")) {
      c.cp_max_text = cp->is_string() ? cp->as_string()->get() : fmt::format("{}", R.number(*cp, "flow.cp_max"));
      try {
        c.aero.flow = aero::with_cp_max_law(c.aero.flow, *c.cp_max_text);
      } catch (const InputError&) {
        R.fail(cp->source(), "flow.cp_max: expected \"newtonian\", \"modified\" or a positive number, got '" + *c.cp_max_text + "'");
      }
    }
  }
  if (laws) R.check_keys(*laws, "[laws]", {"shadow", "leeward", "afterbody", "damping"});
  std::string label;
  if (const toml::node* n = either(R, laws, flow, "leeward", "flow.leeward", label)) {
    if (!n->is_string()) R.fail(n->source(), label + ": must be a string");
    c.leeward_text = n->as_string()->get();
    try {
      c.aero.model = aero::PressureModel::uniform(aero::parse_leeward_law(c.leeward_text));
    } catch (const InputError&) {
      R.fail(n->source(), label + ": expected zero, vacuum or base:CP, got '" + c.leeward_text + "'");
    }
  }
  if (const toml::node* n = either(R, laws, flow, "shadow", "flow.shadow", label)) {
    if (!n->is_string()) R.fail(n->source(), label + ": must be a string");
    c.shadow_text = n->as_string()->get();
    try {
      c.shadow = aero::parse_shadow_options(c.shadow_text);
    } catch (const InputError&) {
      R.fail(n->source(), label + ": expected centroid or subsample:K, got '" + c.shadow_text + "'");
    }
  }
  if (const toml::node* n = either(R, laws, damping, "afterbody", "[damping] afterbody", label)) {
    if (!n->is_string()) R.fail(n->source(), label + ": must be a string");
    c.afterbody.text = n->as_string()->get();
    try {
      c.afterbody.model = aero::parse_afterbody_model(c.afterbody.text);
    } catch (const InputError& e) {
      R.fail(n->source(), label + ": " + e.what());
    }
  }
  const toml::node* on_laws = laws ? laws->get("damping") : nullptr;
  const toml::node* on_damping = damping ? damping->get("enabled") : nullptr;
  if (on_laws && on_damping) R.fail(on_damping->source(), "[damping] enabled: given twice (laws.damping and [damping] enabled)");
  if (on_laws) c.damping = R.boolean(*laws, "damping", "laws");
  if (on_damping) c.damping = R.boolean(*damping, "enabled", "[damping]");
}

/// The orbit of `t`'s keys apogee_km and perigee_km, or altitude_km ([mission] or [deorbit]);
/// empty when it gives none.
std::optional<dynamics::ReferenceOrbit> read_orbit(const Reader& R, const toml::table& t, const std::string& section) {
  const auto ha = R.number(t, "apogee_km", section), hp = R.number(t, "perigee_km", section);
  const auto h = R.number(t, "altitude_km", section);
  if (h && (ha || hp)) R.fail(t.source(), section + ": give either altitude_km or apogee_km and perigee_km, not both");
  if (ha.has_value() != hp.has_value()) R.fail(t.source(), section + ": apogee_km and perigee_km go together");
  try {
    if (h) return dynamics::circular_orbit(*h * km);
    if (ha) return dynamics::orbit_from_apsides(*ha * km, *hp * km);
  } catch (const InputError& e) {
    R.fail(t.source(), section + ": " + e.what());
  }
  return std::nullopt;
}

/// One item of phi_deg: "optimal" (phi* of each dV: empty) or angles in degrees, |phi| < 90;
/// each with the text it is reported as.
void read_phi_item(const Reader& R, const toml::node& n, const std::string& what, std::vector<std::optional<double>>& phi_rad,
                   std::vector<std::string>& text) {
  if (n.is_string()) {
    const std::string s = n.as_string()->get();
    if (s != "optimal") R.fail(n.source(), what + ": a string item must be \"optimal\" (phi* of each dV), got '" + s + "'");
    phi_rad.push_back(std::nullopt);
    text.push_back("optimal");
    return;
  }
  for (double x : R.range(n, what)) {
    if (!(std::abs(x) < 90)) R.fail(n.source(), fmt::format("{}: {:g} is not within (-90, 90)", what, x));
    phi_rad.push_back(x * kDeg);
    text.push_back(fmt::format("{:g}", x));
  }
}

/// A value's node in `t` for a library error about the field "SECTION.KEY", else the table.
const toml::source_region& field_source(const toml::table& t, const InputError& e) {
  const std::string& f = e.field();
  const toml::node* n = f.find('.') == std::string::npos ? nullptr : t.get(f.substr(f.find('.') + 1));
  return n ? n->source() : t.source();
}

void read_vehicle(const Reader& R, const toml::table& t, Case& c) {
  R.check_keys(t, "[vehicle]", {"mass_kg", "Iy_kg_m2"});
  if (auto v = R.number(t, "mass_kg", "[vehicle]")) {
    c.vehicle.mass_kg = *v;
    c.given.mass = true;
  }
  if (auto v = R.number(t, "Iy_kg_m2", "[vehicle]")) {
    c.vehicle.Iy_kg_m2 = *v;
    c.given.inertia = true;
  }
  try {
    c.vehicle.validate();
  } catch (const InputError& e) {
    R.fail(field_source(t, e), whatif_message(e));
  }
}

void read_mission(const Reader& R, const toml::table& t, Case& c) {
  R.check_keys(t, "[mission]", {"apogee_km", "perigee_km", "altitude_km", "dv_mps", "phi_deg", "interface_altitude_km",
                                "inclination_deg"});
  Mission& m = c.mission;
  if (auto o = read_orbit(R, t, "[mission]")) m.orbit = *o;
  if (auto v = R.number(t, "dv_mps", "[mission]")) m.dv_m_s = *v;
  if (const toml::node* n = t.get("phi_deg")) {
    if (n->is_array()) R.fail(n->source(), "[mission] phi_deg: one angle or \"optimal\" (vary it in [deorbit])");
    std::vector<std::optional<double>> phi;
    std::vector<std::string> text;
    read_phi_item(R, *n, "[mission] phi_deg", phi, text);
    if (phi.size() != 1) R.fail(n->source(), "[mission] phi_deg: one angle or \"optimal\" (vary it in [deorbit])");
    m.phi_rad = phi.front();
  }
  if (auto v = R.number(t, "interface_altitude_km", "[mission]")) m.interface_altitude_m = *v * km;
  if (auto v = R.number(t, "inclination_deg", "[mission]")) m.inclination_rad = *v * kDeg;
  try {
    m.validate();
  } catch (const InputError& e) {
    R.fail(field_source(t, e), whatif_message(e));
  }
  c.given.mission = true;
}

// ---- the database's own section --------------------------------------------------------------

void read_outputs(const Reader& R, const toml::table& outs, DatabaseOutputs& o) {
  R.check_keys(outs, "[outputs]", {"csv", "daveml", "jsbsim", "tables", "chunk_attitudes"});
  o.csv = R.boolean(outs, "csv", "outputs").value_or(true);
  o.daveml = R.boolean(outs, "daveml", "outputs").value_or(true);
  o.jsbsim = R.boolean(outs, "jsbsim", "outputs").value_or(true);
  o.tables = R.boolean(outs, "tables", "outputs").value_or(true);
  if (auto k = R.integer(outs, "chunk_attitudes", "outputs", 1, std::numeric_limits<std::int64_t>::max()))
    o.chunk_attitudes = static_cast<std::size_t>(*k);
}

// ---- the what-if's own sections ----------------------------------------------------------------

void read_whatif_sections(const Reader& R, const toml::table& root, Case& cs) {
  WhatIfCase& c = cs.whatif;
  const geometry::ShapePreset* preset = cs.body && !cs.body->shape.empty() ? &geometry::shape_preset(cs.body->shape) : nullptr;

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

  // [damping]: the afterbody and enabled are read with the laws.
  if (const toml::table* d = R.table(root, "damping", "")) {
    R.check_keys(*d, "[damping]", {"enabled", "afterbody", "vbar_ratio", "step_deg"});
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
    EntryStudy& e = c.entry;
    e.enabled = R.boolean(*t, "enabled", "[entry]").value_or(true);
    if (auto v = R.number(*t, "mass_kg", "[entry]")) {
      if (cs.given.mass)
        R.fail(t->get("mass_kg")->source(), "[entry] mass_kg: the vehicle's mass is given in [vehicle] mass_kg too (give it once)");
      if (!(*v > 0)) R.fail(t->get("mass_kg")->source(), "[entry] mass_kg: must be positive");
      cs.vehicle.mass_kg = *v;
      cs.given.mass = true;
    } else if (e.enabled && cs.preset != "gemini" && !cs.given.mass) {
      R.fail(t->source(), fmt::format("[entry] mass_kg: required (the gemini case's default is {:g} kg)", aero::GeminiCase::mass_kg));
    }
    e.mass_kg = cs.vehicle.mass_kg;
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
    if (e.enabled && !cs.body) R.fail(t->source(), "[entry] needs a [body]: it flies the trim of each what-if point");
  }

  // [pitch]: the linear pitching motion along each point's entry (PitchStudy; capsule pitch's names).
  if (const toml::table* t = R.table(root, "pitch", "")) {
    R.check_keys(*t, "[pitch]", {"enabled", "amplitude0_deg", "control", "control_period_s", "output_interval_s", "fit_window_s"});
    PitchStudy& p = c.pitch;
    p.enabled = R.boolean(*t, "enabled", "[pitch]").value_or(true);
    p.Iy_kg_m2 = cs.vehicle.Iy_kg_m2;  // [vehicle] Iy_kg_m2; unset: m c^2
    const auto check = [&](const char* key, bool ok, const std::string& what) {
      if (!ok) R.fail(t->get(key)->source(), fmt::format("[pitch] {}: {}", key, what));
    };
    if (auto v = R.number(*t, "amplitude0_deg", "[pitch]")) {
      check("amplitude0_deg", std::abs(*v) <= 45, fmt::format("must lie in [-45, 45], got {:g}", *v));
      p.amplitude0_deg = *v;
    }
    if (auto v = R.string(*t, "control", "[pitch]")) {
      try {
        (void)dynamics::parse_control(*v, "control");
      } catch (const InputError& e) {
        R.fail(t->get("control")->source(), "[pitch] control: " + e.message());
      }
      p.control = *v;
    }
    if (auto v = R.number(*t, "control_period_s", "[pitch]")) {
      check("control_period_s", *v > 0, fmt::format("must be positive, got {:g}", *v));
      p.control_period_s = *v;
    }
    if (auto v = R.number(*t, "output_interval_s", "[pitch]")) {
      check("output_interval_s", *v > 0 && *v <= 0.5, fmt::format("must lie in (0, 0.5], got {:g}", *v));
      p.output_interval_s = *v;
    }
    if (auto v = R.number(*t, "fit_window_s", "[pitch]")) {
      check("fit_window_s", *v > 0, fmt::format("must be positive, got {:g}", *v));
      p.fit_window_s = *v;
    }
    if (p.enabled && !(cs.body && c.entry.enabled))
      R.fail(t->source(), "[pitch] needs a [body] and an [entry]: it flies along each what-if point's entry");
  }

  // [sweep]: in the file's order.
  if (const toml::table* sweep = R.table(root, "sweep", "")) {
    if (!cs.body) R.fail(root.get("sweep")->source(), "[sweep] needs a [body] (shape = \"PRESET\" or mesh = \"FILE\")");
    std::vector<std::pair<std::string, const toml::node*>> entries;
    for (const auto& [k, v] : *sweep)
      if (k.str() != "chunk_points") entries.push_back({std::string(k.str()), &v});  // the job's chunk size, not an axis
    if (auto n = R.integer(*sweep, "chunk_points", "[sweep]", 1, 1'000'000)) cs.chunk_points = static_cast<std::size_t>(*n);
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
          for (const auto& p : preset->parameters) keys.push_back(sweep_key(p.name));
        const auto name = preset ? parameter_of_key(*preset, k) : std::nullopt;
        if (!name) {
          if (!preset)
            R.fail(v->source(), fmt::format("unknown key '{}' in [sweep]: a mesh file's body sweeps only cg_x_m and cg_z_m", k));
          R.fail(v->source(), fmt::format("unknown key '{}' in [sweep]: shape '{}' has no such parameter (known keys: {})", k,
                                          cs.body->shape, known_list(keys)));
        }
        a.parameter = *name;
        a.key = sweep_key(*name);
      }
      a.values = R.range(*v, "[sweep] " + k);
      for (const auto& b : c.sweep)
        if (b.key == a.key) R.fail(v->source(), "[sweep] " + k + ": swept twice");
      c.sweep.push_back(std::move(a));
    }
  }

  // [deorbit]: the mission's orbit and burns.
  if (const toml::table* t = R.table(root, "deorbit", "")) {
    R.check_keys(*t, "[deorbit]", {"apogee_km", "perigee_km", "altitude_km", "dv_mps", "phi_deg", "interface_altitude_km",
                                   "inclination_deg"});
    // The mission's values, which [deorbit] varies; a value given in both is an error.
    if (const toml::table* m = cs.given.mission ? root.get_as<toml::table>("mission") : nullptr) {
      const auto has_orbit = [](const toml::table& x) { return x.contains("apogee_km") || x.contains("perigee_km") || x.contains("altitude_km"); };
      if (has_orbit(*t) && has_orbit(*m)) R.fail(t->source(), "[deorbit]: the orbit is given in [mission] too (give it once)");
      for (const char* k : {"dv_mps", "phi_deg", "interface_altitude_km", "inclination_deg"})
        if (t->contains(k) && m->contains(k))
          R.fail(t->get(k)->source(), fmt::format("[deorbit] {}: given in [mission] too (give it once)", k));
    }
    DeorbitStudy d = deorbit_study(cs.mission);
    if (auto o = read_orbit(R, *t, "[deorbit]")) d.orbit = *o;
    if (const toml::node* v = t->get("dv_mps")) {
      d.dv_m_s = R.range(*v, "[deorbit] dv_mps");
      for (double x : d.dv_m_s)
        if (!(x > 0)) R.fail(v->source(), fmt::format("[deorbit] dv_mps: every dV must be a positive speed, got {:g}", x));
    }
    if (const toml::node* v = t->get("phi_deg")) {
      d.phi_rad.clear();
      if (const auto* a = v->as_array()) {
        if (a->empty()) R.fail(v->source(), "[deorbit] phi_deg: empty range (no values)");
        for (const auto& e : *a) read_phi_item(R, e, "[deorbit] phi_deg", d.phi_rad, cs.phi_text);
      } else {
        read_phi_item(R, *v, "[deorbit] phi_deg", d.phi_rad, cs.phi_text);
      }
    } else {
      cs.phi_text = {cs.mission.phi_rad ? fmt::format("{:g}", *cs.mission.phi_rad / kDeg) : "optimal"};
    }
    if (auto v = R.number(*t, "interface_altitude_km", "[deorbit]")) d.interface_altitude_m = *v * km;
    if (auto v = R.number(*t, "inclination_deg", "[deorbit]")) d.inclination_rad = *v * kDeg;
    try {
      d.validate();
    } catch (const InputError& e) {
      R.fail(t->source(), whatif_message(e));
    }
    cs.deorbit = d;
    cs.mission.orbit = d.orbit;
    cs.mission.interface_altitude_m = d.interface_altitude_m;
    cs.mission.inclination_rad = d.inclination_rad;
  }
}

/// The what-if's requirements on the shared sections, and its case assembled from them.
void finish_whatif(const Reader& R, const toml::table& root, Case& cs) {
  WhatIfCase& c = cs.whatif;
  c.title = cs.name;
  c.entry.mass_kg = cs.vehicle.mass_kg;
  if (cs.body) {
    const toml::table* flow = root.get_as<toml::table>("flow");
    if (!cs.given.mach) R.fail("[flow] mach: required (or a named case = \"gemini\")");
    if (cs.mach.size() > 1) R.fail(flow->get("mach")->source(), "flow.mach: a what-if takes one Mach number (sweep it with several cases)");
    if (!cs.given.area || !cs.given.length)
      R.fail("[reference] area_m2 and length_m: required (or a named case): reference quantities are never guessed");
    if (!cs.given.cg) R.fail("[reference] cg_m: required (or a named case)");
    if (cs.cgs_m.size() > 1)
      R.fail(root.get_as<toml::table>("reference")->get("cg_m")->source(), "reference.cg_m: must be [x, y, z] in metres, body axes");
    try {
      cs.aero.flow.validate();
    } catch (const InputError& e) {
      R.fail(flow && flow->get("mach") ? flow->get("mach")->source() : toml::source_region{}, std::string("[flow]: ") + e.what());
    }
    c.body = *cs.body;
    c.aero = cs.aero;
    c.shadow = cs.shadow;
    c.damping.afterbody = cs.afterbody.model;
    if (cs.damping) c.damping.enabled = *cs.damping;
  }
  if (!cs.body && !cs.deorbit) R.fail("nothing to do: give a [body] (with a [sweep]) or a [deorbit] sweep");
  if (cs.body) {
    try {
      c.validate();
    } catch (const InputError& e) {
      R.fail(whatif_message(e));
    }
  }
}

}  // namespace

namespace {

/// The one reader of a case's document, from a file or a text alike.
Case read_case_root(const Reader& R, const toml::table& root, const fs::path& folder, CaseJob job) {
  const bool db = job == CaseJob::database;
  R.check_keys(root, "the case file's top level",
               db ? std::vector<std::string>{"name", "description", "case", "body", "reference", "flow", "laws", "damping", "outputs"}
                  : std::vector<std::string>{"title", "case", "body", "reference", "flow", "laws", "trim", "damping", "curves",
                                             "entry", "pitch", "sweep", "deorbit", "vehicle", "mission"});
  Case c;
  c.file = R.file();
  if (auto s = R.string(root, db ? "name" : "title", "")) c.name = *s;
  if (db) c.name = c.name.empty() && !root.get("name") ? "capsule database" : c.name;
  if (auto s = R.string(root, "description", "")) c.description = *s;

  const toml::table* ref = R.table(root, "reference", "");
  read_preset(R, root, ref, c);
  if (const toml::table* body = R.table(root, "body", "")) read_body(R, *body, folder, c.body.emplace());
  if (ref) read_reference(R, *ref, c);
  if (db) {
    if (const toml::table* d = R.table(root, "damping", "")) R.check_keys(*d, "[damping]", {"enabled", "afterbody"});
  }
  read_flow_and_laws(R, root, job, c);
  if (db) {
    if (const toml::table* outs = R.table(root, "outputs", "")) read_outputs(R, *outs, c.outputs);
    if (!c.body) R.fail("[body] needs exactly one of mesh = \"FILE\" and shape = \"PRESET\"");
    if (!root.get_as<toml::table>("flow") || !root.get_as<toml::table>("flow")->get("mach")) R.fail("[flow] needs mach = [...]");
  } else {
    if (const toml::table* v = R.table(root, "vehicle", "")) read_vehicle(R, *v, c);
    if (const toml::table* m = R.table(root, "mission", "")) read_mission(R, *m, c);
    read_whatif_sections(R, root, c);
    finish_whatif(R, root, c);
  }
  return c;
}

}  // namespace

Case read_case(const fs::path& path, const fs::path& folder, CaseJob job) {
  const Reader R(path.string());
  const toml::table root = R.parse(path, "case file");
  return read_case_root(R, root, folder, job);
}

Case read_case_text(std::string_view text, const std::string& name, const fs::path& folder, CaseJob job) {
  const Reader R(name);
  const toml::table root = R.parse_text(text, name);
  return read_case_root(R, root, folder, job);
}

// ---- a command's --config file ------------------------------------------------------------------

namespace {

bool is_prefix(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  return a.size() <= b.size() && std::equal(a.begin(), a.end(), b.begin());
}

std::string join(const std::vector<std::string>& v, std::string_view sep) {
  std::string s;
  for (const auto& x : v) {
    if (!s.empty()) s += sep;
    s += x;
  }
  return s;
}

std::string numbers_text(const std::vector<double>& v) {
  std::string s;
  for (double x : v) {
    if (!s.empty()) s += ',';
    s += fmt::format("{}", x);
  }
  return s;
}

/// The text of one value of a command section: a string as it is, a number, a boolean.
std::string scalar_text(const Reader& R, const toml::node& n, const std::string& key) {
  if (const auto* s = n.as_string()) return s->get();
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (n.is_floating_point()) return fmt::format("{}", R.number(n, key));
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  R.fail(n.source(), key + ": must be a string, a number, true or false, or an array of them");
}

/// The settings of the shared sections, from their typed values (read and checked before).
void shared_settings(const Reader& R, const toml::table& root, const Case& c, std::vector<ConfigSetting>& out) {
  auto put = [&](const std::string& key, const std::string& field, std::vector<std::string> values, const toml::node& n) {
    out.push_back({{}, key, field, std::move(values), fmt::format("{}:{}", R.file(), n.source().begin.line)});
  };
  const toml::table* ref = root.get_as<toml::table>("reference");
  if (const toml::node* n = root.get("case")) put("case", "case", {c.preset}, *n);
  if (const toml::node* n = ref ? ref->get("case") : nullptr) put("reference.case", "case", {c.preset}, *n);
  if (const toml::table* body = root.get_as<toml::table>("body")) {
    const Body& b = *c.body;
    if (const toml::node* n = body->get("shape")) put("body.shape", "shape", {b.shape}, *n);
    if (const toml::node* n = body->get("mesh")) put("body.mesh", "mesh", {b.mesh_file.string()}, *n);
    if (const toml::node* n = body->get("units")) put("body.units", "units", {n->as_string()->get()}, *n);
    if (const toml::node* n = body->get("segments")) put("body.segments", "segments", {std::to_string(b.resolution.azimuthal_segments)}, *n);
    if (const toml::node* n = body->get("max_edge_m")) put("body.max_edge_m", "max_edge", {fmt::format("{}", b.resolution.max_edge_m)}, *n);
    if (const toml::table* params = body->get_as<toml::table>("parameters")) {
      const geometry::ShapePreset& preset = geometry::shape_preset(b.shape);
      for (const auto& [k, v] : *params) {
        const std::string name = *parameter_of_key(preset, std::string(k.str()));
        std::string field = name;
        std::replace(field.begin(), field.end(), '-', '_');
        put("body.parameters." + std::string(k.str()), field, {fmt::format("{}", b.parameters.at(name))}, v);
      }
    }
  }
  if (ref) {
    if (const toml::node* n = ref->get("area_m2")) put("reference.area_m2", "ref_area", {fmt::format("{}", c.aero.ref.area_m2)}, *n);
    if (const toml::node* n = ref->get("length_m")) put("reference.length_m", "ref_length", {fmt::format("{}", c.aero.ref.length_m)}, *n);
    if (const toml::node* n = ref->get("cg_m")) {
      if (c.cgs_m.size() != 1) R.fail(n->source(), "reference.cg_m: a command takes one CG, [x, y, z] in metres (several are for a database case)");
      const Eigen::Vector3d& g = c.cgs_m.front();
      put("reference.cg_m", "cg", {fmt::format("{},{},{}", g.x(), g.y(), g.z())}, *n);
    }
  }
  const toml::table* flow = root.get_as<toml::table>("flow");
  const toml::table* laws = root.get_as<toml::table>("laws");
  const toml::table* damping = root.get_as<toml::table>("damping");
  if (flow) {
    if (const toml::node* n = flow->get("mach")) put("flow.mach", "mach", {fmt::format("{}", c.mach.front())}, *n);
    if (const toml::node* n = flow->get("gamma")) put("flow.gamma", "gamma", {fmt::format("{}", c.aero.flow.gamma)}, *n);
    if (const toml::node* n = flow->get("cp_max")) put("flow.cp_max", "cp_max", {*c.cp_max_text}, *n);
    if (const toml::node* n = flow->get("alpha_deg")) put("flow.alpha_deg", "alpha_deg", {numbers_text(c.alpha_deg)}, *n);
    if (const toml::node* n = flow->get("beta_deg")) put("flow.beta_deg", "beta_deg", {numbers_text(c.beta_deg)}, *n);
  }
  for (const auto& [table, name] : {std::pair{flow, "flow"}, std::pair{laws, "laws"}}) {
    if (!table) continue;
    if (const toml::node* n = table->get("leeward")) put(std::string(name) + ".leeward", "leeward", {c.leeward_text}, *n);
    if (const toml::node* n = table->get("shadow")) put(std::string(name) + ".shadow", "shadow", {c.shadow_text}, *n);
  }
  for (const auto& [table, name] : {std::pair{laws, "laws"}, std::pair{damping, "damping"}})
    if (const toml::node* n = table ? table->get("afterbody") : nullptr) put(std::string(name) + ".afterbody", "afterbody", {c.afterbody.text}, *n);
  if (const toml::node* n = laws ? laws->get("damping") : nullptr) put("laws.damping", "damping", {*c.damping ? "true" : "false"}, *n);
  if (const toml::table* vehicle = root.get_as<toml::table>("vehicle")) {
    if (const toml::node* n = vehicle->get("mass_kg")) put("vehicle.mass_kg", "mass_kg", {fmt::format("{}", c.vehicle.mass_kg)}, *n);
    if (const toml::node* n = vehicle->get("Iy_kg_m2")) put("vehicle.Iy_kg_m2", "Iy", {fmt::format("{}", *c.vehicle.Iy_kg_m2)}, *n);
  }
  // The mission's keys are the orbit flags' names (--apogee-km, --dv-mps, --phi-deg, ...); phi
  // "optimal" is what a command does without --phi-deg.
  if (const toml::table* mission = root.get_as<toml::table>("mission"))
    for (const auto& [k, v] : *mission) {
      const std::string key(k.str());
      if (key == "phi_deg" && v.is_string()) continue;
      put("mission." + key, key, {scalar_text(R, v, "mission." + key)}, v);
    }
}

void command_settings(const Reader& R, const toml::table& t, const std::vector<std::string>& path,
                      const std::vector<std::vector<std::string>>& commands, std::vector<ConfigSetting>& out) {
  const bool is_command = std::find(commands.begin(), commands.end(), path) != commands.end();
  const std::string section = join(path, ".");
  for (const auto& [k, v] : t) {
    std::string name(k.str());
    std::vector<std::string> sub = path;
    sub.push_back(name);
    const bool leads_to_command =
        std::any_of(commands.begin(), commands.end(), [&](const auto& c) { return is_prefix(sub, c); });
    const std::string key = section + "." + name;
    if (v.is_table()) {
      if (!leads_to_command) R.fail(v.source(), fmt::format("{}: `capsule {}` has no subcommand '{}'", key, join(path, " "), name));
      command_settings(R, *v.as_table(), sub, commands, out);
      continue;
    }
    if (!is_command)
      R.fail(v.source(), fmt::format("{}: `capsule {}` takes a subcommand: give its flags in its own section ([{}.SUBCOMMAND])",
                                     key, join(path, " "), section));
    if (name.starts_with("--")) name.erase(0, 2);
    std::string field = name;
    std::replace(field.begin(), field.end(), '-', '_');
    std::vector<std::string> values;
    if (const auto* a = v.as_array()) {
      if (a->empty()) R.fail(v.source(), key + ": empty array");
      for (const auto& e : *a) values.push_back(scalar_text(R, e, key));
    } else {
      values.push_back(scalar_text(R, v, key));
    }
    out.push_back({path, key, field, std::move(values), fmt::format("{}:{}", R.file(), v.source().begin.line)});
  }
}

}  // namespace

CommandConfig read_command_config(const fs::path& path, const std::vector<std::vector<std::string>>& commands) {
  const Reader R(path.string());
  const toml::table root = R.parse(path, "config file");
  const std::vector<std::string> shared = {"case", "body", "reference", "flow", "laws", "damping", "vehicle", "mission"};
  std::vector<std::string> known = shared;
  for (const auto& c : commands)
    if (!c.empty() && std::find(known.begin(), known.end(), c.front()) == known.end()) known.push_back(c.front());
  R.check_keys(root, "the config file's top level (the case's sections and the commands)", known);

  CommandConfig out;
  Case& c = out.shared;
  c.file = path.string();
  const toml::table* ref = R.table(root, "reference", "");
  read_preset(R, root, ref, c);
  if (const toml::table* body = R.table(root, "body", "")) read_body(R, *body, path.parent_path(), c.body.emplace());
  if (ref) read_reference(R, *ref, c);
  if (const toml::table* d = R.table(root, "damping", "")) R.check_keys(*d, "[damping]", {"afterbody"});
  read_flow_and_laws(R, root, CaseJob::command, c);
  if (const toml::table* v = R.table(root, "vehicle", "")) read_vehicle(R, *v, c);
  if (const toml::table* m = R.table(root, "mission", "")) read_mission(R, *m, c);
  shared_settings(R, root, c, out.settings);
  for (const auto& [k, v] : root) {
    const std::string name(k.str());
    if (std::find(shared.begin(), shared.end(), name) != shared.end()) continue;
    if (!v.is_table()) R.fail(v.source(), fmt::format("{}: a command's flags go in its section ([{}])", name, name));
    command_settings(R, *v.as_table(), {name}, commands, out.settings);
  }
  return out;
}

}  // namespace capsule::studies
