// capsule database CASE.toml [-o DIR] [--resume] [--shard I/N] | capsule database merge -o DIR SHARD...
//
// An aerodynamic database over Mach x alpha x beta x CG from a TOML case file (docs/database.md).
// The work is cut into chunks of attitudes (and one damping task per CG); each finished chunk is a
// file under DIR/chunks, written whole. A run resumes where it stopped, shards split the chunks by
// k mod N, and merge joins shard folders; the outputs are assembled from the chunks in order, so
// they are byte-identical however the chunks were computed.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include "capsule/common/angles.hpp"
#include "capsule/aero/afterbody.hpp"
#include "capsule/aero/damping.hpp"
#include "capsule/aero/database.hpp"
#include "capsule/aero/daveml.hpp"
#include "capsule/common/atomic_file.hpp"
#include "capsule/common/error.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/common/source_identity.hpp"
#include "capsule/version.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace capsule::cli {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InputError("cannot read '" + p.string() + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string fnv(std::string_view s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

// ---- the case file ---------------------------------------------------------------------------

struct DatabaseCase {
  AeroOptions in;
  aero::DatabaseGrid grid;
  std::string afterbody = "newtonian";
  bool damping = true;
  bool csv = true, daveml = true, jsbsim = true, tables = true;
  std::string name = "capsule database", description;
};

// Keys allowed per table; anything else is an error with its line (toml++ keeps the source).
const std::map<std::string, std::set<std::string>>& schema() {
  static const std::map<std::string, std::set<std::string>> s = {
      {"", {"name", "description", "body", "reference", "flow", "laws", "outputs"}},
      {"body", {"shape", "mesh", "units", "segments", "max_edge_m", "parameters"}},
      {"reference", {"case", "area_m2", "length_m", "cg_m"}},
      {"flow", {"mach", "alpha_deg", "beta_deg", "gamma", "cp_max"}},
      {"laws", {"shadow", "leeward", "afterbody", "damping"}},
      {"outputs", {"csv", "daveml", "jsbsim", "tables", "chunk_attitudes"}},
  };
  return s;
}

std::string where(const std::string& file, const toml::node& n) {
  return fmt::format("{}:{}", file, n.source().begin.line);
}

std::vector<double> number_list(const toml::node& n, const std::string& key, const std::string& file,
                                const std::string& unit) {
  const std::string at = where(file, n) + ": " + key;
  if (const auto* s = n.as_string()) return parse_number_list(s->get(), at, unit);
  std::vector<double> out;
  if (const auto* a = n.as_array()) {
    for (const auto& e : *a) {
      const auto v = e.value<double>();
      if (!v) throw InputError(at + ": every element must be a number");
      out.push_back(*v);
    }
    if (out.empty()) throw InputError(at + ": the range is empty");
    return out;
  }
  if (const auto v = n.value<double>()) return {*v};
  throw InputError(at + ": expected a number, an array of numbers or a list string like \"0:30:1\"");
}

std::vector<double> ascending(std::vector<double> v, const std::string& at) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  if (v.empty()) throw InputError(at + ": the range is empty");
  return v;
}

