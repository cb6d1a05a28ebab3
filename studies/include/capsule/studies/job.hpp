#pragma once
// The job engine shared by `capsule database` and `capsule whatif` (docs/database.md, "Long
// runs"; docs/whatif.md): a job is a list of tasks, each computed into one file of DIR/chunks
// written whole (a temporary, then a rename); DIR/manifest.json records what the chunks belong to
// (the job's spec and its FNV-1a hash, the spec carrying the program version and the build's
// source identity). A run resumes where it stopped and refuses a folder of another case or build,
// shards split the tasks by k mod N, one run at a time holds DIR/.lock (an advisory flock), merge
// joins the chunks of shard folders of one case, and the outputs of a finished run are staged in
// DIR/.finalize and moved in together, the job's marker file (database.json, whatif.json) last.
//
// The engine knows nothing of what a task computes or how the outputs are assembled: the job
// gives those as functions (JobKind, JobRequest). Errors: capsule::InputError, about the field
// "output" (the folder: not creatable, not writable, in use), "resume" (a folder of another case
// or build), or without a field ("merge: ..." and a manifest that cannot be read).
#include <cstddef>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <chrono>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "capsule/common/error.hpp"

namespace capsule::studies {

/// A shard "I/N": compute the tasks k with k mod count == index.
struct Shard {
  std::size_t index = 0, count = 1;
};
/// Parses "I/N", digits only on both sides (a sign or a space would read as a huge unsigned
/// number), 0 <= I < N. InputError(what, "expected I/N with 0 <= I < N (e.g. EXAMPLE), got
/// 'TEXT'") otherwise: what() is "WHAT: expected ...".
Shard parse_shard(std::string_view text, std::string_view what, std::string_view example = "3/8");

/// The programs' job flags, checked: `--shard I/N` (empty: all of it) and `--max-chunks K` (K >= 1).
/// InputError without a field: "--shard: expected I/N ..." (parse_shard's), "--max-chunks: must
/// be at least 1, got K".
struct JobFlags {
  Shard shard;
  std::optional<long long> max_tasks;
};
JobFlags parse_job_flags(const std::string& shard, const std::optional<long long>& max_chunks);

/// Runs `f`; an InputError about the field "output" (the job's folder) becomes "-o: message", the
/// programs' flag for it.
template <class F>
auto with_output_flag(F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    if (e.field() == "output") throw InputError("-o: " + e.message());
    throw;
  }
}

/// What kind of job a folder holds.
struct JobKind {
  std::string noun;     ///< "database", "what-if": the word of the messages
  std::string format;   ///< the manifest's "format"
  std::string depends;  ///< what the spec covers, for the resume message ("grid, laws, mesh, program version or source")
  std::string marker;   ///< the finished run's JSON (database.json): removed first, written last
  /// A finished run's other outputs, by file name in DIR (removed when new ones move in).
  std::function<bool(const std::string& name)> is_output;
  /// The chunk file names of a manifest's tasks, in task order; throws (any std::exception) for a
  /// manifest the job cannot read, which makes it "not a NOUN manifest".
  std::function<std::vector<std::string>(const nlohmann::json& manifest)> task_files;
};

/// Adds the build to a spec: "program_version" (the CMake project version) and "source_identity"
/// (as `capsule version` prints it), so that a resume or merge by another build is refused.
void add_build_identity(nlohmann::json& spec);
/// The spec's hash as the manifest holds it: FNV-1a 64 of spec.dump(), 16 hex digits.
std::string job_spec_hash(const nlohmann::json& spec);

/// Reads a folder's file (a chunk, a manifest) whole; InputError naming it when it cannot be read
/// ("NOUN file").
std::string read_job_file(const std::filesystem::path& file, const JobKind& kind);

/// DIR/manifest.json, checked: its format, its spec_hash, kind.task_files. InputError "'DIR' holds
/// no NOUN run (no manifest.json)" or "'FILE': not a NOUN manifest (why)".
nlohmann::json read_job_manifest(const std::filesystem::path& dir, const JobKind& kind);

