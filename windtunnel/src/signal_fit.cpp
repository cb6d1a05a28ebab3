// Free-oscillation fit (Levenberg-Marquardt) and forced-oscillation demodulation; contracts in
// signal_fit.hpp.
#include "capsule/common/angles.hpp"
#include "capsule/windtunnel/signal_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>

#include "capsule/common/error.hpp"

namespace capsule::windtunnel {
namespace {

constexpr double kTwoPi = 2 * kPi;

double wrap_pi(double a) {  // to (-pi, pi]
  a = std::remainder(a, kTwoPi);
  return a <= -kPi ? a + kTwoPi : a;
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

void validate_record(const Record& r, const char* what) {
  const std::string w(what);
  if (r.values.empty()) throw InputError(w + " record is empty");
  if (!std::isfinite(r.t0_s)) throw InputError(w + " record: t0_s = " + num(r.t0_s) + " is not finite");
  if (!(r.dt_s > 0) || !std::isfinite(r.dt_s))
    throw InputError(w + " record: dt_s = " + num(r.dt_s) + " must be positive and finite");
  for (std::size_t i = 0; i < r.values.size(); ++i)
    if (!std::isfinite(r.values[i]))
      throw InputError(w + " record: sample " + std::to_string(i) + " is not finite");
}

// ---------------------------------------------------------------- free oscillation

// Parameters in the time tau = t - t_ref: p = (offset, A, mu, omega, phi).
using Params = Eigen::Matrix<double, 5, 1>;

// Re-refer (A, phi) from t_ref1 to t_ref2: A e^(mu (t - t1)) cos(w (t - t1) + phi) is the same
// function as A e^(mu (t2 - t1)) e^(mu (t - t2)) cos(w (t - t2) + phi + w (t2 - t1)).
Params rerefer(Params p, double t_ref1, double t_ref2) {
  const double d = t_ref2 - t_ref1;
  p[1] *= std::exp(p[2] * d);
  p[4] += p[3] * d;
  return p;
}

struct Window {
  std::size_t i0 = 0, n = 0;  // samples [i0, i0 + n)
  double t_ref = 0;           // tau = t - t_ref inside the fit (the window's centre)
};

double model(const Params& p, double tau) {
  return p[0] + p[1] * std::exp(p[2] * tau) * std::cos(p[3] * tau + p[4]);
}

struct LmResult {
  Params p;
  double rss = 0;
  int iterations = 0;
  Eigen::Matrix<double, 5, 5> cov_unit;  // (J^T J)^-1 at the solution
};

LmResult levenberg_marquardt(const Record& r, const Window& w, Params p) {
  const auto n = static_cast<Eigen::Index>(w.n);
  Eigen::VectorXd tau(n), x(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::size_t i = w.i0 + static_cast<std::size_t>(k);
    tau[k] = r.t0_s + static_cast<double>(i) * r.dt_s - w.t_ref;
    x[k] = r.values[i];
  }
  auto residual = [&](const Params& q, Eigen::VectorXd& res) {
    for (Eigen::Index k = 0; k < n; ++k) res[k] = x[k] - model(q, tau[k]);
    return res.squaredNorm();
  };
  auto jacobian = [&](const Params& q, Eigen::MatrixXd& J) {
    for (Eigen::Index k = 0; k < n; ++k) {
      const double e = std::exp(q[2] * tau[k]), arg = q[3] * tau[k] + q[4];
      const double c = std::cos(arg), s = std::sin(arg);
      J(k, 0) = 1;
      J(k, 1) = e * c;
      J(k, 2) = tau[k] * q[1] * e * c;
      J(k, 3) = -tau[k] * q[1] * e * s;
      J(k, 4) = -q[1] * e * s;
    }
  };

  Eigen::VectorXd res(n), res_trial(n);
  Eigen::MatrixXd J(n, 5), A(n + 5, 5);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 5);
  double cost = residual(p, res);
  double lambda = 1e-3;
  Eigen::Matrix<double, 5, 1> D = Eigen::Matrix<double, 5, 1>::Zero();  // Moré's column scales
  int it = 0;
  constexpr int kMaxIterations = 200;
  constexpr double kStepTol = 1e-14;  // relative step below which the fit has converged
  for (; it < kMaxIterations; ++it) {
    jacobian(p, J);
    for (int j = 0; j < 5; ++j) D[j] = std::max(D[j], J.col(j).norm());
    if (!(D.minCoeff() > 0)) break;  // degenerate (A = 0): leave to the caller's checks
    bool accepted = false, converged = false;
    while (true) {
      A.topRows(n) = J;
      A.bottomRows(5) = (std::sqrt(lambda) * D).asDiagonal();
      rhs.head(n) = res;
      const Params delta = A.colPivHouseholderQr().solve(rhs);
      const Params trial = p + delta;
      const double cost_trial = residual(trial, res_trial);
      if (std::isfinite(cost_trial) && cost_trial < cost) {
        // Scaled step |D delta| against |D p| + amplitude-sized floor: dimensionless.
        const double step = (D.array() * delta.array()).matrix().norm();
        const double size = (D.array() * p.array()).matrix().norm() + std::sqrt(static_cast<double>(n)) * std::abs(p[1]);
        p = trial;
        res.swap(res_trial);
        cost = cost_trial;
        lambda = std::max(lambda / 10, 1e-15);
        accepted = true;
        converged = step <= kStepTol * size;
        break;
      }
      lambda *= 10;
      if (lambda > 1e16) break;  // no descent left at rounding level: converged
    }
    if (!accepted || converged) {
      ++it;
      break;
    }
  }
  LmResult out;
  out.p = p;
  out.rss = cost;
  out.iterations = it;
  jacobian(p, J);
  Eigen::Matrix<double, 5, 1> s;
  for (int j = 0; j < 5; ++j) s[j] = J.col(j).norm();
  if (s.minCoeff() > 0) {
    const Eigen::MatrixXd Js = J * s.cwiseInverse().asDiagonal();
    const Eigen::Matrix<double, 5, 5> JtJ = Js.transpose() * Js;
    const Eigen::Matrix<double, 5, 5> inv = JtJ.ldlt().solve(Eigen::Matrix<double, 5, 5>::Identity());
    out.cov_unit = s.cwiseInverse().asDiagonal() * inv * s.cwiseInverse().asDiagonal();
  } else {
    out.cov_unit.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

struct Crossings {
  std::vector<double> t;  // times of hysteresis zero crossings of x - offset (absolute)
};

// Zero crossings of x - offset with hysteresis h: a crossing is counted when x - offset goes from
// below -h to above +h (or back); its time is the linear interpolation at the last sign change.
Crossings zero_crossings(const Record& r, double offset, double h) {
  Crossings c;
  int state = 0;             // -1 below -h, +1 above +h, 0 not yet known
  std::size_t last_change = 0;  // index i such that samples i-1, i differ in sign
  const std::size_t n = r.values.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double y = r.values[i] - offset;
    if (i > 0 && ((y >= 0) != (r.values[i - 1] - offset >= 0))) last_change = i;
    const int s = y > h ? 1 : (y < -h ? -1 : state);
    if (state != 0 && s != state && last_change > 0) {
      const double y0 = r.values[last_change - 1] - offset, y1 = r.values[last_change] - offset;
      const double frac = y0 == y1 ? 0.5 : y0 / (y0 - y1);
      c.t.push_back(r.t0_s + (static_cast<double>(last_change - 1) + frac) * r.dt_s);
    }
    state = s;
  }
  return c;
}

// Extremum of x - offset between two crossings, refined by the parabola through its 3 samples.
bool refined_extremum(const Record& r, double offset, double ta, double tb, double& t_ext, double& y_ext) {
  const auto n = static_cast<long>(r.values.size());
  long ia = static_cast<long>(std::ceil((ta - r.t0_s) / r.dt_s));
  long ib = static_cast<long>(std::floor((tb - r.t0_s) / r.dt_s));
  ia = std::clamp(ia, 0L, n - 1);
  ib = std::clamp(ib, 0L, n - 1);
  if (ib < ia) return false;
  long im = ia;
  for (long i = ia; i <= ib; ++i)
    if (std::abs(r.values[static_cast<std::size_t>(i)] - offset) > std::abs(r.values[static_cast<std::size_t>(im)] - offset)) im = i;
  y_ext = r.values[static_cast<std::size_t>(im)] - offset;
  t_ext = r.t0_s + static_cast<double>(im) * r.dt_s;
  if (im > 0 && im + 1 < n) {
    const double ym = r.values[static_cast<std::size_t>(im - 1)] - offset, yp = r.values[static_cast<std::size_t>(im + 1)] - offset;
    const double curv = ym - 2 * y_ext + yp;
    if (curv != 0) {
      const double d = std::clamp(0.5 * (ym - yp) / curv, -0.5, 0.5);
      y_ext -= 0.25 * (ym - yp) * d;
      t_ext += d * r.dt_s;
    }
  }
  return y_ext != 0;
}

// Linear least squares for (offset, a, b) in x = offset + e^(mu tau) (a cos w tau + b sin w tau)
// over the window, mu and omega held; returns Params referred to w.t_ref.
Params linear_start(const Record& r, const Window& w, double mu, double omega) {
  const auto n = static_cast<Eigen::Index>(w.n);
  Eigen::MatrixXd M(n, 3);
  Eigen::VectorXd x(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::size_t i = w.i0 + static_cast<std::size_t>(k);
    const double tau = r.t0_s + static_cast<double>(i) * r.dt_s - w.t_ref;
    const double e = std::exp(mu * tau);
    M(k, 0) = 1;
    M(k, 1) = e * std::cos(omega * tau);
    M(k, 2) = e * std::sin(omega * tau);
    x[k] = r.values[i];
  }
  const Eigen::Vector3d c = M.colPivHouseholderQr().solve(x);
  // a cos + b sin = A cos(w tau + phi) with A cos phi = a, -A sin phi = b.
  Params p;
  p << c[0], std::hypot(c[1], c[2]), mu, omega, std::atan2(-c[2], c[1]);
  return p;
}

Window window_of(const Record& r, std::size_t i0, std::size_t n) {
  Window w;
  w.i0 = i0;
  w.n = n;
  w.t_ref = r.t0_s + (static_cast<double>(i0) + 0.5 * static_cast<double>(n - 1)) * r.dt_s;
  return w;
}

}  // namespace

std::ostream& operator<<(std::ostream& os, const FreeFit& f) {
  return os << "FreeFit{offset " << f.offset << ", amplitude " << f.amplitude << ", mu " << f.mu_1_s << " 1/s (+- "
            << f.mu_std << "), omega " << f.omega_rad_s << " rad/s (+- " << f.omega_std << "), phase " << f.phase_rad
            << " rad, rms residual " << f.rms_residual << ", " << f.cycles << " cycles, " << f.iterations << " iterations}";
}

FreeFit fit_free_oscillation(const Record& r) {
  validate_record(r, "free-oscillation");
  const std::size_t n = r.values.size();
  if (n < 16) throw InputError("free-oscillation record: " + std::to_string(n) + " samples, too short for 2 full cycles");

  // Offset: the mean. Noise sigma from second differences (var = 6 sigma^2 for white noise; a
  // smooth signal sampled finely adds little), robustly through the median absolute value.
  double mean = 0, max_dev = 0;
  for (double v : r.values) mean += v;
  mean /= static_cast<double>(n);
  for (double v : r.values) max_dev = std::max(max_dev, std::abs(v - mean));
  if (!(max_dev > 0)) throw InputError("free-oscillation record is constant: nothing oscillates");
  std::vector<double> d2(n - 2);
  for (std::size_t i = 1; i + 1 < n; ++i) d2[i - 1] = std::abs(r.values[i - 1] - 2 * r.values[i] + r.values[i + 1]);
  std::nth_element(d2.begin(), d2.begin() + static_cast<long>(d2.size() / 2), d2.end());
  const double sigma_est = d2[d2.size() / 2] / 0.6745 / std::sqrt(6.0);
  // The second differences estimate the noise only when the sampling is fine; at a few samples
  // per period they see the signal's own curvature, so the hysteresis is capped at 0.3 of the
  // largest excursion (a record coarser than that still has its crossings counted).
  const double hysteresis = std::min(std::max(0.02 * max_dev, 4 * sigma_est), 0.3 * max_dev);

  // omega from crossings over an even number of half periods; then refine the offset by linear
  // least squares and repeat once (the mean of a decaying record is biased).
  double offset = mean, omega0 = 0, mu0 = 0;
  Crossings cr;
  for (int pass = 0; pass < 2; ++pass) {
    cr = zero_crossings(r, offset, hysteresis);
    if (cr.t.size() < 5)
      throw InputError("free-oscillation record: " + std::to_string(cr.t.size()) +
                       " zero crossings of theta - mean; at least 5 (2 full cycles) are needed (or the sampling is too "
                       "coarse for the oscillation)");
    const std::size_t m = (cr.t.size() - 1) / 2 * 2;  // even number of half periods
    omega0 = kPi * static_cast<double>(m) / (cr.t[m] - cr.t[0]);
    // mu from the extrema between crossings: slope of ln|extremum| against time.
    double st = 0, sy = 0, stt = 0, sty = 0;
    int ne = 0;
    for (std::size_t k = 0; k + 1 < cr.t.size(); ++k) {
      double te = 0, ye = 0;
      if (!refined_extremum(r, offset, cr.t[k], cr.t[k + 1], te, ye)) continue;
      const double ly = std::log(std::abs(ye));
      st += te, sy += ly, stt += te * te, sty += te * ly, ++ne;
    }
    const double den = ne * stt - st * st;
    mu0 = ne >= 2 && den > 0 ? (ne * sty - st * sy) / den : 0.0;
    if (pass == 0) {
      const Params p = linear_start(r, window_of(r, 0, n), mu0, omega0);
      offset = p[0];
    }
  }

  // Staged nonlinear fit: the first ~4 cycles, then doubling windows up to the whole record.
  const double samples_per_cycle = kTwoPi / omega0 / r.dt_s;
  auto window_samples = [&](double cycles) {
    return std::min(n, static_cast<std::size_t>(std::ceil(cycles * samples_per_cycle)) + 1);
  };
  double cyc = 4;
  Window w = window_of(r, 0, window_samples(cyc));
  Params p = linear_start(r, w, mu0, omega0);
  LmResult lm;
  int iterations = 0;
  while (true) {
    lm = levenberg_marquardt(r, w, p);
    iterations += lm.iterations;
    if (w.n == n) break;
    cyc *= 2;
    const Window next = window_of(r, 0, window_samples(cyc));
    p = rerefer(lm.p, w.t_ref, next.t_ref);
    w = next;
  }
  p = lm.p;
  if (!p.allFinite() || p[1] == 0 || p[3] == 0)
    throw InputError("free-oscillation fit did not converge to a finite oscillation");
  if (p[1] < 0) p[1] = -p[1], p[4] += kPi;
  if (p[3] < 0) p[3] = -p[3], p[4] = -p[4];
  p = rerefer(p, w.t_ref, r.t0_s);

  FreeFit f;
  f.offset = p[0];
  f.amplitude = p[1];
  f.mu_1_s = p[2];
  f.omega_rad_s = p[3];
  f.phase_rad = wrap_pi(p[4]);
  f.rms_residual = std::sqrt(lm.rss / static_cast<double>(n));
  const double s2 = lm.rss / static_cast<double>(n - 5);
  f.mu_std = std::sqrt(s2 * lm.cov_unit(2, 2));
  f.omega_std = std::sqrt(s2 * lm.cov_unit(3, 3));
  f.cycles = static_cast<int>(std::floor(f.omega_rad_s * static_cast<double>(n - 1) * r.dt_s / kTwoPi));
  f.iterations = iterations;
  if (!std::isfinite(f.amplitude) || f.cycles < 2)
    throw InputError("free-oscillation record: the fit finds " + std::to_string(f.cycles) +
                     " full cycles; at least 2 are needed");
  return f;
}

// ---------------------------------------------------------------- forced oscillation

std::ostream& operator<<(std::ostream& os, const Demodulated& d) {
  return os << "Demodulated{amplitude " << d.amplitude << ", phase " << d.phase_rad << " rad, " << d.cycles
            << " cycles from t = " << d.window_start_s << " s over " << d.window_s << " s, end fraction " << d.end_fraction
            << "}";
}

std::ostream& operator<<(std::ostream& os, const ForcedResponse& f) {
  return os << "ForcedResponse{T/Theta " << f.T_over_Theta << ", eta " << f.eta_rad << " rad, in phase " << f.in_phase
            << ", quadrature/omega " << f.quadrature_over_omega << ", T " << f.torque_amplitude << ", Theta "
            << f.theta_amplitude << ", " << f.cycles << " cycles}";
}

double demodulation_error_bound(double omega_rad_s, double omega_x_rad_s, double x_max, double dt_s, double window_s) {
  const double wf = omega_rad_s + omega_x_rad_s;
  return 2 / window_s * dt_s * dt_s * dt_s * (wf * wf * x_max / 6 + omega_x_rad_s * omega_x_rad_s * x_max / 27);
}

Demodulated demodulate(const Record& r, double omega_rad_s, double settle_s) {
  validate_record(r, "demodulated");
  if (!(omega_rad_s > 0) || !std::isfinite(omega_rad_s))
    throw InputError("demodulation: omega = " + num(omega_rad_s) + " rad/s must be positive and finite");
  if (omega_rad_s * r.dt_s >= kPi)
    throw InputError("demodulation: omega = " + num(omega_rad_s) + " rad/s is at or beyond the Nyquist limit pi/dt = " +
                     num(kPi / r.dt_s) + " rad/s");
  if (!(settle_s >= 0) || !std::isfinite(settle_s))
    throw InputError("demodulation: settle_s = " + num(settle_s) + " s must be non-negative and finite");

  const std::size_t n = r.values.size();
  // First sample at or after settle (a relative 1e-12 of a step forgives rounding in settle_s).
  const double i_start_real = std::ceil(settle_s / r.dt_s - 1e-12);
  const double period = kTwoPi / omega_rad_s;
  const double avail = i_start_real < static_cast<double>(n) ? (static_cast<double>(n) - 1 - i_start_real) * r.dt_s : -1;
  const double cycles_real = avail / period;
  const int N = avail > 0 ? static_cast<int>(std::floor(cycles_real + 1e-9)) : 0;
  if (N < 1)
    throw InputError("demodulation: " + num(std::max(0.0, cycles_real)) + " cycles at omega = " + num(omega_rad_s) +
                     " rad/s after settle_s = " + num(settle_s) + " s; at least one whole cycle is needed");
  const auto i0 = static_cast<std::size_t>(i_start_real);
  const std::size_t L = n - 1 - i0;  // steps available after the window start
  const double T = N * period;
  double steps = std::min(T / r.dt_s, static_cast<double>(L));
  auto m = static_cast<std::size_t>(std::floor(steps));
  double frac = steps - static_cast<double>(m);  // h / dt of the partial last step
  if (m >= L) m = L, frac = 0;
  assert(i0 + m < n);

  const double ta = r.t0_s + static_cast<double>(i0) * r.dt_s;
  // Trapezoid on the uniform part [ta, ta + m dt], weights dt (ends dt/2).
  double X = 0, Y = 0;
  for (std::size_t k = 0; k <= m; ++k) {
    const std::size_t i = i0 + k;
    const double t = r.t0_s + static_cast<double>(i) * r.dt_s;
    const double wgt = (k == 0 || k == m) ? 0.5 : 1.0;
    X += wgt * r.values[i] * std::cos(omega_rad_s * t);
    Y += wgt * r.values[i] * std::sin(omega_rad_s * t);
  }
  X *= r.dt_s;
  Y *= r.dt_s;
  if (frac > 0) {
    // Partial step [t_m, t_m + h] with x at its end linearly interpolated from samples m, m+1.
    const std::size_t i = i0 + m;
    const double h = frac * r.dt_s;
    const double tm = r.t0_s + static_cast<double>(i) * r.dt_s, tb = tm + h;
    const double xb = (1 - frac) * r.values[i] + frac * r.values[i + 1];
    X += 0.5 * h * (r.values[i] * std::cos(omega_rad_s * tm) + xb * std::cos(omega_rad_s * tb));
    Y += 0.5 * h * (r.values[i] * std::sin(omega_rad_s * tm) + xb * std::sin(omega_rad_s * tb));
  }
  X *= 2 / T;
  Y *= 2 / T;

  Demodulated d;
  d.amplitude = std::hypot(X, Y);
  d.phase_rad = wrap_pi(std::atan2(X, Y));
  d.cycles = N;
  d.window_start_s = ta;
  d.window_s = T;
  d.end_fraction = frac;
  return d;
}

ForcedResponse forced_response(const Record& torque, const Record& theta, double omega_rad_s, double settle_s) {
  validate_record(torque, "torque");
  validate_record(theta, "theta");
  if (torque.t0_s != theta.t0_s || torque.dt_s != theta.dt_s || torque.values.size() != theta.values.size())
    throw InputError("forced oscillation: the torque record (t0 " + num(torque.t0_s) + " s, dt " + num(torque.dt_s) +
                     " s, " + std::to_string(torque.values.size()) + " samples) and the theta record (t0 " +
                     num(theta.t0_s) + " s, dt " + num(theta.dt_s) + " s, " + std::to_string(theta.values.size()) +
                     " samples) must share their time base");
  const Demodulated dT = demodulate(torque, omega_rad_s, settle_s);
  const Demodulated dx = demodulate(theta, omega_rad_s, settle_s);
  if (dT.amplitude == 0) throw InputError("forced oscillation: the torque has no component at omega = " + num(omega_rad_s));
  if (dx.amplitude == 0) throw InputError("forced oscillation: theta has no component at omega = " + num(omega_rad_s));
  ForcedResponse f;
  f.torque_amplitude = dT.amplitude;
  f.theta_amplitude = dx.amplitude;
  f.T_over_Theta = dT.amplitude / dx.amplitude;
  f.eta_rad = wrap_pi(dT.phase_rad - dx.phase_rad);
  f.in_phase = f.T_over_Theta * std::cos(f.eta_rad);
  f.quadrature_over_omega = f.T_over_Theta * std::sin(f.eta_rad) / omega_rad_s;
  f.cycles = dT.cycles;
  return f;
}

}  // namespace capsule::windtunnel
