#include "capsule/studies/database_job.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <tuple>

#include <fmt/core.h>

#include "capsule/aero/damping.hpp"
#include "capsule/aero/database.hpp"
#include "capsule/aero/daveml.hpp"
#include "capsule/common/budget.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/atomic_file.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/fingerprint.hpp"
#include "capsule/studies/case.hpp"
#include "capsule/studies/job.hpp"
#include "capsule/studies/json.hpp"
#include "capsule/common/source_identity.hpp"
#include "capsule/common/input_file.hpp"
#include "capsule/version.hpp"

namespace capsule::studies {

std::string database_program_version() { return kVersion; }

namespace {

namespace fs = std::filesystem;

std::string fnv(std::string_view s) { return fnv1a64_hex(s); }

}  // namespace

// ---- the case: its grid ----------------------------------------------------------------------

// The database's own requirements, and the grid's checks relabelled as the file's keys.
aero::DatabaseGrid database_grid(const Case& c) {
  const std::string& file = c.file;
  if (c.cgs_m.empty() && c.preset.empty())
    throw InputError(file + ": reference.cg_m is required without reference.case (moments are never taken about a guessed point)");
  if (c.preset.empty() && (!c.given.area || !c.given.length))
    throw InputError(file + ": reference.area_m2 and reference.length_m are required (or reference.case): reference "
                     "quantities are never guessed");
  aero::DatabaseGrid g;
  g.mach = c.mach;
  g.alpha_deg = c.alpha_deg;
  g.beta_deg = c.beta_deg;
  for (double d : g.alpha_deg) g.alpha_rad.push_back(d * kDeg);
  for (double d : g.beta_deg) g.beta_rad.push_back(d * kDeg);
  std::vector<Eigen::Vector3d> cgs = c.cgs_m;
  if (cgs.empty()) cgs.push_back(c.aero.ref.point_B);
  for (const auto& p : cgs) {
    aero::Reference r = c.aero.ref;
    r.point_B = p;
    g.refs.push_back(r);
  }
  g.flow = c.aero.flow;
  g.model = c.aero.model;
  if (c.outputs.chunk_attitudes) g.chunk_attitudes = *c.outputs.chunk_attitudes;
  try {
    c.aero.flow.validate();
    c.aero.ref.validate();
    g.validate();
  } catch (const InputError& e) {
    throw InputError(file + ": " + (e.field().empty() ? std::string(e.what()) : case_key(e.field()) + ": " + e.message()));
  }
  return g;
}

void check_database_budget(const Case& c, const aero::DatabaseGrid& grid, bool files) {
  try {
    const double cgs = static_cast<double>(grid.refs.size());
    check_budget(BudgetKind::rows, static_cast<double>(grid.attitude_count()) * static_cast<double>(grid.mach.size()) * cgs,
                 "alpha_deg", "flow.mach x flow.alpha_deg x flow.beta_deg x reference.cg_m");
    if (files) check_budget(BudgetKind::files, 4 * cgs + 3, "cg_m", "four tables per CG and three more");
  } catch (const InputError& e) {
    throw InputError(c.file + ": " + case_key(e.field()) + ": " + e.message());
  }
}

namespace {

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
  /// A manifest's JSON, checked (any std::exception otherwise).
  static Manifest from_json(const nlohmann::json& j) {
    Manifest m;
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
    return m;
  }
  static Manifest read(const fs::path& dir);
};

std::string task_file(std::size_t attitude_chunks, std::size_t k) {
  return k < attitude_chunks ? fmt::format("a_{:06}.csv", k) : fmt::format("d_{:03}.csv", k - attitude_chunks);
}

/// The database's folders for the job engine (capsule/studies/job.hpp).
const JobKind& database_kind() {
  static const JobKind kind{
      "database", "capsule database manifest 1", "grid, laws, mesh, program version or source", "database.json",
      [](const std::string& n) {
        auto is = [&](const char* prefix, const char* suffix) { return n.starts_with(prefix) && n.ends_with(suffix); };
        return n == "database.csv" || n == "per_mach.csv" || is("aero_table_cg", ".csv") || is("damping_table_cg", ".csv") ||
               is("database_cg", ".dml") || is("jsbsim_aerodynamics_cg", ".xml");
      },
      [](const nlohmann::json& j) {
        const Manifest m = Manifest::from_json(j);
        std::vector<std::string> names;
        for (std::size_t k = 0; k < m.tasks(); ++k) names.push_back(task_file(m.attitude_chunks, k));
        return names;
      }};
  return kind;
}

Manifest Manifest::read(const fs::path& dir) { return from_json(read_job_manifest(dir, database_kind())); }

std::string slurp(const fs::path& p) { return read_job_file(p, database_kind()); }

// ---- assembling the outputs ------------------------------------------------------------------

constexpr std::string_view kNoDamping = "# no damping: ";

/// The attitude chunks of a folder, in order: (the file's path, its rows).
std::vector<std::pair<std::string, std::string>> read_attitude_chunks(const fs::path& dir, const Manifest& m) {
  std::vector<std::pair<std::string, std::string>> parts;
  for (std::size_t k = 0; k < m.attitude_chunks; ++k) {
    const fs::path f = dir / "chunks" / task_file(m.attitude_chunks, k);
    parts.emplace_back(f.string(), slurp(f));
  }
  return parts;
}

/// The damping tasks of a folder, per CG (`cgs` of them): a table, or the reason there is none
/// (the kNoDamping marker's text). Both empty for every CG of a run without damping.
struct DampingChunks {
  std::vector<std::optional<aero::DampingTable>> tables;
  std::vector<std::optional<std::string>> missing;
};
DampingChunks read_damping_chunks(const fs::path& dir, const Manifest& m, std::size_t cgs) {
  DampingChunks d;
  d.tables.resize(cgs);
  d.missing.resize(cgs);
  for (std::size_t i = 0; i < m.damping_tasks; ++i) {
    const fs::path f = dir / "chunks" / task_file(m.attitude_chunks, m.attitude_chunks + i);
    const std::string text = slurp(f);
    if (text.starts_with(kNoDamping)) {
      std::string why = text.substr(kNoDamping.size());
      while (!why.empty() && why.back() == '\n') why.pop_back();
      d.missing[i] = why;
    } else {
      d.tables[i] = aero::DampingTable::read(f);
    }
  }
  return d;
}

nlohmann::json finalize(const fs::path& dir, const Manifest& m, int threads) {
  const auto [grid, present] = grid_from_json(m.spec.at("grid"));
  // Every output is written into a staging folder first; the earlier run's outputs are replaced
  // only when all the new ones are complete (a failed finalize leaves them as they were).
  JobOutputs outs(dir);
  const std::vector<std::pair<std::string, std::string>> parts = read_attitude_chunks(dir, m);
  std::string rows;
  for (const auto& p : parts) rows += p.second;
  const nlohmann::json& out = m.outputs;
  auto put = [&](const std::string& name, const std::string& bytes) { outs.put(name, bytes); };
  const std::vector<aero::AeroTable> tables = aero::database_tables(parts, grid, present);
  if (out.at("csv")) put("database.csv", aero::database_csv_header(present) + rows);
  DampingChunks dc = read_damping_chunks(dir, m, grid.refs.size());
  const std::vector<std::optional<aero::DampingTable>>& damping = dc.tables;
  nlohmann::json missing = nlohmann::json::array();
  for (std::size_t i = 0; i < dc.missing.size(); ++i)
    if (dc.missing[i]) missing.push_back({{"cg_index", i}, {"reason", *dc.missing[i]}});

  // Per Mach and CG: the trim on the table, its slopes, and the dynamic derivatives.
  std::string per_mach =
      "cg_index,cg_x_m,cg_y_m,cg_z_m,mach,alpha_trim_deg,CL_trim,CD_trim,L_over_D_trim,Cm_alpha_per_rad,CL_alpha_per_rad,"
      "damping_alpha_trim_deg,Cmq_cV,Cmalphadot_cV,Cmq_plus_Cmalphadot_cV\n";
  auto num = [](double x) { return std::isfinite(x) ? fmt::format("{:.17g}", x) : std::string("nan"); };
  for (const PerMachRow& r : per_mach_rows(grid, tables, damping))
    per_mach += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.cg_index, num(r.cg_m.x()), num(r.cg_m.y()),
                            num(r.cg_m.z()), num(r.mach), num(r.alpha_trim_deg), num(r.CL_trim), num(r.CD_trim),
                            num(r.L_over_D_trim), num(r.Cm_alpha_per_rad), num(r.CL_alpha_per_rad),
                            num(r.damping_alpha_trim_deg), num(r.Cmq_cV), num(r.Cmalphadot_cV), num(r.Cmq_plus_Cmalphadot_cV));
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const Eigen::Vector3d& cg = grid.refs[i].point_B;
    const std::string cgname = fmt::format("cg{}", i);
    if (out.at("tables")) {
      tables[i].write(outs.stage("aero_table_" + cgname + ".csv"));
      if (damping[i]) {
        damping[i]->write(outs.stage("damping_table_" + cgname + ".csv"));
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
      aero::write_daveml(tables[i], outs.stage("database_" + cgname + ".dml"), o);
    }
    if (out.at("jsbsim")) {
      aero::JSBSimOptions o;
      aero::write_jsbsim_aerodynamics(tables[i], outs.stage("jsbsim_aerodynamics_" + cgname + ".xml"), o);
    }
  }
  put("per_mach.csv", per_mach);

