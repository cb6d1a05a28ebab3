#include "capsule/windtunnel/tunnel.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <tuple>

#include "capsule/common/angles.hpp"
#include "capsule/aero/dynamic_derivatives.hpp"
#include "capsule/aero/rate_derivatives.hpp"
#include "capsule/common/error.hpp"
#include "capsule/windtunnel/delay_integrator.hpp"

namespace capsule::windtunnel {
namespace {

// Linear interpolation on an ascending axis, clamped.
double interp(const std::vector<double>& x, const std::vector<double>& y, double v) {
  if (x.size() == 1) return y[0];
  v = std::clamp(v, x.front(), x.back());
  std::size_t i = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), v) - x.begin());
  i = std::clamp<std::size_t>(i, 1, x.size() - 1) - 1;
  const double f = (v - x[i]) / (x[i + 1] - x[i]);
  return y[i] * (1 - f) + y[i + 1] * f;
}

struct Linearised {
  double M_theta = 0, M_thetadot = 0;  // N m / rad, N m s / rad
};
Linearised linearise(const TestSection& s, const ModelScale& m, const PitchMoment& pm, double theta0) {
  const double qSc = s.q_Pa * m.area_m2 * m.length_m;
  return {qSc * pm.Cm_alpha(theta0), qSc * m.length_m / s.V_m_s * pm.Cmq_plus_Cmalphadot_cV(theta0)};
}

struct Simulation {
  Record theta, torque;
};

// I theta'' + C theta' + K theta = q S c C_m(...) + T sin(omega t) [wind on]; theta(t <= 0) = theta0.
// The integration step: at most 1/400 of the oscillation's period whatever the sampling (RK4's own
// damping stays below 1e-9 per period), a divisor of the delay (fourth order), and a whole number
// of steps per sample. Runs beyond 2e7 steps or 2e6 samples are refused.
Simulation simulate(const TestSection& s, const ModelScale& m, const Mount& mt, const PitchMoment* pm, double theta0,
                    double torque_Nm, double omega, double sample_dt, int steps_per_sample, double t_end,
                    double period_s) {
  const double tau = pm ? pm->delay_s() : 0.0;
  double h = std::min(sample_dt / steps_per_sample, period_s / 400.0);
  if (tau > 0) h = tau / std::max(1.0, std::ceil(tau / h));  // the delay on the grid: fourth order
  const long per_sample = std::max(1L, std::lround(sample_dt / h));
  const double dt = per_sample * h;
  const double samples_d = std::floor(t_end / dt) + 1, steps_d = samples_d * static_cast<double>(per_sample);
  if (!(samples_d <= 2e6))
    throw InputError("sample_rate_hz", "the record would hold " + rounded_text(samples_d) +
                     " samples (more than 2e6): sample more coarsely or record fewer cycles");
  if (!(steps_d <= 2e7))
    throw InputError("the run would take " + rounded_text(steps_d) + " integration steps (more than 2e7): the convective lag " +
                     rounded_text(tau) + " s is too short against " + rounded_text(t_end) + " s of record (--frequency-hz, --cycles, --damping)");
  const double qSc = s.q_Pa * m.area_m2 * m.length_m, c_over_V = m.length_m / s.V_m_s;
  using RK = DelayRK4<2>;
  RK rk(0.0, {theta0, 0.0}, h, tau, [theta0](double) { return RK::State{theta0, 0.0}; });
  auto f = [&](double t, const RK::State& x, const RK::State& xd) {
    double M = -mt.spring_Nm_rad * x[0] - mt.damping_Nms_rad * x[1];
    if (pm) M += qSc * pm->Cm(x[0], c_over_V * x[1], xd[0], c_over_V * xd[1]);
    if (torque_Nm != 0) M += torque_Nm * std::sin(omega * t);
    return RK::State{x[1], M / mt.inertia_kg_m2};
  };
  Simulation out;
  out.theta.dt_s = out.torque.dt_s = dt;
  const long samples = static_cast<long>(std::floor(t_end / dt)) + 1;
  out.theta.values.reserve(static_cast<std::size_t>(samples));
  for (long k = 0; k < samples; ++k) {
    out.theta.values.push_back(rk.state()[0]);
    out.torque.values.push_back(torque_Nm * std::sin(omega * rk.time()));
    if (k + 1 < samples)
      for (long j = 0; j < per_sample; ++j) rk.step(f);
  }
  return out;
}

