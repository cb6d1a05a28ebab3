// capsule report (issue 8, sec. 3): the page a person opens. A results folder is made from
// scratch by the real program, the real program writes its page, and a real headless browser
// (Debian's chromium) loads it: the page's own script counts the pictures that loaded and the
// tables into <p id="load-check">, and the test reads those counts and the numbers from the
// DOM the browser dumps after load. Also: the numbers equal the JSON's with their units, a
// hostile file name is escaped, a broken picture counts as failed, and bad input exits 3.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <system_error>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include <nlohmann/json.hpp>

#include "capsule/studies/report.hpp"
#include "../support/run_program.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

using capsule::test::count_lines;
using capsule::test::Run;
using capsule::test::slurp;
using capsule::test::write_file;

// This file's scratch folder (tests/support/run_program.hpp: removed when the test ends; a
// browser profile and the results are some 10 MB).
const fs::path& scratch_dir() { return capsule::test::scratch_dir("report"); }

std::string sh(const std::string& s) { return capsule::test::sh_quote(s); }

// Runs the program; stdout goes to `stdout_file` when given (and is then not read back).
Run run(const std::string& args, const fs::path& stdout_file = {}) {
  return capsule::test::run_capsule(args, {.env = {}, .stdout_file = stdout_file});
}

std::size_t count_of(const std::string& haystack, const std::string& needle) {
  std::size_t n = 0;
  for (auto p = haystack.find(needle); p != std::string::npos; p = haystack.find(needle, p + needle.size())) ++n;
  return n;
}

// A 2 x 1 RGB PNG (made with Python's zlib and struct): a real picture that loads.
std::string tiny_png() {
  return std::string(
      "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x02\x00\x00\x00\x01\x08\x02"
      "\x00\x00\x00\x7b\x40\xe8\xdd\x00\x00\x00\x0d\x49\x44\x41\x54\x78\x9c\x63\xf8\xcf\x00\x04\xff\x01\x07\x00"
      "\x01\xff\xe2\x23\x9e\x59\x00\x00\x00\x00\x49\x45\x4e\x44\xae\x42\x60\x82",
      70);
}

// The results folder, made once from scratch by the real program (not build/gemini).
const fs::path& results_dir() {
  static const fs::path dir = [] {
    const fs::path d = scratch_dir() / "results";
    fs::create_directories(d);
    const std::string gemini = "--shape gemini --segments 72 --case gemini";
    const auto in = [&](const char* name) { return sh((d / name).string()); };
    const std::vector<std::pair<std::string, std::string>> steps{
        {"trim " + gemini + " --mach 20 --json", "trim.json"},
        {"render " + gemini + " --mach 20 --alpha-deg 16 -o " + in("gemini_cp.png"), ""},
        {"render " + gemini + " --mach 20 --alpha-deg 16 --field parts --view side -o " + in("gemini_parts.png"), ""},
        {"aero " + gemini + " --mach inf --alpha-deg 0:30:5 --csv " + in("aero.csv"), ""},
        {"entry --model chapman --ld 0.19 --json --plot " + in("entry_chapman.png") + " --csv " + in("entry_chapman.csv"),
         "entry_chapman.json"},
        {"pitch --json --plot " + in("pitch_linear_free.png") + " --csv " + in("pitch_linear_free.csv"),
         "pitch_linear_free.json"},
    };
    for (const auto& [args, to] : steps) {
      const Run r = run(args, to.empty() ? fs::path() : d / to);
      CAPTURE(args, r.err);
      REQUIRE(r.code == 0);
    }
    // What a later study might leave: a table and a summary the report does not know.
    write_file(d / "sweep_points.csv", "# a what-if sweep\nshoulder_radius_m,trim_alpha_deg\n0.05,16.1\n0.10,16.4\n");
    write_file(d / "sweep_summary.json",
               R"({"command": "capsule whatif sweep.toml", "max_trim_deg": 17.25, "points": 12, "label": "x"})");
    // A study's own -o folder inside: its picture is linked through the subfolder.
    fs::create_directories(d / "study");
    write_file(d / "study" / "whatif_trim.png", tiny_png());
    write_file(d / "study" / "whatif.json", R"({"command": "capsule whatif s.toml", "summary": {"points": 3, "time_s": 0.5}})");
    return d;
  }();
  return dir;
}