  nlohmann::json side = m.sidecar;
  side["threads"] = threads;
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
  // All complete: the earlier outputs go (database.json, the marker of a finished database,
  // first), the new ones move in, and the new database.json comes last.
  outs.commit(database_kind(), [&side](const std::vector<std::string>& files) {
    side["files"] = files;
    return side.dump(2) + "\n";
  });
  return side;
}

// ---- running ---------------------------------------------------------------------------------

/// The spec the chunks depend on. Its "program_version" is database_program_version().
nlohmann::json database_spec(const Case& c, const aero::DatabaseGrid& grid, const std::array<bool, aero::kNumParts>& present,
                             const geometry::Mesh& mesh) {
  // An afterbody table's contents matter, not only its name.
  std::string afterbody_hash;
  if (c.afterbody.text.starts_with("table:")) afterbody_hash = fnv(slurp(c.afterbody.text.substr(6)));
  nlohmann::json spec = {{"grid", grid_json(grid, present)},
          {"flow", {{"gamma", grid.flow.gamma}, {"cp_max", c.cp_max_text.value_or("modified")}}},
          {"laws",
           {{"shadow", c.shadow_text}, {"leeward", c.leeward_text}, {"afterbody", c.afterbody.text},
            {"afterbody_table_fnv1a64", afterbody_hash}, {"damping", c.damping.value_or(true)}}},
          {"mesh", {{"fingerprint", aero::mesh_fingerprint(mesh)}, {"triangles", mesh.num_triangles()}}}};
  add_build_identity(spec);  // program_version (database_program_version()) and source_identity
  return spec;
}

}  // namespace

