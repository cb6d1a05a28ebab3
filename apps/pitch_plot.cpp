// The pitch command's figure: alpha with its envelopes, q, the control torque and the pitch rate.
#include <algorithm>

#include <fmt/core.h>

#include "capsule/common/angles.hpp"
#include "pitch_plot.hpp"
#include "plot.hpp"

namespace capsule::cli {

using namespace capsule::dynamics;

void plot_pitch_run(const std::string& path, const PitchRun& run, const std::vector<AmplitudePoint>& env,
              const std::vector<AmplitudePoint>& wkb, const std::string& title) {
  PlotData h{"h", {}}, e{"e", {}}, w{"w", {}};
  // At most ~20000 rows: every k-th sample.
  const std::size_t k = std::max<std::size_t>(1, run.history.size() / 20000);
  for (std::size_t i = 0; i < run.history.size(); i += k) {
    const PitchSample& s = run.history[i];
    h.rows.push_back({s.time_s, s.alpha_rad / kDeg, s.alpha_trim_rad / kDeg, s.dynamic_pressure_Pa / 1e3,
                      s.control_torque_Nm, s.pitch_rate_rad_s / kDeg});
  }
  // The envelope drawn about the local trim.
  auto trim_at = [&](double t) {
    for (const PitchSample& s : run.history)
      if (s.time_s >= t) return s.alpha_trim_rad;
    return run.final.alpha_trim_rad;
  };
  for (const AmplitudePoint& p : env) {
    const double tr = trim_at(p.time_s);
    e.rows.push_back({p.time_s, (tr + p.amplitude_rad) / kDeg, (tr - p.amplitude_rad) / kDeg});
  }
  for (const AmplitudePoint& p : wkb) {
    const double tr = trim_at(p.time_s);
    w.rows.push_back({p.time_s, (tr + p.amplitude_rad) / kDeg, (tr - p.amplitude_rad) / kDeg});
  }
  std::string t = title;
  for (char& c : t)
    if (c == '\'' || c == '"') c = ' ';
  const std::string script = fmt::format(R"(set multiplot layout 3,1 title '{}'
set grid
set key top right
set xlabel 't (s)'
set ylabel 'alpha (deg)'
plot $h using 1:2 with lines lw 1 title 'alpha', $h using 1:3 with lines dt 3 lw 2 title 'static trim', $e using 1:2 with lines lw 2 lc rgb 'red' title 'envelope (extrema)', $e using 1:3 with lines lw 2 lc rgb 'red' notitle, $w using 1:2 with lines dt 2 lw 2 lc rgb 'dark-green' title 'free flight, slowly varying (Sommer-Tobak) envelope', $w using 1:3 with lines dt 2 lw 2 lc rgb 'dark-green' notitle
set ylabel 'dynamic pressure (kPa)'
unset key
plot $h using 1:4 with lines lw 2
set ylabel 'control torque (N m)'
set y2label 'pitch rate (deg/s)'
set y2tics
set key top right
plot $h using 1:5 with lines lw 2 title 'torque', $h using 1:6 axes x1y2 with lines lw 1 dt 2 title 'pitch rate'
unset multiplot)",
                                         t);
  render_gnuplot_png(path, {h, e, w}, script, 1200, 1200);
}

}  // namespace capsule::cli
