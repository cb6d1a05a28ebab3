// The results report: one self-contained HTML page over a results folder (report.hpp).
#include "capsule/studies/report.hpp"

#include "capsule/studies/plot.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "capsule/aero/afterbody.hpp"
#include "capsule/aero/damping.hpp"
#include "capsule/aero/table.hpp"
#include "capsule/common/atomic_file.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/input_file.hpp"
#include "capsule/studies/output_kinds.hpp"
#include "capsule/version.hpp"

namespace capsule::studies {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- text ------------------------------------------------------------------------------

namespace {

// The length of the valid UTF-8 sequence at s[i] (1-4), or 0 if it is not one (overlong
// forms, surrogates and code points above U+10FFFF are invalid).
std::size_t utf8_sequence(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  std::uint32_t cp = 0;
  if ((c & 0xE0) == 0xC0) n = 2, cp = c & 0x1F;
  else if ((c & 0xF0) == 0xE0) n = 3, cp = c & 0x0F;
  else if ((c & 0xF8) == 0xF0) n = 4, cp = c & 0x07;
  else return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b(i + k) & 0x3F);
  }
  static constexpr std::array<std::uint32_t, 5> kMin{0, 0, 0x80, 0x800, 0x10000};
  if (cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return n;
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

}  // namespace

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    const std::size_t n = utf8_sequence(text, i);
    if (n == 0) {
      out += "\xEF\xBF\xBD";  // U+FFFD REPLACEMENT CHARACTER
      ++i;
      continue;
    }
    if (n > 1) {
      out.append(text.substr(i, n));
      i += n;
      continue;
    }
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default:
        if ((static_cast<unsigned char>(c) >= 0x20 && c != 0x7F) || c == '\t' || c == '\n') out += c;
    }
    ++i;
  }
  return out;
}

std::string url_encode_path(std::string_view relative_path) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (char ch : relative_path) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '.' || c == '_' ||
        c == '~' || c == '/') {
      out += ch;
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 0xF];
    }
  }
  return out;
}

KeyUnit unit_of_key(std::string_view key) {
  // Longest suffixes first, so "_rad_s" wins over "_s" and "_m2_kg" over "_kg". Single-letter
  // SI symbols that are also common subscripts (N, J, W, S) are left out on purpose: "xi_N" is
  // the heat shield's coordinate, not newtons.
  static const std::array<std::pair<std::string_view, std::string_view>, 44> kSuffixes{{
      {"_rad_s_per_sqrtPa", "rad/s/\xE2\x88\x9APa"},
      {"_per_sqrt_kg_m3", "1/\xE2\x88\x9A(kg/m\xC2\xB3)"},
      {"_kcal_m2s", "kcal/(m\xC2\xB2 s)"},
      {"_Nms_rad", "N m s/rad"},
      {"_kcal_m2", "kcal/m\xC2\xB2"},
      {"_per_rad", "1/rad"},
      {"_per_deg", "1/deg"},
      {"_percent", "%"},
      {"_Nm_rad", "N m/rad"},
      {"_rad_s2", "rad/s\xC2\xB2"},
      {"_m2_kg", "m\xC2\xB2/kg"},
      {"_kg_m2", "kg m\xC2\xB2"},
      {"_kg_m3", "kg/m\xC2\xB3"},
      {"_rad_s", "rad/s"},
      {"_deg_s", "deg/s"},
      {"_per_s", "1/s"},
      {"_per_m", "1/m"},
      {"_kgm2", "kg m\xC2\xB2"},
      {"_kmps", "km/s"},
      {"_J_m2", "J/m\xC2\xB2"},
      {"_W_m2", "W/m\xC2\xB2"},
      {"_kcal", "kcal"},
      {"_mps", "m/s"},
      {"_m_s", "m/s"},
      {"_1_s", "1/s"},
      {"_Nms", "N m s"},
      {"_deg", "deg"},
      {"_rad", "rad"},
      {"_kPa", "kPa"},
      {"_min", "min"},
      {"_Nm", "N m"},
      {"_m3", "m\xC2\xB3"},
      {"_m2", "m\xC2\xB2"},
      {"_km", "km"},
      {"_Pa", "Pa"},
      {"_kg", "kg"},
      {"_hz", "Hz"},
      {"_Hz", "Hz"},
      {"_MB", "MB"},
      {"_m", "m"},
      {"_s", "s"},
      {"_K", "K"},
      {"_g", "g"},
      {"_h", "h"},
  }};
  KeyUnit u{std::string(key), ""};
  for (const auto& [suffix, unit] : kSuffixes) {
    if (key.size() > suffix.size() && key.substr(key.size() - suffix.size()) == suffix) {
      u.label = std::string(key.substr(0, key.size() - suffix.size()));
      u.unit = std::string(unit);
      break;
    }
  }
  std::replace(u.label.begin(), u.label.end(), '_', ' ');
  return u;
}

bool ResultsFolder::has(std::string_view name) const {
  return std::find(files.begin(), files.end(), name) != files.end();
}

// ---- the folder --------------------------------------------------------------------------

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string extension_of(const std::string& name) { return lower(fs::path(name).extension().string()); }

fs::path index_path(const fs::path& dir, const fs::path& index) { return index.empty() ? dir / "index.html" : index; }

bool same_folder(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  const bool eq = fs::equivalent(a, b, ec);
  return !ec && eq;
}

}  // namespace

void check_writable_folder(const fs::path& dir, const std::string& what) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(what + " '" + dir.string() + "': the folder does not exist");
  const fs::path probe = capsule::temporary_beside(dir / "index.html");
  std::ofstream out(probe, std::ios::binary);
  if (!out) throw InputError(what + " '" + dir.string() + "': cannot write into it (" + std::strerror(errno) + ")");
  out.close();
  fs::remove(probe, ec);
}

ResultsFolder scan_results_folder(const fs::path& dir, const fs::path& index) {
  std::error_code ec;
  const std::string named = "results folder '" + dir.string() + "'";
  if (!fs::exists(dir, ec)) throw InputError(named + ": no such folder");
  if (!fs::is_directory(dir, ec)) throw InputError(named + ": not a folder");
  const fs::path page = index_path(dir, index);
  const fs::path page_dir = page.has_parent_path() ? page.parent_path() : fs::path(".");
  if (index.empty()) check_writable_folder(dir, "results folder");
  else check_writable_folder(page_dir, "the page's folder (" + page.string() + ")");

  // The regular, non-hidden files of `folder` (not the page), and whether one can be reported.
  const auto list = [&](const fs::path& folder, std::vector<std::string>& names, std::vector<std::string>* dirs) {
    bool reportable = false;
    std::error_code le;
    fs::directory_iterator it(folder, le);
    if (le) throw InputError("results folder '" + folder.string() + "': cannot list it (" + le.message() + ")");
    const bool page_here = same_folder(page_dir, folder);
    for (const fs::directory_entry& e : it) {
      std::error_code fe;
      const std::string name = e.path().filename().string();
      if (name.empty() || name[0] == '.') continue;  // hidden, and our own temporaries
      if (e.is_directory(fe)) {
        if (dirs) dirs->push_back(name);
        continue;
      }
      if (!e.is_regular_file(fe)) continue;
      if (page_here && name == page.filename().string()) continue;
      const std::string ext = extension_of(name);
      reportable = reportable || ext == ".png" || ext == ".json" || ext == ".csv";
      names.push_back(name);
    }
    std::sort(names.begin(), names.end());
    return reportable;
  };
  ResultsFolder f;
  f.dir = dir;
  std::vector<std::string> dirs;
  bool reportable = list(dir, f.files, &dirs);
  std::sort(dirs.begin(), dirs.end());
  for (const std::string& d : dirs) {
    ResultsFolder::Subfolder sub{d, {}};
    if (!list(dir / d, sub.files, nullptr)) continue;
    for (std::string& n : sub.files) n = d + "/" + n;
    f.subfolders.push_back(std::move(sub));
    reportable = true;
  }
  if (!reportable) throw InputError(named + ": nothing to report (no PNG, JSON or CSV file in it or its subfolders)");
  return f;
}