// Every value the case gives is checked before the folder is touched. Cheap: four attitudes'
// shadows, reused over the Mach numbers and CGs.
void check_finite_coefficients(const Case& c, const aero::DatabaseGrid& grid, const aero::NewtonianSolver& solver) {
  const std::string& file = c.file;
  std::vector<aero::AttitudeGeometry> corners;
  for (double alpha : {grid.alpha_rad.front(), grid.alpha_rad.back()})
    for (double beta : {grid.beta_rad.front(), grid.beta_rad.back()}) corners.push_back(solver.geometry(aero::Attitude{alpha, beta}));
  for (double mach : {grid.mach.front(), grid.mach.back()}) {
    aero::FlowCondition flow = grid.flow;
    flow.mach = mach;
    for (std::size_t i = 0; i < grid.refs.size(); ++i) {
      bool finite = true;
      for (const aero::AttitudeGeometry& g : corners) {
        const aero::Coefficients k = aero::evaluate(g, flow, grid.model, grid.refs[i]).total;
        finite = finite && k.CF_B.allFinite() && k.CM_B.allFinite();
      }
      if (finite) continue;
      const Eigen::Vector3d& cg = grid.refs[i].point_B;
      throw InputError(fmt::format(
          "{}: the coefficients at M {}, CG {} ({} {} {} m) are not finite: a value of the case is out of range "
          "(reference.cg_m, reference.area_m2 and length_m, flow.mach, flow.cp_max{}); nothing was written",
          file, rounded_text(mach), i, rounded_text(cg.x()), rounded_text(cg.y()), rounded_text(cg.z()),
          c.cp_max_text ? " = " + *c.cp_max_text : std::string()));
    }
  }
}

