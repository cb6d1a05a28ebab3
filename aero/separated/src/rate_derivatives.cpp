#include "capsule/aero/rate_derivatives.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "capsule/common/error.hpp"
#include "capsule/geometry/ray_scene.hpp"
#include "capsule/geometry/transform.hpp"

namespace capsule::aero {
namespace {

// A force (m^2) and a moment about the nose (m^3), per unit dynamic pressure.
struct Load {
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
  Eigen::Vector3d M = Eigen::Vector3d::Zero();
  Load& operator+=(const Load& o) {
    F += o.F;
    M += o.M;
    return *this;
  }
};

// Panels per task: large enough that a task's work dwarfs its scheduling, and a fixed
// split (deterministic reduce) so the sums do not depend on the thread count.
constexpr std::size_t kGrain = 1 << 14;

// The loads of one attitude, per part. `load(i, w, r_w)` is panel i's load with wetted
// fraction w and wetted centroid r_w; `facing` its facing flag at q = 0. Every facing panel
// is first taken as wetted entirely (w = 1 at its centroid; the others w = 0), then the
// partial panels of the mask are corrected, as NewtonianSolver::integrate() does.
template <class PanelLoad>
std::array<Load, kNumParts> part_loads(const Panels& P, const ShadowMask& mask, const PanelLoad& load) {
  const Eigen::Vector3f vf = geometry::velocity_direction_B(mask.attitude.alpha_rad, mask.attitude.beta_rad).cast<float>();
  std::array<Load, kNumParts> out;
  for (std::size_t k = 0; k < kNumParts; ++k) {
    const tbb::blocked_range<std::size_t> range(P.part_begin[k], P.part_begin[k + 1], kGrain);
    out[k] = tbb::parallel_deterministic_reduce(
        range, Load{},
        [&](const tbb::blocked_range<std::size_t>& r, Load acc) {
          for (std::size_t i = r.begin(); i != r.end(); ++i)
            acc += load(i, faces_flow(P, i, vf) ? 1.0 : 0.0, P.centroid_B[i]);
          return acc;
        },
        [](Load a, const Load& b) { return a += b; });
  }
  for (const auto& p : mask.not_wetted) {
    const std::size_t i = p.panel;
    assert(i < P.size() && faces_flow(P, i, vf));
    Load& part = out[part_index(P.part[i])];
    const Load full = load(i, 1.0, P.centroid_B[i]);
    const Load share = load(i, double(p.wetted), p.wetted_centroid_B);
    part.F += share.F - full.F;
    part.M += share.M - full.M;
  }
  return out;
}

// The result of the parts' loads over q, `sums` (a part without panels has none): the parts'
// coefficients and their total, and the wetted share of the area by the panels' wetted fractions
// `w` (float or double).
template <class Fractions>
AeroResult result_of_part_loads(const Panels& P, const std::array<Load, kNumParts>& sums, const Fractions& w,
                                const AeroCase& c, const Attitude& at, double cpm) {
  AeroResult r;
  r.attitude = at;
  r.mach = c.flow.mach;
  r.cp_max = cpm;
  for (std::size_t k = 0; k < kNumParts; ++k) {
    if (P.part_begin[k + 1] == P.part_begin[k]) continue;
    r.parts[k] = make_coefficients(sums[k].F, sums[k].M, at, c.ref);
    r.F_over_q_B += sums[k].F;
    r.M_nose_over_q_B += sums[k].M;
  }
  r.total = make_coefficients(r.F_over_q_B, r.M_nose_over_q_B, at, c.ref);
  double wetted = 0.0;
  for (std::size_t i = 0; i < P.size(); ++i) wetted += double(w[i]) * P.area_m2[i];
  r.wetted_fraction = P.total_area_m2 > 0.0 ? wetted / P.total_area_m2 : 0.0;
  return r;
}

void validate(const AeroCase& c) {
  c.flow.validate();
  c.ref.validate();
}

// The particle path of rate_derivatives.hpp, backward from x0: the solution of
// dx/dtau = v + Omega y_B x (x - P), Omega = q_hat / c, a rotation about y_B by theta =
// Omega tau about the instantaneous centre plus the drift along y_B:
//   x(tau) = x0 + v_par tau + v_perp sin(theta)/Omega + (y x v_perp)(1 - cos theta)/Omega
//            + sin(theta) (y x a) + (1 - cos theta) y x (y x a),   a = x0 - P,
// written with sin(theta)/theta and 2 sin^2(theta/2)/theta so that it stays exact as Omega -> 0.
struct ParticlePath {
  Eigen::Vector3d v, pivot;
  double omega;  // q_hat / c, 1/m
  Eigen::Vector3d at(const Eigen::Vector3d& x0, double tau) const {
    const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
    const double theta = omega * tau;
    if (theta == 0.0) return x0 + tau * v;
    const double s = std::sin(theta), h = std::sin(0.5 * theta);
    const double one_minus_cos = 2.0 * h * h;
    const Eigen::Vector3d v_par = v.y() * y, v_perp = v - v_par;
    const Eigen::Vector3d a = x0 - pivot, ya = y.cross(a);
    return x0 + tau * v_par + (tau * s / theta) * v_perp + (tau * one_minus_cos / theta) * y.cross(v_perp) + s * ya +
           one_minus_cos * y.cross(ya);
  }
};

}  // namespace

std::ostream& operator<<(std::ostream& os, const RateCoefficients& d) {
  return os << "RateCoefficients{Cm_q " << d.Cm_q << ", CN_q " << d.CN_q << ", CA_q " << d.CA_q << ", CL_q " << d.CL_q
            << ", CD_q " << d.CD_q << " /rad (c/V)}";
}

std::ostream& operator<<(std::ostream& os, const RateDerivatives& d) {
  os << "RateDerivatives{" << d.attitude << ", Cp_max " << d.cp_max << ", total "
     << static_cast<const RateCoefficients&>(d);
  for (std::size_t k = 0; k < kNumParts; ++k)
    if (d.parts[k]) os << ", " << geometry::to_string(geometry::kAllParts[k]) << " " << *d.parts[k];
  return os << "}";
}

RateDerivatives rate_derivatives(const NewtonianSolver& solver, const ShadowMask& mask, const AeroCase& c) {
  validate(c);
  const Panels& P = solver.panels();
  const Attitude& at = mask.attitude;
  const Eigen::Vector3d v = geometry::velocity_direction_B(at.alpha_rad, at.beta_rad);
  const Eigen::Vector3d pivot = c.ref.point_B;
  const double inv_c = 1.0 / c.ref.length_m;
  const Eigen::Vector3d y_B = Eigen::Vector3d::UnitY();

  // d(s^2)/dq_hat = 2 s0 s1 per unit Cp_max; the load's derivative is -Cp_max times this sum.
  const auto load = [&](std::size_t i, double w, const Eigen::Vector3d& r_w) {
    Load l;
    if (w == 0.0) return l;
    const Eigen::Vector3d& n = P.normal_B[i];
    const double s0 = n.dot(v);
    const double s1 = n.dot(y_B.cross(r_w - pivot)) * inv_c;
    const double k = w * P.area_m2[i] * 2.0 * s0 * s1;
    l.F = k * n;
    l.M = k * r_w.cross(n);
    return l;
  };
  const std::array<Load, kNumParts> sums = part_loads(P, mask, load);

  RateDerivatives out;
  out.attitude = at;
  out.cp_max = cp_max(c.flow);
  // make_coefficients is linear in (F, M) for every field taken here, so it maps the
  // derivatives of the loads to the derivatives of the coefficients.
  const auto to_rate = [&](const Load& l) {
    const Coefficients k = make_coefficients(-out.cp_max * l.F, -out.cp_max * l.M, at, c.ref);
    RateCoefficients r;
    r.Cm_q = k.Cm;
    r.CN_q = k.CN;
    r.CA_q = k.CA;
    r.CL_q = k.CL;
    r.CD_q = k.CD;
    r.CF_B_q = k.CF_B;
    r.CM_B_q = k.CM_B;
    return r;
  };
  Load total;
  for (std::size_t k = 0; k < kNumParts; ++k) {
    if (P.part_begin[k + 1] == P.part_begin[k]) continue;
    out.parts[k] = to_rate(sums[k]);
    total += sums[k];
  }
  static_cast<RateCoefficients&>(out) = to_rate(total);
  return out;
}

RateDerivatives rate_derivatives(const NewtonianSolver& solver, const Attitude& at, const AeroCase& c) {
  validate(c);
  return rate_derivatives(solver, solver.shadow(at), c);
}

AeroResult evaluate_pitching(const NewtonianSolver& solver, const ShadowMask& mask, const AeroCase& c, double q_hat) {
  validate(c);
  if (!std::isfinite(q_hat)) throw InputError("evaluate_pitching: the pitch rate q c/V must be finite");
  const Panels& P = solver.panels();
  const Attitude& at = mask.attitude;
  const Eigen::Vector3d v = geometry::velocity_direction_B(at.alpha_rad, at.beta_rad);
  // Local velocity over V of a point r: v_hat + q_hat (y_B x (r - P)) / c.
  const Eigen::Vector3d omega_hat = Eigen::Vector3d::UnitY() * (q_hat / c.ref.length_m);
  const Eigen::Vector3d pivot = c.ref.point_B;
  const double cpm = cp_max(c.flow);
  std::array<double, kNumParts> cp_lee{};
  for (std::size_t k = 0; k < kNumParts; ++k) cp_lee[k] = c.model.leeward[k].cp(c.flow);

  // Wetted share w at r_w: Cp_max max(0, s)^2 with the local velocity there; the rest of
  // the panel: the leeward law, with the arm integrate() gives it (A c - w A r_w).
  const auto load = [&](std::size_t i, double w, const Eigen::Vector3d& r_w) {
    const Eigen::Vector3d& n = P.normal_B[i];
    const double A = P.area_m2[i];
    const Eigen::Vector3d cxn = P.centroid_B[i].cross(n);
    Load l;
    if (w > 0.0) {
      const double s = std::max(0.0, n.dot(v + omega_hat.cross(r_w - pivot)));
      const double f = w * A * cpm * s * s;
      l.F = -f * n;
      l.M = -f * r_w.cross(n);
    }
    const double lee = cp_lee[part_index(P.part[i])];
    if (lee != 0.0) {
      l.F -= lee * (1.0 - w) * A * n;
      l.M -= lee * (A * cxn - w * A * r_w.cross(n));
    }
    return l;
  };
  const std::array<Load, kNumParts> sums = part_loads(P, mask, load);
  return result_of_part_loads(P, sums, mask.wetted_fraction(P), c, at, cpm);
}

AeroResult evaluate_pitching_moving_shadow(const NewtonianSolver& solver, const AeroCase& c, const Attitude& at,
                                           double q_hat, const ShadowOptions& options, PitchingShadowPath path) {
  validate(c);
  options.validate();
  if (!std::isfinite(q_hat))
    throw InputError("evaluate_pitching_moving_shadow: the pitch rate q c/V must be finite");
  if (!std::isfinite(at.alpha_rad) || !std::isfinite(at.beta_rad))
    throw InputError("evaluate_pitching_moving_shadow: the attitude must be finite");
  const Panels& P = solver.panels();
  const geometry::RayScene& scene = solver.scene();
  const Eigen::Vector3d v = geometry::velocity_direction_B(at.alpha_rad, at.beta_rad);
  const Eigen::Vector3d pivot = c.ref.point_B;
  const Eigen::Vector3d omega_hat = Eigen::Vector3d::UnitY() * (q_hat / c.ref.length_m);
  const auto local_velocity = [&](const Eigen::Vector3d& r) -> Eigen::Vector3d {
    return v + omega_hat.cross(r - pivot);
  };
  const auto faces = [&](std::size_t i, const Eigen::Vector3d& u) {
    const Eigen::Vector3f uf = u.cast<float>();
    return P.nx[i] * uf.x() + P.ny[i] * uf.y() + P.nz[i] * uf.z() > 0.0f;
  };
  const bool sub = options.mode == ShadowMode::subsample;
  const std::vector<Eigen::Vector2d> pattern = sub ? subsample_pattern(options.subsamples)
                                                   : std::vector<Eigen::Vector2d>{{1.0 / 3, 1.0 / 3}};
  const std::size_t m = pattern.size();
  const double offset = scene.ray_offset_m();

  // Which panels get rays: the solver's candidates (its hull test), or all.
  std::vector<std::uint8_t> candidate(P.size(), options.cull_supporting ? 0 : 1);
  if (options.cull_supporting)
    for (const std::uint32_t i : solver.shadow_candidates()) candidate[i] = 1;

  // The polyline of a particle path: chord j runs from tau_j to tau_{j+1}, tau_0 = 0,
  // tau_j = L rho^(j - K) (j >= 1, rho = 64^(1/(K - 1))), L = 1.1 scale_m() (the path,
  // |dx/dtau| = 1 + O(q_hat), has left the bounding box before L), the last chord
  // continued to infinity. Straight paths (q_hat = 0, or the tangent) need one ray.
  const bool curved = path == PitchingShadowPath::particle_path && q_hat != 0.0;
  const std::size_t K = curved ? std::size_t(kPitchingPathSegments) : 1;
  std::vector<double> tau(K + 1, 0.0);
  if (curved) {
    const double L = 1.1 * scene.scale_m();
    const double rho = std::pow(64.0, 1.0 / double(K - 1));
    for (std::size_t k = 1; k <= K; ++k) tau[k] = L * std::pow(rho, double(k) - double(K));
  }
  const ParticlePath particle{v, pivot, q_hat / c.ref.length_m};
  constexpr float kInfinity = std::numeric_limits<float>::infinity();

  // Per panel: wetted fraction and wetted centroid. Tasks of whole panels, about
  // kRaysPerTask rays each (bounded memory whatever K and the sub-samples); each panel's
  // result is its own, so the split does not change it.
  std::vector<double> w(P.size(), 0.0);
  std::vector<Eigen::Vector3d> r_w(P.size());
  constexpr std::size_t kRaysPerTask = 1 << 18;
  const std::size_t panels_per_task = std::clamp<std::size_t>(kRaysPerTask / (m * K), 1, 1 << 12);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, P.size(), panels_per_task), [&](const tbb::blocked_range<std::size_t>& range) {
        std::vector<Eigen::Vector3f> origins, dirs;
        std::vector<float> tfar;
        std::vector<std::uint8_t> facing(range.size() * m);
        std::vector<std::uint32_t> ray_sample;  // the sample (k * m + s) of each ray
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          const std::size_t k = i - range.begin();
          const auto cn = P.corners_B(i);
          const Eigen::Vector3d lift = offset * P.normal_B[i];
          for (std::size_t s = 0; s < m; ++s) {
            // The solver's sample point (lifted), and in centroid mode its centroid for u.
            const Eigen::Vector3d p = cn[0] + pattern[s].x() * (cn[1] - cn[0]) + pattern[s].y() * (cn[2] - cn[0]);
            const Eigen::Vector3d u = local_velocity(sub ? p : P.centroid_B[i]);
            facing[k * m + s] = faces(i, u);
            if (!facing[k * m + s] || !candidate[i]) continue;
            const Eigen::Vector3d o = p + lift;
            if (!curved) {
              origins.push_back(o.cast<float>());
              // Unit; exactly the solver's v_hat at q_hat = 0.
              dirs.push_back((q_hat == 0.0 ? v : Eigen::Vector3d(u.normalized())).cast<float>());
              tfar.push_back(kInfinity);
              ray_sample.push_back(std::uint32_t(k * m + s));
              continue;
            }
            Eigen::Vector3d a = o;  // the path starts at the lifted origin, as the solver's ray
            for (std::size_t j = 0; j < K; ++j) {
              const Eigen::Vector3d b = particle.at(o, tau[j + 1]);
              const Eigen::Vector3d d = (b - a).normalized();
              // From the surface: the solver's origin and tnear; then each chord starts at
              // its vertex (origin pulled back by tnear) and overlaps the next by tnear.
              origins.push_back((j == 0 ? a : Eigen::Vector3d(a - offset * d)).cast<float>());
              dirs.push_back(d.cast<float>());
              tfar.push_back(j + 1 == K ? kInfinity : float((b - a).norm() + 2.0 * offset));
              ray_sample.push_back(std::uint32_t(k * m + s));
              a = b;
            }
          }
        }
        std::vector<std::uint8_t> hit(origins.size(), 0);
        scene.occluded(origins, dirs, float(offset), hit, tfar);
        std::vector<std::uint8_t> shadowed(range.size() * m, 0);
        for (std::size_t r = 0; r < hit.size(); ++r)
          if (hit[r]) shadowed[ray_sample[r]] = 1;
        // As NewtonianSolver::shadow: the fraction in float, the wetted centroid the mean
        // of the float sample origins brought back to the plane; the centroid when all
        // samples (or in centroid mode) are wetted.
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          const std::size_t k = i - range.begin();
          const auto cn = P.corners_B(i);
          const Eigen::Vector3d lift = offset * P.normal_B[i];
          std::size_t wet = 0;
          Eigen::Vector3d sum = Eigen::Vector3d::Zero();
          for (std::size_t s = 0; s < m; ++s) {
            if (!facing[k * m + s] || shadowed[k * m + s]) continue;
            ++wet;
            const Eigen::Vector3d p = cn[0] + pattern[s].x() * (cn[1] - cn[0]) + pattern[s].y() * (cn[2] - cn[0]);
            sum += Eigen::Vector3d((p + lift).cast<float>().cast<double>());
          }
          if (wet == m) {  // and every wetted panel in centroid mode (m = 1)
            w[i] = 1.0;
            r_w[i] = P.centroid_B[i];
          } else if (wet > 0) {
            w[i] = double(static_cast<float>(static_cast<double>(wet) / double(m)));
            r_w[i] = sum / double(wet) - lift;
          } else {
            w[i] = 0.0;
            r_w[i] = P.centroid_B[i];
          }
        }
      });

  // Loads as evaluate_pitching: the wetted share at r_w with the local velocity there, the
  // rest of the panel the leeward law.
  const double cpm = cp_max(c.flow);
  std::array<double, kNumParts> cp_lee{};
  for (std::size_t k = 0; k < kNumParts; ++k) cp_lee[k] = c.model.leeward[k].cp(c.flow);
  const auto load = [&](std::size_t i) {
    const Eigen::Vector3d& n = P.normal_B[i];
    const double A = P.area_m2[i];
    Load l;
    if (w[i] > 0.0) {
      const double s = std::max(0.0, n.dot(local_velocity(r_w[i])));
      const double f = w[i] * A * cpm * s * s;
      l.F = -f * n;
      l.M = -f * r_w[i].cross(n);
    }
    const double lee = cp_lee[part_index(P.part[i])];
    if (lee != 0.0) {
      l.F -= lee * (1.0 - w[i]) * A * n;
      l.M -= lee * (A * P.centroid_B[i].cross(n) - w[i] * A * r_w[i].cross(n));
    }
    return l;
  };
  std::array<Load, kNumParts> sums;
  for (std::size_t k = 0; k < kNumParts; ++k) {
    if (P.part_begin[k + 1] == P.part_begin[k]) continue;
    sums[k] = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<std::size_t>(P.part_begin[k], P.part_begin[k + 1], kGrain), Load{},
        [&](const tbb::blocked_range<std::size_t>& range, Load acc) {
          for (std::size_t i = range.begin(); i != range.end(); ++i) acc += load(i);
          return acc;
        },
        [](Load a, const Load& b) { return a += b; });
  }
  return result_of_part_loads(P, sums, w, c, at, cpm);
}

AeroResult evaluate_pitching_moving_shadow(const NewtonianSolver& solver, const AeroCase& c, const Attitude& at,
                                           double q_hat) {
  return evaluate_pitching_moving_shadow(solver, c, at, q_hat, solver.options());
}

double cmq_2VD_from_cV(double cmq_cV, double c_m, double D_m) {
  if (!std::isfinite(c_m) || !(c_m > 0.0))
    throw InputError("cmq_2VD_from_cV: the reference length c must be a positive length in m");
  if (!std::isfinite(D_m) || !(D_m > 0.0))
    throw InputError("cmq_2VD_from_cV: the diameter D must be a positive length in m");
  return cmq_cV * 2.0 * c_m * c_m / (D_m * D_m);
}

}  // namespace capsule::aero
