// Full check_mesh (topology, degeneracy, duplicates, CGAL self-intersections, components)
// of a closed UV sphere; the argument is the target triangle count. Wall-clock time: the
// self-intersection test runs on TBB worker threads.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <utility>

#include "capsule/geometry/shapes.hpp"
#include "capsule/geometry/mesh_check.hpp"

namespace {

using namespace capsule::geometry;

/// Unit sphere (the `sphere` preset) of about state.range(0) triangles: `bands` meridian steps
/// and 2 * bands azimuthal segments give about 4 bands^2 outward triangles, closed, the poles
/// shared by their fans.
Mesh uv_sphere(const benchmark::State& state) {
  const int bands = static_cast<int>(std::lround(std::sqrt(static_cast<double>(state.range(0)) / 4.0)));
  return capsule::geometry::generate_shape("sphere", {}, capsule::geometry::Resolution{2 * bands, 0.0});
}

/// Times check_mesh on `m` once `ready` (the check's verdict on m before timing) holds, else
/// skips with `why`; counts triangles checked per second.
void time_check_mesh(benchmark::State& state, const Mesh& m, bool (*ready)(const MeshCheck&), const char* why) {
  if (!ready(check_mesh(m))) {
    state.SkipWithError(why);
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(check_mesh(m));
  state.counters["triangles"] = static_cast<double>(m.num_triangles());
  state.counters["triangles_per_s"] =
      benchmark::Counter(static_cast<double>(m.num_triangles()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_CheckMeshUvSphere(benchmark::State& state) {
  time_check_mesh(state, uv_sphere(state), [](const MeshCheck& c) { return c.valid_solid(); },
                  "the benchmark sphere is not a valid solid");
}
BENCHMARK(BM_CheckMeshUvSphere)->Arg(50'000)->Arg(200'000)->UseRealTime()->Unit(benchmark::kMillisecond);

// The same sphere with one face wound the wrong way: the soup is no longer a polygon mesh,
// so check_mesh also runs CGAL orient_polygon_soup and is_polygon_soup_a_polygon_mesh.
void BM_CheckMeshUvSphereOneFlippedFace(benchmark::State& state) {
  Mesh m = uv_sphere(state);
  std::swap(m.triangles[m.num_triangles() / 2][1], m.triangles[m.num_triangles() / 2][2]);
  time_check_mesh(state, m, [](const MeshCheck& c) { return c.inconsistent_edges == 3; },
                  "the flipped face is not reported");
}
BENCHMARK(BM_CheckMeshUvSphereOneFlippedFace)->Arg(200'000)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
