#include "capsule/dynamics/point_mass.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>

#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>

#include "capsule/dynamics/heating.hpp"
#include "capsule/common/budget.hpp"
#include "capsule/common/error.hpp"

namespace capsule::dynamics {
namespace odeint = boost::numeric::odeint;

namespace {

using State = std::array<double, 5>;  // r/R, theta, v_r/U, v_t/U, Q/kHeatScale (header)
constexpr double kHeatScale_J_m2 = 1.0e7;
constexpr double kMaxLiftToDrag = 5.0;

std::string num(double x) {
  std::ostringstream os;
  os << std::setprecision(10) << x;
  return os.str();
}

void require_finite(double x, const char* what) {
  if (!std::isfinite(x)) throw InputError(std::string("simulate_entry: ") + what + " must be finite, got " + num(x));
}

double mach_number(double speed_m_s, double speed_of_sound_m_s) {
  return speed_of_sound_m_s > 0.0 ? speed_m_s / speed_of_sound_m_s : std::numeric_limits<double>::infinity();
}

// Everything the right-hand side needs, precomputed once per run.
class Model {
 public:
  Model(const EntryAerodynamics& aero, const EntryOptions& o)
      : atm_(o.atmosphere), aero_(&aero), mach_dependent_(aero.depends_on_mach()),
        bank_(o.bank_angle_rad ? &o.bank_angle_rad : nullptr), mu_(o.planet.mu_m3_s2),
        radius_(o.planet.radius_m), speed_scale_(std::sqrt(o.planet.mu_m3_s2 / o.planet.radius_m)),
        constant_(o.gravity == GravityModel::constant), g_c_(o.constant_gravity_m_s2),
        inv_r_c_(1.0 / o.constant_radius_m),
        omega_cos_i_(o.rotating_atmosphere ? o.planet.omega_rad_s * std::cos(o.inclination_rad) : 0.0),
        w_c_(o.rotating_atmosphere && constant_ ? omega_cos_i_ * o.constant_radius_m : 0.0),
        earth_rate_(o.planet.omega_rad_s * std::cos(o.inclination_rad)),
        sutton_graves_(o.heating == HeatingLaw::sutton_graves), nose_radius_(o.nose_radius_m),
        emissivity_(o.emissivity) {}

  // dy/dt in the scaled variables.
  void rhs(const State& y, State& dy, double t) const {
    const double r = y[0] * radius_;
    const double vr = y[2] * speed_scale_;
    const double vt = y[3] * speed_scale_;
    const double h = r - radius_;
    const double inv_rk = constant_ ? inv_r_c_ : 1.0 / r;
    const double vtr = vt - (constant_ ? w_c_ : omega_cos_i_ * r);
    const double v = std::sqrt(vr * vr + vtr * vtr);
    const double rho = atm_->density_kg_m3(h);
    const double mach = mach_dependent_ ? mach_number(v, atm_->state(h).speed_of_sound_m_s) : 0.0;
    double l = aero_->lift_to_drag(mach);
    if (bank_) l *= std::cos((*bank_)(t, planar(y, t)));
    const double k = aero_->ballistic_coefficient_m2_kg(mach) * rho * v;  // D / V
    const double a_r = k * (-vr + l * vtr);
    const double a_t = k * (-vtr - l * vr);
    const double g = constant_ ? g_c_ : mu_ / (r * r);
    dy[0] = vr * inv_radius_;
    dy[1] = vt * inv_rk;
    dy[2] = (vt * vt * inv_rk - g + a_r) * inv_speed_scale_;
    dy[3] = (-vr * vt * inv_rk + a_t) * inv_speed_scale_;
    dy[4] = heat_flux(rho, v) * (1.0 / kHeatScale_J_m2);
  }

  State scaled(const PlanarState& s) const {
    return {s.radius_m / radius_, s.range_angle_rad, s.radial_speed_m_s / speed_scale_,
            s.along_track_speed_m_s / speed_scale_, 0.0};
  }
  PlanarState planar(const State& y, double t) const {
    return PlanarState{t, y[0] * radius_, y[1], y[2] * speed_scale_, y[3] * speed_scale_};
  }
  double altitude(const State& y) const { return y[0] * radius_ - radius_; }

