// capsule database CASE.toml [-o DIR] [--resume] [--shard I/N] | capsule database merge -o DIR SHARD...
//
// An aerodynamic database over Mach x alpha x beta x CG from a TOML case file (docs/database.md).
// The job (chunks, manifest, resume, shards, merge, the outputs) is studies::run_database
// (capsule/studies/database_job.hpp); this file reads the flags, shows the progress and prints.
#include <optional>
#include <string_view>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <sstream>

#include <fmt/core.h>
#include <fmt/ranges.h>

#include "capsule/common/error.hpp"
#include "capsule/studies/database_job.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace capsule::cli {
namespace {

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

void run_database(const DatabaseArgs& a) {
  studies::DatabaseRequest rq;
  const studies::JobFlags flags = studies::parse_job_flags(a.shard, a.max_chunks);
  rq.shard_index = flags.shard.index;
  rq.shard_count = flags.shard.count;
  rq.case_file = a.case_file;
  rq.out_dir = a.out_dir;
  rq.resume = a.resume;
  rq.max_chunks = a.max_chunks;
  rq.command = command_line(a);
  rq.threads = active_threads();
  // A bar on stderr when it is a terminal: tasks done, rate, time left.
  auto bar = std::make_shared<studies::TerminalProgress>("chunks");
  rq.progress = [bar](std::size_t done, std::size_t total) { (*bar)(done, total); };
  rq.warning = [](const std::string& w) { fmt::print(stderr, "warning: {}\n", w); };
  const studies::DatabaseRun r = studies::with_output_flag([&] { return studies::run_database(rq); });
  if (isatty(2) && r.computed < r.pending) fmt::print(stderr, "\n");
  if (a.json) {
    print_json(r.summary);
    return;
  }
  fmt::print("database '{}' ({}): {} Mach x {} alpha x {} beta x {} CG = {} rows, {} chunks of {} attitudes{}\n", r.name,
             r.body, r.mach, r.alpha, r.beta, r.cgs, r.rows, r.attitude_chunks, r.chunk_attitudes,
             r.damping_tasks ? fmt::format(" and {} damping tasks", r.damping_tasks) : std::string());
  fmt::print("  computed {} now, {} of {} done, {:.2f} s{}\n", r.computed, r.done, r.total, r.summary["seconds"].get<double>(),
             rq.shard_count > 1 ? fmt::format(" (shard {}/{})", rq.shard_index, rq.shard_count) : std::string());
  if (r.complete) fmt::print("  written to {}/: {}\n", r.output_dir, fmt::format("{}", fmt::join(r.files, ", ")));
  else if (rq.shard_count > 1) fmt::print("  this shard's chunks are in {}/chunks; join the shards with `capsule database merge`\n", r.output_dir);
  else fmt::print("  incomplete: run again with --resume to continue\n");
}

void run_merge(const MergeArgs& a) {
  if (a.dirs.empty()) throw UsageError("merge: give the shard folders");
  if (a.out_dir.empty()) throw UsageError("merge: give the output folder with -o");
  const studies::MergeRun r = studies::with_output_flag([&] { return studies::merge_databases({a.dirs, a.out_dir, active_threads()}); });
  if (a.json) {
    print_json(r.summary);
    return;
  }
  fmt::print("merged {} folders into {}/ ({} tasks): {}\n", a.dirs.size(), a.out_dir, r.tasks, fmt::format("{}", fmt::join(r.files, ", ")));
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
