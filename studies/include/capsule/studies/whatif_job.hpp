#pragma once
// The what-if job (docs/whatif.md): reads a what-if case (capsule/studies/case.hpp), runs its
// sweep (run_whatif) and its deorbit variations (run_deorbit_study), and writes into one folder
// whatif.csv, whatif_cm_alpha.csv, whatif_deorbit.csv, the gnuplot figures (whatif_trim.png,
// whatif_cg_map*.png, whatif_cm_alpha.png, whatif_deorbit.png) and whatif.json, the data first,
// each file whole or absent (temporary and rename).
//
// The job runs through the job engine (capsule/studies/job.hpp), as the database does: the sweep's
// points are cut into chunks of [sweep] chunk_points (whatif_chunk_points), each chunk's per-point
// results one file of DIR/chunks (every double in its shortest round-trip decimal), the deorbit
// rows one more task; DIR/manifest.json holds the spec and its hash. A run resumes (--resume),
// computes one shard (k mod N) or stops after K tasks; merge_whatif joins shard folders. The
// outputs are assembled from the chunks in order, so they are byte-identical however the chunks
// were computed (whatif.json's command, threads, output_dir and summary.elapsed_s aside).
//
// Errors: capsule::InputError naming the case file and its key (the reader's), or about the
// field "output" (the folder: not creatable, not writable, in use, a figure gnuplot could not
// draw), "resume" (a folder of another case or build); "merge: ..." for shards of different cases.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "capsule/studies/case.hpp"
#include "capsule/studies/job.hpp"
#include "capsule/studies/whatif.hpp"

namespace capsule::studies {

struct WhatIfRequest {
  std::string case_file;
  std::string out_dir;                ///< empty: the case file's stem, in the current folder
  bool plots = true;                  ///< false: the tables and the JSON only
  std::vector<std::string> command;   ///< the command line, recorded in whatif.json
  int threads = 1;                    ///< the worker threads, recorded in whatif.json
  WhatIfProgress progress;            ///< points computed by this run, of those it computes; may be empty
  bool resume = false;                ///< keep the chunks of an earlier run of the same case and build
  Shard shard;                        ///< compute the tasks k with k mod count == index
  std::optional<long long> max_chunks;  ///< stop after computing this many tasks (>= 1)
};

struct WhatIfRun {
  Case c;
  std::string title;                  ///< the case's title, else the file's stem
  std::filesystem::path dir;
  std::optional<WhatIfResult> result;  ///< when the case has a [body] and the run is complete
  std::vector<DeorbitPoint> deorbit;   ///< when it has a [deorbit] and the run is complete
  nlohmann::json json;                 ///< whatif.json's contents (complete), else `summary`
  std::vector<std::string> outputs;    ///< the files written, whatif.json last (none unless complete)
  double elapsed_s = 0.0;              ///< the computation, the outputs aside
  /// Every task in DIR/chunks: the outputs were written. A shard (or a run stopped by max_chunks)
  /// that is not complete writes only its chunks and the manifest.
  bool complete = false;
  /// The job's state: output_dir, complete, tasks_total, tasks_done, tasks_computed_now, shard,
  /// points_total, chunk_points, seconds (the command's --json adds whatif.json's keys when complete).
  nlohmann::json summary;
  std::size_t tasks_total = 0, tasks_done = 0, tasks_computed = 0, tasks_pending = 0;
};

/// The points per chunk of a what-if case: [sweep] chunk_points, else whole shape points (every
/// CG point of one shape, where one mesh serves) holding at least 16 points; 256 when one shape
/// point alone has more CG points than that.
std::size_t whatif_chunk_points(const Case& c);

struct WhatIfMergeRequest {
  std::vector<std::string> dirs;  ///< the shard folders
  std::string out_dir;
  bool plots = true;
  int threads = 1;  ///< recorded in whatif.json
};
struct WhatIfMerge {
  nlohmann::json json;                ///< whatif.json's contents
  nlohmann::json summary;             ///< output_dir, complete, tasks_total, copied, files
  std::string title;
  std::size_t tasks = 0, copied = 0;
  std::vector<std::string> outputs;   ///< the files written, whatif.json last
};
/// Joins the shard folders of one case and build into `out_dir` and writes the outputs, byte for
/// byte those of a single run. InputError for folders of different cases (or builds) or a task no
/// shard holds.
WhatIfMerge merge_whatif(const WhatIfMergeRequest& request);

/// What a what-if case computes, without files: its sweep (run_whatif, when it has a [body]) and
/// its deorbit variations (run_deorbit_study, when it has a [deorbit]).
struct WhatIfComputation {
  std::optional<WhatIfResult> result;
  std::vector<DeorbitPoint> deorbit;
  double elapsed_s = 0.0;  ///< the computation's wall time, s
};
/// Computes an already-read what-if case (read_case or read_case_text with CaseJob::whatif).
/// InputError "FILE: [section] key: message" (Case::file; whatif_message's words) for a value
/// the sweep or the deorbit study refuses; a message already naming the file is kept whole.
WhatIfComputation compute_whatif(const Case& c, const WhatIfProgress& progress = {});

/// Reads and checks the case file, prepares and locks the folder, computes this run's chunks
/// (run_whatif on the sub-grids of each chunk of points) and, when every chunk is there, writes
/// the outputs assembled from them.
WhatIfRun run_whatif_job(const WhatIfRequest& request);

/// Up to `n` indices spread evenly over 0..size-1 (all of them when size <= n).
std::vector<std::size_t> spread(std::size_t size, std::size_t n);

}  // namespace capsule::studies
