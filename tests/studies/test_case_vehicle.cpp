// The case layer's vehicle and mission (studies/case.hpp): [vehicle] and [mission] read to the
// same values as the what-if's older spellings ([entry] mass_kg, the orbit under [deorbit]),
// checked against TR-651's Gemini numbers (sec. 6.3: m = 2178 kg, c = 1.143 m, I_y = m c^2; ch. 3:
// the Gemini XII orbit 287.06 x 260.76 km, dV 97.6 m/s), and the --config file's [vehicle] and
// [mission] set the same flags a command line gives.
#include <catch2/catch.hpp>

#include <string>

#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/dynamics/orbit.hpp"
#include "capsule/studies/case.hpp"
#include "../support/run_program.hpp"

using namespace capsule;
using Catch::Matchers::Contains;

namespace {

studies::Case whatif_text(const std::string& text) {
  return studies::read_case_text(text, "case.toml", ".", studies::CaseJob::whatif);
}

std::string error_of(const std::string& text) {
  try {
    whatif_text(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* kBody = R"(case = "gemini"
[body]
shape = "gemini"
segments = 24
)";

}  // namespace

TEST_CASE("vehicle: the Gemini module by default, I_y = m c^2 (TR-651 sec. 6.3)") {
  const studies::Vehicle v;
  // The report's values exactly: 2178 kg, and m c^2 = 2178 x 1.143^2 = 2845.4 kg m^2 (the report
  // rounds it to 2845). Closed form to double rounding: relative 1e-15.
  CHECK(v.mass_kg == 2178.0);
  CHECK(v.pitch_inertia_kg_m2(1.143) == Approx(2178.0 * 1.143 * 1.143).epsilon(1e-15));
  CHECK(v.pitch_inertia_kg_m2(1.143) == Approx(2845.0).margin(0.5));
  studies::Vehicle given;
  given.Iy_kg_m2 = 2600.0;
  CHECK(given.pitch_inertia_kg_m2(1.143) == 2600.0);  // a given I_y is used as given
  given.mass_kg = 0.0;
  try {
    given.validate();
    FAIL("a zero mass was accepted");
  } catch (const InputError& e) {
    CHECK(e.field() == "vehicle.mass_kg");
  }
}

TEST_CASE("vehicle: [vehicle] mass_kg is the entry's mass, as [entry] mass_kg was") {
  const auto a = whatif_text(std::string(kBody) + "[vehicle]\nmass_kg = 1990\nIy_kg_m2 = 2500\n[entry]\n");
  const auto b = whatif_text(std::string(kBody) + "[entry]\nmass_kg = 1990\n");
  CHECK(a.whatif.entry.mass_kg == 1990.0);
  CHECK(b.whatif.entry.mass_kg == 1990.0);
  CHECK(a.vehicle.mass_kg == 1990.0);
  CHECK(b.vehicle.mass_kg == 1990.0);
  REQUIRE(a.vehicle.Iy_kg_m2);
  CHECK(*a.vehicle.Iy_kg_m2 == 2500.0);
  CHECK(a.given.mass);
  CHECK(b.given.mass);

  CHECK_THAT(error_of(std::string(kBody) + "[vehicle]\nmass_kg = 1990\n[entry]\nmass_kg = 1990\n"),
             Contains("case.toml:8: [entry] mass_kg: the vehicle's mass is given in [vehicle] mass_kg too"));
  CHECK_THAT(error_of(std::string(kBody) + "[vehicle]\nmass_kg = -1\n"), Contains("case.toml:6: [vehicle] mass_kg: must be positive"));
  CHECK_THAT(error_of(std::string(kBody) + "[vehicle]\nIy_kg_m2 = 0\n"), Contains("case.toml:6: [vehicle] Iy_kg_m2: must be positive"));
  CHECK_THAT(error_of(std::string(kBody) + "[vehicle]\nmass = 1990\n"), Contains("unknown key 'mass' in [vehicle]"));
  // A mesh of no named case needs the mass; [vehicle] gives it as [entry] mass_kg did.
  const std::string preset_free = "[body]\nshape = \"gemini\"\nsegments = 24\n[reference]\narea_m2 = 4.1043\nlength_m = 1.143\n"
                                  "cg_m = [-1.145, 0, 0.038]\n[flow]\nmach = 20\n";
  CHECK_THAT(error_of(preset_free + "[entry]\n"), Contains("[entry] mass_kg: required"));
  CHECK(whatif_text(preset_free + "[vehicle]\nmass_kg = 2178\n[entry]\n").whatif.entry.mass_kg == 2178.0);
}

TEST_CASE("mission: the Gemini XII orbit and burn by default, [mission] and [deorbit] read alike") {
  const studies::Mission m;
  // Chapter 3's orbit: a = R + (h_a + h_p)/2 = 6652.07 km for the report's Earth (R = 6378.16 km),
  // as tests/dynamics/test_orbit.cpp checks the orbit library; here the case layer's default is that orbit.
  CHECK(m.orbit.semi_major_axis_m / 1e3 == Approx(6652.07).epsilon(0).margin(0.005));
  CHECK(m.dv_m_s == 97.6);
  CHECK_FALSE(m.phi_rad);

  const char* kDeorbitOnly = R"([deorbit]
apogee_km = 300
perigee_km = 250
dv_mps = [90, 100]
phi_deg = ["optimal", 12]
interface_altitude_km = 120
inclination_deg = 28.5
)";
  const char* kMissionAndDeorbit = R"([mission]
apogee_km = 300
perigee_km = 250
interface_altitude_km = 120
inclination_deg = 28.5
[deorbit]
dv_mps = [90, 100]
phi_deg = ["optimal", 12]
)";
  const auto a = whatif_text(kDeorbitOnly);
  const auto b = whatif_text(kMissionAndDeorbit);
  REQUIRE(a.deorbit);
  REQUIRE(b.deorbit);
  // The second spelling against the orbit library directly: the same function of the same heights.
  const auto orbit = dynamics::orbit_from_apsides(300e3, 250e3);
  for (const auto* c : {&a, &b}) {
    CHECK(c->deorbit->orbit.semi_major_axis_m == orbit.semi_major_axis_m);
    CHECK(c->deorbit->orbit.eccentricity == orbit.eccentricity);
    CHECK(c->deorbit->dv_m_s == std::vector<double>{90, 100});
    REQUIRE(c->deorbit->phi_rad.size() == 2);
    CHECK_FALSE(c->deorbit->phi_rad[0]);
    CHECK(*c->deorbit->phi_rad[1] == 12 * kDeg);
    CHECK(c->deorbit->interface_altitude_m == 120e3);
    CHECK(c->deorbit->inclination_rad == 28.5 * kDeg);
    CHECK(c->phi_text == std::vector<std::string>{"optimal", "12"});
    // The case's mission is the orbit the file gives, in either spelling.
    CHECK(c->mission.orbit.semi_major_axis_m == orbit.semi_major_axis_m);
    CHECK(c->mission.interface_altitude_m == 120e3);
  }