void add_noise(Record& r, double sigma, unsigned seed) {
  if (!(sigma > 0)) return;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, sigma);
  for (double& v : r.values) v += n(rng);
}

void validate_options(const RunOptions& o) {
  if (!(std::isfinite(o.amplitude_rad) && o.amplitude_rad > 0 && o.amplitude_rad < 0.6))
    throw InputError("amplitude_deg", "must lie in (0, 34) deg, got " + rounded_text(o.amplitude_rad / kDeg));
  if (!(std::isfinite(o.noise_rad) && o.noise_rad >= 0)) throw InputError("noise_deg", "must be zero or positive");
  if (!(o.cycles >= 3 && o.cycles <= 10000)) throw InputError("cycles", "must lie in [3, 10000]");
  if (!(std::isfinite(o.sample_rate_hz) && o.sample_rate_hz >= 0)) throw InputError("sample_rate_hz", "must be positive");
  if (!(o.steps_per_sample >= 1 && o.steps_per_sample <= 1000)) throw InputError("steps per sample: must lie in [1, 1000]");
}

}  // namespace

void Mount::validate() const {
  if (!(std::isfinite(spring_Nm_rad) && spring_Nm_rad > 0))
    throw InputError("spring", "the sting's spring constant K_y must be positive, got " + rounded_text(spring_Nm_rad) + " N m/rad");
  if (!(std::isfinite(damping_Nms_rad) && damping_Nms_rad >= 0))
    throw InputError("damping", "the mechanical damping C_y must be zero or positive, got " + rounded_text(damping_Nms_rad));
  if (!(std::isfinite(inertia_kg_m2) && inertia_kg_m2 > 0))
    throw InputError("inertia", "the model's pitch inertia I_y must be positive, got " + rounded_text(inertia_kg_m2) + " kg m^2");
}

SeparatedFlowPitchMoment::SeparatedFlowPitchMoment(SeparatedFlowTables tables, double alpha_m, double V, double scale,
                                                   double vbar_ratio)
    : t_(std::move(tables)), alpha_m_(alpha_m), V_(V), scale_(scale), vbar_ratio_(vbar_ratio) {
  if (!(std::isfinite(vbar_ratio) && vbar_ratio > 0))
    throw InputError("vbar_ratio", "V_bar / V must be positive, got " + rounded_text(vbar_ratio));
  if (!(std::isfinite(scale) && scale > 0)) throw InputError("scale", "must be positive, got " + rounded_text(scale));
  if (t_.alpha_rad.empty() || t_.front_Cm.size() != t_.alpha_rad.size() || t_.front_Cmq_cV.size() != t_.alpha_rad.size() ||
      t_.split_Cm.size() != t_.split_alpha_S_rad.size() * t_.split_alpha_N_rad.size() || t_.split_Cm.empty())
    throw InputError("separated-flow tables: inconsistent sizes");
  delay_s_ = t_.x_N_minus_x_S_m * scale / (vbar_ratio * V);
}

double SeparatedFlowPitchMoment::front(double alpha, const std::vector<double>& v) const {
  return interp(t_.alpha_rad, v, alpha);
}

double SeparatedFlowPitchMoment::split(double aS, double aN) const {
  const auto& xs = t_.split_alpha_S_rad;
  const auto& xn = t_.split_alpha_N_rad;
  const std::size_t nN = xn.size();
  // Bilinear: along alpha_N for the two bracketing alpha_S rows.
  auto row = [&](std::size_t iS) {
    std::vector<double> r(nN);
    for (std::size_t j = 0; j < nN; ++j) r[j] = t_.split_Cm[iS * nN + j];
    return interp(xn, r, aN);
  };
  if (xs.size() == 1) return row(0);
  aS = std::clamp(aS, xs.front(), xs.back());
  std::size_t i = static_cast<std::size_t>(std::upper_bound(xs.begin(), xs.end(), aS) - xs.begin());
  i = std::clamp<std::size_t>(i, 1, xs.size() - 1) - 1;
  const double f = (aS - xs[i]) / (xs[i + 1] - xs[i]);
  return row(i) * (1 - f) + row(i + 1) * f;
}

