#include "capsule/dynamics/chapman.hpp"

#include <array>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "capsule/common/error.hpp"

namespace capsule::dynamics {
namespace {

namespace odeint = boost::numeric::odeint;

// z, gamma, Chapman's time from u_i (5.17), its central angle from u_i (5.18), heat load (5.23).
using State = std::array<double, 5>;
using Stepper = odeint::dense_output_runge_kutta<odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<State>>>;

struct System {
  double lift_to_drag, B, sbr, w_bar, sqrt_beta_g;
  double sqrt_r_over_beta, gr_sqrt, g, beta, rho0, mu;
  double nose_radius, emissivity;
  ChapmanHeating heating;

  double density(double u, double z) const { return z / (B * sqrt_r_over_beta * u); }
  double heat_flux(double u, double z, double gamma) const {
    return chapman_heat_flux_W_m2(density(u, z), u * gr_sqrt / std::cos(gamma), nose_radius, heating);
  }

  void operator()(const State& x, State& dx, double u) const {
    const double z = x[0], gamma = x[1];
    const double c = std::cos(gamma), s = std::sin(gamma);
    const double uw = u + w_bar;
    dx[0] = z / u + sbr * s;                                                              // (5.12)
    dx[1] = -lift_to_drag * c * c / u + (1.0 - uw * uw) / (u * u) * c * c * c / (sbr * z);  // (5.13), (5.31)
    dx[2] = -c / (sqrt_beta_g * u * z);                                                   // (5.17)
    dx[3] = -c / (sbr * z);                                                               // (5.18)
    dx[4] = heat_flux(u, z, gamma) * dx[2];                                               // (5.23) / (k2 S)
  }

