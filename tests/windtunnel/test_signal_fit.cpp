// Signal analysis for the dynamic tests of TR-651 sec. 6.4 against closed
// forms: damped sinusoids (6.33) for the free-oscillation fit, sinusoids and the steady response
// of a linear oscillator (6.36) for the demodulation and the forced-oscillation measurement.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/windtunnel/signal_fit.hpp"

using capsule::kPi;
using namespace capsule;
using namespace capsule::windtunnel;

namespace {

template <class F>
Record sample(double t0, double dt, std::size_t n, F&& f) {
  Record r;
  r.t0_s = t0;
  r.dt_s = dt;
  r.values.resize(n);
  for (std::size_t i = 0; i < n; ++i) r.values[i] = f(t0 + static_cast<double>(i) * dt);
  return r;
}

// theta = offset + A e^(mu tau) cos(omega tau + phase), tau = t - t0 (FreeFit's model).
struct Damped {
  double offset, A, mu, omega, phase;
  double samples_per_cycle, cycles, t0;
  Record record() const {
    const double dt = 2 * kPi / omega / samples_per_cycle;
    const auto n = static_cast<std::size_t>(cycles * samples_per_cycle) + 1;
    return sample(t0, dt, n, [&](double t) {
      const double tau = t - t0;
      return offset + A * std::exp(mu * tau) * std::cos(omega * tau + phase);
    });
  }
};

const Damped kCases[] = {
    {0.01, 0.1, -0.3, 2 * kPi * 1.5, 0.4, 50, 12, 0.0},      // zeta 3 %, decaying
    {-0.02, 0.05, +0.15, 2 * kPi * 2.0, -2.0, 200, 5, 0.0},  // growing (C_y - M_thetadot < 0)
    {0.0, 0.2, -1.0, 20.0, 1.2, 100, 30, 3.0},               // zeta 5 %: decays by e^-9.4 over the record
    {0.003, 1e-3, +0.5, 10.0, 3.0, 64, 20, 100.0},           // grows by e^6.3, starts at t0 = 100 s
};

double wrap(double a) {
  a = std::remainder(a, 2 * kPi);
  return a <= -kPi ? a + 2 * kPi : a;
}
}  // namespace

TEST_CASE("free oscillation: noise-free damped sinusoids to rounding", "[signal]") {
  // Without noise the least-squares minimum is the true parameter set; the fit stops when the
  // scaled step is 1e-14 of the parameters, and the rounding noise of the samples (~1e-16 A)
  // moves mu and omega by ~1e-16 omega sqrt(12 / n) / (cycles). 1e-13 omega leaves ~500x margin
  // above what is seen (<= ~2e-16 omega) and far below any physical resolution.
  constexpr double kRateTol = 1e-13;   // of omega, for mu and omega (~500 eps)
  constexpr double kLevelTol = 1e-11;  // of the amplitude at the record's end, for offset; relative for A
  constexpr double kPhaseTol = 1e-10;  // rad: omega tau up to 200 rad multiplies omega's rounding
  for (const Damped& c : kCases) {
    const FreeFit f = fit_free_oscillation(c.record());
    CAPTURE(c.mu, c.omega, c.samples_per_cycle, c.cycles, f);
    CHECK(f.mu_1_s == Approx(c.mu).epsilon(0).margin(kRateTol * c.omega));
    CHECK(f.omega_rad_s == Approx(c.omega).epsilon(0).margin(kRateTol * c.omega));
    CHECK(f.amplitude == Approx(c.A).epsilon(kLevelTol));
    const double a_min = c.A * std::min(1.0, std::exp(c.mu * c.cycles * 2 * kPi / c.omega));
    CHECK(f.offset == Approx(c.offset).epsilon(0).margin(kLevelTol * c.A + kLevelTol * a_min));
    CHECK(wrap(f.phase_rad - c.phase) == Approx(0).epsilon(0).margin(kPhaseTol));
    CHECK(f.cycles == static_cast<int>(c.cycles));
    CHECK(f.rms_residual < 1e-14 * c.A * std::max(1.0, std::exp(c.mu * c.cycles * 2 * kPi / c.omega)));
  }
}

TEST_CASE("free oscillation: with Gaussian noise, within 3 of the reported standard errors", "[signal]") {
  // One fixed seed per case, noise sigma = 1 % of the initial amplitude (of the final one for a
  // growing record). A correct standard error puts |error| < 3 std with probability 99.7 %.
  constexpr double kSigmas = 3.0;
  std::mt19937_64 rng(20240611);
  for (const Damped& c : kCases) {
    Record r = c.record();
    const double a_max = c.A * std::max(1.0, std::exp(c.mu * c.cycles * 2 * kPi / c.omega));
    std::normal_distribution<double> noise(0.0, 0.01 * a_max);
    for (double& v : r.values) v += noise(rng);
    const FreeFit f = fit_free_oscillation(r);
    CAPTURE(c.mu, c.omega, f);
    CHECK(std::abs(f.mu_1_s - c.mu) < kSigmas * f.mu_std);
    CHECK(std::abs(f.omega_rad_s - c.omega) < kSigmas * f.omega_std);
    CHECK(f.rms_residual == Approx(0.01 * a_max).epsilon(0.05));  // n >= 1000: sample sigma to ~3 %
  }
}