double SeparatedFlowPitchMoment::Cm(double theta, double q_hat, double theta_d, double q_hat_d) const {
  const double a = alpha_m_ + theta;
  const double aS = a - t_.xi_S * q_hat;                 // (6.26) at x_S, now
  const double aN = alpha_m_ + theta_d - t_.xi_N * q_hat_d;  // at the front panel's edge, Delta t ago
  return front(a, t_.front_Cm) + front(a, t_.front_Cmq_cV) * q_hat + split(aS, aN);
}

// The linearisation's step is the tables' own grid spacing: the tables are linear within a cell
// and kinked at its edges (the afterbody's rim shadow), so a difference over one cell on each
// side is the slope a small oscillation sees, where a shorter one would jump with the position
// of the equilibrium inside a cell.
double SeparatedFlowPitchMoment::step() const {
  return t_.alpha_rad.size() > 1 ? t_.alpha_rad[1] - t_.alpha_rad[0] : 0.25 * kDeg;
}

double SeparatedFlowPitchMoment::Cm_alpha(double theta0) const {
  const double h = step();
  auto G = [&](double aS, double aN) { return split(aS, aN); };
  const double a = alpha_m_ + theta0;
  const double dF = (front(a + h, t_.front_Cm) - front(a - h, t_.front_Cm)) / (2 * h);
  const double dS = (G(a + h, a) - G(a - h, a)) / (2 * h), dN = (G(a, a + h) - G(a, a - h)) / (2 * h);
  return dF + dS + dN;
}

double SeparatedFlowPitchMoment::Cmq_plus_Cmalphadot_cV(double theta0) const {
  const double h = step();
  const double a = alpha_m_ + theta0;
  auto G = [&](double aS, double aN) { return split(aS, aN); };
  const double dS = (G(a + h, a) - G(a - h, a)) / (2 * h), dN = (G(a, a + h) - G(a, a - h)) / (2 * h);
  // theta_N(t - dt) = theta - dt theta-dot: Ericsson's lag on the afterbody's C_m (aero::lagged);
  // the lag and c both scale with the model, so V dt / c = (xi_N - xi_S) / (V_bar / V) at any scale.
  const aero::LaggedCoefficient aft = aero::lagged(dS, dN, t_.xi_S, t_.xi_N, vbar_ratio_);
  return front(a, t_.front_Cmq_cV) + aft.q_cV + aft.alphadot_cV;
}

LinearResponse SeparatedFlowPitchMoment::linear_response(double theta0, double omega, double c_over_V) const {
  const double h = step();
  const double a = alpha_m_ + theta0;
  auto G = [&](double aS, double aN) { return split(aS, aN); };
  const double dF = (front(a + h, t_.front_Cm) - front(a - h, t_.front_Cm)) / (2 * h);
  const double dS = (G(a + h, a) - G(a - h, a)) / (2 * h), dN = (G(a, a + h) - G(a, a - h)) / (2 * h);
  const double wt = omega * delay_s_;
  // dN (1 - xi_N c s / V) e^{-s dt} at s = i omega, split into its parts along theta and (c/V) theta-dot.
  const double wc = omega * c_over_V;
  const double lag_in = dN * (std::cos(wt) - t_.xi_N * wc * std::sin(wt));
  const double lag_quad = wc > 0 ? -dN * (std::sin(wt) / wc + t_.xi_N * std::cos(wt)) : -dN * (delay_s_ / c_over_V + t_.xi_N);
  return {dF + dS + lag_in, front(a, t_.front_Cmq_cV) - t_.xi_S * dS + lag_quad};
}