std::string chromium_exe() {
  for (const char* c : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (fs::exists(c)) return c;
  return {};
}

double g_browser_seconds = 0;  // the last browser run, for the failure messages

// The DOM of `page` after load, from a headless chromium with a fresh profile.
std::string dump_dom(const fs::path& page) {
  const std::string exe = chromium_exe();
  if (exe.empty())
    FAIL("Debian's chromium is not installed (/usr/bin/chromium): the report's browser test needs it "
         "(apt-get install chromium; scripts/install-deps installs it)");
  static int n = 0;
  const std::string tag = std::to_string(n++);
  const fs::path profile = scratch_dir() / ("chromium-profile-" + tag);
  const fs::path out = scratch_dir() / ("dom" + tag + ".html"), err = scratch_dir() / ("chromium" + tag + ".err");
  const std::string url = "file://" + capsule::studies::url_encode_path(fs::absolute(page).string());
  // timeout: a hung browser fails the test instead of hanging it; the virtual time budget lets
  // the page's load event (every picture loaded or failed) run before the DOM is dumped.
  const std::string cmd = "timeout 120 " + exe +
                          " --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --no-first-run"
                          " --no-default-browser-check --disable-extensions --user-data-dir=" +
                          sh(profile.string()) + " --virtual-time-budget=5000 --dump-dom " + sh(url) + " >" +
                          sh(out.string()) + " 2>" + sh(err.string()) + " </dev/null";
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  g_browser_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::string err_text = slurp(err);
  if (err_text.size() > 3000) err_text = "..." + err_text.substr(err_text.size() - 3000);
  CAPTURE(cmd, code, err_text, g_browser_seconds);
  REQUIRE(code == 0);  // 124: timed out
  const std::string dom = slurp(out);
  REQUIRE_THAT(dom, Contains("id=\"load-check\""));
  return dom;
}

// The value of attribute `name` in the first tag that has `marker`.
std::string attribute(const std::string& dom, const std::string& marker, const std::string& name) {
  const auto at = dom.find(marker);
  if (at == std::string::npos) return {};
  const auto open = dom.rfind('<', at), close = dom.find('>', at);
  const std::string tag = dom.substr(open, close - open);
  const auto a = tag.find(" " + name + "=\"");
  if (a == std::string::npos) return {};
  const auto v = a + name.size() + 3;
  return tag.substr(v, tag.find('"', v) - v);
}

struct LoadCheck {
  int images = -1, loaded = -1, failed = -1, tables = -1;
  std::string text;
};

LoadCheck load_check(const std::string& dom) {
  const std::string marker = "id=\"load-check\"";
  LoadCheck c;
  const auto num = [&](const char* n) {
    const std::string v = attribute(dom, marker, n);
    return v.empty() ? -1 : std::stoi(v);
  };
  c.images = num("data-images");
  c.loaded = num("data-loaded");
  c.failed = num("data-failed");
  c.tables = num("data-tables");
  const auto at = dom.find('>', dom.find(marker)) + 1;
  c.text = dom.substr(at, dom.find("</p>", at) - at);
  return c;
}

// A number the page shows, found by its file and key.
struct Shown {
  bool found = false;
  std::string value, unit, text;
};

Shown shown(const std::string& dom, const std::string& source, const std::string& key) {
  const std::string marker = "data-source=\"" + source + "\" data-key=\"" + key + "\"";
  Shown s;
  const auto at = dom.find(marker);
  if (at == std::string::npos) return s;
  s.found = true;
  s.value = attribute(dom, marker, "data-value");
  s.unit = attribute(dom, marker, "data-unit");
  const auto begin = dom.find('>', at) + 1;
  s.text = dom.substr(begin, dom.find("</span>", begin) - begin);
  return s;
}

// The shown text as a number: "9.90325×10<sup>7</sup>" -> 9.90325e7.
double shown_number(const std::string& text) {
  const std::string times = "\xC3\x97" "10<sup>";
  const auto x = text.find(times);
  if (x == std::string::npos) return std::stod(text);
  return std::stod(text.substr(0, x)) * std::pow(10.0, std::stod(text.substr(x + times.size())));
}

// The page of results_dir(), its --json summary and its DOM in the browser, made once.
struct MainPage {
  nlohmann::json summary;
  std::string html, dom;
  double browser_s = 0;
};

const MainPage& main_page() {
  static const MainPage page = [] {
    MainPage p;
    const Run r = run("report " + sh(results_dir().string()) + " --json");
    CAPTURE(r.err);
    REQUIRE(r.code == 0);
    p.summary = nlohmann::json::parse(r.out);  // exactly one object
    p.html = slurp(results_dir() / "index.html");
    p.dom = dump_dom(results_dir() / "index.html");
    p.browser_s = g_browser_seconds;
    return p;
  }();
  return page;
}

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }

