#pragma once
// The virtual wind tunnel: a model pivoting about its CG on a sting (spring K_y, mechanical
// damping C_y, inertia I_y) in a test section, driven by an aerodynamic pitching moment computed
// in the time domain, and the free- and forced-oscillation procedures reduced as TR-651 sec. 6.4
// does ((6.32)-(6.38), with the corrections listed in docs/tr651.md).
//
// theta is the model's pitch from the mean attitude alpha_m at which the spring is neutral; in
// the tunnel V Gamma-dot = 0, so alpha = alpha_m + theta and alpha-dot = theta-dot.
#include <memory>
#include <optional>
#include <ostream>
#include <vector>

#include "capsule/common/angles.hpp"
#include "capsule/aero/afterbody.hpp"
#include "capsule/windtunnel/signal_fit.hpp"
#include "capsule/windtunnel/test_section.hpp"

namespace capsule::windtunnel {

struct Mount {
  double spring_Nm_rad = 0.0;     ///< K_y > 0
  double damping_Nms_rad = 0.0;   ///< C_y >= 0
  double inertia_kg_m2 = 0.0;     ///< I_y > 0
  /// Throws capsule::InputError of field "spring", "damping", "inertia".
  void validate() const;
};

/// The model's geometry at tunnel scale: the reference area and length (already scaled by F^2, F).
struct ModelScale {
  double area_m2 = 0.0;
  double length_m = 0.0;
};

/// The linearised moment's steady response to theta = Theta cos(omega t): C_m = in_phase theta +
/// quadrature_cV (c/V) theta-dot. What (6.38) measures at omega: in_phase is C_m_alpha - k^2
/// C_m_qdot, quadrature_cV is C_mq + C_malphadot; with a convective lag both depend on k.
struct LinearResponse {
  double in_phase = 0.0;       ///< per rad
  double quadrature_cV = 0.0;  ///< per unit q c / V
};

/// C_m about the pivot as a function of the motion: the attitude and rate now and, for a model
/// with a convective lag, the attitude and rate delay_s() ago.
class PitchMoment {
 public:
  virtual ~PitchMoment() = default;
  /// C_m(alpha_m + theta, ...) with q_hat = c theta-dot / V now and q_hat_delayed = c theta-dot(t - dt) / V.
  virtual double Cm(double theta, double q_hat, double theta_delayed, double q_hat_delayed) const = 0;
  /// The convective lag Delta t at tunnel scale, s (0: none).
  virtual double delay_s() const = 0;
  /// The model's own linearisation at theta0 (the static equilibrium on the sting): dC_m/dalpha
  /// and C_mq + C_malphadot (c/V), with the lag expanded to first order (theta(t - dt) = theta -
  /// dt theta-dot; the report's (6.30)-(6.31)).
  virtual double Cm_alpha(double theta0 = 0.0) const = 0;
  virtual double Cmq_plus_Cmalphadot_cV(double theta0 = 0.0) const = 0;
  /// The linearisation's response at omega (rad/s) with c/V = c_over_V_s, the lag kept exact
  /// (e^{-i omega dt}). Without a lag: {Cm_alpha, Cmq_plus_Cmalphadot_cV} at any omega.
  virtual LinearResponse linear_response(double theta0, double omega_rad_s, double c_over_V_s) const {
    (void)omega_rad_s;
    (void)c_over_V_s;
    return {Cm_alpha(theta0), Cmq_plus_Cmalphadot_cV(theta0)};
  }
};

/// A linear model with given derivatives: C_m = Cm0 + Cm_alpha theta + (Cmq + Cmalphadot) q_hat.
class LinearPitchMoment final : public PitchMoment {
 public:
  LinearPitchMoment(double Cm0, double Cm_alpha, double Cmq_plus_Cmalphadot_cV)
      : Cm0_(Cm0), Cma_(Cm_alpha), Cmq_(Cmq_plus_Cmalphadot_cV) {}
  double Cm(double theta, double q_hat, double, double) const override { return Cm0_ + Cma_ * theta + Cmq_ * q_hat; }
  double delay_s() const override { return 0.0; }
  double Cm_alpha(double = 0.0) const override { return Cma_; }
  double Cmq_plus_Cmalphadot_cV(double = 0.0) const override { return Cmq_; }

