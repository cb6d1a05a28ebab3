// The `capsule` program's contract (DESIGN.md): exit codes 0 / 2 / 3, one clear line on
// stderr naming the file or flag, exactly one JSON object with --json, no half-written
// output. Runs the real executable.
#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "capsule/common/angles.hpp"
#include "capsule/aero/damping.hpp"
#include "capsule/aero/daveml.hpp"
#include "capsule/aero/flow.hpp"
#include "../reference/dynamic_references.hpp"
#include "../support/manifest.hpp"
#include "../support/run_program.hpp"
#include <pugixml.hpp>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
constexpr double kCliDeg = capsule::kDeg;

namespace {

using capsule::test::count_lines;
using capsule::test::Run;
using capsule::test::slurp;

// This file's scratch folder (tests/support/run_program.hpp: removed when the test ends).
constexpr capsule::test::ScratchFiles kScratch{"cli"};
const fs::path& scratch_dir() { return kScratch.dir(); }
fs::path write_file(const std::string& name, const std::string& bytes) { return kScratch.write(name, bytes); }
Run run(const std::string& args) { return capsule::test::run_capsule(args); }

// Each command exits 3 with one line on stderr that names the flag or file.
void expect_invalid_input(const std::vector<std::pair<std::string, std::string>>& cases) {
  for (const auto& [args, flag] : cases) {
    const Run r = run(args);
    CAPTURE(args, r.err);
    CHECK(r.code == 3);
    CHECK(count_lines(r.err) == 1);
    CHECK_THAT(r.err, Contains(flag));
  }
}

}  // namespace

TEST_CASE("cli: generate and check the Gemini mesh, JSON contract", "[cli]") {
  const fs::path mesh = scratch_dir() / "gemini.glb";
  const Run g = run("mesh generate gemini -o " + mesh.string() + " --json");
  REQUIRE(g.code == 0);
  const auto gj = nlohmann::json::parse(g.out);
  CHECK(gj["triangles"].get<int>() > 35000);

  const Run c = run("mesh check " + mesh.string() + " --mass 2178 --json");
  CAPTURE(c.err);
  REQUIRE(c.code == 0);
  const auto j = nlohmann::json::parse(c.out);  // exactly one object: parse fails on trailing text
  for (const char* key : {"triangles", "vertices", "closed", "manifold", "outward_oriented", "self_intersections",
                          "degenerate_faces", "area_m2", "volume_m3", "centroid_m", "inertia_kgm2", "parts", "bounds_m"}) {
    CAPTURE(key);
    CHECK(j.contains(key));
  }
  CHECK(j["closed"] == true);
  CHECK(j["manifold"] == true);
  CHECK(j["outward_oriented"] == true);
  CHECK(j["self_intersections"] == 0);
  CHECK(j["degenerate_faces"] == 0);
  CHECK(j["triangles"] == gj["triangles"]);
  CHECK(j["parts_from_file"] == true);  // GLB carries the parts
  CHECK(j["parts"]["heat_shield"].get<int>() > 0);
  CHECK(j["bounds_m"]["max"][0].get<double>() == Approx(0.0).margin(1e-9));
  CHECK(j["bounds_m"]["min"][0].get<double>() == Approx(-3.35).margin(1e-9));
  CHECK(j["inertia_kgm2"].size() == 3);
  CHECK(j["inertia_kgm2"][1].size() == 3);
  // The same volume the generator reported (one mesh, two paths through the file).
  CHECK(j["volume_m3"].get<double>() == Approx(gj["volume_m3"].get<double>()).epsilon(1e-6));
}

TEST_CASE("cli: bad files exit 3 with one line naming the file", "[cli]") {
  std::string binary_stl(84, '\0');
  binary_stl[80] = 10;  // claims 10 facets, has none: truncated
  std::string garbage(300, '\0');
  std::mt19937 rng(7);
  for (auto& ch : garbage) ch = static_cast<char>(rng() & 0xff);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"empty.stl", ""},
      {"truncated.stl", binary_stl},
      {"garbage.stl", garbage},
      {"nonnumeric.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 zero 0\nvertex 0 1 0\n"
                         "endloop\nendfacet\nendsolid x\n"},
      {"nan.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 nan 0\nvertex 0 1 0\n"
                  "endloop\nendfacet\nendsolid x\n"},
      {"inf.obj", "v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n"},
      {"mesh.xyz", "1 2 3\n"},
  };
  for (const auto& [name, bytes] : cases) {
    const fs::path p = write_file(name, bytes);
    const Run r = run("mesh check " + p.string());
    CAPTURE(name, r.err);
    CHECK(r.code == 3);
    CHECK(count_lines(r.err) == 1);
    CHECK_THAT(r.err, Contains(name));
    CHECK(r.out.empty());
  }
  const Run missing = run("mesh check " + (scratch_dir() / "does_not_exist.stl").string());
  CHECK(missing.code == 3);
  CHECK_THAT(missing.err, Contains("does_not_exist.stl"));
  CHECK(count_lines(missing.err) == 1);
}

TEST_CASE("cli: usage errors exit 2, impossible values exit 3", "[cli]") {
  const fs::path out = scratch_dir() / "never.stl";
  SECTION("usage") {
    for (const std::string& args : std::vector<std::string>{"", "mesh", "mesh generate", "mesh generate gemini", "mesh frobnicate",
                                   "mesh generate gemini -o " + out.string() + " --segments 64 --max-edge 0.1",
                                   "mesh generate sphere --shoulder-radius 0.1 -o " + out.string(),
                                   "mesh generate gemini -o " + (scratch_dir() / "x.xyz").string(),
                                   "mesh generate gemini --segments abc -o " + out.string(),
                                   "mesh check " + out.string() + " --mass 1 --density 2"}) {
      const Run r = run(args);
      CAPTURE(args, r.err);
      CHECK(r.code == 2);
      CHECK(count_lines(r.err) == 1);
    }
  }
  SECTION("invalid values") {
    for (const std::string& args : std::vector<std::string>{"mesh generate gemini --shoulder-radius 2 -o " + out.string(),
                                   "mesh generate gemini --nose-radius -1 -o " + out.string(),
                                   "mesh generate gemin -o " + out.string(),
                                   "mesh generate sphere --radius nan -o " + out.string()}) {
      const Run r = run(args);
      CAPTURE(args, r.err);
      CHECK(r.code == 3);
      CHECK(count_lines(r.err) == 1);
    }
  }
  CHECK_FALSE(fs::exists(out));  // nothing half-written
}

TEST_CASE("cli: --units, convert and repair", "[cli]") {
  const fs::path mm = scratch_dir() / "sphere_mm.stl";
  // A 1000 mm sphere written in metres as 1000 m, read back as mm: radius 1 m.
  REQUIRE(run("mesh generate sphere --radius 1000 --segments 32 -o " + mm.string()).code == 0);
  const Run c = run("mesh check " + mm.string() + " --units mm --json");
  REQUIRE(c.code == 0);
  const auto j = nlohmann::json::parse(c.out);
  CHECK(j["bounds_m"]["max"][1].get<double>() == Approx(1.0).epsilon(1e-6));  // float32 STL
  const fs::path obj = scratch_dir() / "sphere.obj";
  REQUIRE(run("mesh convert " + mm.string() + " " + obj.string() + " --units mm").code == 0);
  CHECK(fs::exists(obj));

  // A flipped triangle: check reports it, --repair fixes it and says so.
  const std::string tet_flipped =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 4 3\n";  // last face flipped
  const fs::path bad = write_file("tet_flipped.obj", tet_flipped);
  const fs::path fixed = scratch_dir() / "tet_fixed.obj";
  const Run r = run("mesh check " + bad.string() + " --repair -o " + fixed.string() + " --json");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const auto rj = nlohmann::json::parse(r.out);
  CHECK(rj["outward_oriented"] == false);
  CHECK(rj["repair"]["reoriented_faces"].get<int>() >= 1);
  CHECK(rj["repair"]["after"]["outward_oriented"] == true);
  const Run again = run("mesh check " + fixed.string() + " --json");
  REQUIRE(again.code == 0);
  CHECK(nlohmann::json::parse(again.out)["outward_oriented"] == true);
  CHECK(nlohmann::json::parse(again.out)["volume_m3"].get<double>() == Approx(1.0 / 6).epsilon(1e-12));
}

TEST_CASE("cli: aero JSON contract and CSV", "[cli][aero]") {
  const fs::path csv = scratch_dir() / "sphere.csv";
  const Run r = run("aero --shape sphere --segments 48 --mach 10 --alpha-deg 0:20:10,45 --beta-deg 0,5 "
                    "--ref-area 3.14159265 --ref-length 1 --cg -1,0,0 --csv " + csv.string() + " --json");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["cases"].size() == 8);  // 4 alphas x 2 betas
  CHECK(j["moment_reference_m"][0] == -1.0);
  for (const auto& c : j["cases"]) {
    for (const char* key : {"mach", "alpha_deg", "beta_deg", "CA", "CY", "CN", "Cl", "Cm", "Cn", "CL", "CD", "CC",
                            "L_over_D", "x_cp_m", "wetted_fraction", "parts"}) {
      CAPTURE(key);
      CHECK(c.contains(key));
    }
    // Sphere, modified Newtonian at M = 10: C_D = Cp_max / 2 = 0.91584, less the faceting
    // error of 48 segments, about (pi/48)^2 = 4.3e-3 relative.
    CHECK(c["CD"].get<double>() == Approx(1.8316709773875 / 2).epsilon(6e-3));
    CHECK(c["parts"].contains("heat_shield"));
  }
  const std::string text = slurp(csv);
  CHECK(text.rfind("mach,alpha_deg,beta_deg,part,CA", 0) == 0);
  CHECK(count_lines(text) == 1 + 8 * 3);  // header + (total + 2 parts) per case

  // Without --cg the moments are about the nose, and the summary says so.
  const Run nose = run("aero --shape sphere --segments 32 --mach 10 --alpha-deg 10 --ref-area 3.14 --ref-length 1");
  REQUIRE(nose.code == 0);
  CHECK_THAT(nose.out, Contains("about the nose"));
}

TEST_CASE("cli: trim --case gemini works as is", "[cli][aero]") {
  const Run r = run("trim --shape gemini --segments 96 --case gemini --mach 20 --json");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["trims"].size() >= 1);
  for (const char* key : {"alpha_deg", "stable", "CL", "CD", "L_over_D", "Cm_alpha_per_rad", "CL_alpha_per_rad", "x_cp_m"})
    CHECK(j["trims"][0].contains(key));
  CHECK(j["trim_alpha_deg"].get<double>() == Approx(17.0).margin(1.0));

  // The static derivatives at a given alpha, through `aero --derivatives`: the report's
  // C_m_alpha = -0.2 and C_L_alpha = -1.4 per rad at 13 deg, within 10 % (issue 3).
  const Run d = run("aero --shape gemini --segments 96 --case gemini --mach inf --alpha-deg 13 --derivatives --json");
  REQUIRE(d.code == 0);
  const auto dj = nlohmann::json::parse(d.out)["cases"][0];
  CHECK(dj["Cm_alpha_per_rad"].get<double>() == Approx(-0.2).epsilon(0.1));
  CHECK(dj["CL_alpha_per_rad"].get<double>() == Approx(-1.4).epsilon(0.1));
  CHECK(dj["mach"].is_null());
  CHECK(dj["mach_infinite"] == true);
}

