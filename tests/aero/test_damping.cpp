// The dynamic derivatives at one angle (damping.hpp) against their parts computed on their own
// paths, the heat shield's closed-form rotational damping and a manufactured afterbody whose lag
// derivatives are known in closed form; the per-Mach damping table: the file round trip, linear
// interpolation and clamping in closed form, bad tables and bad files.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>

#include "capsule/common/angles.hpp"
#include "capsule/aero/calibration.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/damping.hpp"
#include "capsule/aero/flow.hpp"
#include "capsule/aero/rate_derivatives.hpp"
#include "capsule/common/error.hpp"
#include "capsule/geometry/shapes.hpp"
#include "../reference/dynamic_references.hpp"
#include "../support/run_program.hpp"
#include "../input_error_flag.hpp"

using capsule::kDeg;
using namespace capsule;
using namespace capsule::aero;
using Catch::Matchers::Contains;

namespace {

// The default 180-segment Gemini: at 72 segments single panels entering the turned stream make
// C_S(alpha_N) too steppy for the 1-deg split difference (docs/dynamic_stability.md).
SplitBody& gemini_split() {
  static SplitBody body(geometry::generate_shape("gemini"));
  return body;
}
AeroCase gemini() { return case_preset("gemini"); }  // M 20, modified Newtonian, the report's CG and reference
// The reattachment model calibrated to the flight trim of 14 deg (capsule calibrate --shape gemini
// --case gemini --target-trim-deg 14).
AfterbodyModel calibrated() { return parse_afterbody_model("reattachment:turn_deg=25,q_ratio=0.153219"); }

// In this file's scratch folder (tests/support/run_program.hpp: removed when the test ends).
std::filesystem::path scratch(const std::string& name) { return capsule::test::scratch_dir("damping") / name; }

Reference unit_reference() {
  Reference r;
  r.area_m2 = 4.1043;
  r.length_m = 1.143;
  r.point_B = {-1.145, 0.0, 0.038};
  return r;
}

// Three hand rows whose fields are simple numbers, so that interpolation has a closed form.
DampingTable hand_table() {
  return DampingTable({{2.0, 10 * kDeg, -1.0, -0.10, -0.50, 0.02},
                       {4.0, 12 * kDeg, -1.2, -0.20, -0.40, 0.04},
                       {10.0, 15 * kDeg, -1.8, -0.26, -0.10, 0.10}},
                      unit_reference(), "reattachment:turn_deg=25,q_ratio=0.153191");
}

const char* kHeaderRow = "mach,alpha_trim_deg,CL_alpha_per_rad,Cm_alpha_per_rad,Cmq_cV,Cmalphadot_cV,Cmq_plus_Cmalphadot_cV\n";
const char* kPreamble = "# capsule damping table 1\n# ref_area_m2 = 4.1043, ref_length_m = 1.143, moment_ref_m = -1.145 0 0.038\n"
                        "# afterbody = newtonian\n";
}  // namespace

