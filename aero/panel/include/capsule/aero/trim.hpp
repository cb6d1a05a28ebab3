#pragma once
// Trim angles: the one trim finder over a moment function C_m(alpha) (the panel solver, the split
// model, a table's interpolant), and the panel solver's trims with their static derivatives.
#include <functional>
#include <optional>
#include <ostream>
#include <span>
#include <vector>

#include "capsule/common/angles.hpp"
#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/solver.hpp"

namespace capsule::aero {

// ---- the one trim finder ---------------------------------------------------------------------

/// A pitching-moment curve C_m(alpha), alpha in rad, everything else held.
using MomentCurve = std::function<double(double alpha_rad)>;

/// When a bracket [x, y] of a root is narrow enough: |x - y| < absolute_rad, or, with
/// relative_bits > 0, within 2^(1 - relative_bits) of the smaller |x|, |y| (Boost's eps_tolerance).
struct TrimTolerance {
  double absolute_rad = 1e-7;
  int relative_bits = 0;
};

/// A zero of C_m: alpha, and whether C_m falls through it (C_m >= 0 just below, < 0 just above on
/// the scan: statically stable by the curve alone).
struct CmRoot {
  double alpha_rad = 0.0;
  bool falling = false;
  std::size_t cell = 0;  ///< scan index i: the root lies in [alpha_i, alpha_i+1] (at alpha_i when C_m is 0 there)
};

/// The scan of a trim search: n = max(2, ceil((max - min)/step) + 1) evenly spaced alphas from
/// min to max inclusive.
std::vector<double> trim_scan_alphas(double alpha_min_rad, double alpha_max_rad, double step_rad);

/// Every C_m = 0 on a scan, ascending: alpha ascending, cm the curve's values there. A scan point
/// where cm is exactly 0 is a root; each sign change between neighbours is refined on `curve` by
/// TOMS 748 (at most 100 iterations) to `tol`, the root the final bracket's midpoint. An empty
/// `curve` means cm is piecewise linear between the scan points (a table over its own grid): the
/// root is the secant's, exact for it.
std::vector<CmRoot> find_trims(std::span<const double> alpha, std::span<const double> cm, const MomentCurve& curve,
                               TrimTolerance tol = {});
/// The same over the scan trim_scan_alphas(min, max, step) of `curve`.
std::vector<CmRoot> find_trims(const MomentCurve& curve, double alpha_min_rad, double alpha_max_rad, double step_rad,
                               TrimTolerance tol = {});
/// The falling root nearest alpha = 0 (the first of two as near).
std::optional<CmRoot> nearest_stable_trim(const std::vector<CmRoot>& roots);

/// The falling zero of `curve` nearest alpha = 0 in [min, max], searched outward: from alpha = 0
/// (or the end of the range nearest it) in steps of `step` up and down, each side stopping at its
/// first bracket with C_m >= 0 below and < 0 above; the bracket whose inner edge lies nearer 0 is
/// refined (TOMS 748 to `tol`). Cheaper than a whole scan when the trim lies near 0.
std::optional<double> nearest_stable_trim(const MomentCurve& curve, double alpha_min_rad, double alpha_max_rad,
                                          double step_rad, TrimTolerance tol = {});

/// Everything that fixes a coefficient besides the attitude.
struct AeroCase {
  FlowCondition flow;
  PressureModel model;
  Reference ref;
};

/// d/d(alpha) of C_m, C_L, C_N, C_A, per radian, at fixed beta.
struct StaticDerivatives {
  double Cm_alpha = 0, CL_alpha = 0, CN_alpha = 0, CA_alpha = 0;
  double step_rad = 0;
  /// |Richardson-extrapolated - central difference at h/2| for C_m_alpha: an estimate of the
  /// truncation error of the h/2 difference, hence a conservative bound on that of the
  /// reported (extrapolated) value.
  double Cm_alpha_error = 0;
};
std::ostream& operator<<(std::ostream& os, const StaticDerivatives& d);

/// Default step 0.5 deg. Why: with the zero leeward law, C_m(alpha) of a faceted body is
/// smooth between shadow events (s^2 makes a panel's appearance at grazing incidence C^1;
/// a non-zero leeward Cp or a centroid-mode shadow boundary makes it jump by one panel's
/// share, which a difference straddling the jump sees as O(jump/h)), so the central difference's
/// truncation error h^2 C_m'''/6 is ~1e-5 /rad at h = 0.5 deg, while the float rounding of
/// the integration (~1e-7 relative) divided by 2h stays ~1e-5 too; a smaller step buys
/// rounding, a larger one truncation. The reported value is Richardson-extrapolated from h
/// and h/2 (fourth order), and the difference is reported as the error estimate.
inline constexpr double kDefaultDerivativeStepRad = 0.5 * kDeg;

StaticDerivatives static_derivatives(const NewtonianSolver& solver, const Attitude& at, const AeroCase& c,
                                     double step_rad = kDefaultDerivativeStepRad);

struct TrimPoint {
  double alpha_rad = 0.0;
  bool stable = false;  ///< C_m_alpha < 0
  AeroResult result;
  StaticDerivatives derivatives;
  /// Centre of pressure minus the moment reference point along x_B, m (x_cp - x_cg).
  double x_cp_minus_ref_m = 0.0;
};

struct TrimOptions {
  double alpha_min_rad = 0.0;
  double alpha_max_rad = 60.0 * kDeg;
  /// Scan step for sign changes of C_m; roots closer than this may be missed.
  double scan_step_rad = 0.5 * kDeg;
  double tolerance_rad = 1e-7;
  double derivative_step_rad = kDefaultDerivativeStepRad;
  /// Throws capsule::InputError naming --alpha-range-deg.
  void validate() const;
};

struct TrimAnalysis {
  std::vector<TrimPoint> trims;  ///< every C_m = 0 in the range, ascending alpha
  /// Index of the stable trim nearest alpha = 0, if any.
  std::optional<std::size_t> primary;
};

/// The trims on a scan already evaluated (alpha ascending, cm the solver's C_m there, at beta):
/// each root by the one trim finder on the solver to options.tolerance_rad, its coefficients and
/// static derivatives, and the primary. `evaluations`, when given, gains the attitudes evaluated
/// here (the refinement's, and 5 per root: its result and the derivatives' 4).
TrimAnalysis trims_on_scan(const NewtonianSolver& solver, double beta_rad, const AeroCase& c, const TrimOptions& options,
                           std::span<const double> alpha, std::span<const double> cm,
                           std::size_t* evaluations = nullptr);

/// Scans C_m(alpha) at fixed beta, refines each sign change (TOMS 748), and evaluates the
/// derivatives there. Each scan attitude's geometry is computed once (in parallel).
TrimAnalysis find_trims(const NewtonianSolver& solver, double beta_rad, const AeroCase& c, const TrimOptions& options = {});

}  // namespace capsule::aero