// ---- CSV -------------------------------------------------------------------------------

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  cells.push_back(cell);
  for (std::string& s : cells) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }
  return cells;
}

bool parse_double(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

/// The shape of a CSV file: its leading '#' comment lines, header cells and the number of data rows.
struct CsvInfo {
  std::vector<std::string> comments;
  std::vector<std::string> header;
  std::size_t rows = 0;
};

CsvInfo csv_info(const fs::path& p) {
  std::istringstream in(read_input_file(p, "results file", kMaxTableFileBytes));
  CsvInfo info;
  std::string line;
  bool header_seen = false;
  while (std::getline(in, line)) {
    if (!header_seen) {
      if (!line.empty() && line[0] == '#') {
        if (info.comments.size() < 8) info.comments.push_back(one_line(line.substr(1)));
        continue;
      }
      if (line.empty() || line == "\r") continue;
      info.header = split_csv_line(line);
      header_seen = true;
      continue;
    }
    if (!line.empty() && line != "\r" && line[0] != '#') ++info.rows;
  }
  return info;
}

}  // namespace

std::optional<CoefficientCurves> read_coefficient_curves(const ResultsFolder& folder) {
  if (!folder.has("aero.csv")) return std::nullopt;
  const fs::path p = folder.dir / "aero.csv";
  std::istringstream in(read_input_file(p, "results file", kMaxTableFileBytes));
  std::string line;
  std::size_t line_no = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    header = split_csv_line(line);
    break;
  }
  const auto column = [&](const char* name) -> std::optional<std::size_t> {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) return std::nullopt;
    return static_cast<std::size_t>(it - header.begin());
  };
  const auto alpha = column("alpha_deg"), cl = column("CL"), cd = column("CD"), cm = column("Cm"), ld = column("L_over_D");
  if (!alpha || !cl || !cd || !cm || !ld) return std::nullopt;
  const auto mach = column("mach"), part = column("part"), beta = column("beta_deg");

  CoefficientCurves curves;
  curves.source = p;
  std::map<std::string, std::size_t> by_mach;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r" || line[0] == '#') continue;
    const std::vector<std::string> cells = split_csv_line(line);
    if (cells.size() != header.size())
      throw InputError(fmt::format("{}: line {} has {} cells, the header {}", p.string(), line_no, cells.size(), header.size()));
    if (part && cells[*part] != "total") continue;
    const auto number = [&](std::size_t i) {
      double v = 0;
      if (!parse_double(cells[i], v))
        throw InputError(fmt::format("{}: line {}, column {}: '{}' is not a number", p.string(), line_no, header[i], cells[i]));
      return v;
    };
    if (beta && number(*beta) != 0.0) continue;
    const std::string m = mach ? cells[*mach] : std::string("?");
    auto [it, fresh] = by_mach.try_emplace(m, curves.series.size());
    if (fresh) curves.series.push_back(CoefficientSeries{m, {}, {}, {}, {}, {}, {}});
    CoefficientSeries& s = curves.series[it->second];
    s.alpha_deg.push_back(number(*alpha));
    s.CL.push_back(number(*cl));
    s.CD.push_back(number(*cd));
    s.Cm.push_back(number(*cm));
    s.L_over_D.push_back(number(*ld));
    s.line.push_back(line_no);
  }
  for (CoefficientSeries& s : curves.series) {
    std::vector<std::size_t> order(s.alpha_deg.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.alpha_deg[a] < s.alpha_deg[b]; });
    const auto permute = [&](auto& v) {
      auto copy = v;
      for (std::size_t i = 0; i < order.size(); ++i) v[i] = copy[order[i]];
    };
    permute(s.alpha_deg), permute(s.CL), permute(s.CD), permute(s.Cm), permute(s.L_over_D), permute(s.line);
  }
  if (curves.series.empty()) return std::nullopt;
  return curves;
}

// ---- the page ----------------------------------------------------------------------------

namespace {

json read_json(const fs::path& p) {
  const std::string text = read_input_file(p, "results file", kMaxTableFileBytes);
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(p.string() + ": not valid JSON (" + one_line(e.what()) + ")");
  }
}

/// A JSON summary of the folder and what it is.
struct Doc {
  std::string name;
  json j;
  std::string kind;  ///< trim, pitch, entry, calibrate, derivs, tunnel, deorbit, coast, other
  std::string command;
};

std::string command_of(const json& j) {
  if (!j.is_object() || !j.contains("command")) return {};
  const json& c = j["command"];
  if (c.is_string()) return c.get<std::string>();
  if (c.is_array()) {
    std::string s;
    for (const json& a : c) {
      if (!s.empty()) s += ' ';
      s += a.is_string() ? a.get<std::string>() : a.dump();
    }
    return s;
  }
  return {};
}

std::string pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

// The unit of the value at a JSON pointer: its key's, else the nearest parent key's
// ("/alpha_amplitude_deg/100" -> deg, "/t_to_altitude_min/120" -> min).
std::string unit_of_pointer(const std::string& pointer) {
  std::vector<std::string> tokens;
  std::string t;
  for (std::size_t i = 1; i <= pointer.size(); ++i) {
    if (i == pointer.size() || pointer[i] == '/') {
      tokens.push_back(t);
      t.clear();
    } else if (pointer[i] == '~' && i + 1 < pointer.size()) {
      t += pointer[i + 1] == '1' ? '/' : '~';
      ++i;
    } else {
      t += pointer[i];
    }
  }
  for (auto it = tokens.rbegin(); it != tokens.rend(); ++it) {
    const std::string u = unit_of_key(*it).unit;
    if (!u.empty()) return u;
  }
  return {};
}

std::string shortest(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  return fmt::format("{}", v);
}

// Six significant digits; an exponent as x10^n.
std::string display(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "\xE2\x88\x9E" : "-\xE2\x88\x9E";
  std::string s = fmt::format("{:.6g}", v);
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  const int exponent = std::atoi(s.c_str() + e + 1);
  return s.substr(0, e) + "\xC3\x97" + "10<sup>" + std::to_string(exponent) + "</sup>";
}

std::string unit_html(const std::string& unit) {
  return unit.empty() ? std::string("<abbr title=\"dimensionless\">\xE2\x80\x93</abbr>") : html_escape(unit);
}

struct PngSize {
  std::uint32_t width = 0, height = 0;
};

