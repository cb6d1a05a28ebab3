// The one input-opening path (common/input_file.hpp; issue 16, items 4 and 5): a file the user
// names is read only when it is a regular file of bounded size. Before it, a FIFO blocked in
// open(), /dev/zero was read until memory ran out (6 GB from `afterbody = "table:/dev/zero"`),
// and a folder gave "cannot open". Each refusal here failed on that code.
#include <catch2/catch.hpp>
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include "capsule/aero/afterbody.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/input_file.hpp"
#include "../support/run_program.hpp"

namespace fs = std::filesystem;
using capsule::InputError;
using capsule::read_input_file;
using capsule::read_input_prefix;
using Catch::Matchers::Contains;

TEST_CASE("input_file: a regular file is read whole, byte for byte, and a prefix is its first bytes") {
  capsule::test::ScratchDir dir("input_file");
  std::string bytes = "a,b\n";
  bytes.push_back('\0');  // binary content is kept
  bytes += "\xff\r\n";
  capsule::test::write_file(dir / "t.csv", bytes);
  CHECK(read_input_file(dir / "t.csv", "table", 1024) == bytes);
  CHECK(read_input_prefix(dir / "t.csv", "table", 3) == "a,b");
  CHECK(read_input_prefix(dir / "t.csv", "table", 1000) == bytes);
  capsule::test::write_file(dir / "empty.csv", "");
  CHECK(read_input_file(dir / "empty.csv", "table", 10).empty());
  // A link to a regular file is followed.
  fs::create_symlink(dir / "t.csv", dir / "link.csv");
  CHECK(read_input_file(dir / "link.csv", "table", 1024) == bytes);
}

TEST_CASE("input_file: the size limit is exact and named") {
  capsule::test::ScratchDir dir("input_file");
  capsule::test::write_file(dir / "ten.txt", "0123456789");
  CHECK(read_input_file(dir / "ten.txt", "case file", 10).size() == 10);
  CHECK_THROWS_WITH(read_input_file(dir / "ten.txt", "case file", 9),
                    Contains("ten.txt") && Contains("is 10 bytes, more than the 9") && Contains("case file"));
  // A prefix has no size limit: it never reads more than asked.
  CHECK(read_input_prefix(dir / "ten.txt", "mesh file", 4) == "0123");
}

TEST_CASE("input_file: a FIFO, a device, a folder and a missing file are refused without reading") {
  capsule::test::ScratchDir dir("input_file");
  const fs::path fifo = dir / "pipe.toml";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // No writer: a blocking open() would never return (the test's timeout would fail it).
  CHECK_THROWS_WITH(read_input_file(fifo, "case file", 1 << 20), Contains("pipe.toml") && Contains("not a regular file"));
  CHECK_THROWS_WITH(read_input_prefix(fifo, "mesh file", 16), Contains("not a regular file"));
  CHECK_THROWS_WITH(read_input_file("/dev/zero", "afterbody table", 1 << 20),
                    Contains("/dev/zero") && Contains("not a regular file") && Contains("afterbody table"));
  CHECK_THROWS_WITH(read_input_file(dir.path(), "case file", 1 << 20), Contains("is a folder"));
  CHECK_THROWS_WITH(read_input_file(dir / "nothing.toml", "case file", 1 << 20),
                    Contains("nothing.toml") && Contains("no such file"));
}

TEST_CASE("input_file: the table readers go through it (an afterbody table of /dev/zero is refused)") {
  // The model text of a case: "table:FILE" reads the table when the case is read.
  CHECK_THROWS_AS(capsule::aero::AfterbodyTable::read("/dev/zero"), InputError);
  CHECK_THROWS_WITH(capsule::aero::parse_afterbody_model("table:/dev/zero"), Contains("not a regular file"));
}
