#include "capsule/studies/flight_outputs.hpp"

#include <algorithm>
#include <sstream>

#include <fmt/core.h>

#include "capsule/common/angles.hpp"
#include "capsule/dynamics/constants.hpp"
#include "capsule/studies/plot.hpp"

namespace capsule::studies {

namespace {
constexpr double km = 1e3;
using dynamics::kJoulePerKcal;
using dynamics::kStandardGravity_m_s2;
}  // namespace

constexpr const char* kHistoryHeader =
    "t_s,H_km,V_mps,gamma_deg,q_Pa,decel_g,Re_per_m,q_s_kcal_m2s,T_ws_K,range_km,Q_over_k2S_kcal_m2\n";

std::string entry_history_csv(const std::vector<EntryHistoryRow>& rows) {
  std::ostringstream out;
  out.precision(9);
  out << kHistoryHeader;
  for (const EntryHistoryRow& r : rows)
    out << r.t_s << ',' << r.H_m / km << ',' << r.V_m_s << ',' << r.gamma_rad / kDeg << ',' << r.q_Pa << ','
        << r.decel_m_s2 / kStandardGravity_m_s2 << ',' << r.Re_per_m << ',' << r.qs_W_m2 / kJoulePerKcal << ','
        << r.Tws_K << ',' << r.range_m / km << ',' << r.Q_J_m2 / kJoulePerKcal << '\n';
  return out.str();
}

void draw_entry_figure(const std::filesystem::path& path, const std::vector<EntryHistoryRow>& rows, const std::string& title,
                       std::string_view field) {
  PlotData d{"h", {}};
  for (const EntryHistoryRow& r : rows)
    d.rows.push_back({r.t_s, r.H_m / km, r.V_m_s / km, r.q_Pa / 1e3, r.qs_W_m2 / 1e6, r.Tws_K});
  const std::string t = gnuplot_text(title);
  const std::string script = fmt::format(R"(set multiplot layout 2,2 title '{}'
set grid
unset key
set xlabel 'V (km/s)'
set ylabel 'altitude (km)'
plot $h using 3:2 with lines lw 2
set xlabel 't (s)'
set ylabel 'altitude (km)'
plot $h using 1:2 with lines lw 2
set xlabel 't (s)'
set ylabel 'dynamic pressure (kPa)'
plot $h using 1:4 with lines lw 2
set xlabel 't (s)'
set ylabel 'stagnation heat flux (MW/m^2)'
set y2label 'T_{{ws}} (K)'
set y2tics
set key top right
plot $h using 1:5 with lines lw 2 title 'q_s', $h using 1:6 axes x1y2 with lines lw 2 dt 2 title 'T_{{ws}}'
unset multiplot)",
                                         t);
  draw_gnuplot_png(path, {d}, script, 1200, 900, field);
}

void draw_pitch_figure(const std::filesystem::path& path, const dynamics::PitchRun& run,
                       const std::vector<dynamics::AmplitudePoint>& env, const std::vector<dynamics::AmplitudePoint>& wkb,
                       const std::string& title, std::string_view field) {
  using namespace capsule::dynamics;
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
  draw_gnuplot_png(path, {h, e, w}, script, 1200, 1200, field);
}

}  // namespace capsule::studies