SeparatedFlowTables separated_flow_tables(const aero::SplitBody& body, const aero::AeroCase& c,
                                          const aero::AfterbodyModel& model, double alpha_m, double span, double step) {
  if (!(span > 0 && step > 0 && span / step < 200)) throw InputError("separated-flow tables: bad span or step");
  SeparatedFlowTables t;
  const int n = static_cast<int>(std::ceil(span / step));
  for (int i = -n; i <= n; ++i) t.alpha_rad.push_back(alpha_m + i * step);
  for (double a : t.alpha_rad) {
    const auto [F, M] = body.front_load(a, c.flow);
    t.front_Cm.push_back(aero::make_coefficients(F, M, aero::Attitude{a, 0.0}, c.ref).Cm);
    const aero::RateDerivatives r = aero::rate_derivatives(body.solver(), aero::Attitude{a, 0.0}, c);
    double cmq = 0.0;
    for (geometry::Part p : {geometry::Part::heat_shield, geometry::Part::shoulder})
      if (const auto& part = r.parts[aero::part_index(p)]) cmq += part->Cm_q;
    t.front_Cmq_cV.push_back(cmq);
  }
  t.split_alpha_S_rad = t.alpha_rad;
  t.split_alpha_N_rad = t.alpha_rad;
  const aero::SplitTable s = aero::split_table(body, t.alpha_rad, t.alpha_rad, c.flow, model, c.ref);
  t.split_Cm = s.Cm;
  const aero::SplitDerivatives d = aero::split_derivatives(body, alpha_m, c.flow, model, c.ref);
  t.xi_S = std::isfinite(d.xi_S) ? d.xi_S : 0.0;
  t.xi_N = d.xi_N;
  t.x_N_minus_x_S_m = (t.xi_N - t.xi_S) * c.ref.length_m;
  return t;
}

TableCheck check_tables(const aero::SplitBody& body, const aero::AeroCase& c, const aero::AfterbodyModel& model,
                        const SeparatedFlowTables& t, int samples, unsigned seed) {
  if (!(samples >= 1 && samples <= 100000)) throw InputError("check_tables", "the number of points must lie in [1, 1e5]");
  TableCheck r;
  r.samples = samples;
  const SeparatedFlowPitchMoment lookup(t, t.alpha_rad[t.alpha_rad.size() / 2], 1000.0, 1.0, 1.0);
  auto range = [](const std::vector<double>& v) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return *hi - *lo;
  };
  r.front_Cm_range = range(t.front_Cm);
  r.afterbody_Cm_range = range(t.split_Cm);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> a(t.alpha_rad.front(), t.alpha_rad.back());
  for (int i = 0; i < samples; ++i) {
    const double aS = a(rng), aN = a(rng);
    const auto [F, M] = body.front_load(aS, c.flow);
    const double front = aero::make_coefficients(F, M, aero::Attitude{aS, 0.0}, c.ref).Cm;
    r.max_front_Cm_error = std::max(r.max_front_Cm_error, std::abs(front - interp(t.alpha_rad, t.front_Cm, aS)));
    // For table data the "direct" value is the data's own.
    const double direct = aero::afterbody_force(body, aS, aN, c.flow, model, c.ref).coefficients.Cm;
    r.max_afterbody_Cm_error = std::max(r.max_afterbody_Cm_error, std::abs(direct - lookup.afterbody_Cm(aS, aN)));
  }
  return r;
}

Mount identify_mount(const Mount& mt, const RunOptions& o, double w1, double w2) {
  mt.validate();
  validate_options(o);
  if (!(w1 > 0 && w2 > 0 && std::abs(w1 - w2) > 1e-3 * std::max(w1, w2)))
    throw InputError("frequency_hz", "the tare needs two different positive frequencies");
  if (!(mt.damping_Nms_rad > 0)) throw InputError("damping", "a forced tare needs mechanical damping C_y > 0");
  TestSection none;  // wind off: no aerodynamic moment is passed
  ModelScale unused;
  const double settle = std::log(1e6) * 2 * mt.inertia_kg_m2 / mt.damping_Nms_rad;
  double a[2], b[2];
  const double ws[2] = {w1, w2};
  for (int i = 0; i < 2; ++i) {
    const double fs = o.sample_rate_hz > 0 ? o.sample_rate_hz : 100 * ws[i] / (2 * kPi);
    if (!(ws[i] < kPi * fs)) throw InputError("frequency_hz", "beyond the Nyquist limit of the sampling");
    if (settle > 1e4 * 2 * kPi / ws[i])
      throw InputError("damping", "the mechanical damping is so small that the tare's transient needs more than 1e4 "
                       "cycles to decay");
    Simulation s = simulate(none, unused, mt, nullptr, 0.0, 1.0, ws[i], 1 / fs, o.steps_per_sample,
                            settle + o.cycles * 2 * kPi / ws[i], 2 * kPi / ws[i]);
    add_noise(s.theta, o.noise_rad, o.seed + static_cast<unsigned>(i));
    const ForcedResponse r = forced_response(s.torque, s.theta, ws[i], settle);
    a[i] = r.in_phase;                       // K - I w^2
    b[i] = r.quadrature_over_omega;          // C
  }
  Mount m;
  m.inertia_kg_m2 = (a[0] - a[1]) / (w2 * w2 - w1 * w1);
  m.spring_Nm_rad = a[0] + m.inertia_kg_m2 * w1 * w1;
  m.damping_Nms_rad = 0.5 * (b[0] + b[1]);
  return m;
}

