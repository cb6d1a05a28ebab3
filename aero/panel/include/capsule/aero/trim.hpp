#pragma once
// Trim angles and static derivatives from the panel solver.
#include <optional>
#include <ostream>
#include <vector>

#include "capsule/common/angles.hpp"
#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/solver.hpp"

namespace capsule::aero {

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

/// Scans C_m(alpha) at fixed beta, refines each sign change (TOMS 748), and evaluates the
/// derivatives there. Each scan attitude's geometry is computed once (in parallel).
TrimAnalysis find_trims(const NewtonianSolver& solver, double beta_rad, const AeroCase& c, const TrimOptions& options = {});

}  // namespace capsule::aero