TEST_CASE("cli: bad aerodynamic input exits 3 with one line naming the flag", "[cli][aero]") {
  const std::string base = "aero --shape sphere --segments 16 ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {base + "--mach 10 --alpha-deg nan --ref-area 1 --ref-length 1", "--alpha-deg"},
      {base + "--mach 10 --alpha-deg 200 --ref-area 1 --ref-length 1", "--alpha-deg"},
      {base + "--mach 10 --alpha-deg 10, --ref-area 1 --ref-length 1", "--alpha-deg"},
      {base + "--mach 10 --alpha-deg 0:10:-1 --ref-area 1 --ref-length 1", "--alpha-deg"},
      {base + "--mach 10 --alpha-deg 0 --beta-deg 95 --ref-area 1 --ref-length 1", "--beta-deg"},
      {base + "--mach 0.8 --alpha-deg 0 --ref-area 1 --ref-length 1", "--mach"},
      {base + "--mach 0.8 --cp-max modified --alpha-deg 0 --ref-area 1 --ref-length 1", "--mach"},
      {base + "--mach 10 --gamma 1 --alpha-deg 0 --ref-area 1 --ref-length 1", "--gamma"},
      {base + "--mach 10 --alpha-deg 0 --ref-area 0 --ref-length 1", "--ref-area"},
      {base + "--mach 10 --alpha-deg 0 --ref-area 1 --ref-length -2", "--ref-length"},
      {base + "--mach 10 --alpha-deg 0 --ref-area 1 --ref-length 1 --cg 1,2", "--cg"},
      {base + "--mach 10 --alpha-deg 0 --ref-area 1 --ref-length 1 --shadow subsample:0", "--shadow"},
      {"trim --shape gemini --segments 16 --case gemini --alpha-range-deg 30:10", "--alpha-range-deg"},
      {"aero " + write_file("empty.obj", "# nothing\n").string() + " --mach 10 --ref-area 1 --ref-length 1", "empty.obj"},
  };
  expect_invalid_input(cases);
  // Reference quantities are never guessed: a usage error.
  const Run no_ref = run(base + "--mach 10 --alpha-deg 0");
  CHECK(no_ref.code == 2);
}

TEST_CASE("cli: aero --vtk writes one surface per case, render writes the PNG", "[cli][aero]") {
  const fs::path dir = scratch_dir() / "vtk";
  const Run r = run("aero --shape gemini --segments 32 --case gemini --alpha-deg 10,20 --beta-deg 0,5 --vtk " +
                    dir.string());
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    CHECK(e.path().extension() == ".vtp");
    ++files;
  }
  CHECK(files == 4);
  const fs::path png = scratch_dir() / "g.png";
  const Run p = run("render --shape gemini --segments 48 --case gemini --alpha-deg 17 --size 320x240 -o " + png.string() +
                    " --json");
  CAPTURE(p.err);
  REQUIRE(p.code == 0);
  const auto j = nlohmann::json::parse(p.out);
  CHECK(j["width"] == 320);
  CHECK(j["height"] == 240);
  CHECK(fs::file_size(png) > 1000);
  const Run bad = run("render --shape gemini --segments 16 --case gemini --alpha-deg 17 --size 0x5 -o " + png.string());
  CHECK(bad.code == 3);
  CHECK_THAT(bad.err, Contains("--size"));
}

// ---- flight: deorbit, coast, entry, atmosphere (issue 4) --------------------------------------

namespace {
nlohmann::json json_of(const std::string& args) {
  const Run r = run(args);
  INFO(args << "\n" << r.err);
  REQUIRE(r.code == 0);
  return nlohmann::json::parse(r.out);
}
// Print precision of the recomputed values (docs/tr651.md): half a unit of the last digit.
Approx within(double v, double margin) { return Approx(v).epsilon(0).margin(margin); }
}  // namespace

TEST_CASE("cli: deorbit JSON contract, Gemini XII (sec. 3a, 4.1a)", "[cli][flight]") {
  const auto j = json_of("deorbit --json");
  for (const char* key : {"phi_opt_deg", "nT_rad", "T_min", "yT_km", "range_km", "dT_dV_eps_rad", "phi_limit_deg", "kepler"})
    CHECK(j.contains(key));
  CHECK(j["phi_opt_deg"].get<double>() == within(14.4256, 5e-5));
  CHECK(j["nT_rad"].get<double>() == within(2.191285, 5e-7));
  CHECK(j["T_min"].get<double>() == within(31.3843, 5e-5));
  CHECK(j["yT_km"].get<double>() == within(335.717, 5e-4));
  CHECK(j["range_km"].get<double>() == within(14312.1, 0.05));
  CHECK(j["dT_dV_eps_rad"].get<double>() == within(-2.2821, 5e-5));
  CHECK(j["phi_limit_deg"].get<double>() == within(38.06, 5e-3));
  const auto& k = j["kepler"];
  for (const char* key : {"T_min", "range_km", "e", "apogee_radius_km", "t_to_altitude_min"}) CHECK(k.contains(key));
  CHECK(k["T_min"].get<double>() == within(31.437, 5e-4));
  CHECK(k["range_km"].get<double>() == within(14339.1, 0.05));
  CHECK(k["e"].get<double>() == within(0.024470, 5e-7));
  CHECK(k["apogee_radius_km"].get<double>() == within(6653.42, 5e-3));
  CHECK(k["t_to_altitude_min"]["120"].get<double>() == within(19.878, 5e-4));
  CHECK(k["t_to_altitude_min"]["90"].get<double>() == within(22.493, 5e-4));
  // phi = 2 phi* (sec. 3b): nT 2.28703.
  const auto j2 = json_of("deorbit --phi-deg 28.8513 --json");
  CHECK(j2["nT_rad"].get<double>() == within(2.28703, 2e-5));
  // A circular orbit given by its height gives the same numbers as the mean height of the ellipse.
  CHECK(json_of("deorbit --altitude-km 273.91 --json")["T_min"].get<double>() == within(31.3843, 5e-5));
}

TEST_CASE("cli: a dV too small to reach the ground is an answer, not a NaN", "[cli][flight]") {
  const Run r = run("deorbit --dv-mps 50 --json");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK_FALSE(j["reaches_ground"].get<bool>());
  CHECK(j["phi_opt_deg"].is_null());
  CHECK(j["T_min"].is_null());
  CHECK(j["dv_min_mps"].get<double>() == within(79.686, 5e-3));
  CHECK_THAT(run("deorbit --dv-mps 50").out, Contains("does not reach the ground"));
  // Beyond the phi limit, too.
  CHECK_FALSE(json_of("deorbit --phi-deg 45 --json")["reaches_ground"].get<bool>());
}

TEST_CASE("cli: coast rows and the two-burn case", "[cli][flight]") {
  const auto j = json_of("coast --altitudes-km 120,90 --json");
  REQUIRE(j["rows"].size() == 2);
  const auto& r90 = j["rows"][1];
  for (const char* key : {"H_km", "V_kmps", "Vc_kmps", "w_kmps", "V_over_Vc", "Vrel_over_Vc", "gamma_deg", "gamma_rel_deg",
                          "t_min", "range_km"})
    CHECK(r90.contains(key));
  // Table 4.1, 90 km column (corrected where docs/tr651.md says so).
  CHECK(r90["V_kmps"].get<double>() == within(7.8661, 5e-5));
  CHECK(r90["Vc_kmps"].get<double>() == within(7.8502, 5e-5));
  CHECK(r90["w_kmps"].get<double>() == within(0.4085, 5e-5));
  CHECK(r90["V_over_Vc"].get<double>() == within(1.0020, 5e-5));
  CHECK(r90["Vrel_over_Vc"].get<double>() == within(0.9500, 5e-5));
  CHECK(r90["gamma_deg"].get<double>() == within(-1.3828, 5e-5));
  CHECK(r90["gamma_rel_deg"].get<double>() == within(-1.4585, 5e-5));
  CHECK(r90["t_min"].get<double>() == within(22.493, 5e-4));
  CHECK(r90["range_km"].get<double>() == within(10115.5, 0.05));
  // Defaults: the burn point and the Table 4.1 heights down to the ground.
  CHECK(json_of("coast --json")["rows"].size() == 7);

  const auto t = json_of("coast --two-burn --json");
  for (const char* key : {"dv1_mps", "dv2a_mps", "dv2b_mps", "phi2_deg", "perigee_km", "reaches_ground"}) CHECK(t.contains(key));
  CHECK(t["dv1_mps"].get<double>() == within(48.800, 5e-4));
  CHECK(t["dv2a_mps"].get<double>() == within(49.1, 0.05));
  CHECK(t["phi2_deg"].get<double>() > 90.0);
  CHECK_FALSE(t["reaches_ground"].get<bool>());
}

TEST_CASE("cli: entry JSON contract, CSV and plot", "[cli][flight]") {
  const fs::path csv = scratch_dir() / "entry.csv";
  const fs::path png = scratch_dir() / "entry.png";
  const auto j = json_of("entry --model chapman --ld 0.19 --u-bar 1.0020 --gamma-deg -1.3821 --csv " + csv.string() +
                         " --plot " + png.string() + " --json");
  for (const char* key : {"t_90_15_min", "range_90_15_km", "range_90_15_inertial_km", "h_max_q_km", "max_q_Pa",
                          "h_junction_km", "max_decel_g", "max_heat_flux_kcal_m2s", "total_heat_over_k2S_kcal",
                          "max_wall_temperature_K"})
    CHECK(j.contains(key));
  // Table 5.1 (H_i = 90 km, L/D 0.19) with the issue's tolerances.
  CHECK(j["max_q_Pa"].get<double>() == Approx(10842).epsilon(2e-3));
  CHECK(j["h_max_q_km"].get<double>() == within(44.106, 0.1));
  CHECK(j["h_junction_km"].get<double>() == within(81.396, 0.02));
  CHECK(j["t_90_15_min"].get<double>() == Approx(8.2236).epsilon(0.03));
  CHECK(j["range_90_15_km"].get<double>() == Approx(2322.5).epsilon(0.05));
  // The CSV: a header with units and one row per sample, ending at 15 km.
  const std::string text = slurp(csv);
  CHECK(text.rfind("t_s,H_km,V_mps,gamma_deg,q_Pa,decel_g,Re_per_m,q_s_kcal_m2s,T_ws_K", 0) == 0);
  CHECK(count_lines(text) > 100);
  const std::string png_bytes = slurp(png);
  REQUIRE(png_bytes.size() > 8);
  CHECK(png_bytes.substr(1, 3) == "PNG");

  const auto rot = json_of("entry --model chapman-rotating --json");
  CHECK(rot["range_90_15_inertial_km"].get<double>() > rot["range_90_15_km"].get<double>() + 150);
  const auto pm = json_of("entry --model point-mass --entry-altitude-km 120 --atmosphere us76 --ld 0 --json");
  // The recomputation's planar simulation with a rotating US76-like atmosphere: Earth-relative
  // range 1587 km for L/D 0 (sec. 5.2; docs/tr651.md, item 34); 1 %: its atmosphere was a proxy.
  CHECK(pm["range_90_15_km"].get<double>() == Approx(1587).epsilon(0.01));
  CHECK(pm["h_junction_km"].is_null());
}

TEST_CASE("cli: atmosphere tables", "[cli][flight]") {
  const auto j = json_of("atmosphere --model us76 --altitudes-km 0,11,86 --json");
  REQUIRE(j["rows"].size() == 3);
  // US76 sea level: 288.15 K, 101325 Pa, 1.2250 kg/m^3, 340.29 m/s.
  CHECK(j["rows"][0]["T_K"].get<double>() == within(288.15, 1e-9));
  CHECK(j["rows"][0]["p_Pa"].get<double>() == within(101325, 1e-6));
  CHECK(j["rows"][0]["rho_kg_m3"].get<double>() == within(1.2250, 5e-5));
  CHECK(j["rows"][0]["a_mps"].get<double>() == within(340.29, 5e-3));
  const auto e = json_of("atmosphere --model exponential --altitudes-km 7.163 --json");
  CHECK(e["rows"][0]["rho_kg_m3"].get<double>() == Approx(1.3906 / std::exp(1.0)).epsilon(1e-12));
}

