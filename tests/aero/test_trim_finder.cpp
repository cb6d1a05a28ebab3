// The one trim finder (aero/trim.hpp), the CSV line reader (common/csv.hpp) and the interpolation
// bracket (common/interpolation.hpp) against closed forms.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/trim.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/csv.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/interpolation.hpp"

using namespace capsule;
using namespace capsule::aero;

namespace {
// C_m = -0.1 sin(3 (alpha - 10 deg)): zeros at 10 deg + k 60 deg, dC_m/dalpha = -0.3 (-1)^k there:
// falling (stable) at 10 and 130 deg, rising at -50 and 70 deg.
double cm_sine(double a) { return -0.1 * std::sin(3.0 * (a - 10.0 * kDeg)); }
// The finder's stated accuracy: TOMS 748 stops when its bracket is narrower than the tolerance
// and returns the midpoint, so the root lies within half of it.
constexpr double kTol = 1e-7;
}  // namespace

TEST_CASE("trim finder: every zero of a closed-form moment curve, with its stability", "[trim][finder]") {
  const auto roots = find_trims(cm_sine, -60.0 * kDeg, 150.0 * kDeg, 0.5 * kDeg, {kTol, 0});
  REQUIRE(roots.size() == 4);
  const double expect[] = {-50, 10, 70, 130};
  const bool falling[] = {false, true, false, true};
  for (int i = 0; i < 4; ++i) {
    CHECK(std::abs(roots[i].alpha_rad - expect[i] * kDeg) <= kTol / 2);
    CHECK(roots[i].falling == falling[i]);
  }
  // The stable trim nearest 0: 10 deg.
  const auto best = nearest_stable_trim(roots);
  REQUIRE(best);
  CHECK(std::abs(best->alpha_rad - 10.0 * kDeg) <= kTol / 2);
  // The outward search finds the same, to Boost's eps_tolerance(36) (3e-11 relative).
  const auto outward = nearest_stable_trim(cm_sine, -60.0 * kDeg, 150.0 * kDeg, 0.5 * kDeg, {0.0, 36});
  REQUIRE(outward);
  CHECK(*outward == Approx(10.0 * kDeg).epsilon(1e-10));
  // No stable zero in a range that holds only the rising one.
  CHECK_FALSE(nearest_stable_trim(cm_sine, 40.0 * kDeg, 100.0 * kDeg, 0.5 * kDeg));
}

TEST_CASE("trim finder: a scan point on a zero and a piecewise-linear curve", "[trim][finder]") {
  // C_m exactly 0 at a scan point: that point, once (not again from the cell before it).
  const std::vector<double> alpha = {0.0, 0.1, 0.2, 0.3};
  const std::vector<double> cm = {0.2, 0.1, 0.0, -0.1};
  const auto r = find_trims(alpha, cm, nullptr);
  REQUIRE(r.size() == 1);
  CHECK(r[0].alpha_rad == 0.2);
  CHECK(r[0].falling);
  CHECK(r[0].cell == 2);
  // A table (no curve): the secant of the cell, exact for the interpolant. C_m = 0.3 - 2 alpha
  // between 0.1 and 0.2: zero at 0.15.
  const auto t = find_trims(std::vector<double>{0.0, 0.1, 0.2}, std::vector<double>{0.5, 0.1, -0.1}, nullptr);
  REQUIRE(t.size() == 1);
  CHECK(t[0].alpha_rad == Approx(0.15).epsilon(1e-15));
  CHECK(t[0].cell == 1);
}

TEST_CASE("csv: the line reader on hostile input", "[csv]") {
  CHECK(split_csv_line("").empty());
  CHECK(split_csv_line("a,b,") == std::vector<std::string>{"a", "b", ""});
  CHECK(split_csv_line(",") == std::vector<std::string>{"", ""});
  CHECK(split_csv_line("a,,b") == std::vector<std::string>{"a", "", "b"});
  CHECK(split_csv_line(" 1 ;2", ';') == std::vector<std::string>{" 1 ", "2"});
  std::istringstream text("a,1\r\n\n\r\n# c\nb,2");
  std::vector<std::pair<int, std::string>> lines;
  for_each_csv_line(text, [&](int n, const std::string& l) { lines.emplace_back(n, l); });
  CHECK(lines == std::vector<std::pair<int, std::string>>{{1, "a,1"}, {4, "# c"}, {5, "b,2"}});
  CHECK(parse_csv_number(" 2.5\r", "x") == 2.5);
  CHECK(parse_csv_number("\t-1e3 ", "x") == -1000.0);
  for (const char* bad : {"", " ", "1.5x", "nan", "inf", "1,5", "--1", "1e999"})
    CHECK_THROWS_WITH(parse_csv_number(bad, "t.csv:3"),
                      Catch::Matchers::StartsWith("t.csv:3: '") && Catch::Matchers::EndsWith("' is not a finite number"));
}

TEST_CASE("interpolation bracket: inside, at the nodes, clamped and extrapolated", "[interpolation]") {
  const std::vector<double> ax = {1.0, 2.0, 4.0};
  Bracket b = bracket(ax, 3.0);
  CHECK((b.i0 == 1 && b.i1 == 2 && b.w == 0.5 && !b.clamped));
  b = bracket(ax, 2.0);  // a node begins its cell
  CHECK((b.i0 == 1 && b.i1 == 2 && b.w == 0.0));
  b = bracket(ax, 0.0);
  CHECK((b.i0 == 0 && b.i1 == 1 && b.w == 0.0 && b.clamped));
  b = bracket(ax, 5.0);
  CHECK((b.i0 == 1 && b.i1 == 2 && b.w == 1.0 && b.clamped));
  b = bracket(ax, 0.0, true, true);
  CHECK((b.w == -1.0 && !b.clamped));
  b = bracket(ax, 6.0, true, true);
  CHECK((b.w == 2.0 && !b.clamped));
  b = bracket({7.0}, 7.5);
  CHECK((b.i0 == 0 && b.i1 == 0 && b.w == 0.0 && b.clamped));
}

TEST_CASE("table files: the one reference line reader", "[csv]") {
  const Reference r = parse_reference_line("# ref_area_m2 = 4.1043, ref_length_m = 1.143, moment_ref_m = 1.145 0 0.038", "f");
  CHECK(r.area_m2 == 4.1043);
  CHECK(r.length_m == 1.143);
  CHECK((r.point_B.x() == 1.145 && r.point_B.y() == 0.0 && r.point_B.z() == 0.038));
  for (const char* bad : {"# ref_area_m2 = 4.1, ref_length_m = 1.1", "# ref_area_m2 = 4.1, length = 1.1, moment_ref_m = 1 0 0",
                          "# ref_area_m2 = x, ref_length_m = 1.1, moment_ref_m = 1 0 0"})
    CHECK_THROWS_WITH(parse_reference_line(bad, "f line 2"), "f line 2: malformed reference line");
}