DatabaseCase read_case(const std::string& file) {
  toml::table root;
  try {
    root = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: {}", file, e.source().begin.line, e.description()));
  }
  const auto& sch = schema();
  for (const auto& [k, v] : root) {
    if (!sch.at("").count(std::string(k.str())))
      throw InputError(fmt::format("{}: unknown key '{}'", where(file, v), k.str()));
    if (sch.count(std::string(k.str())) && !v.is_table())
      throw InputError(fmt::format("{}: '{}' must be a table ([{}])", where(file, v), k.str(), k.str()));
    if (const auto* t = v.as_table())
      for (const auto& [k2, v2] : *t)
        if (!sch.at(std::string(k.str())).count(std::string(k2.str())))
          throw InputError(fmt::format("{}: unknown key '{}.{}'", where(file, v2), k.str(), k2.str()));
  }
  DatabaseCase c;
  auto str = [&](const toml::node_view<toml::node> n, const std::string& key) -> std::optional<std::string> {
    if (!n) return std::nullopt;
    if (const auto* s = n.as_string()) return s->get();
    throw InputError(fmt::format("{}: {} must be a string", where(file, *n.node()), key));
  };
  auto num = [&](const toml::node_view<toml::node> n, const std::string& key) -> std::optional<double> {
    if (!n) return std::nullopt;
    if (const auto v = n.value<double>()) return *v;
    throw InputError(fmt::format("{}: {} must be a number", where(file, *n.node()), key));
  };
  auto flag = [&](const toml::node_view<toml::node> n, const std::string& key, bool dflt) {
    if (!n) return dflt;
    if (const auto* b = n.as_boolean()) return b->get();
    throw InputError(fmt::format("{}: {} must be true or false", where(file, *n.node()), key));
  };
  if (auto s = str(root["name"], "name")) c.name = *s;
  if (auto s = str(root["description"], "description")) c.description = *s;

  // The body: a mesh file (relative to the case file) or a shape preset with its parameters.
  auto body = root["body"];
  const auto mesh = str(body["mesh"], "body.mesh"), shape = str(body["shape"], "body.shape");
  if (mesh.has_value() == shape.has_value())
    throw InputError(file + ": [body] needs exactly one of mesh = \"FILE\" and shape = \"PRESET\"");
  if (mesh) {
    fs::path p(*mesh);
    if (p.is_relative()) p = fs::path(file).parent_path() / p;
    std::error_code ec;
    if (!fs::exists(p, ec))
      throw InputError(fmt::format("{}: body.mesh: no such file '{}'", where(file, *body["mesh"].node()), p.string()));
    c.in.mesh_file = p.string();
    if (auto u = str(body["units"], "body.units")) c.in.units = *u;
    for (const char* k : {"segments", "max_edge_m", "parameters"})
      if (body[k])
        throw InputError(fmt::format("{}: body.{} applies to a shape, not to a mesh file", where(file, *body[k].node()), k));
  } else {
    if (body["units"])
      throw InputError(fmt::format("{}: body.units applies to a mesh file, not to a shape", where(file, *body["units"].node())));
    if (body["parameters"] && !body["parameters"].is_table())
      throw InputError(fmt::format("{}: body.parameters must be a table ([body.parameters])", where(file, *body["parameters"].node())));
    c.in.shape = *shape;
    const geometry::ShapePreset* preset = nullptr;
    try {
      preset = &geometry::shape_preset(*shape);
    } catch (const std::exception&) {
      throw InputError(fmt::format("{}: body.shape: unknown shape '{}' (see `capsule mesh shapes`)",
                                   where(file, *body["shape"].node()), *shape));
    }
    if (const auto* params = body["parameters"].as_table())
      for (const auto& [k, v] : *params) {
        bool known = false;
        for (const auto& prm : preset->parameters) known = known || prm.name == k.str();
        if (!known)
          throw InputError(fmt::format("{}: body.parameters: '{}' is not a parameter of '{}'", where(file, v), k.str(), *shape));
        const auto x = v.value<double>();
        if (!x) throw InputError(fmt::format("{}: body.parameters.{} must be a number", where(file, v), k.str()));
        c.in.shape_options.values[std::string(k.str())] = *x;
      }
    if (body["segments"]) {
      const auto seg = body["segments"].value<std::int64_t>();
      if (!seg || *seg < 3) throw InputError(fmt::format("{}: body.segments must be an integer >= 3", where(file, *body["segments"].node())));
      c.in.shape_options.segments = static_cast<int>(*seg);
    }
    if (auto e = num(body["max_edge_m"], "body.max_edge_m")) c.in.shape_options.max_edge_m = *e;
  }

  // Reference quantities, CGs and flow; a named case fills what is not given.
  auto ref = root["reference"];
  if (auto s = str(ref["case"], "reference.case")) c.in.case_name = *s;
  c.in.ref_area_m2 = num(ref["area_m2"], "reference.area_m2");
  c.in.ref_length_m = num(ref["length_m"], "reference.length_m");
  std::vector<Eigen::Vector3d> cgs;
  if (ref["cg_m"]) {
    const toml::node& n = *ref["cg_m"].node();
    const auto* a = n.as_array();
    if (!a || a->empty()) throw InputError(where(file, n) + ": reference.cg_m: expected [x, y, z] or [[x, y, z], ...]");
    auto point = [&](const toml::node& e) {
      const auto* p = e.as_array();
      Eigen::Vector3d v;
      if (!p || p->size() != 3) throw InputError(where(file, e) + ": reference.cg_m: a CG is [x, y, z] in metres");
      for (int i = 0; i < 3; ++i) {
        const auto x = (*p)[static_cast<std::size_t>(i)].value<double>();
        if (!x || !std::isfinite(*x)) throw InputError(where(file, e) + ": reference.cg_m: a CG is three numbers");
        v[i] = *x;
      }
      return v;
    };
    if ((*a)[0].is_array())
      for (const auto& e : *a) cgs.push_back(point(e));
    else
      cgs.push_back(point(n));
  }
  auto flow = root["flow"];
  if (!flow["mach"]) throw InputError(file + ": [flow] needs mach = [...]");
  c.grid.mach = ascending(number_list(*flow["mach"].node(), "flow.mach", file, "Mach numbers"),
                          where(file, *flow["mach"].node()) + ": flow.mach");
  c.in.mach = c.grid.mach.front();
  // The angles in degrees as given (the files' labels), and in radians.
  auto angles = [&](const char* key, double dflt_deg) {
    const auto n = flow[key];
    if (!n) return std::vector<double>{dflt_deg};
    std::vector<double> deg = number_list(*n.node(), std::string("flow.") + key, file, "deg");
    for (double d : deg)
      if (!(std::abs(d) <= 180)) throw InputError(fmt::format("{}: flow.{}: {} deg is outside [-180, 180]", where(file, *n.node()), key, d));
    return ascending(deg, where(file, *n.node()) + ": flow." + key);
  };
  c.grid.alpha_deg = angles("alpha_deg", 0.0);
  c.grid.beta_deg = angles("beta_deg", 0.0);
  for (double d : c.grid.alpha_deg) c.grid.alpha_rad.push_back(d * kDeg);
  for (double d : c.grid.beta_deg) c.grid.beta_rad.push_back(d * kDeg);
  c.in.gamma = num(flow["gamma"], "flow.gamma");
  if (flow["cp_max"]) {
    if (auto s = flow["cp_max"].value<std::string>()) c.in.cp_max = *s;
    else if (auto x = flow["cp_max"].value<double>()) c.in.cp_max = fmt::format("{}", *x);
    else throw InputError(where(file, *flow["cp_max"].node()) + ": flow.cp_max: newtonian, modified or a number");
  }
  auto laws = root["laws"];
  if (auto s = str(laws["shadow"], "laws.shadow")) c.in.shadow = *s;
  if (auto s = str(laws["leeward"], "laws.leeward")) c.in.leeward = *s;
  if (auto s = str(laws["afterbody"], "laws.afterbody")) c.afterbody = *s;
  c.damping = flag(laws["damping"], "laws.damping", true);
  auto outs = root["outputs"];
  c.csv = flag(outs["csv"], "outputs.csv", true);
  c.daveml = flag(outs["daveml"], "outputs.daveml", true);
  c.jsbsim = flag(outs["jsbsim"], "outputs.jsbsim", true);
  c.tables = flag(outs["tables"], "outputs.tables", true);
  if (outs["chunk_attitudes"]) {
    const auto k = outs["chunk_attitudes"].value<std::int64_t>();
    if (!k || *k < 1) throw InputError(where(file, *outs["chunk_attitudes"].node()) + ": outputs.chunk_attitudes must be >= 1");
    c.grid.chunk_attitudes = static_cast<std::size_t>(*k);
  }

  // The case's own checks name its keys: turn the flags' names into the file's.
  if (cgs.empty() && c.in.case_name.empty())
    throw InputError(file + ": reference.cg_m is required without reference.case (moments are never taken about a guessed point)");
  aero::AeroCase ac;
  try {
    if (!cgs.empty()) c.in.cg = fmt::format("{},{},{}", cgs[0].x(), cgs[0].y(), cgs[0].z());
    ac = c.in.aero_case();
    (void)c.in.shadow_options();
  } catch (const std::exception& e) {
    throw InputError(file + ": " + e.what() + " (set it in the case file: reference.area_m2, reference.length_m, "
                     "reference.cg_m, flow.*, laws.*)");
  }
  if (cgs.empty()) cgs.push_back(ac.ref.point_B);
  for (const auto& p : cgs) {
    aero::Reference r = ac.ref;
    r.point_B = p;
    c.grid.refs.push_back(r);
  }
  c.grid.flow = ac.flow;
  c.grid.model = ac.model;
  try {
    c.grid.validate();
    (void)aero::parse_afterbody_model(c.afterbody);
  } catch (const InputError& e) {
    throw InputError(file + ": " + e.what());
  }
  return c;
}