  // The three quantities whose maxima are tracked.
  struct Point {
    double rho, v, mach_for_aero;
  };
  Point point(const State& y) const {
    const double r = y[0] * radius_;
    const double vr = y[2] * speed_scale_;
    const double vtr = y[3] * speed_scale_ - (constant_ ? w_c_ : omega_cos_i_ * r);
    const double v = std::sqrt(vr * vr + vtr * vtr);
    const double h = r - radius_;
    const double mach = mach_dependent_ ? mach_number(v, atm_->state(h).speed_of_sound_m_s) : 0.0;
    return {atm_->density_kg_m3(h), v, mach};
  }
  double dynamic_pressure(const State& y) const {
    const Point p = point(y);
    return 0.5 * p.rho * p.v * p.v;
  }
  double drag(const State& y) const {
    const Point p = point(y);
    return aero_->ballistic_coefficient_m2_kg(p.mach_for_aero) * p.rho * p.v * p.v;
  }
  double heat(const State& y) const {
    const Point p = point(y);
    return heat_flux(p.rho, p.v);
  }

  EntrySample sample(double t, const State& y) const {
    EntrySample s;
    const double r = y[0] * radius_;
    const double vr = y[2] * speed_scale_;
    const double vt = y[3] * speed_scale_;
    const double vtr = vt - (constant_ ? w_c_ : omega_cos_i_ * r);
    const double v = std::sqrt(vr * vr + vtr * vtr);
    s.time_s = t;
    s.altitude_m = r - radius_;
    s.speed_m_s = std::sqrt(vr * vr + vt * vt);
    s.relative_speed_m_s = v;
    s.flight_path_rad = std::atan2(vr, vt);
    s.relative_flight_path_rad = std::atan2(vr, vtr);
    s.range_inertial_m = radius_ * y[1];
    s.range_earth_m = radius_ * (y[1] - earth_rate_ * t);
    const AtmosphereState air = atm_->state(s.altitude_m);
    s.density_kg_m3 = atm_->density_kg_m3(s.altitude_m);
    s.mach = mach_number(v, air.speed_of_sound_m_s);
    const double aero_mach = mach_dependent_ ? s.mach : 0.0;
    const double ld = aero_->lift_to_drag(aero_mach);
    s.dynamic_pressure_Pa = 0.5 * s.density_kg_m3 * v * v;
    s.drag_deceleration_m_s2 = aero_->ballistic_coefficient_m2_kg(aero_mach) * s.density_kg_m3 * v * v;
    s.load_factor_g = s.drag_deceleration_m_s2 * std::sqrt(1.0 + ld * ld) / kStandardGravity_m_s2;
    s.reynolds_per_m = air.dynamic_viscosity_Pa_s > 0.0 ? s.density_kg_m3 * v / air.dynamic_viscosity_Pa_s : 0.0;
    s.heat_flux_W_m2 = heat_flux(s.density_kg_m3, v);
    s.wall_temperature_K = radiative_equilibrium_temperature_K(s.heat_flux_W_m2, emissivity_);
    s.heat_load_J_m2 = y[4] * kHeatScale_J_m2;
    return s;
  }

 private:
  double heat_flux(double rho, double v) const {
    return sutton_graves_ ? sutton_graves_heat_flux_W_m2(rho, v, nose_radius_)
                          : chapman_heat_flux_W_m2(rho, v, nose_radius_, chapman_);
  }

  const Atmosphere* atm_;
  const EntryAerodynamics* aero_;
  bool mach_dependent_;
  const std::function<double(double, const PlanarState&)>* bank_;
  double mu_, radius_, speed_scale_;
  double inv_radius_ = 1.0 / radius_, inv_speed_scale_ = 1.0 / speed_scale_;
  bool constant_;
  double g_c_, inv_r_c_;
  double omega_cos_i_;  // 0 without a rotating atmosphere
  double w_c_;          // the air's speed in the constant-radius model
  double earth_rate_;   // omega cos i, for the Earth-relative range
  bool sutton_graves_;
  double nose_radius_, emissivity_;
  ChapmanHeating chapman_;
};

// Adaptive Dormand-Prince 5(4) with its native 4th-order dense output.
class DopriIntegrator {
  using Dense = decltype(odeint::make_dense_output(1.0, 1.0, odeint::runge_kutta_dopri5<State>()));