struct JobRequest {
  std::filesystem::path dir;
  /// The new run's manifest: "format", "spec", "spec_hash" and the job's own keys. The engine
  /// adds "shard" ("I/N") when it writes it.
  nlohmann::json manifest;
  bool resume = false;
  Shard shard;
  std::optional<long long> max_tasks;  ///< stop after computing this many tasks (>= 1)
  /// On a resume, what the earlier manifest keeps (the database's creation date). May be empty.
  std::function<void(nlohmann::json& manifest, const nlohmann::json& earlier)> keep;
  /// Before computing: this shard's tasks still to do (those this run will compute: at most
  /// max_tasks), and how many of its tasks are done. May be empty.
  std::function<void(const std::vector<std::size_t>& to_compute, std::size_t done)> start;
  /// Computes task k and writes it whole to `file` (capsule::write_file_atomically).
  std::function<void(std::size_t k, const std::filesystem::path& file)> compute;
  /// After each task computed: this shard's tasks done, of its total. May be empty.
  std::function<void(std::size_t done, std::size_t total)> progress;
};

struct JobState {
  nlohmann::json manifest;  ///< as written (with "shard")
  std::vector<std::string> task_files;
  std::size_t total = 0;     ///< the job's tasks, every shard's
  std::size_t done = 0;      ///< of them, in DIR/chunks now
  std::size_t computed = 0;  ///< by this run
  std::size_t pending = 0;   ///< this shard's tasks that were missing when this run started
  bool complete = false;     ///< every task done: the job assembles its outputs
  std::string shard;         ///< "I/N"
};

/// Prepares DIR (DIR/chunks, writable, the temporaries of a killed write removed), locks it,
/// checks a resume (InputError "resume": "'DIR' holds a run of a different case (DEPENDS
/// differ)"), or discards an earlier run's chunks, writes the manifest, and computes this shard's
/// missing tasks in order. The caller checks its inputs before: a refused case touches no folder.
JobState run_job(const JobKind& kind, const JobRequest& request);

struct JobMerge {
  nlohmann::json manifest;  ///< the first folder's, after `edit`, with "shard": "merged"
  std::vector<std::string> task_files;
  std::size_t copied = 0;
};
/// Joins shard folders of one case into `out` (chunks already there count if `out` holds the same
/// case; else its earlier outputs and chunks go), after which every task is in out/chunks.
/// InputError "merge: 'D' holds a run of a different case than 'D0'" or "merge: no shard holds
/// chunk K ('FILE'); ...". `edit` may change the manifest written (the command recorded).
JobMerge merge_job(const JobKind& kind, const std::vector<std::string>& dirs, const std::filesystem::path& out,
                   const std::function<void(nlohmann::json& manifest)>& edit = {});

/// The outputs of a finished run, written into DIR/.finalize first; commit() replaces the earlier
/// outputs only when all the new ones are complete (a failed assembly leaves them as they were).
class JobOutputs {
 public:
  explicit JobOutputs(std::filesystem::path dir);
  /// The staged path of output `name`, for writers that take a path; `name` is recorded.
  std::filesystem::path stage(const std::string& name);
  /// Writes output `name` whole.
  void put(const std::string& name, std::string_view bytes);
  /// The outputs recorded, in order.
  const std::vector<std::string>& files() const { return files_; }
  /// The earlier outputs go (the marker first), the staged ones move in, and the marker is written
  /// last with the text `marker(files)` returns (`files`: every output, the marker last).
  /// Returns `files`.
  std::vector<std::string> commit(const JobKind& kind,
                                  const std::function<std::string(const std::vector<std::string>& files)>& marker);

 private:
  std::filesystem::path dir_, stage_;
  std::vector<std::string> files_;
};

/// A progress bar on stderr when it is a terminal (else nothing): "[####  ] 3/10 UNIT, 1.2/s,
/// 5 s left". Callable from several threads; at most five updates a second but the last.
class TerminalProgress {
 public:
  explicit TerminalProgress(std::string unit);
  void operator()(std::size_t done, std::size_t total);

 private:
  std::string unit_;
  bool on_;
  std::mutex m_;
  std::optional<std::size_t> start_done_;
  std::chrono::steady_clock::time_point t0_, last_{};
};

}  // namespace capsule::studies