std::optional<PngSize> png_size(const fs::path& p) {
  std::string head;
  try {
    head = read_input_prefix(p, "picture", 24);
  } catch (const InputError&) {
    return std::nullopt;
  }
  std::array<unsigned char, 24> b{};
  if (head.size() < b.size()) return std::nullopt;
  std::copy(head.begin(), head.end(), b.begin());
  static constexpr std::array<unsigned char, 8> kSignature{0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  if (!std::equal(kSignature.begin(), kSignature.end(), b.begin())) return std::nullopt;
  if (!(b[12] == 'I' && b[13] == 'H' && b[14] == 'D' && b[15] == 'R')) return std::nullopt;
  const auto be32 = [&](std::size_t i) {
    return (std::uint32_t{b[i]} << 24) | (std::uint32_t{b[i + 1]} << 16) | (std::uint32_t{b[i + 2]} << 8) | b[i + 3];
  };
  return PngSize{be32(16), be32(20)};
}

std::string human_size(std::uintmax_t bytes) {
  if (bytes < 1024) return fmt::format("{} B", bytes);
  if (bytes < 1024 * 1024) return fmt::format("{:.1f} KiB", static_cast<double>(bytes) / 1024.0);
  return fmt::format("{:.1f} MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
}

std::vector<std::string> name_tokens(const std::string& name) {
  std::vector<std::string> tokens;
  std::string t;
  for (char c : lower(fs::path(name).stem().string())) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      t += c;
    } else if (!t.empty()) {
      tokens.push_back(t);
      t.clear();
    }
  }
  if (!t.empty()) tokens.push_back(t);
  return tokens;
}

bool has_token(const std::vector<std::string>& tokens, std::initializer_list<const char*> any) {
  for (const std::string& t : tokens)
    for (const char* a : any)
      if (t == a) return true;
  return false;
}

/// One column of a table over several summaries: a JSON pointer into each.
struct Column {
  std::string header_html;
  std::string pointer;  ///< "/max_q_Pa"
};

class Page {
 public:
  Page(const ResultsFolder& folder, const ReportOptions& options) : folder_(folder), options_(options) {
    const fs::path page = index_path(folder.dir, options.index);
    index_dir_ = page.has_parent_path() ? page.parent_path() : fs::path(".");
    if (!same_folder(index_dir_, folder.dir)) {
      std::error_code ec;
      const fs::path rel = fs::relative(folder.dir, index_dir_, ec);
      prefix_ = ec || rel.empty() ? fs::absolute(folder.dir).generic_string() + "/" : rel.generic_string() + "/";
    }
    if (options.coefficient_figure && same_folder(options.coefficient_figure->parent_path().empty()
                                                      ? fs::path(".")
                                                      : options.coefficient_figure->parent_path(),
                                                  folder.dir))
      claimed_.insert(options.coefficient_figure->filename().string());
    load();
    // A figure or table named like a summary belongs to the summary's section.
    for (const Doc& d : docs_)
      if (d.kind != "other")
        for (const char* ext : {".png", ".csv"})
          if (const auto c = companion(d, ext)) companions_.insert(*c);
  }

  std::string html(ReportSummary* summary);

 private:
  const ResultsFolder& folder_;
  const ReportOptions& options_;
  fs::path index_dir_;
  std::string prefix_;  ///< from the index's folder to the results folder, URL form, "" or ".../"
  std::vector<Doc> docs_;
  std::set<std::string> claimed_;  ///< files some section shows
  std::set<std::string> companions_;  ///< files named like a known summary, kept for its section
  std::ostringstream body_;
  std::vector<std::pair<std::string, std::string>> sections_;  ///< id, heading
  int images_ = 0, tables_ = 0;

  void load() {
    for (const std::string& name : folder_.files) {
      if (extension_of(name) != ".json") continue;
      Doc d;
      d.name = name;
      d.j = read_json(folder_.dir / name);
      d.kind = std::string(output_kind(d.j));
      d.command = command_of(d.j);
      docs_.push_back(std::move(d));
    }
  }

  std::vector<const Doc*> docs(const std::string& kind) const {
    std::vector<const Doc*> out;
    for (const Doc& d : docs_)
      if (d.kind == kind) out.push_back(&d);
    return out;
  }

  // A file beside a summary with the same stem (entry_x.png, entry_x.csv beside entry_x.json).
  std::optional<std::string> companion(const Doc& d, const char* ext) const {
    const std::string name = fs::path(d.name).stem().string() + ext;
    if (folder_.has(name)) return name;
    return std::nullopt;
  }

  std::string href(const std::string& name) const { return url_encode_path(prefix_ + name); }
  std::string link(const std::string& name) const {
    return "<a href=\"" + href(name) + "\">" + html_escape(name) + "</a>";
  }
  std::string source_html(const Doc& d) const {
    std::string s = link(d.name);
    if (!d.command.empty()) s += "<br><code class=\"cmd\">" + html_escape(d.command) + "</code>";
    return s;
  }

  std::string number_html(double v, bool integer, const std::string& source, const std::string& key,
                          const std::string& unit) const {
    const std::string exact = integer ? fmt::format("{}", static_cast<long long>(v)) : shortest(v);
    const std::string shown = integer ? exact : display(v);
    return "<span class=\"num\" data-source=\"" + html_escape(source) + "\" data-key=\"" + html_escape(key) +
           "\" data-value=\"" + exact + "\" data-unit=\"" + html_escape(unit) + "\" title=\"" + exact +
           (unit.empty() ? std::string() : " " + html_escape(unit)) + " (" + html_escape(source) + ": " +
           html_escape(key) + ")\">" + shown + "</span>";
  }

