// What-if studies (issue 8, secs. 2 and 4): a CG sweep against direct trim runs, the shoulder
// rounding of TR-651 Fig. 6.7 against the physics, the CG-bias sensitivity of sec. 6.2 against
// the closed form of the heat shield and the report's figure, the deorbit study against the
// report's worked example, and the program's contract (outputs, exit 3 on bad input).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "capsule/common/angles.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/reference/newtonian.hpp"
#include "capsule/aero/trim.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/studies/whatif.hpp"
#include "../support/run_program.hpp"
#include "sweep_axes.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using capsule::studies::SweepAxis;

namespace {

using capsule::kPi;
using capsule::kDeg;
constexpr int kSegments = 72;  // coarse meshes keep the suite fast; every check below allows for them

capsule::studies::WhatIfCase gemini_case(const std::string& shape = "gemini") {
  capsule::studies::WhatIfCase c;
  c.body.shape = shape;
  c.body.resolution.azimuthal_segments = kSegments;
  c.aero = capsule::aero::case_preset("gemini");
  c.damping.enabled = false;
  return c;
}

SweepAxis shape_axis(const std::string& parameter, std::vector<double> values) {
  SweepAxis a;
  a.kind = SweepAxis::Kind::shape_parameter;
  a.parameter = parameter;
  a.key = capsule::studies::sweep_key(parameter);
  a.values = std::move(values);
  return a;
}

// ---- the real program ------------------------------------------------------------------------

using capsule::test::cg_axis;
using capsule::test::count_lines;
using capsule::test::Run;
using capsule::test::slurp;

// This file's scratch folder (tests/support/run_program.hpp: removed when the test ends).
const fs::path& scratch_dir() { return capsule::test::scratch_dir("whatif"); }
Run run(const std::string& args) { return capsule::test::run_capsule(args); }
fs::path write_file(const std::string& name, const std::string& bytes) {
  return capsule::test::write_file(scratch_dir() / name, bytes);
}

}  // namespace

// A CG what-if evaluates every scan attitude's geometry once for all CGs (moment transfer inside
// aero::evaluate) and refines each CG's own root. Why 1e-9 deg: both paths run the same TOMS 748
// iteration on C_m values computed by the same evaluate() of the same attitude geometry with the
// same Reference, so they agree bitwise unless the geometry itself differed between the shared
// (parallel) scan and a fresh solver's; a difference at the rounding level of C_m (1e-16) moves a
// root by 1e-16 / |C_m_alpha| ~ 1e-15 rad, far inside 1e-9 deg (1.7e-11 rad). A real algorithmic
// difference (another scan, another tolerance) would show at the root tolerance, 1e-7 rad = 6e-6
// deg, and fail.
TEST_CASE("whatif: a CG sweep reproduces the trims of direct runs", "[whatif]") {
  constexpr double kTrimTolDeg = 1e-9;
  constexpr double kCoefTol = 1e-12;
  auto c = gemini_case();
  c.sweep = {cg_axis(SweepAxis::Kind::cg_x, {-1.20, -1.145, -1.09}), cg_axis(SweepAxis::Kind::cg_z, {0.0, 0.02, 0.038, 0.05})};
  const auto r = capsule::studies::run_whatif(c);
  REQUIRE(r.points.size() == 12);
  REQUIRE(r.meshes_built == 1);

  std::size_t direct_attitudes = 0;
  for (const auto& p : r.points) {
    // A fresh mesh, a fresh solver and the library's own trim search at this CG.
    const capsule::aero::NewtonianSolver solver(
        capsule::geometry::generate_shape("gemini", {}, c.body.resolution), c.shadow);
    capsule::aero::AeroCase direct = c.aero;
    direct.ref.point_B = p.cg_B;
    const auto trims = capsule::aero::find_trims(solver, 0.0, direct, c.trim);
    direct_attitudes += static_cast<std::size_t>(std::ceil((c.trim.alpha_max_rad - c.trim.alpha_min_rad) / c.trim.scan_step_rad)) + 1;
    CAPTURE(p.cg_B.x(), p.cg_B.z());
    REQUIRE(trims.primary.has_value());
    const auto& t = trims.trims[*trims.primary];
    REQUIRE(p.trimmed);
    CHECK(p.stable);
    CHECK(p.trims_found == trims.trims.size());
    CHECK(p.alpha_trim_rad / kDeg == Approx(t.alpha_rad / kDeg).epsilon(0).margin(kTrimTolDeg));
    CHECK(p.CD == Approx(t.result.total.CD).epsilon(0).margin(kCoefTol));
    CHECK(p.CL == Approx(t.result.total.CL).epsilon(0).margin(kCoefTol));
    CHECK(p.Cm_alpha == Approx(t.derivatives.Cm_alpha).epsilon(0).margin(kCoefTol));
    CHECK(p.CL_alpha == Approx(t.derivatives.CL_alpha).epsilon(0).margin(kCoefTol));
    // On the axis the trim is alpha = 0, to the root tolerance (1e-7 rad) and the float rounding
    // of the panels (C_m(0) ~ 1e-8, a root offset ~ 1e-7 rad): 1e-6 rad.
    if (p.cg_B.z() == 0.0) CHECK(std::abs(p.alpha_trim_rad) < 1e-6);
  }
  // The scan was shared: far fewer attitudes than the direct runs' scans alone.
  CAPTURE(r.attitudes_evaluated, direct_attitudes);
  CHECK(r.attitudes_evaluated < direct_attitudes / 2);
}