// Shown with six significant digits: within half a unit of the sixth digit.
constexpr double kShownRelTol = 5e-6;

void check_number(const std::string& dom, const std::string& source, const std::string& key, double expected,
                  const std::string& unit) {
  const Shown s = shown(dom, source, key);
  CAPTURE(source, key, expected, s.value, s.unit, s.text);
  REQUIRE(s.found);
  CHECK(std::stod(s.value) == expected);  // the shortest decimal that reads back: exact
  CHECK(s.unit == unit);
  CHECK(shown_number(s.text) == Approx(expected).epsilon(kShownRelTol).margin(1e-300));
}

}  // namespace

TEST_CASE("report: units from key suffixes, HTML escaping and URL encoding", "[report]") {
  using capsule::studies::unit_of_key;
  const std::vector<std::pair<std::string, std::string>> cases{
      {"max_q_Pa", "Pa"},
      {"omega_n_at_max_q_rad_s", "rad/s"},
      {"t_90_15_min", "min"},
      {"range_90_15_km", "km"},
      {"V_m_s", "m/s"},
      {"dv_mps", "m/s"},
      {"thruster_angular_impulse_Nms", "N m s"},
      {"spring_Nm_rad", "N m/rad"},
      {"Cm_alpha_per_rad", "1/rad"},
      {"ref_area_m2", "m\xC2\xB2"},
      {"ballistic_coefficient_m2_kg", "m\xC2\xB2/kg"},
      {"Iy_kg_m2", "kg m\xC2\xB2"},
      {"rho_kg_m3", "kg/m\xC2\xB3"},
      {"heat_load_J_m2", "J/m\xC2\xB2"},
      {"max_decel_g", "g"},
      {"mu_on_1_s", "1/s"},
      {"max_wall_temperature_K", "K"},
      {"mass_kg", "kg"},
      {"alpha_deg", "deg"},
      {"frequency_hz", "Hz"},
      {"zeta_at_max_q", ""},
      {"CL", ""},
      {"L_over_D", ""},
      {"Cmq_plus_Cmalphadot_cV", ""},
      {"xi_N", ""},  // a coordinate, not newtons
      {"steps", ""},
  };
  for (const auto& [key, unit] : cases) {
    CAPTURE(key);
    CHECK(unit_of_key(key).unit == unit);
  }
  CHECK(unit_of_key("max_q_Pa").label == "max q");
  CHECK(unit_of_key("omega_n_at_max_q_rad_s").label == "omega n at max q");

  using capsule::studies::html_escape;
  CHECK(html_escape("a<b>&\"c'") == "a&lt;b&gt;&amp;&quot;c&#39;");
  CHECK(html_escape("m\xC2\xB2") == "m\xC2\xB2");             // valid UTF-8 kept
  CHECK(html_escape("x\xFFy") == "x\xEF\xBF\xBDy");            // invalid byte -> U+FFFD
  CHECK(html_escape(std::string("a\0b\x1b", 4)) == "ab");      // control characters dropped
  CHECK(capsule::studies::url_encode_path("dir/a b<c>&%.png") == "dir/a%20b%3Cc%3E%26%25.png");
}

