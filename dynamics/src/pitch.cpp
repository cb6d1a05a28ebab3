#include "capsule/dynamics/pitch.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>
#include <fmt/core.h>

#include "capsule/aero/trim.hpp"
#include "capsule/dynamics/orbit.hpp"
#include "capsule/common/budget.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/interpolation.hpp"

namespace capsule::dynamics {
namespace odeint = boost::numeric::odeint;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void require_positive(double x, const char* field, const char* what) {
  if (!(std::isfinite(x) && x > 0.0)) throw InputError(field, fmt::format("{} must be positive and finite, got {}", what, x));
}

// Piecewise-linear interpolation on an ascending grid, clamped: the cell index and weight.
struct Cell {
  std::size_t i = 0;
  double w = 0.0;  // weight of node i + 1
  bool clamped = false;
};
Cell locate(const std::vector<double>& grid, double x) {
  const Bracket b = bracket(grid, x);
  return {b.i0, b.w, b.clamped};
}

}  // namespace

// ---- vehicle, derivatives, the report's formulas ---------------------------------------------

void PitchVehicle::validate() const {
  require_positive(mass_kg, "mass_kg", "the mass");
  require_positive(Iy_kg_m2, "Iy", "the pitch moment of inertia I_y");
  require_positive(ref_area_m2, "ref_area", "the reference area");
  require_positive(ref_length_m, "ref_length", "the reference length");
}

PitchDerivatives report_gemini_derivatives(const PitchVehicle& v, double damping_bracket) {
  if (!std::isfinite(damping_bracket)) throw InputError("damping_bracket", "must be finite");
  PitchDerivatives d;  // alpha0 13 deg, C_m_alpha -0.2, C_L_alpha -1.4 (sec. 6.3, Fig. 6.9)
  const double inertia_ratio = v.Iy_kg_m2 / (v.mass_kg * v.ref_length_m * v.ref_length_m);
  // The corrected damping bracket C_L_alpha - (m c^2/I_y) Cmq equals -damping_bracket.
  d.Cmq_cV = inertia_ratio * (d.CL_alpha + damping_bracket);
  return d;
}

PitchCoefficients pitch_coefficients(const PitchVehicle& v, const PitchDerivatives& d, double q_Pa, double V_m_s) {
  PitchCoefficients k;
  const double sqc_I = v.ref_area_m2 * q_Pa * v.ref_length_m / v.Iy_kg_m2;
  const double c_V = V_m_s > 0.0 ? v.ref_length_m / V_m_s : 0.0;
  k.k1 = sqc_I * d.Cm_alpha;
  k.k2 = c_V * sqc_I * d.Cmalphadot_cV;
  k.k3 = c_V * sqc_I * d.Cmq_cV;
  k.k4 = c_V * c_V * sqc_I * d.Cm_thetaddot;
  k.a = V_m_s > 0.0 ? v.ref_area_m2 * q_Pa / (v.mass_kg * V_m_s) * d.CL_alpha : 0.0;
  return k;
}

double natural_frequency_rad_s(const PitchVehicle& v, const PitchDerivatives& d, double q_Pa) {
  const double w2 = -v.ref_area_m2 * q_Pa * v.ref_length_m / v.Iy_kg_m2 * d.Cm_alpha;
  return d.Cm_alpha < 0.0 ? std::sqrt(std::max(w2, 0.0)) : kNaN;
}

double two_zeta_omega_n_per_s(const PitchVehicle& v, const PitchDerivatives& d, double q_Pa, double V_m_s) {
  const PitchCoefficients k = pitch_coefficients(v, d, q_Pa, V_m_s);
  return k.a - k.k2 - k.k3;
}

double damping_ratio(const PitchVehicle& v, const PitchDerivatives& d, double q_Pa, double V_m_s) {
  const double w = natural_frequency_rad_s(v, d, q_Pa);
  return w > 0.0 ? two_zeta_omega_n_per_s(v, d, q_Pa, V_m_s) / (2.0 * w) : kNaN;
}

double frequency_constant(const PitchVehicle& v, const PitchDerivatives& d) {
  return natural_frequency_rad_s(v, d, 1.0);
}

