// The what-if's pitch motion along each point's entry (issue 18, point 2; docs/whatif.md "[pitch]"):
// each point's envelope against `capsule pitch`'s own flow (studies::fly_pitch) given that
// point's derivatives, the adiabatic (WKB) amplitude law of an undamped oscillator along the
// entry, the campaign examples read and run, and the case reader's [pitch] section.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "capsule/aero/cases.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/dynamics/pitch.hpp"
#include "capsule/dynamics/pitch_scenario.hpp"
#include "capsule/dynamics/point_mass.hpp"
#include "capsule/studies/case.hpp"
#include "capsule/studies/pitch.hpp"
#include "capsule/studies/whatif.hpp"
#include "../support/run_program.hpp"
#include "sweep_axes.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using capsule::kDeg;
using capsule::studies::SweepAxis;
using capsule::test::cg_axis;

namespace {

const fs::path kExamples = fs::path(CAPSULE_SOURCE_DIR) / "examples";

capsule::studies::Case read_text(const std::string& text) {
  return capsule::studies::read_case_text(text, "pitch.toml", fs::path("."), capsule::studies::CaseJob::whatif);
}

// The header of whatif.csv before the pitch columns (a case with the entry, without [pitch]).
constexpr const char* kHeaderWithEntry =
    "point,cg_x_m,cg_y_m,cg_z_m,trims_found,trimmed,stable,alpha_trim_deg,CL,CD,L_over_D,Cm_alpha_per_rad,"
    "CL_alpha_per_rad,Cm_alpha_error_per_rad,x_cp_minus_cg_m,Cmq_cV,Cmalphadot_cV,Cmq_plus_Cmalphadot_cV,"
    "entry_reached_end,ballistic_coefficient_m2_kg,lift_up_L_over_D,max_deceleration_g,max_load_factor_g,"
    "t_max_deceleration_s,max_q_Pa,t_max_q_s,altitude_max_q_km,max_heat_flux_W_m2,heat_load_J_m2,entry_duration_s,"
    "range_earth_km";

}  // namespace