TEST_CASE("free oscillation: the scatter of mu over seeds matches the reported std", "[signal]") {
  // 200 noisy copies of one record: the sample std of the estimates has a relative sampling error
  // 1/sqrt(2 (M - 1)) = 5 %; a factor 1.25 between it and the mean reported std is 5 of those.
  constexpr int kSeeds = 200;
  constexpr double kFactor = 1.25;
  const Damped c{0.0, 0.1, -0.2, 2 * kPi, 0.3, 50, 10, 0.0};
  const Record clean = c.record();
  std::vector<double> mu, om;
  double mu_std = 0, om_std = 0;
  for (int s = 0; s < kSeeds; ++s) {
    std::mt19937_64 rng(1000 + s);
    std::normal_distribution<double> noise(0.0, 2e-3);
    Record r = clean;
    for (double& v : r.values) v += noise(rng);
    const FreeFit f = fit_free_oscillation(r);
    mu.push_back(f.mu_1_s);
    om.push_back(f.omega_rad_s);
    mu_std += f.mu_std / kSeeds;
    om_std += f.omega_std / kSeeds;
  }
  auto scatter = [](const std::vector<double>& v) {
    double m = 0, s = 0;
    for (double x : v) m += x / static_cast<double>(v.size());
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1));
  };
  const double mu_ratio = scatter(mu) / mu_std, om_ratio = scatter(om) / om_std;
  CAPTURE(mu_std, om_std, mu_ratio, om_ratio);
  CHECK(mu_ratio < kFactor);
  CHECK(mu_ratio > 1 / kFactor);
  CHECK(om_ratio < kFactor);
  CHECK(om_ratio > 1 / kFactor);
  // The estimator is unbiased to well within its scatter: mean error < 3 std / sqrt(M).
  double mu_mean = 0;
  for (double x : mu) mu_mean += x / kSeeds;
  CHECK(std::abs(mu_mean - c.mu) < 3 * mu_std / std::sqrt(double(kSeeds)));
}

TEST_CASE("demodulation: integer samples per cycle is exact to rounding", "[signal]") {
  // x = c + A sin(omega t - eta) + 2nd harmonic + transient B e^(-lambda (t - t0)) cos(omega_d t):
  // over whole cycles with whole samples per cycle, the trapezoid sums are exact for harmonics
  // below half the samples per cycle; the transient is e^-40 of B at settle. 1e-10 leaves ~1e4
  // of margin over rounding in sums of ~1e3 terms.
  constexpr double kTol = 1e-10;
  const double omega = 2 * kPi * 3, A = 0.05, eta = 0.7, c = 0.01, B = 0.1, lambda = 10, t0 = 0.37;
  const double settle = 4.0;
  for (double harmonic : {0.0, 0.3 * A}) {
    for (int spc : {16, 64, 101}) {
      const double dt = 2 * kPi / omega / spc;
      const auto n = static_cast<std::size_t>((settle + 10.3 * 2 * kPi / omega) / dt);
      const Record r = sample(t0, dt, n, [&](double t) {
        return c + A * std::sin(omega * t - eta) + harmonic * std::sin(2 * omega * t + 0.9) +
               B * std::exp(-lambda * (t - t0)) * std::cos(1.3 * omega * t);
      });
      const Demodulated d = demodulate(r, omega, settle);
      CAPTURE(harmonic, spc, d);
      CHECK(d.cycles == 10);
      CHECK(d.end_fraction == Approx(0).epsilon(0).margin(1e-6));
      CHECK(d.amplitude == Approx(A).epsilon(0).margin(kTol * A));
      CHECK(d.phase_rad == Approx(-eta).epsilon(0).margin(kTol));
      CHECK(d.window_start_s >= t0 + settle - 1e-12);
      CHECK(d.window_start_s < t0 + settle + dt);
    }
  }
}