TEST_CASE("cli: bad flight input exits 3 (or 2) with one line naming the flag", "[cli][flight]") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"deorbit --dv-mps -5", "--dv-mps"},
      {"deorbit --dv-mps nan", "--dv-mps"},
      {"deorbit --altitude-km -10", "--altitude-km"},
      {"deorbit --apogee-km 200 --perigee-km 300", "--apogee-km"},
      {"deorbit --phi-deg 95", "--phi-deg"},
      {"coast --altitudes-km 500", "--altitudes-km"},
      {"coast --altitudes-km -1", "--altitudes-km"},
      {"coast --dv-mps 50", "--dv-mps"},
      {"entry --ld 7", "--ld"},
      {"entry --ld nan", "--ld"},
      {"entry --ballistic-coefficient 0", "--ballistic-coefficient"},
      {"entry --ballistic-coefficient 5", "--ballistic-coefficient"},
      {"entry --entry-altitude-km -5", "--entry-altitude-km"},
      {"entry --u-bar 1.0 --gamma-deg 5", "--gamma-deg"},
      {"entry --model point-mass --atmosphere mars", "--atmosphere"},
      {"entry --plot " + (scratch_dir() / "no_such_dir" / "e.png").string(), "--plot"},
      {"entry --model point-mass --aero-table " + write_file("bad_table.csv", "not a table\n").string(), "bad_table.csv"},
      {"atmosphere --altitudes-km 2000", "--altitudes-km"},
      {"atmosphere --altitudes-km -1", "--altitudes-km"},
      {"atmosphere --model mars", "--model"},
  };
  expect_invalid_input(cases);
  for (const std::string args : {"entry --model nonsense", "entry --u-bar 1.0", "deorbit --apogee-km 300",
                                 "entry --junction middle"}) {
    const Run r = run(args);
    CAPTURE(args, r.err);
    CHECK(r.code == 2);
    CHECK(count_lines(r.err) == 1);
  }
  CHECK_FALSE(fs::exists(scratch_dir() / "no_such_dir"));
}

// ---- dynamic stability: derivs, calibrate (issue 5) -----------------------------------------

TEST_CASE("cli: derivs JSON contract and Ericsson's identities on its own outputs", "[cli][derivs]") {
  const fs::path table = scratch_dir() / "split.csv";
  const auto j = json_of("derivs --shape gemini --case gemini --alpha0-deg 14 "
                         "--afterbody reattachment:turn_deg=25,q_ratio=0.15 --q-Pa 20000 --rho 3.68e-3 --mass 2178 "
                         "--Iy 2845 --split-table " + table.string() + " --split-range-deg -2:2:1 --json");
  for (const char* key : {"alpha0_deg", "x_N_m", "x_S_m", "xi_N", "xi_S", "dCS_dalphaS_per_rad", "dCS_dalphaN_per_rad",
                          "CS_alpha", "CS_q_cV", "CS_alphadot_cV", "CL_alpha_per_rad", "Cm_alpha_per_rad", "Cmq_cV",
                          "Cmalphadot_cV", "Cmq_plus_Cmalphadot_cV", "Cmq_plus_Cmalphadot_error_cV", "Cmq_2VD",
                          "Cmalphadot_2VD", "Cmq_plus_Cmalphadot_2VD", "forebody_Cmq_cV", "stability",
                          "split_partials_per_rad", "ericsson_6_31", "dropped_by_6_31", "D_m", "D_source", "step_deg"})
    CHECK(j.contains(key));
  const double aS = j["dCS_dalphaS_per_rad"], aN = j["dCS_dalphaN_per_rad"], xS = j["xi_S"], xN = j["xi_N"];
  const auto& p = j["split_partials_per_rad"];
  CHECK(p["CS_alphaS"]["value"].get<double>() == aS);
  CHECK(j["step_deg"].get<double>() == 0.5);  // the documented default
  // (6.30)-(6.31) as printed, with V_bar = V, to the printed double precision.
  const auto& e = j["ericsson_6_31"];
  CHECK(j["CS_alpha"].get<double>() == Approx(aS + aN).epsilon(1e-12));
  CHECK(j["CS_q_cV"].get<double>() == Approx(-(xS * aS + xN * aN)).epsilon(1e-12));
  CHECK(j["CS_alphadot_cV"].get<double>() == Approx(-(xN - xS) * aN).epsilon(1e-12));
  CHECK(e["Cmalphadot_cV"].get<double>() == Approx(j["CS_alphadot_cV"].get<double>() * xS).epsilon(1e-12));
  CHECK(e["afterbody_Cmq_cV"].get<double>() == Approx(j["CS_q_cV"].get<double>() * xS).epsilon(1e-12));
  // The complete linearisation: the lag applied to the afterbody's own C_m partials.
  const double mS = p["Cm_alphaS"]["value"], mN = p["Cm_alphaN"]["value"];
  CHECK(j["Cmalphadot_cV"].get<double>() == Approx(-(xN - xS) * mN).epsilon(1e-12));
  CHECK(j["Cmq_cV"].get<double>() == Approx(-(xS * mS + xN * mN) + j["forebody_Cmq_cV"].get<double>()).epsilon(1e-12));
  CHECK(j["Cmq_plus_Cmalphadot_cV"].get<double>() ==
        Approx(j["Cmq_cV"].get<double>() + j["Cmalphadot_cV"].get<double>()).epsilon(1e-12));
  CHECK(j["dropped_by_6_31"]["Cm_alpha_per_rad"].get<double>() ==
        Approx(j["Cm_alpha_per_rad"].get<double>() - e["Cm_alpha_per_rad"].get<double>()).epsilon(0).margin(1e-15));
  // D: the mesh's maximum diameter (the preset's 180-gon has its vertices at r = 1.143 m), which is
  // 2c here, so NASA's moment rate derivatives are half the report's; --diameter overrides it.
  CHECK(j["D_m"].get<double>() == Approx(2.286).epsilon(1e-12));
  CHECK_THAT(j["D_source"].get<std::string>(), Contains("mesh"));
  CHECK(j["Cmq_plus_Cmalphadot_2VD"].get<double>() == Approx(0.5 * j["Cmq_plus_Cmalphadot_cV"].get<double>()).epsilon(1e-12));
  const auto k = json_of("derivs --shape gemini --segments 72 --case gemini --alpha0-deg 14 --diameter 1.143 --json");
  CHECK(k["D_m"].get<double>() == 1.143);
  CHECK(k["D_source"].get<std::string>() == "--diameter");
  // D = c: the factor 2 c^2 / D^2 = 2.
  CHECK(k["Cmq_plus_Cmalphadot_2VD"].get<double>() == Approx(2 * k["Cmq_plus_Cmalphadot_cV"].get<double>()).epsilon(1e-12));
  CHECK(j["stability"]["static_stable"].get<bool>());
  // The split table: 5 x 5 points around 14 deg, in the table model's format, readable back.
  const std::string text = slurp(table);
  CHECK(text.find("alpha_S_deg,alpha_N_deg,CS,xS_m") != std::string::npos);
  CHECK(count_lines(text) == 2 + 25);
  const auto t = json_of("derivs --shape gemini --case gemini --alpha0-deg 14 --afterbody table:" +
                         table.string() + " --json");
  CHECK(t["CS"].get<double>() == Approx(j["CS"].get<double>()).epsilon(1e-9));
}

TEST_CASE("cli: derivs, newtonian below the shadow onset, and bad input", "[cli][derivs]") {
  const auto j = json_of("derivs --shape gemini --segments 72 --case gemini --alpha0-deg 10 --json");
  CHECK(j["CS"].get<double>() == 0.0);
  CHECK(j["CS_alpha"].get<double>() == 0.0);
  CHECK(j["Cmalphadot_cV"].get<double>() == 0.0);
  CHECK(j["Cmq_cV"].get<double>() == j["forebody_Cmq_cV"].get<double>());
  CHECK_FALSE(j.contains("stability"));
  const std::string base = "derivs --shape gemini --segments 72 --case gemini --alpha0-deg 14 ";
  const fs::path never = scratch_dir() / "split_never.csv";
  expect_invalid_input({
      {"derivs " + write_file("untagged.obj", "g other\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n").string() +
           " --mach 10 --ref-area 1 --ref-length 1 --alpha0-deg 5", "tag the parts"},
      {base + "--vbar-ratio 0", "--vbar-ratio"},
      {base + "--vbar-ratio -1", "--vbar-ratio"},
      {base + "--step-deg 10", "--step-deg"},
      {base + "--step-deg 0", "--step-deg"},
      {base + "--step-deg 0.005", "--step-deg"},
      {base + "--step-deg -1", "--step-deg"},
      {base + "--split-table " + never.string() + " --split-range-deg 0:2:1", "--split-range-deg"},
      {base + "--split-table " + never.string() + " --split-range-deg -2:-1:1", "--split-range-deg"},
      {base + "--diameter 0", "--diameter"},
      {base + "--diameter -2", "--diameter"},
      {base + "--afterbody vortex", "--afterbody"},
      {base + "--q-Pa 1 --rho 1 --mass 1 --Iy 0", "--Iy"},
  });
  CHECK_FALSE(fs::exists(never));
  const Run both = run("derivs --shape gemini --segments 72 --case gemini --alpha0-deg 14 --at-trim");
  CHECK(both.code == 2);
}

TEST_CASE("cli: calibrate to the flight trim", "[cli][derivs]") {
  const auto j = json_of("calibrate --shape gemini --segments 72 --case gemini --target-trim-deg 14 --json");
  CHECK(j["calibrated"]["alpha_deg"].get<double>() == Approx(14.0).epsilon(0).margin(1e-6));
  CHECK(j["calibrated"]["stable"].get<bool>());
  CHECK(j["q_ratio"].get<double>() > 0.0);
  // The Newtonian capsule trims higher (16.4 deg at M 20) with more |L/D|: the calibrated
  // afterbody force lowers both (sec. 6.2).
  CHECK(j["newtonian"]["alpha_deg"].get<double>() > 15.5);
  CHECK(std::abs(j["calibrated"]["L_over_D"].get<double>()) < std::abs(j["newtonian"]["L_over_D"].get<double>()));
  // The calibrated model, fed back, trims where it was calibrated.
  const auto d = json_of("derivs --shape gemini --segments 72 --case gemini --at-trim --afterbody " +
                         j["afterbody"].get<std::string>() + " --json");
  CHECK(d["alpha0_deg"].get<double>() == Approx(14.0).epsilon(0).margin(0.01));
  // The stability picture at the report's max q (I = m c^2) is (6.13)-(6.14 corrected) applied to
  // the program's own derivatives: omega_n^2 = -(k1 + a k3), 2 zeta omega_n = (S q/(m V))
  // [C_L_alpha - (m c^2/I)(C_mq + C_malphadot)], recomputed here by hand, and the verdicts follow
  // the corrected criteria (the capsule's C_L_alpha < 0 destabilises).
  const auto cal = json_of("calibrate --shape gemini --case gemini --target-trim-deg 14 --json");
  const auto e = json_of("derivs --shape gemini --case gemini --at-trim --afterbody " + cal["afterbody"].get<std::string>() +
                         " --q-Pa 20000 --rho 3.68e-3 --mass 2178 --Iy 2845 --json");
  const double S = 4.1043, cr = 1.143, q = 20000, rho = 3.68e-3, m = 2178, I = 2845, V = std::sqrt(2 * q / rho);
  const double CLa = e["CL_alpha_per_rad"], Cma = e["Cm_alpha_per_rad"], Cmq = e["Cmq_cV"];
  const double sum = e["Cmq_plus_Cmalphadot_cV"];
  const double a = S * q / (m * V) * CLa, k1 = S * q * cr / I * Cma, k3 = cr / V * S * q * cr / I * Cmq;
  const double wn = std::sqrt(-(k1 + a * k3));
  const double two_zeta_wn = S * q / (m * V) * (CLa - m * cr * cr / I * sum);
  CHECK(e["stability"]["omega_n_rad_s"].get<double>() == Approx(wn).epsilon(1e-12));
  CHECK(e["stability"]["zeta"].get<double>() == Approx(two_zeta_wn / (2 * wn)).epsilon(1e-12));
  CHECK(e["stability"]["static_stable"].get<bool>() == (k1 + a * k3 < 0));
  CHECK(e["stability"]["dynamic_stable"].get<bool>() == (sum < I / (m * cr * cr) * CLa));
}