 private:
  double Cm0_, Cma_, Cmq_;
};

/// A linear model with a pure delay: C_m = Cm_alpha theta(t - tau) + Cmq q_hat(t). Its forced
/// response is known exactly (in phase Cm_alpha cos(omega tau), in quadrature Cmq - Cm_alpha
/// (V/c) sin(omega tau)/omega), which checks the delay path of the integrator and the reduction.
class DelayedLinearPitchMoment final : public PitchMoment {
 public:
  DelayedLinearPitchMoment(double Cm_alpha, double Cmq_cV, double tau_s, double c_over_V_s)
      : Cma_(Cm_alpha), Cmq_(Cmq_cV), tau_(tau_s), c_over_V_(c_over_V_s) {}
  double Cm(double, double q_hat, double theta_delayed, double) const override { return Cma_ * theta_delayed + Cmq_ * q_hat; }
  double delay_s() const override { return tau_; }
  double Cm_alpha(double = 0.0) const override { return Cma_; }
  double Cmq_plus_Cmalphadot_cV(double = 0.0) const override { return Cmq_ - Cma_ * tau_ / c_over_V_; }
  LinearResponse linear_response(double, double omega, double c_over_V) const override {
    return {Cma_ * std::cos(omega * tau_), Cmq_ - Cma_ * std::sin(omega * tau_) / (omega * c_over_V)};
  }

 private:
  double Cma_, Cmq_, tau_, c_over_V_;
};

/// Ericsson's separated-flow moment in the time domain: the front panel's quasi-steady moment
/// at the instantaneous attitude and rate, plus the afterbody's own C_m(alpha_S, alpha_N) (its
/// normal force at x_S and its axial force about a CG off the axis: the statics' moment, so the
/// model rests at the trim of aero::find_model_trim) with
/// the afterbody's local incidence now, alpha_S = alpha + theta - xi_S q_hat (6.26), and the
/// front panel edge's incidence Delta t ago, alpha_N = alpha + theta(t - dt) - xi_N q_hat(t - dt).
/// Inputs are tables (1-D in alpha for the front panel, 2-D for the afterbody), so a run traces no ray.
struct SeparatedFlowTables {
  std::vector<double> alpha_rad;        ///< ascending, for the front panel
  std::vector<double> front_Cm;         ///< front panel C_m about the pivot
  std::vector<double> front_Cmq_cV;     ///< front panel quasi-steady C_mq (panel model)
  std::vector<double> split_alpha_S_rad, split_alpha_N_rad;  ///< ascending
  std::vector<double> split_Cm;         ///< the afterbody's C_m about the pivot (SplitTable::Cm), [iS * nN + iN]
  double xi_S = 0.0, xi_N = 0.0;        ///< at the mean attitude (for the local incidences)
  double x_N_minus_x_S_m = 0.0;         ///< at full scale; the lag scales with the model
};

/// The tables from the panel model: the front panel's C_m and quasi-steady C_mq over
/// alpha_m + [-span, span] at `step`, and the afterbody's C_m (SplitTable::Cm) on the same grid in
/// (alpha_S, alpha_N), under `model` (rays are traced here, once).
SeparatedFlowTables separated_flow_tables(const aero::SplitBody& body, const aero::AeroCase& c,
                                          const aero::AfterbodyModel& model, double alpha_m_rad, double span_rad,
                                          double step_rad);

/// The direct mode, for checking the tables: the panel model evaluated afresh at `samples` random
/// points inside the tables' range, against the tables' interpolation. Reports the largest
/// differences of the front panel's C_m and of the afterbody's C_m (and the tables' ranges of each,
/// to judge them by).
struct TableCheck {
  int samples = 0;
  double max_front_Cm_error = 0.0, max_afterbody_Cm_error = 0.0;
  double front_Cm_range = 0.0, afterbody_Cm_range = 0.0;
};
TableCheck check_tables(const aero::SplitBody& body, const aero::AeroCase& c, const aero::AfterbodyModel& model,
                        const SeparatedFlowTables& tables, int samples, unsigned seed);

class SeparatedFlowPitchMoment final : public PitchMoment {
 public:
  /// alpha_m: the mean attitude; `section`: V; `scale`: F; `vbar_ratio`: V_bar / V.
  SeparatedFlowPitchMoment(SeparatedFlowTables tables, double alpha_m_rad, double V_m_s, double scale, double vbar_ratio);
  double Cm(double theta, double q_hat, double theta_delayed, double q_hat_delayed) const override;
  double delay_s() const override { return delay_s_; }
  double Cm_alpha(double theta0 = 0.0) const override;
  double Cmq_plus_Cmalphadot_cV(double theta0 = 0.0) const override;
  /// C_m = front + front_q q_hat + [dS (theta - xi_S q_hat)] + dN [theta - xi_N q_hat](t - dt): at
  /// omega the lagged part turns by e^{-i omega dt}.
  LinearResponse linear_response(double theta0, double omega_rad_s, double c_over_V_s) const override;
  /// The afterbody's table C_m at (alpha_S, alpha_N) (bilinear, clamped).
  double afterbody_Cm(double alpha_S_rad, double alpha_N_rad) const { return split(alpha_S_rad, alpha_N_rad); }