 public:
  struct Segment {
    Dense stepper;
    void at(double t, State& x) const { stepper.calc_state(t, x); }
  };

  DopriIntegrator(const Model& m, const EntryOptions& o, const State& x0, double t0)
      : model_(&m), dense_(odeint::make_dense_output(o.absolute_tolerance, o.relative_tolerance,
                                                     odeint::runge_kutta_dopri5<State>())) {
    dense_.initialize(x0, t0, 1.0);
  }
  void step() {
    const Model* m = model_;
    dense_.do_step([m](const State& x, State& dx, double t) { m->rhs(x, dx, t); });
  }
  double t_begin() const { return dense_.previous_time(); }
  double t_end() const { return dense_.current_time(); }
  const State& x_end() const { return dense_.current_state(); }
  void at(double t, State& x) const { dense_.calc_state(t, x); }
  Segment segment() const { return Segment{dense_}; }

 private:
  const Model* model_;
  Dense dense_;
};

// Classical RK4 at a fixed step; cubic Hermite interpolation between the step ends.
class Rk4Integrator {
 public:
  struct Segment {
    double a, b;
    State x0, f0, x1, f1;
    void at(double t, State& x) const {
      const double h = b - a;
      const double s = (t - a) / h;
      const double s2 = s * s, s3 = s2 * s;
      const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
      for (std::size_t i = 0; i < x.size(); ++i)
        x[i] = h00 * x0[i] + h10 * h * f0[i] + h01 * x1[i] + h11 * h * f1[i];
    }
  };

  Rk4Integrator(const Model& m, const EntryOptions& o, const State& x0, double t0)
      : model_(&m), h_(o.fixed_step_s), t0_(t0), t_limit_(t0 + o.max_time_s) {
    seg_.a = seg_.b = t0;
    seg_.x1 = x0;
    m.rhs(x0, seg_.f1, t0);
  }
  void step() {
    const Model* m = model_;
    ++k_;
    double b = t0_ + static_cast<double>(k_) * h_;
    if (b > t_limit_ - 1e-9 * h_) b = t_limit_;
    seg_.a = seg_.b;
    seg_.x0 = seg_.x1;
    seg_.f0 = seg_.f1;
    stepper_.do_step([m](const State& x, State& dx, double t) { m->rhs(x, dx, t); }, seg_.x1, seg_.f0, seg_.a,
                     b - seg_.a);
    seg_.b = b;
    m->rhs(seg_.x1, seg_.f1, b);
  }
  double t_begin() const { return seg_.a; }
  double t_end() const { return seg_.b; }
  const State& x_end() const { return seg_.x1; }
  void at(double t, State& x) const {
    if (t == seg_.b) {
      x = seg_.x1;
      return;
    }
    seg_.at(t, x);
  }
  Segment segment() const { return seg_; }

 private:
  const Model* model_;
  double h_, t0_, t_limit_;
  std::uint64_t k_ = 0;
  Segment seg_{};
  odeint::runge_kutta4<State> stepper_;
};

// The largest value at the step ends, with the two steps around it kept for refinement.
template <class Segment>
struct MaxTracker {
  double best = -std::numeric_limits<double>::infinity();
  double t = 0.0;
  State x{};
  std::optional<Segment> before, after;  // the steps ending and starting at t
  double before_begin = 0.0, after_end = 0.0;
  bool awaiting_after = false;

  template <class Integ>
  void update(double value, double t_here, const State& x_here, const Integ& integ, bool last) {
    if (awaiting_after) {
      after = integ.segment();
      after_end = t_here;
      awaiting_after = false;
    }
    if (value > best) {
      best = value;
      t = t_here;
      x = x_here;
      before = integ.segment();
      before_begin = integ.t_begin();
      after.reset();
      awaiting_after = !last;
    }
  }