TEST_CASE("report: files go to their sections by content and name", "[report]") {
  const std::string png = tiny_png();
  const fs::path d = scratch_dir() / "sorting";
  fs::create_directories(d);
  for (const char* n : {"gemini_trim.png", "whatif_trim_vs_shoulder.png", "cg_map.png", "capsule_parts.png", "entry_a.png"})
    write_file(d / n, png);
  write_file(d / "entry_a.json", R"({"t_90_15_min": 8.25, "max_q_Pa": 10843.2, "model": "chapman"})");
  write_file(d / "aero_table.csv", "# capsule aero table 1\nmach,alpha_deg,CL\n20,0,0\n20,5,-0.1\n");
  write_file(d / "points.csv", "x_m,y_m\n1,2\n");
  write_file(d / "body.stl", "solid x\nendsolid x\n");
  write_file(d / ".hidden.json", "not json: hidden files are skipped");
  fs::create_directories(d / "db" / "chunks");
  write_file(d / "db" / "database.json", R"({"command": "capsule database db.toml", "rows": 40, "refs": {"S_m2": 4.1}})");
  write_file(d / "db" / "index.html", "<!DOCTYPE html><title>db</title>");
  write_file(d / "db" / "cases.xml", "<x/>");
  write_file(d / "db" / "chunks" / "0.json", "{ not read: two levels down");
  fs::create_directories(d / "empty_sub");

  const capsule::studies::ResultsFolder folder = capsule::studies::scan_results_folder(d);
  CHECK(!folder.has(".hidden.json"));
  capsule::studies::ReportSummary summary;
  capsule::studies::ReportOptions options;
  options.generated_at = "2000-01-01 00:00:00 +0000";
  const std::string html = capsule::studies::report_html(folder, options, &summary);
  CHECK(summary.sections == std::vector<std::string>{"geometry", "pressure", "coefficients", "trajectory", "folder-db", "other"});
  REQUIRE(folder.subfolders.size() == 1);  // not empty_sub, nor db/chunks
  CHECK(folder.subfolders[0].files == std::vector<std::string>{"db/cases.xml", "db/database.json", "db/index.html"});
  CHECK(summary.images == 5);
  CHECK(summary.index == d / "index.html");
  CHECK_THAT(html, Contains("<span id=\"generated\">2000-01-01 00:00:00 +0000</span>"));
  // The section a file is shown in: the last <section> opened before it.
  const auto section_of = [&](const std::string& name) {
    const auto at = html.find("src=\"" + name + "\"");
    if (at == std::string::npos) return std::string("(not shown)");
    const auto open = html.rfind("<section id=\"", at) + 13;
    return html.substr(open, html.find('"', open) - open);
  };
  CHECK(section_of("capsule_parts.png") == "geometry");
  CHECK(section_of("gemini_trim.png") == "pressure");
  CHECK(section_of("entry_a.png") == "trajectory");  // beside its summary
  CHECK(section_of("whatif_trim_vs_shoulder.png") == "other");  // a study's plot, not a pressure map
  CHECK(section_of("cg_map.png") == "other");
  CHECK_THAT(html, Contains("width=\"2\" height=\"1\""));  // read from the PNG's header
  CHECK_THAT(html, Contains("<a href=\"body.stl\">body.stl</a>"));
  CHECK_THAT(html, Contains("<a href=\"points.csv\">points.csv</a>"));
  CHECK_THAT(html, Contains("<code>x_m</code> (m)"));
  CHECK_THAT(html, Contains("Its own page: <a href=\"db/index.html\">db/index.html</a>"));
  CHECK_THAT(html, Contains("<code>refs.S_m2</code>"));  // numbers one level deep, with their unit
  CHECK_THAT(html, Contains("data-source=\"db/database.json\" data-key=\"/refs/S_m2\" data-value=\"4.1\" data-unit=\"m\xC2\xB2\""));
  CHECK_THAT(html, Contains("<a href=\"db/cases.xml\">db/cases.xml</a>"));

  // Results only in a subfolder are something to report.
  const fs::path only_sub = scratch_dir() / "only_sub";
  fs::create_directories(only_sub / "run");
  write_file(only_sub / "run" / "t.csv", "a\n1\n");
  CHECK(capsule::studies::scan_results_folder(only_sub).subfolders.size() == 1);
}