// The shoulder rounding of Fig. 6.7 on the Gemini preset (sharp to 0.15 m), modified Newtonian.
// Why monotone: in Newtonian flow each element force is normal to the surface, so on the
// spherical heat shield every element force points at the sphere's centre and the resultant
// acts there (the centre of pressure, 3.658 m behind the nose, 2.5 m behind the CG). A torus of
// radius r_s replaces the cap's rim; its element forces point at the torus's own centre line,
// near the rim, far forward of the sphere's centre: the windward rounding moves the centre of
// pressure forward (the report: "the CP moves forward"), the more the larger r_s. With the CG
// fixed (1.145 m, 0.038 m) the line of action through the CP must tilt by tan(delta) =
// z_cg / (x_cg - x_cp) to pass through the CG, more as x_cp nears x_cg, and it tilts more only at
// a larger alpha: the trim rises with r_s. The static margin x_cg - x_cp shrinks (sec. 6.2, Fig.
// 6.6: a CP further forward reduces the static margin), so |C_m_alpha| falls; and the rounding
// turns the outer surface away from the flow (a smaller sin^2 of its incidence) while the higher
// trim tilts the face, so C_D falls. Steps of 0.05 m move the trim by ~1.6 deg, far above the
// faceting noise of a 72-segment mesh (~0.01 deg).
TEST_CASE("whatif: shoulder rounding raises the trim and lowers C_D and the static margin monotonically", "[whatif]") {
  auto c = gemini_case();
  c.damping.enabled = true;  // the split-model experiment at each trim (newtonian afterbody)
  c.entry.enabled = true;
  c.sweep = {shape_axis("shoulder-radius", {0.0, 0.05, 0.10, 0.15})};
  const auto r = capsule::studies::run_whatif(c);
  REQUIRE(r.points.size() == 4);
  CHECK(r.meshes_built == 4);
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const auto& p = r.points[i];
    CAPTURE(i, p.alpha_trim_rad / kDeg, p.CD, p.Cm_alpha, p.L_over_D, p.Cmq_plus_Cmalphadot_cV());
    REQUIRE(p.trimmed);
    CHECK(p.stable);
    CHECK(p.Cmq_plus_Cmalphadot_cV() < 0.0);  // damped in pitch
    REQUIRE(p.entry.has_value());
    CHECK(p.entry->reached_end);
    CHECK(p.entry->max_deceleration_g > 1.0);
    CHECK(p.entry->heat_load_J_m2 > 0.0);
    if (i == 0) continue;
    const auto& q = r.points[i - 1];
    CHECK(p.alpha_trim_rad > q.alpha_trim_rad + 1.0 * kDeg);
    CHECK(p.CD < q.CD);
    CHECK(p.Cm_alpha > q.Cm_alpha);             // less negative: a smaller static margin
    CHECK(std::abs(p.L_over_D) > std::abs(q.L_over_D));
  }
}

