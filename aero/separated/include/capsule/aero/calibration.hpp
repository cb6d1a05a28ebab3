#pragma once
// Trim of the whole capsule under an afterbody model, and the calibration of the reattachment
// model's parameters against a given trim angle (and L/D), e.g. the flight trim of TR-651
// (13-15 deg against 17 deg Newtonian; L/D about 10 % below Newtonian).
#include <optional>
#include <ostream>

#include "capsule/common/angles.hpp"
#include "capsule/aero/afterbody.hpp"

namespace capsule::aero {

/// The whole capsule's static derivatives under an afterbody model at alpha (beta 0): central
/// differences of SplitBody::coefficients at h and h/2, Richardson-extrapolated, as
/// static_derivatives() does for the panel solver (its Cm_alpha_error likewise).
StaticDerivatives model_static_derivatives(const SplitBody& body, double alpha_rad, const FlowCondition& flow,
                                           const AfterbodyModel& model, const Reference& ref,
                                           double step_rad = kDefaultDerivativeStepRad);

struct ModelTrim {
  double alpha_rad = 0.0;
  Coefficients at_trim;
  double Cm_alpha = 0.0;  ///< per rad, derivatives.Cm_alpha
  StaticDerivatives derivatives;  ///< model_static_derivatives at the trim
  bool stable = false;
};
/// The stable trim (C_m falling through zero as alpha grows) nearest alpha = 0 in [alpha_min,
/// alpha_max] at beta 0: a scan at `scan_step_rad` over the whole range, the bracket nearest 0
/// refined by TOMS 748. Empty when there is none.
std::optional<ModelTrim> find_model_trim(const SplitBody& body, const FlowCondition& flow, const AfterbodyModel& model,
                                         const Reference& ref, double alpha_min_rad = 0.0, double alpha_max_rad = 0.7,
                                         double scan_step_rad = 0.5 * kDeg);

struct Calibration {
  double turn_rad = 0.0;
  double q_ratio = 0.0;
  AfterbodyModel model;          ///< reattachment:turn_deg=..,q_ratio=..
  ModelTrim trim;                ///< at the target trim angle (to the root tolerance)
  bool ld_target_met = false;    ///< false when no turn in the search range reaches the L/D target
  /// The |L/D| at trim seen over the turns scanned (2-60 deg, every 2 deg, those that trim).
  double ld_min = 0.0, ld_max = 0.0;
};
std::ostream& operator<<(std::ostream& os, const Calibration& c);

/// For a turn angle nu, the dynamic-pressure ratio eta that makes C_m(target) = 0 (TOMS 748 on
/// eta in [0, 10]); with an L/D target (the magnitude |L/D| at trim), also nu: a scan of nu over
/// 2-60 deg every 2 deg (skipping turns no eta trims) and TOMS 748 in the first bracket. Without it, nu = `turn_rad`. Throws
/// capsule::InputError of field "target_trim_deg" when no eta in [0, 10] trims there (the
/// Newtonian capsule already trims below the target, or the afterbody cannot move it so far).
Calibration calibrate_reattachment(const SplitBody& body, const FlowCondition& flow, const Reference& ref,
                                   double target_trim_rad, std::optional<double> target_ld, double turn_rad);

}  // namespace capsule::aero
