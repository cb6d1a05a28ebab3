#include "capsule/studies/plot.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <system_error>

#include "capsule/common/atomic_file.hpp"
#include "capsule/common/error.hpp"

namespace capsule::studies {
namespace {

// gnuplot single-quoted string: a quote is doubled.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else out += c;
  }
  return out + "'";
}

}  // namespace

void draw_gnuplot_png(const std::filesystem::path& png, const std::vector<PlotData>& data, const std::string& script,
                        int width_px, int height_px, std::string_view field) {
  namespace fs = std::filesystem;
  if (png.extension() != ".png") throw InputError(field, "'" + png.string() + "' must end in .png");
  const fs::path dir = png.has_parent_path() ? png.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(field, "the folder of '" + png.string() + "' does not exist");
  const fs::path tmp = capsule::temporary_beside(png);

  std::ostringstream s;
  s.precision(10);
  s << "set terminal pngcairo size " << width_px << "," << height_px << " font 'sans,10'\n";
  s << "set output " << quoted(tmp.string()) << "\n";
  for (const PlotData& d : data) {
    s << "$" << d.name << " << EOD\n";
    for (const auto& row : d.rows) {
      for (std::size_t i = 0; i < row.size(); ++i) {
        if (i) s << ' ';
        if (std::isfinite(row[i])) s << row[i];
        else s << "NaN";
      }
      s << '\n';
    }
    s << "EOD\n";
  }
  s << script << "\nunset output\n";

  FILE* p = popen("gnuplot >/dev/null 2>&1", "w");
  if (!p) throw InputError(field, "cannot start gnuplot (install Debian's gnuplot-nox)");
  const std::string text = s.str();
  const bool wrote = std::fwrite(text.data(), 1, text.size(), p) == text.size();
  const int status = pclose(p);
  if (!wrote || status != 0 || !fs::exists(tmp, ec)) {
    fs::remove(tmp, ec);
    throw InputError(field, "gnuplot failed to draw '" + png.string() + "' (is gnuplot-nox installed? exit status " +
                     std::to_string(status) + ")");
  }
  fs::rename(tmp, png, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(field, "cannot write '" + png.string() + "': " + ec.message());
  }
}

}  // namespace capsule::studies
