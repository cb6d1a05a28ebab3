// capsule pitch: the pitching motion along the entry, free and controlled (TR-651 sec. 6.3).
#include <cmath>
#include <filesystem>
#include <optional>

#include <fmt/core.h>

#include "capsule/aero/cases.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/aero/table.hpp"
#include "capsule/dynamics/pitch_scenario.hpp"
#include "capsule/common/atomic_file.hpp"
#include "capsule/common/error.hpp"
#include "capsule/studies/json.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "capsule/studies/flight_json.hpp"
#include "capsule/studies/flight_outputs.hpp"
#include "capsule/studies/pitch.hpp"

namespace capsule::cli {
namespace {

using namespace capsule::dynamics;
constexpr double km = 1e3;

using studies::number_or_null;

struct PitchArgs {
  std::string scenario = "gemini-xii";
  std::string model = "linear";
  std::string derivatives = "report";
  std::optional<double> damping_bracket_given;  // the report's -2 unless given
  double damping_bracket() const { return damping_bracket_given.value_or(-2.0); }
  std::optional<double> cm_alpha, cl_alpha, cmq_sum, cmq_sum_2VD, alpha_trim_deg;
  std::optional<double> diameter_m;
  std::string control = "none";
  double control_period_s = 0.01;
  double moment_arm_m = 0.0, isp_s = 0.0;
  double amplitude0_deg = 10.0;
  std::string tables;
  std::string afterbody = "newtonian";
  double ld = 0.19;
  double roll_start_s = 170.0, roll_rate_deg_s = 15.0;
  double ballistic_coefficient = 1.46045e-3;
  double mass_kg = aero::GeminiCase::mass_kg;
  std::optional<double> Iy;
  double entry_altitude_km = 90.0, end_altitude_km = 15.0;
  double inclination_deg = 30.0;
  std::string atmosphere = "us76";
  double output_interval_s = 0.02;
  double max_time_s = 3600.0;
  double fit_window_s = 80.0;
  std::string csv, plot;
  bool json = false;
};

// The flags' given derivatives (dynamics::given_derivatives applies them).
GivenDerivatives given_of(const PitchArgs& a) {
  GivenDerivatives g{a.damping_bracket_given, a.cm_alpha, a.cl_alpha, a.cmq_sum, a.cmq_sum_2VD, std::nullopt};
  if (a.alpha_trim_deg) g.alpha_trim_rad = *a.alpha_trim_deg * kDeg;
  return g;
}

void check_given(const PitchArgs& a) {
  if (int(a.cmq_sum.has_value()) + int(a.cmq_sum_2VD.has_value()) + int(a.damping_bracket_given.has_value()) > 1)
    throw UsageError("give one of --damping-bracket, --cmq-plus-cmalphadot and --cmq-plus-cmalphadot-2VD");
  auto finite = [](const std::optional<double>& x, const char* flag) {
    if (x && !std::isfinite(*x)) throw InputError(fmt::format("{}: must be finite, got {}", flag, *x));
  };
  finite(a.cm_alpha, "--cm-alpha");
  finite(a.cl_alpha, "--cl-alpha");
  finite(a.cmq_sum, "--cmq-plus-cmalphadot");
  finite(a.cmq_sum_2VD, "--cmq-plus-cmalphadot-2VD");
  if (a.alpha_trim_deg && !(std::isfinite(*a.alpha_trim_deg) && std::abs(*a.alpha_trim_deg) < 60))
    throw InputError(fmt::format("--alpha-trim-deg: must lie in (-60, 60), got {}", *a.alpha_trim_deg));
}

void run_pitch(const PitchArgs& a) {
  if (a.scenario != "gemini-xii") throw InputError("--scenario: unknown scenario '" + a.scenario + "' (known: gemini-xii)");
  if (a.model != "linear" && a.model != "nonlinear")
    throw UsageError("--model: expected linear or nonlinear, got '" + a.model + "'");
  if (a.derivatives != "report" && a.derivatives != "computed")
    throw UsageError("--derivatives: expected report or computed, got '" + a.derivatives + "'");
  const GivenDerivatives given = given_of(a);
  if (given.any() && (a.model == "nonlinear" || a.derivatives == "computed"))
    throw UsageError("--damping-bracket, --cm-alpha, --cl-alpha, --cmq-plus-cmalphadot(-2VD) and --alpha-trim-deg set the "
                     "linear model's given derivatives (not with --model nonlinear or --derivatives computed)");
  if (!(std::isfinite(a.amplitude0_deg) && std::abs(a.amplitude0_deg) <= 45))
    throw InputError(fmt::format("--amplitude0-deg: must lie in [-45, 45], got {}", a.amplitude0_deg));
  if (!(std::isfinite(a.ld) && std::abs(a.ld) <= 1))
    throw InputError(fmt::format("--ld: the lift-up phase's L/D must lie in [-1, 1], got {}", a.ld));
  if (!(std::isfinite(a.roll_start_s) && a.roll_start_s >= 0))
    throw InputError(fmt::format("--roll-start-s: must be >= 0, got {}", a.roll_start_s));
  if (!(std::isfinite(a.roll_rate_deg_s) && std::abs(a.roll_rate_deg_s) <= 360))
    throw InputError(fmt::format("--roll-rate-deg-s: must lie in [-360, 360], got {}", a.roll_rate_deg_s));
  if (!(std::isfinite(a.entry_altitude_km) && a.entry_altitude_km > 20 && a.entry_altitude_km <= 200))
    throw InputError(fmt::format("--entry-altitude-km: must lie in (20, 200] km, got {}", a.entry_altitude_km));
  if (!(std::isfinite(a.end_altitude_km) && a.end_altitude_km >= 0 && a.end_altitude_km < a.entry_altitude_km))
    throw InputError(fmt::format("--end-altitude-km: must lie in [0, entry altitude), got {}", a.end_altitude_km));
  if (!(std::isfinite(a.ballistic_coefficient) && a.ballistic_coefficient > 1e-5 && a.ballistic_coefficient < 1.0))
    throw InputError(fmt::format("--ballistic-coefficient: must lie in (1e-5, 1) m^2/kg, got {}", a.ballistic_coefficient));
  if (!(std::isfinite(a.fit_window_s) && a.fit_window_s > 0))
    throw InputError(fmt::format("--fit-window-s: must be positive, got {}", a.fit_window_s));
  if (!(std::isfinite(a.inclination_deg) && std::abs(a.inclination_deg) <= 180))
    throw InputError(fmt::format("--inclination-deg: must lie in [-180, 180], got {}", a.inclination_deg));
  for (const auto& [flag, file] : {std::pair{"--csv", a.csv}, std::pair{"--plot", a.plot}}) {
    if (file.empty()) continue;
    std::error_code ec;
    const std::filesystem::path p(file);
    if (p.has_parent_path() && !std::filesystem::is_directory(p.parent_path(), ec))
      throw InputError(std::string(flag) + ": the folder of '" + file + "' does not exist");
  }
  if (!a.plot.empty() && std::filesystem::path(a.plot).extension() != ".png")
    throw InputError("--plot: the figure is a PNG; give a file name ending in .png, got '" + a.plot + "'");

  PitchVehicle vehicle;
  vehicle.mass_kg = a.mass_kg;
  vehicle.Iy_kg_m2 = a.Iy ? *a.Iy : a.mass_kg * vehicle.ref_length_m * vehicle.ref_length_m;
  vehicle.validate();
  ControlLaw control = parse_control(a.control);
  control.period_s = a.control_period_s;
  control.moment_arm_m = a.moment_arm_m;
  control.isp_s = a.isp_s;
  PitchOptions opt;
  opt.output_interval_s = a.output_interval_s;
  opt.max_time_s = a.max_time_s;

  const bool need_tables = a.model == "nonlinear" || a.derivatives == "computed";
  studies::PitchTableSet lt;
  if (need_tables) {
    lt = studies::load_pitch_tables(a.tables.empty() ? std::nullopt : std::optional<std::string>(a.tables), a.afterbody);
    vehicle.ref_area_m2 = lt.tables->reference().area_m2;
    vehicle.ref_length_m = lt.tables->reference().length_m;
    if (!a.Iy) vehicle.Iy_kg_m2 = a.mass_kg * vehicle.ref_length_m * vehicle.ref_length_m;
  }

  // The D of NASA's rate convention, for the inputs and outputs in it: --diameter, else the damping
  // table's (or the in-process mesh's), else 2 c (the report's c is the maximum radius).
  if (a.diameter_m && !(std::isfinite(*a.diameter_m) && *a.diameter_m > 0))
    throw InputError(fmt::format("--diameter: must be a positive length in metres, got {}", *a.diameter_m));
  const studies::RateDiameter D =
      studies::pitch_rate_diameter(a.diameter_m, "--diameter", need_tables ? &lt : nullptr, vehicle.ref_length_m);
  const auto atm = make_atmosphere(a.atmosphere);
  if (!need_tables) check_given(a);
  GeminiXiiPitch sc;
  sc.vehicle = vehicle;
  sc.control = control;
  sc.options = opt;
  sc.nonlinear = a.model == "nonlinear";
  sc.tables = need_tables ? lt.tables.get() : nullptr;
  sc.statics = need_tables ? &lt.statics : nullptr;
  sc.given = given;
  sc.diameter_m = D.m;
  sc.atmosphere = atm.get();
  sc.inclination_rad = a.inclination_deg * kDeg;
  sc.entry_altitude_m = a.entry_altitude_km * km;
  sc.end_altitude_m = a.end_altitude_km * km;
  sc.ld = a.ld;
  sc.roll_start_s = a.roll_start_s;
  sc.roll_rate_rad_s = a.roll_rate_deg_s * kDeg;
  sc.ballistic_coefficient_m2_kg = a.ballistic_coefficient;
  sc.amplitude0_rad = a.amplitude0_deg * kDeg;
  const GeminiXiiPitchRun flown = fly_gemini_xii_pitch(sc);
  const PitchRun& run = flown.run;
  const double A0 = sc.amplitude0_rad;
  if (sc.nonlinear && !run.reached_end)
    throw InputError(fmt::format("--ld: the capsule does not come down to {:g} km within --max-time-s {:g} s",
                                 a.end_altitude_km, a.max_time_s));
  if (run.clamped_mach.any)
    fmt::print(stderr, "warning: --tables: Mach {:.3g} to {:.3g} lies outside the table's {:g} to {:g}; clamped\n",
               run.clamped_mach.min, run.clamped_mach.max, lt.tables->mach().front(), lt.tables->mach().back());
  if (run.clamped_damping_mach.any)
    fmt::print(stderr, "warning: --tables: Mach {:.3g} to {:.3g} lies outside the damping table's {:g} to {:g}; clamped\n",
               run.clamped_damping_mach.min, run.clamped_damping_mach.max, lt.tables->damping().rows().front().mach,
               lt.tables->damping().rows().back().mach);
  if (run.clamped_alpha_rad.any)
    fmt::print(stderr, "warning: --tables: alpha {:.3g} to {:.3g} deg lies outside the table's {:g} to {:g} deg; clamped\n",
               run.clamped_alpha_rad.min / kDeg, run.clamped_alpha_rad.max / kDeg, lt.tables->alpha_rad().front() / kDeg,
               lt.tables->alpha_rad().back() / kDeg);

  // ---- analysis ----
  const std::vector<double> fixed_times = {0, 100, 170, 280, 360};
  const PitchAnalysis an = analyse_pitch(run, A0, a.fit_window_s, fixed_times);
  const PitchSample* mq = &run.history[an.max_q_index];
  const auto& fit = an.fit;
  const studies::PitchJsonInputs echo{a.scenario,
                                      a.model,
                                      need_tables ? std::optional<std::string>(lt.source) : std::nullopt,
                                      control,
                                      vehicle,
                                      D.m,
                                      D.source,
                                      a.roll_rate_deg_s,
                                      a.ld,
                                      a.amplitude0_deg};
  const nlohmann::json j = studies::pitch_summary_json(echo, flown, an, fixed_times);
  const nlohmann::json& amp = j.at("alpha_amplitude_deg");

  const std::string title = fmt::format("Gemini XII pitch motion, {} model, {} derivatives, control {}", a.model,
                                        need_tables ? "tabulated" : "report", to_string(control));
  if (!a.plot.empty()) studies::draw_pitch_figure(a.plot, run, an.envelope, an.slowly_varying, title);
  if (!a.csv.empty()) capsule::write_file_atomically(a.csv, pitch_history_csv(run));
  if (a.json) {
    print_json(j);
    return;
  }
  fmt::print("{}\n", title);
  fmt::print("  from {:g} km to {:.1f} km in {:.1f} s; released {:g} deg off trim\n", a.entry_altitude_km,
             run.final.altitude_m / km, run.final.time_s, a.amplitude0_deg);
  fmt::print("  max q {:.0f} Pa at {:.1f} s ({:.2f} km, M {:.2f}): omega_n {:.4f} rad/s, zeta {:.4g}\n",
             mq->dynamic_pressure_Pa, mq->time_s, mq->altitude_m / km, mq->mach, mq->omega_n_rad_s, mq->zeta);
  fmt::print("  amplitude (deg):");
  for (double t : fixed_times)
    if (!amp.at(fmt::format("{:g}", t)).is_null()) fmt::print(" {:g} s {:.2f};", t, amp.at(fmt::format("{:g}", t)).get<double>());
  fmt::print("\n");
  if (fit)
    fmt::print("  after max q: omega_n {:.4f} {:+.5f} t rad/s, equivalent zeta (6.24) {:.4g}; {}\n", fit->omega_rad_s,
               fit->slope_rad_s2, fit->zeta_eq, an.divergent ? "the amplitude grows (divergent)" : "the amplitude decays");
  if (control.kind == ControlLaw::Kind::pd)
    fmt::print("  control: angular impulse {:.1f} N m s (continuous torque)\n", run.thruster_angular_impulse_Nms);
  else if (control.kind != ControlLaw::Kind::none)
    fmt::print("  thrusters: on {:.2f} s, angular impulse {:.1f} N m s{}\n", run.thruster_on_time_s,
               run.thruster_angular_impulse_Nms,
               run.propellant_kg ? fmt::format(", propellant {:.3f} kg", *run.propellant_kg) : std::string());
}

}  // namespace

void add_pitch_command(CLI::App& app) {
  auto pa = std::make_shared<PitchArgs>();
  CLI::App* p = app.add_subcommand("pitch", "the pitching motion along the entry, free and controlled (TR-651 sec. 6.3)");
  add_threads_option(*p);
  p->add_option("--scenario", pa->scenario, "gemini-xii")->capture_default_str();
  p->add_option("--model", pa->model, "linear (6.7)-(6.9) about trim | nonlinear (point mass + (6.3), tables)")
      ->capture_default_str();
  p->add_option("--derivatives", pa->derivatives,
                "report (C_m_alpha -0.2, C_L_alpha -1.4, bracket -2; or as given) | computed (from the tables)")
      ->capture_default_str();
  p->add_option("--damping-bracket", pa->damping_bracket_given,
                "the report's damping bracket (2 zeta omega_n = -(S q/(m V)) x bracket; report: -2)");
  p->add_option("--cm-alpha", pa->cm_alpha, "linear model: C_m_alpha, per rad (report: -0.2)");
  p->add_option("--cl-alpha", pa->cl_alpha, "linear model: C_L_alpha, per rad (report: -1.4)");
  p->add_option("--cmq-plus-cmalphadot", pa->cmq_sum, "linear model: C_mq + C_malphadot, c/V (report's damping: -3.4)");
  p->add_option("--cmq-plus-cmalphadot-2VD", pa->cmq_sum_2VD,
                "linear model: C_mq + C_malphadot in NASA's convention (rates q D/(2V), moments S D), with --diameter");
  p->add_option("--diameter", pa->diameter_m,
                "D of NASA's rate convention, m (default: the damping table's, the in-process mesh's, else 2 c)");
  p->add_option("--alpha-trim-deg", pa->alpha_trim_deg, "linear model: the trim the motion is about, deg (report: 13)");
  p->add_option("--control", pa->control, "none | pd:K0:K1 (N m/rad, N m s/rad) | rate-deadband:DEG_S:TORQUE_NM")
      ->capture_default_str();
  p->add_option("--control-period-s", pa->control_period_s, "rate-deadband: the rate gyro's sampling period, s")
      ->capture_default_str();
  p->add_option("--moment-arm-m", pa->moment_arm_m, "thrusters' moment arm, m (with --isp-s: propellant mass)");
  p->add_option("--isp-s", pa->isp_s, "thrusters' specific impulse, s");
  p->add_option("--amplitude0-deg", pa->amplitude0_deg, "initial offset from trim at the entry, deg (flight: about 10)")
      ->capture_default_str();
  p->add_option("--tables", pa->tables, "folder with aero_table.csv (capsule aero --table) and damping_table.csv "
                                        "(capsule derivs --damping-table); default: built from the gemini preset");
  p->add_option("--afterbody", pa->afterbody, "afterbody model of the in-process damping table")->capture_default_str();
  p->add_option("--ld", pa->ld, "vertical L/D of the lift-up phase (Gemini XII: 0.19)")->capture_default_str();
  p->add_option("--roll-start-s", pa->roll_start_s, "the capsule starts rolling (mean L/D 0), s")->capture_default_str();
  p->add_option("--roll-rate-deg-s", pa->roll_rate_deg_s, "roll rate, deg/s (0: hold 90 deg bank instead)")
      ->capture_default_str();
  p->add_option("--ballistic-coefficient", pa->ballistic_coefficient, "B of the report's trajectory, m^2/kg")
      ->capture_default_str();
  p->add_option("--mass-kg", pa->mass_kg, "mass, kg")->capture_default_str();
  p->add_option("--Iy", pa->Iy, "pitch moment of inertia, kg m^2 (default m c^2 = 2845)");
  p->add_option("--entry-altitude-km", pa->entry_altitude_km, "start (t = 0), km")->capture_default_str();
  p->add_option("--end-altitude-km", pa->end_altitude_km, "end (drogue), km")->capture_default_str();
  p->add_option("--inclination-deg", pa->inclination_deg, "orbit inclination, deg")->capture_default_str();
  p->add_option("--atmosphere", pa->atmosphere, "us76 | exponential")->capture_default_str();
  p->add_option("--output-interval-s", pa->output_interval_s, "history sampling, s")->capture_default_str();
  p->add_option("--max-time-s", pa->max_time_s, "duration limit of the nonlinear run, s")->capture_default_str();
  p->add_option("--fit-window-s", pa->fit_window_s, "omega_n fit after max q for (6.24), s (report: 280-360 s)")
      ->capture_default_str();
  p->add_option("--csv", pa->csv, "write the time history as CSV");
  p->add_option("--plot", pa->plot, "draw alpha with its envelope, q and the thrusters (PNG)");
  p->add_flag("--json", pa->json, "one JSON object on stdout");
  p->callback([pa] { run_pitch(*pa); });
}

}  // namespace capsule::cli
