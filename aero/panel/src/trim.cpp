#include "capsule/aero/trim.hpp"

#include <cmath>
#include <limits>

#include <boost/math/tools/roots.hpp>

#include "capsule/common/error.hpp"

namespace capsule::aero {
namespace {

AeroResult at_alpha(const NewtonianSolver& solver, double alpha, double beta, const AeroCase& c) {
  return evaluate(solver.geometry(Attitude{alpha, beta}), c.flow, c.model, c.ref);
}

}  // namespace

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
    throw InputError("--alpha-range-deg must be A:B with finite A < B");
  if (alpha_min_rad < -3.15 || alpha_max_rad > 3.15) throw InputError("--alpha-range-deg must lie within -180:180");
  if (!(scan_step_rad > 0.0)) throw InputError("trim scan step must be positive");
}

TrimAnalysis find_trims(const NewtonianSolver& solver, double beta, const AeroCase& c, const TrimOptions& o) {
  o.validate();
  const int n = std::max(2, static_cast<int>(std::ceil((o.alpha_max_rad - o.alpha_min_rad) / o.scan_step_rad)) + 1);
  std::vector<Attitude> scan(n);
  for (int i = 0; i < n; ++i)
    scan[i] = {o.alpha_min_rad + (o.alpha_max_rad - o.alpha_min_rad) * i / (n - 1), beta};
  const auto geo = solver.geometry(scan);
  std::vector<double> cm(n);
  for (int i = 0; i < n; ++i) cm[i] = evaluate(geo[i], c.flow, c.model, c.ref).total.Cm;

  TrimAnalysis out;
  auto f = [&](double alpha) { return at_alpha(solver, alpha, beta, c).total.Cm; };
  for (int i = 0; i < n; ++i) {
    double root;
    if (cm[i] == 0.0) {
      root = scan[i].alpha_rad;
    } else if (i + 1 == n) {
      continue;
    } else if (cm[i] * cm[i + 1] < 0.0) {
      double lo = scan[i].alpha_rad, hi = scan[i + 1].alpha_rad;
      boost::uintmax_t iterations = 100;
      const auto tol = [&](double x, double y) { return std::abs(x - y) < o.tolerance_rad; };
      const auto bracket = boost::math::tools::toms748_solve(f, lo, hi, cm[i], cm[i + 1], tol, iterations);
      root = 0.5 * (bracket.first + bracket.second);
    } else {
      continue;
    }
    TrimPoint t;
    t.alpha_rad = root;
    t.result = at_alpha(solver, root, beta, c);
    t.derivatives = static_derivatives(solver, Attitude{root, beta}, c, o.derivative_step_rad);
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
  return out;
}

}  // namespace capsule::aero
