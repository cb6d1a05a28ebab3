// capsule whatif CASE.toml [-o DIR] [--json] [--no-plots] [--resume] [--shard I/N] [--max-chunks K]
// | capsule whatif merge -o DIR SHARD_DIR...: shape and CG what-if sweeps and the deorbit's dV and
// phi variations (issue 8; docs/whatif.md has the case file's schema). The job
// (capsule/studies/whatif_job.hpp, on the job engine of capsule/studies/job.hpp) reads the case,
// computes its chunks and writes the CSV, the JSON and the figures; this file reads the flags,
// shows the progress and prints the summary.

#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <fmt/ranges.h>

#include "capsule/aero/flow.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/studies/whatif_job.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace capsule::cli {
namespace {

namespace fs = std::filesystem;
using studies::SweepAxis;
using studies::spread;
constexpr double km = 1e3;

struct WhatIfArgs {
  std::string case_file;
  std::string out_dir;
  bool json = false;
  bool no_plots = false;
  bool resume = false;
  std::string shard;
  std::optional<long long> max_chunks;
};

struct WhatIfMergeArgs {
  std::vector<std::string> dirs;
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


void run_whatif_command(const WhatIfArgs& a) {
  studies::WhatIfRequest rq;
  rq.case_file = a.case_file;
  rq.out_dir = a.out_dir;
  rq.plots = !a.no_plots;
  rq.command = command_line();
  rq.threads = active_threads();
  auto progress = std::make_shared<studies::TerminalProgress>("points");
  rq.progress = [progress](std::size_t d, std::size_t t) { (*progress)(d, t); };
  const studies::JobFlags flags = studies::parse_job_flags(a.shard, a.max_chunks);
  rq.shard = flags.shard;
  rq.resume = a.resume;
  rq.max_chunks = a.max_chunks;
  const studies::WhatIfRun run = studies::with_output_flag([&] { return studies::run_whatif_job(rq); });
  if (!run.complete) {
    if (a.json) {
      print_json(run.summary);
      return;
    }
    fmt::print("{} ({}): computed {} chunks now, {} of {} done{}\n", run.title, a.case_file, run.tasks_computed, run.tasks_done,
               run.tasks_total, rq.shard.count > 1 ? fmt::format(" (shard {}/{})", rq.shard.index, rq.shard.count) : "");
    if (rq.shard.count > 1)
      fmt::print("  this shard's chunks are in {}/chunks; join the shards with `capsule whatif merge`\n", run.dir.string());
    else
      fmt::print("  incomplete: run again with --resume to continue\n");
    return;
  }
  const studies::Case& pc = run.c;
  const fs::path case_path(a.case_file);
  const auto& res = run.result;
  const auto& deorbit = run.deorbit;
  const auto& j = run.json;
  const std::string& title = run.title;
  const double elapsed = run.elapsed_s;
  const fs::path& dir = run.dir;
  if (a.json) {
    nlohmann::json out = j;  // whatif.json and the job's state
    for (const auto& [k, v] : run.summary.items())
      if (k != "files") out[k] = v;
    print_json(out);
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
  fmt::print("  wrote {} into {} in {:.2f} s\n", fmt::format("{}", fmt::join(run.outputs, ", ")), dir.string(), elapsed);
}

void run_whatif_merge(const WhatIfMergeArgs& a) {
  if (a.dirs.empty()) throw UsageError("whatif merge: give the shard folders");
  if (a.out_dir.empty()) throw UsageError("whatif merge: give the output folder with -o");
  const studies::WhatIfMerge r =
      studies::with_output_flag([&] { return studies::merge_whatif({a.dirs, a.out_dir, !a.no_plots, active_threads()}); });
  if (a.json) {
    nlohmann::json out = r.json;
    for (const auto& [k, v] : r.summary.items())
      if (k != "files") out[k] = v;
    print_json(out);
    return;
  }
  fmt::print("{}: merged {} folders into {}/ ({} tasks, {} copied): {}\n", r.title, a.dirs.size(), a.out_dir, r.tasks, r.copied,
             fmt::format("{}", fmt::join(r.outputs, ", ")));
}

}  // namespace


void add_whatif_command(CLI::App& app) {
  auto wa = std::make_shared<WhatIfArgs>();
  CLI::App* w = app.add_subcommand("whatif", "what-if sweeps over shape parameters and CG, and the deorbit's dV and phi "
                                             "(TOML case file; docs/whatif.md)");
  add_threads_option(*w);
  w->add_option("case", wa->case_file, "the case file (TOML)");
  w->add_option("-o,--output", wa->out_dir, "output folder (default: the case file's name, in the current folder)");
  w->add_flag("--json", wa->json, "one JSON object on stdout (the whatif.json written)");
  w->add_flag("--no-plots", wa->no_plots, "write the tables and the JSON only");
  w->add_flag("--resume", wa->resume, "continue an interrupted run in the output folder");
  w->add_option("--shard", wa->shard, "compute only shard I of N (0 <= I < N): chunks k with k mod N = I");
  w->add_option("--max-chunks", wa->max_chunks, "stop after computing this many chunks (resume later)");
  auto ma = std::make_shared<WhatIfMergeArgs>();
  CLI::App* mg = w->add_subcommand("merge", "join the shard folders of one what-if case");
  mg->add_option("dirs", ma->dirs, "the shard folders")->required();
  mg->add_option("-o,--output", ma->out_dir, "the merged what-if's folder")->required();
  mg->add_flag("--json", ma->json, "one JSON object on stdout (the whatif.json written)");
  mg->add_flag("--no-plots", ma->no_plots, "write the tables and the JSON only");
  mg->callback([ma] { run_whatif_merge(*ma); });
  w->callback([w, wa] {
    if (w->got_subcommand("merge")) return;
    if (wa->case_file.empty()) throw UsageError("whatif: give the case file (or `whatif merge`)");
    run_whatif_command(*wa);
  });
}

}  // namespace capsule::cli