 private:
  double front(double alpha, const std::vector<double>& v) const;
  double split(double aS, double aN) const;
  double step() const;
  SeparatedFlowTables t_;
  double alpha_m_, V_, scale_, vbar_ratio_, delay_s_;
};

struct RunOptions {
  double amplitude_rad = 2.0 * kDeg;  ///< free: release; forced: not used
  double sample_rate_hz = 0.0;        ///< 0: 100 samples per wind-off period
  double noise_rad = 0.0;             ///< sensor noise std
  unsigned seed = 1;
  int cycles = 20;                    ///< recorded cycles (after the settling of a forced run)
  double forcing_torque_Nm = 0.0;     ///< forced: amplitude (0: chosen for the release amplitude at resonance)
  double forcing_omega_rad_s = 0.0;   ///< forced: 0 = the wind-on resonance of the model's linearisation
  int steps_per_sample = 4;           ///< integration steps per recorded sample
};

struct FreeResult {
  double theta_static_rad = 0.0;        ///< the static equilibrium on the sting: K theta = q S c C_m(theta)
  FreeFit wind_on, wind_off;
  double k = 0.0;                       ///< c omega / V, wind on
  double Cm_alpha_minus_k2_Cmqdot = 0.0;  ///< (6.35) with natural frequencies omega^2 + mu^2
  double Cmq_plus_Cmalphadot_cV = 0.0;    ///< (6.35) corrected: (2 I V / (S q c^2)) (mu - mu0)
  Record theta_on;                      ///< the wind-on record
};
struct ForcedResult {
  double theta_static_rad = 0.0;
  ForcedResponse wind_on, wind_off;
  double omega_rad_s = 0.0;
  double k = 0.0;
  double amplitude_ratio = 0.0;         ///< Theta / T (rad per N m), wind on
  double phase_deg = 0.0;               ///< eta, wind on: the torque leads theta
  double Cm_alpha_minus_k2_Cmqdot = 0.0;  ///< (6.38)
  double Cmq_plus_Cmalphadot_cV = 0.0;    ///< (6.38) corrected
  Record theta_on, torque_on;
};

/// The mount from wind-off forced runs at two frequencies (the tare): (T/Theta) cos eta = K - I w^2
/// and (T/Theta) sin eta = C w at each (6.37) give K_y, I_y and C_y.
Mount identify_mount(const Mount& mount, const RunOptions& options, double omega1_rad_s, double omega2_rad_s);

/// The static equilibrium on the sting, K theta = q S c C_m(theta, 0, theta, 0) (Newton). Throws
/// capsule::InputError of field "spring" when there is none near theta = 0.
double static_equilibrium(const TestSection& section, const ModelScale& model, const Mount& mount,
                          const PitchMoment& moment);

/// The wind-off and wind-on free oscillation from a release at amplitude about the static
/// equilibrium, reduced by (6.35). Throws capsule::InputError when the run would exceed 2e7
/// integration steps or 2e6 samples (a too fine sampling, too many cycles).
FreeResult free_oscillation(const TestSection& section, const ModelScale& model, const Mount& mount,
                            const PitchMoment& moment, const RunOptions& options);
/// The wind-off and wind-on forced oscillation, reduced by (6.38). Throws capsule::InputError
/// when the net damping C_y - M_thetadot of the model's linearisation is not positive (the
/// transient would not decay: add mechanical damping, --damping), or when the forcing frequency
/// lies beyond the sampling's Nyquist limit.
ForcedResult forced_oscillation(const TestSection& section, const ModelScale& model, const Mount& mount,
                                const PitchMoment& moment, const RunOptions& options);

}  // namespace capsule::windtunnel
