#pragma once
// The Gemini entry inputs the flight tests and the flight benchmarks share (header only: the
// benchmarks include it as ../tests/support/gemini_entry.hpp).
#include "capsule/common/angles.hpp"
#include "capsule/dynamics/atmosphere.hpp"
#include "capsule/dynamics/chapman.hpp"
#include "capsule/dynamics/pitch.hpp"
#include "capsule/dynamics/point_mass.hpp"

namespace capsule::test {

/// The report's Chapman initial values at H_i = 90 km (TR-651 sec. 5.2, from Table 4.1), orbit
/// inclination 30 deg.
inline dynamics::ChapmanInput report_chapman_input(double ld, dynamics::ChapmanForm form) {
  using dynamics::ChapmanForm;
  dynamics::ChapmanInput in;
  in.lift_to_drag = ld;
  in.form = form;
  in.u_bar_i = form == ChapmanForm::original ? 1.0020 : 0.9500;
  in.gamma_i_rad = (form == ChapmanForm::original ? -1.3821 : -1.4578) * kDeg;
  in.upper_arc = dynamics::arc_through_entry_point(90e3, in.u_bar_i, in.gamma_i_rad, form, 30 * kDeg);
  return in;
}

/// The entry's options (otherwise the defaults) through `atm`.
inline dynamics::EntryOptions entry_options(const dynamics::Atmosphere& atm) {
  dynamics::EntryOptions entry;
  entry.atmosphere = &atm;
  return entry;
}

/// The path the linear pitch model flies in the Gemini XII tests: the point mass from the Gemini
/// XII entry state through `atm`, lift up, at the report's constant aerodynamics (ballistic
/// coefficient 1.46045e-3 m^2/kg, L/D 0.19).
inline dynamics::FlightPath gemini_xii_constant_path(const dynamics::Atmosphere& atm) {
  const dynamics::ConstantAerodynamics aero(1.46045e-3, 0.19);
  return dynamics::FlightPath::from_entry(dynamics::entry_trajectory(dynamics::gemini_xii_entry_state(), aero,
                                                                     dynamics::BankProgram{}, entry_options(atm)));
}

}  // namespace capsule::test