// ---- the manifest: what a folder's chunks belong to ------------------------------------------

nlohmann::json grid_json(const aero::DatabaseGrid& g, const std::array<bool, aero::kNumParts>& present) {
  nlohmann::json refs = nlohmann::json::array();
  for (const auto& r : g.refs) refs.push_back({{"area_m2", r.area_m2}, {"length_m", r.length_m}, {"cg_m", vector_json(r.point_B)}});
  nlohmann::json parts = nlohmann::json::array();
  for (std::size_t k = 0; k < aero::kNumParts; ++k)
    if (present[k]) parts.push_back(std::string(geometry::to_string(geometry::kAllParts[k])));
  return {{"mach", g.mach}, {"alpha_rad", g.alpha_rad}, {"beta_rad", g.beta_rad}, {"alpha_deg", g.alpha_deg},
          {"beta_deg", g.beta_deg}, {"refs", refs}, {"chunk_attitudes", g.chunk_attitudes}, {"parts", parts}};
}

std::pair<aero::DatabaseGrid, std::array<bool, aero::kNumParts>> grid_from_json(const nlohmann::json& j) {
  aero::DatabaseGrid g;
  g.mach = j.at("mach").get<std::vector<double>>();
  g.alpha_rad = j.at("alpha_rad").get<std::vector<double>>();
  g.beta_rad = j.at("beta_rad").get<std::vector<double>>();
  g.alpha_deg = j.at("alpha_deg").get<std::vector<double>>();
  g.beta_deg = j.at("beta_deg").get<std::vector<double>>();
  for (const auto& r : j.at("refs")) {
    aero::Reference ref;
    ref.area_m2 = r.at("area_m2");
    ref.length_m = r.at("length_m");
    const auto p = r.at("cg_m").get<std::vector<double>>();
    ref.point_B = Eigen::Vector3d(p.at(0), p.at(1), p.at(2));
    g.refs.push_back(ref);
  }
  g.chunk_attitudes = j.at("chunk_attitudes");
  std::array<bool, aero::kNumParts> present{};
  for (const auto& name : j.at("parts"))
    if (const auto part = geometry::part_from_string(name.get<std::string>())) present[aero::part_index(*part)] = true;
  return {g, present};
}