  std::string value_html(const json& v, const std::string& source, const std::string& key, const std::string& unit) const {
    if (v.is_number_integer()) return number_html(v.get<double>(), true, source, key, unit);
    if (v.is_number()) return number_html(v.get<double>(), false, source, key, unit);
    if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
    if (v.is_string()) return html_escape(v.get<std::string>());
    if (v.is_array() && !v.empty() && v.size() <= 4 &&
        std::all_of(v.begin(), v.end(), [](const json& x) { return x.is_number(); })) {
      std::string s = "(";
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (i) s += ", ";
        s += value_html(v[i], source, key + "/" + std::to_string(i), unit);
      }
      return s + ")";
    }
    return "<span class=\"na\">n/a</span>";
  }

  void begin_section(const std::string& id, const std::string& heading) {
    sections_.emplace_back(id, heading);
    body_ << "<section id=\"" << id << "\">\n<h2>" << heading << "</h2>\n";
  }
  void end_section() { body_ << "</section>\n"; }
  // The summaries of `kind`; when there are any, their section (id `kind`) begun under `heading`.
  std::vector<const Doc*> docs_section(const std::string& kind, const std::string& heading) {
    std::vector<const Doc*> ds = docs(kind);
    if (!ds.empty()) begin_section(kind, heading);
    return ds;
  }

  void table(const std::vector<std::string>& header_html, const std::vector<std::vector<std::string>>& rows,
             const std::string& caption_html = {}) {
    ++tables_;
    body_ << "<div class=\"scroll\"><table>\n";
    if (!caption_html.empty()) body_ << "<caption>" << caption_html << "</caption>\n";
    body_ << "<thead><tr>";
    for (const std::string& h : header_html) body_ << "<th>" << h << "</th>";
    body_ << "</tr></thead>\n<tbody>\n";
    for (const auto& r : rows) {
      body_ << "<tr>";
      for (const std::string& c : r) body_ << "<td>" << c << "</td>";
      body_ << "</tr>\n";
    }
    body_ << "</tbody></table></div>\n";
  }

  void figure(const std::string& name, const std::string& caption_html, const std::string& url = {}) {
    ++images_;
    claimed_.insert(name);
    const std::string u = url.empty() ? href(name) : url;
    const fs::path path = url.empty() ? folder_.dir / name : index_dir_ / name;
    const std::optional<PngSize> size = png_size(path);
    body_ << "<figure><a href=\"" << u << "\"><img src=\"" << u << "\" alt=\"" << html_escape(name) << "\"";
    if (size) body_ << " width=\"" << size->width << "\" height=\"" << size->height << "\"";
    body_ << "></a><figcaption>" << caption_html;
    if (!size) body_ << " <span class=\"warn\">(not a readable PNG)</span>";
    body_ << "</figcaption></figure>\n";
  }
  // The pictures `names` in a row of figures, each captioned by its link and `caption_html`.
  void figures(const std::vector<std::string>& names, const std::string& caption_html = {}) {
    body_ << "<div class=\"figs\">\n";
    for (const std::string& n : names) figure(n, link(n) + caption_html);
    body_ << "</div>\n";
  }
  // The pictures beside the summaries `ds` (their .png companions) in a row of figures, each
  // captioned "PICTURE, the WHAT of SUMMARY".
  void companion_figures(const std::vector<const Doc*>& ds, const std::string& what) {
    body_ << "<div class=\"figs\">\n";
    for (const Doc* d : ds)
      if (const auto png = companion(*d, ".png")) figure(*png, link(*png) + ", the " + what + " of " + link(d->name));
    body_ << "</div>\n";
  }

  // A table over several summaries: a source column, then one column per pointer (a dash
  // where a summary lacks it); a column's unit (unit_of_pointer) stands in its header.
  void doc_table(const std::vector<const Doc*>& ds, const std::vector<Column>& columns, const std::string& caption_html,
                 const char* companion_ext = nullptr, const std::string& companion_header = {}) {
    if (companion_ext && std::none_of(ds.begin(), ds.end(), [&](const Doc* d) { return companion(*d, companion_ext).has_value(); }))
      companion_ext = nullptr;  // no such file for any row: no empty column
    std::vector<std::string> header{"source"};
    for (const Column& c : columns) {
      bool numeric = false;
      for (const Doc* d : ds) {
        const json::json_pointer p(c.pointer);
        numeric = numeric || (d->j.contains(p) && d->j.at(p).is_number());
      }
      header.push_back(c.header_html + (numeric ? " <span class=\"unit\">(" + unit_html(unit_of_pointer(c.pointer)) + ")</span>"
                                                : std::string()));
    }
    if (companion_ext) header.push_back(companion_header);
    std::vector<std::vector<std::string>> rows;
    for (const Doc* d : ds) {
      std::vector<std::string> r{source_html(*d)};
      for (const Column& c : columns) {
        const json::json_pointer p(c.pointer);
        r.push_back(d->j.contains(p) ? value_html(d->j.at(p), d->name, c.pointer, unit_of_pointer(c.pointer))
                                     : std::string("<span class=\"na\">\xE2\x80\x94</span>"));
      }
      if (companion_ext) {
        const auto cmp = companion(*d, companion_ext);
        if (cmp) claimed_.insert(*cmp);
        r.push_back(cmp ? link(*cmp) : std::string("\xE2\x80\x94"));
      }
      rows.push_back(std::move(r));
    }
    table(header, rows, caption_html);
  }

  struct Flat {
    std::string key;      ///< "kepler.T_min"
    std::string pointer;  ///< "/kepler/T_min"
    std::string unit;
    const json* value;
  };

  // The numbers (and, if asked, the strings and booleans) of an object, nested objects
  // flattened with dotted keys; a key without a unit suffix takes its parent's ("t_to_altitude_min"
  // -> "120"), or its sibling KEY_unit's text.
  static void flatten(const json& obj, const std::string& key, const std::string& pointer, const std::string& parent_unit,
                      bool with_text, int depth, std::vector<Flat>& out) {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      const std::string& k = it.key();
      if (k == "command" || (k.size() > 5 && k.substr(k.size() - 5) == "_unit")) continue;
      std::string unit = unit_of_key(k).unit;
      if (unit.empty()) unit = parent_unit;
      if (obj.contains(k + "_unit") && obj[k + "_unit"].is_string()) unit = obj[k + "_unit"].get<std::string>();
      const std::string kk = key.empty() ? k : key + "." + k;
      const std::string pp = pointer + "/" + pointer_token(k);
      const json& v = it.value();
      if (v.is_object()) {
        if (depth > 0) flatten(v, kk, pp, unit, with_text, depth - 1, out);
      } else if (v.is_number() || (with_text && (v.is_boolean() || v.is_string() || v.is_null()))) {
        out.push_back({kk, pp, unit, &v});
      } else if (v.is_array() && v.size() <= 4 && !v.empty() &&
                 std::all_of(v.begin(), v.end(), [](const json& x) { return x.is_number(); })) {
        out.push_back({kk, pp, unit, &v});
      }
    }
  }

  // key | value | unit of one summary's numbers.
  void key_value_table(const Doc& d, bool with_text, int depth, const std::string& caption_html) {
    std::vector<Flat> flat;
    if (d.j.is_object()) flatten(d.j, "", "", "", with_text, depth, flat);
    std::vector<std::vector<std::string>> rows;
    for (const Flat& f : flat) {
      const bool numeric = f.value->is_number() || f.value->is_array();
      rows.push_back({"<code>" + html_escape(f.key) + "</code>", value_html(*f.value, d.name, f.pointer, f.unit),
                      numeric ? unit_html(f.unit) : std::string()});
    }
    if (rows.empty()) {
      body_ << "<p>" << caption_html << ": no numbers at its top level.</p>\n";
      return;
    }
    body_ << "<p class=\"src\">" << caption_html << "</p>\n";  // above, not a caption: a command is wider than the table
    table({"quantity (key)", "value", "unit"}, rows);
  }

  void csv_list(const std::vector<std::string>& names) {
    if (names.empty()) return;
    std::vector<std::vector<std::string>> rows;
    for (const std::string& n : names) {
      claimed_.insert(n);
      const CsvInfo info = csv_info(folder_.dir / n);
      std::string cols;
      for (std::size_t i = 0; i < info.header.size() && i < 24; ++i) {
        const KeyUnit u = unit_of_key(info.header[i]);
        if (i) cols += ", ";
        cols += "<code>" + html_escape(info.header[i]) + "</code>";
        if (!u.unit.empty()) cols += " (" + html_escape(u.unit) + ")";
      }
      if (info.header.size() > 24) cols += fmt::format(", ... ({} columns)", info.header.size());
      std::string about;
      for (std::size_t i = 0; i < info.comments.size() && i < 3; ++i) about += (i ? "<br>" : "") + html_escape(info.comments[i]);
      rows.push_back({link(n), number_html(static_cast<double>(info.rows), true, n, "data rows", ""), cols, about});
    }
    table({"table", "rows", "columns (unit)", "about"}, rows);
  }

  void case_section();
  void geometry_section();
  void pressure_section();
  void coefficients_section();
  void trim_section();
  void derivatives_section();
  void trajectory_section();
  void pitch_section();
  void tunnel_section();
  void subfolder_section(const ResultsFolder::Subfolder& sub);
  void other_section();
  std::string csv_kind(const std::string& name) const;
};

std::string Page::csv_kind(const std::string& name) const {
  std::string first;
  try {
    std::istringstream in(read_input_prefix(folder_.dir / name, "results file", 4096));
    std::getline(in, first);
  } catch (const InputError&) {
    return "";
  }
  // The tables' own first lines, declared by the libraries that write and read them.
  if (first.rfind(aero::kAeroTableMagic, 0) == 0) return "aero_table";
  if (first.rfind(aero::kDampingTableMagic, 0) == 0) return "damping_table";
  if (first.rfind(aero::kSplitTableMagic, 0) == 0) return "split_table";
  return "other";
}

