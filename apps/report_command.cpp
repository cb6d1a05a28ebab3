// capsule report: the HTML page of a results folder (capsule/studies/report.hpp). The
// library scans and writes the page; this command draws the coefficient curves with gnuplot
// (the library cannot depend on the program's plotting) and prints the summary.
#include <cctype>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "capsule/common/error.hpp"
#include "capsule/studies/report.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace capsule::cli {
namespace {

namespace fs = std::filesystem;
namespace st = capsule::studies;

struct ReportArgs {
  std::string dir;
  std::string output;
  std::string title;
  bool json = false;
};

void run_report(const ReportArgs& a) {
  const fs::path dir = a.dir;
  const fs::path index = a.output.empty() ? dir / "index.html" : fs::path(a.output);
  if (index.extension() != ".html" && index.extension() != ".htm")
    throw InputError("-o: '" + index.string() + "' must end in .html");
  const st::ResultsFolder folder = st::scan_results_folder(dir, index);

  st::ReportOptions o;
  o.index = index;
  o.title = a.title;
  if (const auto curves = st::read_coefficient_curves(folder)) {
    const fs::path png = (index.has_parent_path() ? index.parent_path() : fs::path(".")) / st::kCoefficientFigure;
    try {
      st::draw_coefficient_curves(*curves, png, "output");
      o.coefficient_figure = png;
    } catch (const InputError& e) {
      // No plotter: the page still has the table; it says why the figure is missing.
      o.coefficient_figure_note = e.what();
    }
  }
  const st::ReportSummary s = st::write_report(folder, o);
  if (a.json) {
    const nlohmann::json j = {{"index", s.index.string()}, {"sections", s.sections}, {"images", s.images}, {"tables", s.tables}};
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
    return;
  }
  std::string sections;
  for (const std::string& id : s.sections) sections += (sections.empty() ? "" : ", ") + id;
  fmt::print("{}: {} pictures, {} tables; sections {}\n", s.index.string(), s.images, s.tables, sections);
  if (!o.coefficient_figure_note.empty()) fmt::print("  no coefficient figure: {}\n", o.coefficient_figure_note);
}

}  // namespace

void add_report_command(CLI::App& app) {
  const auto [r, ra] =
      add_command(app, "report",
                  "an HTML page (index.html) of a results folder: the case, pictures, coefficients, trim, derivatives, "
                  "trajectory, pitch motion and tunnel runs, each number with its unit and source",
                  run_report);
  r->add_option("RESULTS_DIR", ra->dir, "the folder the other commands wrote their JSON, CSV and PNG files into")->required();
  r->add_option("-o,--output", ra->output, "the page (default RESULTS_DIR/index.html); links stay relative to it");
  r->add_option("--title", ra->title, "the page's title (default: capsule results: FOLDER)");
  add_json_flag(*r, ra->json, "one JSON object on stdout: index, sections, images, tables");
}

}  // namespace capsule::cli