std::unique_ptr<DatabaseBody> database_body(const Case& c) {
  auto b = std::make_unique<DatabaseBody>();
  try {
    b->mesh = build_mesh(*c.body);
    b->solver.emplace(b->mesh, c.shadow);
  } catch (const InputError& e) {
    // A value's error under its key: a shape parameter's is body.parameters.KEY.
    if (e.field().empty()) throw InputError(c.file + ": [body]: " + e.what());
    const std::string key = case_key(e.field());
    throw InputError(c.file + ": " + (key != e.field() ? key : "body.parameters." + sweep_key(e.field())) + ": " +
                     e.message());
  }
  return b;
}

DampingTask database_damping(const aero::SplitBody& split, const Case& c, const aero::DatabaseGrid& grid, std::size_t i) {
  DampingTask t;
  aero::AeroCase ac{grid.flow, grid.model, grid.refs[i]};
  try {
    t.table = aero::build_damping_table(split, ac, c.afterbody.model, grid.mach);
  } catch (const InputError& e) {
    const Eigen::Vector3d& p = grid.refs[i].point_B;
    t.missing = fmt::format("CG {} ({} {} {} m): {}", i, p.x(), p.y(), p.z(), e.what());
  }
  return t;
}

DatabaseData compute_database(const Case& c) {
  DatabaseData d;
  d.grid = database_grid(c);
  check_database_budget(c, d.grid, false);
  const std::unique_ptr<DatabaseBody> body = database_body(c);
  const aero::DatabaseGrid& grid = d.grid;
  d.present = aero::parts_present(*body->solver);
  check_finite_coefficients(c, grid, *body->solver);
  for (std::size_t k = 0; k < grid.chunk_count(); ++k)
    d.chunks.emplace_back(fmt::format("chunk {}", k), aero::database_chunk_csv(*body->solver, grid, k));
  d.damping_on = c.damping.value_or(true);
  d.damping.resize(grid.refs.size());
  d.missing.resize(grid.refs.size());
  if (d.damping_on) {
    // One split body for every CG: it does not depend on the CG (each call takes the reference).
    std::optional<aero::SplitBody> split;
    for (std::size_t i = 0; i < grid.refs.size(); ++i) {
      if (!split) split.emplace(body->mesh, c.shadow);
      DampingTask t = database_damping(*split, c, grid, i);
      d.damping[i] = std::move(t.table);
      d.missing[i] = std::move(t.missing);
    }
  }
  return d;
}

DatabaseData load_database(const fs::path& dir) {
  const Manifest m = Manifest::read(dir);
  DatabaseData d;
  std::tie(d.grid, d.present) = grid_from_json(m.spec.at("grid"));
  d.damping_on = m.damping_tasks != 0;
  d.chunks = read_attitude_chunks(dir, m);
  DampingChunks dc = read_damping_chunks(dir, m, d.grid.refs.size());
  d.damping = std::move(dc.tables);
  for (const auto& why : dc.missing) d.missing.push_back(why.value_or(std::string()));
  return d;
}

