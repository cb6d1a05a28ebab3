#include "capsule/aero/trim.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/math/tools/roots.hpp>

#include "capsule/common/error.hpp"

namespace capsule::aero {
namespace {

AeroResult at_alpha(const NewtonianSolver& solver, double alpha, double beta, const AeroCase& c) {
  return evaluate(solver.geometry(Attitude{alpha, beta}), c.flow, c.model, c.ref);
}

double refine(const MomentCurve& f, double lo, double hi, double f_lo, double f_hi, TrimTolerance tol) {
  boost::uintmax_t iterations = 100;
  boost::math::tools::eps_tolerance<double> relative(tol.relative_bits > 0 ? tol.relative_bits : 1);
  const auto done = [&](double x, double y) {
    return std::abs(x - y) < tol.absolute_rad || (tol.relative_bits > 0 && relative(x, y));
  };
  const auto bracket = boost::math::tools::toms748_solve(f, lo, hi, f_lo, f_hi, done, iterations);
  return 0.5 * (bracket.first + bracket.second);
}

}  // namespace

std::vector<double> trim_scan_alphas(double a0, double a1, double step) {
  const int n = std::max(2, static_cast<int>(std::ceil((a1 - a0) / step)) + 1);
  std::vector<double> alpha(n);
  for (int i = 0; i < n; ++i) alpha[i] = a0 + (a1 - a0) * i / (n - 1);
  return alpha;
}

std::vector<CmRoot> find_trims(std::span<const double> alpha, std::span<const double> cm, const MomentCurve& curve,
                               TrimTolerance tol) {
  std::vector<CmRoot> out;
  const std::size_t n = alpha.size();
  for (std::size_t i = 0; i < n; ++i) {
    const bool last = i + 1 == n;
    if (cm[i] == 0.0) {
      out.push_back({alpha[i], !last && cm[i + 1] < 0.0, i});
    } else if (!last && cm[i] * cm[i + 1] < 0.0) {
      const double root = curve ? refine(curve, alpha[i], alpha[i + 1], cm[i], cm[i + 1], tol)
                                : alpha[i] + cm[i] / (cm[i] - cm[i + 1]) * (alpha[i + 1] - alpha[i]);
      out.push_back({root, cm[i] > 0.0, i});
    }
  }
  return out;
}

std::vector<CmRoot> find_trims(const MomentCurve& curve, double a0, double a1, double step, TrimTolerance tol) {
  const std::vector<double> alpha = trim_scan_alphas(a0, a1, step);
  std::vector<double> cm(alpha.size());
  for (std::size_t i = 0; i < alpha.size(); ++i) cm[i] = curve(alpha[i]);
  return find_trims(alpha, cm, curve, tol);
}

std::optional<CmRoot> nearest_stable_trim(const std::vector<CmRoot>& roots) {
  std::optional<CmRoot> best;
  for (const CmRoot& r : roots)
    if (r.falling && (!best || std::abs(r.alpha_rad) < std::abs(best->alpha_rad))) best = r;
  return best;
}

std::optional<double> nearest_stable_trim(const MomentCurve& cm, double a0, double a1, double step, TrimTolerance tol) {
  struct Bracket {
    double lo, hi, m_lo, m_hi;
  };
  // Outward from `from` to `to` in direction dir: the first bracket met.
  auto scan = [&](double from, double to, int dir) -> std::optional<Bracket> {
    double a_prev = from, m_prev = cm(from);
    for (int i = 1;; ++i) {
      double a = from + dir * i * step;
      if (dir * (a - to) > 0) a = to;
      const double m = cm(a);
      const Bracket b = dir > 0 ? Bracket{a_prev, a, m_prev, m} : Bracket{a, a_prev, m, m_prev};
      if (b.m_lo >= 0 && b.m_hi < 0) return b;
      if (a == to) return std::nullopt;
      a_prev = a;
      m_prev = m;
    }
  };
  const double start = std::clamp(0.0, a0, a1);
  std::optional<Bracket> bracket = start < a1 ? scan(start, a1, +1) : std::nullopt;
  if (start > a0) {
    const auto down = scan(start, a0, -1);
    if (down && (!bracket || std::abs(down->hi) < std::abs(bracket->lo))) bracket = down;
  }
  if (!bracket) return std::nullopt;
  if (bracket->m_lo == 0) return bracket->lo;
  return refine(cm, bracket->lo, bracket->hi, bracket->m_lo, bracket->m_hi, tol);
}

std::ostream& operator<<(std::ostream& os, const StaticDerivatives& d) {
  return os << "StaticDerivatives{Cm_a " << d.Cm_alpha << ", CL_a " << d.CL_alpha << ", CN_a " << d.CN_alpha << ", CA_a "
            << d.CA_alpha << " /rad, step " << d.step_rad << " rad}";
}

StaticDerivatives static_derivatives(const NewtonianSolver& solver, const Attitude& at, const AeroCase& c,
                                     double h) {
  if (!(h > 0.0) || !std::isfinite(h)) throw InputError("derivative step must be positive");
  const double a = at.alpha_rad, b = at.beta_rad;
  const std::array<Attitude, 4> atts = {Attitude{a - h, b}, Attitude{a + h, b}, Attitude{a - h / 2, b},
                                        Attitude{a + h / 2, b}};
  const auto geo = solver.geometry(atts);
  std::array<Coefficients, 4> r;
  for (int i = 0; i < 4; ++i) r[i] = evaluate(geo[i], c.flow, c.model, c.ref).total;
  auto d = [&](auto get) {
    const double D1 = (get(r[1]) - get(r[0])) / (2 * h);
    const double D2 = (get(r[3]) - get(r[2])) / h;
    return std::pair{(4 * D2 - D1) / 3, std::abs((4 * D2 - D1) / 3 - D2)};
  };
  StaticDerivatives out;
  out.step_rad = h;
  const auto cm = d([](const Coefficients& k) { return k.Cm; });
  out.Cm_alpha = cm.first;
  out.Cm_alpha_error = cm.second;
  out.CL_alpha = d([](const Coefficients& k) { return k.CL; }).first;
  out.CN_alpha = d([](const Coefficients& k) { return k.CN; }).first;
  out.CA_alpha = d([](const Coefficients& k) { return k.CA; }).first;
  return out;
}

void TrimOptions::validate() const {
  if (!std::isfinite(alpha_min_rad) || !std::isfinite(alpha_max_rad) || !(alpha_max_rad > alpha_min_rad))
    throw InputError("alpha_range_deg", "must be A:B with finite A < B");
  if (alpha_min_rad < -3.15 || alpha_max_rad > 3.15) throw InputError("alpha_range_deg", "must lie within -180:180");
  if (!(std::isfinite(scan_step_rad) && scan_step_rad > 0.0)) throw InputError("scan_step_deg", "must be positive");
  // Each scan step is an attitude solved: a step that makes more than a million is a slip.
  if ((alpha_max_rad - alpha_min_rad) / scan_step_rad > 1e6)
    throw InputError("scan_step_deg", "makes more than a million scan steps over the range (" +
                                          number_text(scan_step_rad / kDeg) + " deg)");
}

TrimAnalysis find_trims(const NewtonianSolver& solver, double beta, const AeroCase& c, const TrimOptions& o) {
  o.validate();
  const std::vector<double> alpha = trim_scan_alphas(o.alpha_min_rad, o.alpha_max_rad, o.scan_step_rad);
  std::vector<Attitude> scan(alpha.size());
  for (std::size_t i = 0; i < alpha.size(); ++i) scan[i] = {alpha[i], beta};
  const auto geo = solver.geometry(scan);  // the scan's geometry at once (in parallel)
  std::vector<double> cm(alpha.size());
  for (std::size_t i = 0; i < alpha.size(); ++i) cm[i] = evaluate(geo[i], c.flow, c.model, c.ref).total.Cm;

  return trims_on_scan(solver, beta, c, o, alpha, cm);
}

TrimAnalysis trims_on_scan(const NewtonianSolver& solver, double beta, const AeroCase& c, const TrimOptions& o,
                           std::span<const double> alpha, std::span<const double> cm, std::size_t* evaluations) {
  std::size_t own = 0;
  // Each refinement point is this case's own: its geometry is computed for it alone.
  const MomentCurve f = [&](double a) {
    ++own;
    return at_alpha(solver, a, beta, c).total.Cm;
  };
  TrimAnalysis out;
  for (const CmRoot& r : find_trims(alpha, cm, f, {o.tolerance_rad, 0})) {
    const double root = r.alpha_rad;
    TrimPoint t;
    t.alpha_rad = root;
    t.result = at_alpha(solver, root, beta, c);
    t.derivatives = static_derivatives(solver, Attitude{root, beta}, c, o.derivative_step_rad);
    own += 5;
    t.stable = t.derivatives.Cm_alpha < 0.0;
    t.x_cp_minus_ref_m = t.result.total.x_cp_m - c.ref.point_B.x();
    out.trims.push_back(t);
  }
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < out.trims.size(); ++i) {
    if (out.trims[i].stable && std::abs(out.trims[i].alpha_rad) < best) {
      best = std::abs(out.trims[i].alpha_rad);
      out.primary = i;
    }
  }
  if (evaluations) *evaluations += own;
  return out;
}

}  // namespace capsule::aero