TEST_CASE("damping: the totals are the sums of their parts, each computed on its own path", "[damping]") {
  const SplitBody& body = gemini_split();
  const AeroCase c = gemini();
  const AfterbodyModel model = calibrated();
  const double a0 = 14 * kDeg;
  DampingOptions opt;
  opt.vbar_ratio = 0.8;
  const DampingDerivatives d = damping_derivatives(body, a0, c, model, opt);
  CAPTURE(d);
  CHECK(d.alpha0_rad == a0);

  // The split-model experiment and Ericsson's relations, called here directly.
  const SplitDerivatives s = split_derivatives(body, a0, c.flow, model, c.ref, opt.step_rad);
  CHECK(d.split.CS_aS.value == s.CS_aS.value);
  CHECK(d.split.CS_aN.value == s.CS_aN.value);
  CHECK(d.split.xi_S == s.xi_S);
  EricssonInput ei;
  ei.dCS_dalphaS = s.CS_aS.value;
  ei.dCS_dalphaN = s.CS_aN.value;
  ei.xi_S = s.xi_S;  // the calibrated afterbody carries a force at 14 deg: x_S is defined
  ei.xi_N = s.xi_N;
  ei.alpha0_rad = a0;
  ei.CLbar_alpha = d.CLbar_alpha;
  ei.Cmbar_alpha = d.Cmbar_alpha;
  ei.vbar_ratio = 0.8;
  const EricssonDerivatives e = ericsson(ei);
  CHECK(d.ericsson.Cmq_cV == e.Cmq_cV);
  CHECK(d.ericsson.Cmalphadot_cV == e.Cmalphadot_cV);
  CHECK(d.ericsson.CL_alpha == e.CL_alpha);
  CHECK(d.ericsson.Cm_alpha == e.Cm_alpha);
  // The complete linearisation: the lag applied to the afterbody's own C_m and C_L partials.
  const double lag = (s.xi_N - s.xi_S) / 0.8;
  CHECK(d.Cm_alpha == Approx(d.Cmbar_alpha + s.Cm_aS.value + s.Cm_aN.value).epsilon(1e-14));
  CHECK(d.CL_alpha == Approx(d.CLbar_alpha + s.CL_aS.value + s.CL_aN.value).epsilon(1e-14));
  CHECK(d.Cmalphadot_cV == Approx(-lag * s.Cm_aN.value).epsilon(1e-14));

  // The forebody: rate_derivatives of the whole-body solver, heat shield and shoulder.
  const RateDerivatives rate = rate_derivatives(body.solver(), Attitude{a0, 0.0}, c);
  double forebody = rate.parts[part_index(geometry::Part::heat_shield)]->Cm_q;
  if (const auto& sh = rate.parts[part_index(geometry::Part::shoulder)]) forebody += sh->Cm_q;
  CHECK(d.forebody_Cmq_cV == Approx(forebody).epsilon(1e-15));
  CHECK(d.Cmq_cV == Approx(-(s.xi_S * s.Cm_aS.value + s.xi_N * s.Cm_aN.value) + forebody).epsilon(1e-14));
  CHECK(d.Cmq_plus_Cmalphadot_cV() == d.Cmq_cV + d.Cmalphadot_cV);
  // What (6.31) drops is the difference, and -C_S0 sin(alpha0) is one part of it.
  CHECK(d.dropped.Cm_alpha == Approx(d.Cm_alpha - e.Cm_alpha).epsilon(1e-14));
  CHECK(d.dropped.CL_alpha_CS0_sin_alpha0 == Approx(-s.CS0 * std::sin(a0)).epsilon(1e-14));
  // C_L,aft = C_S cos(alpha) - C_A sin(alpha), so what (6.31)'s C_S_alpha cos(alpha0) leaves out of
  // C_L_alpha is exactly the tilt term and the axial term, up to the difference of differencing a
  // product rather than its factors (Richardson's h^4 terms, ~1e-9).
  CHECK(d.dropped.CL_alpha ==
        Approx(d.dropped.CL_alpha_CS0_sin_alpha0 + d.dropped.CL_alpha_axial).epsilon(0).margin(1e-8));
  // The axial force's moment about the CG 0.038 m off the axis, z_CG C_A / c, through the lag.
  CHECK(d.dropped.Cm_alpha_axial ==
        Approx(c.ref.point_B.z() / c.ref.length_m * (s.CA_aS.value + s.CA_aN.value)).epsilon(1e-14));

  // The front panel's own static derivatives against a plain central difference of its load at
  // a quarter of the library's step (h = 0.125 deg: truncation h^2 f'''/6 ~ 1e-6 /rad; the float
  // rounding of the panel sums, ~1e-7 relative, over 2h = 4.4e-3 rad gives ~3e-5 /rad).
  constexpr double kFrontTol = 2e-4;  // /rad, a few times the rounding above
  const double h = 0.125 * kDeg;
  auto front = [&](double a) {
    const auto [F, M] = body.front_load(a, c.flow);
    return make_coefficients(F, M, Attitude{a, 0.0}, c.ref);
  };
  const Coefficients p = front(a0 + h), m = front(a0 - h);
  CHECK(d.CLbar_alpha == Approx((p.CL - m.CL) / (2 * h)).epsilon(0).margin(kFrontTol));
  CHECK(d.Cmbar_alpha == Approx((p.Cm - m.Cm) / (2 * h)).epsilon(0).margin(kFrontTol));

  // Bad options name their flags.
  DampingOptions bad;
  bad.vbar_ratio = 0.0;
  CHECK(flag_of([&] { (void)damping_derivatives(body, a0, c, model, bad); }) == "--vbar-ratio");
  bad = DampingOptions{};
  bad.step_rad = 10 * kDeg;
  CHECK(flag_of([&] { (void)damping_derivatives(body, a0, c, model, bad); }) == "--step-deg");
  bad.step_rad = 0.005 * kDeg;
  CHECK(flag_of([&] { (void)damping_derivatives(body, a0, c, model, bad); }) == "--step-deg");
}

