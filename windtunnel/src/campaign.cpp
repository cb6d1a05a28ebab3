// A tunnel campaign: the sweep over amplitudes and runs, the model's linearisation, the tare.
#include "capsule/windtunnel/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace capsule::windtunnel {

MeanAndError mean_and_error(const std::vector<double>& v) {
  MeanAndError s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.std_error = std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  }
  return s;
}

CampaignResult run_campaign(const aero::SplitBody& body, const aero::AeroCase& c, const aero::AfterbodyModel& afterbody,
                            const TestSection& s, const ModelScale& ms, const Mount& mount, const CampaignSpec& spec) {
  CampaignResult r;
  const double alpha_m = spec.alpha_neutral_rad;
  double span = 0;
  for (double am : spec.amplitudes_rad) span = std::max(span, std::abs(am));
  // The tables around the spring's neutral attitude; if the static equilibrium on the sting lies
  // off it, they are widened to hold the motion about the equilibrium (lookups outside would clamp).
  double table_span = span + 3 * kDeg;
  r.tables = separated_flow_tables(body, c, afterbody, alpha_m, table_span, spec.table_step_rad);
  auto make_moment = [&] { return SeparatedFlowPitchMoment(r.tables, alpha_m, s.V_m_s, spec.scale, spec.vbar_ratio); };
  r.theta_static_rad = static_equilibrium(s, ms, mount, make_moment());
  if (std::abs(r.theta_static_rad) + span + 1 * kDeg > table_span) {
    table_span = std::abs(r.theta_static_rad) + span + 3 * kDeg;
    r.tables = separated_flow_tables(body, c, afterbody, alpha_m, table_span, spec.table_step_rad);
    r.theta_static_rad = static_equilibrium(s, ms, mount, make_moment());
  }
  const SeparatedFlowPitchMoment pm = make_moment();
  r.delay_s = pm.delay_s();

  auto run_options = [&](double amp, unsigned seed) {
    RunOptions o = spec.run;
    o.amplitude_rad = amp;
    o.seed = seed;
    return o;
  };
  for (double amp : spec.amplitudes_rad) {
    std::vector<double> cma, cmq, k;
    AmplitudeResult row;
    row.amplitude_rad = amp;
    for (int i = 0; i < spec.runs; ++i) {
      const RunOptions o = run_options(amp, spec.seed + static_cast<unsigned>(i));
      if (spec.method == Method::free) {
        FreeResult f = free_oscillation(s, ms, mount, pm, o);
        cma.push_back(f.Cm_alpha_minus_k2_Cmqdot);
        cmq.push_back(f.Cmq_plus_Cmalphadot_cV);
        k.push_back(f.k);
        if (i == 0) {
          row.omega_on_rad_s = f.wind_on.omega_rad_s;
          row.omega_off_rad_s = f.wind_off.omega_rad_s;
          row.mu_on_1_s = f.wind_on.mu_1_s;
          row.mu_off_1_s = f.wind_off.mu_1_s;
          if (!r.first_free) r.first_free = std::move(f);
        }
      } else {
        ForcedResult f = forced_oscillation(s, ms, mount, pm, o);
        cma.push_back(f.Cm_alpha_minus_k2_Cmqdot);
        cmq.push_back(f.Cmq_plus_Cmalphadot_cV);
        k.push_back(f.k);
        if (i == 0) {
          row.omega_rad_s = f.omega_rad_s;
          row.amplitude_ratio = f.amplitude_ratio;
          row.phase_deg = f.phase_deg;
          if (!r.first_forced) r.first_forced = std::move(f);
        }
      }
    }
    row.k = mean_and_error(k).mean;
    row.Cm_alpha_minus_k2_Cmqdot = mean_and_error(cma);
    row.Cmq_plus_Cmalphadot_cV = mean_and_error(cmq);
    r.sweep.push_back(row);
  }

  r.Cm_alpha = pm.Cm_alpha(r.theta_static_rad);
  r.Cmq_plus_Cmalphadot_cV = pm.Cmq_plus_Cmalphadot_cV(r.theta_static_rad);
  const double omega_test = r.first_free ? r.first_free->wind_on.omega_rad_s : r.first_forced->omega_rad_s;
  r.at_test_frequency = pm.linear_response(r.theta_static_rad, omega_test, ms.length_m / s.V_m_s);
  r.k_test = ms.length_m * omega_test / s.V_m_s;
  const double w0 = std::sqrt(mount.spring_Nm_rad / mount.inertia_kg_m2);
  if (mount.damping_Nms_rad > 0)
    r.mount_from_tare = identify_mount(mount, run_options(spec.amplitudes_rad[0], spec.seed), 0.8 * w0, 1.2 * w0);
  if (spec.check_points > 0) r.table_check = check_tables(body, c, afterbody, r.tables, spec.check_points, spec.seed);
  return r;
}

double flight_reduced_frequency(const aero::Reference& ref, double Cm_alpha, double q_Pa, double V_m_s, double Iy) {
  const double w_a = std::sqrt(std::max(0.0, -ref.area_m2 * q_Pa * ref.length_m * Cm_alpha / Iy));
  return ref.length_m * w_a / V_m_s;
}

}  // namespace capsule::windtunnel