// Two paths to one number. The what-if flies each point's pitch motion along that point's own
// entry (fly_point_pitch: its B and L/D tabulated against Mach). With the Newtonian Cp_max (no
// Mach dependence) and the zero leeward law that table has one row, so the path is the point
// mass with constant B and L/D, which is what `capsule pitch` flies given B and ld; lift up
// throughout is its bank program with the roll never starting. fly_pitch is given the point's
// C_m_alpha, C_L_alpha, C_mq + C_malphadot (cmq_plus_cmalphadot) and trim (in degrees), its mass
// and the same altitudes, atmosphere and inclination. Both then run the same path integration,
// the same linear integrator and the same analysis on the same numbers; the only difference is
// the trim's round trip through degrees (one ulp of ~0.3 rad), which moves every alpha sample,
// and so every extremum, by ~1e-16 rad. 1e-9 relative (and 1e-12 absolute for the zetas, of
// order 1e-3) is far above that and far below any modelling difference: another path (Mach-
// dependent B), another split of the damping between C_mq and C_malphadot, or another sampling
// would show at 1e-4 or more.
TEST_CASE("whatif pitch: each point's envelope is capsule pitch's run with that point's derivatives", "[whatif][pitch]") {
  capsule::studies::WhatIfCase c;
  c.body.shape = "gemini";
  c.body.resolution.azimuthal_segments = 48;
  c.aero = capsule::aero::case_preset("gemini");
  c.aero.flow.cp_max_law = capsule::aero::CpMaxLaw::newtonian;
  c.damping.enabled = true;
  c.entry.enabled = true;
  c.pitch.enabled = true;
  c.pitch.amplitude0_deg = 8.0;
  c.curve_alpha_rad.clear();
  c.sweep = {cg_axis(SweepAxis::Kind::cg_x, {-1.195, -1.145}), cg_axis(SweepAxis::Kind::cg_z, {0.028, 0.048})};
  const auto r = capsule::studies::run_whatif(c);
  REQUIRE(r.points.size() == 4);
  for (const auto& p : r.points) {
    CAPTURE(p.cg_B.x(), p.cg_B.z());
    REQUIRE(p.stable);
    REQUIRE(p.entry);
    REQUIRE(p.entry->reached_end);
    REQUIRE(p.pitch);
    capsule::studies::PitchScenario s;
    s.cm_alpha = p.Cm_alpha;
    s.cl_alpha = p.CL_alpha;
    s.cmq_sum = p.Cmq_plus_Cmalphadot_cV();
    s.alpha_trim_deg = p.alpha_trim_rad / kDeg;
    s.ballistic_coefficient_m2_kg = p.entry->ballistic_coefficient_m2_kg;
    s.ld = p.entry->lift_up_L_over_D;
    s.roll_start_s = 1e6;  // lift up throughout, as the what-if's entry
    s.mass_kg = c.entry.mass_kg;
    s.amplitude0_deg = c.pitch.amplitude0_deg;
    s.entry_altitude_m = c.entry.entry_altitude_m;
    s.end_altitude_m = c.entry.end_altitude_m;
    s.inclination_deg = c.entry.inclination_rad / kDeg;
    s.atmosphere = c.entry.atmosphere;
    s.fit_window_s = c.pitch.fit_window_s;
    const capsule::studies::PitchRun run = capsule::studies::fly_pitch(s);
    const nlohmann::json& j = run.json;
    const auto& q = *p.pitch;
    CHECK(q.alpha_amplitude_at_max_q_rad / kDeg == Approx(j["alpha_amplitude_at_max_q_deg"].get<double>()).epsilon(1e-9));
    CHECK(q.alpha_amplitude_at_end_rad / kDeg == Approx(j["alpha_amplitude_at_end_deg"].get<double>()).epsilon(1e-9));
    CHECK(q.omega_n_at_max_q_rad_s == Approx(j["omega_n_at_max_q_rad_s"].get<double>()).epsilon(1e-9));
    CHECK(q.zeta_at_max_q == Approx(j["zeta_at_max_q"].get<double>()).epsilon(1e-9).margin(1e-12));
    CHECK(q.equivalent_zeta_after_max_q == Approx(j["equivalent_zeta_after_max_q"].get<double>()).epsilon(1e-9).margin(1e-12));
    CHECK(q.divergent == j["divergent"].get<bool>());
    CHECK(q.thruster_angular_impulse_Nms == 0.0);
    // The largest amplitude after max q, from fly_pitch's own envelope.
    const double t_mq = j["t_max_q_s"].get<double>();
    double worst = std::max(run.analysis.amplitude_at_max_q_rad, run.analysis.amplitude_at_end_rad);
    for (const auto& e : run.analysis.envelope)
      if (e.time_s >= t_mq) worst = std::max(worst, e.amplitude_rad);
    CHECK(q.alpha_amplitude_max_after_max_q_rad == Approx(worst).epsilon(1e-9));
    CHECK(q.alpha_amplitude_max_after_max_q_rad >= q.alpha_amplitude_at_end_rad);
    // The point's derivatives are what the run was flown with.
    CHECK(j["derivatives_at_max_q"]["Cm_alpha_per_rad"].get<double>() == p.Cm_alpha);
    CHECK(j["derivatives_at_max_q"]["Cmq_cV"].get<double>() == p.Cmq_plus_Cmalphadot_cV());
  }
}