  double altitude(double u, double z) const { return std::log(rho0 / density(u, z)) / beta; }  // (5.16)
  double dynamic_pressure(double u, double z, double gamma) const {                           // (5.20)
    const double c = std::cos(gamma);
    return g / (2.0 * B) * sbr * u * z / (c * c);
  }
  double deceleration(double u, double z, double gamma) const {  // (5.19)
    return g * sbr * u * z / std::cos(gamma);
  }
};

// The dense output of the current and the previous step, so that a maximum bracketed by three
// step ends can be refined on the interpolant.
struct Window {
  Stepper now, before;
  bool has_before = false;
  double lo() const { return has_before ? std::min(now.current_time(), before.current_time()) : now.current_time(); }
  State at(double u) const {
    State x;
    if (u <= now.previous_time() || !has_before)
      now.calc_state(u, x);
    else
      before.calc_state(u, x);
    return x;
  }
};

}  // namespace

double ChapmanConstants::circular_speed_m_s() const { return std::sqrt(gravity_m_s2() * radius_m); }
double ChapmanConstants::sqrt_beta_r() const { return std::sqrt(beta_per_m * radius_m); }

double ChapmanResult::range_report_m() const {
  return form == ChapmanForm::original ? range_inertial_m : range_earth_m;
}

std::ostream& operator<<(std::ostream& os, const ChapmanSample& s) {
  return os << "ChapmanSample{u " << s.u_bar << ", z " << s.z << ", gamma " << s.gamma_rad << " rad, H "
            << s.altitude_m << " m, t " << s.time_s << " s, q " << s.dynamic_pressure_Pa << " Pa}";
}

void ChapmanInput::validate() const {
  auto bad = [](const char* field, const std::string& what, double v) {
    throw InputError(field, what + ", got " + rounded_text(v));
  };
  if (!(std::isfinite(lift_to_drag) && std::abs(lift_to_drag) <= 2.0))
    bad("ld", "L/D must lie in [-2, 2] (a capsule has |L/D| < 0.5)", lift_to_drag);
  if (!(std::isfinite(ballistic_coefficient_m2_kg) && ballistic_coefficient_m2_kg > 1e-5 &&
        ballistic_coefficient_m2_kg < 1.0))
    bad("ballistic_coefficient", "B = C_D S / (2m) must lie in (1e-5, 1) m^2/kg (Gemini: 1.46e-3)",
        ballistic_coefficient_m2_kg);
  if (!(std::isfinite(u_bar_i) && u_bar_i > 0.1 && u_bar_i < 1.5))
    bad("u_bar", "the initial u-bar must lie in (0.1, 1.5)", u_bar_i);
  if (!(std::isfinite(gamma_i_rad) && gamma_i_rad < 0 && gamma_i_rad > -30.0 * kDeg))
    bad("gamma_deg", "the initial path angle must lie in (-30, 0) deg (Chapman's equations are for shallow entries)",
        gamma_i_rad / kDeg);
  if (!(std::isfinite(end_altitude_m) && end_altitude_m >= 0))
    bad("end_altitude_km", "the end altitude must be zero or positive", end_altitude_m / 1e3);
  if (!(std::isfinite(entry_altitude_m) && entry_altitude_m > end_altitude_m && entry_altitude_m <= 200e3))
    bad("entry_altitude_km", "the entry altitude must lie above the end altitude and at most 200 km",
        entry_altitude_m / 1e3);
  if (!(std::isfinite(nose_radius_m) && nose_radius_m > 0)) bad("nose_radius_m", "must be positive", nose_radius_m);
  if (!(std::isfinite(emissivity) && emissivity > 0 && emissivity <= 1))
    bad("emissivity", "must lie in (0, 1]", emissivity);
  if (!(std::isfinite(r_tilde_m) && r_tilde_m > 0)) bad("junction", "r-tilde_m must be positive", r_tilde_m);
  if (!(std::isfinite(u_offset) && u_offset > 0 && u_offset < 0.5 * u_bar_i))
    bad("junction", "the u offset must be positive and small", u_offset);
  if (!(relative_tolerance > 0 && relative_tolerance < 1e-3)) throw InputError("tolerance: must lie in (0, 1e-3), got " + rounded_text(relative_tolerance));
  if (!(output_step_u > 0)) throw InputError("output step: must be positive, got " + rounded_text(output_step_u));
}

ChapmanResult solve_chapman(const ChapmanInput& in) {
  in.validate();
  const ChapmanConstants& k = in.constants;
  System sys{};
  sys.lift_to_drag = in.lift_to_drag;
  sys.B = in.ballistic_coefficient_m2_kg;
  sys.sbr = k.sqrt_beta_r();
  sys.g = k.gravity_m_s2();
  sys.sqrt_beta_g = std::sqrt(k.beta_per_m * sys.g);
  sys.sqrt_r_over_beta = std::sqrt(k.radius_m / k.beta_per_m);
  sys.gr_sqrt = k.circular_speed_m_s();
  sys.beta = k.beta_per_m;
  sys.rho0 = k.rho0_kg_m3;
  sys.mu = k.viscosity_Pa_s;
  sys.nose_radius = in.nose_radius_m;
  sys.emissivity = in.emissivity;
  sys.heating = in.heating;
  // (5.32): w-bar = omega r cos(i) / sqrt(g r)
  sys.w_bar = in.form == ChapmanForm::rotating
                  ? k.planet.omega_rad_s * k.radius_m * std::cos(in.inclination_rad) / sys.gr_sqrt
                  : 0.0;

  ChapmanResult res;
  res.form = in.form;
  res.w_bar = sys.w_bar;
  const double rho_i = k.rho0_kg_m3 * std::exp(-k.beta_per_m * in.entry_altitude_m);
  res.z_i = sys.B * sys.sqrt_r_over_beta * rho_i * in.u_bar_i;

  const double rE = k.planet.radius_m;
  const double omega_ci = k.planet.omega_rad_s * std::cos(in.inclination_rad);  // rad/s of the ground track

  const double u_m_offset = in.u_bar_i - in.u_offset;
  auto r_tilde = [&](double u, const State& x) { return -u * std::sin(x[1]) / (sys.sbr * x[0]); };  // (5.28)

  // Junction bookkeeping: Chapman's own time and angle there, and the Kepler arc's.
  bool junction_found = false;
  double u_m = 0.0;
  State x_m{};
  double t_arc_m = 0.0, th_arc_m = 0.0;

  // A sample at u from the state; `after_junction` selects the time and range definition.
  auto sample = [&](double u, const State& x) {
    ChapmanSample s;
    s.u_bar = u;
    s.z = x[0];
    s.gamma_rad = x[1];
    s.altitude_m = sys.altitude(u, x[0]);
    const double rho = sys.density(u, x[0]);
    s.speed_m_s = u * sys.gr_sqrt / std::cos(x[1]);
    s.deceleration_m_s2 = sys.deceleration(u, x[0], x[1]);
    s.dynamic_pressure_Pa = sys.dynamic_pressure(u, x[0], x[1]);
    s.reynolds_per_m = rho * s.speed_m_s / sys.mu;
    s.heat_flux_W_m2 = sys.heat_flux(u, x[0], x[1]);
    s.wall_temperature_K = radiative_equilibrium_temperature_K(s.heat_flux_W_m2, in.emissivity);
    s.heat_load_J_m2 = x[4];
    // Chapman's own angle is inertial in the original form and relative in the rotating one.
    auto chapman_ranges = [&](double dt, double dth, double& inertial, double& earth) {
      if (in.form == ChapmanForm::original) {
        inertial = dth;
        earth = dth - omega_ci * dt;
      } else {
        earth = dth;
        inertial = dth + omega_ci * dt;
      }
    };
    double th_i = 0.0, th_e = 0.0;
    if (!junction_found || u >= u_m) {
      std::optional<KeplerPoint> p;
      if (in.upper_arc) p = in.upper_arc->at_altitude(std::min(s.altitude_m, in.entry_altitude_m));
      if (p) {
        s.time_s = p->time_s;
        th_i = p->range_angle_rad;
        th_e = th_i - omega_ci * p->time_s;
      } else {
        s.time_s = x[2];
        chapman_ranges(x[2], x[3], th_i, th_e);
      }
    } else {
      const double dt = x[2] - x_m[2];
      double di = 0, de = 0;
      chapman_ranges(dt, x[3] - x_m[3], di, de);
      s.time_s = t_arc_m + dt;
      th_i = th_arc_m + di;
      th_e = th_arc_m - omega_ci * t_arc_m + de;
    }
    s.range_inertial_m = rE * th_i;
    s.range_earth_m = rE * th_e;
    return s;
  };

  auto set_junction = [&](double u, const State& x) {
    u_m = u;
    x_m = x;
    const ChapmanSample s = sample(u, x);  // before junction_found: the upper definition
    t_arc_m = s.time_s;
    th_arc_m = s.range_inertial_m / rE;
    junction_found = true;
    res.junction = sample(u, x);
    res.r_tilde_at_junction = r_tilde(u, x);
  };

  State x0{res.z_i, in.gamma_i_rad, 0.0, 0.0, 0.0};
  // The report's t_90-15 and R_90-15 start at 90 km even when the entry starts higher.
  const double start_altitude = std::min(in.report_start_altitude_m, in.entry_altitude_m);
  Window w;
  w.now = odeint::make_dense_output(1e-14, in.relative_tolerance, odeint::runge_kutta_dopri5<State>());
  w.now.initialize(x0, in.u_bar_i, -1e-5);
  res.history.push_back(sample(in.u_bar_i, x0));
  bool start_found = start_altitude >= in.entry_altitude_m;
  if (start_found) res.start = res.history.front();

  // Maximum tracking: values at the last two step ends.
  // The largest local maximum: a lifting solution oscillates (phugoid), so the first peak of q is
  // not the highest one (L/D 0.25 has an early small peak near 63 km).
  struct Track {
    double f_prev2 = -1, f_prev = -1;
    double best = -1;
    bool found = false;
  } tq, ta, th;
  auto f_q = [&](double u, const State& x) { return sys.dynamic_pressure(u, x[0], x[1]); };
  auto f_a = [&](double u, const State& x) { return sys.deceleration(u, x[0], x[1]); };
  auto f_h = [&](double u, const State& x) { return sys.heat_flux(u, x[0], x[1]); };
  auto refine_max = [&](auto f, double a, double b) {
    auto neg = [&](double u) { return -f(u, w.at(u)); };
    const auto r = boost::math::tools::brent_find_minima(neg, a, b, 40);
    return r.first;
  };

  double next_output = in.u_bar_i - in.output_step_u;
  const double r_tilde_i = r_tilde(in.u_bar_i, x0);
  if (in.junction == JunctionRule::r_tilde && r_tilde_i <= in.r_tilde_m) set_junction(in.u_bar_i, x0);
  if (!(f_q(in.u_bar_i, x0) > 0)) throw InputError("Chapman: the initial state has no dynamic pressure");

  for (std::uint64_t steps = 0;; ++steps) {
    if (steps > 2000000)
      throw InputError("Chapman: no end altitude after 2e6 steps (the solution stalls; check --u-bar and --gamma-deg)");
    w.before = w.now;
    w.has_before = steps > 0;
    // Plain names, not a structured binding: the lambdas below capture them (clang 14 cannot).
    const std::pair<double, double> step = w.now.do_step(sys);
    const double u_old = step.first, u_new = step.second;
    State x_new;
    w.now.calc_state(u_new, x_new);
    if (!(u_new > 0) || !std::isfinite(x_new[0]) || x_new[0] <= 0)
      throw InputError("Chapman: the solution leaves its domain (u-bar or z reach zero) before the end altitude");
    const double H_new = sys.altitude(u_new, x_new[0]);
    if (H_new > in.entry_altitude_m + 20e3)
      throw InputError("ld", "the Chapman solution skips out of the atmosphere (altitude " + rounded_text(H_new / 1e3) +
                       " km above the entry altitude); Chapman's equations do not describe a skip");

    // The junction, before any sample below it is formed.
    if (!junction_found) {
      if (in.junction == JunctionRule::u_offset && u_new <= u_m_offset) {
        set_junction(u_m_offset, w.at(u_m_offset));
      } else if (in.junction == JunctionRule::r_tilde && r_tilde(u_new, x_new) <= in.r_tilde_m) {
        auto f = [&](double u) { return r_tilde(u, w.at(u)) - in.r_tilde_m; };
        std::uintmax_t it = 100;
        const auto br = boost::math::tools::toms748_solve(f, u_new, u_old, boost::math::tools::eps_tolerance<double>(45), it);
        const double u = 0.5 * (br.first + br.second);
        set_junction(u, w.at(u));
      }
    }

    // The u where the solution crosses altitude H within this step (H(u) falls with u).
    auto crossing = [&](double H) {
      auto g = [&](double u) {
        State x;
        w.now.calc_state(u, x);
        return sys.altitude(u, x[0]) - H;
      };
      std::uintmax_t it = 100;
      const auto br = boost::math::tools::toms748_solve(g, u_new, u_old, boost::math::tools::eps_tolerance<double>(45), it);
      return 0.5 * (br.first + br.second);
    };
    if (!start_found && H_new <= start_altitude) {
      const double u = crossing(start_altitude);
      res.start = sample(u, w.at(u));
      start_found = true;
    }
    const bool ends = H_new <= in.end_altitude_m;
    const double u_end = ends ? crossing(in.end_altitude_m) : u_new;

    while (next_output > u_end && next_output <= u_old) {
      res.history.push_back(sample(next_output, w.at(next_output)));
      next_output -= in.output_step_u;
    }

    // Maxima: a step-end value below its predecessor after a rise brackets the maximum between
    // the last three step ends (both dense outputs cover that interval).
    auto track = [&](Track& t, auto f, ChapmanSample& out) {
      const double fn = f(u_new, x_new);
      if (t.f_prev >= 0 && fn < t.f_prev && t.f_prev >= t.f_prev2 && t.f_prev > t.best) {
        const double u = refine_max(f, u_new, w.has_before ? w.before.previous_time() : u_old);
        const State xu = w.at(u);
        const double fu = f(u, xu);
        if (fu > t.best) {
          out = sample(u, xu);
          t.best = fu;
          t.found = true;
        }
      }
      t.f_prev2 = t.f_prev;
      t.f_prev = fn;
    };
    track(tq, f_q, res.max_q);
    track(ta, f_a, res.max_deceleration);
    track(th, f_h, res.max_heat_flux);

    if (ends) {
      State x_end;
      w.now.calc_state(u_end, x_end);
      if (!junction_found) set_junction(u_end, x_end);
      res.end = sample(u_end, x_end);
      res.history.push_back(res.end);
      // A maximum not yet passed lies at the end (a rise to the end altitude).
      if (!tq.found || f_q(u_end, x_end) > tq.best) res.max_q = res.end;
      if (!ta.found || f_a(u_end, x_end) > ta.best) res.max_deceleration = res.end;
      if (!th.found || f_h(u_end, x_end) > th.best) res.max_heat_flux = res.end;
      break;
    }
  }
  res.time_s = res.end.time_s - res.start.time_s;
  res.range_inertial_m = res.end.range_inertial_m - res.start.range_inertial_m;
  res.range_earth_m = res.end.range_earth_m - res.start.range_earth_m;
  res.heat_load_J_m2 = res.end.heat_load_J_m2 - res.start.heat_load_J_m2;
  return res;
}

ChapmanInitialValues chapman_initial_values(const KeplerArc& arc, double entry_altitude_m, ChapmanForm form,
                                            double inclination_rad) {
  const auto p = arc.at_altitude(entry_altitude_m);
  if (!p)
    throw InputError("entry_altitude_km", "the coast arc does not pass " + rounded_text(entry_altitude_m / 1e3) +
                     " km on its way down");
  const double r = arc.planet().radius_m + entry_altitude_m;
  const double vc = std::sqrt(arc.planet().mu_m3_s2 / r);
  if (form == ChapmanForm::original) return {p->speed_m_s / vc, p->flight_path_rad};
  const RelativeVelocity rel = relative_velocity(r, p->speed_m_s, p->flight_path_rad, inclination_rad, arc.planet());
  return {rel.speed_m_s / vc, rel.flight_path_rad};
}

KeplerArc arc_through_entry_point(double entry_altitude_m, double u_bar, double gamma_rad, ChapmanForm form,
                                  double inclination_rad, const Planet& planet) {
  const double r = planet.radius_m + entry_altitude_m;
  const double v = u_bar * std::sqrt(planet.mu_m3_s2 / r);
  if (form == ChapmanForm::original) return KeplerArc(r, v, gamma_rad, planet);
  const double w = planet.omega_rad_s * r * std::cos(inclination_rad);
  const double v_r = v * std::sin(gamma_rad), v_t = v * std::cos(gamma_rad) + w;
  return KeplerArc(r, std::hypot(v_r, v_t), std::atan2(v_r, v_t), planet);
}

}  // namespace capsule::dynamics