// The CG-bias sensitivity of sec. 6.2, first where it has a closed form. The heat shield alone
// (the spherical-cap preset, R_n 3.658 m, R_max 1.143 m) in Newtonian flow has its resultant
// through the sphere's centre (x = -R_n) at every alpha the whole cap is wetted, so the trim for
// a CG at (x_cg, z_cg) solves z_cg = (x_cg + R_n) C_N(alpha) / C_A(alpha) with the closed-form
// C_A, C_N of aero::reference::spherical_cap (Cp_max cancels). Tolerance 0.05 deg: the faceted
// 72-segment cap's resultant differs from the smooth one's at the 1e-3 level (0.007 deg at 180
// segments, measured); the sensitivity is compared to 2 %.
TEST_CASE("whatif: the heat shield CG sensitivity equals the closed form", "[whatif]") {
  constexpr double kTrimTolDeg = 0.05;
  auto c = gemini_case("spherical-cap");
  const double R_n = 3.658, R_max = 1.143, x_cg = -1.145;
  c.aero.ref.point_B = {x_cg, 0.0, 0.038};
  const std::vector<double> z = {0.018, 0.028, 0.037, 0.038, 0.039, 0.048};
  c.sweep = {cg_axis(SweepAxis::Kind::cg_z, z)};
  c.curve_alpha_rad.clear();
  const auto r = capsule::studies::run_whatif(c);
  REQUIRE(r.points.size() == z.size());

  const double th = std::asin(R_max / R_n);
  auto closed_trim = [&](double zc) {
    double lo = 0.0, hi = 60.0 * kDeg;
    for (int i = 0; i < 200; ++i) {
      const double m = 0.5 * (lo + hi);
      const auto an = capsule::aero::reference::spherical_cap(1.0, th, m);
      ((x_cg + R_n) * an.CN / an.CA < zc ? lo : hi) = m;
    }
    return 0.5 * (lo + hi);
  };
  for (std::size_t i = 0; i < z.size(); ++i) {
    CAPTURE(z[i]);
    REQUIRE(r.points[i].trimmed);
    CHECK(r.points[i].stable);
    CHECK(r.points[i].alpha_trim_rad / kDeg == Approx(closed_trim(z[i]) / kDeg).epsilon(0).margin(kTrimTolDeg));
  }
  // The local sensitivity at the report's CG, deg per cm.
  const double what_if = (r.points[4].alpha_trim_rad - r.points[2].alpha_trim_rad) / kDeg / 0.2;
  const double closed = (closed_trim(0.039) - closed_trim(0.037)) / kDeg / 0.2;
  CAPTURE(what_if, closed);
  CHECK(what_if == Approx(closed).epsilon(0.02));
  CHECK(closed == Approx(4.11).epsilon(0.01));  // the closed form's own value (docs/whatif.md)
}

// Then the whole Gemini preset at the report's CG against the report's "nearly 5 deg per 1 cm"
// (sec. 6.2, read off its Fig. 6.9: one significant digit). Measured: 3.82 deg/cm (180 segments;
// the 72-segment mesh agrees to 1 %). The closed form of the report's own picture, the heat
// shield alone with its resultant through the centre of curvature, gives 4.11 deg/cm for the
// derived R_n = 3.658 m (docs/shapes.md; test above); above 13 deg the afterbody's restoring force stiffens the
// trim further, to 3.8. Even the closed form's small-alpha limit, (2 - s^2) / (s^2 (x_cg + R_n))
// with s = R_max / R_n, is 4.4 deg/cm; the closed form reaches 4.9 only for a flatter shield
// (R_n = 5 m). The band [3.5, 5.0] holds the measured value and the closed form, and excludes a
// factor-of-two error in the CG handling, without claiming the report's digit.
TEST_CASE("whatif: the Gemini CG-bias sensitivity against the 5 deg per cm of the report", "[whatif]") {
  auto c = gemini_case();
  c.sweep = {cg_axis(SweepAxis::Kind::cg_z, {0.036, 0.037, 0.038, 0.039, 0.040})};
  c.curve_alpha_rad.clear();
  const auto r = capsule::studies::run_whatif(c);
  const double slope_deg_per_cm = capsule::studies::trim_slope(r, 0) / kDeg / 100.0;
  CAPTURE(slope_deg_per_cm);
  CHECK(slope_deg_per_cm > 3.5);
  CHECK(slope_deg_per_cm < 5.0);
  CHECK(slope_deg_per_cm == Approx(3.82).epsilon(0.03));  // the value docs/whatif.md quotes
  CHECK(r.points[2].alpha_trim_rad / kDeg == Approx(16.36).epsilon(0).margin(0.1));  // the README's trim
}