// The closed form. With C_L_alpha = C_mq = C_malphadot = 0 the linear model (6.7)-(6.9) is the
// undamped oscillator Delta alpha'' + omega_n(t)^2 Delta alpha = 0 exactly (a = k2 = k3 = 0, so
// Delta Gamma stays 0 and theta = Delta alpha), with omega_n^2 = -(S q c/I_y) C_m_alpha (6.13).
// Its adiabatic invariant E/omega_n is conserved while omega_n varies slowly (the slowly-varying,
// WKB, envelope of docs/pitch.md with zeta = 0): the amplitude goes as omega_n^(-1/2), i.e. as
// q^(-1/4). So along any entry A(end)/A(max q) = (q_max/q_end)^(1/4), and A(max q)/A(t_a) =
// (q(t_a)/q_max)^(1/4) from any instant t_a where the variation is already slow. The local
// amplitude departs from that law by the order of the slowness eps = |d omega_n/dt|/omega_n^2
// over the interval (zero at max q; at most 0.05 at the anchor by its definition); the test
// measures eps's largest value over each interval and uses it as the tolerance, plus 1e-3 for the
// envelope's estimate (the half swing between extrema interpolated linearly over a half period,
// relative error of order (pi/omega_n)^2 |A''/A|/8 < 1e-4 here). Measured: eps 0.027 from max q
// to 15 km and 0.05 from the anchor; the ratios agree to 0.15 % and 0.06 %.
TEST_CASE("whatif pitch: undamped, the envelope follows the adiabatic q^(-1/4) law along the entry", "[whatif][pitch]") {
  capsule::studies::PitchStudy s;
  s.enabled = true;
  s.amplitude0_deg = 5.0;
  const capsule::studies::EntryStudy e;  // the Gemini XII entry, 90 to 15 km, US76
  const capsule::aero::Reference ref = capsule::aero::case_preset("gemini").ref;
  const capsule::dynamics::ConstantAerodynamics path(1.46045e-3, 0.19);  // the report's B and L/D, lift up
  capsule::dynamics::PitchDerivatives d;
  d.alpha_trim_rad = 13.0 * kDeg;
  d.Cm_alpha = -0.2;
  d.CL_alpha = 0.0;
  d.Cmq_cV = d.Cmalphadot_cV = d.Cm_thetaddot = 0.0;
  capsule::dynamics::PitchRun run;
  capsule::dynamics::PitchAnalysis an;
  const auto out = capsule::studies::fly_point_pitch(s, e, ref, path, d, &run, &an);
  const double q_max = run.history[an.max_q_index].dynamic_pressure_Pa, q_end = run.final.dynamic_pressure_Pa;
  CAPTURE(q_max, q_end, out.alpha_amplitude_at_max_q_rad / kDeg, out.alpha_amplitude_at_end_rad / kDeg);
  REQUIRE(q_end < q_max);
  CHECK(out.zeta_at_max_q == 0.0);  // (6.14 corrected): a - k2 - k3 = 0 exactly
  // The slowness eps over [i0, i1] of the history, from 1-s differences of omega_n.
  const auto slowness = [&run](std::size_t i0, std::size_t i1) {
    const auto& h = run.history;
    const std::size_t step = 50;  // 1 s at the 0.02-s sampling
    double eps = 0.0;
    for (std::size_t i = i0; i + step <= i1; ++i) {
      const double w = 0.5 * (h[i].omega_n_rad_s + h[i + step].omega_n_rad_s);
      const double dw = (h[i + step].omega_n_rad_s - h[i].omega_n_rad_s) / (h[i + step].time_s - h[i].time_s);
      eps = std::max(eps, std::abs(dw) / (w * w));
    }
    return eps;
  };
  const std::size_t i_mq = an.max_q_index, i_end = run.history.size() - 1;
  const double eps_descent = slowness(i_mq, i_end);
  CAPTURE(eps_descent);
  CHECK(eps_descent < 0.05);
  CHECK(out.alpha_amplitude_at_end_rad / out.alpha_amplitude_at_max_q_rad ==
        Approx(std::pow(q_max / q_end, 0.25)).epsilon(eps_descent + 1e-3));
  REQUIRE(an.anchor);
  const double t_a = an.anchor->time_s;
  const auto at_anchor = std::find_if(run.history.begin(), run.history.end(),
                                      [t_a](const capsule::dynamics::PitchSample& x) { return x.time_s >= t_a; });
  REQUIRE(at_anchor != run.history.end());
  const double eps_rise = slowness(static_cast<std::size_t>(at_anchor - run.history.begin()), i_mq);
  CAPTURE(eps_rise);
  CHECK(eps_rise <= 0.05 + 1e-3);
  CHECK(out.alpha_amplitude_at_max_q_rad / an.anchor->amplitude_rad ==
        Approx(std::pow(at_anchor->dynamic_pressure_Pa / q_max, 0.25)).epsilon(eps_rise + 1e-3));
  // Growth by falling q alone is what the report's "divergent" flags (the end's amplitude above
  // max q's), and the largest amplitude after max q is then the end's.
  CHECK(out.divergent);
  CHECK(out.alpha_amplitude_max_after_max_q_rad == Approx(out.alpha_amplitude_at_end_rad).epsilon(1e-12));
}