double damping_constant(const PitchVehicle& v, const PitchDerivatives& d) {
  // zeta = (S rho V/(2m)) X / (2 omega_n), omega_n = V sqrt(rho S c |C_m_alpha| / (2 I_y)):
  // V and sqrt(rho) factor out, X = C_L_alpha - (m c^2/I_y)(C_m_q + C_m_alphadot).
  if (!(d.Cm_alpha < 0.0)) return kNaN;
  const double X = d.CL_alpha - v.mass_kg * v.ref_length_m * v.ref_length_m / v.Iy_kg_m2 * (d.Cmq_cV + d.Cmalphadot_cV);
  return v.ref_area_m2 * X / (4.0 * v.mass_kg * std::sqrt(-v.ref_area_m2 * v.ref_length_m * d.Cm_alpha / (2.0 * v.Iy_kg_m2)));
}

ClosedLoop closed_loop(double omega_n_rad_s, double zeta, double K0_over_Iy_per_s2, double K1_over_Iy_per_s) {
  ClosedLoop c;
  c.omega_n_rad_s = std::sqrt(omega_n_rad_s * omega_n_rad_s + K0_over_Iy_per_s2);      // (6.18)
  c.zeta = (2.0 * zeta * omega_n_rad_s + K1_over_Iy_per_s) / (2.0 * c.omega_n_rad_s);  // (6.19)
  return c;
}

double equivalent_damping_ratio(double omega_rad_s, double slope_rad_s2) {
  return slope_rad_s2 / (2.0 * omega_rad_s * omega_rad_s);  // (6.24)
}

// ---- control ---------------------------------------------------------------------------------