void Page::case_section() {
  struct Row {
    std::string quantity, value, unit;
    std::string group;  ///< quantity + value, to merge sources
    std::vector<std::string> sources;
  };
  std::vector<Row> rows;
  const auto add = [&](const Doc& d, const std::string& quantity, const std::string& pointer) {
    const json::json_pointer p(pointer);
    if (!d.j.contains(p)) return;
    const json& v = d.j.at(p);
    if (v.is_null() || v.is_object()) return;
    const std::string last = pointer.substr(pointer.rfind('/') + 1);
    std::string unit = (v.is_number() || v.is_array()) ? unit_of_pointer(pointer) : std::string();
    std::string shown = value_html(v, d.name, pointer, unit);
    if (last == "mach" && d.j.value("mach_infinite", false)) shown = "\xE2\x88\x9E", unit.clear();
    const std::string group = quantity + "\x1F" + v.dump();
    for (Row& r : rows)
      if (r.group == group) {
        r.sources.push_back(d.name);
        return;
      }
    rows.push_back({quantity, shown, (v.is_number() || v.is_array()) ? unit_html(unit) : std::string(), group, {d.name}});
  };
  // Each summary of `kind`, each of `quantities` (the quantity's name and its pointer) in turn.
  const auto add_all = [&](const std::string& kind, const std::vector<Column>& quantities) {
    for (const Doc* d : docs(kind))
      for (const Column& q : quantities) add(*d, q.header_html, q.pointer);
  };
  add_all("trim", {{"body", "/body"},
                   {"Mach number", "/mach"},
                   {"reference area <i>S</i>", "/ref_area_m2"},
                   {"reference length <i>c</i>", "/ref_length_m"},
                   {"moment reference (CG) <i>x</i>, <i>y</i>, <i>z</i>", "/moment_reference_m"},
                   {"ratio of specific heats", "/gamma"},
                   {"Cp<sub>max</sub> law", "/cp_max_law"},
                   {"shadowing", "/shadow"},
                   {"leeward law", "/leeward"}});
  add_all(
      "derivs",
      {{"body", "/body"}, {"Mach number", "/mach"}, {"diameter <i>D</i>", "/D_m"}, {"afterbody model", "/afterbody"}});
  add_all("calibrate", {{"afterbody model", "/afterbody"}});
  add_all("pitch", {{"scenario", "/scenario"},
                    {"mass", "/vehicle/mass_kg"},
                    {"pitch inertia <i>I<sub>y</sub></i>", "/vehicle/Iy_kg_m2"},
                    {"reference area <i>S</i>", "/vehicle/ref_area_m2"},
                    {"reference length <i>c</i>", "/vehicle/ref_length_m"}});
  add_all("tunnel", {{"tunnel model scale", "/scale"}});
  if (rows.empty()) return;
  begin_section("case", "The case");
  std::vector<std::vector<std::string>> cells;
  for (const Row& r : rows) {
    // Up to three files in the cell; more fold into a <details> (the same value in each).
    std::string src, more;
    for (std::size_t i = 0; i < r.sources.size(); ++i) {
      std::string one = link(r.sources[i]);
      for (const Doc& d : docs_)
        if (d.name == r.sources[i] && !d.command.empty()) one += " (<code class=\"cmd\">" + html_escape(d.command) + "</code>)";
      std::string& into = (r.sources.size() > 3 && i >= 2) ? more : src;
      into += (into.empty() ? "" : ", ") + one;
    }
    if (!more.empty())
      src += fmt::format(" <details><summary>and {} more</summary>{}</details>", r.sources.size() - 2, more);
    cells.push_back({r.quantity, r.value, r.unit, src});
  }
  table({"quantity", "value", "unit", "source"}, cells);
  end_section();
}

void Page::geometry_section() {
  std::vector<std::string> pictures, meshes;
  for (const std::string& n : folder_.files) {
    const std::string ext = extension_of(n);
    if (claimed_.count(n) || companions_.count(n)) continue;
    if (ext == ".png" && has_token(name_tokens(n), {"parts", "geometry"})) pictures.push_back(n);
    if (ext == ".glb" || ext == ".gltf" || ext == ".stl" || ext == ".obj" || ext == ".ply" || ext == ".off" || ext == ".vtp" ||
        ext == ".vtk")
      meshes.push_back(n);
  }
  if (pictures.empty() && meshes.empty()) return;
  begin_section("geometry", "Geometry");
  figures(pictures);
  if (pictures.empty())
    body_ << "<p class=\"note\">No parts picture in this folder (<code>capsule render MESH --field parts --view side -o "
             "NAME_parts.png</code> draws one).</p>\n";
  if (!meshes.empty()) {
    body_ << "<p>Surfaces: ";
    for (std::size_t i = 0; i < meshes.size(); ++i) {
      std::error_code ec;
      const auto size = fs::file_size(folder_.dir / meshes[i], ec);
      body_ << (i ? ", " : "") << link(meshes[i]) << " (" << (ec ? std::string("?") : human_size(size)) << ")";
      claimed_.insert(meshes[i]);
    }
    body_ << " (meshes open in ParaView or Blender; <code>.vtp</code> carries the pressure field).</p>\n";
  }
  end_section();
}

void Page::pressure_section() {
  std::vector<std::string> maps;
  for (const std::string& n : folder_.files) {
    if (extension_of(n) != ".png" || claimed_.count(n) || companions_.count(n)) continue;
    // A picture's name says it is a rendered map ("gemini_trim.png" of the main job, "map.png"),
    // and not a study's plot of trim or a CG map.
    const auto t = name_tokens(n);
    const bool named = has_token(t, {"cp", "pressure", "render", "rendered", "wetted"}) ||
                       (t.size() == 1 && t[0] == "map") || (t.size() == 2 && t[1] == "trim");
    if (named && !has_token(t, {"cg", "whatif", "sweep", "database"})) maps.push_back(n);
  }
  if (maps.empty()) return;
  begin_section("pressure", "Pressure maps");
  figures(maps, " (<code>capsule render</code>; title and colour bar in the picture)");
  end_section();
}