TEST_CASE("whatif pitch: the campaign examples read, and the small one runs with its point count", "[whatif][pitch][examples]") {
  using capsule::studies::read_case;
  using capsule::studies::CaseJob;
  const auto big = read_case(kExamples / "gemini_campaign.toml", kExamples, CaseJob::whatif);
  CHECK(big.whatif.num_points() == 625);  // 5 nose radii x 5 shoulder radii x 5 x 5 CGs
  CHECK(big.whatif.sweep.size() == 4);
  CHECK(big.whatif.pitch.enabled);
  CHECK(big.whatif.entry.enabled);
  CHECK(big.whatif.damping.enabled);

  const auto small = read_case(kExamples / "gemini_campaign_small.toml", kExamples, CaseJob::whatif);
  REQUIRE(small.whatif.num_points() == 16);
  // The same axes, in the same order, as the campaign.
  REQUIRE(small.whatif.sweep.size() == big.whatif.sweep.size());
  for (std::size_t k = 0; k < big.whatif.sweep.size(); ++k) CHECK(small.whatif.sweep[k].key == big.whatif.sweep[k].key);
  const auto r = capsule::studies::run_whatif(small.whatif);
  REQUIRE(r.points.size() == 16);
  CHECK(r.meshes_built == 4);
  for (const auto& p : r.points) {
    CAPTURE(p.shape.at("nose-radius"), p.shape.at("shoulder-radius"), p.cg_B.x(), p.cg_B.z());
    REQUIRE(p.stable);
    REQUIRE(p.pitch);
    // The envelope is a positive angle within the release's order (the release is 10 deg; the
    // Newtonian damping is slightly negative, docs/pitch.md, so it may grow after max q).
    CHECK(p.pitch->alpha_amplitude_at_max_q_rad > 0.0);
    CHECK(p.pitch->alpha_amplitude_at_max_q_rad < 10.0 * kDeg);
    CHECK(p.pitch->alpha_amplitude_max_after_max_q_rad >= p.pitch->alpha_amplitude_at_max_q_rad);
    CHECK(p.pitch->omega_n_at_max_q_rad_s > 0.0);
    CHECK(std::isfinite(p.pitch->zeta_at_max_q));
    CHECK(std::isnan(p.pitch->thruster_on_time_s) == false);
  }
}

