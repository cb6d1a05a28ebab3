#pragma once
// The database job (docs/database.md): an aerodynamic database over Mach x alpha x beta x CG
// from a case (capsule/studies/case.hpp), cut into tasks: chunks of attitudes
// (aero::database_chunk_csv) and one damping table per CG. Each finished task is a file under
// DIR/chunks, written whole; DIR/manifest.json records what the chunks belong to (the spec and
// its FNV-1a hash: grid, flow, laws, mesh fingerprint, program version). A run resumes where it
// stopped, shards split the tasks by k mod N, merge joins shard folders; the outputs
// (database.csv, per_mach.csv, the tables, DAVE-ML and JSBSim files, database.json) are
// assembled from the chunks in order, so they are byte-identical however the chunks were
// computed. One run at a time per folder (an advisory flock on DIR/.lock).
//
// Errors: capsule::InputError naming the case file (its reader's), or a request's field:
// "output" (the folder), "resume" (a folder of another case).
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace capsule::studies {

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
