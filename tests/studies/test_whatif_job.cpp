// The what-if job on the job engine (issue 18; docs/whatif.md "Long runs"): a small case run at
// once, stopped and resumed chunk by chunk, and as three shards merged, gives the same files byte
// for byte; the guards (a changed case, shards of two cases, a folder in use) refuse with exit 3
// and one line naming the folder. Through the real program (tests/support/run_program.hpp).
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../support/manifest.hpp"
#include "../support/run_program.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using capsule::test::count_lines;
using capsule::test::Run;
using capsule::test::slurp;

namespace {

const capsule::test::ScratchFiles scratch{"whatif_job"};
Run run(const std::string& args) { return capsule::test::run_capsule(args); }

/// Runs `capsule ARGS --json`: exit 0, nothing on stderr (off a terminal there is no progress bar),
/// one JSON object on stdout.
nlohmann::json run_json(const std::string& args) {
  const Run r = run(args + " --json");
  CAPTURE(args, r.err);
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());
  return nlohmann::json::parse(r.out);
}

// 2 shapes x 3 radial CGs = 6 points on a 36-segment Gemini (about 0.1 s of computing), the entry
// on (its outcome is serialised too), the deorbit study (one more task), 2 points per chunk: 3
// point chunks + 1 deorbit task = 4 tasks, so that three shards, a stop after one task and a
// chunk that straddles two shape points (points 2 and 3) all occur.
std::string small_case(int segments = 36, int chunk_points = 2) {
  return "title = \"small job\"\ncase = \"gemini\"\n[body]\nshape = \"gemini\"\nsegments = " + std::to_string(segments) +
         "\n[sweep]\nshoulder_radius_m = [0.0, 0.1]\ncg_z_m = { start = 0.030, stop = 0.046, count = 3 }\nchunk_points = " +
         std::to_string(chunk_points) +
         "\n[damping]\nenabled = false\n[entry]\nenabled = true\n[deorbit]\ndv_mps = [97.6]\nphi_deg = [\"optimal\", 0, 20]\n";
}

/// whatif.json without what names the run rather than the results: the command line, the threads,
/// the folder and the wall time (docs/whatif.md lists them).
nlohmann::json results_of(const fs::path& dir) {
  nlohmann::json j = nlohmann::json::parse(slurp(dir / "whatif.json"));
  for (const char* k : {"command", "threads", "output_dir"}) j.erase(k);
  j["summary"].erase("elapsed_s");
  return j;
}

/// Every output of `dir` equals that of `ref`: the data files and the figures byte for byte, the
/// JSON but for results_of's fields. The outputs are assembled from the same chunk bytes by the
/// same code, so any difference at all is a bug (no tolerance).
void check_same_outputs(const fs::path& ref, const fs::path& dir) {
  const auto files = nlohmann::json::parse(slurp(ref / "whatif.json"))["outputs"].get<std::vector<std::string>>();
  CHECK(nlohmann::json::parse(slurp(dir / "whatif.json"))["outputs"] == files);
  for (const std::string& f : files) {
    CAPTURE(f, dir);
    REQUIRE(fs::is_regular_file(dir / f));
    if (f == "whatif.json") CHECK(results_of(dir) == results_of(ref));
    else CHECK(slurp(dir / f) == slurp(ref / f));
  }
}

}  // namespace

TEST_CASE("whatif job: stopped and resumed, and shards merged, equal the single run byte for byte", "[whatif][job]") {
  const fs::path c = scratch.write("job.toml", small_case());
  const fs::path single = scratch.dir() / "single";
  REQUIRE(run("whatif " + c.string() + " -o " + single.string()).code == 0);
  for (const char* f : {"whatif.csv", "whatif_cm_alpha.csv", "whatif_deorbit.csv", "whatif.json", "whatif_trim.png",
                        "whatif_deorbit.png"})
    CHECK(fs::is_regular_file(single / f));
  CHECK(count_lines(slurp(single / "whatif.csv")) == 7);  // the header and the 6 points

  // (b) One task per run, resumed until complete: each run adds exactly one task, and only the
  // last one writes the outputs.
  const fs::path part = scratch.dir() / "part";
  auto j = run_json("whatif " + c.string() + " -o " + part.string() + " --max-chunks 1");
  CHECK(j["complete"] == false);
  CHECK(j["tasks_total"] == 4);
  CHECK(j["tasks_done"] == 1);
  CHECK_FALSE(fs::exists(part / "whatif.csv"));
  CHECK_FALSE(fs::exists(part / "whatif.json"));
  for (int done = 2; done <= 4; ++done) {
    j = run_json("whatif " + c.string() + " -o " + part.string() + " --resume --max-chunks 1");
    CHECK(j["tasks_done"] == done);
    CHECK(j["tasks_computed_now"] == 1);
    CHECK(j["complete"] == (done == 4));
  }
  check_same_outputs(single, part);

  // (c) Three shards, each as a Slurm array task runs it (--resume), then merged.
  std::string dirs;
  for (int i = 0; i < 3; ++i) {
    const fs::path s = scratch.dir() / "shards" / ("shard_" + std::to_string(i));
    const auto js = run_json("whatif " + c.string() + " -o " + s.string() + " --shard " + std::to_string(i) + "/3 --resume");
    CHECK(js["complete"] == false);  // no shard holds all 4 tasks
    CHECK(js["tasks_total"] == 4);
    CHECK(js["tasks_done"] == (i == 0 ? 2 : 1));  // tasks 0 and 3; 1; 2 (k mod 3)
    CHECK_FALSE(fs::exists(s / "whatif.csv"));  // an incomplete shard writes no outputs
    CHECK_FALSE(fs::exists(s / "whatif.json"));
    dirs.append(" ").append(s.string());
  }
  const fs::path merged = scratch.dir() / "merged";
  const Run m = run("whatif merge -o " + merged.string() + dirs);
  CAPTURE(m.err);
  REQUIRE(m.code == 0);
  check_same_outputs(single, merged);

  // The chunk size changes only which points share a run_whatif (and so the meshes built and the
  // attitudes counted), never a point's value: each point is the same computation on the same
  // mesh and CG. So the CSV, whose rows are the points, is the same byte for byte.
  const fs::path one = scratch.dir() / "one_chunk";
  REQUIRE(run("whatif " + scratch.write("one_chunk.toml", small_case(36, 100)).string() + " -o " + one.string() + " --no-plots")
              .code == 0);
  CHECK(slurp(one / "whatif.csv") == slurp(single / "whatif.csv"));
  CHECK(nlohmann::json::parse(slurp(one / "whatif.json"))["points"] == results_of(single)["points"]);
}