void Page::coefficients_section() {
  std::optional<CoefficientCurves> curves = read_coefficient_curves(folder_);
  std::vector<std::string> aero_tables;
  for (const std::string& n : folder_.files)
    if (extension_of(n) == ".csv" && !claimed_.count(n) && csv_kind(n) == "aero_table") aero_tables.push_back(n);
  if (!curves && aero_tables.empty()) return;
  begin_section("coefficients", "Coefficients over alpha");
  if (curves) {
    claimed_.insert("aero.csv");
    if (options_.coefficient_figure) {
      const fs::path& fig = *options_.coefficient_figure;
      std::error_code ec;
      const fs::path rel = fs::relative(fig, index_dir_, ec);
      const std::string rel_name = ec || rel.empty() ? fig.filename().string() : rel.generic_string();
      claimed_.insert(fig.filename().string());
      figure(rel_name,
             "<i>C<sub>L</sub></i>, <i>C<sub>D</sub></i>, <i>C<sub>m</sub></i> and <i>L/D</i> of the whole body at "
             "&beta; = 0 over &alpha; (deg), drawn by <code>capsule report</code> from " +
                 link("aero.csv"),
             url_encode_path(rel_name));
    } else if (!options_.coefficient_figure_note.empty()) {
      body_ << "<p class=\"warn\">No figure: " << html_escape(options_.coefficient_figure_note) << "</p>\n";
    }
    std::size_t points = 0;
    for (const CoefficientSeries& s : curves->series) points += s.alpha_deg.size();
    constexpr std::size_t kMaxRows = 80;
    if (points <= kMaxRows) {
      std::vector<std::vector<std::string>> rows;
      for (const CoefficientSeries& s : curves->series)
        for (std::size_t i = 0; i < s.alpha_deg.size(); ++i) {
          const std::string line = fmt::format("line {}: ", s.line[i]);
          rows.push_back({html_escape(s.mach), number_html(s.alpha_deg[i], false, "aero.csv", line + "alpha_deg", "deg"),
                          number_html(s.CL[i], false, "aero.csv", line + "CL", ""),
                          number_html(s.CD[i], false, "aero.csv", line + "CD", ""),
                          number_html(s.Cm[i], false, "aero.csv", line + "Cm", ""),
                          number_html(s.L_over_D[i], false, "aero.csv", line + "L_over_D", "")});
        }
      const std::string d = " <span class=\"unit\">(" + unit_html("") + ")</span>";
      table({"Mach", "&alpha; <span class=\"unit\">(deg)</span>", "<i>C<sub>L</sub></i>" + d, "<i>C<sub>D</sub></i>" + d,
             "<i>C<sub>m</sub></i>" + d, "<i>L/D</i>" + d},
            rows, "from " + link("aero.csv") + " (whole body, &beta; = 0; C<sub>m</sub> about the moment reference)");
    } else {
      body_ << "<p>" << points << " points in " << link("aero.csv") << " (too many to list here).</p>\n";
    }
  }
  if (!aero_tables.empty()) {
    body_ << "<h3>Aerodynamic tables (the flight models read them)</h3>\n";
    csv_list(aero_tables);
  }
  end_section();
}

void Page::trim_section() {
  struct Src {
    const Doc* d;
    std::string pointer, label;
  };
  std::vector<Src> srcs;
  for (const Doc* d : docs("trim"))
    for (std::size_t i = 0; i < d->j["trims"].size(); ++i) srcs.push_back({d, "/trims/" + std::to_string(i), ""});
  for (const Doc* d : docs("calibrate")) {
    srcs.push_back({d, "/newtonian", "Newtonian afterbody"});
    srcs.push_back({d, "/calibrated", "calibrated afterbody"});
  }
  for (const Doc* d : docs("derivs"))
    if (d->j.contains("trim")) srcs.push_back({d, "/trim", d->j.value("afterbody", std::string("derivatives"))});
  if (srcs.empty()) return;
  begin_section("trim", "Trim");
  const std::vector<std::pair<std::string, std::string>> cols{
      {"Mach", "mach"},
      {"&alpha;<sub>trim</sub>", "alpha_deg"},
      {"<i>C<sub>L</sub></i>", "CL"},
      {"<i>C<sub>D</sub></i>", "CD"},
      {"<i>L/D</i>", "L_over_D"},
      {"<i>C<sub>m&alpha;</sub></i>", "Cm_alpha_per_rad"},
      {"<i>C<sub>L&alpha;</sub></i>", "CL_alpha_per_rad"},
  };
  std::vector<std::string> header{"source"};
  for (const auto& [h, key] : cols) header.push_back(h + " <span class=\"unit\">(" + unit_html(unit_of_key(key).unit) + ")</span>");
  header.push_back("stability");
  std::vector<std::vector<std::string>> rows;
  for (const Src& s : srcs) {
    const json& t = s.d->j.at(json::json_pointer(s.pointer));
    std::vector<std::string> r{source_html(*s.d) + (s.label.empty() ? "" : "<br>" + html_escape(s.label))};
    for (const auto& [h, key] : cols) {
      const json* v = t.contains(key) ? &t[key] : (key == "mach" && s.d->j.contains("mach") ? &s.d->j["mach"] : nullptr);
      const std::string ptr = t.contains(key) ? s.pointer + "/" + key : "/mach";
      if (key == "mach" && s.d->j.value("mach_infinite", false)) r.push_back("\xE2\x88\x9E");
      else r.push_back(v ? value_html(*v, s.d->name, ptr, unit_of_key(key).unit) : "\xE2\x80\x94");
    }
    r.push_back(t.contains("stable") && t["stable"].is_boolean() ? (t["stable"].get<bool>() ? "stable" : "<b>unstable</b>")
                                                                 : "\xE2\x80\x94");
    rows.push_back(std::move(r));
  }
  table(header, rows,
        "Signs of docs/notation.md: with the CG toward +z<sub>B</sub> the lift of a trim at &alpha; &gt; 0 points "
        "toward +z<sub>B</sub>, which is C<sub>L</sub> &lt; 0.");
  end_section();
}

void Page::derivatives_section() {
  const auto ds = docs("derivs"), cs = docs("calibrate");
  std::vector<std::string> tables_csv;
  for (const std::string& n : folder_.files)
    if (extension_of(n) == ".csv" && !claimed_.count(n)) {
      const std::string k = csv_kind(n);
      if (k == "damping_table" || k == "split_table") tables_csv.push_back(n);
    }
  if (ds.empty() && cs.empty() && tables_csv.empty()) return;
  begin_section("derivatives", "Derivatives");
  for (const Doc* d : ds) {
    key_value_table(*d, true, 1, "the split-model experiment and the dynamic derivatives, " + source_html(*d));
    if (d->j.contains("conventions") && d->j["conventions"].is_object()) {
      body_ << "<p class=\"note\">Rate conventions: ";
      bool first = true;
      for (auto it = d->j["conventions"].begin(); it != d->j["conventions"].end(); ++it) {
        body_ << (first ? "" : "; ") << "<code>_" << html_escape(it.key()) << "</code>: "
              << html_escape(it.value().is_string() ? it.value().get<std::string>() : it.value().dump());
        first = false;
      }
      body_ << ".</p>\n";
    }
  }
  for (const Doc* d : cs) key_value_table(*d, true, 0, "the afterbody's calibration, " + source_html(*d));
  if (!tables_csv.empty()) {
    body_ << "<h3>Split-model and damping tables</h3>\n";
    csv_list(tables_csv);
  }
  end_section();
}

void Page::trajectory_section() {
  const auto deorbit = docs("deorbit"), coast = docs("coast"), entry = docs("entry");
  if (deorbit.empty() && coast.empty() && entry.empty()) return;
  begin_section("trajectory", "Deorbit, coast and entry");
  for (const Doc* d : deorbit) key_value_table(*d, true, 2, "the deorbit (Euler-Hill; the Kepler check), " + source_html(*d));
  for (const Doc* d : coast) {
    const json& rows = d->j["rows"];
    if (rows.is_array() && !rows.empty() && rows[0].is_object()) {
      std::vector<std::string> keys;
      for (auto it = rows[0].begin(); it != rows[0].end(); ++it) keys.push_back(it.key());
      std::vector<std::string> header;
      for (const std::string& k : keys)
        header.push_back("<code>" + html_escape(k) + "</code> <span class=\"unit\">(" + unit_html(unit_of_key(k).unit) +
                         ")</span>");
      std::vector<std::vector<std::string>> cells;
      for (std::size_t i = 0; i < rows.size(); ++i) {
        std::vector<std::string> r;
        for (const std::string& k : keys) {
          const std::string ptr = "/rows/" + std::to_string(i) + "/" + pointer_token(k);
          r.push_back(rows[i].contains(k) ? value_html(rows[i][k], d->name, ptr, unit_of_key(k).unit) : "\xE2\x80\x94");
        }
        cells.push_back(std::move(r));
      }
      table(header, cells, "the coast (Kepler), " + source_html(*d));
    }
  }
  if (!entry.empty()) {
    doc_table(entry,
              {{"model", "/model"},
               {"<i>L/D</i>", "/ld"},
               {"atmosphere", "/atmosphere"},
               {"max <i>q</i>", "/max_q_Pa"},
               {"<i>H</i> at max <i>q</i>", "/h_max_q_km"},
               {"max deceleration", "/max_decel_g"},
               {"max heat flux", "/max_heat_flux_W_m2"},
               {"heat load", "/heat_load_J_m2"},
               {"<i>t</i><sub>90-15</sub>", "/t_90_15_min"},
               {"range 90-15 km", "/range_90_15_km"}},
              "the entries, one summary a row (the history of each in its CSV)", ".csv", "history");
    companion_figures(entry, "entry");
  }
  end_section();
}

