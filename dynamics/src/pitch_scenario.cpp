// The Gemini XII pitch scenario: given and tabulated derivatives, the lift-up bank, a run's
// analysis (TR-651 sec. 6.3).
#include "capsule/dynamics/pitch_scenario.hpp"

#include <cmath>
#include <memory>
#include <sstream>

#include "capsule/aero/damping.hpp"
#include "capsule/aero/rate_derivatives.hpp"
#include "capsule/dynamics/aero_tables.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/interpolation.hpp"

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
  struct Rows {
    std::vector<double> mach;
    std::vector<PitchDerivatives> d;
  };
  auto rows = std::make_shared<Rows>();
  for (double m : t.mach())
    if (const auto d = t.derivatives(m)) {
      rows->mach.push_back(m);
      rows->d.push_back(*d);
    }
  if (rows->mach.empty()) throw InputError("tables", "the aerodynamic table has no stable trim at any Mach");
  return [rows](double mach) {
    const Bracket b = bracket(rows->mach, mach);  // clamped: held outside
    return interpolate_rows(rows->d[b.i0], rows->d[b.i1], b.w, PitchDerivatives{}, &PitchDerivatives::alpha_trim_rad,
                            &PitchDerivatives::Cm_alpha, &PitchDerivatives::CL_alpha, &PitchDerivatives::Cmq_cV,
                            &PitchDerivatives::Cmalphadot_cV);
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

BuiltPitchTables build_pitch_tables(const aero::NewtonianSolver& solver, const aero::SplitBody& body,
                                    const aero::AeroCase& c, const aero::AfterbodyModel& afterbody,
                                    const std::vector<double>& mach, const std::vector<double>& alpha) {
  BuiltPitchTables t;
  t.statics = aero::build_table(solver, mach, alpha, {0.0}, c);
  t.tables = std::make_unique<PitchTables>(t.statics, aero::build_damping_table(body, c, afterbody, mach));
  return t;
}

GeminiXiiPitchRun fly_gemini_xii_pitch(const GeminiXiiPitch& sc) {
  EntryOptions entry;
  entry.atmosphere = sc.atmosphere;
  entry.inclination_rad = sc.inclination_rad;
  entry.end_altitude_m = sc.end_altitude_m;
  const PlanarState s0 = gemini_xii_entry_state(sc.entry_altitude_m);

  GeminiXiiPitchRun r;
  r.bank.roll_start_s = sc.roll_start_s;
  r.bank.roll_rate_rad_s = sc.roll_rate_rad_s;
  if (sc.roll_rate_rad_s == 0.0) r.bank.rolling_bank_rad = 90.0 * kDeg;  // no lift in the vertical plane
  r.ld_at_trim = sc.ld;
  std::unique_ptr<EntryAerodynamics> path_aero;
  if (sc.tables) {
    r.derivatives = tabulated_derivatives(*sc.tables);
    // The lift-up phase flies the bank that gives the vertical L/D (lift modulation).
    const LiftUpBank lb = lift_up_bank(s0, sc.entry_altitude_m, sc.inclination_rad, *sc.atmosphere, *sc.tables,
                                       r.derivatives, sc.ld);
    r.ld_at_trim = lb.ld_at_trim;
    r.bank.sigma0_rad = lb.sigma0_rad;
    path_aero = std::make_unique<TabulatedAerodynamics>(
        trimmed_aerodynamics(trimmed_rows(*sc.statics, sc.vehicle.mass_kg, "tables")));
  } else {
    const PitchDerivatives d = given_derivatives(sc.given, sc.vehicle, sc.diameter_m);
    r.derivatives = [d](double) { return d; };
    path_aero = std::make_unique<ConstantAerodynamics>(sc.ballistic_coefficient_m2_kg, sc.ld);
  }
  if (!sc.nonlinear) {
    const EntryResult path = entry_trajectory(s0, *path_aero, r.bank, entry);
    r.run = simulate_linear_pitch(FlightPath::from_entry(path), sc.vehicle, r.derivatives, sc.amplitude0_rad, sc.control,
                                  sc.options);
  } else {
    r.run = simulate_nonlinear_pitch(s0, sc.vehicle, *sc.tables, r.bank, sc.amplitude0_rad, sc.control, entry, sc.options);
  }
  return r;
}

std::string pitch_history_csv(const PitchRun& run) {
  std::ostringstream out;
  out.precision(10);
  out << "t_s,altitude_km,V_m_s,q_Pa,rho_kg_m3,mach,alpha_deg,alpha_trim_deg,delta_alpha_deg,alpha_dot_deg_s,"
         "pitch_rate_deg_s,omega_n_rad_s,zeta,control_torque_Nm,bank_deg\n";
  for (const PitchSample& s : run.history)
    out << s.time_s << ',' << s.altitude_m / 1e3 << ',' << s.speed_m_s << ',' << s.dynamic_pressure_Pa << ','
        << s.density_kg_m3 << ',' << s.mach << ',' << s.alpha_rad / kDeg << ',' << s.alpha_trim_rad / kDeg << ','
        << s.delta_alpha_rad / kDeg << ',' << s.alpha_dot_rad_s / kDeg << ',' << s.pitch_rate_rad_s / kDeg << ','
        << s.omega_n_rad_s << ',' << s.zeta << ',' << s.control_torque_Nm << ','
        << std::remainder(s.bank_rad, 2 * kPi) / kDeg << '\n';
  return out.str();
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