TEST_CASE("whatif job: a changed case, shards of two cases and a folder in use are refused", "[whatif][job]") {
  const fs::path c = scratch.write("guard.toml", small_case());
  const fs::path other = scratch.write("guard_other.toml", small_case(40));  // another mesh: other results
  const fs::path part = scratch.dir() / "guard_part";
  REQUIRE(run("whatif " + c.string() + " -o " + part.string() + " --max-chunks 1").code == 0);

  // Resume with a changed case: exit 3, one line naming the flag and the folder; the chunk stays.
  const Run r = run("whatif " + other.string() + " -o " + part.string() + " --resume");
  CAPTURE(r.err);
  CHECK(r.code == 3);
  CHECK(count_lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("--resume") && Contains(part.string()) && Contains("different case"));
  CHECK(fs::exists(part / "chunks" / "p_000000.json"));

  // Shards of two different cases: the merge names the odd folder and writes nothing.
  const fs::path s0 = scratch.dir() / "guard_s0", s1 = scratch.dir() / "guard_s1", out = scratch.dir() / "guard_merged";
  REQUIRE(run("whatif " + c.string() + " -o " + s0.string() + " --shard 0/2").code == 0);
  REQUIRE(run("whatif " + other.string() + " -o " + s1.string() + " --shard 1/2").code == 0);
  const Run mr = run("whatif merge -o " + out.string() + " " + s0.string() + " " + s1.string());
  CAPTURE(mr.err);
  CHECK(mr.code == 3);
  CHECK(count_lines(mr.err) == 1);
  CHECK_THAT(mr.err, Contains("merge") && Contains(s1.string()) && Contains("different case"));
  CHECK_FALSE(fs::exists(out / "whatif.csv"));

  // A folder in use: this process holds the lock a run takes (an exclusive flock on DIR/.lock),
  // as a concurrent run would; the program refuses at once.
  const int fd = ::open((part / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  REQUIRE(fd >= 0);
  REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
  const Run busy = run("whatif " + c.string() + " -o " + part.string() + " --resume");
  ::close(fd);
  CAPTURE(busy.err);
  CHECK(busy.code == 3);
  CHECK_THAT(busy.err, Contains("in use") && Contains(part.string()));
  // Released, the same run completes.
  CHECK(run("whatif " + c.string() + " -o " + part.string() + " --resume --no-plots").code == 0);
  CHECK(fs::is_regular_file(part / "whatif.csv"));
}

TEST_CASE("whatif job: the chunks of a program built from other sources are neither resumed nor merged", "[whatif][job][version]") {
  const fs::path c = scratch.write("other_build.toml", small_case());
  const fs::path part = scratch.dir() / "other_build";
  REQUIRE(run("whatif " + c.string() + " -o " + part.string() + " --max-chunks 1").code == 0);
  const fs::path mpath = part / "manifest.json";
  const std::string saved = slurp(mpath);
  const auto manifest = nlohmann::json::parse(saved);
  // The test's hash reproduces the program's: the manifest written below is the one a build with
  // another source identity would have written.
  REQUIRE(capsule::test::fnv1a64(manifest["spec"].dump()) == manifest["spec_hash"].get<std::string>());
  capsule::test::write_file(mpath, capsule::test::as_another_build(manifest).dump(2));
  const Run r = run("whatif " + c.string() + " -o " + part.string() + " --resume");
  CAPTURE(r.err);
  CHECK(r.code == 3);
  CHECK_THAT(r.err, Contains("--resume") && Contains(part.string()));
  // The merge refuses it too, beside a shard of this build.
  const fs::path s1 = scratch.dir() / "other_build_s1", out = scratch.dir() / "other_build_merged";
  REQUIRE(run("whatif " + c.string() + " -o " + s1.string() + " --shard 1/2").code == 0);
  const Run mr = run("whatif merge -o " + out.string() + " " + part.string() + " " + s1.string());
  CAPTURE(mr.err);
  CHECK(mr.code == 3);
  CHECK_FALSE(fs::exists(out / "whatif.csv"));
  // Its own manifest back, the same folder resumes to the end: the identity was what refused it.
  capsule::test::write_file(mpath, saved);
  CHECK(run_json("whatif " + c.string() + " -o " + part.string() + " --resume --no-plots")["complete"].get<bool>());
}
