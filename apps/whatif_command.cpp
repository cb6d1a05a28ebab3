// capsule whatif CASE.toml [-o DIR] [--json]: shape and CG what-if sweeps and the deorbit's dV and
// phi variations (issue 8; docs/whatif.md has the case file's schema). The job
// (capsule/studies/whatif_job.hpp) reads the case, computes and writes the CSV, the JSON and the
// figures; this file reads the flags, shows the progress and prints the summary.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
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
};

/// The command line as the process got it (Linux /proc), for the JSON's provenance.
std::vector<std::string> command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::vector<std::string> args;
  std::string a;
  while (std::getline(in, a, '\0')) args.push_back(a);
  return args;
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
  studies::WhatIfRequest rq{a.case_file, a.out_dir, !a.no_plots, command_line(), active_threads(), {}};
  auto progress = std::make_shared<Progress>();
  rq.progress = [progress](std::size_t d, std::size_t t) { (*progress)(d, t); };
  studies::WhatIfRun run;
  try {
    run = studies::run_whatif_job(rq);
  } catch (const InputError& e) {
    if (e.field() == "output") throw InputError("-o: " + e.message());
    throw;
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
  fmt::print("  wrote {} into {} in {:.2f} s\n", fmt::format("{}", fmt::join(run.outputs, ", ")), dir.string(), elapsed);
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
