// `capsule --config FILE COMMAND` (apps/config.hpp, studies::read_command_config; docs/config.md):
// the case's shared sections and the command's own section read by the case layer, flags on the
// command line overriding them, and nothing in the file ignored (issue 15, point 1; issue 16,
// items 4 and 8: before, a syntax error, binary bytes, unknown keys, `mach = nan` or keys outside
// the command's section exited 0 and were dropped without a word, /dev/zero was read for ever
// and a FIFO blocked).
#include <catch2/catch.hpp>
#include <sys/stat.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "../support/run_program.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using capsule::test::count_lines;
using capsule::test::Run;
using capsule::test::sh_quote;

namespace {

const fs::path& scratch() { return capsule::test::scratch_dir("config"); }
fs::path config(const std::string& name, const std::string& text) {
  return capsule::test::write_file(scratch() / name, text);
}
Run run(const std::string& args) { return capsule::test::run_capsule(args); }
nlohmann::json json_of(const std::string& args) {
  const Run r = run(args);
  CAPTURE(args, r.err);
  REQUIRE(r.code == 0);
  return nlohmann::json::parse(r.out);
}

// The attitudes' coefficients of an aero --json run: what must not depend on where the values came from.
std::vector<double> coefficients(const nlohmann::json& j) {
  std::vector<double> v;
  for (const auto& c : j["cases"])
    for (const char* k : {"mach", "alpha_deg", "beta_deg", "CA", "CN", "CY", "Cm", "Cn", "Cl"}) v.push_back(c[k].get<double>());
  return v;
}

}  // namespace

TEST_CASE("config: the case's sections and the command's section give what the same flags give", "[cli][config]") {
  // The reference is the same run with every value as a flag: a second path to the same values.
  const auto flags = json_of("aero --shape sphere-cone --cone-half-angle-deg 60 --segments 48 --mach 12 --gamma 1.3 "
                             "--cp-max newtonian --ref-area 2.5 --ref-length 1.5 --cg -0.4,0,0.02 --leeward vacuum "
                             "--alpha-deg 0,10,25 --beta-deg 0,4 --threads 1 --json");
  const fs::path f = config("all.toml", R"(# every shared section, and the command's own
[body]
shape = "sphere-cone"
segments = 48
[body.parameters]
cone_half_angle_deg = 60
[reference]
area_m2 = 2.5
length_m = 1.5
cg_m = [-0.4, 0, 0.02]
[flow]
mach = 12
gamma = 1.3
cp_max = "newtonian"
[laws]
leeward = "vacuum"
[aero]
alpha-deg = [0, 10, 25]
beta_deg = "0,4"
threads = 1
json = true
)");
  const auto file = json_of("--config " + sh_quote(f.string()) + " aero");
  CHECK(coefficients(file) == coefficients(flags));  // bit for bit: the same doubles reach the solver
  CHECK(file["moment_reference_m"] == flags["moment_reference_m"]);
  CHECK(file["threads"] == 1);
}

TEST_CASE("config: a flag on the command line overrides the file, a named case fills the rest", "[cli][config]") {
  const fs::path f = config("gemini.toml", "case = \"gemini\"\n[body]\nshape = \"gemini\"\n[flow]\nmach = 10\n"
                                           "[aero]\nalpha-deg = 12\njson = true\n");
  const auto from_file = json_of("--config " + sh_quote(f.string()) + " aero");
  CHECK(from_file["cases"][0]["mach"] == 10);
  const auto overridden = json_of("--config " + sh_quote(f.string()) + " aero --mach 20 --alpha-deg 14");
  CHECK(overridden["cases"][0]["mach"] == 20);
  CHECK(overridden["cases"][0]["alpha_deg"] == 14);
  const auto flags = json_of("aero --shape gemini --case gemini --mach 20 --alpha-deg 14 --json");
  CHECK(coefficients(overridden) == coefficients(flags));
  // Another command's section is checked but not applied: trim's flags do not reach aero.
  const fs::path g = config("two.toml", "case = \"gemini\"\n[body]\nshape = \"gemini\"\n[flow]\nmach = 20\n"
                                        "[aero]\nalpha-deg = 14\njson = true\n[trim]\nalpha-range-deg = \"0:30\"\n");
  CHECK(coefficients(json_of("--config " + sh_quote(g.string()) + " aero")) == coefficients(flags));
}

