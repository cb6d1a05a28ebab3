#pragma once
// Figures through gnuplot (Debian gnuplot-nox, pngcairo terminal). The data go inline as
// gnuplot datablocks, the PNG to a temporary beside the target that is renamed into place.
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

/// Runs gnuplot on `script` (which must draw to the terminal already set: `set output` is
/// prepended with a temporary path) and moves the PNG to `png`. Throws capsule::InputError
/// about `field` (the figure's path, as the caller names it) when gnuplot is missing or fails;
/// the target is then untouched.
void draw_gnuplot_png(const std::filesystem::path& png, const std::vector<PlotData>& data, const std::string& script,
                        int width_px, int height_px, std::string_view field = "figure");

}  // namespace capsule::studies