double static_equilibrium(const TestSection& s, const ModelScale& m, const Mount& mt, const PitchMoment& pm) {
  const double qSc = s.q_Pa * m.area_m2 * m.length_m;
  double th = 0.0;
  for (int it = 0; it < 50; ++it) {
    const double f = mt.spring_Nm_rad * th - qSc * pm.Cm(th, 0.0, th, 0.0);
    const double df = mt.spring_Nm_rad - qSc * pm.Cm_alpha(th);
    if (!(df > 0))
      throw InputError("spring", "the sting is too soft: K_y - M_theta is not positive near the equilibrium");
    const double step = f / df;
    th -= step;
    if (std::abs(step) < 1e-14) break;
  }
  if (!(std::abs(th) < 0.5)) throw InputError("spring", "no static equilibrium within 30 deg of the spring's neutral");
  return th;
}

FreeResult free_oscillation(const TestSection& s, const ModelScale& m, const Mount& mt, const PitchMoment& pm,
                            const RunOptions& o) {
  mt.validate();
  validate_options(o);
  const double w0 = std::sqrt(mt.spring_Nm_rad / mt.inertia_kg_m2);
  const double ths = static_equilibrium(s, m, mt, pm);
  const Linearised lin = linearise(s, m, pm, ths);
  const double K_on = mt.spring_Nm_rad - lin.M_theta;
  if (!(K_on > 0))
    throw InputError("spring", "the wind-on stiffness K_y - M_theta is not positive (" + rounded_text(K_on) +
                     " N m/rad): the model diverges statically on this sting; stiffen the spring");
  const double w_on = std::sqrt(K_on / mt.inertia_kg_m2);
  const double fs = o.sample_rate_hz > 0 ? o.sample_rate_hz : 100 * std::max(w0, w_on) / (2 * kPi);
  if (!(fs > 2 * std::max(w0, w_on) / (2 * kPi)))
    throw InputError("sample_rate_hz", rounded_text(fs) + " Hz is below the Nyquist rate of the " +
                     rounded_text(std::max(w0, w_on) / (2 * kPi)) + " Hz oscillation");
  FreeResult r;
  const double T_off = o.cycles * 2 * kPi / w0, T_on = o.cycles * 2 * kPi / w_on;
  Simulation off = simulate(s, m, mt, nullptr, o.amplitude_rad, 0, 0, 1 / fs, o.steps_per_sample, T_off, 2 * kPi / w0);
  Simulation on = simulate(s, m, mt, &pm, ths + o.amplitude_rad, 0, 0, 1 / fs, o.steps_per_sample, T_on, 2 * kPi / w_on);
  r.theta_static_rad = ths;
  add_noise(off.theta, o.noise_rad, o.seed);
  add_noise(on.theta, o.noise_rad, o.seed + 0x9e3779b9u);
  r.wind_off = fit_free_oscillation(off.theta);
  r.wind_on = fit_free_oscillation(on.theta);
  const double I = mt.inertia_kg_m2, qSc = s.q_Pa * m.area_m2 * m.length_m;
  const double wn2_on = r.wind_on.omega_rad_s * r.wind_on.omega_rad_s + r.wind_on.mu_1_s * r.wind_on.mu_1_s;
  const double wn2_off = r.wind_off.omega_rad_s * r.wind_off.omega_rad_s + r.wind_off.mu_1_s * r.wind_off.mu_1_s;
  r.k = m.length_m * r.wind_on.omega_rad_s / s.V_m_s;
  r.Cm_alpha_minus_k2_Cmqdot = -I / qSc * (wn2_on - wn2_off);                                      // (6.35)
  r.Cmq_plus_Cmalphadot_cV = 2 * I * s.V_m_s / (qSc * m.length_m) * (r.wind_on.mu_1_s - r.wind_off.mu_1_s);  // (6.35) corrected
  r.theta_on = std::move(on.theta);
  return r;
}