struct Manifest {
  nlohmann::json spec;  // grid, laws, mesh, program version: everything the chunks depend on
  std::string spec_hash;
  std::string created;     // UTC date of the first run (the DAVE-ML files' creationDate)
  nlohmann::json outputs;  // which files finalize writes (not in the hash: they do not change the chunks)
  std::size_t attitude_chunks = 0, damping_tasks = 0;
  nlohmann::json sidecar;  // what the outputs' JSON carries besides
  std::size_t tasks() const { return attitude_chunks + damping_tasks; }
  nlohmann::json json() const {
    return {{"format", "capsule database manifest 1"}, {"spec", spec}, {"spec_hash", spec_hash}, {"created", created},
            {"outputs", outputs}, {"attitude_chunks", attitude_chunks}, {"damping_tasks", damping_tasks},
            {"sidecar", sidecar}};
  }
  static Manifest read(const fs::path& dir) {
    const fs::path p = dir / "manifest.json";
    std::error_code ec;
    if (!fs::exists(p, ec)) throw InputError("'" + dir.string() + "' holds no database run (no manifest.json)");
    Manifest m;
    try {
      const auto j = nlohmann::json::parse(slurp(p));
      if (j.at("format") != "capsule database manifest 1") throw InputError("unknown format");
      m.spec = j.at("spec");
      m.spec_hash = j.at("spec_hash");
      m.attitude_chunks = j.at("attitude_chunks");
      m.damping_tasks = j.at("damping_tasks");
      m.sidecar = j.at("sidecar");
      m.created = j.at("created");
      m.outputs = j.at("outputs");
      for (const char* k : {"csv", "daveml", "jsbsim", "tables"}) (void)m.outputs.at(k).get<bool>();
      const auto g = grid_from_json(m.spec.at("grid")).first;
      if (g.chunk_attitudes == 0 || g.refs.empty() || g.mach.empty() || g.alpha_rad.empty() || g.beta_rad.empty())
        throw InputError("its grid is empty");
      if (g.chunk_count() != m.attitude_chunks || (m.damping_tasks != 0 && m.damping_tasks != g.refs.size()))
        throw InputError("its task counts do not match its grid");
    } catch (const std::exception& e) {
      throw InputError("'" + p.string() + "': not a database manifest (" + e.what() + ")");
    }
    return m;
  }
};

std::string task_file(const Manifest& m, std::size_t k) {
  return k < m.attitude_chunks ? fmt::format("a_{:06}.csv", k) : fmt::format("d_{:03}.csv", k - m.attitude_chunks);
}

bool task_done(const fs::path& dir, const Manifest& m, std::size_t k) {
  std::error_code ec;
  return fs::exists(dir / "chunks" / task_file(m, k), ec);
}

// ---- assembling the outputs ------------------------------------------------------------------

// Removes a finished database's outputs: database.json (the marker of a finished database) first.
void clear_outputs(const fs::path& dir) {
  std::error_code ec;
  fs::remove(dir / "database.json", ec);
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    const std::string n = e.path().filename().string();
    auto is = [&](const char* prefix, const char* suffix) { return n.starts_with(prefix) && n.ends_with(suffix); };
    if (n == "database.csv" || n == "per_mach.csv" || is("aero_table_cg", ".csv") || is("damping_table_cg", ".csv") ||
        is("database_cg", ".dml") || is("jsbsim_aerodynamics_cg", ".xml") || (n.starts_with(".") && n.find(".tmp-") != std::string::npos))
      fs::remove(e.path(), ec);
  }
}

// One run at a time per folder: an exclusive advisory lock on DIR/.lock, held until exit.
void lock_folder(const fs::path& dir, const char* flag) {
  const fs::path p = dir / ".lock";
  const int fd = ::open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(fmt::format("{}: cannot open '{}'", flag, p.string()));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0)
    throw InputError(fmt::format("{}: the folder '{}' is in use by another database run", flag, dir.string()));
  // The descriptor stays open (and locked) for the life of the process.
}

constexpr std::string_view kNoDamping = "# no damping: ";

