#pragma once
// Signal analysis for the dynamic wind-tunnel tests of TR-651 sec. 6.4 (docs/windtunnel.md):
// the free oscillation (6.33)-(6.35), theta = Theta e^((mu + j omega) t), read as a decay rate
// mu and a frequency omega; and the forced oscillation (6.36)-(6.38), torque T e^(j omega t)
// leading theta = Theta e^(j omega t) by eta, read as T/Theta and eta. SI: s, rad, rad/s; the
// torque in whatever unit the record carries (T/Theta is then that unit per rad).
//
// All functions throw capsule::InputError for records that cannot be analysed (empty, a
// non-positive or non-finite step, non-finite samples, too short, beyond Nyquist); the message
// names the quantity and what is wrong with it.
#include <iosfwd>
#include <vector>

namespace capsule::windtunnel {

/// A sampled record: sample i is at t0_s + i dt_s (uniform, s), values in rad (or the torque unit).
struct Record {
  double t0_s = 0, dt_s = 0;
  std::vector<double> values;
};

/// Free oscillation. The model, with t measured from the record's first sample (tau = t - t0_s):
///   theta(t) = offset + amplitude e^(mu tau) cos(omega tau + phase),   tau = t - t0_s,
/// with amplitude >= 0, omega > 0, phase in (-pi, pi].
struct FreeFit {
  double offset = 0, amplitude = 0, mu_1_s = 0, omega_rad_s = 0, phase_rad = 0;
  double rms_residual = 0;          ///< sqrt(sum r_i^2 / n) at the solution
  /// Standard errors sqrt(diag(s^2 (J^T J)^-1)), s^2 = sum r_i^2 / (n - 5), J the model's
  /// Jacobian at the solution: the linearised scatter for white noise of constant variance.
  double mu_std = 0, omega_std = 0;
  int cycles = 0;                   ///< whole cycles in the record, floor(omega (n-1) dt / 2 pi)
  int iterations = 0;               ///< Levenberg-Marquardt iterations, all stages
};
std::ostream& operator<<(std::ostream& os, const FreeFit& f);

/// Fits FreeFit's model by Levenberg-Marquardt (Eigen QR of the damped, column-scaled system) to
/// every sample of the record, least squares with equal weights.
/// Starting estimates: offset = mean of the record; omega from the zero crossings of
/// theta - offset (linearly interpolated, with a hysteresis of max(2 % of the largest excursion,
/// 4 noise sigmas estimated from second differences), over an even number of half periods so that
/// an offset error cancels); mu from the log decrement of successive extrema, each refined by the
/// parabola through its three samples (least-squares slope of ln|extremum| against its time);
/// offset, amplitude and phase then by linear least squares over the first ~4 cycles with mu and
/// omega held. The nonlinear fit is run on the first ~4 cycles, then on windows doubling in length
/// up to the whole record, each started from the last, so that an error in the starting omega
/// cannot wrap the phase over a long record.
/// Throws InputError if the record holds fewer than 2 full cycles (fewer than 5 hysteresis zero
/// crossings), does not oscillate (constant, monotonic), or the fit does not converge to a finite
/// oscillation.
FreeFit fit_free_oscillation(const Record& r);

/// Synchronous demodulation at omega over N = floor(whole cycles) after settle_s:
///   X = (2/T) int x(t) cos(omega t) dt ,  Y = (2/T) int x(t) sin(omega t) dt ,  T = N 2 pi/omega,
/// t the absolute record time. The window starts at the first sample at or after t0_s + settle_s.
/// amplitude = hypot(X, Y) and phase_rad = atan2(X, Y), so that over the window
///   x(t) ~= mean + amplitude sin(omega t + phase_rad)
/// (phase referred to t = 0; a response theta = Theta sin(omega t - eta) gives phase -eta).
/// Integration: trapezoid rule on the samples of the window; when the window T is not a whole
/// number of steps, its last, partial step of length h < dt ends at a value of x linearly
/// interpolated between the two samples around the window's end.
///  * Integer samples per window (end_fraction = 0): for a periodic x whose harmonics k omega have
///    k < (samples per period)/2 - 1 the rule is exact (discrete orthogonality): error = rounding.
///  * Otherwise the Euler-Maclaurin end terms of the uniform part no longer cancel exactly; with
///    the interpolated end the leading error, for x periodic over the window with |x| <= Xmax,
///    |x'| <= omega_x Xmax, |x''| <= omega_x^2 Xmax (omega_x its highest angular frequency), is
///      |dX|, |dY| <= (2/T) dt^3 [ (omega + omega_x)^2 Xmax / 6 + omega_x^2 Xmax / 27 ] ,
///    third order in dt (h^2 (dt - h) / 4 <= dt^3 / 27 from the interpolation, dt^2 h / 12 +
///    h^3 / 12 <= dt^3 / 6 from the quadrature); demodulation_error_bound() evaluates it.
/// A transient still present at settle_s, or a non-periodic x, adds its own leakage (not bounded).
struct Demodulated {
  double amplitude = 0;
  double phase_rad = 0;             ///< in (-pi, pi], see above
  int cycles = 0;                   ///< N, whole forcing cycles in the window
  double window_start_s = 0;        ///< absolute time of the window's first sample
  double window_s = 0;              ///< T = N 2 pi / omega
  double end_fraction = 0;          ///< h / dt of the last, partial step; 0 when T / dt is an integer
};
std::ostream& operator<<(std::ostream& os, const Demodulated& d);

/// Throws InputError if the record is unusable, omega is not positive and finite, omega >= pi/dt
/// (Nyquist), settle_s is negative or non-finite, or less than one whole cycle follows settle_s.
Demodulated demodulate(const Record& r, double omega_rad_s, double settle_s);

/// The leading-order bound above on the error of X or Y for a signal bounded by x_max whose highest
/// angular frequency is omega_x_rad_s, demodulated at omega_rad_s with step dt_s over window_s.
/// Zero error is not claimed for end_fraction = 0: call it only for the interpolated case.
double demodulation_error_bound(double omega_rad_s, double omega_x_rad_s, double x_max, double dt_s,
                                double window_s);

/// The forced-oscillation measurement (6.36): both records demodulated with the same reference at
/// omega over the same window; eta = phase(torque) - phase(theta) in (-pi, pi], the angle by which
/// the torque leads theta (torque T sin(omega t), theta Theta sin(omega t - eta)).
///   T_over_Theta = T/Theta, in_phase = (T/Theta) cos eta = (K - M_theta) - (I - M_thetaddot) omega^2,
///   quadrature_over_omega = (T/(omega Theta)) sin eta = C - M_thetadot.
struct ForcedResponse {
  double T_over_Theta = 0, eta_rad = 0;
  double in_phase = 0;               ///< (T/Theta) cos eta
  double quadrature_over_omega = 0;  ///< (T/(omega Theta)) sin eta
  int cycles = 0;
  double torque_amplitude = 0, theta_amplitude = 0;
};
std::ostream& operator<<(std::ostream& os, const ForcedResponse& f);

/// Throws InputError as demodulate() does, if the two records differ in t0_s, dt_s or length, or
/// if either demodulated amplitude is exactly zero (no phase).
ForcedResponse forced_response(const Record& torque, const Record& theta, double omega_rad_s, double settle_s);

}  // namespace capsule::windtunnel