TEST_CASE("cli: derivs --damping-table writes the per-Mach table the pitch integrator reads", "[cli][derivs]") {
  const fs::path table = scratch_dir() / "damping.csv";
  const std::string base = "derivs --shape gemini --segments 72 --case gemini --at-trim ";
  const auto j = json_of(base + "--damping-table " + table.string() + " --table-mach 20,5,10,5 --json");
  CHECK(j["damping_table"].get<std::string>() == table.string());
  const capsule::aero::DampingTable t = capsule::aero::DampingTable::read(table);
  // Sorted, the duplicate dropped; the reference and the model carried.
  REQUIRE(t.rows().size() == 3);
  CHECK(t.rows()[0].mach == 5.0);
  CHECK(t.rows()[2].mach == 20.0);
  CHECK(t.afterbody() == "newtonian");
  CHECK(t.reference().area_m2 == 4.1043);
  CHECK(t.reference().point_B.z() == 0.038);
  CHECK(t.diameter_m == j["D_m"].get<double>());  // the D derivs used, from the mesh
  CHECK_THAT(t.diameter_source, Contains("mesh"));
  // At the case's own Mach the row is the derivs output at trim (both printed to round-trip precision).
  const capsule::aero::DampingRow& r = t.rows()[2];
  CHECK(r.alpha_trim_rad / kCliDeg == Approx(j["alpha0_deg"].get<double>()).epsilon(1e-14));
  CHECK(r.CL_alpha == j["CL_alpha_per_rad"].get<double>());
  CHECK(r.Cm_alpha == j["Cm_alpha_per_rad"].get<double>());
  CHECK(r.Cmq_cV == j["Cmq_cV"].get<double>());
  CHECK(r.Cmalphadot_cV == j["Cmalphadot_cV"].get<double>());
  // The default Mach list is the case's --mach; the text summary lists the rows.
  const fs::path one = scratch_dir() / "damping_one.csv";
  const Run text = run(base + "--mach 8 --damping-table " + one.string());
  CAPTURE(text.err);
  REQUIRE(text.code == 0);
  CHECK_THAT(text.out, Contains("damping table"));
  REQUIRE(capsule::aero::DampingTable::read(one).rows().size() == 1);
  CHECK(capsule::aero::DampingTable::read(one).rows()[0].mach == 8.0);

  const fs::path never = scratch_dir() / "damping_never.csv";
  expect_invalid_input({
      {base + "--damping-table " + never.string() + " --table-mach 0.5", "--table-mach"},
      {base + "--damping-table " + never.string() + " --table-mach 5,inf", "--table-mach"},
      {base + "--damping-table " + never.string() + " --table-mach 5,x", "--table-mach"},
      {base + "--mach inf --afterbody reattachment:turn_deg=25,q_ratio=0.15 --damping-table " + never.string(),
       "--table-mach"},
      // The mirror image of the report's CG trims at negative alpha: no stable trim for the table.
      {"derivs --shape gemini --segments 72 --case gemini --cg -1.145,0,-0.038 --alpha0-deg 14 --damping-table " +
           never.string(), "--table-mach"},
  });
  CHECK_FALSE(fs::exists(never));
  // --table-mach without --damping-table is a usage error.
  CHECK(run(base + "--table-mach 5").code == 2);
}

// ---- the virtual tunnel (issue 6) ------------------------------------------------------------

TEST_CASE("cli: tunnel free and forced, JSON contract and the model's own linearisation", "[cli][tunnel]") {
  const std::string base = "--shape gemini --segments 72 --case gemini --mach 6 --q-Pa 20000 "
                           "--afterbody reattachment:turn_deg=25,q_ratio=0.153 --alpha-deg 14 ";
  auto cmd = [&](const std::string& method, const std::string& more, const std::string& mount = "--spring 112 --damping 0.005 ") {
    return "tunnel " + method + " " + base + mount + more;
  };
  const auto f = json_of(cmd("free", "--json"));
  for (const char* key : {"method", "k", "omega_on_rad_s", "omega_off_rad_s", "mu_on_1_s", "mu_off_1_s",
                          "Cm_alpha_minus_k2_Cmqdot", "Cmq_plus_Cmalphadot_cV", "model", "similarity"})
    CHECK(f.contains(key));
  // The issue's bound at small amplitude: max(2 %, 5 k^2) of the model's own linearisation.
  const double tol = std::max(0.02, 5 * f["k"].get<double>() * f["k"].get<double>());
  CHECK(f["Cm_alpha_minus_k2_Cmqdot"].get<double>() == Approx(f["model"]["Cm_alpha_minus_k2_Cmqdot"].get<double>()).epsilon(tol));
  CHECK(f["Cmq_plus_Cmalphadot_cV"].get<double>() == Approx(f["model"]["Cmq_plus_Cmalphadot_cV"].get<double>()).epsilon(tol));
  const fs::path png = scratch_dir() / "forced.png";
  const auto g = json_of(cmd("forced", "--runs 3 --noise-deg 0.01 --plot " + png.string() + " --json"));
  for (const char* key : {"amplitude_ratio", "phase_deg", "Cm_alpha_minus_k2_Cmqdot_std_error",
                          "Cmq_plus_Cmalphadot_cV_std_error"})
    CHECK(g.contains(key));
  CHECK(g["Cm_alpha_minus_k2_Cmqdot"].get<double>() == Approx(g["model"]["Cm_alpha_minus_k2_Cmqdot"].get<double>()).epsilon(tol));
  CHECK(slurp(png).substr(1, 3) == "PNG");
  expect_invalid_input({
      {cmd("free", "", "--spring -1 --damping 0.005 "), "--spring"},
      {cmd("free", "--inertia 0"), "--inertia"},
      {cmd("forced", "--frequency-hz 40 --sample-rate-hz 50"), "Nyquist"},
      {cmd("forced", "", "--spring 112 --damping 0 "), "--damping"},
      {cmd("forced", "--vbar-ratio 0.001", "--spring 112 --damping 0.0001 "), "add mechanical damping"},
      {cmd("free", "--flight-V-mps 0"), "--flight-V-mps"},
      {cmd("forced", "", "--spring 112 --damping 1e-9 "), "--damping"},
      {cmd("free", "--sample-rate-hz 1e8"), "--sample-rate-hz"},
      {cmd("free", "--scale 3"), "--scale"},
  });
  CHECK(run(cmd("sideways", "")).code == 2);
}

// ---- one damping sum from every path (issue 13) ----------------------------------------------

namespace {
// The damping sum of a tunnel run against a reference, with the tolerance derived from the run
// (as tests/windtunnel/test_tunnel.cpp does): the k^2 part from the model's own response at the
// test's frequency, the amplitude part from a second run at twice the amplitude ((m(2A) - m(A))/3
// for a nonlinearity ~ A^2), the integrator's 1e-4 floor and the reference's own uncertainty.
double onepath_tolerance(const nlohmann::json& t, double reference_error) {
  const auto& m = t["model"];
  const double k2 = std::abs(m["Cmq_plus_Cmalphadot_cV_at_k"].get<double>() - m["Cmq_plus_Cmalphadot_cV"].get<double>());
  const auto& sw = t["sweep"];
  const double amp = std::abs(sw[1]["Cmq_plus_Cmalphadot_cV"].get<double>() - sw[0]["Cmq_plus_Cmalphadot_cV"].get<double>()) / 3;
  return k2 + amp + 1e-4 * std::abs(m["Cmq_plus_Cmalphadot_cV"].get<double>()) + reference_error;
}
}  // namespace

TEST_CASE("cli: derivs, tunnel free and tunnel forced give one C_mq + C_malphadot", "[cli][tunnel][derivs]") {
  // The calibrated Gemini of the main job at M 6 (its trim there, 13.98 deg: the tunnel's default
  // mean attitude is the trim under the afterbody model, where the spring is neutral).
  const std::string body = "--shape gemini --case gemini --mach 6 --afterbody reattachment:turn_deg=25,q_ratio=0.153219 ";
  const auto d = json_of("derivs " + body + "--at-trim --json");
  const double ref = d["Cmq_plus_Cmalphadot_cV"].get<double>(), ref_error = d["Cmq_plus_Cmalphadot_error_cV"].get<double>();
  for (const char* method : {"free", "forced"}) {
    const auto t = json_of(std::string("tunnel ") + method + " " + body +
                           "--q-Pa 20000 --spring 112 --damping 0.005 --amplitude-deg 0.5,1 --json");
    const double tol = onepath_tolerance(t, ref_error);
    CAPTURE(method, ref, ref_error, t["Cmq_plus_Cmalphadot_cV"].get<double>(), tol);
    CHECK(tol < 0.02 * std::abs(ref));  // the issue's 2 %
    CHECK(t["Cmq_plus_Cmalphadot_cV"].get<double>() == Approx(ref).epsilon(0).margin(tol));
    // The model's own contract: both of (6.35)/(6.38)'s quantities, and it rests at the statics'
    // trim (the same afterbody model, the same Mach) to the issue's 0.01 deg.
    CHECK(t["model"].contains("Cm_alpha_minus_k2_Cmqdot"));
    CHECK(t["model"].contains("Cmq_plus_Cmalphadot_cV"));
    CHECK(t["alpha_mean_deg"].get<double>() == Approx(d["alpha0_deg"].get<double>()).epsilon(0).margin(0.01));
    CHECK(t["model"]["Cm_alpha"].get<double>() == Approx(d["Cm_alpha_per_rad"].get<double>()).epsilon(0).margin(1e-3));
  }
  // At M 20, where it was calibrated, the model on its sting rests at the calibration's 14 deg.
  const auto cal = json_of("calibrate --shape gemini --case gemini --target-trim-deg 14 --json");
  const auto t20 = json_of("tunnel free --shape gemini --case gemini --mach 20 --q-Pa 20000 --spring 112 --damping 0.005 "
                           "--afterbody " + cal["afterbody"].get<std::string>() + " --json");
  CHECK(t20["alpha_mean_deg"].get<double>() == Approx(cal["calibrated"]["alpha_deg"].get<double>()).epsilon(0).margin(0.01));
}

TEST_CASE("cli: a manufactured afterbody's closed-form damping from derivs and the tunnel", "[cli][tunnel][derivs]") {
  // Identity 2 of tests/reference/dynamic_references.hpp as a table file: C_S linear in alpha_S and
  // alpha_N at a fixed x_S. The program's paths must give the hand-derived afterbody terms plus
  // the heat shield's closed-form plunge damping (identity 1), within its faceting error.
  namespace tr = capsule::test_reference;
  const tr::LinearAfterbody lin = tr::gemini_linear_afterbody();
  const fs::path file = write_file("linear_afterbody.csv", lin.csv(0.0, 30.0));
  const std::string body = "--shape gemini --case gemini --mach 6 --afterbody table:" + file.string() + " ";
  capsule::aero::Reference ref;
  ref.area_m2 = 4.1043;
  ref.length_m = 1.143;
  ref.point_B = {-1.145, 0.0, 0.038};
  const auto x = tr::linear_afterbody_derivatives(lin, ref, tr::gemini_x_N_m(), 1.0);
  auto exact_at = [&](double alpha_deg) {
    capsule::aero::FlowCondition f;
    f.mach = 6;
    const auto cap = tr::spherical_cap_rate(capsule::aero::cp_max(f), tr::kGeminiRn, tr::kGeminiRb, alpha_deg * kCliDeg,
                                            ref.point_B, ref.area_m2, ref.length_m);
    return std::pair{cap.Cm_q + x.Cmq_cV + x.Cmalphadot_cV, tr::kCapRateTol * tr::faceting(180) * std::abs(cap.Cm_q)};
  };
  const auto d = json_of("derivs " + body + "--alpha0-deg 14 --json");
  const auto [exact14, cap_error14] = exact_at(14.0);
  CAPTURE(exact14, d["Cmq_plus_Cmalphadot_cV"].get<double>());
  CHECK(d["Cmq_plus_Cmalphadot_cV"].get<double>() == Approx(exact14).epsilon(0).margin(cap_error14 + 1e-5));
  CHECK(d["dCS_dalphaN_per_rad"].get<double>() == Approx(lin.b).epsilon(1e-9));
  CHECK(d["Cmalphadot_cV"].get<double>() == Approx(x.Cmalphadot_cV).epsilon(1e-5));
  for (const char* method : {"free", "forced"}) {
    const auto t = json_of(std::string("tunnel ") + method + " " + body +
                           "--q-Pa 20000 --spring 112 --damping 0.05 --alpha-deg 14 --amplitude-deg 0.5,1 --json");
    const auto [exact, cap_error] = exact_at(t["alpha_mean_deg"].get<double>());
    const double tol = onepath_tolerance(t, cap_error);
    CAPTURE(method, exact, t["Cmq_plus_Cmalphadot_cV"].get<double>(), tol);
    CHECK(tol < 0.02 * std::abs(exact));
    CHECK(t["Cmq_plus_Cmalphadot_cV"].get<double>() == Approx(exact).epsilon(0).margin(tol));
  }
}

