// The case layer (studies/case.hpp): one reader for the database's and the what-if's TOML
// dialects. The two spellings of a case read to equal values; the values are TR-651's Gemini
// case (sec. 6.3: S = 4.1043 m^2, c = 1.143 m, CG 1.145 m aft and 0.038 m toward +z_B); the
// libraries' errors name their fields and the reader relabels them as the file's keys.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "capsule/aero/cases.hpp"
#include "capsule/aero/database.hpp"
#include "capsule/aero/flow.hpp"
#include "capsule/common/error.hpp"
#include "capsule/studies/case.hpp"
#include "../support/run_program.hpp"

namespace fs = std::filesystem;
using namespace capsule;
using Catch::Matchers::Contains;

namespace {

// The test process's scratch folder, removed when it exits (tests/support/run_program.hpp).
fs::path case_file(const std::string& name, const std::string& text) {
  return test::ScratchFiles{"case"}.write(name, text);
}

// The same case in the database's spelling ([reference] case, the laws under [laws]) and in the
// what-if's (case at the top, the laws under [flow] and [damping]).
const char* kDatabaseSpelling = R"(name = "gemini"
[body]
shape = "gemini"
segments = 36
[reference]
case = "gemini"
[flow]
mach = [20]
cp_max = "modified"
[laws]
shadow = "subsample:2"
leeward = "vacuum"
afterbody = "reattachment"
damping = false
)";
const char* kWhatIfSpelling = R"(name = "gemini"
case = "gemini"
[body]
shape = "gemini"
segments = 36
[flow]
mach = 20
cp_max = "modified"
shadow = "subsample:2"
leeward = "vacuum"
[damping]
afterbody = "reattachment"
enabled = false
)";

void check_equal(const studies::Case& a, const studies::Case& b) {
  // Exact: the same text read by the same code gives the same double.
  CHECK(a.preset == b.preset);
  CHECK(a.aero.flow.mach == b.aero.flow.mach);
  CHECK(a.aero.flow.gamma == b.aero.flow.gamma);
  CHECK(a.aero.flow.cp_max_law == b.aero.flow.cp_max_law);
  CHECK(a.aero.ref.area_m2 == b.aero.ref.area_m2);
  CHECK(a.aero.ref.length_m == b.aero.ref.length_m);
  CHECK(a.aero.ref.point_B == b.aero.ref.point_B);
  CHECK(aero::to_string(a.aero.model.leeward[0]) == aero::to_string(b.aero.model.leeward[0]));
  CHECK(a.shadow.mode == b.shadow.mode);
  CHECK(a.shadow.subsamples == b.shadow.subsamples);
  CHECK(a.afterbody.text == b.afterbody.text);
  CHECK(aero::to_string(a.afterbody.model) == aero::to_string(b.afterbody.model));
  CHECK(a.damping == b.damping);
  CHECK(a.body->shape == b.body->shape);
  CHECK(a.body->resolution.azimuthal_segments == b.body->resolution.azimuthal_segments);
}

}  // namespace

TEST_CASE("case: the database's and the what-if's spellings read to the same case", "[case]") {
  const fs::path db = case_file("db_spelling.toml", kDatabaseSpelling);
  std::string whatif_text = kWhatIfSpelling;
  whatif_text.replace(0, whatif_text.find('\n'), "title = \"gemini\"");  // the what-if names itself by title
  const fs::path wi = case_file("whatif_spelling.toml", whatif_text);
  const fs::path wi_db = case_file("whatif_spelling_db.toml", kWhatIfSpelling);
  const auto a = studies::read_case(db, db.parent_path(), studies::CaseJob::database);
  const auto b = studies::read_case(wi_db, wi_db.parent_path(), studies::CaseJob::database);
  check_equal(a, b);
  std::string db_as_whatif = kDatabaseSpelling;
  db_as_whatif.replace(0, db_as_whatif.find('\n'), "title = \"gemini\"");
  const fs::path dw = case_file("db_spelling_whatif.toml", db_as_whatif);
  const auto c = studies::read_case(wi, wi.parent_path(), studies::CaseJob::whatif);
  const auto d = studies::read_case(dw, dw.parent_path(), studies::CaseJob::whatif);
  check_equal(c, d);
  check_equal(a, c);

  // The named case's values, TR-651 sec. 6.3 (the file gives none of them).
  CHECK(a.aero.ref.area_m2 == 4.1043);
  CHECK(a.aero.ref.length_m == 1.143);
  CHECK(a.aero.ref.point_B == Eigen::Vector3d(-1.145, 0.0, 0.038));
  CHECK(a.aero.flow.mach == 20.0);
  CHECK(a.aero.flow.cp_max_law == aero::CpMaxLaw::modified);
  // The vehicle and mission of the same case: 2178 kg, I_y = m c^2 = 2845 kg m^2 (the report's
  // rounding, hence the 0.5 kg m^2 margin), Gemini XII 287.06 x 260.76 km, dV 97.6 m/s.
  CHECK(aero::GeminiCase::mass_kg == 2178.0);
  CHECK(aero::GeminiCase::pitch_inertia_kg_m2 == Approx(2845.0).epsilon(0).margin(0.5));
  CHECK(aero::GeminiCase::apogee_height_m == 287.06e3);
  CHECK(aero::GeminiCase::perigee_height_m == 260.76e3);
  CHECK(aero::GeminiCase::deorbit_dv_m_s == 97.6);
  CHECK(a.shadow.mode == aero::ShadowMode::subsample);
  CHECK(a.shadow.subsamples == 2);
  CHECK(a.damping == std::optional<bool>(false));
  // The what-if takes the shared sections into its own case.
  CHECK(c.whatif.aero.ref.point_B == a.aero.ref.point_B);
  CHECK_FALSE(c.whatif.damping.enabled);
  CHECK(c.whatif.damping.afterbody.kind == aero::AfterbodyModel::Kind::reattachment);
}