  // Brent's maximisation on the dense output of each neighbouring step.
  template <class F>
  std::pair<double, State> refine(F f) const {
    constexpr int kBits = std::numeric_limits<double>::digits / 2;  // Brent's useful limit
    constexpr std::uintmax_t kMaxIter = 200;
    double best_value = best, best_t = t;
    State best_x = x;
    auto search = [&](const Segment& seg, double lo, double hi) {
      if (!(hi > lo)) return;
      auto negative = [&](double tt) {
        State xx;
        seg.at(tt, xx);
        return -f(xx);
      };
      std::uintmax_t iter = kMaxIter;
      const auto [tm, fm] = boost::math::tools::brent_find_minima(negative, lo, hi, kBits, iter);
      if (-fm > best_value) {
        best_value = -fm;
        best_t = tm;
        seg.at(tm, best_x);
      }
    };
    if (before) search(*before, before_begin, t);
    if (after) search(*after, t, after_end);
    return {best_t, best_x};
  }
};

std::string altitude_event_name(double altitude_m) {
  std::ostringstream os;
  os << "altitude_" << std::setprecision(6) << altitude_m / 1000.0 << "km";
  return os.str();
}

template <class Integ>
EntryResult run(Integ& integ, const Model& model, const EntryOptions& o, const State& x0, double t0) {
  using Segment = typename Integ::Segment;
  EntryResult result;
  const double t_limit = t0 + o.max_time_s;
  const double dt_out = o.output_interval_s;
  std::uint64_t next_out = 1;

  result.history.push_back(model.sample(t0, x0));
  std::array<MaxTracker<Segment>, 3> trackers;  // q, D, q_s
  auto values = [&model](const State& y) {
    return std::array<double, 3>{model.dynamic_pressure(y), model.drag(y), model.heat(y)};
  };
  {
    const auto v0 = values(x0);
    for (std::size_t i = 0; i < 3; ++i) {
      trackers[i].best = v0[i];
      trackers[i].t = t0;
      trackers[i].x = x0;
      trackers[i].awaiting_after = true;
    }
  }

  const std::vector<double>& levels = o.altitude_events_m;
  double h_prev = model.altitude(x0);

  auto root = [&integ, &model](double lo, double hi, double f_lo, double f_hi, double level) {
    if (f_hi == 0.0) return hi;
    auto f = [&](double tt) {
      State xx;
      integ.at(tt, xx);
      return model.altitude(xx) - level;
    };
    std::uintmax_t iter = 200;
    const auto bracket = boost::math::tools::toms748_solve(
        f, lo, hi, f_lo, f_hi, boost::math::tools::eps_tolerance<double>(std::numeric_limits<double>::digits - 3),
        iter);
    return 0.5 * (bracket.first + bracket.second);
  };

  for (;;) {
    integ.step();
    ++result.steps;
    const double a = integ.t_begin();
    const double b = integ.t_end();
    const State& xb = integ.x_end();
    for (double c : xb)
      if (!std::isfinite(c))
        throw InputError("simulate_entry: the state became non-finite at t = " + num(a) +
                         " s (check the bank-angle function and the aerodynamics)");

    bool stop = false;
    double t_stop = b;
    const double h_b = model.altitude(xb);
    if (h_b <= o.end_altitude_m) {
      t_stop = root(a, b, h_prev - o.end_altitude_m, h_b - o.end_altitude_m, o.end_altitude_m);
      stop = true;
      result.reached_end_altitude = true;
    }
    if (t_stop >= t_limit) {
      if (!(stop && t_stop <= t_limit)) {
        t_stop = t_limit;
        stop = true;
        result.reached_end_altitude = false;
      }
    }
    State x_stop = xb;
    if (t_stop != b) integ.at(t_stop, x_stop);
    const double h_stop = stop && result.reached_end_altitude ? o.end_altitude_m : model.altitude(x_stop);

    for (double level : levels) {
      if (h_prev > level && h_stop <= level) {
        const double tc = (stop && result.reached_end_altitude && level == o.end_altitude_m)
                              ? t_stop
                              : root(a, t_stop, h_prev - level, model.altitude(x_stop) - level, level);
        State xc = x_stop;
        if (tc != t_stop) integ.at(tc, xc);
        result.altitude_crossings.push_back(EntryEvent{altitude_event_name(level), model.sample(tc, xc)});
      }
    }
    if (dt_out > 0.0) {
      for (double ts = t0 + static_cast<double>(next_out) * dt_out; ts < t_stop;
           ts = t0 + static_cast<double>(++next_out) * dt_out) {
        State xs;
        integ.at(ts, xs);
        result.history.push_back(model.sample(ts, xs));
      }
    }
    const auto v = values(x_stop);
    for (std::size_t i = 0; i < 3; ++i) trackers[i].update(v[i], t_stop, x_stop, integ, stop);
    h_prev = model.altitude(x_stop);

    if (stop) {
      result.final = model.sample(t_stop, x_stop);
      result.history.push_back(result.final);
      break;
    }
  }

  // Refine the maxima and sample them.
  {
    const auto [tq, xq] = trackers[0].refine([&model](const State& y) { return model.dynamic_pressure(y); });
    result.max_q = model.sample(tq, xq);
    const auto [td, xd] = trackers[1].refine([&model](const State& y) { return model.drag(y); });
    result.max_deceleration = model.sample(td, xd);
    const auto [th, xh] = trackers[2].refine([&model](const State& y) { return model.heat(y); });
    result.max_heat_flux = model.sample(th, xh);
  }
  std::stable_sort(result.altitude_crossings.begin(), result.altitude_crossings.end(),
                   [](const EntryEvent& p, const EntryEvent& q) { return p.at.time_s < q.at.time_s; });
  return result;
}

void validate(const PlanarState& s, const EntryOptions& o) {
  if (o.atmosphere == nullptr) throw InputError("simulate_entry: options.atmosphere is null (an atmosphere is required)");
  require_finite(s.time_s, "the initial time");
  require_finite(s.radius_m, "the initial radius");
  require_finite(s.range_angle_rad, "the initial range angle");
  require_finite(s.radial_speed_m_s, "the initial radial speed");
  require_finite(s.along_track_speed_m_s, "the initial along-track speed");
  require_finite(o.planet.mu_m3_s2, "planet.mu_m3_s2");
  require_finite(o.planet.radius_m, "planet.radius_m");
  require_finite(o.planet.omega_rad_s, "planet.omega_rad_s");
  if (!(o.planet.mu_m3_s2 > 0.0 && o.planet.radius_m > 0.0))
    throw InputError("simulate_entry: the planet's mu and radius must be positive");
  require_finite(o.inclination_rad, "the inclination");
  require_finite(o.end_altitude_m, "the end altitude");
  if (o.end_altitude_m < 0.0) throw InputError("simulate_entry: the end altitude must be >= 0 m, got " + num(o.end_altitude_m));
  const double h0 = s.radius_m - o.planet.radius_m;
  if (h0 < 0.0) throw InputError("simulate_entry: the initial altitude is negative (" + num(h0) + " m)");
  if (!(h0 > o.end_altitude_m))
    throw InputError("simulate_entry: the initial altitude " + num(h0) + " m is not above the end altitude " +
                     num(o.end_altitude_m) + " m");
  require_finite(o.max_time_s, "max_time_s");
  if (!(o.max_time_s > 0.0)) throw InputError("simulate_entry: max_time_s must be > 0, got " + num(o.max_time_s));
  require_finite(o.relative_tolerance, "the relative tolerance");
  require_finite(o.absolute_tolerance, "the absolute tolerance");
  if (!(o.relative_tolerance > 0.0 && o.absolute_tolerance > 0.0))
    throw InputError("simulate_entry: the tolerances must be > 0, got relative " + num(o.relative_tolerance) +
                     " and absolute " + num(o.absolute_tolerance));
  require_finite(o.fixed_step_s, "fixed_step_s");
  if (o.fixed_step_s < 0.0) throw InputError("simulate_entry: fixed_step_s must be >= 0 (0 = adaptive), got " + num(o.fixed_step_s));
  if (o.fixed_step_s > 0.0 && o.max_time_s / o.fixed_step_s > 1e8)
    throw InputError("simulate_entry: fixed_step_s " + num(o.fixed_step_s) + " s would take more than 1e8 steps");
  require_finite(o.output_interval_s, "output_interval_s");
  if (o.output_interval_s < 0.0)
    throw InputError("simulate_entry: output_interval_s must be >= 0 (0 = no sampling), got " + num(o.output_interval_s));
  if (o.output_interval_s > 0.0)
    check_budget(BudgetKind::samples, o.max_time_s / o.output_interval_s, "output_interval_s",
                 "the duration limit over the sampling interval");
  for (double level : o.altitude_events_m) require_finite(level, "an altitude event");
  require_finite(o.nose_radius_m, "the nose radius");
  if (!(o.nose_radius_m > 0.0)) throw InputError("simulate_entry: the nose radius must be > 0 m, got " + num(o.nose_radius_m));
  require_finite(o.emissivity, "the emissivity");
  if (!(o.emissivity > 0.0 && o.emissivity <= 1.0))
    throw InputError("simulate_entry: the emissivity must lie in (0, 1], got " + num(o.emissivity));
  if (o.gravity == GravityModel::constant) {
    require_finite(o.constant_gravity_m_s2, "constant_gravity_m_s2");
    if (o.constant_gravity_m_s2 < 0.0)
      throw InputError("simulate_entry: constant_gravity_m_s2 must be >= 0, got " + num(o.constant_gravity_m_s2));
    if (std::isnan(o.constant_radius_m) || !(o.constant_radius_m > 0.0))
      throw InputError("simulate_entry: constant_radius_m must be > 0 (or +infinity), got " + num(o.constant_radius_m));
    if (std::isinf(o.constant_radius_m) && o.rotating_atmosphere)
      throw InputError("simulate_entry: a rotating atmosphere needs a finite constant_radius_m");
  }
}

}  // namespace

PlanarState planar_state_from(double altitude_m, double speed_m_s, double flight_path_rad, const Planet& planet) {
  if (!(std::isfinite(altitude_m) && std::isfinite(speed_m_s) && std::isfinite(flight_path_rad)))
    throw InputError("planar_state_from: altitude, speed and flight-path angle must be finite");
  if (speed_m_s < 0.0) throw InputError("planar_state_from: the speed must be >= 0 m/s, got " + num(speed_m_s));
  const double r = planet.radius_m + altitude_m;
  if (!(r > 0.0)) throw InputError("planar_state_from: the radius must be > 0, got " + num(r) + " m");
  return PlanarState{0.0, r, 0.0, speed_m_s * std::sin(flight_path_rad), speed_m_s * std::cos(flight_path_rad)};
}

PlanarState planar_state_from_relative(double altitude_m, double relative_speed_m_s, double relative_flight_path_rad,
                                       double inclination_rad, const Planet& planet) {
  if (!std::isfinite(inclination_rad)) throw InputError("planar_state_from_relative: the inclination must be finite");
  PlanarState s = planar_state_from(altitude_m, relative_speed_m_s, relative_flight_path_rad, planet);
  s.along_track_speed_m_s += planet.omega_rad_s * s.radius_m * std::cos(inclination_rad);
  return s;
}

ConstantAerodynamics::ConstantAerodynamics(double ballistic_coefficient_m2_kg, double lift_to_drag)
    : b_m2_kg_(ballistic_coefficient_m2_kg), ld_(lift_to_drag) {
  if (!(std::isfinite(b_m2_kg_) && b_m2_kg_ > 0.0))
    throw InputError("ballistic_coefficient", "B = C_D S/(2m) must be a positive finite number in m^2/kg, got " +
                     num(b_m2_kg_));
  if (!(std::isfinite(ld_) && std::abs(ld_) <= kMaxLiftToDrag))
    throw InputError("ld", "L/D must be finite with |L/D| <= 5, got " + num(ld_));
}

TabulatedAerodynamics::TabulatedAerodynamics(std::vector<double> mach, std::vector<double> ballistic_coefficient_m2_kg,
                                             std::vector<double> lift_to_drag)
    : mach_(std::move(mach)), b_m2_kg_(std::move(ballistic_coefficient_m2_kg)), ld_(std::move(lift_to_drag)) {
  if (mach_.empty() || mach_.size() != b_m2_kg_.size() || mach_.size() != ld_.size())
    throw InputError("aerodynamic table: Mach, B and L/D need the same number (>= 1) of rows, got " +
                     std::to_string(mach_.size()) + ", " + std::to_string(b_m2_kg_.size()) + " and " +
                     std::to_string(ld_.size()));
  for (std::size_t i = 0; i < mach_.size(); ++i) {
    if (!std::isfinite(mach_[i]) || (i > 0 && !(mach_[i] > mach_[i - 1])))
      throw InputError("aerodynamic table: the Mach numbers must be finite and strictly ascending (row " +
                       std::to_string(i) + ": " + num(mach_[i]) + ")");
    if (!(std::isfinite(b_m2_kg_[i]) && b_m2_kg_[i] > 0.0))
      throw InputError("aerodynamic table: B must be a positive finite number in m^2/kg (row " + std::to_string(i) +
                       ": " + num(b_m2_kg_[i]) + ")");
    if (!(std::isfinite(ld_[i]) && std::abs(ld_[i]) <= kMaxLiftToDrag))
      throw InputError("aerodynamic table: L/D must be finite with |L/D| <= 5 (row " + std::to_string(i) + ": " +
                       num(ld_[i]) + ")");
  }
}

double TabulatedAerodynamics::interpolate(double mach, const std::vector<double>& values) const {
  if (!(mach > mach_.front())) return values.front();  // also NaN
  if (mach >= mach_.back()) return values.back();
  const auto hi = static_cast<std::size_t>(std::upper_bound(mach_.begin(), mach_.end(), mach) - mach_.begin());
  const std::size_t lo = hi - 1;
  const double s = (mach - mach_[lo]) / (mach_[hi] - mach_[lo]);
  return values[lo] + s * (values[hi] - values[lo]);
}

double TabulatedAerodynamics::ballistic_coefficient_m2_kg(double mach) const { return interpolate(mach, b_m2_kg_); }
double TabulatedAerodynamics::lift_to_drag(double mach) const { return interpolate(mach, ld_); }

EntryResult simulate_entry(const PlanarState& initial, const EntryAerodynamics& aero, const EntryOptions& options) {
  validate(initial, options);
  const Model model(aero, options);
  const State x0 = model.scaled(initial);
  if (options.fixed_step_s > 0.0) {
    Rk4Integrator integ(model, options, x0, initial.time_s);
    return run(integ, model, options, x0, initial.time_s);
  }
  DopriIntegrator integ(model, options, x0, initial.time_s);
  return run(integ, model, options, x0, initial.time_s);
}

ReportSegment report_segment(const EntryResult& r, double start_altitude_m) {
  ReportSegment s;
  s.start = r.history.front();
  for (const EntryEvent& e : r.altitude_crossings)
    if (std::abs(e.at.altitude_m - start_altitude_m) < 1.0) s.start = e.at;
  s.time_s = r.final.time_s - s.start.time_s;
  s.range_inertial_m = r.final.range_inertial_m - s.start.range_inertial_m;
  s.range_earth_m = r.final.range_earth_m - s.start.range_earth_m;
  s.heat_load_J_m2 = r.final.heat_load_J_m2 - s.start.heat_load_J_m2;
  return s;
}

std::vector<EntryEvent> entry_events(const EntryResult& r) {
  std::vector<EntryEvent> events{{"max_q", r.max_q}, {"max_deceleration", r.max_deceleration},
                                 {"max_heat_flux", r.max_heat_flux}};
  events.insert(events.end(), r.altitude_crossings.begin(), r.altitude_crossings.end());
  std::stable_sort(events.begin(), events.end(),
                   [](const EntryEvent& a, const EntryEvent& b) { return a.at.time_s < b.at.time_s; });
  return events;
}

std::ostream& operator<<(std::ostream& os, const PlanarState& s) {
  return os << "PlanarState{t=" << s.time_s << " s, r=" << s.radius_m << " m, theta=" << s.range_angle_rad
            << " rad, v_r=" << s.radial_speed_m_s << " m/s, v_t=" << s.along_track_speed_m_s << " m/s}";
}

std::ostream& operator<<(std::ostream& os, const EntrySample& s) {
  return os << "EntrySample{t=" << s.time_s << " s, h=" << s.altitude_m << " m, V=" << s.speed_m_s
            << " m/s, V_rel=" << s.relative_speed_m_s << " m/s, gamma=" << s.flight_path_rad
            << " rad, gamma_rel=" << s.relative_flight_path_rad << " rad, range_inertial=" << s.range_inertial_m
            << " m, range_earth=" << s.range_earth_m << " m, q=" << s.dynamic_pressure_Pa
            << " Pa, D=" << s.drag_deceleration_m_s2 << " m/s^2, n=" << s.load_factor_g << " g, M=" << s.mach
            << ", Re/m=" << s.reynolds_per_m << ", q_s=" << s.heat_flux_W_m2 << " W/m^2, T_w="
            << s.wall_temperature_K << " K, Q=" << s.heat_load_J_m2 << " J/m^2, rho=" << s.density_kg_m3
            << " kg/m^3}";
}

}  // namespace capsule::dynamics