std::vector<PerMachRow> per_mach_rows(const aero::DatabaseGrid& grid, const std::vector<aero::AeroTable>& tables,
                                      const std::vector<std::optional<aero::DampingTable>>& damping) {
  std::vector<PerMachRow> rows;
  const double nan = std::nan("");
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const auto trims = aero::table_trims(tables[i]);
    const Eigen::Vector3d& cg = grid.refs[i].point_B;
    for (const aero::TableTrim& t : trims) {
      aero::DampingRow d{};
      const bool have_d = damping[i].has_value();
      if (have_d) d = damping[i]->at(t.mach);
      PerMachRow r;
      r.cg_index = i;
      r.cg_m = cg;
      r.mach = t.mach;
      r.alpha_trim_deg = t.found ? t.alpha_rad / kDeg : nan;
      r.CL_trim = t.found ? t.CL : nan;
      r.CD_trim = t.found ? t.CD : nan;
      r.L_over_D_trim = t.found ? t.L_over_D : nan;
      r.Cm_alpha_per_rad = t.found ? t.Cm_alpha : nan;
      r.CL_alpha_per_rad = t.found ? t.CL_alpha : nan;
      r.damping_alpha_trim_deg = have_d ? d.alpha_trim_rad / kDeg : nan;
      r.Cmq_cV = have_d ? d.Cmq_cV : nan;
      r.Cmalphadot_cV = have_d ? d.Cmalphadot_cV : nan;
      r.Cmq_plus_Cmalphadot_cV = have_d ? d.Cmq_plus_Cmalphadot_cV() : nan;
      rows.push_back(r);
    }
  }
  return rows;
}

