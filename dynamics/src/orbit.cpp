#include "capsule/dynamics/orbit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "capsule/common/error.hpp"

namespace capsule::dynamics {
namespace {

ReferenceOrbit make_orbit(double a_m, double e, const Planet& planet) {
  ReferenceOrbit o;
  o.semi_major_axis_m = a_m;
  o.eccentricity = e;
  o.mean_motion_rad_s = std::sqrt(planet.mu_m3_s2 / (a_m * a_m * a_m));
  o.height_m = a_m - planet.radius_m;
  o.circular_speed_m_s = std::sqrt(planet.mu_m3_s2 / a_m);
  o.planet = planet;
  return o;
}

double wrap_two_pi(double a) {
  const double two_pi = 2.0 * kPi;
  a = std::fmod(a, two_pi);
  return a < 0 ? a + two_pi : a;
}

}  // namespace

ReferenceOrbit circular_orbit(double height_m, const Planet& planet) {
  if (!(std::isfinite(height_m) && height_m > 0 && height_m < 1e8))
    throw InputError("altitude_km", "the orbit height must be above the ground and finite, got " +
                     rounded_text(height_m / 1e3) + " km");
  return make_orbit(planet.radius_m + height_m, 0.0, planet);
}

ReferenceOrbit orbit_from_apsides(double apogee_height_m, double perigee_height_m, const Planet& planet) {
  if (!(std::isfinite(perigee_height_m) && perigee_height_m > 0))
    throw InputError("perigee_km", "the perigee height must be above the ground, got " + rounded_text(perigee_height_m / 1e3) +
                     " km");
  if (!(std::isfinite(apogee_height_m) && apogee_height_m >= perigee_height_m && apogee_height_m < 1e8))
    throw InputError("apogee_km", "the apogee height must be finite and at least the perigee height, got " +
                     rounded_text(apogee_height_m / 1e3) + " km");
  const double a = planet.radius_m + 0.5 * (apogee_height_m + perigee_height_m);
  return make_orbit(a, (apogee_height_m - perigee_height_m) / (2.0 * a), planet);
}

void validate(const RetroBurn& burn) {
  if (!(std::isfinite(burn.dv_m_s) && burn.dv_m_s > 0))
    throw InputError("dv_mps", "the retro increment must be a positive speed, got " + rounded_text(burn.dv_m_s) + " m/s");
  if (!(std::isfinite(burn.phi_rad) && std::abs(burn.phi_rad) < 0.5 * kPi))
    throw InputError("phi_deg", "the burn angle below the retrograde direction must lie in (-90, 90) deg, got " +
                     rounded_text(burn.phi_rad / kDeg));
}

double euler_hill_k(const ReferenceOrbit& orbit, double dv_m_s) {
  return orbit.mean_motion_rad_s * orbit.height_m / dv_m_s;
}

double minimum_deorbit_dv_m_s(const ReferenceOrbit& orbit) {
  return 0.25 * orbit.mean_motion_rad_s * orbit.height_m;
}

std::optional<double> optimal_phi_rad(const ReferenceOrbit& orbit, double dv_m_s) {
  const double k = euler_hill_k(orbit, dv_m_s);
  const double inv_k = 1.0 / k;  // dV / (n H)
  if (inv_k < 0.25) return std::nullopt;  // (3.11)
  // (3.10), written as 2(3)/(3 (1/k + sqrt(1/k^2 + 3))) = 2/(1/k + sqrt(...)) to avoid the
  // difference of nearly equal terms when dV >> n H.
  const double c = 2.0 / (inv_k + std::sqrt(inv_k * inv_k + 3.0));
  return std::acos(std::min(1.0, c));
}

std::optional<double> phi_limit_rad(const ReferenceOrbit& orbit, double dv_m_s) {
  const double k = euler_hill_k(orbit, dv_m_s);
  const double c = 2.0 * k - std::sqrt(3.0 * k * k + 1.0);
  if (c > 1.0) return std::nullopt;  // even phi = 0 does not reach the ground
  return std::acos(std::max(-1.0, c));
}

Eigen::Vector2d euler_hill_position_m(const ReferenceOrbit& orbit, const RetroBurn& burn, double t_s) {
  const double n = orbit.mean_motion_rad_s;
  const double nt = n * t_s;
  const double s = std::sin(nt), c = std::cos(nt);
  const double sp = std::sin(burn.phi_rad), cp = std::cos(burn.phi_rad);
  const double f = burn.dv_m_s / n;
  // (3.2) with s_nt = sin nt, c_nt = cos nt ([OCR] 1).
  return {f * (-s * sp - 2.0 * (1.0 - c) * cp), 2.0 * f * ((1.0 - c) * sp - (2.0 * s - 1.5 * nt) * cp)};
}

EulerHillArrival euler_hill_arrival(const ReferenceOrbit& orbit, const RetroBurn& burn) {
  validate(burn);
  EulerHillArrival a;
  const double n = orbit.mean_motion_rad_s;
  a.k = euler_hill_k(orbit, burn.dv_m_s);
  const double sp = std::sin(burn.phi_rad), cp = std::cos(burn.phi_rad);
  // (3.4): (4 c_phi - k) p^2 + 2 s_phi p - k = 0, p = tan(nT/2). Both roots in the forms that do
  // not divide by 4 c_phi - k (zero at one phi): p1 = k / (s_phi + sqrt(D)) (the report's "+"),
  // p2 = k / (s_phi - sqrt(D)). A negative p is an arrival after half a revolution,
  // nT = 2 (atan p + pi): for an upward burn (phi < 0) with 4 c_phi < k both roots are negative.
  // The first arrival is the smallest nT in (0, 2 pi).
  const double disc = sp * sp + a.k * (4.0 * cp - a.k);
  if (disc < 0) return a;  // the ground is not reached
  const double r = std::sqrt(disc);
  double best = std::numeric_limits<double>::infinity();
  for (double denom : {sp + r, sp - r}) {
    if (denom == 0.0) continue;
    const double p = a.k / denom;
    const double nT = p >= 0 ? 2.0 * std::atan(p) : 2.0 * (std::atan(p) + kPi);
    if (nT > 0 && nT < best) best = nT;
  }
  if (!(best < 2 * kPi)) return a;
  a.reaches_ground = true;
  a.nT_rad = best;  // (3.5)
  a.T_s = a.nT_rad / n;
  a.y_T_m = euler_hill_position_m(orbit, burn, a.T_s).y();
  a.range_m = a.nT_rad * orbit.planet.radius_m + a.y_T_m;  // (3.6)
  const double s = std::sin(a.nT_rad), c = std::cos(a.nT_rad);
  a.dnT_d_eps_rad = -a.k / (c * sp + 2.0 * s * cp);  // (3.12)
  a.dT_d_eps_s = a.dnT_d_eps_rad / n;
  a.dRange_d_eps_m = a.dnT_d_eps_rad * orbit.planet.radius_m;  // (3.13)
  return a;
}

double euler_hill_y_T_at_optimum_m(const ReferenceOrbit& orbit, const RetroBurn& burn, double T_s) {
  return 3.0 * (T_s * burn.dv_m_s - orbit.height_m * std::sin(burn.phi_rad)) * std::cos(burn.phi_rad);  // (3.7)
}

std::ostream& operator<<(std::ostream& os, const EulerHillArrival& a) {
  return os << "EulerHillArrival{reaches_ground " << a.reaches_ground << ", k " << a.k << ", nT " << a.nT_rad
            << " rad, T " << a.T_s << " s, y_T " << a.y_T_m << " m, R_a " << a.range_m << " m}";
}

// ---------------------------------------------------------------------------------------------
// Kepler

KeplerArc::KeplerArc(double radius_m, double speed_m_s, double flight_path_rad, const Planet& planet)
    : planet_(planet) {
  if (!(std::isfinite(radius_m) && radius_m > 0 && std::isfinite(speed_m_s) && speed_m_s > 0 &&
        std::isfinite(flight_path_rad) && std::abs(flight_path_rad) < 0.5 * kPi))
    throw InputError("Kepler arc: the state (r " + rounded_text(radius_m) + " m, V " + rounded_text(speed_m_s) + " m/s, gamma " +
                     rounded_text(flight_path_rad) + " rad) is not a finite state with horizontal speed");
  const double mu = planet.mu_m3_s2;
  K1_ = 0.5 * speed_m_s * speed_m_s - mu / radius_m;      // (4.3)
  K2_ = radius_m * speed_m_s * std::cos(flight_path_rad);  // (4.4)
  if (!(K1_ < 0))
    throw InputError("Kepler arc: the state is not bound (V " + rounded_text(speed_m_s) + " m/s at r " + rounded_text(radius_m) +
                     " m is at or above escape speed)");
  p_ = K2_ * K2_ / mu;
  // Stable eccentricity (docs/tr651.md, item 10: (4.7) cancels): the radial and horizontal
  // components of the eccentricity vector.
  const double ec = p_ / radius_m - 1.0;
  const double es = std::tan(flight_path_rad) * p_ / radius_m;
  e_ = std::hypot(ec, es);
  // True anomaly: r = p / (1 + e cos th) and v_r = sqrt(mu/p) e sin th, so sign(sin th) = sign(gamma).
  const double th = wrap_two_pi(std::atan2(es, ec));
  start_ = point_at_anomaly(th);
  start_.time_s = 0.0;
  start_.range_angle_rad = 0.0;
  start_.range_m = 0.0;
}

double KeplerArc::mean_motion_rad_s() const {
  const double a = semi_major_axis_m();
  return std::sqrt(planet_.mu_m3_s2 / (a * a * a));
}

double apogee_radius_cancelling_m(double K1_m2_s2, double K2_m2_s, double mu_m3_s2) {
  return (-mu_m3_s2 - std::sqrt(mu_m3_s2 * mu_m3_s2 + 2.0 * K1_m2_s2 * K2_m2_s * K2_m2_s)) / (2.0 * K1_m2_s2);  // (4.7)
}

KeplerPoint KeplerArc::point_at_anomaly(double th) const {
  const double mu = planet_.mu_m3_s2;
  KeplerPoint pt;
  pt.true_anomaly_rad = th;
  pt.radius_m = p_ / (1.0 + e_ * std::cos(th));
  const double h_over_p = std::sqrt(mu / p_);
  const double v_r = h_over_p * e_ * std::sin(th);
  const double v_t = h_over_p * (1.0 + e_ * std::cos(th));
  pt.speed_m_s = std::hypot(v_r, v_t);
  pt.flight_path_rad = std::atan2(v_r, v_t);  // well conditioned, unlike acos(K2 / (r V)) of (4.6)
  // (4.10) as a two-argument arctangent, which keeps E in the quadrant of th.
  pt.eccentric_anomaly_rad =
      wrap_two_pi(2.0 * std::atan2(std::sqrt(1.0 - e_) * std::sin(0.5 * th), std::sqrt(1.0 + e_) * std::cos(0.5 * th)));
  pt.time_since_periapsis_s =
      (pt.eccentric_anomaly_rad - e_ * std::sin(pt.eccentric_anomaly_rad)) / mean_motion_rad_s();  // (4.11)
  return pt;
}

std::optional<KeplerPoint> KeplerArc::at_radius(double radius_m) const {
  if (!(std::isfinite(radius_m) && radius_m > 0)) return std::nullopt;
  const double rp = perigee_radius_m(), ra = apogee_radius_m();
  if (radius_m < rp || radius_m > ra) return std::nullopt;
  const double th0 = start_.true_anomaly_rad;
  // Descending half: th in [pi, 2 pi), (4.9).
  const double c = std::clamp((p_ - radius_m) / (radius_m * e_), -1.0, 1.0);
  double th = 2.0 * kPi - std::acos(c);
  // A descending start reaches only the radii below it before the perigee; an ascending start
  // (th0 < pi) meets every descending point of this revolution. 1e-12 rad admits the start itself.
  if (th0 >= kPi && th < th0 - 1e-12) return std::nullopt;
  if (th0 >= kPi) th = std::max(th, th0);
  KeplerPoint pt = point_at_anomaly(th);
  pt.radius_m = radius_m;
  pt.time_s = pt.time_since_periapsis_s - start_.time_since_periapsis_s;
  pt.range_angle_rad = th - th0;
  pt.range_m = planet_.radius_m * pt.range_angle_rad;  // (4.12)
  return pt;
}

KeplerArc kepler_after_burn(const ReferenceOrbit& orbit, const RetroBurn& burn) {
  validate(burn);
  const double vc = orbit.circular_speed_m_s;
  const double vx = -burn.dv_m_s * std::sin(burn.phi_rad);       // (4.2)
  const double vy = vc - burn.dv_m_s * std::cos(burn.phi_rad);   // (4.1)
  if (!(vy > 0))
    throw InputError("dv_mps", "a retro increment of " + rounded_text(burn.dv_m_s) +
                     " m/s stops or reverses the along-track motion; the Kepler coast needs dV < V_c");
  return KeplerArc(orbit.semi_major_axis_m, std::hypot(vx, vy), std::atan2(vx, vy), orbit.planet);
}

RelativeVelocity relative_velocity(double radius_m, double speed_m_s, double flight_path_rad, double inclination_rad,
                                   const Planet& planet) {
  RelativeVelocity r;
  r.air_speed_m_s = planet.omega_rad_s * radius_m * std::cos(inclination_rad);  // (4.14), first term
  const double v_r = speed_m_s * std::sin(flight_path_rad);
  const double v_t = speed_m_s * std::cos(flight_path_rad) - r.air_speed_m_s;
  r.speed_m_s = std::hypot(v_r, v_t);
  r.flight_path_rad = std::atan2(v_r, v_t);
  r.speed_report_m_s = speed_m_s - r.air_speed_m_s;                // (4.15)
  r.flight_path_report_rad = std::asin(v_r / r.speed_report_m_s);  // (4.15)
  return r;
}

// ---------------------------------------------------------------------------------------------
// Two burns (sec. 4.1b)

TwoBurnResult two_burn(const TwoBurnInput& in, const Planet& planet) {
  auto positive = [](double v, const char* field) {
    if (!(std::isfinite(v) && v > 0)) throw InputError(field, "must be positive, got " + rounded_text(v));
  };
  positive(in.height_m, "altitude_km");
  positive(in.total_impulse_Ns, "impulse_Ns");
  positive(in.capsule_mass_kg, "mass_kg");
  positive(in.single_burn_dv_m_s, "dv_mps");
  if (!(std::isfinite(in.propellant_kg) && in.propellant_kg >= 0))
    throw InputError("propellant_kg", "must be zero or positive, got " + rounded_text(in.propellant_kg));
  TwoBurnResult r;
  const double mu = planet.mu_m3_s2;
  r.retro_pack_mass_kg = in.total_impulse_Ns / in.single_burn_dv_m_s - in.capsule_mass_kg;
  if (!(r.retro_pack_mass_kg > 0.5 * in.propellant_kg))
    throw InputError("impulse_Ns", "the impulse over --dv-mps gives a retro pack of " + rounded_text(r.retro_pack_mass_kg) +
                     " kg, less than the propellant burnt in burn 1");
  const double m1 = in.capsule_mass_kg + r.retro_pack_mass_kg;
  r.dv1_m_s = 0.5 * in.total_impulse_Ns / m1;
  r.dv2_m_s = 0.5 * in.total_impulse_Ns / (m1 - 0.5 * in.propellant_kg);

  const ReferenceOrbit orbit = circular_orbit(in.height_m, planet);
  const double ra = orbit.semi_major_axis_m;
  const double va = orbit.circular_speed_m_s - r.dv1_m_s;  // retrograde: the burn point is the apogee
  const double p = (ra * va) * (ra * va) / mu;
  r.eccentricity = 1.0 - p / ra;
  const double rp = p / (1.0 + r.eccentricity);
  r.perigee_height_m = rp - planet.radius_m;
  if (!(r.perigee_height_m > 0)) throw InputError("two-burn: burn 1 alone already brings the perigee below the ground");
  r.perigee_speed_m_s = ra / rp * va;
  const double vpc = std::sqrt(mu / rp);
  r.dv2a_m_s = r.perigee_speed_m_s - vpc;
  r.dv2_left_m_s = r.dv2_m_s - r.dv2a_m_s;
  r.dv_min_m_s = 0.25 * std::sqrt(mu / (rp * rp * rp)) * r.perigee_height_m;  // [SLIP 16]: n = sqrt(mu/r^3)
  r.reaches_ground = r.dv2_left_m_s >= r.dv_min_m_s;

  // The burn at the perigee height that would put the capsule on the single-burn arc there.
  const KeplerArc arc = kepler_after_burn(orbit, RetroBurn{in.single_burn_dv_m_s, in.single_burn_phi_rad});
  const auto on_arc = arc.at_radius(rp);
  if (on_arc) {
    const double dv_sin = -on_arc->speed_m_s * std::sin(on_arc->flight_path_rad);
    const double dv_cos = vpc - on_arc->speed_m_s * std::cos(on_arc->flight_path_rad);  // may be < 0: forward
    r.dv2b_m_s = std::hypot(dv_sin, dv_cos);
    r.phi2_rad = std::atan2(dv_sin, dv_cos);
  } else {
    r.dv2b_m_s = std::numeric_limits<double>::quiet_NaN();
    r.phi2_rad = std::numeric_limits<double>::quiet_NaN();
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// J2 by the Euler-Hill equations (sec. 4.2)

std::ostream& operator<<(std::ostream& os, const HillState& s) {
  return os << "HillState{x " << s.x_m << " m, y " << s.y_m << " m, v_x " << s.vx_m_s << " m/s, v_y " << s.vy_m_s
            << " m/s}";
}

HillState j2_forced_perturbation(double a_m, double n_rad_s, double inclination_rad, double theta_rad,
                                 const Planet& planet) {
  const double q = planet.radius_m / a_m;
  const double K = planet.j2 * a_m * q * q;
  const double si2 = std::sin(inclination_rad) * std::sin(inclination_rad);
  const double s2 = std::sin(2.0 * theta_rad), c2 = std::cos(2.0 * theta_rad);
  HillState h;  // (4.16); y with 1/8 ([OCR] 18), velocities inertial
  h.x_m = 0.5 * K * (1.0 - 1.5 * si2 + 0.5 * si2 * c2);
  h.y_m = 0.125 * K * si2 * s2;
  h.vx_m_s = -0.625 * n_rad_s * K * si2 * s2;
  h.vy_m_s = 0.5 * n_rad_s * K * (1.0 - 1.5 * si2 + si2 * c2);
  return h;
}

Eigen::Matrix4d cw_transition_inertial(double n, double t) {
  const double nt = n * t, s = std::sin(nt), c = std::cos(nt);
  Eigen::Matrix4d m;  // (4.17)
  m << 2.0 - c, s, s / n, 2.0 * (1.0 - c) / n,                  //
      2.0 * s - 3.0 * nt, -1.0 + 2.0 * c, -2.0 * (1.0 - c) / n, 4.0 * s / n - 3.0 * t,  //
      -n * s + 3.0 * n * n * t, n - n * c, 2.0 - c, -2.0 * s + 3.0 * nt,                //
      n * c - n, -n * s, -s, 2.0 * c - 1.0;
  return m;
}

HillState contact_orbit_deviation(double a_m, double n_rad_s, double inclination_rad, double theta0_rad, double t_s,
                                  const Planet& planet) {
  const Eigen::Vector4d x0 = -j2_forced_perturbation(a_m, n_rad_s, inclination_rad, theta0_rad, planet).vector();
  const Eigen::Vector4d x = cw_transition_inertial(n_rad_s, t_s) * x0;
  return {x[0], x[1], x[2], x[3]};
}

CorrectedInitialState j2_corrected_initial_state(const KeplerArc& arc, double inclination_rad, double theta0_rad) {
  CorrectedInitialState s;
  s.correction = j2_forced_perturbation(arc.semi_major_axis_m(), arc.mean_motion_rad_s(), inclination_rad, theta0_rad,
                                        arc.planet());
  const KeplerPoint& p0 = arc.start();
  s.radius_m = p0.radius_m + s.correction.x_m;
  s.radial_speed_m_s = p0.speed_m_s * std::sin(p0.flight_path_rad) + s.correction.vx_m_s;
  s.along_track_speed_m_s = p0.speed_m_s * std::cos(p0.flight_path_rad) + s.correction.vy_m_s;
  return s;
}

}  // namespace capsule::dynamics