TEST_CASE("whatif pitch: the program's outputs carry the envelope, and a case without [pitch] is unchanged",
          "[whatif][pitch][program]") {
  const fs::path dir = capsule::test::scratch_dir("whatif_pitch");
  const std::string base = R"(case = "gemini"
[body]
shape = "gemini"
segments = 36
[sweep]
cg_z_m = [0.028, 0.038]
[curves]
enabled = false
[entry]
mach = [5, 20]
)";
  const fs::path without = capsule::test::write_file(dir / "without.toml", base);
  const fs::path with = capsule::test::write_file(dir / "with.toml", base + "[pitch]\namplitude0_deg = 10\n");
  const auto r0 = capsule::test::run_capsule("whatif " + capsule::test::sh_quote(without.string()) + " -o " +
                                             capsule::test::sh_quote((dir / "out0").string()) + " --no-plots");
  REQUIRE(r0.code == 0);
  const auto r1 = capsule::test::run_capsule("whatif " + capsule::test::sh_quote(with.string()) + " -o " +
                                             capsule::test::sh_quote((dir / "out1").string()) + " --no-plots");
  REQUIRE(r1.code == 0);
  const std::string csv0 = capsule::test::slurp(dir / "out0" / "whatif.csv");
  const std::string csv1 = capsule::test::slurp(dir / "out1" / "whatif.csv");
  CHECK(csv0.substr(0, csv0.find('\n')) == kHeaderWithEntry);
  CHECK(csv1.substr(0, csv1.find('\n')) ==
        std::string(kHeaderWithEntry) +
            ",pitch_omega_n_at_max_q_rad_s,pitch_zeta_at_max_q,pitch_alpha_amplitude_at_max_q_deg,"
            "pitch_alpha_amplitude_at_end_deg,pitch_alpha_amplitude_max_after_max_q_deg,pitch_equivalent_zeta_after_max_q,"
            "pitch_divergent,pitch_thruster_on_time_s,pitch_thruster_angular_impulse_Nms");
  // Every existing column is the same, value for value: the pitch columns are appended.
  const auto rows = [](const std::string& s) {
    std::vector<std::string> out;
    std::size_t b = 0;
    for (std::size_t e; (e = s.find('\n', b)) != std::string::npos; b = e + 1) out.push_back(s.substr(b, e - b));
    return out;
  };
  const auto a = rows(csv0), b = rows(csv1);
  REQUIRE(a.size() == 3);
  REQUIRE(b.size() == 3);
  for (std::size_t i = 1; i < a.size(); ++i) CHECK(b[i].starts_with(a[i] + ","));
  const auto j0 = nlohmann::json::parse(capsule::test::slurp(dir / "out0" / "whatif.json"));
  const auto j1 = nlohmann::json::parse(capsule::test::slurp(dir / "out1" / "whatif.json"));
  CHECK_FALSE(j0["case"].contains("pitch"));
  CHECK_FALSE(j0["points"][0].contains("pitch"));
  CHECK(j1["case"]["pitch"]["amplitude0_deg"] == 10.0);
  const auto& pj = j1["points"][1]["pitch"];
  for (const char* k : {"omega_n_at_max_q_rad_s", "zeta_at_max_q", "alpha_amplitude_at_max_q_deg", "alpha_amplitude_at_end_deg",
                        "alpha_amplitude_max_after_max_q_deg", "equivalent_zeta_after_max_q", "thruster_on_time_s",
                        "thruster_angular_impulse_Nms"}) {
    CAPTURE(k);
    CHECK(pj[k].is_number());
  }
  CHECK(pj["divergent"].is_boolean());
}