TEST_CASE("report: the page of a results folder made by the program loads in headless chromium with all its images and tables",
          "[report][browser]") {
  const MainPage& p = main_page();
  const nlohmann::json& j = p.summary;
  CAPTURE(j.dump(), p.browser_s);
  CHECK(fs::path(j["index"].get<std::string>()) == results_dir() / "index.html");
  const auto sections = j["sections"].get<std::vector<std::string>>();
  for (const std::string section :
       {"case", "geometry", "pressure", "coefficients", "trim", "trajectory", "pitch", "folder-study", "other"}) {
    CAPTURE(section);
    CHECK(std::find(sections.begin(), sections.end(), section) != sections.end());
    CHECK_THAT(p.dom, Contains(std::string("<section id=\"") + section + "\">"));
  }
  // The pressure map, the parts picture, the drawn coefficients, the entry and pitch plots, and
  // the picture in the subfolder.
  CHECK(j["images"].get<int>() == 6);
  CHECK_THAT(p.html, Contains("src=\"study/whatif_trim.png\""));
  CHECK_THAT(p.html, Contains("<code class=\"cmd\">capsule whatif s.toml</code>"));
  CHECK(fs::exists(results_dir() / capsule::studies::kCoefficientFigure));
  // case, coefficients, trim, entry, pitch, the subfolder's JSON, the other CSV and the unknown JSON.
  CHECK(j["tables"].get<int>() >= 8);

  const LoadCheck c = load_check(p.dom);
  CAPTURE(c.text);
  CHECK(c.images == j["images"].get<int>());
  CHECK(c.loaded == c.images);
  CHECK(c.failed == 0);
  CHECK(c.tables == j["tables"].get<int>());
  CHECK(count_of(p.dom, "<img ") == static_cast<std::size_t>(c.images));

  // Offline: no external stylesheet, script or font.
  CHECK(count_of(p.html, "http://") + count_of(p.html, "https://") == 0);
  CHECK(count_of(p.html, "<link") == 0);
  CHECK(count_of(p.html, "<script") == 1);  // the load check, inline

  // The header: the program's version and the generation time.
  const Run v = run("version --json");
  REQUIRE(v.code == 0);
  CHECK_THAT(p.dom, Contains("<span id=\"version\">" + nlohmann::json::parse(v.out)["capsule"].get<std::string>() + "</span>"));
  CHECK_THAT(p.dom, Contains("<span id=\"generated\">20"));

  // Written through a temporary and a rename: no temporary left beside it after a second run.
  REQUIRE(run("report " + sh(results_dir().string())).code == 0);
  for (const auto& e : fs::directory_iterator(results_dir())) {
    CAPTURE(e.path());
    CHECK(e.path().filename().string()[0] != '.');
  }
}