nlohmann::json finalize(const fs::path& dir, const Manifest& m) {
  const auto [grid, present] = grid_from_json(m.spec.at("grid"));
  const fs::path chunks = dir / "chunks";
  clear_outputs(dir);
  std::string rows;
  std::vector<std::pair<std::string, std::string>> parts;
  for (std::size_t k = 0; k < m.attitude_chunks; ++k) {
    const fs::path f = chunks / task_file(m, k);
    parts.emplace_back(f.string(), slurp(f));
    rows += parts.back().second;
  }
  const nlohmann::json& out = m.outputs;
  std::vector<std::string> files;
  auto put = [&](const std::string& name, const std::string& bytes) {
    capsule::write_file_atomically(dir / name, bytes);
    files.push_back(name);
  };
  const std::vector<aero::AeroTable> tables = aero::database_tables(parts, grid, present);
  if (out.at("csv")) put("database.csv", aero::database_csv_header(present) + rows);
  std::vector<std::optional<aero::DampingTable>> damping(grid.refs.size());
  nlohmann::json missing = nlohmann::json::array();
  for (std::size_t i = 0; i < m.damping_tasks; ++i) {
    const fs::path f = chunks / task_file(m, m.attitude_chunks + i);
    const std::string text = slurp(f);
    if (text.starts_with(kNoDamping)) {
      std::string why = text.substr(kNoDamping.size());
      while (!why.empty() && why.back() == '\n') why.pop_back();
      missing.push_back({{"cg_index", i}, {"reason", why}});
    } else {
      damping[i] = aero::DampingTable::read(f);
    }
  }

  // Per Mach and CG: the trim on the table, its slopes, and the dynamic derivatives.
  std::string per_mach =
      "cg_index,cg_x_m,cg_y_m,cg_z_m,mach,alpha_trim_deg,CL_trim,CD_trim,L_over_D_trim,Cm_alpha_per_rad,CL_alpha_per_rad,"
      "damping_alpha_trim_deg,Cmq_cV,Cmalphadot_cV,Cmq_plus_Cmalphadot_cV\n";
  auto num = [](double x) { return std::isfinite(x) ? fmt::format("{:.17g}", x) : std::string("nan"); };
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const auto trims = aero::table_trims(tables[i]);
    const Eigen::Vector3d& cg = grid.refs[i].point_B;
    for (std::size_t im = 0; im < trims.size(); ++im) {
      const aero::TableTrim& t = trims[im];
      const double nan = std::nan("");
      aero::DampingRow d{};
      const bool have_d = damping[i].has_value();
      if (have_d) d = damping[i]->at(t.mach);
      per_mach += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", i, num(cg.x()), num(cg.y()), num(cg.z()),
                              num(t.mach), num(t.found ? t.alpha_rad / kDeg : nan), num(t.found ? t.CL : nan),
                              num(t.found ? t.CD : nan), num(t.found ? t.L_over_D : nan), num(t.found ? t.Cm_alpha : nan),
                              num(t.found ? t.CL_alpha : nan), num(have_d ? d.alpha_trim_rad / kDeg : nan),
                              num(have_d ? d.Cmq_cV : nan), num(have_d ? d.Cmalphadot_cV : nan),
                              num(have_d ? d.Cmq_plus_Cmalphadot_cV() : nan));
    }
    const std::string cgname = fmt::format("cg{}", i);
    if (out.at("tables")) {
      tables[i].write(dir / ("aero_table_" + cgname + ".csv"));
      files.push_back("aero_table_" + cgname + ".csv");
      if (damping[i]) {
        damping[i]->write(dir / ("damping_table_" + cgname + ".csv"));
        files.push_back("damping_table_" + cgname + ".csv");
      }
    }
    if (out.at("daveml")) {
      aero::DaveMLOptions o;
      o.creation_date = m.created;
      o.name = fmt::format("{} (CG {} of {}: {} {} {} m)", m.sidecar.value("name", std::string("capsule database")), i + 1,
                           tables.size(), cg.x(), cg.y(), cg.z());
      o.description = m.sidecar.value("description", std::string());
      // Check cases: the corners and the centre of the grid (the reader must reproduce them).
      const auto& M = grid.mach;
      const auto& A = grid.alpha_rad;
      const auto& B = grid.beta_rad;
      o.check_points_mach_alpha_rad_beta_rad = {{M.front(), A.front(), B.front()},
                                                {M.back(), A.back(), B.back()},
                                                {0.5 * (M.front() + M.back()), 0.5 * (A.front() + A.back()), 0.5 * (B.front() + B.back())}};
      aero::write_daveml(tables[i], dir / ("database_" + cgname + ".dml"), o);
      files.push_back("database_" + cgname + ".dml");
    }
    if (out.at("jsbsim")) {
      aero::JSBSimOptions o;
      aero::write_jsbsim_aerodynamics(tables[i], dir / ("jsbsim_aerodynamics_" + cgname + ".xml"), o);
      files.push_back("jsbsim_aerodynamics_" + cgname + ".xml");
    }
  }
  put("per_mach.csv", per_mach);

  nlohmann::json side = m.sidecar;
  side["threads"] = active_threads();
  side["grid"] = {{"mach", grid.mach}, {"alpha_deg", nullptr}, {"beta_deg", nullptr}};
  std::vector<double> a_deg, b_deg;
  for (double a : grid.alpha_rad) a_deg.push_back(a / kDeg);
  for (double b : grid.beta_rad) b_deg.push_back(b / kDeg);
  side["grid"]["alpha_deg"] = a_deg;
  side["grid"]["beta_deg"] = b_deg;
  side["rows"] = grid.attitude_count() * grid.mach.size() * grid.refs.size();
  side["chunks"] = m.attitude_chunks;
  side["spec_hash"] = m.spec_hash;
  side["created"] = m.created;
  side["outputs"] = m.outputs;
  side["damping_missing"] = missing;
  files.push_back("database.json");
  side["files"] = files;
  capsule::write_file_atomically(dir / "database.json", side.dump(2) + "\n");
  return side;
}

// ---- running ---------------------------------------------------------------------------------

struct DatabaseArgs {
  std::string case_file;
  std::string out_dir;
  bool resume = false;
  std::string shard;
  std::optional<long long> max_chunks;
  bool json = false;
};

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out_dir;
  bool json = false;
};

