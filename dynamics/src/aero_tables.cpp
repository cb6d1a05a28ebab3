#include "capsule/dynamics/aero_tables.hpp"

#include <cmath>
#include <fmt/core.h>

#include "capsule/aero/trim.hpp"
#include "capsule/common/error.hpp"

namespace capsule::dynamics {

std::vector<TrimmedRow> trimmed_rows(const aero::AeroTable& table, double mass_kg, const std::string& field) {
  if (!(std::isfinite(mass_kg) && mass_kg > 0))
    throw InputError("mass_kg", fmt::format("the capsule mass must be positive, got {}", mass_kg));
  const double S = table.reference().area_m2;
  if (!(S > 0)) throw InputError(field, "the table has no positive reference area");
  const auto& alphas = table.alpha_rad();
  std::vector<TrimmedRow> rows;
  for (double mach : table.mach()) {
    // The interpolant is linear between the table's alphas: the one trim finder's secant is exact.
    std::vector<double> cm(alphas.size());
    for (std::size_t i = 0; i < alphas.size(); ++i) cm[i] = table.lookup(mach, alphas[i], 0.0).get(aero::Coef::Cm);
    const auto trim = aero::nearest_stable_trim(aero::find_trims(alphas, cm, nullptr));
    const std::optional<double> best = trim ? std::optional(trim->alpha_rad) : std::nullopt;
    if (!best)
      throw InputError(field, fmt::format("no stable trim (C_m falling through zero at beta = 0) at Mach {:g} in the "
                                          "table's alpha range",
                                          mach));
    const aero::TableSample s = table.lookup(mach, *best, 0.0);
    TrimmedRow r;
    r.mach = mach;
    r.alpha_trim_rad = *best;
    r.CD = s.get(aero::Coef::CD);
    r.CL = s.get(aero::Coef::CL);
    if (!(r.CD > 0)) throw InputError(field, fmt::format("C_D at trim is not positive at Mach {:g}", mach));
    r.lift_to_drag = -r.CL / r.CD;
    r.ballistic_coefficient_m2_kg = r.CD * S / (2.0 * mass_kg);
    rows.push_back(r);
  }
  return rows;
}

TabulatedAerodynamics trimmed_aerodynamics(const std::vector<TrimmedRow>& rows) {
  std::vector<double> m, b, ld;
  for (const TrimmedRow& r : rows) {
    m.push_back(r.mach);
    b.push_back(r.ballistic_coefficient_m2_kg);
    ld.push_back(r.lift_to_drag);
  }
  return TabulatedAerodynamics(std::move(m), std::move(b), std::move(ld));
}

}  // namespace capsule::dynamics
