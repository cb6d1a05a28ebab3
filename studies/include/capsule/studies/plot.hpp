#pragma once
// Figures through gnuplot (Debian gnuplot-nox, pngcairo terminal). The data go inline as
// gnuplot datablocks; gnuplot draws to its stdout (it is started without a shell and never
// sees a file name), and the PNG is written through capsule::write_file_atomically.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace capsule::studies {

/// A named table of numbers for a gnuplot script: `$NAME << EOD ... EOD`.
struct PlotData {
  std::string name;                       ///< the datablock's name, without '$'
  std::vector<std::vector<double>> rows;  ///< NaN is written as "NaN" (gnuplot skips it)
};

/// Text safe inside a gnuplot string, single- or double-quoted: every control character
/// (a newline would end the command and start another), quote and backslash becomes a space.
/// Every user-given text a script shows (a title, a label) goes through it.
std::string gnuplot_text(std::string_view text);

/// Runs gnuplot on `script` (which must draw to the terminal already set, with no `set
/// output`) and writes the PNG to `png`. Throws capsule::InputError about `field` (the
/// figure's path, as the caller names it) when gnuplot is missing or fails, or the PNG cannot
/// be written (a full disk, a folder of that name); the target is then untouched.
void draw_gnuplot_png(const std::filesystem::path& png, const std::vector<PlotData>& data, const std::string& script,
                        int width_px, int height_px, std::string_view field = "figure");

}  // namespace capsule::studies