ForcedResult forced_oscillation(const TestSection& s, const ModelScale& m, const Mount& mt, const PitchMoment& pm,
                                const RunOptions& o) {
  mt.validate();
  validate_options(o);
  const double ths = static_equilibrium(s, m, mt, pm);
  const Linearised lin = linearise(s, m, pm, ths);
  const double I = mt.inertia_kg_m2;
  const double K_on = mt.spring_Nm_rad - lin.M_theta, C_on = mt.damping_Nms_rad - lin.M_thetadot;
  if (!(C_on > 0))
    throw InputError("damping", "the net damping C_y - M_thetadot is " + rounded_text(C_on) +
                     " N m s/rad, not positive: the transient of a forced test would not decay (TR-651 sec. 6.4); add "
                     "mechanical damping (--damping above " + rounded_text(lin.M_thetadot) + ")");
  if (!(mt.damping_Nms_rad > 0))
    throw InputError("damping", "the wind-off forced run needs mechanical damping C_y > 0 (its transient must decay)");
  if (!(K_on > 0)) throw InputError("spring", "the wind-on stiffness K_y - M_theta is not positive");
  const double omega = o.forcing_omega_rad_s > 0 ? o.forcing_omega_rad_s : std::sqrt(K_on / I);
  const double fs = o.sample_rate_hz > 0 ? o.sample_rate_hz : 100 * omega / (2 * kPi);
  if (!(omega < kPi * fs))
    throw InputError("frequency_hz", rounded_text(omega / (2 * kPi)) + " Hz lies beyond the Nyquist limit " + rounded_text(fs / 2) +
                     " Hz of the sampling (--sample-rate-hz)");
  const double T = o.forcing_torque_Nm > 0 ? o.forcing_torque_Nm : o.amplitude_rad * omega * C_on;
  // Settle until the slower transient has decayed to 1e-6: e^(-C t / (2 I)).
  const double settle = std::log(1e6) * 2 * I / std::min(C_on, mt.damping_Nms_rad);
  if (settle > 1e4 * 2 * kPi / omega)
    throw InputError("damping", "the damping is so small that the transient needs more than 1e4 cycles to decay; add "
                     "mechanical damping");
  const double t_end = settle + o.cycles * 2 * kPi / omega;
  const double period = 2 * kPi / std::max(omega, std::sqrt(K_on / I));
  Simulation on = simulate(s, m, mt, &pm, ths, T, omega, 1 / fs, o.steps_per_sample, t_end, period);
  Simulation off = simulate(s, m, mt, nullptr, 0.0, T, omega, 1 / fs, o.steps_per_sample, t_end,
                            2 * kPi / std::max(omega, std::sqrt(mt.spring_Nm_rad / I)));
  add_noise(on.theta, o.noise_rad, o.seed + 0x9e3779b9u);
  add_noise(off.theta, o.noise_rad, o.seed);
  ForcedResult r;
  r.theta_static_rad = ths;
  r.omega_rad_s = omega;
  r.wind_on = forced_response(on.torque, on.theta, omega, settle);
  r.wind_off = forced_response(off.torque, off.theta, omega, settle);
  const double qSc = s.q_Pa * m.area_m2 * m.length_m;
  r.k = m.length_m * omega / s.V_m_s;
  r.amplitude_ratio = 1.0 / r.wind_on.T_over_Theta;
  r.phase_deg = r.wind_on.eta_rad / kDeg;
  r.Cm_alpha_minus_k2_Cmqdot = -(r.wind_on.in_phase - r.wind_off.in_phase) / qSc;  // (6.38)
  r.Cmq_plus_Cmalphadot_cV =
      -s.V_m_s / (qSc * m.length_m) * (r.wind_on.quadrature_over_omega - r.wind_off.quadrature_over_omega);  // (6.38) corrected
  r.theta_on = std::move(on.theta);
  r.torque_on = std::move(on.torque);
  return r;
}

}  // namespace capsule::windtunnel
