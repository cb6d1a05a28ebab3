// The trimmed aerodynamics of an aero table, against tables whose trim is known in closed form.
#include <catch2/catch.hpp>

#include <cmath>

#include "capsule/common/angles.hpp"
#include "capsule/dynamics/aero_tables.hpp"
#include "capsule/common/error.hpp"

using capsule::kDeg;
using namespace capsule;
using namespace capsule::dynamics;

namespace {

// C_m = -0.2 (alpha - alpha0(M)) per rad, C_D = 1.5 + 0.3 alpha, C_L = -0.1 - 1.4 alpha: every
// coefficient linear in alpha, so the table's multilinear interpolant is exact and the trim is
// alpha0 to rounding.
aero::AeroTable linear_table(const std::vector<double>& mach, const std::vector<double>& alpha0_deg, double cm_slope) {
  std::vector<double> alphas;
  for (int d = -4; d <= 30; d += 2) alphas.push_back(d * kDeg);
  aero::Reference ref;
  ref.area_m2 = 4.1043;
  ref.length_m = 1.143;
  aero::AeroTable t(mach, alphas, {0.0}, ref, {});
  for (std::size_t im = 0; im < mach.size(); ++im)
    for (std::size_t ia = 0; ia < alphas.size(); ++ia) {
      const double a = alphas[ia];
      t.at(im, ia, 0, 0, aero::Coef::Cm) = cm_slope * (a - alpha0_deg[im] * kDeg);
      t.at(im, ia, 0, 0, aero::Coef::CD) = 1.5 + 0.3 * a;
      t.at(im, ia, 0, 0, aero::Coef::CL) = -0.1 - 1.4 * a;
    }
  return t;
}
}  // namespace

TEST_CASE("aero tables: trim, B and L/D per Mach from a table", "[aero_tables]") {
  const auto t = linear_table({5.0, 20.0}, {13.0, 16.3}, -0.2);
  const auto rows = trimmed_rows(t, 2178.0);
  REQUIRE(rows.size() == 2);
  const double alpha0[] = {13.0, 16.3};
  for (std::size_t i = 0; i < 2; ++i) {
    CAPTURE(i);
    const double a = alpha0[i] * kDeg;
    // Exact to rounding: 1e-12 relative.
    CHECK(rows[i].alpha_trim_rad == Approx(a).epsilon(1e-12));
    CHECK(rows[i].CD == Approx(1.5 + 0.3 * a).epsilon(1e-12));
    CHECK(rows[i].lift_to_drag == Approx((0.1 + 1.4 * a) / (1.5 + 0.3 * a)).epsilon(1e-12));
    CHECK(rows[i].ballistic_coefficient_m2_kg == Approx((1.5 + 0.3 * a) * 4.1043 / (2 * 2178.0)).epsilon(1e-12));
  }
  // The report's B: C_D = 1.55, S = 4.1043 m^2, m = 2178 kg give 1.46045e-3 m^2/kg (sec. 5.2).
  const auto gem = trimmed_rows(linear_table({20.0}, {50.0 / 3.0}, -0.2), 2178.0);
  CHECK(gem[0].CD * 4.1043 / (2 * 2178.0) == Approx(gem[0].ballistic_coefficient_m2_kg).epsilon(1e-14));
  CHECK(1.55 * 4.1043 / (2 * 2178.0) == Approx(1.46045e-3).margin(5e-9));
  // Between the table's Machs the point mass interpolates linearly.
  const TabulatedAerodynamics aero = trimmed_aerodynamics(rows);
  CHECK(aero.lift_to_drag(12.5) == Approx(0.5 * (rows[0].lift_to_drag + rows[1].lift_to_drag)).epsilon(1e-12));
}

TEST_CASE("aero tables: an unstable table has no trim to fly", "[aero_tables]") {
  // C_m rising through zero: a trim, but statically unstable.
  CHECK_THROWS_AS(trimmed_rows(linear_table({20.0}, {15.0}, +0.2), 2178.0), InputError);
  CHECK_THROWS_AS(trimmed_rows(linear_table({20.0}, {15.0}, -0.2), 0.0), InputError);
}
