#pragma once
// The results report (issue 8, sec. 3): one HTML page, `index.html`, beside the JSON
// summaries, CSV tables and PNG figures that the other commands wrote into a folder. The page
// is self-contained (inline CSS, one inline script, no external fonts or scripts), links every
// file relatively, and shows each number with its unit (from its key's suffix, DESIGN.md:
// "numbers in SI unless the key names the unit") and its source (the file, and the command
// when the JSON carries one).
//
// Files are recognised by their content, not their names, where the content says what they
// are (a JSON with "trims" is a trim analysis, a CSV whose first line is "# capsule aero
// table" is an aerodynamic table), so the folders of a database or a what-if run report too;
// anything unrecognised is listed under "other files" (PNGs shown, CSV headers and row
// counts, JSON top-level numbers). The sections, in order, each only when its files are there:
//   case         body, reference area S and length c, CG, Mach, mass and I_y
//   geometry     pictures whose name has a token "parts" (capsule render --field parts) or
//                "geometry", and the meshes (.glb .stl .obj .ply .off .vtp .vtk) as links
//   pressure     PNGs whose name has a token cp, pressure, render or wetted, or is map.png or
//                NAME_trim.png (the main job's), and no token cg, whatif, sweep or database
//   coefficients C_L, C_D, C_m, L/D over alpha from aero.csv (figure and table), aero tables
//   trim         every trim of the trim, calibration and derivative summaries
//   derivatives  the split-model and dynamic derivatives, the calibration, split and damping tables
//   trajectory   deorbit, coast, and one row per entry summary (max q, deceleration, heat, t_90-15, range)
//   pitch        one row per pitch-motion summary (omega_n, zeta, amplitudes, thruster use)
//   tunnel       the virtual tunnel's free and forced runs
//   folder-NAME  one per subfolder with results (a database, a what-if run): its pictures, its
//                CSV headers and row counts, its JSON files' numbers (one level deep), its
//                other files, and a link to its own index.html if it has one
//   other        everything else in the folder
// A figure named like a summary (entry_x.png beside entry_x.json) goes to that summary's section.
//
// Every number is `<span class="num" data-source=FILE data-key=KEY data-value=V data-unit=U>`
// (KEY a JSON pointer, or "line N: COLUMN" of a CSV; V the shortest decimal that reads back as
// the stored double; U empty when dimensionless), so a reader (or a test) can trace it. On
// window load the page's one script counts the images that loaded (`complete && naturalWidth
// > 0`) and the tables into `<p id="load-check">` (attributes data-images, data-loaded,
// data-failed, data-tables; the failed sources listed in its text).
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace capsule::studies {

/// The figure `capsule report` draws of the coefficient curves, in the index's folder.
inline constexpr const char* kCoefficientFigure = "report_coefficients.png";

/// A key's quantity and unit from its suffix: "max_q_Pa" -> {"max q", "Pa"},
/// "omega_n_at_max_q_rad_s" -> {"omega n at max q", "rad/s"}, "Cm_alpha_per_rad" ->
/// {"Cm alpha", "1/rad"}, "t_90_15_min" -> {"t 90 15", "min"}. `unit` is empty for a
/// dimensionless key (no known suffix: "zeta_at_max_q", "CL", "L_over_D", "Cmq_cV").
struct KeyUnit {
  std::string label;  ///< the key without its unit suffix, '_' -> ' '
  std::string unit;   ///< plain text (UTF-8: m², √Pa), empty if dimensionless
};
KeyUnit unit_of_key(std::string_view key);

/// Text for HTML element content or a quoted attribute: & < > " ' escaped; invalid UTF-8
/// replaced by U+FFFD and control characters other than tab and newline dropped.
std::string html_escape(std::string_view text);

/// A relative path as a URL path: every byte but A-Z a-z 0-9 - . _ ~ / percent-encoded.
std::string url_encode_path(std::string_view relative_path);

/// The coefficient curves of one Mach number (the whole body, beta = 0), sorted by alpha.
struct CoefficientSeries {
  std::string mach;  ///< as written in the file ("inf", "20")
  std::vector<double> alpha_deg, CL, CD, Cm, L_over_D;
  std::vector<std::size_t> line;  ///< the file's line (1-based) of each point
};
struct CoefficientCurves {
  std::filesystem::path source;  ///< the CSV read
  std::vector<CoefficientSeries> series;
};

/// What a results folder holds: the names of its regular, non-hidden files, sorted. Builds
/// only the list; the files are read by the functions below.
struct ResultsFolder {
  /// An immediate subfolder (a database's or a what-if run's -o DIR inside the results folder)
  /// that holds a PNG, JSON or CSV file; its own subfolders are not read.
  struct Subfolder {
    std::string name;
    std::vector<std::string> files;  ///< "NAME/FILE", sorted
  };
  std::filesystem::path dir;
  std::vector<std::string> files;
  std::vector<Subfolder> subfolders;  ///< sorted by name
  bool has(std::string_view name) const;
};

/// Lists `dir` and its immediate subfolders for a page written to `index` (empty:
/// DIR/index.html; the index itself is left out). Throws capsule::InputError naming the folder,
/// in this order, if `dir` does not exist or is not a folder, if the index's folder cannot be
/// written, or if neither `dir` nor a subfolder holds a PNG, JSON or CSV file ("nothing to
/// report").
ResultsFolder scan_results_folder(const std::filesystem::path& dir, const std::filesystem::path& index = {});

/// Throws capsule::InputError naming `what` and `dir` unless a file can be created in `dir`
/// (tried, not guessed from the mode bits: root passes those).
void check_writable_folder(const std::filesystem::path& dir, const std::string& what);

/// The coefficient curves of the folder's aero.csv (capsule aero --csv), or nullopt when
/// there is no aero.csv or it lacks the alpha_deg, CL, CD, Cm or L_over_D columns. Rows of
/// other parts than "total" and of beta != 0 are skipped. InputError naming the file and
/// line for a cell that is not a number.
std::optional<CoefficientCurves> read_coefficient_curves(const ResultsFolder& folder);
/// C_L, C_D, C_m and L/D over alpha, one line per Mach number, 2 x 2 panels (gnuplot, PNG).
/// InputError about `field` when it cannot be drawn or written.
void draw_coefficient_curves(const CoefficientCurves& curves, const std::filesystem::path& png, std::string_view field);

struct ReportOptions {
  std::filesystem::path index;                       ///< the page; empty: DIR/index.html
  std::string title;                                 ///< empty: "capsule results: DIR's name"
  std::string generated_at;                          ///< empty: the local time now
  std::optional<std::filesystem::path> coefficient_figure;  ///< the drawn curves, if any
  std::string coefficient_figure_note;               ///< why there is none (shown on the page)
};

struct ReportSummary {
  std::filesystem::path index;
  std::vector<std::string> sections;  ///< ids, in page order: case, geometry, pressure, ...
  int images = 0;                     ///< <img> elements
  int tables = 0;                     ///< <table> elements
};

/// The page. InputError naming the file for a JSON file that does not parse or a CSV that
/// cannot be read.
std::string report_html(const ResultsFolder& folder, const ReportOptions& options, ReportSummary* summary = nullptr);

/// Writes the page to options.index (default DIR/index.html) through a temporary and a rename.
ReportSummary write_report(const ResultsFolder& folder, const ReportOptions& options);

}  // namespace capsule::studies