TEST_CASE("demodulation: non-integer samples per cycle within the derived third-order bound", "[signal]") {
  // The window end falls between samples: demodulate interpolates x there, and its error is
  // bounded (to leading order) by demodulation_error_bound (header: dt^3 / T, third order).
  // Amplitude and phase errors follow from |dX|, |dY| <= b: |d amplitude| <= sqrt(2) b,
  // |d phase| <= sqrt(2) b / A. The bound is also checked against the naive O(dt/T) error of
  // cutting the window at the last whole sample, which is what interpolating the end removes.
  const double omega = 5.0, A = 0.05, eta = 1.1, c = 0.02, H = 0.3 * A;
  const double x_max = c + A + H;
  for (double spc : {23.7, 37.3, 61.9, 200.45}) {
    const double dt = 2 * kPi / omega / spc;
    const auto n = static_cast<std::size_t>(8.6 * spc) + 1;
    const Record r = sample(0.0, dt, n, [&](double t) {
      return c + A * std::sin(omega * t - eta) + H * std::cos(2 * omega * t - 0.4);
    });
    const Demodulated d = demodulate(r, omega, 0.0);
    const double b = demodulation_error_bound(omega, 2 * omega, x_max, dt, d.window_s);
    const double err_a = std::abs(d.amplitude - A), err_p = std::abs(wrap(d.phase_rad + eta));
    CAPTURE(spc, d, b, err_a, err_p);
    CHECK(d.cycles == 8);
    CHECK(d.end_fraction > 0);
    CHECK(err_a <= std::sqrt(2.0) * b);
    CHECK(err_p <= std::sqrt(2.0) * b / A);
    // The naive alternative: trapezoid up to the last whole sample of the window, (2/T) with the
    // truncated length; its error is O(dt/T) and at least ~10x ours at these samplings.
    const std::size_t m = static_cast<std::size_t>(d.window_s / dt);
    double Xn = 0, Yn = 0;
    for (std::size_t i = 0; i <= m; ++i) {
      const double w = (i == 0 || i == m) ? 0.5 : 1.0, t = static_cast<double>(i) * dt;
      Xn += w * r.values[i] * std::cos(omega * t) * dt;
      Yn += w * r.values[i] * std::sin(omega * t) * dt;
    }
    Xn *= 2 / (static_cast<double>(m) * dt);
    Yn *= 2 / (static_cast<double>(m) * dt);
    const double X0 = -A * std::sin(eta), Y0 = A * std::cos(eta);
    const double Xd = d.amplitude * std::sin(d.phase_rad), Yd = d.amplitude * std::cos(d.phase_rad);
    const double err = std::hypot(Xd - X0, Yd - Y0), err_naive = std::hypot(Xn - X0, Yn - Y0);
    CAPTURE(err, err_naive);
    CHECK(err <= std::sqrt(2.0) * b);
    CHECK(10 * err < err_naive);
  }
}

TEST_CASE("forced response: sinusoids give T/Theta, eta and the two products exactly", "[signal]") {
  constexpr double kTol = 1e-12;  // relative: rounding in sums of ~2000 terms
  const double omega = 12.0, T = 3.5, Theta = 0.02;
  for (double eta : {0.3, 1.5707963, 2.9}) {
    const double dt = 2 * kPi / omega / 100;
    const std::size_t n = 2001;
    const Record torque = sample(0.0, dt, n, [&](double t) { return T * std::sin(omega * t); });
    const Record theta = sample(0.0, dt, n, [&](double t) { return 0.01 + Theta * std::sin(omega * t - eta); });
    const ForcedResponse f = forced_response(torque, theta, omega, 0.0);
    CAPTURE(eta, f);
    CHECK(f.cycles == 20);
    CHECK(f.T_over_Theta == Approx(T / Theta).epsilon(kTol));
    CHECK(f.eta_rad == Approx(eta).epsilon(0).margin(kTol));
    CHECK(f.in_phase == Approx(T / Theta * std::cos(eta)).epsilon(0).margin(kTol * T / Theta));
    CHECK(f.quadrature_over_omega == Approx(T / (omega * Theta) * std::sin(eta)).epsilon(kTol));
  }
}