std::string command_line(const DatabaseArgs& a) {
  std::string s = "capsule database " + a.case_file;
  if (!a.out_dir.empty()) s += " -o " + a.out_dir;
  if (a.resume) s += " --resume";
  if (!a.shard.empty()) s += " --shard " + a.shard;
  return s;
}

void prepare_folder(const fs::path& dir, const char* flag) {
  std::error_code ec;
  fs::create_directories(dir / "chunks", ec);
  if (ec || !fs::is_directory(dir / "chunks"))
    throw InputError(fmt::format("{}: cannot create the folder '{}' ({})", flag, dir.string(), ec.message()));
  const fs::path probe = dir / ".write-test";
  std::ofstream(probe) << "x";
  if (!fs::exists(probe, ec)) throw InputError(fmt::format("{}: the folder '{}' is not writable", flag, dir.string()));
  fs::remove(probe, ec);
  // Temporaries of a write that was killed (a chunk or an output is either whole or absent).
  for (const fs::path& d : {dir / "chunks", dir})
    for (const auto& e : fs::directory_iterator(d, ec)) {
      const std::string n = e.path().filename().string();
      if (e.is_regular_file() && n.starts_with(".") && n.find(".tmp-") != std::string::npos) fs::remove(e.path(), ec);
    }
}

class Progress {
 public:
  Progress(std::size_t total, std::size_t done) : total_(total), start_done_(done), done_(done), on_(isatty(2) != 0) {}
  void step() {
    ++done_;
    if (!on_) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const double rate = static_cast<double>(done_ - start_done_) / std::max(s, 1e-9);
    const double left = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0.0;
    const int width = 30, fill = static_cast<int>(width * done_ / std::max<std::size_t>(total_, 1));
    fmt::print(stderr, "\r[{}{}] {}/{} chunks, {:.1f}/s, {:.0f} s left ", std::string(fill, '#'),
               std::string(width - fill, ' '), done_, total_, rate, left);
    if (done_ == total_) fmt::print(stderr, "\n");
  }

