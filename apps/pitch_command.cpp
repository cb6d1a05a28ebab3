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

// The flags: most are the scenario's own fields (studies::fly_pitch's names), read into it directly.
struct PitchArgs {
  studies::PitchScenario s;
  std::string tables;
  EntryAltitudes altitudes;
  std::string csv, plot;
  bool json = false;
};

// The scenario of the flags: the altitudes in km, no --tables the gemini preset built in process.
studies::PitchScenario scenario_of(const PitchArgs& a) {
  studies::PitchScenario s = a.s;
  s.diameter_source = "--diameter";
  if (!a.tables.empty()) s.tables = a.tables;
  a.altitudes.set_on(s);
  s.value_text = [](double x) { return fmt::format("{}", x); };
  return s;
}

// The scenario's errors as the flags' (UsageError, exit 2, for the names and combinations of the
// flags; InputError, exit 3, for their values).
[[noreturn]] void throw_as_flags(const studies::PitchInputError& e, const PitchArgs& a) {
  const std::string& f = e.field();
  if (f == "model") throw UsageError("--model: " + e.message());
  if (f == "derivatives" && a.s.derivatives != "report" && a.s.derivatives != "computed")
    throw UsageError("--derivatives: " + e.message());
  if (f == "derivatives")
    throw UsageError("--damping-bracket, --cm-alpha, --cl-alpha, --cmq-plus-cmalphadot(-2VD) and --alpha-trim-deg set the "
                     "linear model's given derivatives (not with --model nonlinear or --derivatives computed)");
  if (f == "damping_bracket")
    throw UsageError("give one of --damping-bracket, --cmq-plus-cmalphadot and --cmq-plus-cmalphadot-2VD");
  if (f == "ld" && e.message().rfind("the capsule does not come down", 0) == 0)
    throw InputError(fmt::format("--ld: the capsule does not come down to {:g} km within --max-time-s {:g} s",
                                 a.altitudes.end_km, a.s.options.max_time_s));
  if (f == "ballistic_coefficient_m2_kg") throw InputError("--ballistic-coefficient: " + e.message());
  if (f == "diameter_m") throw InputError("--diameter: " + e.message());
  throw InputError(field_as_flag(f) + ": " + e.message());  // --scenario, --amplitude0-deg, --ld, ...
}

void check_output_files(const PitchArgs& a) {
  for (const auto& [flag, file] : {std::pair{"--csv", a.csv}, std::pair{"--plot", a.plot}}) {
    if (file.empty()) continue;
    std::error_code ec;
    const std::filesystem::path p(file);
    if (p.has_parent_path() && !std::filesystem::is_directory(p.parent_path(), ec))
      throw InputError(std::string(flag) + ": the folder of '" + file + "' does not exist");
  }
  if (!a.plot.empty() && std::filesystem::path(a.plot).extension() != ".png")
    throw InputError("--plot: the figure is a PNG; give a file name ending in .png, got '" + a.plot + "'");
}

