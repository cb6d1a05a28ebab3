// capsule tunnel free|forced
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include <fmt/core.h>

#include "capsule/aero/cases.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/units.hpp"
#include "capsule/aero/calibration.hpp"
#include "capsule/common/atomic_file.hpp"
#include "capsule/common/error.hpp"
#include "capsule/studies/stability_json.hpp"
#include "capsule/windtunnel/campaign.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "plot.hpp"

namespace capsule::cli {
namespace {

namespace wt = capsule::windtunnel;

struct TunnelArgs {
  std::string method;
  AeroOptions in;
  double q_Pa = 0.0;
  double T0_K = 500.0;
  std::optional<double> T_K;
  double scale = 0.1;
  double spring = 0.0, damping = 0.0;
  std::optional<double> inertia;
  std::optional<double> model_mass_kg;
  std::optional<double> alpha_deg;
  std::string amplitude_deg = "2";
  std::optional<double> frequency_hz;
  std::optional<double> sample_rate_hz;
  double noise_deg = 0.0;
  unsigned seed = 1;
  int runs = 1;
  int cycles = 20;
  std::string afterbody = "newtonian";
  double vbar_ratio = 1.0;
  double flight_q_Pa = studies::TunnelFlight{}.q_Pa, flight_V_mps = studies::TunnelFlight{}.V_mps,
         flight_Iy = studies::TunnelFlight{}.Iy_kg_m2;
  std::optional<int> check_tables;
  std::string csv, plot;
  bool json = false;
};

void run_tunnel(const TunnelArgs& a) {
  if (a.method != "free" && a.method != "forced") throw UsageError("tunnel: the method is 'free' or 'forced'");
  aero::AeroCase c = a.in.aero_case();
  if (!(std::isfinite(a.scale) && a.scale > 0 && a.scale <= 1))
    throw InputError(fmt::format("--scale: the model scale F must lie in (0, 1], got {}", a.scale));
  if (!(a.runs >= 1 && a.runs <= 1000)) throw InputError("--runs: must lie in [1, 1000]");
  const wt::TestSection s = wt::test_section(c.flow, a.q_Pa, a.T0_K, a.T_K);

  // The model at full scale (coefficients do not depend on scale); lengths scale at the edge.
  const geometry::Mesh mesh = a.in.mesh();
  const aero::AfterbodyModel model = aero::parse_afterbody_model(a.afterbody);
  const aero::SplitBody body(mesh, a.in.shadow_options());
  double alpha_m = 0.0;
  if (a.alpha_deg) {
    alpha_m = *a.alpha_deg * kDeg;
  } else {
    const auto t = aero::find_model_trim(body, c.flow, model, c.ref);
    if (!t) throw InputError("--alpha-deg: no stable trim to hold the model at; give the mean attitude");
    alpha_m = t->alpha_rad;
  }
  const std::vector<double> amplitudes = parse_angle_list_deg(a.amplitude_deg, "--amplitude-deg", 30.0);
  for (auto [v, flag] : {std::pair{a.flight_q_Pa, "--flight-q-Pa"}, std::pair{a.flight_V_mps, "--flight-V-mps"},
                         std::pair{a.flight_Iy, "--flight-Iy"}})
    if (!(std::isfinite(v) && v > 0)) throw InputError(fmt::format("{}: must be a positive number, got {}", flag, v));
  const wt::ModelScale ms{c.ref.area_m2 * a.scale * a.scale, c.ref.length_m * a.scale};

  wt::Mount mount{a.spring, a.damping, 0.0};
  if (a.inertia) {
    mount.inertia_kg_m2 = *a.inertia;
  } else {
    // A uniform solid of the scaled mesh: mass 2178 kg F^3 unless given, about the scaled CG.
    mount.inertia_kg_m2 = studies::default_model_inertia_kg_m2(mesh, a.scale, a.model_mass_kg, c.ref.point_B);
  }
  mount.validate();

  if (a.frequency_hz && !(std::isfinite(*a.frequency_hz) && *a.frequency_hz > 0))
    throw InputError("--frequency-hz: must be positive");
  if (!(std::isfinite(a.noise_deg) && a.noise_deg >= 0)) throw InputError("--noise-deg: must be zero or positive");
  wt::CampaignSpec campaign;
  campaign.method = a.method == "free" ? wt::Method::free : wt::Method::forced;
  campaign.alpha_neutral_rad = alpha_m;
  campaign.amplitudes_rad = amplitudes;
  campaign.runs = a.runs;
  campaign.seed = a.seed;
  campaign.run.noise_rad = a.noise_deg * kDeg;
  campaign.run.cycles = a.cycles;
  if (a.sample_rate_hz && !(std::isfinite(*a.sample_rate_hz) && *a.sample_rate_hz > 0))
    throw InputError("sample_rate_hz", "must be a positive rate in Hz (leave it out for 100 samples per period), got " +
                                           number_text(*a.sample_rate_hz));
  if (a.sample_rate_hz) campaign.run.sample_rate_hz = *a.sample_rate_hz;
  if (a.frequency_hz) campaign.run.forcing_omega_rad_s = 2 * kPi * *a.frequency_hz;
  campaign.scale = a.scale;
  campaign.vbar_ratio = a.vbar_ratio;
  if (a.check_tables && *a.check_tables < 1)
    throw InputError("check_tables", "must be at least 1 point (leave it out for no check), got " + std::to_string(*a.check_tables));
  campaign.check_points = a.check_tables.value_or(0);
  const wt::CampaignResult cr = wt::run_campaign(body, c, model, s, ms, mount, campaign);
  const double theta_s = cr.theta_static_rad;
  const auto& first_free = cr.first_free;
  const auto& first_forced = cr.first_forced;

  const nlohmann::json sweep = studies::tunnel_sweep_json(cr, campaign.method, a.runs);
  const nlohmann::json j = studies::tunnel_json(campaign, cr, model, s, mount, c.ref,
                                                studies::TunnelFlight{a.flight_q_Pa, a.flight_V_mps, a.flight_Iy});

  // The wind-on record of the first run: CSV and plot.
  const wt::Record& theta = first_free ? first_free->theta_on : first_forced->theta_on;
  if (!a.csv.empty()) {
    std::ostringstream out;
    out.precision(10);
    out << (first_forced ? "t_s,theta_deg,torque_Nm\n" : "t_s,theta_deg\n");
    for (std::size_t i = 0; i < theta.values.size(); ++i) {
      out << theta.t0_s + static_cast<double>(i) * theta.dt_s << ',' << theta.values[i] / kDeg;
      if (first_forced) out << ',' << first_forced->torque_on.values[i];
      out << '\n';
    }
    capsule::write_file_atomically(a.csv, out.str());
  }
  if (!a.plot.empty()) {
    PlotData d{"r", {}};
    std::string script;
    if (first_free) {
      const wt::FreeFit& f = first_free->wind_on;
      for (std::size_t i = 0; i < theta.values.size(); ++i) {
        const double t = static_cast<double>(i) * theta.dt_s;
        const double env = f.amplitude * std::exp(f.mu_1_s * t);
        d.rows.push_back({t, theta.values[i] / kDeg, (f.offset + env) / kDeg, (f.offset - env) / kDeg});
      }
      script = fmt::format(
          "set title 'free oscillation, wind on: omega {:.3f} rad/s, mu {:.4f} 1/s'\nset xlabel 't (s)'\n"
          "set ylabel 'theta (deg)'\nset grid\nplot $r using 1:2 with lines title 'theta', $r using 1:3 with lines dt 2 "
          "lw 2 title 'fitted envelope', $r using 1:4 with lines dt 2 lw 2 notitle",
          f.omega_rad_s, f.mu_1_s);
    } else {
      const std::size_t n = theta.values.size(), from = n > 2000 ? n - 2000 : 0;
      for (std::size_t i = from; i < n; ++i)
        d.rows.push_back({static_cast<double>(i) * theta.dt_s, theta.values[i] / kDeg, first_forced->torque_on.values[i]});
      script = fmt::format(
          "set title 'forced oscillation, steady state: {:.3f} Hz, phase {:.2f} deg'\nset xlabel 't (s)'\n"
          "set ylabel 'theta (deg)'\nset y2label 'torque (N m)'\nset y2tics\nset grid\nplot $r using 1:2 with lines "
          "lw 2 title 'theta', $r using 1:3 axes x1y2 with lines dt 2 title 'torque'",
          first_forced->omega_rad_s / (2 * kPi), first_forced->phase_deg);
    }
    render_gnuplot_png(a.plot, {d}, script, 1100, 600);
  }
  if (a.json) {
    print_json(j);
    return;
  }
  fmt::print("{} oscillation, {} at alpha {:.3f} deg, scale {}, M {} q {} Pa (V {:.1f} m/s, Re/m {:.3g})\n", a.method,
             a.in.body_name(), alpha_m / kDeg, a.scale, s.mach, s.q_Pa, s.V_m_s, s.reynolds_per_m);
  fmt::print("  mount: K {} N m/rad, C {} N m s/rad, I {:.6g} kg m^2; afterbody {}, lag {:.3g} s\n", mount.spring_Nm_rad,
             mount.damping_Nms_rad, mount.inertia_kg_m2, aero::to_string(model), cr.delay_s);
  for (const auto& r : sweep)
    fmt::print("  amplitude {:.2f} deg: k {:.4g}, C_m_alpha - k^2 C_m_qdot {:.5f}, C_mq + C_malphadot {:.5f} (c/V){}\n",
               r["amplitude_deg"].get<double>(), r["k"].get<double>(), r["Cm_alpha_minus_k2_Cmqdot"].get<double>(),
               r["Cmq_plus_Cmalphadot_cV"].get<double>(),
               a.runs > 1 ? fmt::format(" +- {:.5f}, +- {:.5f} over {} runs", r["Cm_alpha_minus_k2_Cmqdot_std_error"].get<double>(),
                                        r["Cmq_plus_Cmalphadot_cV_std_error"].get<double>(), a.runs)
                          : std::string());
  fmt::print("  the model's own linearisation at {:.3f} deg: C_m_alpha {:.5f}, C_mq + C_malphadot {:.5f}\n",
             (alpha_m + theta_s) / kDeg, cr.Cm_alpha, cr.Cmq_plus_Cmalphadot_cV);
  if (j.contains("table_check"))
    fmt::print("  tables against the panel model at {} points: front C_m within {:.2e} (range {:.3g}), afterbody C_m within "
               "{:.2e} (range {:.3g})\n",
               a.check_tables.value_or(0), j["table_check"]["max_front_Cm_error"].get<double>(),
               j["table_check"]["front_Cm_range"].get<double>(), j["table_check"]["max_afterbody_Cm_error"].get<double>(),
               j["table_check"]["afterbody_Cm_range"].get<double>());
  fmt::print("  similarity: k tunnel {:.4g}, k flight {:.4g} (q {} Pa, V {} m/s, I {} kg m^2)\n", j["k"].get<double>(),
             j["similarity"]["k_flight"].get<double>(), a.flight_q_Pa, a.flight_V_mps, a.flight_Iy);
}

}  // namespace

void add_tunnel_command(CLI::App& app) {
  const auto [t, ta] = add_command(
      app, "tunnel", "the virtual wind tunnel: free- and forced-oscillation tests (TR-651 sec. 6.4)", run_tunnel);
  t->add_option("method", ta->method, "free | forced")->required();
  ta->in.reference_required = true;
  ta->in.add_to(*t);
  t->add_option("--q-Pa", ta->q_Pa, "test-section dynamic pressure, Pa")->required();
  t->add_option("--T0-K", ta->T0_K, "stagnation temperature, K")->capture_default_str();
  t->add_option("--T-K", ta->T_K, "static temperature instead of --T0-K, K");
  t->add_option("--scale", ta->scale, "model scale F (lengths x F, areas x F^2)")->capture_default_str();
  t->add_option("--spring", ta->spring, "sting spring constant K_y, N m/rad")->required();
  t->add_option("--damping", ta->damping, "mechanical damping C_y, N m s/rad")->required();
  t->add_option("--inertia", ta->inertia, "model pitch inertia I_y about the pivot, kg m^2 (default: a uniform solid)");
  t->add_option("--model-mass-kg", ta->model_mass_kg, "model mass for the default inertia, kg (default 2178 F^3)");
  t->add_option("--alpha-deg", ta->alpha_deg, "mean attitude, deg (default: the trim under --afterbody)");
  t->add_option("--amplitude-deg", ta->amplitude_deg, "release (free) or target (forced) amplitude, deg; a list sweeps")
      ->capture_default_str();
  t->add_option("--frequency-hz", ta->frequency_hz, "forcing frequency, Hz (default: the wind-on resonance)");
  t->add_option("--sample-rate-hz", ta->sample_rate_hz, "sampling rate, Hz (default: 100 samples per period)");
  t->add_option("--noise-deg", ta->noise_deg, "sensor noise, deg (std)")->capture_default_str();
  t->add_option("--seed", ta->seed, "noise seed")->capture_default_str();
  t->add_option("--runs", ta->runs, "repeated runs (mean and standard error)")->capture_default_str();
  t->add_option("--cycles", ta->cycles, "recorded cycles")->capture_default_str();
  t->add_option("--afterbody", ta->afterbody, "newtonian | reattachment[:...] | table:FILE")->capture_default_str();
  t->add_option("--vbar-ratio", ta->vbar_ratio, "V_bar / V of the convective lag")->capture_default_str();
  t->add_option("--flight-q-Pa", ta->flight_q_Pa, "flight condition for similarity: q, Pa")->capture_default_str();
  t->add_option("--flight-V-mps", ta->flight_V_mps, "flight condition for similarity: V, m/s")->capture_default_str();
  t->add_option("--flight-Iy", ta->flight_Iy, "flight condition for similarity: I_y, kg m^2")->capture_default_str();
  t->add_option("--check-tables", ta->check_tables, "direct mode: compare the tables with the panel model at N random points");
  t->add_option("--csv", ta->csv, "write the wind-on record (t, theta, torque) as CSV");
  t->add_option("--plot", ta->plot, "theta(t) with the fitted envelope (free) or the steady torque and response (forced), PNG");
  add_json_flag(*t, ta->json);
}

}  // namespace capsule::cli