TEST_CASE("cli: trim and aero under a separated-flow afterbody", "[cli][aero][derivs]") {
  // The statics under the calibrated model are one command away, and they are the statics that
  // derivs and calibrate use: the trim at the calibration's target, C_m_alpha as derivs has it.
  const std::string ab = "--afterbody reattachment:turn_deg=25,q_ratio=0.153219";
  const auto t = json_of("trim --shape gemini --case gemini " + ab + " --json");
  REQUIRE(t["trim_alpha_deg"].is_number());
  CHECK(t["trim_alpha_deg"].get<double>() == Approx(14.0).epsilon(0).margin(1e-3));  // q_ratio printed to 6 digits
  CHECK(t["afterbody"].get<std::string>() == "reattachment:turn_deg=25,q_ratio=0.153219");
  const auto d = json_of("derivs --shape gemini --case gemini --at-trim " + ab + " --json");
  // Two differences of the same statics (whole-body coefficients against the split partials),
  // both Richardson-extrapolated at 0.5 deg: 1e-4 /rad.
  CHECK(t["trims"][0]["Cm_alpha_per_rad"].get<double>() == Approx(d["Cm_alpha_per_rad"].get<double>()).epsilon(0).margin(1e-4));
  CHECK(t["trims"][0]["CL_alpha_per_rad"].get<double>() == Approx(d["CL_alpha_per_rad"].get<double>()).epsilon(0).margin(1e-4));
  CHECK(t["trims"][0]["stable"].get<bool>());
  const auto a = json_of("aero --shape gemini --case gemini " + ab + " --alpha-deg " +
                         std::to_string(t["trim_alpha_deg"].get<double>()) + " --json");
  CHECK(std::abs(a["cases"][0]["Cm"].get<double>()) < 1e-5);  // C_m = 0 at the trim (6 printed digits)
  CHECK(a["cases"][0]["parts"].contains("afterbody"));
  // The newtonian default is the panel solver's, unchanged.
  const auto n = json_of("trim --shape gemini --case gemini --json");
  CHECK(n["trim_alpha_deg"].get<double>() > 16.0);
  expect_invalid_input({
      {"aero --shape gemini --segments 72 --case gemini " + ab + " --beta-deg 5", "--afterbody"},
      {"trim --shape gemini --segments 72 --case gemini " + ab + " --beta-deg 5", "--afterbody"},
      {"aero --shape gemini --segments 72 --case gemini " + ab + " --table " + (scratch_dir() / "never.csv").string(), "--table"},
      {"trim --shape gemini --segments 72 --case gemini --afterbody vortex", "--afterbody"},
  });
}

// ---- angles as given, and --threads (issue 14) -----------------------------------------------

TEST_CASE("cli: angles come back as the user wrote them, in JSON, CSV, tables and DAVE-ML", "[cli][aero]") {
  // 30 deg in radians and back is 29.999999999999996; a range's third step of 0.1 is
  // 0.30000000000000004. The files must echo the decimals the user wrote.
  const fs::path csv = scratch_dir() / "angles.csv", table = scratch_dir() / "angles_table.csv";
  const std::string body = "aero --shape gemini --segments 24 --case gemini --alpha-deg 0:0.5:0.1,30,-12.5 --beta-deg 0,2.2 ";
  const auto j = json_of(body + "--csv " + csv.string() + " --json");
  std::set<std::string> alphas, betas;
  for (const auto& c : j["cases"]) {
    alphas.insert(c["alpha_deg"].dump());
    betas.insert(c["beta_deg"].dump());
  }
  CHECK(alphas == std::set<std::string>{"0.0", "0.1", "0.2", "0.3", "0.4", "0.5", "30.0", "-12.5"});
  CHECK(betas == std::set<std::string>{"0.0", "2.2"});
  std::set<std::string> csv_alphas;
  std::istringstream rows(slurp(csv));
  std::string line;
  std::getline(rows, line);  // header
  while (std::getline(rows, line)) csv_alphas.insert(line.substr(line.find(',') + 1, line.find(',', line.find(',') + 1) - line.find(',') - 1));
  CHECK(csv_alphas == std::set<std::string>{"0", "0.1", "0.2", "0.3", "0.4", "0.5", "30", "-12.5"});
  // The aerodynamic table (17 significant digits for its data) writes its axes as given too.
  json_of("aero --shape gemini --segments 24 --case gemini --alpha-deg 0:0.3:0.1,30 --table " + table.string() + " --json");
  const std::string t = slurp(table);
  CHECK(t.find(",0.3,0,") != std::string::npos);
  CHECK(t.find(",30,0,") != std::string::npos);
  CHECK(t.find("0.30000000000000004") == std::string::npos);
  CHECK(t.find("29.999999999999996") == std::string::npos);
}

TEST_CASE("cli: --threads limits the parallel loops and is recorded, and the answer does not depend on it", "[cli][aero]") {
  const std::string body = "aero --shape gemini-stepped --segments 48 --case gemini --alpha-deg 0:30:10 --json";
  const auto one = json_of(body + " --threads 1"), two = json_of(body + " --threads 2"), all = json_of(body);
  CHECK(one["threads"].get<int>() == 1);
  CHECK(two["threads"].get<int>() == 2);
  CHECK(all["threads"].get<int>() >= 1);  // all cores
  // The reductions are deterministic (fixed splits), so every coefficient is bitwise the same.
  for (std::size_t i = 0; i < one["cases"].size(); ++i) {
    CAPTURE(i);
    CHECK(one["cases"][i]["Cm"] == two["cases"][i]["Cm"]);
    CHECK(one["cases"][i]["CN"] == two["cases"][i]["CN"]);
  }
  const auto d = json_of("derivs --shape gemini --segments 48 --case gemini --alpha0-deg 14 --threads 1 --json");
  CHECK(d["threads"].get<int>() == 1);
  CHECK(d["alpha0_deg"].dump() == "14.0");
  expect_invalid_input({{body + " --threads 0", "--threads"}, {body + " --threads -3", "--threads"}});
  // A command without parallel loops has no such option.
  CHECK(run("deorbit --threads 2").code == 2);
}

// ---- the pitching motion along the entry (issue 7) -------------------------------------------

TEST_CASE("cli: pitch JSON contract, the report's constants in the run", "[cli][pitch]") {
  const auto j = json_of("pitch --json");
  for (const char* k : {"omega_n_at_max_q_rad_s", "zeta_at_max_q", "max_q_Pa", "t_max_q_s", "alpha_amplitude_deg",
                        "equivalent_zeta_after_max_q", "thruster_on_time_s", "thruster_angular_impulse_Nms", "divergent"})
    CHECK(j.contains(k));
  // The run's omega_n and zeta at its maximum q follow (6.15) and (6.16) with the report's
  // derivatives: the closed forms sqrt(S c 0.2/(m c^2)) sqrt(q) and 0.07338 sqrt(rho) (the
  // latter printed to 4 digits: 1e-3).
  const double S = 4.1043, c = 1.143, m = 2178;
  const double q = j["max_q_Pa"].get<double>();
  CHECK(j["omega_n_at_max_q_rad_s"].get<double>() == Approx(std::sqrt(S * c * 0.2 / (m * c * c) * q)).epsilon(1e-12));
  CHECK(j["zeta_at_max_q"].get<double>() == Approx(0.07338 * std::sqrt(j["rho_max_q_kg_m3"].get<double>())).epsilon(1e-3));
  // The amplitudes at the fixed times; released 10 deg off trim.
  for (const char* t : {"0", "100", "170", "280", "360"}) CHECK(j["alpha_amplitude_deg"].contains(t));
  // The measured envelope (from the extrema) against the slowly-varying (WKB) envelope of the
  // same run's omega_n(t) and zeta(t), a second path: within 1 % at 100-280 s (the WKB error is
  // of order |d omega/dt|/omega^2 < 0.05 from its anchor on, measured 0.02-0.1 %).
  for (const char* t : {"100", "170", "280"})
    CHECK(j["alpha_amplitude_deg"][t].get<double>() ==
          Approx(j["slowly_varying_envelope"]["alpha_amplitude_deg"][t].get<double>()).epsilon(1e-2));
  // The report's damping (zeta 4e-3 to 2e-2) outweighs the decreasing frequency's zeta_eq
  // (-1.5e-3) after maximum q: the amplitude decays and the run is not divergent.
  CHECK(j["equivalent_zeta_after_max_q"].get<double>() < 0);
  CHECK(j["alpha_amplitude_at_end_deg"].get<double>() < j["alpha_amplitude_at_max_q_deg"].get<double>());
  CHECK_FALSE(j["divergent"].get<bool>());
  CHECK(j["thruster_on_time_s"].get<double>() == 0.0);
}

TEST_CASE("cli: pitch with the rate deadband writes the CSV and the plot", "[cli][pitch]") {
  const fs::path csv = scratch_dir() / "pitch.csv", png = scratch_dir() / "pitch.png";
  const auto j = json_of("pitch --control rate-deadband:0.5:200 --moment-arm-m 1 --isp-s 273 --csv " + csv.string() +
                         " --plot " + png.string() + " --json");
  CHECK(j["control"] == "rate-deadband:0.5:200");
  CHECK(j["thruster_on_time_s"].get<double>() > 0);
  // On-time from the CSV's torque column (0.02-s samples) as a second count; one interval per
  // pulse edge.
  CHECK(j["thruster_angular_impulse_Nms"].get<double>() == Approx(200 * j["thruster_on_time_s"].get<double>()).epsilon(1e-9));
  CHECK(j["propellant_kg"].get<double>() == Approx(j["thruster_angular_impulse_Nms"].get<double>() / (273 * 9.80665)).epsilon(1e-12));
  const std::string text = slurp(csv);
  CHECK(text.rfind("t_s,altitude_km,V_m_s,q_Pa,", 0) == 0);
  CHECK(count_lines(text) > 10000);  // 0.02 s over ~367 s
  std::istringstream rows(text);
  std::string line;
  std::getline(rows, line);
  std::size_t on = 0, edges = 0;
  bool was_on = false;
  while (std::getline(rows, line)) {
    // control_torque_Nm is the 14th column.
    std::size_t pos = 0;
    for (int k = 0; k < 13; ++k) pos = line.find(',', pos) + 1;
    const bool is_on = std::stod(line.substr(pos)) != 0.0;
    on += is_on;
    edges += is_on != was_on;
    was_on = is_on;
  }
  CHECK(j["thruster_on_time_s"].get<double>() == within(on * 0.02, (edges + 1) * 0.02));
  // pd has no on-time: its torque is continuous.
  CHECK(json_of("pitch --control pd:1462:1462 --json")["thruster_on_time_s"].is_null());
  CHECK(fs::file_size(png) > 10000);
}