TEST_CASE("report: the numbers on the page equal the JSON files' and carry their units", "[report][browser]") {
  const MainPage& p = main_page();
  const std::string& dom = p.dom;
  const nlohmann::json trim = read_json(results_dir() / "trim.json");
  const nlohmann::json pitch = read_json(results_dir() / "pitch_linear_free.json");
  const nlohmann::json entry = read_json(results_dir() / "entry_chapman.json");

  check_number(dom, "trim.json", "/trims/0/alpha_deg", trim["trims"][0]["alpha_deg"].get<double>(), "deg");
  check_number(dom, "trim.json", "/trims/0/Cm_alpha_per_rad", trim["trims"][0]["Cm_alpha_per_rad"].get<double>(), "1/rad");
  check_number(dom, "trim.json", "/ref_area_m2", trim["ref_area_m2"].get<double>(), "m\xC2\xB2");
  check_number(dom, "pitch_linear_free.json", "/max_q_Pa", pitch["max_q_Pa"].get<double>(), "Pa");
  check_number(dom, "pitch_linear_free.json", "/omega_n_at_max_q_rad_s", pitch["omega_n_at_max_q_rad_s"].get<double>(), "rad/s");
  check_number(dom, "pitch_linear_free.json", "/zeta_at_max_q", pitch["zeta_at_max_q"].get<double>(), "");
  check_number(dom, "pitch_linear_free.json", "/alpha_amplitude_deg/280", pitch["alpha_amplitude_deg"]["280"].get<double>(),
               "deg");
  check_number(dom, "pitch_linear_free.json", "/thruster_angular_impulse_Nms",
               pitch["thruster_angular_impulse_Nms"].get<double>(), "N m s");
  check_number(dom, "entry_chapman.json", "/t_90_15_min", entry["t_90_15_min"].get<double>(), "min");
  check_number(dom, "entry_chapman.json", "/range_90_15_km", entry["range_90_15_km"].get<double>(), "km");
  check_number(dom, "entry_chapman.json", "/heat_load_J_m2", entry["heat_load_J_m2"].get<double>(), "J/m\xC2\xB2");
  check_number(dom, "sweep_summary.json", "/max_trim_deg", 17.25, "deg");

  // The columns' units stand in their headers.
  CHECK_THAT(dom, Contains("max <i>q</i> <span class=\"unit\">(Pa)</span>"));
  CHECK_THAT(dom, Contains("<i>t</i><sub>90-15</sub> <span class=\"unit\">(min)</span>"));
  CHECK_THAT(dom, Contains("amplitude at <i>t</i> = 280 s <span class=\"unit\">(deg)</span>"));
  // The source of each number: its file, linked, and the command when the JSON has one.
  CHECK_THAT(dom, Contains("<a href=\"pitch_linear_free.json\">pitch_linear_free.json</a>"));
  CHECK_THAT(dom, Contains("<code class=\"cmd\">capsule whatif sweep.toml</code>"));

  // A coefficient from aero.csv: the whole body at alpha 15 deg, the line found here.
  std::ifstream csv(results_dir() / "aero.csv");
  std::string line;
  std::size_t line_no = 0;
  bool seen = false;
  while (std::getline(csv, line)) {
    ++line_no;
    if (line.rfind("inf,15,0,total,", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    check_number(dom, "aero.csv", "line " + std::to_string(line_no) + ": CL", std::stod(cells[10]), "");  // CL column
    seen = true;
  }
  CHECK(seen);
}

TEST_CASE("report: a hostile file name is escaped and a broken picture is counted as failed", "[report][browser]") {
  const fs::path d = scratch_dir() / "hostile";
  fs::create_directories(d);
  const std::string hostile = "a<b>&\"q'x <img src=y onerror=alert(1)>.png";
  write_file(d / hostile, tiny_png());
  write_file(d / "broken.png", "\x89PNG\r\n\x1a\n but not a picture");  // a PNG signature, then nothing
  // Strings the page shows (an entry's model, a command) and a key it lists, each hostile.
  write_file(d / "entry<i>.json", R"({"t_90_15_min": 5.5, "max_q_Pa": 100, "model": "<script>document.title='pwned'</script>",
                                      "command": "capsule entry --ld '<b>'"})");
  write_file(d / "notes<i>.json", R"({"k_<b>_deg": 1.5})");
  const Run r = run("report " + sh(d.string()) + " --title " + sh("<script>alert(1)</script> & co") + " --json");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const std::string html = slurp(d / "index.html");
  CHECK(count_of(html, "<script") == 1);  // only the page's own
  CHECK(count_of(html, "<b>") == 0);
  CHECK(count_of(html, "<i>.json") == 0);
  CHECK_THAT(html, Contains("a&lt;b&gt;&amp;&quot;q&#39;x &lt;img src=y onerror=alert(1)&gt;.png"));
  CHECK_THAT(html, Contains("src=\"a%3Cb%3E%26%22q%27x%20%3Cimg%20src%3Dy%20onerror%3Dalert%281%29%3E.png\""));
  CHECK_THAT(html, Contains("<title>&lt;script&gt;alert(1)&lt;/script&gt; &amp; co</title>"));

  const std::string dom = dump_dom(d / "index.html");
  const LoadCheck c = load_check(dom);
  CAPTURE(c.text);
  CHECK(c.images == 2);
  CHECK(c.loaded == 1);  // the hostile name is a real picture, and its encoded link finds it
  CHECK(c.failed == 1);
  CHECK_THAT(c.text, Contains("broken.png"));
  CHECK(count_of(dom, "<img ") == 2);  // no element made from a name
  CHECK(count_of(dom, "<script>document.title") == 0);  // the JSON's string is text, not a script
  CHECK_THAT(dom, Contains("&lt;script&gt;document.title='pwned'&lt;/script&gt;"));
  CHECK_THAT(dom, Contains("<code class=\"cmd\">capsule entry --ld '&lt;b&gt;'</code>"));
  CHECK_THAT(dom, Contains("<code>k_&lt;b&gt;_deg</code>"));
  CHECK_THAT(dom, Contains("<title>&lt;script&gt;alert(1)&lt;/script&gt; &amp; co</title>"));
}

TEST_CASE("report: a page written elsewhere with -o links the folder relatively and its pictures load", "[report][browser]") {
  const fs::path elsewhere = scratch_dir() / "elsewhere";
  fs::create_directories(elsewhere);
  const Run r = run("report " + sh(results_dir().string()) + " -o " + sh((elsewhere / "page.html").string()) + " --json");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(fs::exists(elsewhere / capsule::studies::kCoefficientFigure));
  const std::string html = slurp(elsewhere / "page.html");
  CHECK_THAT(html, Contains("src=\"../results/gemini_cp.png\""));
  const LoadCheck c = load_check(dump_dom(elsewhere / "page.html"));
  CAPTURE(c.text);
  CHECK(c.images == j["images"].get<int>());
  CHECK(c.loaded == c.images);
  CHECK(c.failed == 0);
}

TEST_CASE("report: bad input exits 3 with one line naming the folder or file", "[report]") {
  const fs::path base = scratch_dir() / "bad";
  fs::create_directories(base / "empty");
  fs::create_directories(base / "text_only");
  write_file(base / "text_only" / "notes.txt", "nothing here\n");
  fs::create_directories(base / "malformed");
  write_file(base / "malformed" / "table.csv", "a,b\n1,2\n");
  write_file(base / "malformed" / "broken.json", "{\"max_q_Pa\": 1,");
  fs::create_directories(base / "empty_json");
  write_file(base / "empty_json" / "trim.json", "");
  fs::create_directories(base / "bad_csv");
  write_file(base / "bad_csv" / "aero.csv", "mach,alpha_deg,beta_deg,part,CL,CD,Cm,L_over_D\ninf,0,0,total,0,1.7,0.05,0\n"
                                            "inf,five,0,total,0,1.7,0.05,0\n");
  write_file(base / "a_file.json", "{}");

  const auto expect_3 = [](const std::string& args, const std::vector<std::string>& named) {
    const Run r = run(args);
    CAPTURE(args, r.err);
    CHECK(r.code == 3);
    CHECK(count_lines(r.err) == 1);
    for (const std::string& n : named) CHECK_THAT(r.err, Contains(n));
  };
  const auto q = [](const fs::path& p) { return sh(p.string()); };
  expect_3("report " + q(base / "no_such_folder"), {(base / "no_such_folder").string(), "no such folder"});
  expect_3("report " + q(base / "a_file.json"), {"a_file.json", "not a folder"});
  expect_3("report " + q(base / "empty"), {(base / "empty").string(), "nothing to report"});
  expect_3("report " + q(base / "text_only"), {"text_only", "nothing to report"});
  expect_3("report " + q(base / "malformed"), {"broken.json", "not valid JSON"});
  expect_3("report " + q(base / "empty_json"), {"trim.json", "not valid JSON"});
  expect_3("report " + q(base / "bad_csv"), {"aero.csv", "line 3", "five"});
  // A folder nothing can be written into, even by root: a process's /proc entry.
  expect_3("report /proc/self", {"/proc/self", "cannot write"});
  if (geteuid() != 0) {  // the mode bits stop only a user other than root
    fs::create_directories(base / "read_only");
    write_file(base / "read_only" / "t.csv", "a\n1\n");
    fs::permissions(base / "read_only", fs::perms::owner_read | fs::perms::owner_exec);
    expect_3("report " + q(base / "read_only"), {"read_only", "cannot write"});
    fs::permissions(base / "read_only", fs::perms::owner_all);
  }
  expect_3("report " + q(base / "malformed") + " -o " + q(base / "none" / "page.html"), {(base / "none").string()});
  expect_3("report " + q(base / "malformed") + " -o " + q(base / "page.txt"), {"-o", "page.txt"});
  // Nothing half-written is left behind by a failed run.
  for (const char* f : {"malformed", "empty_json", "bad_csv"}) {
    CAPTURE(f);
    CHECK(!fs::exists(base / f / "index.html"));
    for (const auto& e : fs::directory_iterator(base / f)) CHECK(e.path().filename().string()[0] != '.');
  }
  CHECK(run("report").code == 2);  // RESULTS_DIR is required: a usage error
}
