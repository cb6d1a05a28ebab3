// The report's declared contract with the commands (capsule/studies/output_kinds.hpp): each
// command listed there, run as a user runs it, writes JSON that output_kind() recognises as
// that command's kind. The reference is the declaration; the test fails when a command stops
// writing a key the report relies on.
#include <catch2/catch.hpp>

#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "../support/run_program.hpp"
#include "capsule/studies/output_kinds.hpp"

using capsule::studies::kOutputKinds;
using capsule::studies::output_kind;

TEST_CASE("output kinds: every declared command's JSON is recognised as its kind") {
  // A coarse Gemini keeps each run under a second; the keys do not depend on the mesh.
  const std::string gemini = "--shape gemini --segments 24 --case gemini";
  const std::map<std::string, std::string> args{
      {"trim", "trim " + gemini + " --mach 20 --json"},
      {"pitch", "pitch --json"},
      {"entry", "entry --model chapman --ld 0.19 --json"},
      {"calibrate", "calibrate " + gemini + " --target-trim-deg 14 --json"},
      {"derivs", "derivs " + gemini + " --at-trim --json"},
      {"tunnel", "tunnel free " + gemini + " --mach 6 --q-Pa 20000 --spring 112 --damping 0.005 --json"},
      {"deorbit", "deorbit --json"},
      {"coast", "coast --json"},
  };
  REQUIRE(args.size() == kOutputKinds.size());
  for (const auto& k : kOutputKinds) {
    const std::string kind(k.kind);
    CAPTURE(kind);
    REQUIRE(args.count(kind) == 1);
    const std::string& a = args.at(kind);
    REQUIRE(a.rfind(std::string(k.command) + " ", 0) == 0);  // the declared command is the one run
    const capsule::test::Run r = capsule::test::run_capsule(a);
    CAPTURE(a, r.err);
    REQUIRE(r.code == 0);
    CHECK(output_kind(nlohmann::json::parse(r.out)) == k.kind);
  }
}

TEST_CASE("output kinds: documents of no declared kind are 'other'") {
  CHECK(output_kind(nlohmann::json::parse(R"({"trims": 3})")) == "other");  // "trims" must be an array
  CHECK(output_kind(nlohmann::json::parse(R"({"t_90_15_min": 8.3})")) == "other");  // entry needs both keys
  CHECK(output_kind(nlohmann::json::parse("[1, 2]")) == "other");
}
