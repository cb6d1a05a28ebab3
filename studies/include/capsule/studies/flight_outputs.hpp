#pragma once
// The flight commands' tables and figures, shared by the program and the studies: the entry's
// time history (its CSV and its 2 x 2 figure) and the pitch run's figure (alpha with the envelope
// of its extrema and the slowly-varying envelope about the local trim, the dynamic pressure, the
// control torque and the pitch rate). Figures through studies/plot.hpp; angles in degrees.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "capsule/dynamics/pitch.hpp"
#include "capsule/dynamics/pitch_analysis.hpp"

namespace capsule::studies {

/// One row of an entry's time history, SI (the CSV converts to its header's units).
struct EntryHistoryRow {
  double t_s, H_m, V_m_s, gamma_rad, q_Pa, decel_m_s2, Re_per_m, qs_W_m2, Tws_K, range_m, Q_J_m2;
};

/// The CSV of `capsule entry --csv`: t_s, H_km, V_mps, gamma_deg, q_Pa, decel_g, Re_per_m,
/// q_s_kcal_m2s, T_ws_K, range_km, Q_over_k2S_kcal_m2.
std::string entry_history_csv(const std::vector<EntryHistoryRow>& rows);
/// Altitude-velocity, altitude-time, q-time and heating-time panels. InputError about `field`.
void draw_entry_figure(const std::filesystem::path& png, const std::vector<EntryHistoryRow>& rows, const std::string& title,
                       std::string_view field = "plot");
/// The pitch run's figure. InputError about `field`.
void draw_pitch_figure(const std::filesystem::path& png, const dynamics::PitchRun& run,
                       const std::vector<dynamics::AmplitudePoint>& envelope,
                       const std::vector<dynamics::AmplitudePoint>& slowly_varying, const std::string& title,
                       std::string_view field = "plot");

}  // namespace capsule::studies
