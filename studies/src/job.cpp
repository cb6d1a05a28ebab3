#include "capsule/studies/job.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>

#include <fmt/core.h>

#include "capsule/aero/database.hpp"
#include "capsule/common/atomic_file.hpp"
#include "capsule/common/budget.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/fingerprint.hpp"
#include "capsule/common/input_file.hpp"
#include "capsule/common/source_identity.hpp"
#include "capsule/version.hpp"

namespace capsule::studies {

namespace fs = std::filesystem;

Shard parse_shard(std::string_view text, std::string_view what, std::string_view example) {
  // Digits only on both sides: a sign or a space would read as a huge unsigned number.
  auto count = [](std::string_view t) -> std::optional<unsigned long long> {
    unsigned long long v = 0;
    if (t.empty() || t.find_first_not_of("0123456789") != std::string_view::npos) return std::nullopt;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || p != t.data() + t.size()) return std::nullopt;
    return v;
  };
  const std::size_t slash = text.find('/');
  const auto i_ = slash == std::string_view::npos ? std::nullopt : count(text.substr(0, slash));
  const auto n_ = slash == std::string_view::npos ? std::nullopt : count(text.substr(slash + 1));
  const unsigned long long i = i_.value_or(0), n = n_.value_or(0);
  if (!i_ || !n_ || n == 0 || i >= n)
    throw InputError(what, "expected I/N with 0 <= I < N (e.g. " + std::string(example) + "), got '" + std::string(text) + "'");
  return {static_cast<std::size_t>(i), static_cast<std::size_t>(n)};
}

JobFlags parse_job_flags(const std::string& shard, const std::optional<long long>& max_chunks) {
  JobFlags f;
  if (!shard.empty()) {
    // The message as the programs have always given it: "--shard: expected ...", no field.
    try {
      f.shard = parse_shard(shard, "--shard", "3/8, or ${SLURM_ARRAY_TASK_ID}/8");
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()));
    }
  }
  if (max_chunks && *max_chunks < 1) throw InputError(fmt::format("--max-chunks: must be at least 1, got {}", *max_chunks));
  f.max_tasks = max_chunks;
  return f;
}

void add_build_identity(nlohmann::json& spec) {
  spec["program_version"] = kVersion;
  // The build: a resume after a rebuild from other sources refuses (docs/database.md).
  spec["source_identity"] = source_identity();
}

std::string job_spec_hash(const nlohmann::json& spec) { return fnv1a64_hex(spec.dump()); }

std::string read_job_file(const fs::path& file, const JobKind& kind) {
  return read_input_file(file, kind.noun + " file", kMaxTableFileBytes);
}

namespace {

constexpr const char* kStagingFolder = ".finalize";

bool is_temporary(const std::string& name) { return name.starts_with(".") && name.find(".tmp-") != std::string::npos; }

/// Creates DIR/chunks and proves DIR writable; removes the temporaries of a write that was killed
/// (a chunk or an output is either whole or absent). InputError about the field "output".
void prepare_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir / "chunks", ec);
  if (ec || !fs::is_directory(dir / "chunks"))
    throw InputError("output", fmt::format("cannot create the folder '{}' ({})", dir.string(), ec.message()));
  const fs::path probe = dir / ".write-test";
  std::ofstream(probe) << "x";
  if (!fs::exists(probe, ec)) throw InputError("output", fmt::format("the folder '{}' is not writable", dir.string()));
  fs::remove(probe, ec);
  fs::remove_all(dir / kStagingFolder, ec);  // an assembly that was killed
  for (const fs::path& d : {dir / "chunks", dir})
    for (const auto& e : fs::directory_iterator(d, ec))
      if (e.is_regular_file() && is_temporary(e.path().filename().string())) fs::remove(e.path(), ec);
}

// One run at a time per folder: an exclusive advisory lock on DIR/.lock, held until exit.
void lock_folder(const fs::path& dir, const JobKind& kind) {
  const fs::path p = dir / ".lock";
  const int fd = ::open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError("output", fmt::format("cannot open '{}'", p.string()));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0)
    throw InputError("output", fmt::format("the folder '{}' is in use by another {} run", dir.string(), kind.noun));
  // The descriptor stays open (and locked) for the life of the process.
}

