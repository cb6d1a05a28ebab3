// read_mesh of a binary STL: a closed UV sphere of 998,000 triangles (50 MB), written once
// to a temporary file. Counts parsing by assimp, the content checks and vertex welding
// (3 vertex records per triangle merged to 499,002 vertices), and geometric part tagging.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <system_error>

#include "capsule/geometry/shapes.hpp"
#include "capsule/geometry/mesh_io.hpp"

namespace {

using namespace capsule::geometry;
namespace fs = std::filesystem;

/// Unit sphere (the `sphere` preset) with `bands` meridian steps and 2 * bands azimuthal
/// segments: about 4 bands^2 outward triangles, closed, the poles shared by their fans.
Mesh uv_sphere(int bands) {
  // The sphere preset: 2 * bands azimuthal segments, bands meridian steps, ~4 bands^2 triangles.
  return capsule::geometry::generate_shape("sphere", {}, capsule::geometry::Resolution{2 * bands, 0.0});
}

/// A binary STL of the sphere in a fresh temporary directory, removed at exit.
class SphereStl {
 public:
  explicit SphereStl(int bands) {
    std::random_device random;
    dir_ = fs::temp_directory_path() / ("capsule_bench_mesh_io_" + std::to_string(random()));
    fs::create_directories(dir_);
    path_ = dir_ / "sphere.stl";
    const Mesh sphere = uv_sphere(bands);
    triangles_ = sphere.num_triangles();
    write_mesh(sphere, path_);
  }
  ~SphereStl() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  SphereStl(const SphereStl&) = delete;
  SphereStl& operator=(const SphereStl&) = delete;

  const fs::path& path() const { return path_; }
  std::size_t triangles() const { return triangles_; }

 private:
  fs::path dir_;
  fs::path path_;
  std::size_t triangles_ = 0;
};

void BM_read_binary_stl_998k_triangles(benchmark::State& state) {
  static const SphereStl file(500);
  for (auto _ : state) {
    Mesh mesh = read_mesh(file.path());
    benchmark::DoNotOptimize(mesh.vertices_B.data());
  }
  state.counters["triangles_per_s"] =
      benchmark::Counter(static_cast<double>(file.triangles()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_read_binary_stl_998k_triangles)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
