#pragma once
// The database job (docs/database.md): an aerodynamic database over Mach x alpha x beta x CG
// from a case (capsule/studies/case.hpp), cut into tasks: chunks of attitudes
// (aero::database_chunk_csv) and one damping table per CG. Each finished task is a file under
// DIR/chunks, written whole; DIR/manifest.json records what the chunks belong to (the spec and
// its FNV-1a hash: grid, flow, laws, mesh fingerprint, program version). A run resumes where it
// stopped, shards split the tasks by k mod N, merge joins shard folders; the outputs
// (database.csv, per_mach.csv, the tables, DAVE-ML and JSBSim files, database.json) are
// assembled from the chunks in order, so they are byte-identical however the chunks were
// computed. One run at a time per folder (an advisory flock on DIR/.lock). The folder's
// machinery (manifest, hash, resume, shards, lock, merge, staged outputs) is the job engine's
// (capsule/studies/job.hpp), shared with the what-if job.
//
// Errors: capsule::InputError naming the case file (its reader's), or a request's field:
// "output" (the folder), "resume" (a folder of another case).
#include <array>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "capsule/aero/damping.hpp"
#include "capsule/aero/database.hpp"
#include "capsule/studies/case.hpp"
#include "capsule/studies/job.hpp"

namespace capsule::studies {

// ---- the pieces of the job (the program's run_database and the Python module's in-memory run) --

/// The grid of a database case: every Mach, angle (deg as given, and rad) and CG the file gives
/// (a named case gives the CG when the file does not), the flow, the laws, the chunk size.
/// InputError "FILE: ..." for a CG or reference quantities not given (never guessed), and the
/// flow's, reference's and grid's checks relabelled as the file's keys ("FILE: KEY: message").
aero::DatabaseGrid database_grid(const Case& c);

/// The budgets (common/budget.hpp) of a grid: its rows (Mach x alpha x beta x CG) and, with
/// `files`, the files the outputs take (four per CG and three more; a run without a folder has
/// none). InputError "FILE: KEY: message".
void check_database_budget(const Case& c, const aero::DatabaseGrid& grid, bool files);

/// The body a database is computed on: the case's mesh and the panel solver on it (its shadow
/// law). The solver refers to the mesh: the two live together, not moved (hence the pointer).
struct DatabaseBody {
  geometry::Mesh mesh;
  std::optional<aero::NewtonianSolver> solver;
};
/// Builds the case's body. InputError "FILE: [body]: ..." for a body error without a field, else
/// "FILE: KEY: message" (a shape parameter's key is body.parameters.KEY).
std::unique_ptr<DatabaseBody> database_body(const Case& c);

/// Checks, before anything is written, that the coefficients at the grid's corner attitudes, at
/// its lowest and highest Mach, are finite for every CG (a CG 1e308 m away, cp_max = 1e308 or
/// Mach 1e308 pass each value's own check and make infinite moments). InputError "FILE: the
/// coefficients at M .., CG i (x y z m) are not finite: ...; nothing was written".
void check_finite_coefficients(const Case& c, const aero::DatabaseGrid& grid, const aero::NewtonianSolver& solver);

/// One CG's damping task: its damping table over the grid's Mach numbers, or, when there is none
/// (no stable trim for this CG, a Mach the separated-flow model cannot take), the reason
/// "CG i (x y z m): what()" and no table (the database is still whole; its damping column for
/// this CG is empty). Other errors (a mesh without its parts in `split`) propagate.
struct DampingTask {
  std::optional<aero::DampingTable> table;
  std::string missing;  ///< empty when there is a table
};
DampingTask database_damping(const aero::SplitBody& split, const Case& c, const aero::DatabaseGrid& grid, std::size_t cg_index);

/// A whole database: the rows of its attitude chunks (aero::database_chunk_csv, in order), and
/// per CG a damping table or the reason it has none.
struct DatabaseData {
  aero::DatabaseGrid grid;  ///< from a folder: the manifest's (angles, Mach, CGs, chunking; no flow or laws)
  std::array<bool, aero::kNumParts> present{};  ///< the parts the mesh has (their columns in the rows)
  /// (name, CSV rows without a header) per chunk; the name is what messages call it: "chunk K"
  /// in memory, the file's path when read from a folder.
  std::vector<std::pair<std::string, std::string>> chunks;
  std::vector<std::optional<aero::DampingTable>> damping;  ///< per CG; all empty without damping
  std::vector<std::string> missing;                       ///< per CG: empty, or why it has no damping table
  bool damping_on = true;                                  ///< laws.damping (default true)
};

/// What run_database computes, in memory, without a folder: database_grid, the rows budget,
/// database_body, check_finite_coefficients, every chunk and every damping task. Throws what
/// those throw.
DatabaseData compute_database(const Case& c);

/// A finished database folder read back (its manifest.json and chunks/, whatever their layout):
/// what compute_database returns, the chunks named by their files. InputError for a folder
/// without a manifest, a manifest of another format, or a chunk that cannot be read.
DatabaseData load_database(const std::filesystem::path& dir);

/// One row of per_mach.csv: per CG and Mach, the table's stable trim (aero::table_trims) and
/// its slopes, and the damping table at that Mach. NaN where there is no trim or no damping
/// table. Angles deg, slopes per rad, rates non-dimensional with c/V.
struct PerMachRow {
  std::size_t cg_index = 0;
  Eigen::Vector3d cg_m = Eigen::Vector3d::Zero();  ///< body axes, m
  double mach = 0, alpha_trim_deg = 0, CL_trim = 0, CD_trim = 0, L_over_D_trim = 0, Cm_alpha_per_rad = 0,
         CL_alpha_per_rad = 0, damping_alpha_trim_deg = 0, Cmq_cV = 0, Cmalphadot_cV = 0, Cmq_plus_Cmalphadot_cV = 0;
};
/// per_mach.csv's rows, CG by CG, Mach by Mach (tables[i] and damping[i] are CG i of `grid`).
std::vector<PerMachRow> per_mach_rows(const aero::DatabaseGrid& grid, const std::vector<aero::AeroTable>& tables,
                                      const std::vector<std::optional<aero::DampingTable>>& damping);

// ---- the job -----------------------------------------------------------------------------------

struct DatabaseRequest {
  std::string case_file;
  std::string out_dir;  ///< empty: the case file's name without ".toml" (or with ".database")
  bool resume = false;  ///< keep the chunks of an earlier run of the same case
  std::size_t shard_index = 0, shard_count = 1;  ///< compute the tasks k with k mod count == index
  std::optional<long long> max_chunks;           ///< stop after computing this many tasks (>= 1)
  std::string command;  ///< the command line, recorded in database.json
  int threads = 1;      ///< the worker threads, recorded in database.json
  /// After each task computed (done of total, this shard's); and a warning's text (a CG without
  /// a damping table). Either may be empty.
  std::function<void(std::size_t done, std::size_t total)> progress;
  std::function<void(const std::string&)> warning;
};

/// What a run did. `summary` is the program's JSON (output_dir, complete, tasks_total,
/// tasks_done, tasks_computed_now, shard, rows, seconds, files).
struct DatabaseRun {
  nlohmann::json summary;
  std::string name, body;
  std::size_t mach = 0, alpha = 0, beta = 0, cgs = 0, rows = 0;
  std::size_t attitude_chunks = 0, chunk_attitudes = 0, damping_tasks = 0;
  std::size_t computed = 0, done = 0, total = 0, pending = 0;
  bool complete = false;
  std::vector<std::string> files;  ///< written when complete
  std::string output_dir;
};

DatabaseRun run_database(const DatabaseRequest& request);

struct MergeRequest {
  std::vector<std::string> dirs;
  std::string out_dir;
  int threads = 1;
};
struct MergeRun {
  nlohmann::json summary;  ///< output_dir, complete, tasks_total, copied, files
  std::size_t tasks = 0;
  std::vector<std::string> files;
};

/// Joins shard folders of one case into `out_dir` (chunks already there count if they belong to
/// the same case) and assembles the outputs. InputError for folders of different cases or a
/// task no shard holds.
MergeRun merge_databases(const MergeRequest& request);

/// The program version the resume hash depends on: a run of another version starts afresh.
std::string database_program_version();

}  // namespace capsule::studies