TEST_CASE("cli: pitch, the nonlinear model on tables written by aero and derivs", "[cli][pitch]") {
  // Tables over Mach 3-20 only: the entry (Mach 27 to 0.8) is clamped, with one warning naming
  // the range.
  const fs::path dir = scratch_dir() / "pitch_tables";
  fs::create_directories(dir);
  const std::string shape = "--shape gemini --segments 72 --case gemini --mach 20 ";
  REQUIRE(run("aero " + shape + "--alpha-deg 0:40:1 --table-mach 3,20 --table " + (dir / "aero_table.csv").string()).code == 0);
  REQUIRE(run("derivs " + shape + "--at-trim --table-mach 3,20 --damping-table " + (dir / "damping_table.csv").string()).code == 0);
  const Run r = run("pitch --model nonlinear --tables " + dir.string() + " --amplitude0-deg 2 --json");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.err, Contains("warning: --tables: Mach") && Contains("3 to 20") && Contains("clamped"));
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["clamped"]["mach"][0].get<double>() < 3);
  CHECK(j["clamped"]["mach"][1].get<double>() > 20);
  CHECK(j["reached_end"].get<bool>());
  // Its omega_n at max q is (6.13) with the tables' own C_m_alpha there.
  const double Cma = j["derivatives_at_max_q"]["Cm_alpha_per_rad"].get<double>();
  CHECK(j["omega_n_at_max_q_rad_s"].get<double>() ==
        Approx(std::sqrt(-4.1043 * j["max_q_Pa"].get<double>() * 1.143 * Cma / (2178 * 1.143 * 1.143))).epsilon(1e-9));
}

TEST_CASE("cli: bad pitch input exits 3 with one line naming the flag", "[cli][pitch]") {
  const fs::path none = scratch_dir() / "no_such_folder";
  expect_invalid_input({
      {"pitch --scenario apollo-4", "--scenario"},
      {"pitch --Iy=-2845", "--Iy"},
      {"pitch --mass-kg 0", "--mass-kg"},
      {"pitch --control pid:1:2", "--control"},
      {"pitch --control rate-deadband:0:200", "--control"},
      {"pitch --amplitude0-deg 90", "--amplitude0-deg"},
      {"pitch --model nonlinear --tables " + none.string(), "--tables"},
      {"pitch --csv " + (none / "x.csv").string(), "--csv"},
      {"pitch --control-period-s 0 --control rate-deadband:4:200", "--control-period-s"},
  });
  CHECK(run("pitch --model quadratic").code == 2);
}

TEST_CASE("cli: pitch with given derivatives and with the tables' own", "[cli][pitch]") {
  // The corrected (6.12'): C_mq + C_malphadot = (I_y/(m c^2)) C_L_alpha = -1.4 is neutral.
  const auto neutral = json_of("pitch --cmq-plus-cmalphadot -1.4 --json");
  CHECK(std::abs(neutral["zeta_at_max_q"].get<double>()) < 1e-15);
  CHECK(neutral["derivatives_at_max_q"]["Cmq_cV"].get<double>() == -1.4);
  // A given C_L_alpha keeps the bracket: C_mq = C_L_alpha + bracket for I_y = m c^2.
  const auto lift = json_of("pitch --cl-alpha -1 --json");
  CHECK(lift["derivatives_at_max_q"]["Cmq_cV"].get<double>() == Approx(-3.0).epsilon(1e-12));
  CHECK(lift["zeta_at_max_q"].get<double>() == Approx(neutral["zeta_at_max_q"].get<double>() + 0.07338 *
        std::sqrt(lift["rho_max_q_kg_m3"].get<double>())).epsilon(1e-3));
  // The tables' own (Newtonian statics, separated-flow damping) along the same kind of path.
  const auto computed = json_of("pitch --derivatives computed --json");
  const auto& d = computed["derivatives_at_max_q"];
  CHECK(d["alpha_trim_deg"].get<double>() == Approx(16.356).epsilon(0).margin(0.01));  // the Newtonian trim
  const double q = computed["max_q_Pa"].get<double>(), Cma = d["Cm_alpha_per_rad"].get<double>();
  CHECK(computed["omega_n_at_max_q_rad_s"].get<double>() ==
        Approx(std::sqrt(-4.1043 * q * 1.143 * Cma / (2178 * 1.143 * 1.143))).epsilon(1e-9));
  // NASA's convention needs a D, and the JSON names the one used: the report's c is the maximum
  // radius, so 2c by default (a sum of -1 per q D/(2V) is -2 per q c/V), or --diameter.
  CHECK(neutral["vehicle"]["D_m"].get<double>() == Approx(2.286).epsilon(1e-15));
  CHECK_THAT(neutral["vehicle"]["D_source"].get<std::string>(), Contains("2 x ref_length_m"));
  const auto nasa = json_of("pitch --cmq-plus-cmalphadot-2VD -1 --json");
  CHECK(nasa["derivatives_at_max_q"]["Cmq_cV"].get<double>() == Approx(-2.0).epsilon(1e-14));
  const auto nasa_c = json_of("pitch --cmq-plus-cmalphadot-2VD -1 --diameter 1.143 --json");
  CHECK(nasa_c["derivatives_at_max_q"]["Cmq_cV"].get<double>() == Approx(-0.5).epsilon(1e-14));  // 2 c^2 / D^2 = 2
  CHECK(nasa_c["vehicle"]["D_source"].get<std::string>() == "--diameter");
  CHECK(computed["vehicle"]["D_m"].get<double>() == Approx(2.286).epsilon(1e-12));  // the in-process mesh's
  CHECK_THAT(computed["vehicle"]["D_source"].get<std::string>(), Contains("mesh"));
  // Given derivatives belong to the linear model with the report's set.
  CHECK(run("pitch --model nonlinear --cm-alpha -0.3").code == 2);
  CHECK(run("pitch --cmq-plus-cmalphadot -1 --cmq-plus-cmalphadot-2VD -1").code == 2);
  CHECK(run("pitch --derivatives computed --cl-alpha -1").code == 2);
  CHECK(run("pitch --damping-bracket -1 --cmq-plus-cmalphadot -1").code == 2);
  expect_invalid_input({{"pitch --alpha-trim-deg 70", "--alpha-trim-deg"},
                        {"pitch --cm-alpha nan", "--cm-alpha"},
                        {"pitch --cmq-plus-cmalphadot-2VD -1 --diameter 0", "--diameter"}});
}

// ---- aerodynamic databases (issue 8) ---------------------------------------------------------

namespace {

// A small Gemini database: 2 Mach x 3 alpha x 2 beta x 2 CG, 3 chunks of 2 attitudes, damping.
fs::path database_case(const std::string& name, const std::string& extra = "") {
  return write_file(name, R"(name = "test"
[body]
shape = "gemini"
segments = 72
[reference]
case = "gemini"
cg_m = [[-1.145, 0.0, 0.038], [-1.145, 0.0, 0.028]]
[flow]
mach = [5, 20]
alpha_deg = "0:20:10"
beta_deg = [0, 5]
[outputs]
chunk_attitudes = 2
)" + extra);
}

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string x;
    while (std::getline(ls, x, ',')) f.push_back(x);
    out.push_back(f);
  }
  return out;
}

}  // namespace

TEST_CASE("cli: a database's rows are single aero runs, its DAVE-ML and JSBSim files read back", "[cli][database]") {
  const fs::path dir = scratch_dir() / "db_single";
  const auto j = json_of("database " + database_case("db.toml").string() + " -o " + dir.string() + " --json");
  REQUIRE(j["complete"].get<bool>());
  CHECK(j["rows"] == 2 * 3 * 2 * 2);
  const auto rows = csv_rows(slurp(dir / "database.csv"));
  REQUIRE(rows.size() == 1 + 24);
  const auto& h = rows[0];
  auto col = [&](const std::string& name) { return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin()); };
  // Every row against `capsule aero` at its point (the second path: its own solver and evaluation).
  for (std::size_t r = 1; r < rows.size(); r += 5) {
    const auto& row = rows[r];
    const std::string cg = row[0] == "0" ? "-1.145,0,0.038" : "-1.145,0,0.028";
    const auto a = json_of("aero --shape gemini --segments 72 --case gemini --mach " + row[1] + " --alpha-deg " + row[2] +
                           " --beta-deg " + row[3] + " --cg " + cg + " --json")["cases"][0];
    for (const char* k : {"CA", "CY", "CN", "Cl", "Cm", "Cn", "CL", "CD", "CC"}) {
      CAPTURE(r, k);
      // Both print round-trip digits of the same evaluation: equal to 1e-12 (bitwise in practice).
      CHECK(std::stod(row[col(k)]) == within(a[k].get<double>(), 1e-12));
    }
  }
  // The sidecar names the conventions, the mesh and the program.
  const auto side = nlohmann::json::parse(slurp(dir / "database.json"));
  for (const char* k : {"reference", "conventions", "laws", "mesh", "version", "command", "files"}) CHECK(side.contains(k));
  CHECK(side["mesh"]["triangles"].get<int>() > 1000);
  CHECK(side["mesh"]["fingerprint"].get<std::string>().rfind("fnv1a64:", 0) == 0);
  // DAVE-ML: the checkData reproduce through the library's reader, and a grid point equals the CSV.
  const auto dave = capsule::aero::DaveMLModel::read(dir / "database_cg1.dml");
  CHECK(dave.check_shots().size() >= 3);
  CHECK(dave.max_check_error() < 1e-12);
  CHECK(side["threads"].get<int>() >= 1);
  // The breakpoints as the case wrote them: 0, 10, 20 deg and beta 0, 5 (not 9.9999999999999982).
  {
    pugi::xml_document dml;
    REQUIRE(dml.load_file((dir / "database_cg1.dml").c_str()));
    std::set<std::string> bps;
    for (auto bp : dml.child("DAVEfunc").children("breakpointDef")) bps.insert(bp.child_value("bpVals"));
    std::string all;
    for (const auto& b : bps) all += b;
    CHECK(all.find("10,") != std::string::npos);
    CHECK(all.find("999999") == std::string::npos);
    CHECK(all.find("000001") == std::string::npos);
  }
  for (std::size_t r = 1; r < rows.size(); ++r)
    if (rows[r][0] == "1")
      CHECK(dave.evaluate("Cm", std::stod(rows[r][1]), std::stod(rows[r][2]), std::stod(rows[r][3])) ==
            within(std::stod(rows[r][col("Cm")]), 1e-14));
  // JSBSim: XML with six axes and the grid's Mach breakpoints.
  pugi::xml_document doc;
  REQUIRE(doc.load_file((dir / "jsbsim_aerodynamics_cg0.xml").c_str()));
  const auto aeroel = doc.child("aerodynamics");
  REQUIRE(aeroel);
  std::set<std::string> axes;
  for (auto ax : aeroel.children("axis")) axes.insert(ax.attribute("name").value());
  CHECK(axes == std::set<std::string>{"DRAG", "SIDE", "LIFT", "ROLL", "PITCH", "YAW"});
  // The per-Mach summary: trims near the Newtonian 16.36 deg at CG 0 (the grid is 10 deg coarse:
  // the secant root sits within a degree), and the damping column filled.
  const auto pm = csv_rows(slurp(dir / "per_mach.csv"));
  REQUIRE(pm.size() == 1 + 2 * 2);
  CHECK(std::stod(pm[1][5]) == within(16.36, 1.0));
  CHECK(std::stod(pm[1][14]) < 0);
  // The aero table the flight modules read comes back through AeroTable::read.
  const auto t = capsule::aero::AeroTable::read(dir / "aero_table_cg0.csv");
  CHECK(t.mach().size() == 2);
}