// Removes a finished run's outputs: the marker (the sign of a finished run) first.
void clear_outputs(const fs::path& dir, const JobKind& kind) {
  std::error_code ec;
  fs::remove(dir / kind.marker, ec);
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    const std::string n = e.path().filename().string();
    if (kind.is_output(n) || is_temporary(n)) fs::remove(e.path(), ec);
  }
}

void fresh_chunks(const fs::path& dir) {
  std::error_code ec;
  fs::remove_all(dir / "chunks", ec);
  fs::create_directories(dir / "chunks", ec);
}

std::size_t count_done(const fs::path& dir, const std::vector<std::string>& names) {
  std::error_code ec;
  std::size_t n = 0;
  for (const auto& name : names) n += fs::exists(dir / "chunks" / name, ec);
  return n;
}

void write_manifest(const fs::path& dir, const nlohmann::json& m) {
  capsule::write_file_atomically(dir / "manifest.json", m.dump(2) + "\n");
}

}  // namespace

nlohmann::json read_job_manifest(const fs::path& dir, const JobKind& kind) {
  const fs::path p = dir / "manifest.json";
  std::error_code ec;
  if (!fs::exists(p, ec)) throw InputError("'" + dir.string() + "' holds no " + kind.noun + " run (no manifest.json)");
  try {
    nlohmann::json j = nlohmann::json::parse(read_job_file(p, kind));
    if (j.at("format") != kind.format) throw InputError("unknown format");
    (void)j.at("spec");
    (void)j.at("spec_hash").get<std::string>();
    (void)kind.task_files(j);
    return j;
  } catch (const std::exception& e) {
    throw InputError("'" + p.string() + "': not a " + kind.noun + " manifest (" + e.what() + ")");
  }
}

JobState run_job(const JobKind& kind, const JobRequest& a) {
  const fs::path& dir = a.dir;
  JobState s;
  s.manifest = a.manifest;
  s.task_files = kind.task_files(s.manifest);
  s.total = s.task_files.size();
  s.shard = fmt::format("{}/{}", a.shard.index, a.shard.count);
  const std::vector<std::size_t> mine = aero::shard_chunks(s.total, a.shard.index, a.shard.count);
  prepare_folder(dir);
  lock_folder(dir, kind);
  std::error_code ec;
  if (a.resume && fs::exists(dir / "manifest.json", ec)) {
    const nlohmann::json old = read_job_manifest(dir, kind);
    if (old.at("spec_hash") != s.manifest.at("spec_hash"))
      throw InputError("resume", "'" + dir.string() + "' holds a run of a different case (" + kind.depends + " differ)");
    if (a.keep) a.keep(s.manifest, old);
  } else {
    // A fresh start: no chunk of an earlier run survives. Its outputs stay until the new ones
    // replace them (a failed run never destroys earlier results).
    fresh_chunks(dir);
  }
  s.manifest["shard"] = s.shard;
  write_manifest(dir, s.manifest);

  // The tasks of this shard still to do.
  std::vector<std::size_t> pending;
  std::size_t done_before = 0;
  for (std::size_t k : mine) {
    if (fs::exists(dir / "chunks" / s.task_files[k], ec)) ++done_before;
    else pending.push_back(k);
  }
  s.pending = pending.size();
  if (a.max_tasks && static_cast<long long>(pending.size()) > *a.max_tasks)
    pending.resize(static_cast<std::size_t>(std::max(0LL, *a.max_tasks)));
  if (a.start) a.start(pending, done_before);
  for (std::size_t k : pending) {
    a.compute(k, dir / "chunks" / s.task_files[k]);
    ++s.computed;
    if (a.progress) a.progress(done_before + s.computed, mine.size());
  }
  s.done = count_done(dir, s.task_files);
  s.complete = s.done == s.total;
  return s;
}

