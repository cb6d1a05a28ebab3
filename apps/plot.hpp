#pragma once
// Figures through gnuplot: the library's (capsule/studies/plot.hpp), its errors under the
// program's flag.
#include <filesystem>
#include <string>
#include <vector>

#include "capsule/common/error.hpp"
#include "capsule/studies/plot.hpp"

namespace capsule::cli {

using studies::PlotData;

/// studies::draw_gnuplot_png; an error names `flag` ("--plot: gnuplot failed ...").
inline void render_gnuplot_png(const std::filesystem::path& png, const std::vector<PlotData>& data, const std::string& script,
                               int width_px, int height_px, const std::string& flag = "--plot") {
  try {
    studies::draw_gnuplot_png(png, data, script, width_px, height_px);
  } catch (const InputError& e) {
    if (e.field() != "figure") throw;
    throw InputError(flag + ": " + e.message());
  }
}

}  // namespace capsule::cli
