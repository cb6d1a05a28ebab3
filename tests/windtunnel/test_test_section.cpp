// Test-section conditions against the perfect-gas relations.
#include <catch2/catch.hpp>

#include <cmath>

#include "capsule/common/error.hpp"
#include "capsule/windtunnel/test_section.hpp"

using namespace capsule;
using namespace capsule::windtunnel;

TEST_CASE("test section: isentropic free stream from M, q and T0", "[tunnel]") {
  TestSectionSpec s;
  s.mach = 6.0;
  s.q_Pa = 20000.0;
  s.T0_K = 500.0;
  const TestSection t = test_section(s);
  // T0/T = 1 + 0.2 M^2 = 8.2 at M 6: T = 60.976 K; a = sqrt(1.4 * 287.05 * T); p = q / (0.7 M^2).
  CHECK(t.T_K == Approx(500.0 / 8.2).epsilon(1e-14));
  CHECK(t.a_m_s == Approx(std::sqrt(1.4 * 287.05 * 500.0 / 8.2)).epsilon(1e-14));
  CHECK(t.V_m_s == Approx(6.0 * t.a_m_s).epsilon(1e-14));
  CHECK(t.p_Pa == Approx(20000.0 / (0.7 * 36.0)).epsilon(1e-14));
  // q = rho V^2 / 2 closes the loop.
  CHECK(0.5 * t.rho_kg_m3 * t.V_m_s * t.V_m_s == Approx(20000.0).epsilon(1e-12));
  CHECK(t.reynolds_per_m == Approx(t.rho_kg_m3 * t.V_m_s / t.mu_Pa_s).epsilon(1e-14));
  // A given static temperature instead.
  s.T_K = 60.0;
  CHECK(test_section(s).T0_K == Approx(60.0 * 8.2).epsilon(1e-14));
}

TEST_CASE("test section: bad input", "[tunnel]") {
  TestSectionSpec s;
  s.q_Pa = 1000;
  s.mach = -1;
  CHECK_THROWS_AS(test_section(s), InputError);
  s.mach = 6;
  s.q_Pa = 0;
  CHECK_THROWS_AS(test_section(s), InputError);
  s.q_Pa = 1000;
  s.T0_K = -5;
  CHECK_THROWS_AS(test_section(s), InputError);
}
