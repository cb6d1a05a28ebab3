// The Gemini XII pitch scenario: given and tabulated derivatives, the lift-up bank, a run's
// analysis (TR-651 sec. 6.3).
#include "capsule/dynamics/pitch_scenario.hpp"

#include <cmath>
#include <memory>

#include "capsule/aero/rate_derivatives.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"

namespace capsule::dynamics {

PitchDerivatives given_derivatives(const GivenDerivatives& g, const PitchVehicle& v, double diameter_m) {
  const double bracket = g.damping_bracket.value_or(-2.0);
  PitchDerivatives d = report_gemini_derivatives(v, bracket);
  if (g.Cm_alpha) d.Cm_alpha = *g.Cm_alpha;
  if (g.CL_alpha) {
    d.CL_alpha = *g.CL_alpha;
    d.Cmq_cV = v.Iy_kg_m2 / (v.mass_kg * v.ref_length_m * v.ref_length_m) * (d.CL_alpha + bracket);
  }
  if (g.Cmq_sum_cV) d.Cmq_cV = *g.Cmq_sum_cV;
  if (g.Cmq_sum_2VD) d.Cmq_cV = *g.Cmq_sum_2VD / aero::cmq_2VD_from_cV(1.0, v.ref_length_m, diameter_m);  // to c/V
  if (g.alpha_trim_rad) d.alpha_trim_rad = *g.alpha_trim_rad;
  return d;
}

std::function<PitchDerivatives(double)> tabulated_derivatives(const PitchTables& t) {
  auto rows = std::make_shared<std::vector<std::pair<double, PitchDerivatives>>>();
  for (double m : t.mach())
    if (const auto d = t.derivatives(m)) rows->push_back({m, *d});
  if (rows->empty()) throw InputError("tables", "the aerodynamic table has no stable trim at any Mach");
  return [rows](double mach) {
    const auto& r = *rows;
    if (mach <= r.front().first || r.size() == 1) return r.front().second;
    if (mach >= r.back().first) return r.back().second;
    std::size_t i = 0;
    while (r[i + 1].first < mach) ++i;
    const double w = (mach - r[i].first) / (r[i + 1].first - r[i].first);
    const PitchDerivatives &p = r[i].second, &q = r[i + 1].second;
    PitchDerivatives d;
    auto lerp = [w](double x, double y) { return x + w * (y - x); };
    d.alpha_trim_rad = lerp(p.alpha_trim_rad, q.alpha_trim_rad);
    d.Cm_alpha = lerp(p.Cm_alpha, q.Cm_alpha);
    d.CL_alpha = lerp(p.CL_alpha, q.CL_alpha);
    d.Cmq_cV = lerp(p.Cmq_cV, q.Cmq_cV);
    d.Cmalphadot_cV = lerp(p.Cmalphadot_cV, q.Cmalphadot_cV);
    return d;
  };
}

LiftUpBank lift_up_bank(const PlanarState& s0, double entry_altitude_m, double inclination_rad,
                        const Atmosphere& atm, const PitchTables& tables,
                        const std::function<PitchDerivatives(double)>& derivs, double ld) {
  const double w = kReportEarth.omega_rad_s * std::cos(inclination_rad) * s0.radius_m;
  const double V0 = std::hypot(s0.radial_speed_m_s, s0.along_track_speed_m_s - w);  // air-relative
  const double M0 = V0 / atm.state(entry_altitude_m).speed_of_sound_m_s;
  const PitchDerivatives d0 = derivs(M0);
  const auto s = tables.at(M0, d0.alpha_trim_rad);
  LiftUpBank b;
  b.ld_at_trim = -s.CL / s.CD;
  b.sigma0_rad = std::abs(ld) < std::abs(b.ld_at_trim) ? std::acos(ld / b.ld_at_trim)
                                                       : (ld * b.ld_at_trim >= 0 ? 0.0 : kPi);
  return b;
}

PitchAnalysis analyse_pitch(const PitchRun& run, double A0, double fit_window_s, const std::vector<double>& fixed_times) {
  PitchAnalysis r;
  const std::vector<PitchSample>& h = run.history;
  for (std::size_t i = 0; i < h.size(); ++i)
    if (h[i].dynamic_pressure_Pa > h[r.max_q_index].dynamic_pressure_Pa) r.max_q_index = i;
  const PitchSample& mq = h[r.max_q_index];
  r.extrema = extrema(h);
  r.envelope = amplitude_envelope(r.extrema);
  const double t0 = h.front().time_s, A0abs = std::abs(A0);
  for (double t : fixed_times)
    r.amplitude_at_fixed_rad.push_back(t <= run.final.time_s ? std::optional(amplitude_at(r.envelope, t, t0, A0abs))
                                                             : std::nullopt);
  r.fit = fit_frequency(h, mq.time_s, std::min(mq.time_s + fit_window_s, run.final.time_s));
  r.amplitude_at_max_q_rad = amplitude_at(r.envelope, mq.time_s, t0, A0abs);
  r.amplitude_at_end_rad = amplitude_at(r.envelope, run.final.time_s, t0, A0abs);
  r.divergent = r.amplitude_at_end_rad > r.amplitude_at_max_q_rad;
  for (std::size_t i = 1; i < h.size() && !r.anchor; ++i) {
    const PitchSample &p = h[i - 1], &s = h[i];
    const double w = s.omega_n_rad_s, dw = (s.omega_n_rad_s - p.omega_n_rad_s) / (s.time_s - p.time_s);
    if (std::isfinite(w) && w > 0 && std::abs(dw) < 0.05 * w * w)
      for (const AmplitudePoint& e : r.envelope)
        if (e.time_s >= s.time_s) {
          r.anchor = e;
          break;
        }
  }
  if (r.anchor) {
    std::vector<double> times;
    for (double t = r.anchor->time_s; t <= run.final.time_s; t += 2.0) times.push_back(t);
    r.slowly_varying = slowly_varying_envelope(h, r.anchor->time_s, r.anchor->amplitude_rad, times);
    for (double t : fixed_times)
      if (t >= r.anchor->time_s && t <= run.final.time_s)
        r.slowly_varying_at_fixed.push_back(
            slowly_varying_envelope(h, r.anchor->time_s, r.anchor->amplitude_rad, {t})[0]);
  }
  return r;
}

}  // namespace capsule::dynamics