// TR-651 chapter 3 through the study: the Gemini XII orbit with dV 97.6 m/s at phi* reproduces
// the verified sec. 3a and 4.1a values of docs/tr651.md (to their printed digits), and phi = 0 and 2 phi*
// the sec. 3b exact nT (2.25611, 2.28703 rad).
TEST_CASE("whatif: the deorbit study reproduces the optimal-phi example of the report", "[whatif]") {
  capsule::studies::DeorbitStudy s;
  s.dv_m_s = {97.6, 195.2};
  s.phi_rad = {std::nullopt, 0.0, 2 * 14.4256 * kDeg};
  const auto d = capsule::studies::run_deorbit_study(s);
  REQUIRE(d.size() == 6);
  const auto& o = d[0];
  CHECK(o.optimal);
  CHECK(o.phi_rad / kDeg == Approx(14.4256).epsilon(0).margin(5e-5));
  CHECK(o.euler_hill.T_s / 60 == Approx(31.3843).epsilon(0).margin(1e-4));
  CHECK(o.euler_hill.range_m / 1e3 == Approx(14312.1).epsilon(0).margin(0.1));
  CHECK(o.kepler_T_s / 60 == Approx(31.437).epsilon(0).margin(1e-3));
  CHECK(o.t_interface_s / 60 == Approx(22.4926).epsilon(0).margin(1e-4));
  CHECK(o.range_interface_m / 1e3 == Approx(10115.5).epsilon(0).margin(0.1));
  CHECK(o.gamma_interface_rad / kDeg == Approx(-1.38279).epsilon(0).margin(1e-3));
  CHECK(d[1].euler_hill.nT_rad == Approx(2.25611).epsilon(0).margin(1e-5));
  CHECK(d[2].euler_hill.nT_rad == Approx(2.28703).epsilon(0).margin(1e-5));
  // Twice the dV: a shorter, steeper arrival (sec. 3c).
  CHECK(d[3].euler_hill.T_s < o.euler_hill.T_s);
  CHECK(d[3].gamma_interface_rad < o.gamma_interface_rad);
}

TEST_CASE("whatif: bad cases are rejected by the library", "[whatif]") {
  auto c = gemini_case();
  c.sweep = {shape_axis("shoulder-radius", {})};
  CHECK_THROWS_WITH(c.validate(), Contains("shoulder_radius_m") && Contains("empty"));
  c.sweep = {shape_axis("cone-half-angle-deg", {20.0})};
  CHECK_THROWS_WITH(c.validate(), Contains("no parameter"));
  c.sweep = {shape_axis("shoulder-radius", {0.0, 2.0})};  // beyond the maximum radius
  CHECK_THROWS_WITH(c.validate(), Contains("shoulder_radius_m = 2"));
  c.sweep = {};
  c.body.shape = "gemeni";
  CHECK_THROWS_WITH(c.validate(), Contains("gemeni"));
}

// ---- the program -----------------------------------------------------------------------------

TEST_CASE("whatif: the program writes the table and the JSON and the figures", "[whatif]") {
  const fs::path cs = write_file("small_whatif.toml", R"(title = "small"
case = "gemini"
[body]
shape = "gemini"
segments = 36
[sweep]
shoulder_radius_m = [0.0, 0.1]
cg_z_m = { start = 0.030, stop = 0.046, count = 3 }
[damping]
enabled = false
[entry]
enabled = true
[deorbit]
dv_mps = [97.6]
phi_deg = ["optimal", 0, 20]
)");
  const fs::path dir = scratch_dir() / "small_out";
  const Run r = run("whatif " + cs.string() + " -o " + dir.string());
  CAPTURE(r.err, r.out);
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());  // no progress: stderr is not a terminal
  for (const char* f : {"whatif.csv", "whatif.json", "whatif_cm_alpha.csv", "whatif_trim.png", "whatif_cm_alpha.png",
                        "whatif_deorbit.csv", "whatif_deorbit.png"})
    CHECK(fs::is_regular_file(dir / f));
  // No temporaries: the one dot file is the job's lock (docs/whatif.md, "one run per folder").
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != ".lock") CHECK(e.path().filename().string().front() != '.');
  const std::string csv = slurp(dir / "whatif.csv");
  CHECK(count_lines(csv) == 7);
  CHECK_THAT(csv, Contains("shoulder_radius_m,cg_x_m,cg_y_m,cg_z_m") && Contains("alpha_trim_deg") && Contains("max_q_Pa"));
  const auto j = nlohmann::json::parse(slurp(dir / "whatif.json"));
  CHECK(j["program"] == "capsule");
  CHECK(j["version"].is_string());
  // The source the program was built from, as `capsule version` names it.
  CHECK(j["source_identity"] == nlohmann::json::parse(run("version --json").out)["source_identity"]);
  CHECK(j["command"].dump().find("whatif") != std::string::npos);
  CHECK(j["points"].size() == 6);
  CHECK(j["case"]["sweep"]["cg_z_m"].size() == 3);
  CHECK(j["deorbit"].size() == 3);
  CHECK(j["points"][0]["entry"]["max_q_Pa"].get<double>() > 0.0);

  // --json: exactly one JSON object on stdout.
  const Run js = run("whatif " + cs.string() + " -o " + dir.string() + " --json --no-plots");
  REQUIRE(js.code == 0);
  const auto k = nlohmann::json::parse(js.out);
  CHECK(k["points"].size() == 6);
}