DatabaseRun run_database(const DatabaseRequest& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t shard_i = a.shard_index, shard_n = a.shard_count;
  (void)aero::shard_chunks(0, shard_i, shard_n);  // the shard's own check
  const Case c = read_case(a.case_file, fs::path(a.case_file).parent_path(), CaseJob::database);
  const aero::DatabaseGrid grid = database_grid(c);
  check_database_budget(c, grid, true);
  fs::path dir(a.out_dir);
  if (a.out_dir.empty()) {
    dir = a.case_file;
    dir = dir.extension() == ".toml" ? dir.replace_extension("") : fs::path(a.case_file + ".database");
  }

  const std::unique_ptr<DatabaseBody> body = database_body(c);
  const geometry::Mesh& mesh = body->mesh;
  const aero::NewtonianSolver& solver = *body->solver;
  const auto present = aero::parts_present(solver);
  const bool damping = c.damping.value_or(true);
  check_finite_coefficients(c, grid, solver);

  Manifest m;
  m.attitude_chunks = grid.chunk_count();
  m.damping_tasks = damping ? grid.refs.size() : 0;
  m.spec = database_spec(c, grid, present, mesh);
  m.spec_hash = job_spec_hash(m.spec);
  m.outputs = {{"csv", c.outputs.csv}, {"daveml", c.outputs.daveml}, {"jsbsim", c.outputs.jsbsim}, {"tables", c.outputs.tables}};
  m.created = today_utc();
  m.sidecar = {{"name", c.name},
               {"description", c.description},
               {"program", "capsule"},
               {"version", kVersion},
               {"source_identity", source_identity()},
               {"command", a.command},
               {"case_file", a.case_file},
               {"case_file_fnv1a64", fnv(slurp(a.case_file))},
               {"body", body_name(*c.body)},
               {"mesh", m.spec["mesh"]},
               {"parts", parts_json(mesh)},
               {"reference",
                {{"area_m2", grid.refs[0].area_m2}, {"length_m", grid.refs[0].length_m}, {"cgs_m", m.spec["grid"]["refs"]}}},
               {"flow", m.spec["flow"]},
               {"laws", m.spec["laws"]},
               {"conventions",
                {{"axes", "body axes B: origin at the heat-shield apex, x_B forward out of the heat shield along the axis, "
                          "z_B toward the CG offset, y_B completing a right-handed frame (docs/notation.md)"},
                 {"attitude", "v_B = V (cos a cos b, sin b, sin a cos b); alpha and beta in degrees in the files"},
                 {"coefficients", "C_A = -F_x/(qS), C_Y = F_y/(qS), C_N = -F_z/(qS); C_l, C_m, C_n = M/(qSc) about the CG; "
                                  "C_L, C_D, C_C in wind axes; a capsule trimmed at alpha > 0 has C_L < 0 (lift toward +z_B)"},
                 {"rates", "C_mq + C_malphadot non-dimensional with c/V (TR-651), moments with S c"}}}};

  JobRequest job;
  job.dir = dir;
  job.manifest = m.json();
  job.resume = a.resume;
  job.shard = {shard_i, shard_n};
  job.max_tasks = a.max_chunks;
  job.keep = [](nlohmann::json& fresh, const nlohmann::json& old) { fresh["created"] = old.at("created"); };
  job.progress = a.progress;
  // One split body for every CG: it does not depend on the CG (each call takes the reference).
  std::optional<aero::SplitBody> split;
  job.compute = [&](std::size_t k, const fs::path& file) {
    if (k < m.attitude_chunks) {
      capsule::write_file_atomically(file, aero::database_chunk_csv(solver, grid, k));
      return;
    }
    const std::size_t i = k - m.attitude_chunks;
    if (!split) split.emplace(mesh, c.shadow);  // a mesh without its parts fails the run, as before
    const DampingTask t = database_damping(*split, c, grid, i);
    if (t.table) {
      t.table->write(file);
    } else {
      // No stable trim for this CG (on the axis, say) or a Mach the separated-flow model cannot
      // take: the database is still whole; its damping column for this CG is empty.
      if (a.warning) a.warning("laws.damping: no damping table for " + t.missing);
      capsule::write_file_atomically(file, std::string(kNoDamping) + t.missing + "\n");
    }
  };
  const JobState state = run_job(database_kind(), job);
  m.created = state.manifest.at("created");
  const std::size_t computed = state.computed, have = state.done;
  DatabaseRun r;
  r.complete = state.complete;
  nlohmann::json side;
  if (r.complete) side = finalize(dir, m, a.threads);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.rows = grid.attitude_count() * grid.mach.size() * grid.refs.size();
  r.summary = {{"output_dir", dir.string()},
               {"complete", r.complete},
               {"tasks_total", m.tasks()},
               {"tasks_done", have},
               {"tasks_computed_now", computed},
               {"shard", fmt::format("{}/{}", shard_i, shard_n)},
               {"rows", r.rows},
               {"seconds", secs},
               {"files", r.complete ? side["files"] : nlohmann::json::array()}};
  r.name = c.name;
  r.body = body_name(*c.body);
  r.mach = grid.mach.size();
  r.alpha = grid.alpha_rad.size();
  r.beta = grid.beta_rad.size();
  r.cgs = grid.refs.size();
  r.attitude_chunks = m.attitude_chunks;
  r.chunk_attitudes = grid.chunk_attitudes;
  r.damping_tasks = m.damping_tasks;
  r.computed = computed;
  r.done = have;
  r.total = m.tasks();
  r.pending = state.pending;
  if (r.complete) r.files = side["files"].get<std::vector<std::string>>();
  r.output_dir = dir.string();
  return r;
}

MergeRun merge_databases(const MergeRequest& a) {
  const fs::path out(a.out_dir);
  const JobMerge merged = merge_job(database_kind(), a.dirs, out, [&a](nlohmann::json& mj) {
    mj["sidecar"]["command"] = "capsule database merge -o " + a.out_dir;
  });
  const Manifest m = Manifest::from_json(merged.manifest);
  const std::size_t copied = merged.copied;
  const nlohmann::json side = finalize(out, m, a.threads);
  MergeRun r;
  r.tasks = m.tasks();
  r.files = side["files"].get<std::vector<std::string>>();
  r.summary = {{"output_dir", out.string()}, {"complete", true}, {"tasks_total", m.tasks()}, {"copied", copied},
               {"files", side["files"]}};
  return r;
}

}  // namespace capsule::studies
