#pragma once
// Quasi-steady pitch-rate derivatives of the modified-Newtonian panel model: the heat
// shield's ("forebody") rotational damping of any mesh. The afterbody's separated-flow
// contribution (the time-lag model) is added elsewhere.
//
// Model. The capsule pitches at rate q about the reference point P = ref.point_B (the CG,
// which is also the rotation centre), omega_B = (0, q, 0). A point r of the body moves
// relative to the air at u = v_B + omega x (r - P), and the flow meets the body from the
// direction of u. With the non-dimensional rate q_hat = q c / V (c = Reference::length_m,
// the report's c/V convention, docs/notation.md), a panel's incidence term is
//   s(q_hat) = n . u / V = s0 + q_hat s1,   s0 = n . v_hat,   s1 = n . (y_B x (r_w - P)) / c,
// with r_w the panel's wetted centroid, and its windward pressure is Cp = Cp_max s^2. This
// s is (|u|/V) sin(theta_local): the Newtonian law in the local dynamic pressure rho |u|^2/2,
// referred to the free-stream q. Hence, per wetted panel (fraction w, area A),
//   dCp/dq_hat = 2 Cp_max s0 s1   at q_hat = 0,
// and the derivatives are panel sums with the arms of integrate(): force -w A dCp n, moment
// about the nose -w A dCp (r_w x n), moved to P.
//
// What is held fixed (quasi-steady, documented approximations):
// - The shadow mask is that of q = 0. A panel whose wetted/shadowed state would change with
//   q sits where s -> 0 (the windward/leeward boundary, or a shadow boundary, which on a
//   convex-enough body is itself a grazing line), and d(s^2)/ds = 2 s vanishes there: the
//   boundary's motion changes the coefficients at O(q_hat^2), not their first derivative.
//   A cast shadow (a concave body: the stepped Gemini's shoulder over its RCS cylinder) has
//   its boundary on loaded panels, and its motion is a first-order term this misses:
//   evaluate_pitching_moving_shadow() recomputes the shadow with q. On gemini-stepped the
//   error is up to 0.038 in C_m_q (5 %) and 0.049 in C_N_q (12 %), near alpha 20 deg, and
//   zero below 13.2 deg (docs/dynamic_stability.md).
// - The leeward and shadowed pressure (LeewardLaw) does not depend on q: it is a constant
//   (0, the vacuum limit or a base Cp) of Mach alone, so its rate derivative is zero.
// - Within a panel, s1 is evaluated at the (wetted) centroid (centroid collocation, like the
//   solver's integration): the neglected intra-panel second moment of area makes the panel
//   sum converge to the surface integral at O(h^2).
#include <array>
#include <optional>
#include <ostream>

#include <Eigen/Core>

#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/aero/trim.hpp"