TEST_CASE("whatif: bad input exits 3 with one line naming the file and the key", "[whatif]") {
  const std::string good_body = "case = \"gemini\"\n[body]\nshape = \"gemini\"\nsegments = 36\n";
  struct Bad {
    std::string name, text, args, expect1, expect2;
  };
  const fs::path plain = write_file("plain_file", "not a folder");
  const std::vector<Bad> cases = {
      // An unknown key: its line (toml++'s source position) and the key.
      {"unknown_key.toml", good_body + "[sweep]\ncg_z_m = [0.03]\nshoulder_radius_m = [0.1]\nnonsense_m = 3\n", "",
       "unknown_key.toml:8:", "nonsense_m"},
      {"unknown_table.toml", good_body + "[sweeep]\ncg_z_m = [0.03]\n", "", "unknown_table.toml:5:", "sweeep"},
      {"unknown_body_key.toml", "case = \"gemini\"\n[body]\nshape = \"gemini\"\nsegmentz = 36\n", "",
       "unknown_body_key.toml:4:", "segmentz"},
      {"syntax.toml", good_body + "[sweep]\ncg_z_m = [0.03,\n", "", "syntax.toml:6:", "TOML"},
      // A missing mesh, an unknown shape, a parameter the preset does not have.
      {"missing_mesh.toml", "case = \"gemini\"\n[body]\nmesh = \"no_such_mesh.stl\"\n", "", "no_such_mesh.stl", ":3:"},
      {"unknown_shape.toml", "case = \"gemini\"\n[body]\nshape = \"gemeni\"\n", "", "gemeni", ":3:"},
      {"no_param.toml", "case = \"gemini\"\n[body]\nshape = \"sphere\"\n[sweep]\nshoulder_radius_m = [0.1]\n", "",
       "shoulder_radius_m", ":5:"},
      // Empty ranges.
      {"empty_list.toml", good_body + "[sweep]\nshoulder_radius_m = []\n", "", "shoulder_radius_m", "empty range"},
      {"empty_range.toml", good_body + "[sweep]\ncg_z_m = { start = 0.05, stop = 0.03, step = 0.01 }\n", "", "cg_z_m",
       "empty range"},
      {"zero_count.toml", good_body + "[sweep]\ncg_x_m = { start = -1.2, stop = -1.1, count = 0 }\n", "", "cg_x_m",
       "empty range"},
      // An impossible body at one point of the sweep.
      {"too_round.toml", good_body + "[sweep]\nshoulder_radius_m = [0.0, 1.5]\n", "", "shoulder_radius_m = 1.5",
       "too_round.toml"},
      // An output folder that cannot be written: a path under a regular file.
      {"unwritable.toml", good_body + "[sweep]\ncg_z_m = [0.03]\n", "-o " + (plain / "sub").string(), "-o", "plain_file"},
  };
  for (const auto& b : cases) {
    const fs::path p = write_file(b.name, b.text);
    const fs::path out = scratch_dir() / ("out_" + b.name);
    const std::string args = "whatif " + p.string() + " " + (b.args.empty() ? "-o " + out.string() : b.args);
    const Run r = run(args);
    CAPTURE(b.name, args, r.err);
    CHECK(r.code == 3);
    CHECK(count_lines(r.err) == 1);
    CHECK_THAT(r.err, Contains(b.expect1) && Contains(b.expect2));
    CHECK(!fs::exists(out));  // nothing written, not even the folder
  }
  const Run missing = run("whatif " + (scratch_dir() / "no_such_case.toml").string());
  CHECK(missing.code == 3);
  CHECK_THAT(missing.err, Contains("no_such_case.toml"));
}