namespace {

// The build's source identity (common/include/capsule/common/source_identity.hpp): what
// cmake/source_identity.cmake writes, in one of its three forms.
bool is_source_identity(const std::string& s) {
  static const std::regex form(R"(([0-9a-f]{12}(-dirty\+[0-9a-f]{16})?)|(src\+[0-9a-f]{16}))");
  return std::regex_match(s, form);
}


}  // namespace

TEST_CASE("cli: version names the source it was built from, and so do the database's files", "[cli][version]") {
  const auto v = json_of("version --json");
  REQUIRE(v.contains("source_identity"));
  const std::string id = v["source_identity"].get<std::string>();
  CAPTURE(id);
  CHECK(is_source_identity(id));
  const Run text = run("version");
  REQUIRE(text.code == 0);
  CHECK_THAT(text.out, Contains("capsule " + v["capsule"].get<std::string>() + " (source " + id + ")"));
  // The database's manifest (inside the resume hash) and its sidecar carry the same identity.
  const fs::path dir = scratch_dir() / "db_identity";
  REQUIRE(run("database " + database_case("db_identity.toml").string() + " -o " + dir.string()).code == 0);
  const auto manifest = nlohmann::json::parse(slurp(dir / "manifest.json"));
  CHECK(manifest["spec"]["source_identity"] == id);
  CHECK(manifest["spec"]["program_version"] == v["capsule"]);
  CHECK(nlohmann::json::parse(slurp(dir / "database.json"))["source_identity"] == id);
}

TEST_CASE("cli: a database run is not resumed by a program built from other sources", "[cli][database][version]") {
  const fs::path c = database_case("db_other_build.toml");
  const fs::path part = scratch_dir() / "db_other_build";
  REQUIRE(run("database " + c.string() + " -o " + part.string() + " --max-chunks 1").code == 0);
  const fs::path mpath = part / "manifest.json";
  auto manifest = nlohmann::json::parse(slurp(mpath));
  // The test's FNV-1a over the spec reproduces the program's hash: the manifest it writes below
  // is the one a build with another identity would have written.
  REQUIRE(capsule::test::fnv1a64(manifest["spec"].dump()) == manifest["spec_hash"].get<std::string>());
  const std::string saved = slurp(mpath);
  // Another build: a different identity, its spec hashed as the program hashes it.
  write_file("db_other_build/manifest.json", capsule::test::as_another_build(manifest).dump(2));
  expect_invalid_input({{"database " + c.string() + " -o " + part.string() + " --resume", "--resume"}});
  // The same folder with its own manifest back resumes to the end: the identity refused it.
  write_file("db_other_build/manifest.json", saved);
  const auto j = json_of("database " + c.string() + " -o " + part.string() + " --resume --json");
  CHECK(j["complete"].get<bool>());
}

TEST_CASE("cli: a database run stopped and resumed, and shards merged, equal the single run", "[cli][database]") {
  const fs::path c = database_case("db_resume.toml");
  const fs::path single = scratch_dir() / "db_ref", part = scratch_dir() / "db_part";
  REQUIRE(run("database " + c.string() + " -o " + single.string()).code == 0);
  const std::string reference = slurp(single / "database.csv"), ref_pm = slurp(single / "per_mach.csv");
  // Stopped after two of the five tasks (3 attitude chunks + 2 damping), then resumed.
  const auto j1 = json_of("database " + c.string() + " -o " + part.string() + " --max-chunks 2 --json");
  CHECK_FALSE(j1["complete"].get<bool>());
  CHECK(j1["tasks_done"] == 2);
  CHECK_FALSE(fs::exists(part / "database.csv"));
  const auto j2 = json_of("database " + c.string() + " -o " + part.string() + " --resume --json");
  CHECK(j2["complete"].get<bool>());
  CHECK(j2["tasks_computed_now"] == 3);
  CHECK(slurp(part / "database.csv") == reference);
  CHECK(slurp(part / "per_mach.csv") == ref_pm);
  // Killed (SIGKILL) as soon as its first chunk is on disk, then resumed: the same bytes as the run
  // of the same case without interruption, no temporaries. The case has 11 attitude chunks and two
  // damping tasks after them (each a split-model build), so the kill lands well before the end.
  const fs::path slow = database_case("db_slow.toml", "");
  {
    std::string text = slurp(slow);
    text.replace(text.find("alpha_deg = \"0:20:10\""), 21, "alpha_deg = \"0:20:2\" ");
    write_file("db_slow.toml", text);
  }
  const fs::path slow_ref = scratch_dir() / "db_slow_ref", killed = scratch_dir() / "db_killed";
  REQUIRE(run("database " + slow.string() + " -o " + slow_ref.string()).code == 0);
  const std::string cmd = capsule::test::capsule_exe().string() + " database " + slow.string() + " -o " + killed.string() +
                          " >/dev/null 2>&1 & pid=$!; for i in $(seq 6000); do [ -e " + (killed / "chunks" / "a_000000.csv").string() +
                          " ] && break; sleep 0.01; done; kill -9 $pid; wait $pid 2>/dev/null; true";
  REQUIRE(std::system(cmd.c_str()) == 0);
  REQUIRE(fs::exists(killed / "chunks" / "a_000000.csv"));
  CHECK_FALSE(fs::exists(killed / "database.json"));  // killed before it finished
  REQUIRE(run("database " + slow.string() + " -o " + killed.string() + " --resume").code == 0);
  CHECK(slurp(killed / "database.csv") == slurp(slow_ref / "database.csv"));
  CHECK(slurp(killed / "per_mach.csv") == slurp(slow_ref / "per_mach.csv"));
  for (const fs::path& d : {killed, killed / "chunks"})
    for (const auto& e : fs::directory_iterator(d)) CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
  // Resuming another case's folder is refused.
  const fs::path other = database_case("db_other.toml", "[laws]\nleeward = \"vacuum\"\n");
  expect_invalid_input({{"database " + other.string() + " -o " + part.string() + " --resume", "--resume"}});
  // Three shards, merged.
  std::string dirs;
  for (int i = 0; i < 3; ++i) {
    const fs::path s = scratch_dir() / ("db_shard" + std::to_string(i));
    const auto js = json_of("database " + c.string() + " -o " + s.string() + " --shard " + std::to_string(i) + "/3 --json");
    CHECK_FALSE(js["complete"].get<bool>());
    dirs += " " + s.string();
  }
  const fs::path merged = scratch_dir() / "db_merged";
  REQUIRE(run("database merge -o " + merged.string() + dirs).code == 0);
  CHECK(slurp(merged / "database.csv") == reference);
  CHECK(slurp(merged / "per_mach.csv") == ref_pm);
  CHECK(slurp(merged / "aero_table_cg1.csv") == slurp(single / "aero_table_cg1.csv"));
  // A missing shard is named.
  const std::string two = (scratch_dir() / "db_shard0").string() + " " + (scratch_dir() / "db_shard1").string();
  expect_invalid_input({{"database merge -o " + (scratch_dir() / "db_merged2").string() + " " + two, "merge"}});
  // Merging another case's shards into the same folder does not reuse the first case's chunks.
  const fs::path single_other = scratch_dir() / "db_other_ref", other_shard = scratch_dir() / "db_other_shard";
  REQUIRE(run("database " + other.string() + " -o " + single_other.string()).code == 0);
  REQUIRE(run("database " + other.string() + " -o " + other_shard.string() + " --shard 0/1").code == 0);
  REQUIRE(run("database merge -o " + merged.string() + " " + other_shard.string()).code == 0);
  CHECK(slurp(merged / "database.csv") == slurp(single_other / "database.csv"));
  CHECK(slurp(merged / "database.csv") != reference);
  // A fresh run into a folder of a larger case leaves none of its outputs behind.
  std::string text = slurp(c);
  const std::size_t at = text.find("cg_m");
  text.replace(at, text.find('\n', at) - at, "cg_m = [[-1.145, 0.0, 0.038]]");
  const fs::path one_cg = write_file("db_one_cg.toml", text);
  REQUIRE(run("database " + one_cg.string() + " -o " + single.string()).code == 0);
  CHECK(fs::exists(single / "aero_table_cg0.csv"));
  CHECK_FALSE(fs::exists(single / "aero_table_cg1.csv"));
  CHECK_FALSE(fs::exists(single / "database_cg1.dml"));
}

TEST_CASE("cli: bad database cases exit 3 naming the file, key and line", "[cli][database]") {
  const fs::path unknown = write_file("db_unknown.toml", "[body]\nshape = \"gemini\"\n[flow]\nmach = [5]\nalpha_degs = \"0:10:5\"\n");
  const Run r = run("database " + unknown.string() + " -o " + (scratch_dir() / "db_x").string());
  CHECK(r.code == 3);
  CHECK_THAT(r.err, Contains("db_unknown.toml:5") && Contains("alpha_degs"));
  const fs::path regular = write_file("not_a_folder", "x");
  expect_invalid_input({
      {"database " + write_file("db_mesh.toml", "[body]\nmesh = \"nope.glb\"\n[flow]\nmach = [5]\n").string(), "nope.glb"},
      {"database " + write_file("db_empty.toml", "[body]\nshape = \"gemini\"\n[reference]\ncase = \"gemini\"\n[flow]\nmach = []\n").string(),
       "flow.mach"},
      {"database " + write_file("db_shape.toml", "[body]\nshape = \"teapot\"\n[flow]\nmach = [5]\n").string(), "teapot"},
      {"database " + write_file("db_param.toml", "[body]\nshape = \"gemini\"\n[body.parameters]\nwing-span = 3\n[flow]\nmach = [5]\n").string(),
       "wing-span"},
      {"database " + write_file("db_syntax.toml", "[body\nshape = 1\n").string(), "db_syntax.toml:1"},
      {"database " + database_case("db_out.toml").string() + " -o " + (regular / "sub").string(), "-o"},
      {"database " + database_case("db_shardbad.toml").string() + " --shard 3/3", "--shard"},
      {"database no_such_case.toml", "no_such_case.toml"},
      {"database " + write_file("db_inf.toml", "[body]\nshape = \"gemini\"\n[reference]\ncase = \"gemini\"\n[flow]\nmach = [5, inf]\n").string(),
       "flow.mach"},
      {"database " + write_file("db_nocg.toml", "[body]\nshape = \"gemini\"\n[reference]\narea_m2 = 4\nlength_m = 1\n[flow]\nmach = [5]\n").string(),
       "reference.cg_m"},
      {"database " + write_file("db_noref.toml", "[body]\nshape = \"gemini\"\n[reference]\ncg_m = [0, 0, 0]\n[flow]\nmach = [5]\n").string(),
       "db_noref.toml"},
      {"database " + write_file("db_units.toml", "[body]\nshape = \"gemini\"\nunits = \"mm\"\n[flow]\nmach = [5]\n").string(),
       "body.units"},
      {"database " + database_case("db_maxchunks.toml").string() + " --max-chunks 0", "--max-chunks"},
  });
  // A CG with no stable trim (on the axis) still gives the database; its damping column is empty
  // and a warning names the CG.
  const fs::path axis = write_file("db_axis.toml", slurp(database_case("db_axis.toml")).replace(
      slurp(database_case("db_axis.toml")).find("[-1.145, 0.0, 0.028]"), 20, "[-1.145, 0.0, 0.000]"));
  const Run ra = run("database " + axis.string() + " -o " + (scratch_dir() / "db_axis").string());
  CAPTURE(ra.err);
  REQUIRE(ra.code == 0);
  CHECK_THAT(ra.err, Contains("warning: laws.damping") && Contains("CG 1"));
  const auto side = nlohmann::json::parse(slurp(scratch_dir() / "db_axis" / "database.json"));
  CHECK(side["damping_missing"].size() == 1);
  CHECK(fs::exists(scratch_dir() / "db_axis" / "damping_table_cg0.csv"));
}