  // [mission] alone gives [deorbit] its one dV and phi.
  const auto one = whatif_text("[mission]\naltitude_km = 280\ndv_mps = 110\nphi_deg = 15\n[deorbit]\n");
  CHECK(one.deorbit->dv_m_s == std::vector<double>{110});
  REQUIRE(one.deorbit->phi_rad.size() == 1);
  CHECK(*one.deorbit->phi_rad[0] == 15 * kDeg);
  CHECK(one.phi_text == std::vector<std::string>{"15"});
  CHECK(one.deorbit->orbit.semi_major_axis_m == dynamics::circular_orbit(280e3).semi_major_axis_m);

  CHECK_THAT(error_of("[mission]\ndv_mps = 97.6\n[deorbit]\ndv_mps = [90, 100]\n"),
             Contains("case.toml:4: [deorbit] dv_mps: given in [mission] too"));
  CHECK_THAT(error_of("[mission]\naltitude_km = 280\n[deorbit]\napogee_km = 300\nperigee_km = 250\n"),
             Contains("[deorbit]: the orbit is given in [mission] too"));
  CHECK_THAT(error_of("[mission]\ndv_mps = -5\n[deorbit]\n"), Contains("case.toml:2: [mission] dv_mps: every dV must be a positive speed"));
  CHECK_THAT(error_of("[mission]\nphi_deg = [1, 2]\n[deorbit]\n"), Contains("[mission] phi_deg: one angle or \"optimal\""));
  CHECK_THAT(error_of("[mission]\napogee_km = 300\n[deorbit]\n"), Contains("[mission]: apogee_km and perigee_km go together"));
}

TEST_CASE("vehicle and mission: a --config file's [vehicle] and [mission] are the command's flags") {
  const test::ScratchFiles files{"case_vehicle"};
  const auto cfg = files.write("pitch.toml", "[vehicle]\nmass_kg = 2000\nIy_kg_m2 = 2600\n");
  // The reference: the same command with the flags on the command line (the file only sets them).
  const auto from_file = test::run_capsule("--config " + test::sh_quote(cfg.string()) + " pitch --json");
  const auto from_flags = test::run_capsule("pitch --mass-kg 2000 --Iy 2600 --json");
  REQUIRE(from_flags.code == 0);
  CHECK(from_file.code == 0);
  CHECK(from_file.out == from_flags.out);
  const auto defaults = test::run_capsule("pitch --json");
  CHECK(defaults.out != from_flags.out);  // the values change the run: the comparison above can fail

  const auto mission = files.write("deorbit.toml", "[mission]\naltitude_km = 280\ndv_mps = 90\nphi_deg = 10\n");
  const auto d_file = test::run_capsule("--config " + test::sh_quote(mission.string()) + " deorbit --json");
  const auto d_flags = test::run_capsule("deorbit --altitude-km 280 --dv-mps 90 --phi-deg 10 --json");
  REQUIRE(d_flags.code == 0);
  CHECK(d_file.out == d_flags.out);

  // A command without the value's flag refuses it, naming the key and the flag.
  const auto refused = test::run_capsule("--config " + test::sh_quote(cfg.string()) + " deorbit --json");
  CHECK(refused.code != 0);
  CHECK_THAT(refused.err, Contains("vehicle.mass_kg: `capsule deorbit` takes no such value (--mass-kg"));
}
