// Cp_max laws and flow-condition validation.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "capsule/aero/flow.hpp"
#include "capsule/common/error.hpp"

using namespace capsule::aero;

TEST_CASE("flow: Rayleigh pitot Cp_max matches its reference values", "[flow]") {
  // The reference values carry 14 digits at M = 10 and 5 at M -> infinity.
  CHECK(rayleigh_pitot_cp_max(10.0, 1.4) == Approx(1.8316709773875).epsilon(1e-13));
  CHECK(rayleigh_pitot_cp_max(std::numeric_limits<double>::infinity(), 1.4) == Approx(1.8394).margin(5e-5));
  // Large M approaches the limit (the bracket minus 1 over gamma M^2 -> 0 as 1/M^2).
  const double lim = rayleigh_pitot_cp_max(std::numeric_limits<double>::infinity(), 1.4);
  CHECK(std::abs(rayleigh_pitot_cp_max(1e4, 1.4) - lim) < 1e-6);
  // Near M = 1 the stagnation pressure coefficient tends to the isentropic value
  // 2/(gamma M^2)((1 + (gamma-1)/2 M^2)^(gamma/(gamma-1)) - 1) = 1.2756 at M = 1 (no shock loss).
  CHECK(rayleigh_pitot_cp_max(1.0 + 1e-9, 1.4) == Approx(1.27562).margin(1e-4));
}

TEST_CASE("flow: laws and validation", "[flow]") {
  FlowCondition f;
  f.mach = 20;
  CHECK(cp_max(with_cp_max_law(f, "newtonian")) == 2.0);
  CHECK(cp_max(with_cp_max_law(f, "1.75")) == 1.75);
  CHECK(cp_max(with_cp_max_law(f, "modified")) == Approx(rayleigh_pitot_cp_max(20, 1.4)).epsilon(1e-15));
  CHECK_THROWS_AS(with_cp_max_law(f, "abc"), capsule::InputError);
  CHECK_THROWS_AS(with_cp_max_law(f, "-1"), capsule::InputError);
  FlowCondition bad = f;
  bad.mach = 0.9;
  CHECK_THROWS_AS(bad.validate(), capsule::InputError);  // modified law below M = 1
  bad.cp_max_law = CpMaxLaw::newtonian;
  CHECK_NOTHROW(bad.validate());  // Newtonian is defined at any M > 0
  bad.mach = std::nan("");
  CHECK_THROWS_AS(bad.validate(), capsule::InputError);
  bad.mach = 0.0;
  CHECK_THROWS_AS(bad.validate(), capsule::InputError);
  FlowCondition g = f;
  g.gamma = 1.0;
  CHECK_THROWS_AS(g.validate(), capsule::InputError);
  g.gamma = std::nan("");
  CHECK_THROWS_AS(g.validate(), capsule::InputError);
}