TEST_CASE("whatif pitch: the case reader's [pitch] section", "[whatif][pitch][case]") {
  const std::string base = "case = \"gemini\"\n[body]\nshape = \"gemini\"\nsegments = 24\n";
  const auto c = read_text(base + "[entry]\n[pitch]\namplitude0_deg = 5\ncontrol = \"rate-deadband:4:200\"\n"
                                  "output_interval_s = 0.05\nfit_window_s = 60\n");
  CHECK(c.whatif.pitch.enabled);
  CHECK(c.whatif.pitch.amplitude0_deg == 5.0);
  CHECK(c.whatif.pitch.control == "rate-deadband:4:200");
  CHECK(c.whatif.pitch.output_interval_s == 0.05);
  CHECK(c.whatif.pitch.fit_window_s == 60.0);
  CHECK_FALSE(c.whatif.pitch.Iy_kg_m2);
  CHECK_FALSE(read_text(base + "[entry]\n[pitch]\nenabled = false\n").whatif.pitch.enabled);
  CHECK_FALSE(read_text(base + "[entry]\n").whatif.pitch.enabled);

  using capsule::InputError;
  CHECK_THROWS_WITH(read_text(base + "[pitch]\n"), Contains("pitch.toml:5") && Contains("[pitch] needs a [body] and an [entry]"));
  CHECK_THROWS_WITH(read_text(base + "[entry]\n[pitch]\namplitude0_deg = 50\n"),
                    Contains("pitch.toml:7") && Contains("[pitch] amplitude0_deg: must lie in [-45, 45]"));
  CHECK_THROWS_WITH(read_text(base + "[entry]\n[pitch]\ncontrol = \"bang\"\n"), Contains("[pitch] control:"));
  CHECK_THROWS_WITH(read_text(base + "[entry]\n[pitch]\noutput_interval_s = 2\n"), Contains("[pitch] output_interval_s"));
  CHECK_THROWS_WITH(read_text(base + "[entry]\n[pitch]\nfit_window_s = 0\n"), Contains("[pitch] fit_window_s"));
  CHECK_THROWS_WITH(read_text(base + "[entry]\n[pitch]\namplitude = 5\n"), Contains("amplitude"));
  CHECK_THROWS_WITH(read_text(base + "[damping]\nenabled = false\n[entry]\n[pitch]\n"),
                    Contains("[pitch]") && Contains("[damping] enabled"));
}

// A campaign's figures: the families against each swept axis and the maps at the nominal point.
// The 3-axis grid of five values per CG axis once crashed the trim figure (its families spread
// one curve over an axis: a division by zero); it is drawn now, as are the small campaign's.
TEST_CASE("whatif pitch: a campaign draws its families and maps", "[whatif][pitch][program][plots]") {
  const fs::path dir = capsule::test::scratch_dir("whatif_pitch");
  const fs::path three = capsule::test::write_file(dir / "three.toml", R"(case = "gemini"
[body]
shape = "gemini"
segments = 24
[damping]
enabled = false
[curves]
enabled = false
[sweep]
shoulder_radius_m = [0.0, 0.1]
cg_x_m = { start = -1.245, stop = -1.045, step = 0.05 }
cg_z_m = { start = 0.018, stop = 0.058, step = 0.01 }
)");
  for (const auto& [file, out] : {std::pair{three, dir / "three"}, std::pair{kExamples / "gemini_campaign_small.toml", dir / "small"}}) {
    CAPTURE(file.string());
    const auto r = capsule::test::run_capsule("whatif " + capsule::test::sh_quote(file.string()) + " -o " +
                                              capsule::test::sh_quote(out.string()));
    REQUIRE(r.code == 0);
    const auto j = nlohmann::json::parse(capsule::test::slurp(out / "whatif.json"));
    const auto outputs = j["outputs"].get<std::vector<std::string>>();
    const auto has = [&outputs](const std::string& f) { return std::find(outputs.begin(), outputs.end(), f) != outputs.end(); };
    for (const char* f : {"whatif_trim.png", "whatif_family_shoulder_radius_m.png", "whatif_family_cg_x_m.png",
                          "whatif_family_cg_z_m.png", "whatif_map_cg.png"}) {
      CAPTURE(f);
      CHECK(has(f));
      CHECK(capsule::test::slurp(out / f).starts_with("\x89PNG"));
    }
  }
  CHECK(fs::exists(dir / "small" / "whatif_map_shape.png"));       // two shape axes
  CHECK(fs::exists(dir / "small" / "whatif_family_nose_radius_m.png"));
  CHECK_FALSE(fs::exists(dir / "three" / "whatif_map_shape.png"));  // one shape axis
}