TEST_CASE("damping: the heat shield's rotational damping is its sphere centre's plunge", "[damping]") {
  // The preset's heat shield is a spherical segment with a sharp shoulder, so the forebody's C_m_q
  // is the closed form of tests/reference/dynamic_references.hpp (identity 1) at the preset's 180
  // segments, within the cap's measured faceting error.
  const SplitBody& body = gemini_split();
  const AeroCase c = gemini();
  const double tol = test_reference::kCapRateTol * test_reference::faceting(180);
  for (double a_deg : {10.0, 14.0, 17.0}) {
    const double a0 = a_deg * kDeg;
    const DampingDerivatives d = damping_derivatives(body, a0, c, calibrated());
    const auto exact = test_reference::spherical_cap_rate(cp_max(c.flow), test_reference::kGeminiRn,
                                                          test_reference::kGeminiRb, a0, c.ref.point_B, c.ref.area_m2,
                                                          c.ref.length_m);
    CAPTURE(a_deg, d.forebody_Cmq_cV, exact.Cm_q, tol);
    CHECK(d.forebody_Cmq_cV == Approx(exact.Cm_q).epsilon(tol));
    CHECK(exact.Cm_q < 0.0);  // the centre of curvature, 2.5 m aft of the CG, plunges against q: damping
  }
}

TEST_CASE("damping: a manufactured afterbody's lag derivatives come back in closed form", "[damping]") {
  // Identity 2 of tests/reference/dynamic_references.hpp: C_S linear in both attitudes at a fixed
  // x_S, given as table data (one bilinear cell on 0..30 deg reproduces it exactly). The split
  // partials, the lag relations and the totals must return the hand-derived values. The partials
  // of linear data have no truncation error; rounding of the table's arithmetic over 2h: 1e-12.
  constexpr double kExact = 1e-11;
  // C_L = C_S cos(alpha) is not linear: Richardson's h^4 f^(5) term, ~0.2 (0.0087)^4 ~ 1e-9 at h = 0.5 deg.
  constexpr double kLiftTrunc = 1e-8;
  // x_N of the faceted rim is the sphere's to 1e-6 m (test_afterbody), which moves the q terms by
  // b xi_S 1e-6 / c ~ 1e-6.
  constexpr double kRimTol = 1e-5;
  const SplitBody& body = gemini_split();
  const AeroCase c = gemini();
  const test_reference::LinearAfterbody lin = test_reference::gemini_linear_afterbody();
  const AfterbodyModel model = lin.model(0.0, 30 * kDeg);
  for (double vbar : {1.0, 0.8}) {
    DampingOptions o;
    o.vbar_ratio = vbar;
    const DampingDerivatives d = damping_derivatives(body, lin.alpha0_rad, c, model, o);
    const auto x = test_reference::linear_afterbody_derivatives(lin, c.ref, test_reference::gemini_x_N_m(), vbar);
    CAPTURE(vbar, d, x.Cm_alpha, x.Cmq_cV, x.Cmalphadot_cV, x.CL_alpha);
    CHECK(d.split.CS_aS.value == Approx(lin.a).epsilon(0).margin(kExact));
    CHECK(d.split.CS_aN.value == Approx(lin.b).epsilon(0).margin(kExact));
    CHECK(d.split.xi_S == Approx(x.xi_S).epsilon(1e-14));
    CHECK(d.split.xi_N == Approx(x.xi_N).epsilon(0).margin(kRimTol));
    CHECK(d.Cm_alpha - d.Cmbar_alpha == Approx(x.Cm_alpha).epsilon(0).margin(kExact));
    CHECK(d.CL_alpha - d.CLbar_alpha == Approx(x.CL_alpha).epsilon(0).margin(kLiftTrunc));
    CHECK(d.Cmq_cV - d.forebody_Cmq_cV == Approx(x.Cmq_cV).epsilon(0).margin(kRimTol));
    CHECK(d.Cmalphadot_cV == Approx(x.Cmalphadot_cV).epsilon(0).margin(kRimTol));
    // (6.31) as printed holds for a fixed x_S without axial force, but for -C_S0 sin(alpha0) in C_L_alpha.
    CHECK(d.dropped.CL_alpha == Approx(x.CL_alpha_dropped_by_6_31).epsilon(0).margin(kLiftTrunc));
    CHECK(d.dropped.Cm_alpha == Approx(0.0).epsilon(0).margin(kExact));
    CHECK(d.dropped.Cmq_cV == Approx(0.0).epsilon(0).margin(kExact));
    CHECK(d.dropped.Cmalphadot_cV == Approx(0.0).epsilon(0).margin(kExact));
    CHECK(d.dropped.CL_alpha_axial == 0.0);  // table data carry no axial force
    CHECK(d.dropped.Cm_alpha_axial == 0.0);
    // The whole damping sum against the closed forms of both parts, within the cap's faceting error.
    const auto cap = test_reference::spherical_cap_rate(cp_max(c.flow), test_reference::kGeminiRn,
                                                        test_reference::kGeminiRb, lin.alpha0_rad, c.ref.point_B,
                                                        c.ref.area_m2, c.ref.length_m);
    const double exact_sum = cap.Cm_q + x.Cmq_cV + x.Cmalphadot_cV;
    const double tol = test_reference::kCapRateTol * test_reference::faceting(180) * std::abs(cap.Cm_q) + kRimTol;
    CHECK(d.Cmq_plus_Cmalphadot_cV() == Approx(exact_sum).epsilon(0).margin(tol));
  }
}

