#include "capsule/aero/calibration.hpp"

#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <string>

#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"

namespace capsule::aero {
namespace {

std::string deg(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", rad / kDeg);
  return buf;
}

AfterbodyModel reattachment(double turn_rad, double q_ratio) {
  AfterbodyModel m;
  m.kind = AfterbodyModel::Kind::reattachment;
  m.reattachment.turn_rad = turn_rad;
  m.reattachment.q_ratio = q_ratio;
  return m;
}

template <class F>
double root(F f, double a, double b) {
  std::uintmax_t it = 60;
  const auto r = boost::math::tools::toms748_solve(f, a, b, boost::math::tools::eps_tolerance<double>(36), it);
  return 0.5 * (r.first + r.second);
}
}  // namespace

StaticDerivatives model_static_derivatives(const SplitBody& body, double alpha, const FlowCondition& flow,
                                           const AfterbodyModel& model, const Reference& ref, double h) {
  if (!(std::isfinite(h) && h > 0)) throw InputError("the derivative step must be positive");
  auto diff = [&](double step) {
    const Coefficients p = body.coefficients(alpha + step, flow, model, ref);
    const Coefficients m = body.coefficients(alpha - step, flow, model, ref);
    return std::array<double, 4>{(p.Cm - m.Cm) / (2 * step), (p.CL - m.CL) / (2 * step), (p.CN - m.CN) / (2 * step),
                                 (p.CA - m.CA) / (2 * step)};
  };
  const auto d1 = diff(h), d2 = diff(h / 2);
  auto rich = [&](std::size_t k) { return (4 * d2[k] - d1[k]) / 3; };
  StaticDerivatives d;
  d.Cm_alpha = rich(0);
  d.CL_alpha = rich(1);
  d.CN_alpha = rich(2);
  d.CA_alpha = rich(3);
  d.step_rad = h;
  d.Cm_alpha_error = std::abs(d.Cm_alpha - d2[0]);
  return d;
}

std::optional<ModelTrim> find_model_trim(const SplitBody& body, const FlowCondition& flow, const AfterbodyModel& model,
                                         const Reference& ref, double a0, double a1, double step) {
  if (!(a1 > a0 && step > 0)) throw InputError("alpha_range_deg", "the range must be increasing");
  const MomentCurve cm = [&](double a) { return body.coefficients(a, flow, model, ref).Cm; };
  // Converged to Boost's eps_tolerance(36): a relative 3e-11, far inside any derivative's step.
  const std::optional<double> alpha = nearest_stable_trim(cm, a0, a1, step, {0.0, 36});
  if (!alpha) return std::nullopt;
  ModelTrim t;
  t.alpha_rad = *alpha;
  t.at_trim = body.coefficients(t.alpha_rad, flow, model, ref);
  t.derivatives = model_static_derivatives(body, t.alpha_rad, flow, model, ref);
  t.Cm_alpha = t.derivatives.Cm_alpha;
  t.stable = t.Cm_alpha < 0;
  return t;
}

Calibration calibrate_reattachment(const SplitBody& body, const FlowCondition& flow, const Reference& ref, double target,
                                   std::optional<double> target_ld, double turn_rad) {
  if (!(std::isfinite(target) && target > 0 && target < 0.7))
    throw InputError("target_trim_deg", "must lie in (0, 40) deg, got " + deg(target));
  if (target_ld && !(std::isfinite(*target_ld) && *target_ld > 0 && *target_ld < 2))
    throw InputError("target_ld", "the L/D magnitude must lie in (0, 2)");
  auto cm_at_target = [&](double nu, double eta) { return body.coefficients(target, flow, reattachment(nu, eta), ref).Cm; };
  auto eta_for = [&](double nu) {
    const double c0 = cm_at_target(nu, 0.0), c1 = cm_at_target(nu, 10.0);
    if (!(c0 > 0 && c1 < 0))
      throw InputError("target_trim_deg", "no q_ratio in [0, 10] trims the capsule at " + deg(target) +
                       " deg with turn " + deg(nu) + " deg (C_m there is " + std::to_string(c0) + " without the turned stream, " +
                       std::to_string(c1) + " with q_ratio 10)");
    return root([&](double e) { return cm_at_target(nu, e); }, 0.0, 10.0);
  };
  Calibration c;
  c.turn_rad = turn_rad;
  if (target_ld) {
    auto ld_gap = [&](double nu) {
      const double eta = eta_for(nu);
      return std::abs(body.coefficients(target, flow, reattachment(nu, eta), ref).L_over_D) - *target_ld;
    };
    // Scan nu over 2-60 deg in 2-deg steps (turns without a trimming eta are skipped), then refine
    // the first bracketed sign change by TOMS 748.
    double prev_nu = 0, prev_gap = 0;
    bool have_prev = false;
    c.ld_min = std::numeric_limits<double>::infinity();
    c.ld_max = -std::numeric_limits<double>::infinity();
    for (double nu = 2 * kDeg; nu <= 60 * kDeg + 1e-9; nu += 2 * kDeg) {
      double gap = 0;
      try {
        gap = ld_gap(nu);
      } catch (const InputError&) {
        have_prev = false;
        continue;
      }
      c.ld_min = std::min(c.ld_min, gap + *target_ld);
      c.ld_max = std::max(c.ld_max, gap + *target_ld);
      if (have_prev && prev_gap * gap <= 0 && !c.ld_target_met) {
        c.turn_rad = prev_gap == 0 ? prev_nu : root(ld_gap, prev_nu, nu);
        c.ld_target_met = true;
      }
      prev_nu = nu;
      prev_gap = gap;
      have_prev = true;
    }
  }
  c.q_ratio = eta_for(c.turn_rad);
  c.model = reattachment(c.turn_rad, c.q_ratio);
  c.trim.alpha_rad = target;
  c.trim.at_trim = body.coefficients(target, flow, c.model, ref);
  const double h = 0.5 * kDeg;
  c.trim.Cm_alpha = (body.coefficients(target + h, flow, c.model, ref).Cm - body.coefficients(target - h, flow, c.model, ref).Cm) / (2 * h);
  c.trim.stable = c.trim.Cm_alpha < 0;
  return c;
}

std::ostream& operator<<(std::ostream& os, const Calibration& c) {
  return os << "Calibration{turn " << c.turn_rad / kDeg << " deg, q_ratio " << c.q_ratio << ", trim "
            << c.trim.alpha_rad / kDeg << " deg, L/D " << c.trim.at_trim.L_over_D << "}";
}

}  // namespace capsule::aero
