// The user's path (issue 14): a Gemini mesh file as `capsule mesh generate gemini
// --segments N -o f.EXT` writes it (generate_shape + write_mesh), in each format (binary
// STL, OBJ, binary PLY, GLB) at ~20k, 200k and 1M triangles, written once into a temporary
// folder at the first benchmark and removed at exit. Timed per iteration: read_mesh (assimp
// parse, checks, weld, part tags), the solver's build (panels, Embree scene, convex hull and
// its cull) and the alpha sweep (0..180 deg at beta 0, step 1 deg: 181 attitudes, or step
// 0.1 deg: 1801), with evaluate() at the Gemini case per attitude, on 1 or 2 threads (TBB:
// the sweep across attitudes, Embree's BVH build). The same build and sweep on the in-memory
// mesh (BM_InMemoryPath) give the ratio. Counters: rays_per_attitude (0 on the convex Gemini
// when the cull works: the figure this benchmark exists to keep in view),
// shadow_candidates, and the three phases' seconds per iteration.
#include <benchmark/benchmark.h>

#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <system_error>
#include <vector>

#include "capsule/common/angles.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/geometry/mesh_io.hpp"
#include "capsule/geometry/shapes.hpp"

using capsule::kDeg;
namespace {

using namespace capsule;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;


// Azimuthal segments for ~target triangles of the gemini preset (1.367 segments^2).
int gemini_segments(int target) { return static_cast<int>(std::round(std::sqrt(target / 1.367))); }

std::string size_name(int target) { return target >= 1'000'000 ? std::to_string(target / 1'000'000) + "M" : std::to_string(target / 1000) + "k"; }

const std::vector<int> kSizes = {20'000, 200'000, 1'000'000};
const std::vector<std::string> kExtensions = {"stl", "obj", "ply", "glb"};

/// The generated meshes (cached) and their files, written on first use.
class GeminiFiles {
 public:
  static GeminiFiles& get() {
    static GeminiFiles files;
    return files;
  }
  const geometry::Mesh& mesh(int target) {
    auto& m = meshes_[target];
    if (!m) m = std::make_unique<geometry::Mesh>(geometry::generate_shape("gemini", {}, geometry::Resolution{gemini_segments(target), 0.0}));
    return *m;
  }
  const fs::path& file(int target, const std::string& ext) {
    auto& p = paths_[{target, ext}];
    if (p.empty()) {
      p = dir_ / ("gemini_" + size_name(target) + "." + ext);
      geometry::write_mesh(mesh(target), p);
    }
    return p;
  }
  ~GeminiFiles() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  GeminiFiles(const GeminiFiles&) = delete;
  GeminiFiles& operator=(const GeminiFiles&) = delete;

