// The pitch run of `capsule pitch` and capsule.flight.pitch: its tables, its rate diameter and
// its flow (TR-651 sec. 6.3).
#include "capsule/studies/pitch.hpp"

#include <cmath>
#include <filesystem>
#include <utility>
#include <vector>

#include <fmt/core.h>

#include "capsule/aero/afterbody.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/damping.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/dynamics/pitch_scenario.hpp"
#include "capsule/dynamics/atmosphere.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/studies/flight_json.hpp"

namespace capsule::studies {

PitchTableSet load_pitch_tables(const std::optional<std::string>& folder, const std::string& afterbody) {
  PitchTableSet t;
  if (folder) {
    const std::filesystem::path dir(*folder);
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw InputError("tables", "'" + *folder + "' is not a folder");
    const auto st = dir / "aero_table.csv", dm = dir / "damping_table.csv";
    if (!std::filesystem::exists(st, ec))
      throw InputError("tables", "no " + st.string() + " (write it with `capsule aero ... --table`)");
    if (!std::filesystem::exists(dm, ec))
      throw InputError("tables", "no " + dm.string() + " (write it with `capsule derivs ... --damping-table`)");
    t.statics = aero::AeroTable::read(st);
    const aero::DampingTable damping = aero::DampingTable::read(dm);
    if (damping.diameter_m) t.diameter = RateDiameter{*damping.diameter_m, "damping table: " + damping.diameter_source};
    t.tables = std::make_unique<dynamics::PitchTables>(t.statics, damping);
    t.source = *folder;
    return t;
  }
  // The gemini preset: the Newtonian table over the Mach numbers of the entry, the damping of the
  // separated-flow model at each Mach's trim. The case as `--shape gemini --case gemini --mach 20`.
  const geometry::Mesh mesh = geometry::generate_shape("gemini");
  aero::AeroCase c = aero::case_preset("gemini");
  c.flow.mach = 20.0;
  c.flow.validate();
  c.ref.validate();
  c.model = aero::PressureModel::uniform(aero::parse_leeward_law("zero"));
  t.diameter = rate_diameter(std::nullopt, mesh, "");
  const aero::ShadowOptions shadow = aero::parse_shadow_options("centroid");
  const aero::NewtonianSolver solver(mesh, shadow);
  std::vector<double> alpha;
  for (int d = -10; d <= 45; ++d) alpha.push_back(d * kDeg);
  const aero::AfterbodyModel model = aero::parse_afterbody_model(afterbody);
  const aero::SplitBody body(mesh, shadow);
  dynamics::BuiltPitchTables built = dynamics::build_pitch_tables(solver, body, c, model, {1.5, 2, 3, 5, 10, 20, 30}, alpha);
  t.statics = std::move(built.statics);
  t.tables = std::move(built.tables);
  t.source = "gemini preset (Newtonian statics, damping with afterbody " + aero::to_string(model) + ")";
  return t;
}

RateDiameter pitch_rate_diameter(const std::optional<double>& given_m, const std::string& given_source,
                                 const PitchTableSet* tables, double ref_length_m) {
  if (given_m) return {*given_m, given_source};
  if (tables && tables->diameter) return *tables->diameter;
  return {2 * ref_length_m, "2 x ref_length_m (the report's c is the maximum radius)"};
}

namespace {

using dynamics::GivenDerivatives;

void check_range(const PitchScenario& s, double x, bool ok, const char* field, const std::string& what) {
  if (!(std::isfinite(x) && ok)) throw PitchInputError(field, what + ", got " + s.value_text(x));
}

// The linear model's given derivatives, without tables: one damping input, finite values, the trim.
void check_given(const PitchScenario& s) {
  if (int(s.cmq_sum.has_value()) + int(s.cmq_sum_2VD.has_value()) + int(s.damping_bracket.has_value()) > 1)
    throw PitchInputError("damping_bracket", "give one of damping_bracket, cmq_plus_cmalphadot and cmq_plus_cmalphadot_2VD");
  for (const auto& [x, f] : {std::pair{s.cm_alpha, "cm_alpha"}, std::pair{s.cl_alpha, "cl_alpha"},
                             std::pair{s.cmq_sum, "cmq_plus_cmalphadot"}, std::pair{s.cmq_sum_2VD, "cmq_plus_cmalphadot_2VD"}})
    if (x && !std::isfinite(*x)) throw PitchInputError(f, "must be finite, got " + s.value_text(*x));
  if (s.alpha_trim_deg)
    check_range(s, *s.alpha_trim_deg, std::abs(*s.alpha_trim_deg) < 60, "alpha_trim_deg", "must lie in (-60, 60)");
}

GivenDerivatives given_of(const PitchScenario& s) {
  GivenDerivatives g{s.damping_bracket, s.cm_alpha, s.cl_alpha, s.cmq_sum, s.cmq_sum_2VD, std::nullopt};
  if (s.alpha_trim_deg) g.alpha_trim_rad = *s.alpha_trim_deg * kDeg;
  return g;
}

}  // namespace

void PitchScenario::validate() const {
  const PitchScenario& s = *this;
  if (scenario != "gemini-xii") throw PitchInputError("scenario", "unknown scenario '" + scenario + "' (known: gemini-xii)");
  if (model != "linear" && model != "nonlinear")
    throw PitchInputError("model", "expected linear or nonlinear, got '" + model + "'");
  if (derivatives != "report" && derivatives != "computed")
    throw PitchInputError("derivatives", "expected report or computed, got '" + derivatives + "'");
  if (given_of(s).any() && tabulated())
    throw PitchInputError("derivatives", "damping_bracket, cm_alpha, cl_alpha, cmq_plus_cmalphadot(_2VD) and alpha_trim_deg "
                                         "set the linear model's given derivatives (not with model='nonlinear' or "
                                         "derivatives='computed')");
  check_range(s, amplitude0_deg, std::abs(amplitude0_deg) <= 45, "amplitude0_deg", "must lie in [-45, 45]");
  check_range(s, ld, std::abs(ld) <= 1, "ld", "the lift-up phase's L/D must lie in [-1, 1]");
  check_range(s, roll_start_s, roll_start_s >= 0, "roll_start_s", "must be >= 0");
  check_range(s, roll_rate_deg_s, std::abs(roll_rate_deg_s) <= 360, "roll_rate_deg_s", "must lie in [-360, 360]");
  if (entry_altitude_km_given && end_altitude_km_given) {
    const double H_i = *entry_altitude_km_given, H_end = *end_altitude_km_given;
    check_range(s, H_i, H_i > 20 && H_i <= 200, "entry_altitude_km", "must lie in (20, 200] km");
    check_range(s, H_end, H_end >= 0 && H_end < H_i, "end_altitude_km", "must lie in [0, entry altitude)");
  } else {
    const double H_i = entry_altitude_m, H_end = end_altitude_m;
    check_range(s, H_i, H_i > 20e3 && H_i <= 200e3, "entry_altitude_m", "must lie in (20e3, 200e3] m");
    check_range(s, H_end, H_end >= 0 && H_end < H_i, "end_altitude_m", "must lie in [0, entry_altitude_m)");
  }
  const double B = ballistic_coefficient_m2_kg;
  check_range(s, B, B > 1e-5 && B < 1.0, "ballistic_coefficient_m2_kg", "must lie in (1e-5, 1) m^2/kg");
  check_range(s, fit_window_s, fit_window_s > 0, "fit_window_s", "must be positive");
  check_range(s, inclination_deg, std::abs(inclination_deg) <= 180, "inclination_deg", "must lie in [-180, 180]");
}

PitchRun fly_pitch(const PitchScenario& s) {
  using namespace capsule::dynamics;
  s.validate();
  PitchVehicle vehicle;
  vehicle.mass_kg = s.mass_kg;
  vehicle.Iy_kg_m2 = s.Iy_kg_m2 ? *s.Iy_kg_m2 : s.mass_kg * vehicle.ref_length_m * vehicle.ref_length_m;
  vehicle.validate();
  ControlLaw control = parse_control(s.control);
  control.period_s = s.control_period_s;
  control.moment_arm_m = s.moment_arm_m;
  control.isp_s = s.isp_s;

  const bool need_tables = s.tabulated();
  PitchTableSet lt;
  if (need_tables) {
    lt = load_pitch_tables(s.tables, s.afterbody);
    vehicle.ref_area_m2 = lt.tables->reference().area_m2;
    vehicle.ref_length_m = lt.tables->reference().length_m;
    if (!s.Iy_kg_m2) vehicle.Iy_kg_m2 = s.mass_kg * vehicle.ref_length_m * vehicle.ref_length_m;
  }

  // The D of NASA's rate convention, for the inputs and outputs in it: given, else the damping
  // table's (or the in-process mesh's), else 2 c (the report's c is the maximum radius).
  if (s.diameter_m && !(std::isfinite(*s.diameter_m) && *s.diameter_m > 0))
    throw PitchInputError("diameter_m", "must be a positive length in metres, got " + s.value_text(*s.diameter_m));
  const RateDiameter D =
      pitch_rate_diameter(s.diameter_m, s.diameter_source, need_tables ? &lt : nullptr, vehicle.ref_length_m);
  const auto atm = make_atmosphere(s.atmosphere, "atmosphere");
  if (!need_tables) check_given(s);

  GeminiXiiPitch sc;
  sc.vehicle = vehicle;
  sc.control = control;
  sc.options = s.options;
  sc.nonlinear = s.model == "nonlinear";
  sc.tables = need_tables ? lt.tables.get() : nullptr;
  sc.statics = need_tables ? &lt.statics : nullptr;
  sc.given = given_of(s);
  sc.diameter_m = D.m;
  sc.atmosphere = atm.get();
  sc.inclination_rad = s.inclination_deg * kDeg;
  sc.entry_altitude_m = s.entry_altitude_m;
  sc.end_altitude_m = s.end_altitude_m;
  sc.ld = s.ld;
  sc.roll_start_s = s.roll_start_s;
  sc.roll_rate_rad_s = s.roll_rate_deg_s * kDeg;
  sc.ballistic_coefficient_m2_kg = s.ballistic_coefficient_m2_kg;
  sc.amplitude0_rad = s.amplitude0_deg * kDeg;
  GeminiXiiPitchRun flown = fly_gemini_xii_pitch(sc);
  const dynamics::PitchRun& run = flown.run;
  if (sc.nonlinear && !run.reached_end)
    throw PitchInputError("ld", fmt::format("the capsule does not come down to {:g} km within max_time_s {:g} s",
                                            s.end_altitude_km_given.value_or(s.end_altitude_m / 1e3),
                                            s.options.max_time_s));

  PitchRun out;
  if (run.clamped_mach.any)
    out.clamps.push_back(fmt::format("Mach {:.3g} to {:.3g} lies outside the table's {:g} to {:g}", run.clamped_mach.min,
                                     run.clamped_mach.max, lt.tables->mach().front(), lt.tables->mach().back()));
  if (run.clamped_damping_mach.any)
    out.clamps.push_back(fmt::format("Mach {:.3g} to {:.3g} lies outside the damping table's {:g} to {:g}",
                                     run.clamped_damping_mach.min, run.clamped_damping_mach.max,
                                     lt.tables->damping().rows().front().mach, lt.tables->damping().rows().back().mach));
  if (run.clamped_alpha_rad.any)
    out.clamps.push_back(fmt::format("alpha {:.3g} to {:.3g} deg lies outside the table's {:g} to {:g} deg",
                                     run.clamped_alpha_rad.min / kDeg, run.clamped_alpha_rad.max / kDeg,
                                     lt.tables->alpha_rad().front() / kDeg, lt.tables->alpha_rad().back() / kDeg));

  // ---- analysis ----
  out.fixed_times_s = {0, 100, 170, 280, 360};
  out.analysis = analyse_pitch(run, sc.amplitude0_rad, s.fit_window_s, out.fixed_times_s);
  const PitchJsonInputs echo{s.scenario,
                             s.model,
                             need_tables ? std::optional<std::string>(lt.source) : std::nullopt,
                             control,
                             vehicle,
                             D.m,
                             D.source,
                             s.roll_rate_deg_s,
                             s.ld,
                             s.amplitude0_deg};
  out.json = pitch_summary_json(echo, flown, out.analysis, out.fixed_times_s);
  out.run = std::move(flown.run);
  out.control = control;
  out.tabulated = need_tables;
  return out;
}

}  // namespace capsule::studies