 private:
  std::size_t total_, start_done_, done_;
  bool on_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

void run_database(const DatabaseArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t shard_i = 0, shard_n = 1;
  if (!a.shard.empty()) {
    unsigned long long i = 0, n = 0;
    char slash = 0;
    std::istringstream is(a.shard);
    if (!(is >> i >> slash >> n) || slash != '/' || !is.eof() || n == 0 || i >= n)
      throw InputError("--shard: expected I/N with 0 <= I < N (e.g. 3/8, or ${SLURM_ARRAY_TASK_ID}/8), got '" + a.shard + "'");
    shard_i = i;
    shard_n = n;
  }
  if (a.max_chunks && *a.max_chunks < 1) throw InputError(fmt::format("--max-chunks: must be at least 1, got {}", *a.max_chunks));
  std::error_code ec;
  if (!fs::is_regular_file(a.case_file, ec)) throw InputError("'" + a.case_file + "': no such case file");
  const DatabaseCase c = read_case(a.case_file);
  fs::path dir(a.out_dir);
  if (a.out_dir.empty()) {
    dir = a.case_file;
    dir = dir.extension() == ".toml" ? dir.replace_extension("") : fs::path(a.case_file + ".database");
  }

  std::optional<geometry::Mesh> mesh_;
  std::optional<aero::NewtonianSolver> solver_;
  try {
    mesh_.emplace(c.in.mesh());
    solver_.emplace(*mesh_, c.in.shadow_options());
  } catch (const std::exception& e) {
    throw InputError(a.case_file + ": [body]: " + e.what());
  }
  const geometry::Mesh& mesh = *mesh_;
  const aero::NewtonianSolver& solver = *solver_;
  const auto present = aero::parts_present(solver);

  Manifest m;
  m.attitude_chunks = c.grid.chunk_count();
  m.damping_tasks = c.damping ? c.grid.refs.size() : 0;
  // An afterbody table's contents matter, not only its name.
  std::string afterbody_hash;
  if (c.afterbody.starts_with("table:")) afterbody_hash = fnv(slurp(c.afterbody.substr(6)));
  m.spec = {{"grid", grid_json(c.grid, present)},
            {"flow", {{"gamma", c.grid.flow.gamma}, {"cp_max", c.in.cp_max.value_or("modified")}}},
            {"laws",
             {{"shadow", c.in.shadow}, {"leeward", c.in.leeward}, {"afterbody", c.afterbody},
              {"afterbody_table_fnv1a64", afterbody_hash}, {"damping", c.damping}}},
            {"mesh", {{"fingerprint", aero::mesh_fingerprint(mesh)}, {"triangles", mesh.num_triangles()}}},
            {"program_version", kVersion},
            // The build: a resume after a rebuild from other sources refuses (docs/database.md).
            {"source_identity", source_identity()}};
  m.spec_hash = fnv(m.spec.dump());
  m.outputs = {{"csv", c.csv}, {"daveml", c.daveml}, {"jsbsim", c.jsbsim}, {"tables", c.tables}};
  {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char buf[16];
    std::strftime(buf, sizeof buf, "%Y-%m-%d", &utc);
    m.created = buf;
  }
  m.sidecar = {{"name", c.name},
               {"description", c.description},
               {"program", "capsule"},
               {"version", kVersion},
               {"source_identity", source_identity()},
               {"command", command_line(a)},
               {"case_file", a.case_file},
               {"case_file_fnv1a64", fnv(slurp(a.case_file))},
               {"body", c.in.body_name()},
               {"mesh", m.spec["mesh"]},
               {"parts", parts_json(mesh)},
               {"reference",
                {{"area_m2", c.grid.refs[0].area_m2}, {"length_m", c.grid.refs[0].length_m}, {"cgs_m", m.spec["grid"]["refs"]}}},
               {"flow", m.spec["flow"]},
               {"laws", m.spec["laws"]},
               {"conventions",
                {{"axes", "body axes B: origin at the heat-shield apex, x_B forward out of the heat shield along the axis, "
                          "z_B toward the CG offset, y_B completing a right-handed frame (docs/notation.md)"},
                 {"attitude", "v_B = V (cos a cos b, sin b, sin a cos b); alpha and beta in degrees in the files"},
                 {"coefficients", "C_A = -F_x/(qS), C_Y = F_y/(qS), C_N = -F_z/(qS); C_l, C_m, C_n = M/(qSc) about the CG; "
                                  "C_L, C_D, C_C in wind axes; a capsule trimmed at alpha > 0 has C_L < 0 (lift toward +z_B)"},
                 {"rates", "C_mq + C_malphadot non-dimensional with c/V (TR-651), moments with S c"}}}};

  prepare_folder(dir, "-o");
  lock_folder(dir, "-o");
  const fs::path mpath = dir / "manifest.json";
  if (a.resume && fs::exists(mpath, ec)) {
    const Manifest old = Manifest::read(dir);
    if (old.spec_hash != m.spec_hash)
      throw InputError("--resume: '" + dir.string() + "' holds a run of a different case (grid, laws, mesh, program "
                       "version or source differ)");
    m.created = old.created;
  } else {
    // A fresh start: no chunk and no output of an earlier run survives.
    clear_outputs(dir);
    fs::remove_all(dir / "chunks", ec);
    fs::create_directories(dir / "chunks", ec);
  }
  nlohmann::json mj = m.json();
  mj["shard"] = fmt::format("{}/{}", shard_i, shard_n);
  capsule::write_file_atomically(mpath, mj.dump(2) + "\n");

  // The tasks of this shard still to do.
  std::vector<std::size_t> todo;
  std::size_t done_before = 0;
  const auto mine = aero::shard_chunks(m.tasks(), shard_i, shard_n);
  for (std::size_t k : mine) {
    if (task_done(dir, m, k)) ++done_before;
    else todo.push_back(k);
  }
  Progress progress(mine.size(), done_before);
  std::size_t computed = 0;
  for (std::size_t k : todo) {
    if (a.max_chunks && static_cast<long long>(computed) >= *a.max_chunks) break;
    std::string bytes;
    if (k < m.attitude_chunks) {
      bytes = aero::database_chunk_csv(solver, c.grid, k);
      capsule::write_file_atomically(dir / "chunks" / task_file(m, k), bytes);
    } else {
      const std::size_t i = k - m.attitude_chunks;
      aero::AeroCase ac{c.grid.flow, c.grid.model, c.grid.refs[i]};
      const aero::SplitBody body(mesh, c.grid.refs[i].point_B, c.in.shadow_options());
      try {
        const aero::DampingTable t = aero::build_damping_table(body, ac, aero::parse_afterbody_model(c.afterbody), c.grid.mach);
        t.write(dir / "chunks" / task_file(m, k));
      } catch (const InputError& e) {
        // No stable trim for this CG (on the axis, say) or a Mach the separated-flow model cannot
        // take: the database is still whole; its damping column for this CG is empty.
        const Eigen::Vector3d& p = c.grid.refs[i].point_B;
        const std::string why = fmt::format("CG {} ({} {} {} m): {}", i, p.x(), p.y(), p.z(), e.what());
        fmt::print(stderr, "warning: laws.damping: no damping table for {}\n", why);
        capsule::write_file_atomically(dir / "chunks" / task_file(m, k), std::string(kNoDamping) + why + "\n");
      }
    }
    ++computed;
    progress.step();
  }
  if (isatty(2) && computed < todo.size()) fmt::print(stderr, "\n");
  std::size_t have = 0;
  for (std::size_t k = 0; k < m.tasks(); ++k) have += task_done(dir, m, k);
  const bool complete = have == m.tasks();
  nlohmann::json side;
  if (complete) side = finalize(dir, m);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json j = {{"output_dir", dir.string()},
                      {"complete", complete},
                      {"tasks_total", m.tasks()},
                      {"tasks_done", have},
                      {"tasks_computed_now", computed},
                      {"shard", fmt::format("{}/{}", shard_i, shard_n)},
                      {"rows", c.grid.attitude_count() * c.grid.mach.size() * c.grid.refs.size()},
                      {"seconds", secs},
                      {"files", complete ? side["files"] : nlohmann::json::array()}};
  if (a.json) {
    print_json(j);
    return;
  }
  fmt::print("database '{}' ({}): {} Mach x {} alpha x {} beta x {} CG = {} rows, {} chunks of {} attitudes{}\n", c.name,
             c.in.body_name(), c.grid.mach.size(), c.grid.alpha_rad.size(), c.grid.beta_rad.size(), c.grid.refs.size(),
             j["rows"].get<std::size_t>(), m.attitude_chunks, c.grid.chunk_attitudes,
             m.damping_tasks ? fmt::format(" and {} damping tasks", m.damping_tasks) : std::string());
  fmt::print("  computed {} now, {} of {} done, {:.2f} s{}\n", computed, have, m.tasks(), secs,
             shard_n > 1 ? fmt::format(" (shard {}/{})", shard_i, shard_n) : std::string());
  if (complete) fmt::print("  written to {}/: {}\n", dir.string(), fmt::format("{}", fmt::join(side["files"].get<std::vector<std::string>>(), ", ")));
  else if (shard_n > 1) fmt::print("  this shard's chunks are in {}/chunks; join the shards with `capsule database merge`\n", dir.string());
  else fmt::print("  incomplete: run again with --resume to continue\n");
}

void run_merge(const MergeArgs& a) {
  if (a.dirs.empty()) throw UsageError("merge: give the shard folders");
  if (a.out_dir.empty()) throw UsageError("merge: give the output folder with -o");
  std::optional<Manifest> first;
  for (const auto& d : a.dirs) {
    const Manifest m = Manifest::read(d);
    if (first && m.spec_hash != first->spec_hash)
      throw InputError("merge: '" + d + "' holds a run of a different case than '" + a.dirs.front() + "'");
    if (!first) first = m;
  }
  const fs::path out(a.out_dir);
  prepare_folder(out, "-o");
  lock_folder(out, "-o");
  std::error_code ec;
  // Chunks already in the output folder count only if they belong to the same case.
  bool same = false;
  try {
    same = fs::exists(out / "manifest.json", ec) && Manifest::read(out).spec_hash == first->spec_hash;
  } catch (const InputError&) {
    same = false;
  }
  if (!same) {
    clear_outputs(out);
    fs::remove_all(out / "chunks", ec);
    fs::create_directories(out / "chunks", ec);
  }
  std::size_t copied = 0;
  for (std::size_t k = 0; k < first->tasks(); ++k) {
    const std::string name = task_file(*first, k);
    if (fs::exists(out / "chunks" / name, ec)) continue;
    for (const auto& d : a.dirs) {
      const fs::path src = fs::path(d) / "chunks" / name;
      if (fs::exists(src, ec)) {
        capsule::write_file_atomically(out / "chunks" / name, slurp(src));
        ++copied;
        break;
      }
    }
    if (!fs::exists(out / "chunks" / name, ec))
      throw InputError(fmt::format("merge: no shard holds chunk {} ('{}'); run the missing shard (or --resume it)", k, name));
  }
  Manifest m = *first;
  m.sidecar["command"] = "capsule database merge -o " + a.out_dir;
  nlohmann::json mj = m.json();
  mj["shard"] = "merged";
  capsule::write_file_atomically(out / "manifest.json", mj.dump(2) + "\n");
  const nlohmann::json side = finalize(out, m);
  if (a.json) {
    print_json({{"output_dir", out.string()}, {"complete", true}, {"tasks_total", m.tasks()}, {"copied", copied},
                {"files", side["files"]}});
    return;
  }
  fmt::print("merged {} folders into {}/ ({} tasks): {}\n", a.dirs.size(), out.string(), m.tasks(),
             fmt::format("{}", fmt::join(side["files"].get<std::vector<std::string>>(), ", ")));
}

}  // namespace