void Page::pitch_section() {
  const auto ds = docs_section("pitch", "Pitching motion along the entry");
  if (ds.empty()) return;
  std::vector<std::pair<double, std::string>> times;
  for (const Doc* d : ds)
    if (d->j.contains("alpha_amplitude_deg") && d->j["alpha_amplitude_deg"].is_object())
      for (auto it = d->j["alpha_amplitude_deg"].begin(); it != d->j["alpha_amplitude_deg"].end(); ++it) {
        double t = 0;
        if (parse_double(it.key(), t) &&
            std::none_of(times.begin(), times.end(), [&](const auto& x) { return x.second == it.key(); }))
          times.emplace_back(t, it.key());
      }
  std::sort(times.begin(), times.end());
  std::vector<Column> cols{{"model", "/model"},
                           {"control", "/control"},
                           {"&omega;<sub>n</sub> at max <i>q</i>", "/omega_n_at_max_q_rad_s"},
                           {"&zeta; at max <i>q</i>", "/zeta_at_max_q"},
                           {"max <i>q</i>", "/max_q_Pa"},
                           {"<i>t</i> at max <i>q</i>", "/t_max_q_s"}};
  for (const auto& [t, key] : times)
    cols.push_back({"amplitude at <i>t</i> = " + html_escape(key) + " s", "/alpha_amplitude_deg/" + pointer_token(key)});
  cols.push_back({"&zeta;<sub>eq</sub> after max <i>q</i> (6.24)", "/equivalent_zeta_after_max_q"});
  cols.push_back({"thruster on-time", "/thruster_on_time_s"});
  cols.push_back({"thruster angular impulse", "/thruster_angular_impulse_Nms"});
  cols.push_back({"divergent", "/divergent"});
  doc_table(ds, cols, "the pitching motion, one summary a row", ".csv", "history");
  body_ << "<p class=\"note\">The amplitudes are the envelope of &alpha; about trim (<code>alpha_amplitude_deg</code>) "
           "at the times given, in s from the entry interface.</p>\n";
  companion_figures(ds, "motion");
  end_section();
}

void Page::tunnel_section() {
  const auto ds = docs_section("tunnel", "The virtual wind tunnel");
  if (ds.empty()) return;
  doc_table(ds, {{"method", "/method"},
                 {"Mach", "/test_section/mach"},
                 {"<i>q</i>", "/test_section/q_Pa"},
                 {"mean &alpha;", "/alpha_mean_deg"},
                 {"amplitude", "/amplitude_deg"},
                 {"reduced frequency <i>k</i>", "/k"},
                 {"<i>C<sub>m&alpha;</sub></i> &minus; <i>k</i>&sup2; <i>C<sub>m q&#775;</sub></i>", "/Cm_alpha_minus_k2_Cmqdot"},
                 {"<i>C<sub>mq</sub></i> + <i>C<sub>m&alpha;&#775;</sub></i> (c/V)", "/Cmq_plus_Cmalphadot_cV"},
                 {"model's <i>C<sub>m&alpha;</sub></i>", "/model/Cm_alpha"},
                 {"model's <i>C<sub>mq</sub></i> + <i>C<sub>m&alpha;&#775;</sub></i>", "/model/Cmq_plus_Cmalphadot_cV"},
                 {"forcing frequency", "/frequency_hz"},
                 {"wind-on &omega;", "/omega_on_rad_s"}},
            "the tunnel runs, one summary a row", ".csv", "record");
  companion_figures(ds, "run");
  end_section();
}

void Page::subfolder_section(const ResultsFolder::Subfolder& sub) {
  std::string id = "folder-";
  for (char c : sub.name) id += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '-';
  for (int k = 2; std::any_of(sections_.begin(), sections_.end(), [&](const auto& s) { return s.first == id; }); ++k)
    id += "-" + std::to_string(k);
  begin_section(id, "Folder <code>" + html_escape(sub.name) + "/</code>");
  std::vector<std::string> pngs, csvs, jsons, rest;
  bool own_page = false;
  for (const std::string& n : sub.files) {
    const std::string ext = extension_of(n);
    if (n == sub.name + "/index.html") own_page = true;
    else if (ext == ".png") pngs.push_back(n);
    else if (ext == ".csv") csvs.push_back(n);
    else if (ext == ".json") jsons.push_back(n);
    else rest.push_back(n);
  }
  if (own_page) body_ << "<p>Its own page: " << link(sub.name + "/index.html") << ".</p>\n";
  if (!pngs.empty()) figures(pngs);
  csv_list(csvs);
  for (const std::string& n : jsons) {
    Doc d;
    d.name = n;
    d.j = read_json(folder_.dir / n);
    d.kind = "other";
    d.command = command_of(d.j);
    key_value_table(d, false, 1, source_html(d));
  }
  if (!rest.empty()) {
    constexpr std::size_t kMaxListed = 60;
    body_ << "<ul class=\"files\">\n";
    for (std::size_t i = 0; i < rest.size() && i < kMaxListed; ++i) {
      std::error_code ec;
      const auto size = fs::file_size(folder_.dir / rest[i], ec);
      body_ << "<li>" << link(rest[i]) << " (" << (ec ? std::string("?") : human_size(size)) << ")</li>\n";
    }
    if (rest.size() > kMaxListed) body_ << "<li>and " << rest.size() - kMaxListed << " more files</li>\n";
    body_ << "</ul>\n";
  }
  end_section();
}

void Page::other_section() {
  std::vector<const Doc*> unknown;
  for (const Doc& d : docs_) {
    if (d.kind == "other") unknown.push_back(&d);
    claimed_.insert(d.name);
  }
  std::vector<std::string> pngs, csvs, rest;
  for (const std::string& n : folder_.files) {
    if (claimed_.count(n)) continue;
    const std::string ext = extension_of(n);
    if (ext == ".png") pngs.push_back(n);
    else if (ext == ".csv") csvs.push_back(n);
    else if (ext != ".json") rest.push_back(n);
  }
  if (unknown.empty() && pngs.empty() && csvs.empty() && rest.empty()) return;
  begin_section("other", "Other files");
  if (!pngs.empty()) figures(pngs);
  csv_list(csvs);
  for (const Doc* d : unknown) key_value_table(*d, false, 0, source_html(*d));
  if (!rest.empty()) {
    body_ << "<ul class=\"files\">\n";
    for (const std::string& n : rest) {
      std::error_code ec;
      const auto size = fs::file_size(folder_.dir / n, ec);
      body_ << "<li>" << link(n) << " (" << (ec ? std::string("?") : human_size(size)) << ")</li>\n";
    }
    body_ << "</ul>\n";
  }
  end_section();
}