JobMerge merge_job(const JobKind& kind, const std::vector<std::string>& dirs, const fs::path& out,
                   const std::function<void(nlohmann::json&)>& edit) {
  std::optional<nlohmann::json> first;
  for (const auto& d : dirs) {
    const nlohmann::json m = read_job_manifest(d, kind);
    if (first && m.at("spec_hash") != first->at("spec_hash"))
      throw InputError("merge: '" + d + "' holds a run of a different case than '" + dirs.front() + "'");
    if (!first) first = m;
  }
  if (!first) throw InputError("merge: no shard folders given");
  prepare_folder(out);
  lock_folder(out, kind);
  std::error_code ec;
  // Chunks already in the output folder count only if they belong to the same case.
  bool same = false;
  try {
    same = fs::exists(out / "manifest.json", ec) && read_job_manifest(out, kind).at("spec_hash") == first->at("spec_hash");
  } catch (const InputError&) {
    same = false;
  }
  if (!same) {
    clear_outputs(out, kind);
    fresh_chunks(out);
  }
  JobMerge r;
  r.task_files = kind.task_files(*first);
  for (std::size_t k = 0; k < r.task_files.size(); ++k) {
    const std::string& name = r.task_files[k];
    if (fs::exists(out / "chunks" / name, ec)) continue;
    for (const auto& d : dirs) {
      const fs::path src = fs::path(d) / "chunks" / name;
      if (fs::exists(src, ec)) {
        capsule::write_file_atomically(out / "chunks" / name, read_job_file(src, kind));
        ++r.copied;
        break;
      }
    }
    if (!fs::exists(out / "chunks" / name, ec))
      throw InputError(fmt::format("merge: no shard holds chunk {} ('{}'); run the missing shard (or --resume it)", k, name));
  }
  r.manifest = *first;
  if (edit) edit(r.manifest);
  r.manifest["shard"] = "merged";
  write_manifest(out, r.manifest);
  return r;
}

// ---- the outputs -------------------------------------------------------------------------------

JobOutputs::JobOutputs(fs::path dir) : dir_(std::move(dir)), stage_(dir_ / kStagingFolder) {
  std::error_code ec;
  fs::remove_all(stage_, ec);
  fs::create_directories(stage_, ec);
  if (ec) throw InputError("output", fmt::format("cannot create '{}' ({})", stage_.string(), ec.message()));
}

fs::path JobOutputs::stage(const std::string& name) {
  files_.push_back(name);
  return stage_ / name;
}

void JobOutputs::put(const std::string& name, std::string_view bytes) { capsule::write_file_atomically(stage(name), bytes); }

std::vector<std::string> JobOutputs::commit(const JobKind& kind,
                                            const std::function<std::string(const std::vector<std::string>&)>& marker) {
  // All complete: the earlier outputs go (the marker of a finished run first), the new ones move
  // in, and the new marker comes last.
  clear_outputs(dir_, kind);
  std::error_code ec;
  for (const std::string& name : files_) {
    fs::rename(stage_ / name, dir_ / name, ec);
    if (ec) throw InputError("output", fmt::format("cannot move '{}' into '{}' ({})", name, dir_.string(), ec.message()));
  }
  fs::remove_all(stage_, ec);
  std::vector<std::string> files = files_;
  files.push_back(kind.marker);
  capsule::write_file_atomically(dir_ / kind.marker, marker(files));
  return files;
}

// ---- progress ------------------------------------------------------------------------------------

TerminalProgress::TerminalProgress(std::string unit)
    : unit_(std::move(unit)), on_(isatty(STDERR_FILENO) == 1), t0_(std::chrono::steady_clock::now()) {}

void TerminalProgress::operator()(std::size_t done, std::size_t total) {
  const std::lock_guard<std::mutex> lock(m_);
  if (!start_done_) start_done_ = done > 0 ? done - 1 : 0;
  if (!on_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  const double s = std::chrono::duration<double>(now - t0_).count();
  const double rate = static_cast<double>(done - std::min(done, *start_done_)) / std::max(s, 1e-9);
  const double left = rate > 0 ? static_cast<double>(total - std::min(done, total)) / rate : 0.0;
  const int width = 30;
  const int fill = static_cast<int>(width * std::min(done, total) / std::max<std::size_t>(total, 1));
  fmt::print(stderr, "\r[{}{}] {}/{} {}, {:.1f}/s, {:.0f} s left ", std::string(fill, '#'), std::string(width - fill, ' '), done,
             total, unit_, rate, left);
  if (done >= total) fmt::print(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace capsule::studies
