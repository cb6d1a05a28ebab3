#pragma once
// The ray-tracing scene of one mesh: an Embree 3 BVH built once and queried for every
// attitude of a sweep (shadow rays) and every pixel of a picture (primary rays).
//
// Contract (Embree's documentation): Embree works in float; a ray that starts on a surface
// may hit that surface again, and hits at exactly tnear are not guaranteed to be reported.
// So rays start at an offset scaled to the model's size: origins are pushed off their
// surface by ray_offset_m() along the surface normal and tnear = ray_offset_m(). The
// device's error callback is registered in the constructor and turns Embree errors into
// exceptions; RAII owns the device and the scene. Queries are const and thread-safe.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include <Eigen/Core>

#include "capsule/geometry/mesh.hpp"

namespace capsule::geometry {

struct RayHit {
  std::uint32_t triangle = 0;  ///< index into the mesh's triangles
  double t_m = 0.0;            ///< distance along the (unit) direction
  double u = 0.0, v = 0.0;     ///< barycentric coordinates of the hit (Embree's)
};

/// How the BVH is built. The defaults are the measured choice (bench/bench_rays.cpp, 2-core
/// EPYC, Embree 3.13.5); the knobs exist for that measurement.
struct RaySceneOptions {
  /// Embree's RTC_BUILD_QUALITY_MEDIUM or _HIGH. HIGH (spatial splits) builds 3.5-4x slower
  /// and traces shadow rays no faster (with `robust` on, HIGH measured no slower than MEDIUM).
  enum class Quality : std::uint8_t { medium, high };
  Quality quality = Quality::medium;
  /// RTC_SCENE_FLAG_ROBUST: watertight traversal and triangle tests. Without it about 2 % of
  /// rays aimed through vertices and edges of a closed mesh slip through; it costs 20-27 %
  /// of the shadow-ray throughput.
  bool robust = true;
};

/// The ray offset a RayScene of a mesh with these bounds uses (ray_offset_m()), m.
double ray_offset_m(const Bounds& bounds);

class RayScene {
 public:
  /// Builds the BVH over `mesh` (copied to float buffers). Throws capsule::InputError for
  /// an empty mesh, a vertex index out of range or non-finite coordinates,
  /// std::runtime_error for an Embree failure (with Embree's message).
  explicit RayScene(const Mesh& mesh, const RaySceneOptions& options = {});
  ~RayScene();
  RayScene(RayScene&&) noexcept;
  RayScene& operator=(RayScene&&) noexcept;
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// Diagonal of the mesh's bounding box, m.
  double scale_m() const;
  /// Offset for ray origins and tnear, m: 1e-5 of scale_m() (float has ~6e-8 relative
  /// precision, so this clears the surface with two orders of margin while staying far
  /// below any panel size in use).
  double ray_offset_m() const;

  /// True if the ray origin + t dir, t in [tnear, inf), hits any triangle. `dir` unit.
  bool occluded(const Eigen::Vector3d& origin_B, const Eigen::Vector3d& dir_B, double tnear_m) const;

  /// Batched shadow rays sharing one direction (toward the oncoming flow): out[i] = 1 if the
  /// ray from origins[i] along `dir_B` hits anything past tnear_m. Embree's stream API
  /// (rtcOccluded1M), about twice the throughput of one occluded() call per ray. Throws
  /// std::invalid_argument if the sizes of origins and out differ.
  void occluded(std::span<const Eigen::Vector3f> origins_B, const Eigen::Vector3f& dir_B, float tnear_m,
                std::span<std::uint8_t> out) const;

  /// Batched shadow rays, one direction per ray (unit): out[i] = 1 if the ray from origins[i]
  /// along dirs[i] hits anything in [tnear_m, tfar_m[i]] (tfar_m empty: to infinity; below tnear_m:
  /// an empty segment, never a hit; a segment,
  /// e.g. a stream traced back to where it was born). Streams, rtcOccluded1M. Throws
  /// std::invalid_argument if the sizes of origins, dirs, out (and a non-empty tfar_m) differ.
  void occluded(std::span<const Eigen::Vector3f> origins_B, std::span<const Eigen::Vector3f> dirs_B, float tnear_m,
                std::span<std::uint8_t> out, std::span<const float> tfar_m = {}) const;

  /// Closest hit along the ray, if any.
  std::optional<RayHit> intersect(const Eigen::Vector3d& origin_B, const Eigen::Vector3d& dir_B, double tnear_m) const;

  /// Batched closest hits (rendering): out[i] = the closest hit past tnear_m of the ray from
  /// origins[i] along dirs[i], or along dirs[0] for every ray when dirs has one element (an
  /// orthographic view; traced as coherent packets). Throws std::invalid_argument if the
  /// sizes of origins and out differ or dirs has neither size.
  void intersect(std::span<const Eigen::Vector3f> origins_B, std::span<const Eigen::Vector3f> dirs_B, float tnear_m,
                 std::span<std::optional<RayHit>> out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace capsule::geometry