void run_pitch(const PitchArgs& a) {
  const studies::PitchScenario s = scenario_of(a);
  studies::PitchRun flown;
  try {
    s.validate();  // the values first, then the output files, then the run (fly_pitch's own checks)
    check_output_files(a);
    flown = studies::fly_pitch(s);
  } catch (const studies::PitchInputError& e) {
    throw_as_flags(e, a);
  }
  for (const std::string& c : flown.clamps) fmt::print(stderr, "warning: --tables: {}; clamped\n", c);
  const PitchRun& run = flown.run;
  const PitchAnalysis& an = flown.analysis;
  const ControlLaw& control = flown.control;
  const PitchSample* mq = &run.history[an.max_q_index];
  const auto& fit = an.fit;
  const nlohmann::json& j = flown.json;
  const nlohmann::json& amp = j.at("alpha_amplitude_deg");

  const std::string title = fmt::format("Gemini XII pitch motion, {} model, {} derivatives, control {}", a.s.model,
                                        flown.tabulated ? "tabulated" : "report", to_string(control));
  if (!a.plot.empty()) studies::draw_pitch_figure(a.plot, run, an.envelope, an.slowly_varying, title);
  if (!a.csv.empty()) capsule::write_file_atomically(a.csv, pitch_history_csv(run));
  if (a.json) {
    print_json(j);
    return;
  }
  fmt::print("{}\n", title);
  fmt::print("  from {:g} km to {:.1f} km in {:.1f} s; released {:g} deg off trim\n", a.altitudes.entry_km,
             run.final.altitude_m / km, run.final.time_s, a.s.amplitude0_deg);
  fmt::print("  max q {:.0f} Pa at {:.1f} s ({:.2f} km, M {:.2f}): omega_n {:.4f} rad/s, zeta {:.4g}\n",
             mq->dynamic_pressure_Pa, mq->time_s, mq->altitude_m / km, mq->mach, mq->omega_n_rad_s, mq->zeta);
  fmt::print("  amplitude (deg):");
  for (double t : flown.fixed_times_s)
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
  const auto [p, pa] = add_command(
      app, "pitch", "the pitching motion along the entry, free and controlled (TR-651 sec. 6.3)", run_pitch);
  add_threads_option(*p);
  p->add_option("--scenario", pa->s.scenario, "gemini-xii")->capture_default_str();
  p->add_option("--model", pa->s.model, "linear (6.7)-(6.9) about trim | nonlinear (point mass + (6.3), tables)")
      ->capture_default_str();
  p->add_option("--derivatives", pa->s.derivatives,
                "report (C_m_alpha -0.2, C_L_alpha -1.4, bracket -2; or as given) | computed (from the tables)")
      ->capture_default_str();
  p->add_option("--damping-bracket", pa->s.damping_bracket,
                "the report's damping bracket (2 zeta omega_n = -(S q/(m V)) x bracket; report: -2)");
  p->add_option("--cm-alpha", pa->s.cm_alpha, "linear model: C_m_alpha, per rad (report: -0.2)");
  p->add_option("--cl-alpha", pa->s.cl_alpha, "linear model: C_L_alpha, per rad (report: -1.4)");
  p->add_option("--cmq-plus-cmalphadot", pa->s.cmq_sum,
                "linear model: C_mq + C_malphadot, c/V (report's damping: -3.4)");
  p->add_option("--cmq-plus-cmalphadot-2VD", pa->s.cmq_sum_2VD,
                "linear model: C_mq + C_malphadot in NASA's convention (rates q D/(2V), moments S D), with --diameter");
  p->add_option("--diameter", pa->s.diameter_m,
                "D of NASA's rate convention, m (default: the damping table's, the in-process mesh's, else 2 c)");
  p->add_option("--alpha-trim-deg", pa->s.alpha_trim_deg,
                "linear model: the trim the motion is about, deg (report: 13)");
  p->add_option("--control", pa->s.control, "none | pd:K0:K1 (N m/rad, N m s/rad) | rate-deadband:DEG_S:TORQUE_NM")
      ->capture_default_str();
  p->add_option("--control-period-s", pa->s.control_period_s, "rate-deadband: the rate gyro's sampling period, s")
      ->capture_default_str();
  p->add_option("--moment-arm-m", pa->s.moment_arm_m, "thrusters' moment arm, m (with --isp-s: propellant mass)");
  p->add_option("--isp-s", pa->s.isp_s, "thrusters' specific impulse, s");
  p->add_option("--amplitude0-deg", pa->s.amplitude0_deg,
                "initial offset from trim at the entry, deg (flight: about 10)")
      ->capture_default_str();
  p->add_option("--tables", pa->tables, "folder with aero_table.csv (capsule aero --table) and damping_table.csv "
                                        "(capsule derivs --damping-table); default: built from the gemini preset");
  p->add_option("--afterbody", pa->s.afterbody, "afterbody model of the in-process damping table")
      ->capture_default_str();
  p->add_option("--ld", pa->s.ld, "vertical L/D of the lift-up phase (Gemini XII: 0.19)")->capture_default_str();
  p->add_option("--roll-start-s", pa->s.roll_start_s, "the capsule starts rolling (mean L/D 0), s")
      ->capture_default_str();
  p->add_option("--roll-rate-deg-s", pa->s.roll_rate_deg_s, "roll rate, deg/s (0: hold 90 deg bank instead)")
      ->capture_default_str();
  p->add_option("--ballistic-coefficient", pa->s.ballistic_coefficient_m2_kg, "B of the report's trajectory, m^2/kg")
      ->capture_default_str();
  p->add_option("--mass-kg", pa->s.mass_kg, "mass, kg")->capture_default_str();
  p->add_option("--Iy", pa->s.Iy_kg_m2, "pitch moment of inertia, kg m^2 (default m c^2 = 2845)");
  pa->altitudes.add_to(*p, "start (t = 0), km", "end (drogue), km");
  p->add_option("--inclination-deg", pa->s.inclination_deg, "orbit inclination, deg")->capture_default_str();
  p->add_option("--atmosphere", pa->s.atmosphere, "us76 | exponential")->capture_default_str();
  p->add_option("--output-interval-s", pa->s.options.output_interval_s, "history sampling, s")->capture_default_str();
  p->add_option("--max-time-s", pa->s.options.max_time_s, "duration limit of the nonlinear run, s")
      ->capture_default_str();
  p->add_option("--fit-window-s", pa->s.fit_window_s, "omega_n fit after max q for (6.24), s (report: 280-360 s)")
      ->capture_default_str();
  p->add_option("--csv", pa->csv, "write the time history as CSV");
  p->add_option("--plot", pa->plot, "draw alpha with its envelope, q and the thrusters (PNG)");
  add_json_flag(*p, pa->json);
}

}  // namespace capsule::cli