TEST_CASE("damping: a table built per Mach, written and read back exactly", "[damping][table]") {
  const SplitBody& body = gemini_split();
  const AeroCase c = gemini();
  const std::vector<double> mach = {5, 10, 20};
  const DampingTable t = build_damping_table(body, c, calibrated(), mach);
  REQUIRE(t.rows().size() == 3);
  CHECK(t.afterbody() == to_string(calibrated()));
  CHECK(t.reference().area_m2 == c.ref.area_m2);
  // Each row is the trim at its Mach and the derivatives there; M 20 is the case's own Mach.
  const auto trim = find_model_trim(body, c.flow, calibrated(), c.ref);
  REQUIRE(trim);
  const DampingDerivatives d20 = damping_derivatives(body, trim->alpha_rad, c, calibrated());
  const DampingRow& r20 = t.rows()[2];
  CHECK(r20.mach == 20.0);
  CHECK(r20.alpha_trim_rad == trim->alpha_rad);
  CHECK(r20.CL_alpha == d20.CL_alpha);
  CHECK(r20.Cm_alpha == d20.Cm_alpha);
  CHECK(r20.Cmq_cV == d20.Cmq_cV);
  CHECK(r20.Cmalphadot_cV == d20.Cmalphadot_cV);
  for (const DampingRow& r : t.rows()) {
    CAPTURE(r);
    CHECK(r.Cm_alpha < 0.0);  // a stable trim
    CHECK(r.alpha_trim_rad > 0.0);
  }

  DampingTable with_D = hand_table();
  with_D.diameter_m = 2.286;
  with_D.diameter_source = "mesh: the largest section";
  for (const DampingTable& table : {t, hand_table(), with_D}) {
    const auto path = scratch("round_trip.csv");
    table.write(path);
    const DampingTable back = DampingTable::read(path);
    REQUIRE(back.rows().size() == table.rows().size());
    CHECK(back.afterbody() == table.afterbody());
    CHECK(back.description == table.description);
    CHECK(back.reference().area_m2 == table.reference().area_m2);
    CHECK(back.reference().length_m == table.reference().length_m);
    CHECK(back.reference().point_B == table.reference().point_B);
    CHECK(back.diameter_m == table.diameter_m);
    CHECK(back.diameter_source == table.diameter_source);
    for (std::size_t i = 0; i < table.rows().size(); ++i) {
      const DampingRow &a = table.rows()[i], &b = back.rows()[i];
      CAPTURE(i, a, b);
      // max_digits10 (17) significant digits are written: the stored doubles come back exactly ...
      CHECK(b.mach == a.mach);
      CHECK(b.CL_alpha == a.CL_alpha);
      CHECK(b.Cm_alpha == a.Cm_alpha);
      CHECK(b.Cmq_cV == a.Cmq_cV);
      CHECK(b.Cmalphadot_cV == a.Cmalphadot_cV);
      // ... except the trim angle, which the file holds in degrees: rad -> deg -> rad rounds twice,
      // at most a couple of units in the last place.
      CHECK(b.alpha_trim_rad == Approx(a.alpha_trim_rad).epsilon(4 * std::numeric_limits<double>::epsilon()));
    }
  }
}