 private:
  GeminiFiles() {
    std::random_device random;
    dir_ = fs::temp_directory_path() / ("capsule_bench_file_path_" + std::to_string(random()));
    fs::create_directories(dir_);
    // Every file at once, before any timing.
    for (int n : kSizes)
      for (const std::string& ext : kExtensions) file(n, ext);
  }
  fs::path dir_;
  std::map<int, std::unique_ptr<geometry::Mesh>> meshes_;
  std::map<std::pair<int, std::string>, fs::path> paths_;
};

std::vector<aero::Attitude> sweep(double step_deg) {
  std::vector<aero::Attitude> atts;
  const int n = static_cast<int>(std::lround(180.0 / step_deg));
  for (int i = 0; i <= n; ++i) atts.push_back({i * step_deg * kDeg, 0.0});
  return atts;
}

/// Build and sweep; returns the rays cast over the sweep.
std::size_t build_and_sweep(const geometry::Mesh& mesh, const std::vector<aero::Attitude>& atts,
                            const aero::AeroCase& c, double& build_s, double& sweep_s, std::size_t& candidates) {
  const auto t0 = Clock::now();
  const aero::NewtonianSolver solver(mesh);
  const auto t1 = Clock::now();
  const std::vector<aero::AttitudeGeometry> geo = solver.geometry(atts);
  std::size_t rays = 0;
  for (const auto& g : geo) {
    benchmark::DoNotOptimize(aero::evaluate(g, c.flow, c.model, c.ref));
    rays += g.rays_cast;
  }
  const auto t2 = Clock::now();
  build_s += std::chrono::duration<double>(t1 - t0).count();
  sweep_s += std::chrono::duration<double>(t2 - t1).count();
  candidates = solver.num_shadow_candidates();
  return rays;
}

void set_counters(benchmark::State& state, const geometry::Mesh& mesh, std::size_t rays, std::size_t attitudes,
                  std::size_t candidates, double read_s, double build_s, double sweep_s) {
  const double it = static_cast<double>(state.iterations());
  state.counters["triangles"] = static_cast<double>(mesh.num_triangles());
  state.counters["attitudes"] = static_cast<double>(attitudes);
  state.counters["shadow_candidates"] = static_cast<double>(candidates);
  state.counters["rays_per_attitude"] = static_cast<double>(rays) / static_cast<double>(attitudes);
  state.counters["read_s"] = read_s / it;
  state.counters["build_s"] = build_s / it;
  state.counters["sweep_s"] = sweep_s / it;
}

// read + weld + panels + scene + hull + sweep, from the file.
void BM_FilePath(benchmark::State& state, int target, std::string ext, double step_deg, int threads) {
  const fs::path& path = GeminiFiles::get().file(target, ext);
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const std::vector<aero::Attitude> atts = sweep(step_deg);
  const aero::AeroCase c = aero::case_preset("gemini");
  double read_s = 0, build_s = 0, sweep_s = 0;
  std::size_t rays = 0, candidates = 0;
  geometry::Mesh mesh;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    mesh = geometry::read_mesh(path);
    read_s += std::chrono::duration<double>(Clock::now() - t0).count();
    rays = build_and_sweep(mesh, atts, c, build_s, sweep_s, candidates);
  }
  set_counters(state, mesh, rays, atts.size(), candidates, read_s, build_s, sweep_s);
}

// The same build and sweep on the generated mesh (generated once, untimed).
void BM_InMemoryPath(benchmark::State& state, int target, double step_deg, int threads) {
  const geometry::Mesh& mesh = GeminiFiles::get().mesh(target);
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const std::vector<aero::Attitude> atts = sweep(step_deg);
  const aero::AeroCase c = aero::case_preset("gemini");
  double build_s = 0, sweep_s = 0;
  std::size_t rays = 0, candidates = 0;
  for (auto _ : state) rays = build_and_sweep(mesh, atts, c, build_s, sweep_s, candidates);
  set_counters(state, mesh, rays, atts.size(), candidates, 0.0, build_s, sweep_s);
}

const bool kRegistered = [] {
  for (const double step : {1.0, 0.1})
    for (const int threads : {1, 2}) {
      const std::string tail = std::string(step == 1.0 ? "/alpha_0..180_step_1" : "/alpha_0..180_step_0.1") +
                               "/threads:" + std::to_string(threads);
      for (int n : kSizes) {
        const std::string size = size_name(n) + "_triangles";
        for (const std::string& ext : kExtensions) {
          std::string name = "BM_FilePath/gemini_";
          name += ext;
          name += '/';
          name += size;
          name += tail;
          benchmark::RegisterBenchmark(name.c_str(), BM_FilePath, n, ext, step, threads)
              ->Unit(benchmark::kMillisecond)
              ->UseRealTime();
        }
        std::string name = "BM_InMemoryPath/gemini/";
        name += size;
        name += tail;
        benchmark::RegisterBenchmark(name.c_str(), BM_InMemoryPath, n, step, threads)->Unit(benchmark::kMillisecond)->UseRealTime();
      }
    }
  return true;
}();

}  // namespace