TEST_CASE("config: a relative mesh is the file's folder's, and --config works for nested commands", "[cli][config]") {
  fs::create_directories(scratch() / "case");
  const Run gen = run("mesh generate sphere --segments 32 -o " + sh_quote((scratch() / "case" / "ball.stl").string()));
  REQUIRE(gen.code == 0);
  const fs::path f = config("case/ball.toml", "[body]\nmesh = \"ball.stl\"\n[mesh.check]\njson = true\n");
  // body.mesh is the positional MESH of mesh check; run from another folder.
  capsule::test::RunOptions elsewhere;
  elsewhere.env = "cd / &&";
  const Run r = capsule::test::run_capsule("--config " + sh_quote(f.string()) + " mesh check", elsewhere);
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  CHECK(nlohmann::json::parse(r.out)["closed"] == true);
}

TEST_CASE("config: nothing in the file is ignored, and hostile files are refused", "[cli][config]") {
  REQUIRE(::mkfifo((scratch() / "fifo.toml").c_str(), 0600) == 0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      // file content, what the one line must name
      {"[flow\nmach = 20\n", "bad.toml:1: TOML syntax error"},
      {"mach = 20\n", "bad.toml:1: unknown key 'mach' in the config file's top level"},
      {"[flow]\nmach = nan\n", "bad.toml:2: flow.mach"},
      {"[flow]\nmach = 20\n[flow]\ngamma = 1.4\n", "bad.toml:3: TOML syntax error"},
      {"[aero]\nmach = 20\nmach = 21\n", "bad.toml:3: TOML syntax error"},
      {"[aero]\nalpha-deg = \"0:10\"\nnosuch = 1\n", "bad.toml:3: aero.nosuch: `capsule aero` has no such flag"},
      {"[trim]\nnosuch = 1\n", "bad.toml:2: trim.nosuch: `capsule trim` has no such flag"},
      {"[nosuch]\nx = 1\n", "unknown key 'nosuch'"},
      {"[mesh]\njson = true\n", "mesh.json: `capsule mesh` has no such flag"},
      {"[mesh.nosuch]\njson = true\n", "mesh.nosuch: `capsule mesh` has no subcommand 'nosuch'"},
      {"[reference]\narea_m2 = 1\n[aero]\nref-area = 2\n", "aero.ref-area: --ref-area is given twice in the file"},
      {"[aero]\njson = 3\n", "aero.json: --json is a switch"},
      {"[aero]\nthreads = 0\n", "bad.toml:2: aero.threads"},
      {"[aero]\nmach = \"fast\"\n", "bad.toml:2: aero.mach"},
      {"[flow]\nmach = [10, 20]\n", "flow.mach: a command takes one Mach number"},
      {"[reference]\ncg_m = [[0, 0, 0], [1, 0, 0]]\n", "reference.cg_m: a command takes one CG"},
      {"[laws]\nafterbody = \"table:/dev/zero\"\n", "not a regular file"},
      {std::string("[aero]\njson = true\n\xff\xfe\x00\x01", 20), "bad.toml"},
  };
  for (const auto& [text, what] : cases) {
    const fs::path f = config("bad.toml", text);
    const Run r = run("--config " + sh_quote(f.string()) + " aero --shape sphere --segments 24 --alpha-deg 0");
    CAPTURE(text, r.err);
    CHECK(r.code == 3);
    CHECK(count_lines(r.err) == 1);
    CHECK_THAT(r.err, Contains(what));
  }
  // The shared sections name values a command may not take: mesh check has no Mach number.
  const fs::path m = config("mach.toml", "[flow]\nmach = 20\n");
  const Run no_mach = run("--config " + sh_quote(m.string()) + " mesh check " + sh_quote(m.string()));
  CHECK(no_mach.code == 3);
  CHECK_THAT(no_mach.err, Contains("flow.mach: `capsule mesh check` takes no such value (--mach"));
  // Not regular files: refused at once (a FIFO without a writer would block a plain open()).
  for (const std::string& path : {(scratch() / "fifo.toml").string(), std::string("/dev/zero"), scratch().string(),
                                  (scratch() / "none.toml").string()}) {
    const Run r = run("--config " + sh_quote(path) + " aero --shape sphere --mach 5");
    CAPTURE(path, r.err);
    CHECK(r.code == 3);
    CHECK(count_lines(r.err) == 1);
    CHECK_THAT(r.err, Contains(path) && Contains("config file"));
  }
}