TEST_CASE("cli: a database run that fails leaves the folder's earlier database as it was", "[cli][database]") {
  // Issue 16, item 9: values that pass each key's own check but make infinite coefficients
  // (cp_max = 1e308; before, also a CG or Mach of 1e308) exited 3 blaming the DAVE-ML file after
  // the earlier database.json, per_mach.csv, .dml and .xml had been deleted. Now they are refused
  // before the folder is touched, and a finalize writes every output aside before it replaces any.
  const fs::path dir = scratch_dir() / "db_keep";
  const Run first = run("database " + database_case("db_keep.toml").string() + " -o " + dir.string());
  REQUIRE(first.code == 0);
  std::map<std::string, std::string> before;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) before[e.path().filename().string()] = slurp(e.path());
  REQUIRE(before.count("database.json") == 1);
  REQUIRE(before.count("database_cg1.dml") == 1);
  const fs::path huge = write_file("db_huge.toml", slurp(database_case("db_huge.toml")).replace(
      slurp(database_case("db_huge.toml")).find("mach = [5, 20]"), 14, "mach = [5, 20]\ncp_max = 1e308"));
  const Run r = run("database " + huge.string() + " -o " + dir.string());
  CAPTURE(r.err);
  CHECK(r.code == 3);
  CHECK(count_lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("db_huge.toml") && Contains("not finite") && Contains("nothing was written"));
  std::map<std::string, std::string> after;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) after[e.path().filename().string()] = slurp(e.path());
  CHECK(after == before);

  // A good run with one CG fewer replaces the whole earlier database: no cg1 file survives it.
  const std::string two_cgs = "[[-1.145, 0.0, 0.038], [-1.145, 0.0, 0.028]]";
  const fs::path one = write_file("db_one.toml", slurp(database_case("db_one.toml")).replace(
      slurp(database_case("db_one.toml")).find(two_cgs), two_cgs.size(), "[-1.145, 0.0, 0.038]"));
  const Run again = run("database " + one.string() + " -o " + dir.string());
  CAPTURE(again.err);
  REQUIRE(again.code == 0);
  CHECK_FALSE(fs::exists(dir / "database_cg1.dml"));
  CHECK_FALSE(fs::exists(dir / ".finalize"));
  CHECK(fs::exists(dir / "database_cg0.dml"));
  CHECK(nlohmann::json::parse(slurp(dir / "database.json"))["reference"]["cgs_m"].size() == 1);
}

TEST_CASE("cli: an open or inside-out or zero-area surface and a CG outside the body are said and not passed over", "[cli][aero]") {
  // Issue 16, item 10: these printed coefficients (NaN L/D for a degenerate mesh) with exit 0 and
  // no word. The references: a sphere's surface with one triangle removed has a hole, so its area
  // vectors no longer sum to zero; with every triangle's winding reversed it encloses -V.
  const fs::path obj = scratch_dir() / "ball.obj";
  REQUIRE(run("mesh generate sphere --segments 24 -o " + obj.string()).code == 0);
  std::vector<std::string> lines;
  {
    std::istringstream in(slurp(obj));
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  std::string open_text, inverted_text;
  bool dropped = false;
  for (const std::string& l : lines) {
    if (l.rfind("f ", 0) == 0) {
      std::istringstream f(l.substr(2));
      std::string a, b, c;
      f >> a >> b >> c;
      inverted_text += "f " + a + " " + c + " " + b + "\n";
      if (!dropped) {
        dropped = true;
        continue;
      }
    } else {
      inverted_text += l + "\n";
    }
    open_text += l + "\n";
  }
  const std::string flow = " --mach 10 --ref-area 1 --ref-length 1 --alpha-deg 0 --json";
  const fs::path open = write_file("open.obj", open_text);
  const Run ro = run("aero " + open.string() + flow);
  REQUIRE(ro.code == 0);
  CHECK_THAT(ro.err, Contains("warning: ") && Contains("open.obj: the surface is not closed"));
  const auto jo = nlohmann::json::parse(ro.out);
  REQUIRE(jo["warnings"].size() == 1);
  CHECK_THAT(jo["warnings"][0].get<std::string>(), Contains("not closed"));

  const fs::path inverted = write_file("inverted.obj", inverted_text);
  const Run ri = run("aero " + inverted.string() + flow);
  REQUIRE(ri.code == 0);
  CHECK_THAT(ri.err, Contains("inside out"));

  // The closed, outward sphere: no warning, no "warnings" key.
  const Run rc = run("aero " + obj.string() + flow);
  REQUIRE(rc.code == 0);
  CHECK(rc.err.empty());
  CHECK_FALSE(nlohmann::json::parse(rc.out).contains("warnings"));

  // One degenerate triangle: nothing to integrate, exit 3 (it printed NaN L/D before).
  const fs::path flat = write_file("flat.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                                               "vertex 2 0 0\nendloop\nendfacet\nendsolid x\n");
  const Run rf = run("aero " + flat.string() + flow);
  CHECK(rf.code == 3);
  CHECK_THAT(rf.err, Contains("zero area") && Contains("nothing to integrate"));

  // A CG far outside the Gemini (the issue's (100, 50, -30) m).
  const Run rg = run("aero --shape gemini --case gemini --cg 100,50,-30 --alpha-deg 0 --json");
  REQUIRE(rg.code == 0);
  CHECK_THAT(rg.err, Contains("moment reference") && Contains("outside the body"));
  CHECK(nlohmann::json::parse(rg.out)["warnings"].size() == 1);
  // The report's CG is inside: no warning.
  CHECK(run("trim --shape gemini --case gemini").err.empty());
}

TEST_CASE("cli: work beyond the run budget is refused up front naming the flag and the limit", "[cli][budget]") {
  // Issue 16, item 5: each list was capped, their product not (3.9 GB from two lists), a
  // database of 2.5e9 rows was accepted, `pitch --output-interval-s 1e-6` wrote 3 GB. The limits
  // are exact: the reference is the count the flags ask for (5 x 5 = 25 attitudes).
  const std::string sphere = "aero --shape sphere --segments 24 --mach 10 --ref-area 1 --ref-length 1 ";
  const std::string grid = "--alpha-deg 0:40:10 --beta-deg 0:8:2";  // 5 x 5
  CHECK(run(sphere + grid + " --max-rows 25").code == 0);
  const Run over = run(sphere + grid + " --max-rows 24");
  CHECK(over.code == 3);
  CHECK(count_lines(over.err) == 1);
  CHECK_THAT(over.err, Contains("--alpha-deg: 25 rows") && Contains("budget of 24 rows") && Contains("--max-rows"));
  // The program's flags may come before the subcommand too.
  CHECK(run("--max-rows 24 " + sphere + grid).code == 3);
  const fs::path vtk = scratch_dir() / "budget_vtk";
  fs::create_directories(vtk);
  const Run files = run(sphere + grid + " --vtk " + vtk.string() + " --max-files 24");
  CHECK(files.code == 3);
  CHECK_THAT(files.err, Contains("--vtk: 25 files") && Contains("--max-files"));
  CHECK(fs::is_empty(vtk));

  expect_invalid_input({
      {sphere + "--alpha-deg 0:1:1e-5 --beta-deg 0:1:1e-5", "--max-rows"},
      {"pitch --output-interval-s 1e-6", "--output-interval-s"},
      {"pitch --output-interval-s 1e-6", "--max-samples"},
      {"--max-rows 0 version", "--max-rows"},
      {"--max-rows nan version", "--max-rows"},
  });
  // A database of 1e4 x 1e4 rows: refused before its folder exists.
  const fs::path big = write_file("db_big.toml", "name = \"x\"\ncase = \"gemini\"\n[body]\nshape = \"gemini\"\n[flow]\n"
                                                 "mach = {start = 2, stop = 30, count = 10000}\n"
                                                 "alpha_deg = {start = 0, stop = 180, count = 10000}\n");
  const fs::path out = scratch_dir() / "db_big";
  const Run db = run("database " + big.string() + " -o " + out.string());
  CHECK(db.code == 3);
  CHECK_THAT(db.err, Contains("db_big.toml: flow.alpha_deg: 1e+08 rows") && Contains("--max-rows"));
  CHECK_FALSE(fs::exists(out));
  // A what-if of 1000 x 1000 points.
  const fs::path w = write_file("w_big.toml", "title = \"t\"\ncase = \"gemini\"\n[body]\nshape = \"gemini\"\n[sweep]\n"
                                              "cg_x_m = {start = -1.3, stop = -1.0, count = 1000}\n"
                                              "cg_z_m = {start = 0.0, stop = 0.05, count = 1000}\n[entry]\nenabled = false\n");
  const Run wr = run("whatif " + w.string() + " -o " + (scratch_dir() / "w_big").string());
  CHECK(wr.code == 3);
  CHECK_THAT(wr.err, Contains("[sweep]: 1e+06 points") && Contains("--max-points"));
}

TEST_CASE("cli: messages name the real problem and values that slipped through are refused", "[cli]") {
  // Issue 16, item 11: each of these misled or was accepted before.
  const std::string sphere = "aero --shape sphere --segments 16 --ref-area 1 --ref-length 1 ";
  // Numbers are echoed as their shortest text: not 309 digits, not "0.000000".
  const Run huge = run(sphere + "--mach 10 --alpha-deg 1e308");
  CHECK(huge.code == 3);
  CHECK_THAT(huge.err, Contains("--alpha-deg: 1e+308 deg is outside -180..180"));
  CHECK(huge.err.size() < 120);
  const Run tiny = run(sphere + "--mach 4.9e-324");
  CHECK(tiny.code == 3);
  CHECK_THAT(tiny.err, Contains("--mach") && Contains("got 5e-324"));
  // A subnormal number is a number (it was "'1e-308' is not a number").
  CHECK(run(sphere + "--mach 10 --alpha-deg 1e-308").code == 0);
  const fs::path scan = write_file("scan.toml", "title = \"t\"\ncase = \"gemini\"\n[body]\nshape = \"gemini\"\nsegments = 24\n"
                                                "[trim]\nscan_step_deg = 1e-12\n[entry]\nenabled = false\n");
  const fs::path esc_case = write_file("esc.toml", "name = \"G\\u001bemini\"\ncase = \"gemini\"\n[body]\nshape = \"gemini\"\n"
                                                   "segments = 24\n[flow]\nmach = [10]\nalpha_deg = [0, 10]\n");
  expect_invalid_input({
      {"database " + database_case("db_shard.toml").string() + " --shard 0/-1", "--shard"},
      {"database " + database_case("db_shard.toml").string() + " --shard ' 1/2'", "--shard"},
      {"database " + database_case("db_shard.toml").string() + " --shard ''", "--shard: an empty value"},
      {"database /dev/zero", "/dev/zero: is not a regular file"},
      {"mesh generate gemini --max-edge 0 -o " + (scratch_dir() / "e.stl").string(), "--max-edge"},
      {sphere + "--mach 10 --gamma ''", "--gamma: an empty value"},
      {"deorbit --altitude-km 300 --dv-mps 100 --inclination-deg nan", "--inclination-deg: NaN"},
      {"tunnel free --shape gemini --segments 24 --case gemini --mach 6 --q-Pa 20000 --spring 112 --damping 0.005 --sample-rate-hz 0",
       "--sample-rate-hz"},
      {"tunnel free --shape gemini --segments 24 --case gemini --mach 6 --q-Pa 20000 --spring 112 --damping 0.005 --check-tables -1",
       "--check-tables"},
      {"tunnel free --shape gemini --segments 24 --case gemini --mach 6 --q-Pa 20000 --spring 112 --damping 0.005 --check-tables 0",
       "--check-tables"},
      {"whatif " + scan.string() + " -o " + (scratch_dir() / "scan").string(), "scan_step_deg"},
  });
  // An ESC in a case's name: the DAVE-ML file stays well-formed XML.
  const fs::path out = scratch_dir() / "esc";
  const Run r = run("database " + esc_case.string() + " -o " + out.string());
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  pugi::xml_document doc;
  CHECK(doc.load_file((out / "database_cg0.dml").c_str()));
}