TEST_CASE("damping: with the newtonian afterbody every row scales with Cp_max(M)", "[damping][table]") {
  // With the zero leeward law and the newtonian afterbody every pressure on the body is Cp_max(M)
  // times a function of the geometry, so the trim does not move with Mach and every derivative
  // (the split differences of C_S, the front panel's, the forebody's rate term) is proportional to
  // Cp_max (Rayleigh's pitot formula, an independent closed form).
  const SplitBody& body = gemini_split();
  const DampingTable t = build_damping_table(body, gemini(), parse_afterbody_model("newtonian"), {3, 20});
  const DampingRow &m3 = t.rows()[0], &m20 = t.rows()[1];
  CAPTURE(m3, m20);
  const double ratio = rayleigh_pitot_cp_max(3, 1.4) / rayleigh_pitot_cp_max(20, 1.4);
  // Measured: the ratios agree to 2e-14 relative (the two trim roots differ by 1e-14 rad, and the
  // split difference divides the rounding of the panel sums by 2h); 1e-12 leaves a factor 50.
  constexpr double kScaleTol = 1e-12;
  CHECK(m3.alpha_trim_rad == Approx(m20.alpha_trim_rad).epsilon(0).margin(1e-12));
  CHECK(m3.CL_alpha == Approx(ratio * m20.CL_alpha).epsilon(kScaleTol));
  CHECK(m3.Cm_alpha == Approx(ratio * m20.Cm_alpha).epsilon(kScaleTol));
  CHECK(m3.Cmq_cV == Approx(ratio * m20.Cmq_cV).epsilon(kScaleTol));
  // The newtonian afterbody's lag term is nil at the trim (the front panel's shadow along
  // v(alpha_N) does not reach the afterbody there): compare on the scale of the row.
  CHECK(m3.Cmalphadot_cV == Approx(ratio * m20.Cmalphadot_cV).epsilon(0).margin(kScaleTol * std::abs(m20.Cmq_cV)));
  CHECK(ratio == Approx(0.9555).epsilon(0).margin(1e-4));  // Cp_max 1.7557 at M 3 against 1.8374 at M 20
}

