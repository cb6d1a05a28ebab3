// Full check_mesh (topology, degeneracy, duplicates, CGAL self-intersections, components)
// of a closed UV sphere; the argument is the target triangle count. Wall-clock time: the
// self-intersection test runs on TBB worker threads.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <utility>

#include "capsule/geometry/mesh_check.hpp"

namespace {

using namespace capsule::geometry;

/// Unit UV sphere with `bands` latitude bands and 2 * bands meridians: 4 bands (bands - 1)
/// outward triangles, closed, the poles shared by their fans.
Mesh uv_sphere(int bands) {
  constexpr double kPi = 3.14159265358979323846;
  const int meridians = 2 * bands;
  Mesh m;
  m.vertices_B.emplace_back(0.0, 0.0, 1.0);
  for (int i = 1; i < bands; ++i) {
    const double theta = kPi * i / bands;
    for (int j = 0; j < meridians; ++j) {
      const double phi = 2.0 * kPi * j / meridians;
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

void BM_CheckMeshUvSphere(benchmark::State& state) {
  const int bands = static_cast<int>(std::lround(std::sqrt(static_cast<double>(state.range(0)) / 4.0)));
  const Mesh m = uv_sphere(bands);
  if (!check_mesh(m).valid_solid()) {
    state.SkipWithError("the benchmark sphere is not a valid solid");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(check_mesh(m));
  state.counters["triangles"] = static_cast<double>(m.num_triangles());
  state.counters["triangles_per_s"] =
      benchmark::Counter(static_cast<double>(m.num_triangles()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_CheckMeshUvSphere)->Arg(50'000)->Arg(200'000)->UseRealTime()->Unit(benchmark::kMillisecond);

// The same sphere with one face wound the wrong way: the soup is no longer a polygon mesh,
// so check_mesh also runs CGAL orient_polygon_soup and is_polygon_soup_a_polygon_mesh.
void BM_CheckMeshUvSphereOneFlippedFace(benchmark::State& state) {
  const int bands = static_cast<int>(std::lround(std::sqrt(static_cast<double>(state.range(0)) / 4.0)));
  Mesh m = uv_sphere(bands);
  std::swap(m.triangles[m.num_triangles() / 2][1], m.triangles[m.num_triangles() / 2][2]);
  if (check_mesh(m).inconsistent_edges != 3) {
    state.SkipWithError("the flipped face is not reported");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(check_mesh(m));
  state.counters["triangles"] = static_cast<double>(m.num_triangles());
  state.counters["triangles_per_s"] =
      benchmark::Counter(static_cast<double>(m.num_triangles()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_CheckMeshUvSphereOneFlippedFace)->Arg(200'000)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
