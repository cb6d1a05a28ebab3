#pragma once
// Analysis of a pitch-motion run (pitch.hpp): the oscillation's extrema and amplitude envelope,
// the measured frequency, the equivalent damping of a decreasing omega_n (TR-651 (6.22)-(6.24)),
// and the slowly-varying (WKB) envelope that Sommer and Tobak's solution reduces to.
// TR-651 sec. 6.3; docs/pitch.md. Angles in rad, times in s.
#include <optional>
#include <vector>

#include "capsule/dynamics/pitch.hpp"

namespace capsule::dynamics {

/// A turning point of alpha(t): alpha-dot changes sign between two samples. Its time is the
/// root of the linear interpolant of alpha-dot; its alpha that of the cubic Hermite interpolant
/// of (alpha, alpha-dot) there.
struct Extremum {
  double time_s = 0.0;
  double alpha_rad = 0.0;
  double delta_alpha_rad = 0.0;  ///< alpha - local trim (interpolated)
  bool maximum = false;
};
std::vector<Extremum> extrema(const std::vector<PitchSample>& history);

/// Half the swing between consecutive extrema, at their mean time: insensitive to a slowly
/// moving centre (the trim drifts with Mach).
struct AmplitudePoint {
  double time_s = 0.0;
  double amplitude_rad = 0.0;
};
std::vector<AmplitudePoint> amplitude_envelope(const std::vector<Extremum>& e);

/// The envelope at time t: linear between its points; between the start (t0, A0) and the first
/// point when t lies before it; the last point's value after the last. Empty envelope: A0.
double amplitude_at(const std::vector<AmplitudePoint>& env, double t, double t0, double A0);

/// Periods between successive maxima (and successive minima) as circular frequencies at their
/// mean time: 2 pi / (t_{i+2} - t_i).
std::vector<AmplitudePoint> measured_frequency(const std::vector<Extremum>& e);

/// (6.22)-(6.24) applied to a run: omega_n(t) (the samples' (6.13)) fitted by least squares with a
/// straight line omega + (eps omega_0)(t - t0) on [t0, t1]; zeta_eq = eps omega_0 / (2 omega^2).
struct FrequencyFit {
  double t0_s = 0.0, t1_s = 0.0;
  double omega_rad_s = 0.0;   ///< the fit at t0
  double slope_rad_s2 = 0.0;  ///< eps omega_0
  double zeta_eq = 0.0;       ///< (6.24)
  std::size_t samples = 0;
};
/// Empty when fewer than 3 samples with a finite omega_n lie in [t0, t1].
std::optional<FrequencyFit> fit_frequency(const std::vector<PitchSample>& history, double t0_s, double t1_s);

/// The slowly-varying envelope A(t) = A_a sqrt(omega_n(t_a)/omega_n(t)) exp(-int_{t_a}^t zeta
/// omega_n dt): the first-order (WKB) solution of Delta alpha-ddot + 2 zeta omega_n Delta
/// alpha-dot + omega_n^2 Delta alpha = 0 with slowly varying coefficients. Sommer and Tobak
/// (NASA Memo 3-2-59A, 1959) solve the entry's pitching equation exactly in Bessel functions; for
/// many cycles per scale height it reduces to this. (6.23) is its first-order expansion in eps t.
/// Anchored at (t_a, A_a); evaluated at `times` (t >= t_a), the integral by the trapezoid rule
/// over the samples. NaN where omega_n is not finite.
std::vector<AmplitudePoint> slowly_varying_envelope(const std::vector<PitchSample>& history, double t_anchor_s,
                                                    double amplitude_anchor_rad, const std::vector<double>& times);

/// (6.23): the first-order asymptotic solution of (6.22), A (1 - eps omega_0 t/(2 omega))
/// cos((omega + eps omega_0 t/2) t), with the OCR's dropped final t restored.
double asymptotic_solution_623(double A, double omega_rad_s, double slope_rad_s2, double t_s);

}  // namespace capsule::dynamics