TEST_CASE("damping: the table interpolates linearly in Mach and holds its ends", "[damping][table]") {
  const DampingTable t = hand_table();
  bool clamped = true;
  // At a node: the node, not clamped (also at the end nodes).
  for (const DampingRow& node : t.rows()) {
    const DampingRow r = t.at(node.mach, &clamped);
    CHECK_FALSE(clamped);
    CHECK(r.Cmq_cV == node.Cmq_cV);
    CHECK(r.alpha_trim_rad == node.alpha_trim_rad);
  }
  // Between M 4 and 10 at M 6: a third of the way, by hand.
  const DampingRow r6 = t.at(6.0, &clamped);
  CHECK_FALSE(clamped);
  CHECK(r6.mach == 6.0);
  CHECK(r6.alpha_trim_rad == Approx(13 * kDeg).epsilon(1e-14));
  CHECK(r6.CL_alpha == Approx(-1.4).epsilon(1e-14));
  CHECK(r6.Cm_alpha == Approx(-0.22).epsilon(1e-14));
  CHECK(r6.Cmq_cV == Approx(-0.30).epsilon(1e-14));
  CHECK(r6.Cmalphadot_cV == Approx(0.06).epsilon(1e-14));
  CHECK(r6.Cmq_plus_Cmalphadot_cV() == Approx(-0.24).epsilon(1e-14));
  // Between M 2 and 4 at M 2.5: a quarter.
  const DampingRow r25 = t.at(2.5);
  CHECK(r25.Cmq_cV == Approx(-0.475).epsilon(1e-14));
  CHECK(r25.Cm_alpha == Approx(-0.125).epsilon(1e-14));
  // Linear: the midpoint of any two points within one cell is the value at their mean.
  for (double m : {4.3, 5.0, 9.1}) {
    const double lo = 4.0 + (m - 4.0) * 0.5, hi = m + (10.0 - m) * 0.5;
    CHECK(t.at(0.5 * (lo + hi)).Cmq_cV == Approx(0.5 * (t.at(lo).Cmq_cV + t.at(hi).Cmq_cV)).epsilon(1e-13));
  }
  // Outside: the end row held, the flag set; the returned Mach is clamped to the range.
  const DampingRow lo = t.at(1.5, &clamped);
  CHECK(clamped);
  CHECK(lo.mach == 2.0);
  CHECK(lo.Cmq_cV == -0.50);
  CHECK(lo.CL_alpha == -1.0);
  clamped = false;
  const DampingRow hi = t.at(40.0, &clamped);
  CHECK(clamped);
  CHECK(hi.mach == 10.0);
  CHECK(hi.Cmalphadot_cV == 0.10);
  CHECK(hi.alpha_trim_rad == 15 * kDeg);
  CHECK_THROWS_AS(t.at(std::nan("")), InputError);
  CHECK_THROWS_AS(t.at(std::numeric_limits<double>::infinity()), InputError);
  // One row: that row everywhere, clamped off its Mach.
  const DampingTable one({{5.0, 14 * kDeg, -1.1, -0.2, -0.4, 0.01}}, unit_reference());
  CHECK(one.at(5.0, &clamped).Cmq_cV == -0.4);
  CHECK_FALSE(clamped);
  CHECK(one.at(7.0, &clamped).Cmq_cV == -0.4);
  CHECK(clamped);
}

TEST_CASE("damping: bad tables are input errors", "[damping][table]") {
  const DampingRow r{5.0, 14 * kDeg, -1.1, -0.2, -0.4, 0.01};
  DampingRow below = r, nan = r, bad_value = r;
  below.mach = 1.0;
  nan.mach = std::nan("");
  bad_value.Cmq_cV = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(DampingTable(std::vector<DampingRow>{}), InputError);
  CHECK_THROWS_AS(DampingTable({below}), InputError);
  CHECK_THROWS_AS(DampingTable({nan}), InputError);
  CHECK_THROWS_AS(DampingTable({bad_value}), InputError);
  CHECK_THROWS_WITH(DampingTable({r, r}), Contains("ascend"));  // equal Mach numbers
  DampingRow r3 = r;
  r3.mach = 3.0;
  CHECK_THROWS_WITH(DampingTable({r, r3}), Contains("ascend"));
  // A table without reference quantities cannot be written (the file would mean nothing).
  CHECK_THROWS_WITH(DampingTable({r}).write(scratch("noref.csv")), Contains("noref.csv"));
  CHECK_FALSE(std::filesystem::exists(scratch("noref.csv")));

  // build_damping_table names --table-mach for a bad Mach list and for a Mach with no stable trim.
  const SplitBody& body = gemini_split();
  const AeroCase c = gemini();
  const AfterbodyModel newt = parse_afterbody_model("newtonian");
  CHECK(flag_of([&] { (void)build_damping_table(body, c, newt, {0.5}); }) == "--table-mach");
  CHECK(flag_of([&] { (void)build_damping_table(body, c, newt, {std::numeric_limits<double>::infinity()}); }) == "--table-mach");
  CHECK(flag_of([&] { (void)build_damping_table(body, c, newt, {10, 5}); }) == "--table-mach");
  CHECK(flag_of([&] { (void)build_damping_table(body, c, newt, {}); }) == "--table-mach");
  // The mirror image of the report's CG (toward -z_B) trims at negative alpha: none in 0..40 deg.
  AeroCase mirror = c;
  mirror.ref.point_B.z() = -0.038;
  const SplitBody mirrored(geometry::generate_shape("gemini", {}, geometry::Resolution{72, 0.0}));
  CHECK(flag_of([&] { (void)build_damping_table(mirrored, mirror, newt, {20}); }) == "--table-mach");
  CHECK_THROWS_WITH(build_damping_table(mirrored, mirror, newt, {20}), Contains("no stable trim") && Contains("20"));
}