ControlLaw parse_control(const std::string& spec, const std::string& field) {
  std::vector<std::string> parts;
  std::stringstream ss(spec);
  for (std::string item; std::getline(ss, item, ':');) parts.push_back(item);
  auto number = [&](std::size_t i, const char* what) {
    const std::string& s = parts[i];
    std::size_t used = 0;
    double x = kNaN;
    try {
      x = std::stod(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != s.size() || !std::isfinite(x))
      throw InputError(field, fmt::format("'{}' in '{}' is not a number ({})", s, spec, what));
    return x;
  };
  ControlLaw c;
  if (parts.size() == 1 && parts[0] == "none") return c;
  if (!parts.empty() && parts[0] == "pd") {
    if (parts.size() != 3) throw InputError(field, "expected pd:K0:K1 (N m/rad, N m s/rad), got '" + spec + "'");
    c.kind = ControlLaw::Kind::pd;
    c.K0_Nm_per_rad = number(1, "K0, N m/rad");
    c.K1_Nms_per_rad = number(2, "K1, N m s/rad");
    if (c.K0_Nm_per_rad < 0 || c.K1_Nms_per_rad < 0)
      throw InputError(field, fmt::format("the gains of (6.17) are >= 0, got K0 {} and K1 {}", c.K0_Nm_per_rad,
                                   c.K1_Nms_per_rad));
    return c;
  }
  if (!parts.empty() && parts[0] == "rate-deadband") {
    if (parts.size() != 3)
      throw InputError(field, "expected rate-deadband:DEG_S:TORQUE_NM (Gemini: 4 deg/s), got '" + spec + "'");
    c.kind = ControlLaw::Kind::rate_deadband;
    const double db = number(1, "deadband, deg/s");
    c.torque_Nm = number(2, "thruster torque, N m");
    if (!(db > 0)) throw InputError(field, fmt::format("the rate deadband must be positive, got {} deg/s", db));
    if (!(c.torque_Nm > 0)) throw InputError(field, fmt::format("the thruster torque must be positive, got {} N m", c.torque_Nm));
    c.deadband_rad_s = db * kDeg;
    return c;
  }
  throw InputError(field, "expected none, pd:K0:K1 or rate-deadband:DEG_S:TORQUE_NM, got '" + spec + "'");
}

std::string to_string(const ControlLaw& c) {
  switch (c.kind) {
    case ControlLaw::Kind::none: return "none";
    case ControlLaw::Kind::pd: return fmt::format("pd:{:g}:{:g}", c.K0_Nm_per_rad, c.K1_Nms_per_rad);
    case ControlLaw::Kind::rate_deadband:
      return fmt::format("rate-deadband:{:g}:{:g}", c.deadband_rad_s / kDeg, c.torque_Nm);
  }
  return "none";
}

// ---- flight path -----------------------------------------------------------------------------

FlightPath FlightPath::from_entry(const EntryResult& entry) {
  if (entry.history.size() < 2) throw InputError("FlightPath::from_entry: the entry has fewer than two samples");
  auto samples = std::make_shared<std::vector<EntrySample>>(entry.history);
  auto times = std::make_shared<std::vector<double>>();
  for (const EntrySample& s : *samples) times->push_back(s.time_s);
  FlightPath p;
  p.start_s = times->front();
  p.end_s = times->back();
  p.at = [samples, times](double t) {
    const Cell c = locate(*times, t);
    const EntrySample& a = (*samples)[c.i];
    const EntrySample& b = (*samples)[std::min(c.i + 1, samples->size() - 1)];
    auto lerp = [&](double x, double y) { return x + c.w * (y - x); };
    return FlightPoint{lerp(a.altitude_m, b.altitude_m), lerp(a.relative_speed_m_s, b.relative_speed_m_s),
                       lerp(a.dynamic_pressure_Pa, b.dynamic_pressure_Pa), lerp(a.density_kg_m3, b.density_kg_m3),
                       lerp(a.mach, b.mach)};
  };
  return p;
}

FlightPath FlightPath::constant(const FlightPoint& point, double duration_s) {
  if (!(std::isfinite(duration_s) && duration_s > 0.0))
    throw InputError(fmt::format("FlightPath::constant: the duration must be positive and finite, got {}", duration_s));
  FlightPath p;
  p.end_s = duration_s;
  p.at = [point](double) { return point; };
  return p;
}

// ---- tables ----------------------------------------------------------------------------------

PitchTables::PitchTables(const aero::AeroTable& statics, aero::DampingTable damping)
    : mach_(statics.mach()), alpha_(statics.alpha_rad()), ref_(statics.reference()), damping_(std::move(damping)) {
  // A damping table that carries its reference must share the statics' (S, c and the CG).
  const aero::Reference& dr = damping_.reference();
  if (dr.area_m2 > 0.0) {
    auto differs = [](double x, double y) { return std::abs(x - y) > 1e-9 * std::max(std::abs(x), std::abs(y)); };
    if (differs(dr.area_m2, ref_.area_m2) || differs(dr.length_m, ref_.length_m) ||
        (dr.point_B - ref_.point_B).norm() > 1e-9)
      throw InputError("tables", fmt::format(
          "the damping table's reference (S {} m^2, c {} m, CG {} {} {} m) is not the aerodynamic "
          "table's (S {} m^2, c {} m, CG {} {} {} m)",
          dr.area_m2, dr.length_m, dr.point_B.x(), dr.point_B.y(), dr.point_B.z(), ref_.area_m2, ref_.length_m,
          ref_.point_B.x(), ref_.point_B.y(), ref_.point_B.z()));
  }
  const auto& beta = statics.beta_rad();
  if (beta.empty() || beta.front() > 0.0 || beta.back() < 0.0)
    throw InputError("tables", "the aerodynamic table does not contain beta = 0 (the pitch plane)");
  if (alpha_.size() < 2) throw InputError("tables", "the aerodynamic table needs at least two angles of attack");
  const std::size_t na = alpha_.size();
  CA_.resize(mach_.size() * na);
  CN_.resize(CA_.size());
  Cm_.resize(CA_.size());
  for (std::size_t im = 0; im < mach_.size(); ++im)
    for (std::size_t ia = 0; ia < na; ++ia) {
      const aero::TableSample s = statics.lookup(mach_[im], alpha_[ia], 0.0);
      CA_[im * na + ia] = s.get(aero::Coef::CA);
      CN_[im * na + ia] = s.get(aero::Coef::CN);
      Cm_[im * na + ia] = s.get(aero::Coef::Cm);
    }
}

PitchTables::Sample PitchTables::at(double mach, double alpha_rad, bool* clamped_mach, bool* clamped_alpha,
                                    bool* clamped_damping_mach) const {
  const Cell m = locate(mach_, mach), a = locate(alpha_, alpha_rad);
  if (clamped_mach) *clamped_mach = m.clamped;
  if (clamped_alpha) *clamped_alpha = a.clamped;
  const std::size_t na = alpha_.size();
  const std::size_t m1 = std::min(m.i + 1, mach_.size() - 1);
  auto bilinear = [&](const std::vector<double>& f) {
    const double lo = f[m.i * na + a.i] + a.w * (f[m.i * na + a.i + 1] - f[m.i * na + a.i]);
    const double hi = f[m1 * na + a.i] + a.w * (f[m1 * na + a.i + 1] - f[m1 * na + a.i]);
    return lo + m.w * (hi - lo);
  };
  Sample s;
  s.CA = bilinear(CA_);
  s.CN = bilinear(CN_);
  s.Cm = bilinear(Cm_);
  const double ca = std::cos(alpha_rad), sa = std::sin(alpha_rad);
  s.CL = s.CN * ca - s.CA * sa;
  s.CD = s.CA * ca + s.CN * sa;
  const aero::DampingRow d = damping_.at(mach, clamped_damping_mach);
  s.Cmq_plus_Cmalphadot_cV = d.Cmq_cV + d.Cmalphadot_cV;
  return s;
}

std::optional<PitchDerivatives> PitchTables::derivatives(double mach) const {
  const std::size_t na = alpha_.size();
  std::vector<double> cm(na);
  for (std::size_t ia = 0; ia < na; ++ia) cm[ia] = at(mach, alpha_[ia]).Cm;
  // The stable trim nearest 0 of the interpolant (linear between the alphas: the secant is exact).
  const std::optional<aero::CmRoot> trim = aero::nearest_stable_trim(aero::find_trims(alpha_, cm, nullptr));
  if (!trim) return std::nullopt;
  const std::size_t i = trim->cell;  // C_m(alpha_i) >= 0 > C_m(alpha_i+1)
  const double da = alpha_[i + 1] - alpha_[i];
  PitchDerivatives d;
  d.alpha_trim_rad = trim->alpha_rad;
  const Sample lo = at(mach, alpha_[i]), hi = at(mach, alpha_[i + 1]);
  d.Cm_alpha = (hi.Cm - lo.Cm) / da;
  d.CL_alpha = (hi.CL - lo.CL) / da;
  d.Cmq_cV = lo.Cmq_plus_Cmalphadot_cV;  // the damping table's sum, applied to theta-dot
  d.Cmalphadot_cV = 0.0;
  return d;
}

// ---- bank ------------------------------------------------------------------------------------

double BankProgram::at(double t) const {
  if (t < roll_start_s) return sigma0_rad;
  if (rolling_bank_rad) return *rolling_bank_rad;
  return sigma0_rad + roll_rate_rad_s * (t - roll_start_s);
}

void ClampedRange::add(double x) {
  if (!any) {
    any = true;
    min = max = x;
  } else {
    min = std::min(min, x);
    max = std::max(max, x);
  }
}

// ---- the integrator shared by both models ----------------------------------------------------

namespace {

struct Sensed {
  double attitude_rad = 0.0;  // theta for (6.17)
  double rate_rad_s = 0.0;    // the rate gyro
};

void validate(const ControlLaw& c) {
  if (!(std::isfinite(c.period_s) && c.period_s > 0.0 && c.period_s <= 1.0))
    throw InputError("control_period_s", fmt::format("must lie in (0, 1] s, got {}", c.period_s));
  if (!(std::isfinite(c.moment_arm_m) && c.moment_arm_m >= 0.0))
    throw InputError("moment_arm_m", fmt::format("must be >= 0, got {}", c.moment_arm_m));
  if (!(std::isfinite(c.isp_s) && c.isp_s >= 0.0)) throw InputError("isp_s", fmt::format("must be >= 0, got {}", c.isp_s));
}

void validate(const PitchOptions& o) {
  if (!(o.relative_tolerance > 0 && o.relative_tolerance < 1e-2 && o.absolute_tolerance > 0 && o.absolute_tolerance < 1e-2))
    throw InputError("pitch: the tolerances must lie in (0, 1e-2)");
  if (!(std::isfinite(o.output_interval_s) && o.output_interval_s > 0 && o.output_interval_s <= 10))
    throw InputError("output_interval_s", fmt::format("must lie in (0, 10] s, got {}", o.output_interval_s));
  require_positive(o.max_time_s, "max_time_s", "the duration limit");
  check_budget(BudgetKind::samples, o.max_time_s / o.output_interval_s, "output_interval_s",
               "the duration limit over the sampling interval");
}

// System: rhs(x, dx, t, torque) (the last two components, impulse and on-time, are the
// integrator's), sense(x, t), end(x, t) (> 0 while running), sample(x, t, torque).
template <std::size_t N, class System>
PitchRun integrate(const System& sys, const std::array<double, N>& x0, double t0, const ControlLaw& law,
                   const PitchOptions& opt) {
  using X = std::array<double, N>;
  const bool sampled = law.kind == ControlLaw::Kind::rate_deadband;
  double held = 0.0;
  auto relay = [&](const X& x, double t) {
    const double r = sys.sense(x, t).rate_rad_s;
    return std::abs(r) > law.deadband_rad_s ? -std::copysign(law.torque_Nm, r) : 0.0;
  };
  auto torque = [&](const X& x, double t) {
    switch (law.kind) {
      case ControlLaw::Kind::none: return 0.0;
      case ControlLaw::Kind::pd: {
        const Sensed s = sys.sense(x, t);
        return -law.K0_Nm_per_rad * s.attitude_rad - law.K1_Nms_per_rad * s.rate_rad_s;
      }
      case ControlLaw::Kind::rate_deadband: return held;
    }
    return 0.0;
  };
  auto f = [&](const X& x, X& dx, double t) {
    const double M = torque(x, t);
    sys.rhs(x, dx, t, M);
    dx[N - 2] = std::abs(M);
    dx[N - 1] = M != 0.0 ? 1.0 : 0.0;
  };

  PitchRun run;
  if (sampled) held = relay(x0, t0);
  auto record = [&](const X& x, double t) { run.history.push_back(sys.sample(x, t, torque(x, t))); };
  auto stepper = odeint::make_dense_output(opt.absolute_tolerance, opt.relative_tolerance, odeint::runge_kutta_dopri5<X>());
  stepper.initialize(x0, t0, std::min(0.01, law.period_s));
  record(x0, t0);
  std::size_t n_out = 1, n_ctl = 1;
  const double t_limit = t0 + opt.max_time_s;
  X xs{}, xe{};
  for (;;) {
    stepper.do_step(f);
    ++run.steps;
    const double ta = stepper.previous_time(), tb = stepper.current_time();
    // The first sampling instant in (ta, tb] at which the relay switches cuts the step there.
    double t_valid = tb;
    std::optional<double> switched;
    if (sampled)
      for (double ts = t0 + n_ctl * law.period_s; ts <= tb; ts = t0 + (++n_ctl) * law.period_s) {
        stepper.calc_state(ts, xs);
        const double m = relay(xs, ts);
        if (m != held) {
          t_valid = ts;
          switched = m;
          ++n_ctl;
          break;
        }
      }
    // The end (root of end(x, t), checked at the end of the valid part), or the time limit.
    bool finished = false;
    double t_stop = t_valid;
    if (t_valid >= t_limit) {
      t_stop = t_limit;
      finished = true;
    }
    stepper.calc_state(t_stop, xe);
    if (sys.end(xe, t_stop) <= 0.0) {
      auto g = [&](double t) {
        X x{};
        stepper.calc_state(t, x);
        return sys.end(x, t);
      };
      boost::uintmax_t iter = 100;
      const auto br = boost::math::tools::toms748_solve(g, ta, t_stop, g(ta), sys.end(xe, t_stop),
                                                        boost::math::tools::eps_tolerance<double>(50), iter);
      t_stop = 0.5 * (br.first + br.second);
      stepper.calc_state(t_stop, xe);
      finished = true;
      run.reached_end = true;
    }
    for (double to = t0 + n_out * opt.output_interval_s; to < t_stop; to = t0 + (++n_out) * opt.output_interval_s) {
      X xo{};
      stepper.calc_state(to, xo);
      record(xo, to);
    }
    for (double v : xe)
      if (!std::isfinite(v)) throw InputError(fmt::format("pitch: the state turned non-finite at t = {:.3f} s", t_stop));
    if (finished) {
      // The held torque applied up to t_stop; the sample shows it.
      record(xe, t_stop);
      run.final = run.history.back();
      run.thruster_angular_impulse_Nms = xe[N - 2];
      run.thruster_on_time_s = xe[N - 1];
      break;
    }
    if (switched) {
      held = *switched;
      stepper.initialize(xs, t_valid, std::max(1e-6, std::min(stepper.current_time_step(), law.period_s)));
    }
  }
  if (law.moment_arm_m > 0.0 && law.isp_s > 0.0)
    run.propellant_kg = run.thruster_angular_impulse_Nms / (law.moment_arm_m * law.isp_s * kStandardGravity_m_s2);
  return run;
}

// A sample of either model at time t: the capsule's place on its path, p, and the control torque M.
PitchSample flight_sample(double t, const FlightPoint& p, double M) {
  return {.time_s = t,
          .altitude_m = p.altitude_m,
          .speed_m_s = p.speed_m_s,
          .dynamic_pressure_Pa = p.dynamic_pressure_Pa,
          .density_kg_m3 = p.density_kg_m3,
          .mach = p.mach,
          .control_torque_Nm = M};
}

// The linear model: x = [Delta Gamma, theta, theta-dot, impulse, on-time].
class LinearSystem {
 public:
  using X = std::array<double, 5>;
  LinearSystem(const FlightPath& p, const PitchVehicle& v, const std::function<PitchDerivatives(double)>& d)
      : path_(p), v_(v), d_(d) {}

  void rhs(const X& x, X& dx, double t, double M) const {
    const FlightPoint p = path_.at(t);
    const PitchCoefficients k = pitch_coefficients(v_, d_(p.mach), p.dynamic_pressure_Pa, p.speed_m_s);
    const double da = x[1] - x[0];
    const double dad = x[2] - k.a * da;
    dx[0] = k.a * da;                                                                    // (6.8)' corrected
    dx[1] = x[2];
    dx[2] = (k.k1 * da + k.k2 * dad + k.k3 * x[2] + M / v_.Iy_kg_m2) / (1.0 - k.k4);  // (6.9)'
  }
  Sensed sense(const X& x, double) const { return {x[1], x[2]}; }
  double end(const X&, double t) const { return path_.end_s - t; }
  PitchSample sample(const X& x, double t, double M) const {
    const FlightPoint p = path_.at(t);
    const PitchDerivatives d = d_(p.mach);
    const PitchCoefficients k = pitch_coefficients(v_, d, p.dynamic_pressure_Pa, p.speed_m_s);
    PitchSample s = flight_sample(t, p, M);
    s.delta_alpha_rad = x[1] - x[0];
    s.alpha_trim_rad = d.alpha_trim_rad;
    s.alpha_rad = d.alpha_trim_rad + s.delta_alpha_rad;
    s.alpha_dot_rad_s = x[2] - k.a * s.delta_alpha_rad;
    s.pitch_rate_rad_s = x[2];
    s.omega_n_rad_s = natural_frequency_rad_s(v_, d, p.dynamic_pressure_Pa);
    s.zeta = damping_ratio(v_, d, p.dynamic_pressure_Pa, p.speed_m_s);
    return s;
  }

 private:
  const FlightPath& path_;
  const PitchVehicle& v_;
  const std::function<PitchDerivatives(double)>& d_;
};

// The nonlinear model: x = [r/R, range angle, v_r/U, v_t/U, alpha, theta-dot, impulse, on-time]
// (the point mass's inertial polar state, point_mass.hpp, scaled the same way).
class NonlinearSystem {
 public:
  using X = std::array<double, 8>;
  NonlinearSystem(const PitchVehicle& v, const PitchTables& t, const BankProgram& b, const EntryOptions& e)
      : v_(v), tab_(t), bank_(b), atm_(e.atmosphere), mu_(e.planet.mu_m3_s2), R_(e.planet.radius_m),
        U_(std::sqrt(e.planet.mu_m3_s2 / e.planet.radius_m)),
        Omega_(e.rotating_atmosphere ? e.planet.omega_rad_s * std::cos(e.inclination_rad) : 0.0),
        h_end_(e.end_altitude_m) {
    for (double m : t.mach()) {
      const auto d = t.derivatives(m);
      trim_.push_back(d ? d->alpha_trim_rad : kNaN);
    }
  }

  struct Point {
    double h, rho, V, mach, q, sigma, gamma, Gamma_p_dot;
    PitchTables::Sample aero;
    bool clamped_mach, clamped_alpha;
  };

  // Everything but the pitch acceleration; dx (when given) gets the trajectory's derivatives.
  Point evaluate(const X& x, double t, X* dx) const {
    Point p{};
    const double r = x[0] * R_, vr = x[2] * U_, vt = x[3] * U_;
    const double vtr = vt - Omega_ * r;
    p.h = r - R_;
    p.V = std::sqrt(vr * vr + vtr * vtr);
    p.rho = atm_->density_kg_m3(p.h);
    const double a = atm_->state(p.h).speed_of_sound_m_s;
    p.mach = a > 0.0 ? p.V / a : tab_.mach().back();
    p.q = 0.5 * p.rho * p.V * p.V;
    p.sigma = bank_.at(t);
    p.gamma = std::atan2(vr, vtr);
    p.aero = tab_.at(p.mach, x[4], &p.clamped_mach, &p.clamped_alpha);
    const double qS_m = p.q * tab_.reference().area_m2 / v_.mass_kg;
    const double D = p.aero.CD * qS_m;
    const double L_up = -p.aero.CL * qS_m;  // along +z_B: away from the Earth at sigma = 0
    const double cs = std::cos(p.sigma);
    const double Lc = L_up * cs;  // in the vertical plane
    const double inv_V = p.V > 0.0 ? 1.0 / p.V : 0.0;
    const double a_r = (-D * vr + Lc * vtr) * inv_V;
    const double a_t = (-D * vtr - Lc * vr) * inv_V;
    const double g = mu_ / (r * r);
    const double dr = vr, dth = vt / r, dvr = vt * vt / r - g + a_r, dvt = -vr * vt / r + a_t;
    // The inertial turn rate of the air-relative velocity in the vertical plane (gamma sense),
    // less the lift's part, projected into the pitch plane (about +y_B: minus at sigma = 0).
    // gamma is measured from the local horizontal, which turns at v_t/r against the gamma sense
    // (in circular flight the velocity turns down at V/r while gamma stays 0).
    const double gamma_dot = (vtr * dvr - vr * (dvt - Omega_ * dr)) * inv_V * inv_V;
    const double psi_dot = gamma_dot - dth;
    const double non_lift = psi_dot - Lc * inv_V;
    p.Gamma_p_dot = p.aero.CL * qS_m * inv_V - non_lift * cs;
    if (dx) {
      (*dx)[0] = dr / R_;
      (*dx)[1] = dth;
      (*dx)[2] = dvr / U_;
      (*dx)[3] = dvt / U_;
    }
    return p;
  }

  double pitch_moment(const X& x, const Point& p) const {
    const double c = tab_.reference().length_m;
    const double c_V = p.V > 0.0 ? c / p.V : 0.0;
    return p.q * tab_.reference().area_m2 * c * (p.aero.Cm + c_V * p.aero.Cmq_plus_Cmalphadot_cV * x[5]);
  }

  void rhs(const X& x, X& dx, double t, double M) const {
    const Point p = evaluate(x, t, &dx);
    dx[4] = x[5] - p.Gamma_p_dot;
    dx[5] = (pitch_moment(x, p) + M) / v_.Iy_kg_m2;
  }

  double trim_at(double mach) const {
    const Cell c = locate(tab_.mach(), mach);
    const std::size_t i1 = std::min(c.i + 1, trim_.size() - 1);
    return trim_[c.i] + c.w * (trim_[i1] - trim_[c.i]);
  }
  Sensed sense(const X& x, double t) const {
    const Point p = evaluate(x, t, nullptr);
    return {x[4] - trim_at(p.mach), x[5]};
  }
  double end(const X& x, double) const { return x[0] * R_ - R_ - h_end_; }

  PitchSample sample(const X& x, double t, double M) const {
    const Point p = evaluate(x, t, nullptr);
    PitchSample s = flight_sample(t, FlightPoint{p.h, p.V, p.q, p.rho, p.mach}, M);
    s.flight_path_rad = p.gamma;
    s.alpha_rad = x[4];
    s.alpha_dot_rad_s = x[5] - p.Gamma_p_dot;
    s.pitch_rate_rad_s = x[5];
    s.bank_rad = p.sigma;
    if (const auto d = tab_.derivatives(p.mach)) {
      PitchVehicle v = v_;
      v.ref_area_m2 = tab_.reference().area_m2;
      v.ref_length_m = tab_.reference().length_m;
      s.alpha_trim_rad = d->alpha_trim_rad;
      s.omega_n_rad_s = natural_frequency_rad_s(v, *d, p.q);
      s.zeta = damping_ratio(v, *d, p.q, p.V);
    } else {
      s.alpha_trim_rad = s.omega_n_rad_s = s.zeta = kNaN;
    }
    s.delta_alpha_rad = s.alpha_rad - s.alpha_trim_rad;
    return s;
  }

 private:
  const PitchVehicle& v_;
  const PitchTables& tab_;
  const BankProgram& bank_;
  const Atmosphere* atm_;
  double mu_, R_, U_, Omega_, h_end_;
  std::vector<double> trim_;
};

}  // namespace

PitchRun simulate_linear_pitch(const FlightPath& path, const PitchVehicle& vehicle,
                               const std::function<PitchDerivatives(double mach)>& derivatives,
                               double delta_alpha0_rad, const ControlLaw& control, const PitchOptions& options) {
  vehicle.validate();
  validate(control);
  validate(options);
  if (!path.at || !(path.end_s > path.start_s)) throw InputError("pitch: the flight path is empty");
  if (!derivatives) throw InputError("pitch: no derivatives given");
  if (!std::isfinite(delta_alpha0_rad) || std::abs(delta_alpha0_rad) > kPi / 2)
    throw InputError("amplitude0_deg", fmt::format("must lie in [-90, 90], got {}", delta_alpha0_rad / kDeg));
  const LinearSystem sys(path, vehicle, derivatives);
  const FlightPoint p0 = path.at(path.start_s);
  const PitchCoefficients k0 = pitch_coefficients(vehicle, derivatives(p0.mach), p0.dynamic_pressure_Pa, p0.speed_m_s);
  // Delta alpha = A, Delta alpha-dot = 0: theta-dot = Delta alpha-dot + a Delta alpha.
  const LinearSystem::X x0{0.0, delta_alpha0_rad, k0.a * delta_alpha0_rad, 0.0, 0.0};
  PitchOptions o = options;
  o.max_time_s = std::min(o.max_time_s, path.end_s - path.start_s + 1.0);
  return integrate<5>(sys, x0, path.start_s, control, o);
}

PitchRun simulate_nonlinear_pitch(const PlanarState& initial, const PitchVehicle& vehicle, const PitchTables& tables,
                                  const BankProgram& bank, double delta_alpha0_rad, const ControlLaw& control,
                                  const EntryOptions& entry, const PitchOptions& options) {
  vehicle.validate();
  validate(control);
  validate(options);
  if (!entry.atmosphere) throw InputError("pitch: no atmosphere");
  if (!std::isfinite(delta_alpha0_rad) || std::abs(delta_alpha0_rad) > kPi / 2)
    throw InputError("amplitude0_deg", fmt::format("must lie in [-90, 90], got {}", delta_alpha0_rad / kDeg));
  if (!(std::isfinite(entry.end_altitude_m) && entry.end_altitude_m >= 0.0 &&
        initial.radius_m - entry.planet.radius_m > entry.end_altitude_m))
    throw InputError("pitch: the initial altitude must lie above the end altitude");
  const NonlinearSystem sys(vehicle, tables, bank, entry);
  const double R = entry.planet.radius_m, U = std::sqrt(entry.planet.mu_m3_s2 / R);
  NonlinearSystem::X x0{initial.radius_m / R, initial.range_angle_rad, initial.radial_speed_m_s / U,
                        initial.along_track_speed_m_s / U, 0.0, 0.0, 0.0, 0.0};
  const NonlinearSystem::Point p0 = sys.evaluate(x0, 0.0, nullptr);
  const auto d0 = tables.derivatives(p0.mach);
  if (!d0)
    throw InputError("tables", fmt::format("no stable trim in the table at the initial Mach {:.2f}", p0.mach));
  x0[4] = d0->alpha_trim_rad + delta_alpha0_rad;
  x0[5] = sys.evaluate(x0, 0.0, nullptr).Gamma_p_dot;  // alpha-dot = 0
  PitchRun run = integrate<8>(sys, x0, 0.0, control, options);
  for (const PitchSample& s : run.history) {
    bool cm = false, ca = false, cd = false;
    tables.at(s.mach, s.alpha_rad, &cm, &ca, &cd);
    if (cm) run.clamped_mach.add(s.mach);
    if (ca) run.clamped_alpha_rad.add(s.alpha_rad);
    if (cd) run.clamped_damping_mach.add(s.mach);
  }

  return run;
}

PlanarState gemini_xii_entry_state(double entry_altitude_m) {
  const ReferenceOrbit o = orbit_from_apsides(aero::GeminiCase::apogee_height_m, aero::GeminiCase::perigee_height_m);
  const double dv = aero::GeminiCase::deorbit_dv_m_s;
  const auto phi = optimal_phi_rad(o, dv);
  if (!phi) throw InputError("gemini-xii: no optimal burn angle");
  const KeplerArc arc = kepler_after_burn(o, RetroBurn{dv, *phi});
  const auto p = arc.at_altitude(entry_altitude_m);
  if (!p) throw InputError("gemini-xii: the coast does not reach the entry altitude");
  return planar_state_from(entry_altitude_m, p->speed_m_s, p->flight_path_rad);
}

EntryResult entry_trajectory(const PlanarState& initial, const EntryAerodynamics& aero, const BankProgram& bank,
                             const EntryOptions& entry) {
  EntryOptions o = entry;
  o.output_interval_s = 0.1;
  o.bank_angle_rad = [bank](double t, const PlanarState&) { return bank.at(t); };
  EntryResult r = simulate_entry(initial, aero, o);
  if (!r.reached_end_altitude)
    throw InputError("ld", fmt::format("the capsule does not come down to {:g} km within {:g} s", o.end_altitude_m / 1e3,
                                 o.max_time_s));
  return r;
}

}  // namespace capsule::dynamics
