// The entry flow of `capsule entry` and capsule.flight.entry (TR-651 ch. 5).
#include "capsule/studies/entry.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <fmt/core.h>

#include "capsule/dynamics/aero_tables.hpp"
#include "capsule/dynamics/atmosphere.hpp"
#include "capsule/dynamics/chapman.hpp"
#include "capsule/dynamics/point_mass.hpp"
#include "capsule/studies/flight_json.hpp"

namespace capsule::studies {
namespace {

using namespace capsule::dynamics;
constexpr double km = 1e3;

ChapmanForm chapman_form(const EntryScenario& s) {
  return s.model == "chapman-rotating" ? ChapmanForm::rotating : ChapmanForm::original;
}

// The checks before any work: altitudes, the entry point's inputs, the vehicle, the model.
void check_inputs(const EntryScenario& s) {
  const auto text = s.value_text;
  const double H_i = s.entry_altitude_m, H_end = s.end_altitude_m;
  if (!(std::isfinite(H_i) && H_i > 0 && H_i <= 200e3))
    throw EntryInputError("entry_altitude_m", "must lie in (0, 200e3] m, got " + text(H_i));
  if (!(std::isfinite(H_end) && H_end >= 0 && H_end < H_i))
    throw EntryInputError("end_altitude_m", "must lie in [0, entry_altitude_m), got " + text(H_end));
  if (s.u_bar.has_value() != s.gamma_deg.has_value()) throw EntryInputError("u_bar", "u_bar and gamma_deg go together");
  if (s.junction != "u-offset" && s.junction != "r-tilde")
    throw EntryInputError("junction", "expected r-tilde or u-offset, got '" + s.junction + "'");
  if (!(std::isfinite(s.ld) && std::abs(s.ld) <= 2.0))
    throw EntryInputError("ld", "L/D must lie in [-2, 2] (a capsule has |L/D| < 0.5), got " + text(s.ld));
  const double B = s.ballistic_coefficient_m2_kg;
  if (!(std::isfinite(B) && B > 1e-5 && B < 1.0))
    throw EntryInputError("ballistic_coefficient_m2_kg",
                          "B = C_D S/(2m) must lie in (1e-5, 1) m^2/kg (Gemini: 1.46e-3), got " + text(B));
  if (!s.point_mass() && s.model != "chapman" && s.model != "chapman-rotating")
    throw EntryInputError("model", "expected chapman, chapman-rotating or point-mass, got '" + s.model + "'");
  // Only a table object (the Python module's) is refused with Chapman; see aero_table_file.
  if (!s.point_mass() && s.aero_table)
    throw EntryInputError("aero_table", "the aerodynamic table is for model='point-mass'");
  if (s.u_bar) {
    const double g_i = *s.gamma_deg * kDeg;
    if (!(std::isfinite(*s.u_bar) && *s.u_bar > 0.1 && *s.u_bar < 1.5))
      throw EntryInputError("u_bar", "must lie in (0.1, 1.5), got " + text(*s.u_bar));
    if (!(std::isfinite(g_i) && g_i < 0 && g_i > -30 * kDeg))
      throw EntryInputError("gamma_deg", "must lie in (-30, 0), got " + text(*s.gamma_deg));
  } else if (!(std::isfinite(s.dv_m_s) && s.dv_m_s > 0)) {
    throw EntryInputError("dv_m_s", "the retro increment must be a positive speed, got " + text(s.dv_m_s));
  }
}

// Chapman's equations assume the exponential atmosphere (sec. 5.1).
void check_chapman(const EntryScenario& s) {
  if (s.atmosphere != "exponential")
    throw EntryInputError("atmosphere", "Chapman's equations assume the exponential atmosphere; use model='point-mass' for " +
                                            s.atmosphere);
}

void check_point_mass(const EntryScenario& s) {
  if (s.heating != "chapman" && s.heating != "sutton-graves")
    throw EntryInputError("heating", "expected chapman or sutton-graves, got '" + s.heating + "'");
  if (!(std::isfinite(s.bank_deg) && std::abs(s.bank_deg) <= 180))
    throw EntryInputError("bank_deg", "must lie in [-180, 180], got " + s.value_text(s.bank_deg));
}

}  // namespace

void EntryScenario::validate() const {
  check_inputs(*this);
  if (point_mass()) check_point_mass(*this);
  else check_chapman(*this);
}

EntryRun fly_entry(const EntryScenario& s) {
  check_inputs(s);
  const bool point_mass = s.point_mass();
  const ChapmanForm form = chapman_form(s);
  // The point mass starts from the inertial state of the original form's entry point.
  const ChapmanForm start_form = point_mass ? ChapmanForm::original : form;
  const double H_i = s.entry_altitude_m, H_end = s.end_altitude_m;
  const double end_km = s.end_altitude_km_given.value_or(H_end / km);

  // The entry point: from the coast (Table 4.1) unless u_bar and gamma_deg give it.
  EntryRun run;
  if (s.u_bar) {
    run.u_bar_i = *s.u_bar;
    run.gamma_i_rad = *s.gamma_deg * kDeg;
  } else {
    const auto burn = retro_burn(s.orbit, s.dv_m_s, s.phi_rad);
    if (!burn) throw EntryInputError("dv_m_s", not_reaching_text(s.orbit, s.dv_m_s));
    const KeplerArc coast = kepler_after_burn(s.orbit, *burn);
    const auto iv = chapman_initial_values(coast, H_i, start_form, s.inclination_rad);
    run.u_bar_i = iv.u_bar;
    run.gamma_i_rad = iv.gamma_rad;
  }
  const KeplerArc upper = arc_through_entry_point(H_i, run.u_bar_i, run.gamma_i_rad, start_form, s.inclination_rad);

  const EntryJsonInputs echo{s.model,
                             s.entry_altitude_km_given.value_or(H_i / km),
                             end_km,
                             s.ld,
                             s.ballistic_coefficient_m2_kg,
                             s.aero_table != nullptr || s.aero_table_file.has_value(),
                             run.u_bar_i,
                             run.gamma_i_rad,
                             s.nose_radius_m,
                             s.emissivity};

  if (!point_mass) {
    ChapmanInput in;
    in.lift_to_drag = s.ld;
    in.ballistic_coefficient_m2_kg = s.ballistic_coefficient_m2_kg;
    in.entry_altitude_m = H_i;
    in.end_altitude_m = H_end;
    in.u_bar_i = run.u_bar_i;
    in.gamma_i_rad = run.gamma_i_rad;
    in.form = form;
    in.inclination_rad = s.inclination_rad;
    in.junction = s.junction == "r-tilde" ? JunctionRule::r_tilde : JunctionRule::u_offset;
    in.nose_radius_m = s.nose_radius_m;
    in.emissivity = s.emissivity;
    in.upper_arc = upper;
    check_chapman(s);
    const ChapmanResult c = solve_chapman(in);
    run.json = entry_json(echo, c, form, s.junction);
    run.rows = entry_history_rows(c, form);
    return run;
  }

  const auto atm = make_atmosphere(s.atmosphere);
  std::unique_ptr<EntryAerodynamics> aerodynamics;
  std::vector<TrimmedRow> trims;
  const bool tabulated = s.aero_table != nullptr || s.aero_table_file.has_value();
  if (!tabulated) {
    aerodynamics = std::make_unique<ConstantAerodynamics>(s.ballistic_coefficient_m2_kg, s.ld);
  } else {
    // Trimmed B and L/D per Mach from the table (B and ld are then not used).
    if (s.aero_table) trims = trimmed_rows(*s.aero_table, s.mass_kg);
    else trims = trimmed_rows(aero::AeroTable::read(*s.aero_table_file), s.mass_kg);
    aerodynamics = std::make_unique<TabulatedAerodynamics>(trimmed_aerodynamics(trims));
  }
  check_point_mass(s);
  EntryOptions opt;
  opt.atmosphere = atm.get();
  opt.inclination_rad = s.inclination_rad;
  opt.end_altitude_m = H_end;
  opt.nose_radius_m = s.nose_radius_m;
  opt.emissivity = s.emissivity;
  if (s.heating == "sutton-graves") opt.heating = HeatingLaw::sutton_graves;
  if (s.bank_deg != 0.0) {
    const double bank = s.bank_deg * kDeg;
    opt.bank_angle_rad = [bank](double, const PlanarState&) { return bank; };
  }
  // The report's segment starts at 90 km (Tables 5.1-5.2: t 90-15, range 90-15), or at H_i below it.
  const double H90 = std::min(90.0 * km, H_i);
  if (H90 < H_i) opt.altitude_events_m = {H90};
  const PlanarState s0 = planar_state_from(H_i, upper.start().speed_m_s, upper.start().flight_path_rad);
  const EntryResult r = simulate_entry(s0, *aerodynamics, opt);
  if (!r.reached_end_altitude)
    throw EntryInputError("ld", fmt::format("the capsule does not come down to {:g} km within {:g} s (it skips out or "
                                            "stays in orbit)",
                                            end_km, opt.max_time_s));
  const ReportSegment seg = report_segment(r, H90);
  const EntryTrims table{&trims, s.aero_table_file, s.mass_kg};
  run.json = entry_json(echo, r, seg, s.atmosphere, s.heating, tabulated ? &table : nullptr);
  run.rows = entry_history_rows(r);
  return run;
}

}  // namespace capsule::studies