TEST_CASE("damping: a bad table file is an input error naming the file", "[damping][table]") {
  auto write = [](const std::string& name, const std::string& text) {
    const auto p = scratch(name);
    std::ofstream(p) << text;
    return p;
  };
  const std::string row5 = "5,14,-1.1,-0.2,-0.4,0.01,-0.39000000000000001\n";
  // A good one for contrast.
  CHECK(DampingTable::read(write("good.csv", std::string(kPreamble) + kHeaderRow + row5)).rows().size() == 1);

  CHECK_THROWS_WITH(DampingTable::read(scratch("missing.csv")), Contains("missing.csv"));
  CHECK_THROWS_WITH(DampingTable::read(write("header.csv", std::string(kPreamble) +
                                                               "mach,alpha_deg,CL_alpha,Cm_alpha,Cmq,Cmad,sum\n" + row5)),
                    Contains("header.csv") && Contains("line 4") && Contains("header"));
  CHECK_THROWS_WITH(DampingTable::read(write("order.csv", std::string(kPreamble) + kHeaderRow + row5 +
                                                              "3,14,-1.1,-0.2,-0.4,0.01,-0.39\n")),
                    Contains("order.csv") && Contains("line 6") && Contains("ascend"));
  CHECK_THROWS_WITH(DampingTable::read(write("equal.csv", std::string(kPreamble) + kHeaderRow + row5 + row5)),
                    Contains("equal.csv") && Contains("line 6"));
  CHECK_THROWS_WITH(DampingTable::read(write("subsonic.csv", std::string(kPreamble) + kHeaderRow +
                                                                 "0.8,14,-1.1,-0.2,-0.4,0.01,-0.39\n")),
                    Contains("subsonic.csv") && Contains("line 5"));
  CHECK_THROWS_WITH(DampingTable::read(write("number.csv", std::string(kPreamble) + kHeaderRow +
                                                               "5,14,-1.1,x,-0.4,0.01,-0.39\n")),
                    Contains("number.csv") && Contains("line 5") && Contains("'x'"));
  CHECK_THROWS_WITH(DampingTable::read(write("fields.csv", std::string(kPreamble) + kHeaderRow + "5,14,-1.1\n")),
                    Contains("fields.csv") && Contains("line 5"));
  CHECK_THROWS_WITH(DampingTable::read(write("sum.csv", std::string(kPreamble) + kHeaderRow +
                                                            "5,14,-1.1,-0.2,-0.4,0.01,-0.49\n")),
                    Contains("sum.csv") && Contains("line 5") && Contains("Cmq_plus_Cmalphadot_cV"));
  CHECK_THROWS_WITH(DampingTable::read(write("magic.csv", std::string(kHeaderRow) + row5)),
                    Contains("magic.csv") && Contains("# capsule damping table 1"));
  CHECK_THROWS_WITH(DampingTable::read(write("aero.csv", "# capsule aero table 1\n" + std::string(kHeaderRow) + row5)),
                    Contains("aero.csv"));
  CHECK_THROWS_WITH(DampingTable::read(write("noref.csv", "# capsule damping table 1\n" + std::string(kHeaderRow) + row5)),
                    Contains("noref.csv") && Contains("reference"));
  CHECK_THROWS_WITH(DampingTable::read(write("badref.csv", "# capsule damping table 1\n# ref_area_m2 = 0, ref_length_m = 1, "
                                                           "moment_ref_m = 0 0 0\n" + std::string(kHeaderRow) + row5)),
                    Contains("badref.csv") && Contains("reference"));
  CHECK_THROWS_WITH(DampingTable::read(write("empty.csv", std::string(kPreamble) + kHeaderRow)),
                    Contains("empty.csv") && Contains("no data rows"));
}