TEST_CASE("case: the examples read in both jobs' dialects", "[case]") {
  const fs::path ex = fs::path(CAPSULE_SOURCE_DIR) / "examples";
  const auto db = studies::read_case(ex / "gemini_database.toml", ex, studies::CaseJob::database);
  CHECK(db.cgs_m.size() == 3);
  CHECK(db.mach == std::vector<double>{3, 5, 10, 20});
  CHECK(db.alpha_deg.size() == 31);  // 0:30:1
  CHECK(db.beta_deg == std::vector<double>{-5, 0, 5});
  for (const char* w : {"cg", "cg_wide", "deorbit", "shoulder"}) {
    CAPTURE(w);
    const auto c = studies::read_case(ex / (std::string("gemini_whatif_") + w + ".toml"), ex, studies::CaseJob::whatif);
    CHECK((c.body.has_value() || c.deorbit.has_value()));
  }
}

TEST_CASE("case: errors name the field, the reader names the key and line", "[case]") {
  // The libraries' errors carry their field, not a flag.
  try {
    (void)aero::case_preset("apollo");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.field() == "case");
    CHECK_THAT(e.message(), Contains("apollo") && Contains("gemini"));
  }
  try {
    (void)aero::shard_chunks(10, 3, 3);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.field() == "shard");
  }
  aero::DatabaseGrid g;
  try {
    g.validate();
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.field() == "mach");
  }
  CHECK(studies::case_key("mach") == "flow.mach");
  CHECK(studies::case_key("cg_m") == "reference.cg_m");
  CHECK(studies::case_key("chunk_attitudes") == "outputs.chunk_attitudes");

  // The reader: file, line, key.
  const fs::path twice = case_file("twice.toml", "[body]\nshape = \"gemini\"\n[flow]\nmach = [5]\nleeward = \"zero\"\n"
                                                 "[laws]\nleeward = \"vacuum\"\n");
  CHECK_THROWS_WITH(studies::read_case(twice, twice.parent_path(), studies::CaseJob::database),
                    Contains("twice.toml:5") && Contains("laws.leeward") && Contains("flow.leeward"));
  const fs::path unknown = case_file("unknown_case.toml", "[body]\nshape = \"gemini\"\n[reference]\ncase = \"apollo\"\n[flow]\nmach = [5]\n");
  CHECK_THROWS_WITH(studies::read_case(unknown, unknown.parent_path(), studies::CaseJob::database),
                    Contains("unknown_case.toml:4") && Contains("reference.case") && Contains("apollo"));
  const fs::path list = case_file("list.toml", "case = \"gemini\"\n[body]\nshape = \"gemini\"\n[flow]\nmach = \"5:1:1\"\n");
  CHECK_THROWS_WITH(studies::read_case(list, list.parent_path(), studies::CaseJob::database),
                    Contains("list.toml:5") && Contains("flow.mach") && Contains("step"));
  // A section of the other job is an unknown key.
  const fs::path sweep = case_file("db_sweep.toml", "case = \"gemini\"\n[body]\nshape = \"gemini\"\n[flow]\nmach = [5]\n"
                                                    "[sweep]\ncg_z_m = [0.03]\n");
  CHECK_THROWS_WITH(studies::read_case(sweep, sweep.parent_path(), studies::CaseJob::database),
                    Contains("db_sweep.toml:6") && Contains("sweep"));
  // A what-if takes one Mach and one CG.
  const fs::path two = case_file("two_mach.toml", "case = \"gemini\"\n[body]\nshape = \"gemini\"\n[flow]\nmach = [5, 10]\n");
  CHECK_THROWS_WITH(studies::read_case(two, two.parent_path(), studies::CaseJob::whatif),
                    Contains("two_mach.toml:5") && Contains("one Mach"));
}

TEST_CASE("case: the what-if library's errors name fields, shown as the file's [section] key", "[case]") {
  studies::WhatIfCase c;
  c.body.shape = "gemini";
  c.aero = aero::case_preset("gemini");
  c.entry.enabled = true;
  c.entry.mass_kg = -1.0;
  try {
    c.validate();
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.field() == "entry.mass_kg");
    CHECK(studies::whatif_message(e) == "[entry] mass_kg: must be positive");
  }
  CHECK(studies::whatif_key("sweep.cg_z_m") == "[sweep] cg_z_m");
  CHECK(studies::whatif_key("body.parameters.nose_radius_m") == "[body.parameters] nose_radius_m");
  CHECK(studies::whatif_key("flow") == "[flow]");
  // Through the reader: the file, then the key in the what-if's words.
  const fs::path p = case_file("mass.toml", "case = \"gemini\"\n[body]\nshape = \"gemini\"\n[entry]\nmass_kg = 0\n");
  CHECK_THROWS_WITH(studies::read_case(p, p.parent_path(), studies::CaseJob::whatif),
                    Contains("mass.toml:5") && Contains("[entry] mass_kg: must be positive"));
}