void add_database_command(CLI::App& app) {
  auto da = std::make_shared<DatabaseArgs>();
  auto ma = std::make_shared<MergeArgs>();
  CLI::App* d = app.add_subcommand("database", "an aerodynamic database over Mach x alpha x beta x CG from a TOML case");
  add_threads_option(*d);
  d->add_option("case", da->case_file, "the case file (docs/database.md)");
  d->add_option("-o,--output", da->out_dir, "output folder (default: the case file's name without .toml)");
  d->add_flag("--resume", da->resume, "continue an interrupted run in the output folder");
  d->add_option("--shard", da->shard, "compute only shard I of N (0 <= I < N): chunks k with k mod N = I");
  d->add_option("--max-chunks", da->max_chunks, "stop after computing this many chunks (resume later)");
  d->add_flag("--json", da->json, "one JSON object on stdout");
  CLI::App* mg = d->add_subcommand("merge", "join shard folders into one database");
  mg->add_option("dirs", ma->dirs, "the shard folders")->required();
  mg->add_option("-o,--output", ma->out_dir, "the merged database's folder")->required();
  mg->add_flag("--json", ma->json, "one JSON object on stdout");
  mg->callback([ma] { run_merge(*ma); });
  d->callback([d, da] {
    if (d->got_subcommand("merge")) return;
    if (da->case_file.empty()) throw UsageError("database: give the case file (or `database merge`)");
    run_database(*da);
  });
}

}  // namespace capsule::cli
