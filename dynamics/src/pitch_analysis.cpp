#include "capsule/dynamics/pitch_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include "capsule/common/angles.hpp"

namespace capsule::dynamics {

std::vector<Extremum> extrema(const std::vector<PitchSample>& h) {
  std::vector<Extremum> out;
  for (std::size_t i = 0; i + 1 < h.size(); ++i) {
    const PitchSample &a = h[i], &b = h[i + 1];
    const double fa = a.alpha_dot_rad_s, fb = b.alpha_dot_rad_s;
    // A sign change, or an exact zero at the right end (counted once, there).
    if (!((fa > 0 && fb <= 0) || (fa < 0 && fb >= 0))) continue;
    if (fb == 0.0 && i + 2 < h.size() && ((fa > 0) == (h[i + 2].alpha_dot_rad_s > 0))) continue;  // a touch
    const double dt = b.time_s - a.time_s;
    if (!(dt > 0)) continue;
    const double s = fa / (fa - fb);  // fraction of the interval
    // Cubic Hermite of alpha on [0, 1] with end slopes alpha-dot * dt.
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    Extremum e;
    e.time_s = a.time_s + s * dt;
    e.alpha_rad = h00 * a.alpha_rad + h10 * dt * fa + h01 * b.alpha_rad + h11 * dt * fb;
    const double trim = a.alpha_trim_rad + s * (b.alpha_trim_rad - a.alpha_trim_rad);
    e.delta_alpha_rad = e.alpha_rad - trim;
    e.maximum = fa > 0;
    out.push_back(e);
  }
  return out;
}

std::vector<AmplitudePoint> amplitude_envelope(const std::vector<Extremum>& e) {
  std::vector<AmplitudePoint> out;
  for (std::size_t i = 0; i + 1 < e.size(); ++i)
    out.push_back({0.5 * (e[i].time_s + e[i + 1].time_s), 0.5 * std::abs(e[i].alpha_rad - e[i + 1].alpha_rad)});
  return out;
}

double amplitude_at(const std::vector<AmplitudePoint>& env, double t, double t0, double A0) {
  if (env.empty()) return A0;
  if (t <= env.front().time_s) {
    const double span = env.front().time_s - t0;
    if (!(span > 0)) return env.front().amplitude_rad;
    const double w = std::clamp((t - t0) / span, 0.0, 1.0);
    return A0 + w * (env.front().amplitude_rad - A0);
  }
  if (t >= env.back().time_s) return env.back().amplitude_rad;
  const auto it = std::upper_bound(env.begin(), env.end(), t,
                                   [](double x, const AmplitudePoint& p) { return x < p.time_s; });
  const AmplitudePoint &b = *it, &a = *(it - 1);
  return a.amplitude_rad + (t - a.time_s) / (b.time_s - a.time_s) * (b.amplitude_rad - a.amplitude_rad);
}

std::vector<AmplitudePoint> measured_frequency(const std::vector<Extremum>& e) {
  std::vector<AmplitudePoint> out;
  for (std::size_t i = 0; i + 2 < e.size(); ++i) {
    const double T = e[i + 2].time_s - e[i].time_s;
    if (T > 0) out.push_back({0.5 * (e[i].time_s + e[i + 2].time_s), 2.0 * kPi / T});
  }
  return out;
}

std::optional<FrequencyFit> fit_frequency(const std::vector<PitchSample>& h, double t0, double t1) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const PitchSample& s : h) {
    if (s.time_s < t0 || s.time_s > t1 || !std::isfinite(s.omega_n_rad_s)) continue;
    const double x = s.time_s - t0, y = s.omega_n_rad_s;
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  if (n < 3) return std::nullopt;
  const double det = n * sxx - sx * sx;
  if (!(det > 0)) return std::nullopt;
  FrequencyFit f;
  f.t0_s = t0;
  f.t1_s = t1;
  f.slope_rad_s2 = (n * sxy - sx * sy) / det;
  f.omega_rad_s = (sy - f.slope_rad_s2 * sx) / n;
  f.zeta_eq = equivalent_damping_ratio(f.omega_rad_s, f.slope_rad_s2);
  f.samples = static_cast<std::size_t>(n);
  return f;
}

std::vector<AmplitudePoint> slowly_varying_envelope(const std::vector<PitchSample>& h, double ta, double Aa,
                                                    const std::vector<double>& times) {
  std::vector<AmplitudePoint> out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (h.empty()) {
    for (double t : times) out.push_back({t, nan});
    return out;
  }
  // The cumulative trapezoid integral of zeta omega_n over the samples, then each time by binary
  // search and linear interpolation (exact for the piecewise-linear integrand within a sample).
  std::vector<double> cum(h.size(), 0.0);
  auto rate = [](const PitchSample& s) { return s.zeta * s.omega_n_rad_s; };
  for (std::size_t i = 1; i < h.size(); ++i)
    cum[i] = cum[i - 1] + 0.5 * (rate(h[i]) + rate(h[i - 1])) * (h[i].time_s - h[i - 1].time_s);
  struct Here {
    double omega, integral;
  };
  auto at = [&](double t) -> Here {
    if (t <= h.front().time_s) return {h.front().omega_n_rad_s, 0.0};
    if (t >= h.back().time_s) return {h.back().omega_n_rad_s, cum.back()};
    const auto it = std::upper_bound(h.begin(), h.end(), t, [](double x, const PitchSample& s) { return x < s.time_s; });
    const std::size_t j = static_cast<std::size_t>(it - h.begin()), i = j - 1;
    const double dt = h[j].time_s - h[i].time_s, u = (t - h[i].time_s) / dt;
    const double fi = rate(h[i]), ft = fi + u * (rate(h[j]) - fi);
    return {h[i].omega_n_rad_s + u * (h[j].omega_n_rad_s - h[i].omega_n_rad_s), cum[i] + 0.5 * (fi + ft) * (t - h[i].time_s)};
  };
  const Here a = at(ta);
  for (double t : times) {
    const Here x = at(t);
    const double A = (t >= ta && x.omega > 0 && a.omega > 0) ? Aa * std::sqrt(a.omega / x.omega) * std::exp(-(x.integral - a.integral)) : nan;
    out.push_back({t, A});
  }
  return out;
}

double asymptotic_solution_623(double A, double omega, double slope, double t) {
  return A * (1.0 - slope * t / (2.0 * omega)) * std::cos((omega + 0.5 * slope * t) * t);
}

}  // namespace capsule::dynamics
