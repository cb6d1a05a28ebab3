#pragma once
// The modified-Newtonian panel solver: build once per mesh (panels, Embree scene, the
// hull test that decides which panels can ever be shadowed), then query per attitude.
//
// What an attitude costs is its geometry: which panels face the flow, which of those are
// shadowed (rays), and sin^2 of their incidence. That does not depend on Mach (which only
// scales Cp_max) nor on the moment reference point (moment transfer), so it is computed
// once per attitude into AttitudeGeometry, and evaluate() (coefficients.hpp) turns it into
// coefficients for any Mach, Cp_max law, leeward law and reference in O(parts).
#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "capsule/aero/flow.hpp"
#include "capsule/aero/panels.hpp"
#include "capsule/geometry/mesh.hpp"

namespace capsule::geometry {
class RayScene;
}

namespace capsule::aero {

inline constexpr std::size_t kNumParts = geometry::kAllParts.size();

enum class ShadowMode { centroid, subsample };

struct ShadowOptions {
  ShadowMode mode = ShadowMode::centroid;
  /// k: a panel is split into k x k congruent sub-triangles whose centroids are the
  /// sub-samples (subsample mode), so a panel cut by a shadow boundary carries the wetted
  /// share of its area at the wetted share's centroid.
  int subsamples = 4;
  /// Cast no ray for panels whose plane supports the body (convex-hull test, once per mesh).
  /// Exact for one rigid scene; switch off when parts move relative to each other.
  bool cull_supporting = true;
  void validate() const;
};
/// Barycentric (u, v) of the centroids of the k x k congruent sub-triangles of a triangle
/// (k(k+1)/2 pointing up, k(k-1)/2 pointing down), each carrying 1/k^2 of the area: the
/// sub-samples of ShadowMode::subsample; a point is c0 + u (c1 - c0) + v (c2 - c0).
std::vector<Eigen::Vector2d> subsample_pattern(int k);

/// "centroid" or "subsample:K" (K >= 1). Throws capsule::InputError naming --shadow.
ShadowOptions parse_shadow_options(std::string_view text);
std::string to_string(const ShadowOptions& options);

/// Which facing panels are not fully wetted at one attitude. Facing panels not listed are
/// wetted entirely; back-facing panels are not wetted. Indices are panel indices.
struct ShadowMask {
  Attitude attitude;
  struct Partial {
    std::uint32_t panel = 0;
    float wetted = 0.0f;                 ///< wetted fraction in [0, 1)
    Eigen::Vector3d wetted_centroid_B;   ///< centroid of the wetted sub-samples (if wetted > 0)
  };
  std::vector<Partial> not_wetted;       ///< facing panels with wetted fraction < 1
  std::size_t facing = 0;                ///< shadow candidates with n . v > 0 (those that got rays)
  std::size_t rays_cast = 0;

  /// Dense wetted fraction per panel (for pictures and files; the solver does not need it).
  std::vector<float> wetted_fraction(const Panels& panels) const;
};

/// Mach- and reference-independent integrals of one attitude, per part, about the nose
/// (origin of B), metres. With w the wetted fraction, s = n . v (sin of the incidence),
/// A the area, c_w the wetted centroid:
///   pressure_vector = sum w s^2 A n,     pressure_moment = sum w s^2 A (c_w x n),
///   wetted_vector   = sum w A n,         wetted_moment   = sum w A (c_w x n),
///   total_vector    = sum A n,           total_moment    = sum A (c x n).
/// Windward force / q = -Cp_max pressure_vector; a uniform Cp_lee on the rest adds
/// -Cp_lee (total_vector - wetted_vector).
struct PartGeometry {
  Eigen::Vector3d pressure_vector = Eigen::Vector3d::Zero();
  Eigen::Vector3d pressure_moment = Eigen::Vector3d::Zero();
  Eigen::Vector3d wetted_vector = Eigen::Vector3d::Zero();
  Eigen::Vector3d wetted_moment = Eigen::Vector3d::Zero();
  Eigen::Vector3d total_vector = Eigen::Vector3d::Zero();
  Eigen::Vector3d total_moment = Eigen::Vector3d::Zero();
  double wetted_area_m2 = 0.0;
  double area_m2 = 0.0;
  std::size_t panels = 0;
};

struct AttitudeGeometry {
  Attitude attitude;
  std::array<PartGeometry, kNumParts> parts;
  std::size_t facing = 0;
  std::size_t rays_cast = 0;
  double wetted_area_m2() const;
  double area_m2() const;
};

class NewtonianSolver {
 public:
  /// Builds panels, the Embree scene and (with culling) the convex hull of `mesh`.
  /// Throws capsule::InputError for an empty or invalid mesh or invalid options.
  explicit NewtonianSolver(const geometry::Mesh& mesh, const ShadowOptions& options = {});
  ~NewtonianSolver();
  NewtonianSolver(NewtonianSolver&&) noexcept;
  NewtonianSolver& operator=(NewtonianSolver&&) noexcept;

  const Panels& panels() const { return panels_; }
  /// The mesh's Embree scene: built with the solver when some panel can be shadowed, otherwise
  /// on first use (a convex body's sweep casts no ray and needs none; a picture's primary rays
  /// do), from the panels' corners in the mesh's triangle order. Thread-safe.
  const geometry::RayScene& scene() const;
  /// The offset of shadow-ray origins and tnear, m (RayScene::ray_offset_m of this mesh).
  double ray_offset_m() const { return ray_offset_m_; }
  const ShadowOptions& options() const { return options_; }
  /// Panels that need a ray when they face the flow (all, without culling).
  std::size_t num_shadow_candidates() const { return candidates_.size(); }
  std::span<const std::uint32_t> shadow_candidates() const { return candidates_; }

  ShadowMask shadow(const Attitude& attitude) const;
  AttitudeGeometry integrate(const ShadowMask& mask) const;
  AttitudeGeometry geometry(const Attitude& attitude) const { return integrate(shadow(attitude)); }
  /// Many attitudes, in parallel (TBB) across attitudes; results in input order.
  std::vector<AttitudeGeometry> geometry(std::span<const Attitude> attitudes) const;

 private:
  Panels panels_;
  ShadowOptions options_;
  mutable std::unique_ptr<geometry::RayScene> scene_;
  std::unique_ptr<std::once_flag> scene_once_ = std::make_unique<std::once_flag>();
  double ray_offset_m_ = 0.0;
  std::vector<std::uint32_t> candidates_;
};

std::ostream& operator<<(std::ostream& os, const AttitudeGeometry& g);

}  // namespace capsule::aero