std::string now_local() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  localtime_r(&t, &tm);
  std::array<char, 64> buf{};
  const std::size_t n = std::strftime(buf.data(), buf.size(), "%Y-%m-%d %H:%M:%S %z", &tm);
  return std::string(buf.data(), n);
}

constexpr const char* kStyle = R"(
body { font-family: sans-serif; margin: 0 auto; max-width: 1280px; padding: 0 1.5em 3em; color: #1d1d1f; line-height: 1.4; }
header { border-bottom: 2px solid #345; margin-bottom: 1em; }
h1 { margin-bottom: 0.2em; }
h2 { border-bottom: 1px solid #ccd; padding-bottom: 0.2em; margin-top: 2em; }
.meta { color: #555; margin-top: 0; }
nav a { margin-right: 1em; }
.scroll { overflow-x: auto; margin: 0.8em 0; }
table { border-collapse: collapse; font-size: 0.9em; }
caption { caption-side: top; text-align: left; padding: 0.3em 0; color: #333; }
th, td { border: 1px solid #ccd; padding: 0.25em 0.5em; vertical-align: top; }
th { background: #eef1f6; text-align: left; }
tbody tr:nth-child(even) { background: #f8f9fb; }
.num { font-variant-numeric: tabular-nums; white-space: nowrap; }
.unit { font-weight: normal; color: #444; white-space: nowrap; }
.na { color: #999; }
code { font-size: 0.95em; }
code.cmd { color: #264; word-break: break-all; }
figure { margin: 0; }
.figs { display: grid; grid-template-columns: repeat(auto-fill, minmax(520px, 1fr)); gap: 1.2em; margin: 1em 0; }
figure img { max-width: 100%; height: auto; border: 1px solid #dde; }
figcaption { color: #333; font-size: 0.9em; }
.note { color: #444; font-size: 0.9em; }
p.src { margin: 1.2em 0 0.2em; }
.warn { color: #a30; }
footer { margin-top: 3em; border-top: 1px solid #ccd; color: #555; font-size: 0.85em; }
)";

// Counts what loaded, for a person (the footer) and for the browser test (the attributes).
constexpr const char* kLoadCheck = R"(<script>
window.addEventListener('load', function () {
  var images = document.images, loaded = 0, failed = [];
  for (var i = 0; i < images.length; ++i) {
    var im = images[i];
    if (im.complete && im.naturalWidth > 0) ++loaded; else failed.push(im.getAttribute('src'));
  }
  var tables = document.getElementsByTagName('table').length;
  var el = document.getElementById('load-check');
  el.setAttribute('data-images', String(images.length));
  el.setAttribute('data-loaded', String(loaded));
  el.setAttribute('data-failed', String(failed.length));
  el.setAttribute('data-tables', String(tables));
  el.textContent = loaded + ' of ' + images.length + ' pictures loaded, ' + tables + ' tables' +
      (failed.length ? '; failed: ' + failed.join(' | ') : '');
});
</script>
)";

std::string Page::html(ReportSummary* summary) {
  case_section();
  geometry_section();
  pressure_section();
  coefficients_section();
  trim_section();
  derivatives_section();
  trajectory_section();
  pitch_section();
  tunnel_section();
  for (const ResultsFolder::Subfolder& sub : folder_.subfolders) subfolder_section(sub);
  other_section();

  std::string dir_name = fs::absolute(folder_.dir).lexically_normal().filename().string();
  if (dir_name.empty()) dir_name = fs::absolute(folder_.dir).lexically_normal().parent_path().filename().string();
  const std::string title = options_.title.empty() ? "capsule results: " + dir_name : options_.title;
  const std::string when = options_.generated_at.empty() ? now_local() : options_.generated_at;

  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       << "<meta name=\"generator\" content=\"capsule " << html_escape(kVersion) << "\">\n"
       << "<title>" << html_escape(title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<header>\n"
       << "<h1>" << html_escape(title) << "</h1>\n"
       << "<p class=\"meta\">capsule <span id=\"version\">" << html_escape(kVersion) << "</span> &middot; generated "
       << "<span id=\"generated\">" << html_escape(when) << "</span> &middot; results folder <code>"
       << html_escape(fs::absolute(folder_.dir).lexically_normal().string()) << "</code></p>\n<nav>";
  for (const auto& [id, heading] : sections_) page << "<a href=\"#" << id << "\">" << heading << "</a>";
  page << "</nav>\n<p class=\"note\">Units stand in each column header or beside each value (<abbr "
          "title=\"dimensionless\">\xE2\x80\x93</abbr>: dimensionless; SI unless the key names the unit); each value's "
          "file is in its row, and hovering a number shows it in full precision with its file and key; a click on "
          "a picture opens it at full size.</p>\n</header>\n"
       << body_.str() << "<footer>\n<p id=\"load-check\">(the picture check runs in a browser with scripts on)</p>\n"
       << "<p>Written by <code>capsule report</code> " << html_escape(kVersion) << "; every link is relative to this "
       << "page.</p>\n</footer>\n"
       << kLoadCheck << "</body>\n</html>\n";
  if (summary) {
    summary->index = index_path(folder_.dir, options_.index);
    summary->sections.clear();
    for (const auto& s : sections_) summary->sections.push_back(s.first);
    summary->images = images_;
    summary->tables = tables_;
  }
  return page.str();
}

}  // namespace

std::string report_html(const ResultsFolder& folder, const ReportOptions& options, ReportSummary* summary) {
  Page page(folder, options);
  return page.html(summary);
}

ReportSummary write_report(const ResultsFolder& folder, const ReportOptions& options) {
  ReportSummary summary;
  const std::string html = report_html(folder, options, &summary);
  capsule::write_file_atomically(summary.index, html);
  return summary;
}

namespace {

// A Mach label from a CSV cell, safe inside a gnuplot single-quoted string.
std::string mach_label(const std::string& mach) {
  std::string s;
  for (char c : mach)
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+') s += c;
  return "M " + (s.empty() ? std::string("?") : s);
}

}  // namespace

// C_L, C_D, C_m and L/D over alpha, one line per Mach number, 2 x 2 panels.
void draw_coefficient_curves(const CoefficientCurves& curves, const std::filesystem::path& png, std::string_view field) {
  std::vector<PlotData> data;
  std::string plots[4];
  const char* const ylabels[4] = {"C_L", "C_D", "C_m", "L/D"};
  for (std::size_t k = 0; k < curves.series.size(); ++k) {
    const CoefficientSeries& s = curves.series[k];
    PlotData d{fmt::format("m{}", k), {}};
    for (std::size_t i = 0; i < s.alpha_deg.size(); ++i)
      d.rows.push_back({s.alpha_deg[i], s.CL[i], s.CD[i], s.Cm[i], s.L_over_D[i]});
    data.push_back(std::move(d));
    for (int p = 0; p < 4; ++p)
      plots[p] += fmt::format("{}$m{} using 1:{} with linespoints lw 2 pt 7 ps 0.6 title '{}'", k ? ", " : "", k, p + 2,
                              mach_label(s.mach));
  }
  std::string script = "set multiplot layout 2,2 title 'aero.csv: the whole body at beta = 0'\nset grid\n"
                       "set key left top\nset xlabel 'alpha (deg)'\n";
  for (int p = 0; p < 4; ++p) script += fmt::format("set ylabel '{}'\nplot {}\n", ylabels[p], plots[p]);
  script += "unset multiplot";
  draw_gnuplot_png(png, data, script, 1200, 900, field);
}

}  // namespace capsule::studies
