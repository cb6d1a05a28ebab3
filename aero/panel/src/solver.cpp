#include "capsule/aero/solver.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <tbb/parallel_invoke.h>
#include <tbb/parallel_for.h>

#include "capsule/geometry/convex_hull.hpp"
#include "capsule/common/error.hpp"
#include "capsule/geometry/ray_scene.hpp"
#include "capsule/geometry/transform.hpp"

namespace capsule::aero {
std::vector<Eigen::Vector2d> subsample_pattern(int k) {
  std::vector<Eigen::Vector2d> uv;
  for (int i = 0; i < k; ++i)
    for (int j = 0; i + j < k; ++j) {
      uv.emplace_back((i + 1.0 / 3) / k, (j + 1.0 / 3) / k);
      if (i + j <= k - 2) uv.emplace_back((i + 2.0 / 3) / k, (j + 2.0 / 3) / k);
    }
  return uv;
}

namespace {

// Lanes of the float pass: each lane sums its own panels, so the loop vectorises without
// reassociating a reduction; lane sums go to double every block.
constexpr int kLanes = 8;
constexpr std::size_t kBlock = 512;

// Per lane, the sums of a weight times the panels' normals n and times their r x n.
struct LaneVectors {
  alignas(32) float nx[kLanes]{}, ny[kLanes]{}, nz[kLanes]{};
  alignas(32) float mx[kLanes]{}, my[kLanes]{}, mz[kLanes]{};
  // Lane j adds panel p weighted by w (n and r x n of P's columns).
  void add(int j, float w, const float* n_x, const float* n_y, const float* n_z, const float* r_x, const float* r_y,
           const float* r_z, std::size_t p) {
    nx[j] += w * n_x[p];
    ny[j] += w * n_y[p];
    nz[j] += w * n_z[p];
    mx[j] += w * r_x[p];
    my[j] += w * r_y[p];
    mz[j] += w * r_z[p];
  }
  // Lane j's sums into `vector` and `moment`.
  void flush(int j, Eigen::Vector3d& vector, Eigen::Vector3d& moment) const {
    vector += Eigen::Vector3d(nx[j], ny[j], nz[j]);
    moment += Eigen::Vector3d(mx[j], my[j], mz[j]);
  }
};

struct LaneSums {
  LaneVectors pressure;  // weight A (v.n)^2
  LaneVectors wetted;    // weight A
  alignas(32) float wa[kLanes]{};
  alignas(32) float nf[kLanes]{};
};

void flush(LaneSums& s, PartGeometry& g, double& facing) {
  for (int j = 0; j < kLanes; ++j) {
    s.pressure.flush(j, g.pressure_vector, g.pressure_moment);
    s.wetted.flush(j, g.wetted_vector, g.wetted_moment);
    g.wetted_area_m2 += s.wa[j];
    facing += s.nf[j];
  }
  s = LaneSums{};
}

// Every facing panel of [begin, end) counted as fully wetted.
void facing_pass(const Panels& P, std::size_t begin, std::size_t end, float vx, float vy, float vz, PartGeometry& g,
                 double& facing) {
  LaneSums s;
  const float *nx = P.nx.data(), *ny = P.ny.data(), *nz = P.nz.data(), *A = P.area.data();
  const float *rx = P.rxn_x.data(), *ry = P.rxn_y.data(), *rz = P.rxn_z.data();
  std::size_t i = begin;
  std::size_t in_block = 0;
  for (; i + kLanes <= end; i += kLanes) {
    for (int j = 0; j < kLanes; ++j) {
      const std::size_t p = i + j;
      const float sn = nx[p] * vx + ny[p] * vy + nz[p] * vz;
      const float f = sn > 0.0f ? 1.0f : 0.0f;
      const float a0 = A[p] * f;
      const float a2 = a0 * sn * sn;
      s.pressure.add(j, a2, nx, ny, nz, rx, ry, rz, p);
      s.wetted.add(j, a0, nx, ny, nz, rx, ry, rz, p);
      s.wa[j] += a0;
      s.nf[j] += f;
    }
    if ((in_block += kLanes) >= kBlock) {
      flush(s, g, facing);
      in_block = 0;
    }
  }
  flush(s, g, facing);
  for (; i < end; ++i) {  // tail: the same float facing test, sums in double
    const float snf = nx[i] * vx + ny[i] * vy + nz[i] * vz;
    if (!(snf > 0.0f)) continue;
    const Eigen::Vector3d n(nx[i], ny[i], nz[i]), rxn(rx[i], ry[i], rz[i]);
    const double sn = snf;
    const double a0 = A[i], a2 = a0 * sn * sn;
    g.pressure_vector += a2 * n;
    g.pressure_moment += a2 * rxn;
    g.wetted_vector += a0 * n;
    g.wetted_moment += a0 * rxn;
    g.wetted_area_m2 += a0;
    facing += 1.0;
  }
}

}  // namespace

void ShadowOptions::validate() const {
  if (mode == ShadowMode::subsample && (subsamples < 1 || subsamples > 64))
    throw InputError("shadow", "subsample:K needs 1 <= K <= 64 (got " + std::to_string(subsamples) + ")");
}

ShadowOptions parse_shadow_options(std::string_view text) {
  ShadowOptions o;
  if (text == "centroid") return o;
  constexpr std::string_view prefix = "subsample:";
  if (text.starts_with(prefix)) {
    const std::string_view k = text.substr(prefix.size());
    int value = 0;
    const auto [ptr, ec] = std::from_chars(k.data(), k.data() + k.size(), value);
    if (ec == std::errc() && ptr == k.data() + k.size()) {
      o.mode = ShadowMode::subsample;
      o.subsamples = value;
      o.validate();
      return o;
    }
  }
  throw InputError("shadow", "must be 'centroid' or 'subsample:K' (got '" + std::string(text) + "')");
}

std::string to_string(const ShadowOptions& o) {
  return o.mode == ShadowMode::centroid ? "centroid" : "subsample:" + std::to_string(o.subsamples);
}

std::vector<float> ShadowMask::wetted_fraction(const Panels& panels) const {
  const Eigen::Vector3f v = geometry::velocity_direction_B(attitude.alpha_rad, attitude.beta_rad).cast<float>();
  std::vector<float> w(panels.size());
  for (std::size_t i = 0; i < panels.size(); ++i) w[i] = faces_flow(panels, i, v) ? 1.0f : 0.0f;
  for (const auto& p : not_wetted) w[p.panel] = p.wetted;
  return w;
}

double AttitudeGeometry::wetted_area_m2() const {
  double a = 0.0;
  for (const auto& p : parts) a += p.wetted_area_m2;
  return a;
}

double AttitudeGeometry::area_m2() const {
  double a = 0.0;
  for (const auto& p : parts) a += p.area_m2;
  return a;
}

NewtonianSolver::NewtonianSolver(const geometry::Mesh& mesh, const ShadowOptions& options) : options_(options) {
  options_.validate();
  ray_offset_m_ = geometry::ray_offset_m(geometry::bounds(mesh));
  // The panels and the hull's cull at once (the hull is CGAL's, one thread).
  std::vector<std::uint8_t> supporting;
  tbb::parallel_invoke([&] { panels_ = make_panels(mesh); },
                       [&] {
                         if (options_.cull_supporting) supporting = geometry::ConvexHull(mesh).supporting_triangles(mesh);
                       });
  if (options_.cull_supporting) {
    for (std::uint32_t i = 0; i < panels_.size(); ++i)
      if (!supporting[panels_.triangle[i]]) candidates_.push_back(i);
  } else {
    candidates_.resize(panels_.size());
    for (std::uint32_t i = 0; i < panels_.size(); ++i) candidates_[i] = i;
  }
  if (!candidates_.empty()) std::call_once(*scene_once_, [&] { scene_ = std::make_unique<geometry::RayScene>(mesh); });
}

namespace {
// The triangles of `panels` from their corners, in the mesh's triangle order (a hit's triangle
// index is the mesh's), unwelded: rays do not care.
geometry::Mesh triangle_soup(const Panels& panels) {
  const std::size_t n = panels.size();
  std::vector<std::uint32_t> panel_of(n);
  for (std::uint32_t i = 0; i < n; ++i) panel_of[panels.triangle[i]] = i;
  geometry::Mesh soup;
  soup.vertices_B.reserve(3 * n);
  soup.triangles.reserve(n);
  soup.parts.reserve(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const std::uint32_t i = panel_of[t];
    for (const Eigen::Vector3d& c : panels.corners_B(i)) soup.vertices_B.push_back(c);
    soup.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
    soup.parts.push_back(panels.part[i]);
  }
  return soup;
}
}  // namespace

const geometry::RayScene& NewtonianSolver::scene() const {
  std::call_once(*scene_once_, [this] { scene_ = std::make_unique<geometry::RayScene>(triangle_soup(panels_)); });
  return *scene_;
}

NewtonianSolver::~NewtonianSolver() = default;
NewtonianSolver::NewtonianSolver(NewtonianSolver&&) noexcept = default;
NewtonianSolver& NewtonianSolver::operator=(NewtonianSolver&&) noexcept = default;

ShadowMask NewtonianSolver::shadow(const Attitude& attitude) const {
  ShadowMask mask;
  mask.attitude = attitude;
  const Eigen::Vector3d v = geometry::velocity_direction_B(attitude.alpha_rad, attitude.beta_rad);
  const Eigen::Vector3f vf = v.cast<float>();
  const double offset = ray_offset_m_;
  const bool sub = options_.mode == ShadowMode::subsample;
  const std::vector<Eigen::Vector2d> pattern = sub ? subsample_pattern(options_.subsamples)
                                                   : std::vector<Eigen::Vector2d>{{1.0 / 3, 1.0 / 3}};
  const std::size_t m = pattern.size();

  std::vector<std::uint32_t> facing;
  for (std::uint32_t i : candidates_)
    if (faces_flow(panels_, i, vf)) facing.push_back(i);
  mask.facing = facing.size();

  // Rays in chunks of about kRaysPerChunk, so memory stays bounded whatever K and the mesh.
  constexpr std::size_t kRaysPerChunk = 1 << 16;
  const std::size_t panels_per_chunk = std::max<std::size_t>(1, kRaysPerChunk / m);
  std::vector<Eigen::Vector3f> origins;
  std::vector<std::uint8_t> hit;
  for (std::size_t first = 0; first < facing.size(); first += panels_per_chunk) {
    const std::size_t count = std::min(panels_per_chunk, facing.size() - first);
    origins.resize(count * m);
    hit.resize(count * m);
    for (std::size_t k = 0; k < count; ++k) {
      const std::uint32_t i = facing[first + k];
      const auto c = panels_.corners_B(i);
      const Eigen::Vector3d lift = offset * panels_.normal_B[i];
      for (std::size_t s = 0; s < m; ++s) {
        const Eigen::Vector3d p = c[0] + pattern[s].x() * (c[1] - c[0]) + pattern[s].y() * (c[2] - c[0]) + lift;
        origins[k * m + s] = p.cast<float>();
      }
    }
    scene().occluded(origins, vf, static_cast<float>(offset), hit);
    mask.rays_cast += origins.size();

    for (std::size_t k = 0; k < count; ++k) {
      std::size_t wet = 0;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (std::size_t s = 0; s < m; ++s) {
        if (hit[k * m + s]) continue;
        ++wet;
        sum += origins[k * m + s].cast<double>();
      }
      if (wet == m) continue;
      const std::uint32_t i = facing[first + k];
      ShadowMask::Partial p;
      p.panel = i;
      p.wetted = static_cast<float>(static_cast<double>(wet) / m);
      // Centroid of the wetted sub-samples, back on the panel's plane.
      p.wetted_centroid_B = wet ? Eigen::Vector3d(sum / wet - offset * panels_.normal_B[i]) : panels_.centroid_B[i];
      if (!sub) p.wetted_centroid_B = panels_.centroid_B[i];
      mask.not_wetted.push_back(p);
    }
  }
  return mask;
}

AttitudeGeometry NewtonianSolver::integrate(const ShadowMask& mask) const {
  AttitudeGeometry g;
  g.attitude = mask.attitude;
  g.rays_cast = mask.rays_cast;
  const Eigen::Vector3d v = geometry::velocity_direction_B(mask.attitude.alpha_rad, mask.attitude.beta_rad);
  double facing = 0.0;
  for (std::size_t k = 0; k < kNumParts; ++k) {
    PartGeometry& pg = g.parts[k];
    const std::size_t b = panels_.part_begin[k], e = panels_.part_begin[k + 1];
    pg.panels = e - b;
    pg.total_vector = panels_.total_area_vector_B[k];
    pg.total_moment = panels_.total_area_moment_B[k];
    for (std::size_t i = b; i < e; ++i) pg.area_m2 += panels_.area_m2[i];
    facing_pass(panels_, b, e, float(v.x()), float(v.y()), float(v.z()), pg, facing);
  }
  g.facing = static_cast<std::size_t>(facing);
  // Corrections for facing panels that are not fully wetted: remove the full share the
  // facing pass gave them, add the wetted share at the wetted centroid.
  for (const auto& p : mask.not_wetted) {
    const std::size_t i = p.panel;
    PartGeometry& pg = g.parts[part_index(panels_.part[i])];
    const Eigen::Vector3d& n = panels_.normal_B[i];
    // Same incidence as the facing pass gave it (float), so the correction removes exactly
    // what the pass added, up to rounding.
    const float sf = panels_.nx[i] * float(v.x()) + panels_.ny[i] * float(v.y()) + panels_.nz[i] * float(v.z());
    const double A = panels_.area_m2[i], s = sf, w = p.wetted;
    const Eigen::Vector3d arm_full = panels_.centroid_B[i].cross(n);
    const Eigen::Vector3d arm_wet = p.wetted_centroid_B.cross(n);
    pg.pressure_vector += (w - 1.0) * A * s * s * n;
    pg.pressure_moment += A * s * s * (w * arm_wet - arm_full);
    pg.wetted_vector += (w - 1.0) * A * n;
    pg.wetted_moment += A * (w * arm_wet - arm_full);
    pg.wetted_area_m2 += (w - 1.0) * A;
  }
  return g;
}

std::vector<AttitudeGeometry> NewtonianSolver::geometry(std::span<const Attitude> attitudes) const {
  std::vector<AttitudeGeometry> out(attitudes.size());
  tbb::parallel_for(std::size_t(0), attitudes.size(), [&](std::size_t i) { out[i] = geometry(attitudes[i]); });
  return out;
}

std::ostream& operator<<(std::ostream& os, const AttitudeGeometry& g) {
  return os << "AttitudeGeometry{" << g.attitude << ", facing " << g.facing << ", rays " << g.rays_cast
            << ", wetted " << g.wetted_area_m2() << " of " << g.area_m2() << " m^2}";
}

}  // namespace capsule::aero
