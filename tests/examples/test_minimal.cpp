// examples/minimal.cpp, run as a newcomer runs it (`minimal meshes/gemini.glb`), against the
// report: TR-651 sec. 6.2, Fig. 6.9 (Newtonian trim 17 deg) and sec. 6.3 (C_m_alpha = -0.2 /rad),
// docs/tr651.md "Values of chapter 6 the tests use". Not against the library's own trim finder,
// which is the path the example takes.
#include <catch2/catch.hpp>

#include <cmath>
#include <regex>
#include <string>

#include "../support/run_program.hpp"

using Catch::Matchers::Contains;
using capsule::test::run_program;

namespace {

double printed(const std::string& out, const std::string& pattern) {
  std::smatch m;
  REQUIRE(std::regex_search(out, m, std::regex(pattern)));
  return std::stod(m[1].str());
}

}  // namespace

TEST_CASE("examples: minimal prints the Gemini trim and C_m_alpha of the report", "[examples]") {
  const auto r = run_program(MINIMAL_EXE, capsule::test::sh_quote(CAPSULE_SOURCE_DIR "/meshes/gemini.glb"));
  CAPTURE(r.out, r.err);
  REQUIRE(r.code == 0);
  const double trim_deg = printed(r.out, R"(trim alpha ([-0-9.eE+]+) deg)");
  const double cm_alpha = printed(r.out, R"(C_m_alpha ([-0-9.eE+]+) /rad)");
  // 1 deg: the report's afterbody is not drawn but derived (docs/shapes.md), the tolerance of
  // tests/aero/test_gemini.cpp against the same figure (capsule: 16.36 deg).
  constexpr double kTrimTolDeg = 1.0;
  CHECK(std::abs(trim_deg - 17.0) < kTrimTolDeg);
  // 0.03 /rad (15 %): the report gives one significant digit (rounding alone is +-0.025), at
  // 13 deg where the example evaluates at its trim (capsule: -0.202 at 13 deg, -0.212 at 16.4).
  constexpr double kCmAlphaTol = 0.03;
  CHECK(std::abs(cm_alpha - -0.2) < kCmAlphaTol);
}

TEST_CASE("examples: minimal's usage and a missing mesh", "[examples]") {
  const auto usage = run_program(MINIMAL_EXE, "");
  CHECK(usage.code == 2);
  CHECK_THAT(usage.err, Contains("usage: minimal MESH_FILE"));
  const auto missing = run_program(MINIMAL_EXE, "no_such_mesh.glb");
  CHECK(missing.code == 3);
  CHECK_THAT(missing.err, Contains("no_such_mesh.glb"));
}
