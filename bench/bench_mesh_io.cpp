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

#include "capsule/geometry/mesh_io.hpp"

namespace {

using namespace capsule::geometry;
namespace fs = std::filesystem;

/// Unit UV sphere with `bands` latitude bands and 2 * bands meridians: 4 bands (bands - 1)
/// outward triangles, closed, the poles shared by their fans.
Mesh uv_sphere(int bands) {
  const int meridians = 2 * bands;
  Mesh m;
  m.vertices_B.emplace_back(0.0, 0.0, 1.0);
  for (int i = 1; i < bands; ++i) {
    const double theta = std::numbers::pi * i / bands;
    for (int j = 0; j < meridians; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / meridians;
      m.vertices_B.emplace_back(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    }
  }
  m.vertices_B.emplace_back(0.0, 0.0, -1.0);
  const auto ring = [&](int i, int j) { return static_cast<std::uint32_t>(1 + (i - 1) * meridians + j % meridians); };
  const auto south = static_cast<std::uint32_t>(m.vertices_B.size() - 1);
  for (int j = 0; j < meridians; ++j) {
    m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
    for (int i = 1; i + 1 < bands; ++i) {
      m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
    m.triangles.push_back({ring(bands - 1, j), south, ring(bands - 1, j + 1)});
  }
  m.parts.assign(m.triangles.size(), Part::other);
  return m;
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