namespace capsule::aero {

/// Derivatives with respect to q_hat = q c / V (per rad; c = Reference::length_m), of the
/// coefficients of coefficients.hpp (reference ref.area_m2, ref.length_m), moments about
/// ref.point_B, which is also the rotation centre.
struct RateCoefficients {
  double Cm_q = 0, CN_q = 0, CA_q = 0, CL_q = 0, CD_q = 0;
  Eigen::Vector3d CF_B_q = Eigen::Vector3d::Zero();  ///< d(F/(qS))/dq_hat, body axes
  Eigen::Vector3d CM_B_q = Eigen::Vector3d::Zero();  ///< d(M_ref/(qSc))/dq_hat, body axes (Cl_q, Cm_q, Cn_q)
};

/// Totals (the base) and per part.
struct RateDerivatives : RateCoefficients {
  Attitude attitude;
  double cp_max = 0.0;
  std::array<std::optional<RateCoefficients>, kNumParts> parts;  ///< parts present in the mesh
};
std::ostream& operator<<(std::ostream& os, const RateCoefficients& d);
std::ostream& operator<<(std::ostream& os, const RateDerivatives& d);

/// The analytic derivatives at q = 0 for the attitude and wetted state of `mask` (which must
/// come from `solver`). Panel sums in double, in parallel (TBB, deterministic order).
/// Throws capsule::InputError for an invalid flow or reference.
RateDerivatives rate_derivatives(const NewtonianSolver& solver, const ShadowMask& mask, const AeroCase& c);
/// Casts the shadow rays of `at`, then as above.
RateDerivatives rate_derivatives(const NewtonianSolver& solver, const Attitude& at, const AeroCase& c);

/// Second path: the coefficients of the body pitching at q_hat (per-panel Cp with the local
/// velocity of each panel's wetted centroid, Cp = Cp_max max(0, s)^2 on the wetted share,
/// the leeward law on the rest; the shadow mask of q = 0). At q_hat = 0 it equals
/// evaluate(solver.integrate(mask), ...) up to the float rounding of that pass. Each
/// coefficient is exactly quadratic in q_hat while no wetted panel's s crosses 0, so a
/// central difference of it reproduces rate_derivatives() up to rounding.
/// Throws capsule::InputError for an invalid flow or reference, or a non-finite q_hat.
AeroResult evaluate_pitching(const NewtonianSolver& solver, const ShadowMask& mask, const AeroCase& c, double q_hat);

/// Which path the shadow ray of a pitching body's sample follows
/// (evaluate_pitching_moving_shadow).
enum class PitchingShadowPath {
  /// The path, in body axes, of the free-stream particle that reaches the sample r: with the
  /// air at rest and v_B fixed in body axes (q at constant alpha), traced back from r it obeys
  ///   dx/dtau = u(x) = v_hat + q_hat (y_B x (x - P)) / c,
  /// an arc of radius ~c/q_hat about the instantaneous centre of rotation (a helix off
  /// beta = 0). To first order x(tau) = r + tau u(r) + q_hat tau^2 (y_B x v_hat) / (2c): its
  /// tangent at r is the local velocity, and it bends back by the second term, which is as
  /// large as the tangent's own tilt when the occluder lies about 2 |r - P| upstream (the
  /// stepped Gemini's shoulder shadowing its RCS cylinder: the two nearly cancel). Traced as
  /// kPitchingPathSegments chords with vertices on the exact path at geometrically growing
  /// distances, L/64 ... L (L = 1.1 RayScene::scale_m(), then straight on to infinity): past
  /// L/64 a chord departs from the path by at most 0.45 % of the path's bending there. The
  /// Newtonian shadow; the default.
  particle_path,
  /// A straight ray along the local velocity u(r) (the path's tangent, without its bending):
  /// kept for comparison; it overstates the boundary's motion where the occluder is far
  /// upstream (tests/aero/test_rate_derivatives.cpp).
  local_tangent,
};
inline constexpr int kPitchingPathSegments = 32;

/// Third path, with the shadow recomputed at the rate: the coefficients of the body pitching
/// at q_hat whose shadow mask is cast at q_hat, so a cast shadow's boundary moves with the
/// rate (what rate_derivatives() and evaluate_pitching() hold fixed). Body axes B, metres;
/// q_hat = q c / V (per rad, c = ref.length_m); rotation about ref.point_B; coefficients as
/// coefficients.hpp (reference ref.area_m2, ref.length_m).
///
/// Each shadow sample of a panel (its centroid, or in subsample mode the k x k sub-sample
/// points of subsample_pattern(), the solver's) at r_j has the local velocity over V
///   u_j = v_hat + q_hat (y_B x (r_j - P)) / c   (at the panel centroid in centroid mode);
/// it faces the flow if n . u_j > 0 (the float test of faces_flow(), with u_j in float) and
/// is wetted if it faces and its shadow ray, along `path` from r_j + ray_offset_m() n with
/// tnear ray_offset_m() (solver.scene(), the solver's offset), hits nothing. A panel's wetted
/// share w (the fraction of its samples wetted, in float as the solver's; 0 or 1 in centroid
/// mode) carries Cp = Cp_max max(0, s)^2, s = n . u(r_w), at its wetted centroid r_w (the
/// panel centroid when every sample is wetted, and in centroid mode; else the mean of the
/// wetted samples), the rest of the panel the leeward law: evaluate_pitching() on the mask
/// of q_hat. Panels outside solver.shadow_candidates() (options.cull_supporting; every panel
/// casts rays without it) cast none: a panel whose plane supports the convex hull cannot be
/// shadowed along a straight ray leaving it (the body lies behind its plane), and along the
/// curved path only a sample of s < |q_hat| scale_m() / c could be, an O(q_hat^2) share of Cp.
///
/// At q_hat = 0 every ray is the solver's (one straight ray along v_hat from the same
/// origin), so with options == solver.options() the result is
/// evaluate(solver.geometry(at), c.flow, c.model, c.ref) up to the float rounding of that
/// pass. Its central difference in q_hat is the moving-shadow rate derivative; the wetted
/// state changes by whole samples, so a step must carry the shadow boundaries across many
/// samples (a ladder of steps, tests/aero/test_rate_derivatives.cpp). Rays in parallel
/// tasks (TBB); the result does not depend on the thread count.
/// Throws capsule::InputError for an invalid flow, reference or options, a non-finite
/// attitude or q_hat.
AeroResult evaluate_pitching_moving_shadow(const NewtonianSolver& solver, const AeroCase& c, const Attitude& at,
                                           double q_hat, const ShadowOptions& options,
                                           PitchingShadowPath path = PitchingShadowPath::particle_path);
/// The same with solver.options() and the particle path.
AeroResult evaluate_pitching_moving_shadow(const NewtonianSolver& solver, const AeroCase& c, const Attitude& at,
                                           double q_hat);

/// C_m_q from the c/V convention (moment reference length c, rate q c/V) to NASA's
/// (moment reference length D, rate q D/(2V)), same reference area:
///   C_m[D] = C_m[c] c/D  and  d/d(q D/(2V)) = (2c/D) d/d(q c/V), so
///   C_m_q[2V/D] = C_m_q[c/V] * 2 c^2 / D^2   (= 1/2 for D = 2c).
/// Throws capsule::InputError unless c_m and D_m are finite and positive.
double cmq_2VD_from_cV(double cmq_cV, double c_m, double D_m);

}  // namespace capsule::aero
