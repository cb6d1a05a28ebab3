// Figures through gnuplot (studies/plot.hpp; issue 16, items 1, 6 and 11). Before: the PNG's
// name went into the script, quoted by doubling ' only, so a newline in `--plot` or a what-if's
// -o ended the line and the rest ran as gnuplot commands (`system("touch PWNED")` created the
// file); a full disk left a truncated PNG with exit 0; a folder of that name said "Success".
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "capsule/common/error.hpp"
#include "capsule/studies/plot.hpp"
#include "../support/run_program.hpp"

namespace fs = std::filesystem;
using capsule::InputError;
using capsule::studies::draw_gnuplot_png;
using capsule::studies::gnuplot_text;
using capsule::studies::PlotData;
using Catch::Matchers::Contains;

namespace {

bool is_png(const fs::path& p) { return capsule::test::slurp(p).rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

}  // namespace

TEST_CASE("plot: text for a gnuplot string has no control character, quote or backslash") {
  CHECK(gnuplot_text("C_L at M 20, alpha = 14 deg") == "C_L at M 20, alpha = 14 deg");
  CHECK(gnuplot_text("a'\n\"b\r\\c\x1b\t") == "a   b  c  ");
  CHECK(gnuplot_text("").empty());
}

TEST_CASE("plot: a file name or a title cannot run a command") {
  capsule::test::ScratchDir dir("plot");
  // The injected command would run in gnuplot's working folder, this process's: the scratch one.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir.path());
  const fs::path marker = dir / "PWNED";
  const std::string injection = "\nsystem(\"touch PWNED\")\n#";
  const PlotData d{"d", {{0, 0}, {1, 1}}};
  const fs::path png = dir / ("a'" + injection + ".png");
  draw_gnuplot_png(png, {d}, "set title '" + gnuplot_text("t'" + injection) + "'\nplot $d using 1:2 with lines", 320, 240);
  CHECK(is_png(png));  // drawn, under exactly the name asked for
  CHECK_FALSE(fs::exists(marker));
  fs::current_path(cwd);
}

TEST_CASE("plot: a PNG that cannot be written is an error, and a good figure is not replaced by a failed one") {
  capsule::test::ScratchDir dir("plot");
  const PlotData d{"d", {{0, 0}, {1, 1}}};
  const std::string script = "plot $d using 1:2 with lines";
  // A full disk: a link to /dev/full (written in place, as devices are, and refused by ENOSPC).
  fs::create_symlink("/dev/full", dir / "full.png");
  CHECK_THROWS_WITH(draw_gnuplot_png(dir / "full.png", {d}, script, 320, 240), Contains("full.png") && Contains("write failed"));
  fs::create_directory(dir / "folder.png");
  CHECK_THROWS_WITH(draw_gnuplot_png(dir / "folder.png", {d}, script, 320, 240), Contains("folder.png") && Contains("directory"));
  // A script gnuplot rejects leaves the earlier figure as it was.
  const fs::path good = dir / "good.png";
  draw_gnuplot_png(good, {d}, script, 320, 240);
  const std::string before = capsule::test::slurp(good);
  CHECK_THROWS_WITH(draw_gnuplot_png(good, {d}, "plot $nosuch using 1:2", 320, 240), Contains("gnuplot failed"));
  CHECK(capsule::test::slurp(good) == before);
}

TEST_CASE("plot: entry --plot onto a full disk exits 3 with one line", "[cli]") {
  capsule::test::ScratchDir dir("plot");
  fs::create_symlink("/dev/full", dir / "full.png");
  const auto r = capsule::test::run_capsule("entry --plot " + capsule::test::sh_quote((dir / "full.png").string()));
  CHECK(r.code == 3);
  CHECK(capsule::test::count_lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("--plot") && Contains("write failed"));
}