TEST_CASE("forced response: a linear oscillator from rest, (6.36) in steady state", "[signal]") {
  // I x'' + C x' + K x = T sin(omega t) from x(0) = x'(0) = 0, the closed-form solution
  // x = Theta sin(omega t - eta) + e^(-sigma t) (c1 cos omega_d t + c2 sin omega_d t),
  // sigma = C / 2I = 1 1/s: after settle = 36 s the transient is e^-36 = 2e-16 of Theta.
  // (6.36): (T/Theta) cos eta = K - I omega^2, (T/Theta) sin eta = C omega.
  constexpr double kTol = 1e-9;  // relative to K: e^-36 transient, rounding ~1e-13
  const double I = 2.0, C = 4.0, K = 800.0, T = 5.0;
  const double omega_n = std::sqrt(K / I), sigma = C / (2 * I);
  const double omega_d = std::sqrt(omega_n * omega_n - sigma * sigma);
  for (double omega : {18.0, omega_n, 23.0}) {  // below, at and above resonance
    const double re = K - I * omega * omega, im = C * omega;
    const double Theta = T / std::hypot(re, im), eta = std::atan2(im, re);
    const double c1 = Theta * std::sin(eta), c2 = (sigma * c1 - Theta * omega * std::cos(eta)) / omega_d;
    const double dt = 2 * kPi / omega / 100, settle = 36.0;
    const auto n = static_cast<std::size_t>((settle + 20.5 * 2 * kPi / omega) / dt);
    auto x = [&](double t) {
      return Theta * std::sin(omega * t - eta) + std::exp(-sigma * t) * (c1 * std::cos(omega_d * t) + c2 * std::sin(omega_d * t));
    };
    const Record theta = sample(0.0, dt, n, x);
    const Record torque = sample(0.0, dt, n, [&](double t) { return T * std::sin(omega * t); });
    CHECK(std::abs(theta.values[0]) < 1e-15);  // from rest
    CHECK(std::abs(theta.values[1]) < 1e-3 * Theta);
    const ForcedResponse f = forced_response(torque, theta, omega, settle);
    CAPTURE(omega, f);
    CHECK(f.cycles == 20);
    CHECK(f.in_phase == Approx(K - I * omega * omega).epsilon(0).margin(kTol * K));
    CHECK(f.quadrature_over_omega == Approx(C).epsilon(0).margin(kTol * K / omega));
    CHECK(f.eta_rad == Approx(eta).epsilon(0).margin(kTol));
  }
}

TEST_CASE("signal fit: bad input", "[signal]") {
  const double omega = 2 * kPi, dt = 0.01;
  auto wave = [&](double cycles) {
    return sample(0.0, dt, static_cast<std::size_t>(cycles / dt) + 1,
                  [&](double t) { return 0.1 * std::exp(-0.1 * t) * std::cos(omega * t + 0.3); });
  };
  SECTION("free oscillation") {
    CHECK_NOTHROW(fit_free_oscillation(wave(3)));
    CHECK_THROWS_AS(fit_free_oscillation(wave(1.5)), InputError);  // fewer than 2 full cycles
    CHECK_THROWS_AS(fit_free_oscillation(Record{}), InputError);
    CHECK_THROWS_AS(fit_free_oscillation(Record{0, 0.0, std::vector<double>(100, 1.0)}), InputError);
    CHECK_THROWS_AS(fit_free_oscillation(Record{0, dt, std::vector<double>(500, 0.25)}), InputError);  // constant
    CHECK_THROWS_AS(fit_free_oscillation(sample(0, dt, 500, [](double t) { return std::exp(-t); })), InputError);
    Record nan = wave(5);
    nan.values[7] = std::nan("");
    CHECK_THROWS_AS(fit_free_oscillation(nan), InputError);
  }
  SECTION("demodulation") {
    const Record r = wave(5);
    CHECK_NOTHROW(demodulate(r, omega, 3.9));
    CHECK_THROWS_AS(demodulate(r, omega, 4.1), InputError);   // < 1 whole cycle after settle
    CHECK_THROWS_AS(demodulate(r, omega, 10.0), InputError);  // settle beyond the record
    CHECK_THROWS_AS(demodulate(r, omega, -1.0), InputError);
    CHECK_THROWS_AS(demodulate(r, kPi / dt, 0.0), InputError);  // at Nyquist
    CHECK_THROWS_AS(demodulate(r, 2 * kPi / dt, 0.0), InputError);
    CHECK_NOTHROW(demodulate(r, 0.99 * kPi / dt, 0.0));
    CHECK_THROWS_AS(demodulate(r, 0.0, 0.0), InputError);
    CHECK_THROWS_AS(demodulate(r, std::nan(""), 0.0), InputError);
    CHECK_THROWS_AS(demodulate(Record{}, omega, 0.0), InputError);
    CHECK_THROWS_AS(demodulate(Record{0, dt, {}}, omega, 0.0), InputError);
  }
  SECTION("forced response") {
    const Record r = wave(5);
    Record other = r;
    other.dt_s *= 1.001;
    CHECK_THROWS_AS(forced_response(r, other, omega, 0.0), InputError);
    other = r;
    other.t0_s = 0.5;
    CHECK_THROWS_AS(forced_response(r, other, omega, 0.0), InputError);
    other = r;
    other.values.pop_back();
    CHECK_THROWS_AS(forced_response(r, other, omega, 0.0), InputError);
    CHECK_THROWS_AS(forced_response(Record{}, Record{}, omega, 0.0), InputError);
    const Record zero{0, dt, std::vector<double>(r.values.size(), 0.0)};
    CHECK_THROWS_AS(forced_response(r, zero, omega, 0.0), InputError);
    CHECK_NOTHROW(forced_response(r, r, omega, 0.0));
  }
}
