// Quasi-steady pitch-rate derivatives of the panel model (rate_derivatives.hpp) against
// closed forms (sphere, spherical cap, flat disc) with the error falling at a measured
// order, against central differences of the pitching body's coefficients (Gemini, and a
// shadowed stepped Gemini), and the conversion to NASA's convention; and the error of the
// fixed shadow mask, against the shadow recomputed at the rate (evaluate_pitching_moving_shadow)
// and the stepped Gemini's rim-shadow boundary term in closed form.
//
// One identity serves the curved bodies: on a sphere of centre O, rotation about O moves no
// surface point along its normal (n . (omega x (r - O)) = 0), so pitching at q about P is,
// panel by panel, the sphere translating with its centre's velocity: the stream
//   u / V = v_hat + q_hat g,   g = (y_B x l) / c,   l = O - P,
// and Cp = Cp_max (n . u)^2 / V^2 = |u/V|^2 Cp(u_hat). Hence CF(q_hat) = |u/V|^2 CF(alpha(u)),
// and at beta = 0 (g lies in the x-z plane spanned by v_hat and z_W = d v_hat / d alpha)
//   dCF/dq_hat = 2 (v_hat . g) CF + (z_W . g) dCF/dalpha,
// with every force through O: C_m_q = (l_z dCF_x - l_x dCF_z) / c.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "capsule/common/angles.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/rate_derivatives.hpp"
#include "capsule/aero/reference/newtonian.hpp"
#include "capsule/common/error.hpp"
#include "capsule/geometry/shapes.hpp"
#include "../reference/dynamic_references.hpp"

using capsule::kPi;
using capsule::kDeg;
using namespace capsule;
using namespace capsule::aero;

namespace {

AeroCase newtonian_case(const Reference& ref) {
  AeroCase c;
  c.flow.cp_max_law = CpMaxLaw::newtonian;
  c.ref = ref;
  return c;
}

const RateCoefficients& part(const RateDerivatives& d, geometry::Part p) { return *d.parts[part_index(p)]; }

// Observed order of convergence from errors at h and h/2.
double order(double e1, double e2) { return std::log2(e1 / e2); }

// Faceting error of a panel sum is second order: inscribed facets lose area and tilt, and
// centroid collocation of the (linear in r) rate term drops each panel's second moment of
// area, O(h^2) relative. A measured order in [1.7, 2.3], as in test_newtonian.cpp.
constexpr double kOrderLo = 1.7, kOrderHi = 2.3;

// The faceting scale at n azimuthal segments.
double faceting(int n) { return std::pow(kPi / n, 2); }

using test_reference::sphere_centre_rate;  // identity 1 of tests/reference/dynamic_references.hpp
using test_reference::SphereCentreRate;

const NewtonianSolver& gemini_solver() {
  static const NewtonianSolver solver(geometry::generate_shape("gemini"));
  return solver;
}

// The stepped Gemini (180 segments) with 4 x 4 sub-samples: a moving shadow boundary
// changes the mask by 1/16 of a panel at a time.
ShadowOptions subsample4() {
  ShadowOptions o;
  o.mode = ShadowMode::subsample;
  o.subsamples = 4;
  return o;
}
const NewtonianSolver& stepped_solver() {
  static const NewtonianSolver solver(geometry::generate_shape("gemini-stepped"), subsample4());
  return solver;
}

// The fixed mask's error measured at step h: the differences of D(q_hat) = C_moving(q_hat) -
// C_fixed(q_hat) (evaluate_pitching_moving_shadow minus evaluate_pitching on the mask of
// q = 0), central (D(h) - D(-h)) / 2h and one-sided (D(h) - D(0)) / h, (D(0) - D(-h)) / h.
// C_fixed is exactly quadratic in q_hat (while no wetted s crosses 0), so D holds the mask's
// motion alone: the one-sided differences carry no truncation error from the smooth part,
// and the central one equals (moving-shadow central difference) - rate_derivatives().
struct MaskError {
  double Cm_q, CN_q, Cm_q_fwd, CN_q_fwd, Cm_q_bwd, CN_q_bwd;
};
MaskError mask_error(const NewtonianSolver& solver, const ShadowMask& mask, const AeroCase& c, double h,
                     PitchingShadowPath path = PitchingShadowPath::particle_path) {
  std::array<double, 3> dm{}, dn{};  // D at -h, 0, h
  for (int k = 0; k < 3; ++k) {
    const double q = (k - 1) * h;
    const AeroResult m = evaluate_pitching_moving_shadow(solver, c, mask.attitude, q, solver.options(), path);
    const AeroResult f = evaluate_pitching(solver, mask, c, q);
    dm[k] = m.total.Cm - f.total.Cm;
    dn[k] = m.total.CN - f.total.CN;
  }
  return {(dm[2] - dm[0]) / (2 * h), (dn[2] - dn[0]) / (2 * h), (dm[2] - dm[1]) / h,
          (dn[2] - dn[1]) / h,       (dm[1] - dm[0]) / h,       (dn[1] - dn[0]) / h};
}

// The fixed mask's error on the stepped Gemini in closed form (up to a quadrature), for
// 13.2 deg < alpha < 20 deg. On the smooth body the RCS cylinder and R&R frustum are lit
// where the stream clears the sharp shoulder rim (radius R_max in the plane of station
// s_sh): every cabin-cone section projects along v_hat inside the rim (r(s) + (s - s_sh)
// tan(alpha) < R_max while alpha < delta, the cone's half-angle), so the rim is the whole
// silhouette, and the cone itself faces away from the flow. A surface point X(s, phi) (phi
// from the windward +z_B) is lit iff g > 0, g = (distance from the axis where its backward
// path crosses the rim's plane) - R_max. The path of PitchingShadowPath, to first order
//   x(tau) = X + tau v_hat + q_hat D(tau),  D = y_B x (tau (X - P) + tau^2 v_hat / 2) / c
// (without the tau^2 term: the tangent), crosses the plane displaced by q_hat (D - (D_x / v_x)
// v_hat) at tau0 = (x_rim - X_x) / v_x, so dg/dq_hat = e . (D - (D_x / v_x) v_hat), e the unit
// radial direction of the crossing. A coefficient of the lit surface is the integral of
// H(g) f ds dphi, f its density (Cp_max s0^2, the area element, the arm); at fixed Cp its
// q_hat-derivative is the boundary term
//   dC/dq_hat = integral dphi f(s_b) (dg/dq_hat) / |dg/ds|,   g(s_b, phi) = 0,
// which is the whole first-order difference between the moving and the fixed mask.
struct BoundaryTerm {
  double Cm_q = 0, CN_q = 0;
};
BoundaryTerm rim_shadow_boundary_term(double alpha, const AeroCase& c, PitchingShadowPath path) {
  const auto param = [](const std::string& name) {
    for (const auto& p : geometry::shape_preset("gemini-stepped").parameters)
      if (p.name == name) return p.default_value;
    FAIL("no parameter " << name);
    return 0.0;
  };
  REQUIRE(param("shoulder-radius") == 0.0);  // a sharp rim
  const double R_n = param("nose-radius"), R = param("max-radius"), delta = param("cone-half-angle-deg") * kDeg;
  const double r_rcs = param("rcs-radius"), s_rcs = param("rcs-aft-station"), L = param("length");
  const double r_tail = param("tail-radius");
  const double s_sh = R_n - std::sqrt(R_n * R_n - R * R);   // the rim's station
  const double s_c = s_sh + (R - r_rcs) / std::tan(delta);  // the cone's end: the concave corner
  const double slope = (r_tail - r_rcs) / (L - s_rcs);     // dr/ds of the frustum
  REQUIRE(alpha < delta);
  const Eigen::Vector3d v(std::cos(alpha), 0, std::sin(alpha)), y = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d& P = c.ref.point_B;
  const double bend = path == PitchingShadowPath::particle_path ? 0.5 : 0.0;
  const double cpm = cp_max(c.flow), S = c.ref.area_m2, cl = c.ref.length_m;
  const auto r_of = [&](double s) { return s < s_rcs ? r_rcs : r_rcs + (s - s_rcs) * slope; };
  const auto k_of = [&](double s) { return s < s_rcs ? 0.0 : slope; };
  const auto X_of = [&](double s, double phi) -> Eigen::Vector3d {
    return {-s, r_of(s) * std::sin(phi), r_of(s) * std::cos(phi)};
  };
  const auto n_of = [&](double s, double phi) -> Eigen::Vector3d {
    return Eigen::Vector3d(k_of(s), std::sin(phi), std::cos(phi)) / std::hypot(1.0, k_of(s));
  };
  const auto crossing = [&](double s, double phi) -> Eigen::Vector3d {
    const Eigen::Vector3d X = X_of(s, phi);
    return X + ((-s_sh - X.x()) / v.x()) * v;
  };
  const auto g = [&](double s, double phi) {
    const Eigen::Vector3d x = crossing(s, phi);
    return std::hypot(x.y(), x.z()) - R;
  };
  const auto dg_dq = [&](double s, double phi) {
    const Eigen::Vector3d X = X_of(s, phi), x = crossing(s, phi);
    const double tau0 = (-s_sh - X.x()) / v.x();
    const Eigen::Vector3d D = y.cross(tau0 * (X - P) + bend * tau0 * tau0 * v) / cl;
    const Eigen::Vector3d Dq = D - (D.x() / v.x()) * v;
    return (x.y() * Dq.y() + x.z() * Dq.z()) / std::hypot(x.y(), x.z());
  };
  // Midpoint rule in phi over the windward-to-leeward half, doubled (the integrands of C_m
  // and C_N are even in phi); converged to 3e-6 relative at 4000 (against 16000).
  constexpr int kPhi = 4000;
  BoundaryTerm out;
  const double dphi = kPi / kPhi;
  for (int j = 0; j < kPhi; ++j) {
    const double phi = (j + 0.5) * dphi;
    if (!(g(L, phi) > 0.0) || !(g(s_c, phi) < 0.0)) continue;  // no boundary on this generator
    double a = s_c, b = L;
    for (int it = 0; it < 60; ++it) (g(0.5 * (a + b), phi) > 0.0 ? b : a) = 0.5 * (a + b);
    const double sb = 0.5 * (a + b);
    const Eigen::Vector3d X = X_of(sb, phi), n = n_of(sb, phi);
    const double s0 = n.dot(v);
    if (!(s0 > 0.0)) continue;  // a leeward edge carries no pressure
    constexpr double kDs = 1e-6;  // m; g is smooth in s within a piece
    const double gs = (g(std::min(sb + kDs, L), phi) - g(std::max(sb - kDs, s_c), phi)) /
                      (std::min(sb + kDs, L) - std::max(sb - kDs, s_c));
    const double dA = r_of(sb) * std::hypot(1.0, k_of(sb));  // per ds dphi
    const double cp = cpm * s0 * s0;
    const double weight = 2.0 * dphi * dA * dg_dq(sb, phi) / std::abs(gs);
    out.Cm_q += weight * (X - P).cross(-cp * n).y() / (S * cl);  // M_y of -Cp n dA about P
    out.CN_q += weight * cp * n.z() / S;                         // C_N = -F_z / (q S)
  }
  return out;
}

// The ladder of steps of the moving-shadow differences. The rim's shadow on the RCS
// cylinder moves by 1.5 m per unit q_hat at 19 deg (the closed form at phi = 0; 3.7 m along
// the tangent), so h = 0.005 moves it 7.5 mm, about one row of sub-samples (panels of
// 4 cm, 4 x 4 sub-samples): at these steps the differences agree with each other and with
// the boundary term to the tolerances below. At h = 0.002 and 0.001 single rows of
// sub-samples show (the values scatter by up to 6e-3, measured). Just above 20 deg the
// steps reach the cabin cone's grazing (at 21 deg the one-sided slopes differ by 7.6e-3 at
// h = 0.01, 2.5e-4 at 0.002, measured), so 20 deg has checks of its own and 20-21 deg none.
constexpr std::array<double, 3> kLadder{0.02, 0.01, 0.005};

// The fixed mask's error on the stepped Gemini, bounded: |moving - fixed| of C_m_q and C_N_q.
// The boundary term above peaks as alpha -> 20 deg from below, at 0.0375 (C_m_q) and 0.049
// (C_N_q) (over 13.2 < alpha < 20 deg; 0 below 13.2 deg, where the rim's shadow covers
// the afterbody); the panel model's differences add at most kBoundaryTermTol. Above 20 deg
// (the cone lit) the error falls steeply (measured 0.019 at 20.2 deg, 0.0024 at 21, -0.0039
// at 23, -0.0023 at 25, -0.0006 at 30). Bounds of 0.05 and 0.065 leave about 25 % over the
// largest plus the tolerance; the tests fail if the fixed mask were wrong by more.
constexpr double kFixedMaskCmqBound = 0.05, kFixedMaskCNqBound = 0.065;

// The panel model's moving-shadow error against the closed-form boundary term. Its error
// sources: the chords of the curved path (each departs by <= 0.45 % of the path's bending,
// which is moving-minus-tangent, <= 0.21 in C_m_q at 15-19 deg: <= 1e-3), the 180-segment
// faceting (the error changes by <= 6e-4 from 180 to 360 segments, measured) and the
// sub-sample steps of the mask (<= 1e-3 between the ladder's steps, measured): 3e-3 covers
// their sum 2.6e-3. The largest difference measured is 1.1e-3 (1.9e-3 for the one-sided
// slope at 20 deg).
constexpr double kBoundaryTermTol = 3e-3;

}  // namespace

TEST_CASE("rate derivatives: sphere pitching about its centre feels no rate", "[rate]") {
  // Every s1 = n . (y_B x (r - O)) / c vanishes on the exact sphere. On the inscribed
  // polyhedron a facet's centroid lies off the radial line of its normal, so the panel sum
  // is not zero but a faceting error: it must fall at second order.
  const double R = 1.0;
  const Reference ref{kPi * R * R, R, Eigen::Vector3d(-R, 0, 0)};
  // Measured |C_m_q| ~ 0.31 (pi/n)^2 at every n and alpha; 0.5 leaves a 1.6x margin.
  constexpr double kCentreTol = 0.5;
  for (double a : {0.0, 30.0, 77.0}) {
    std::vector<double> err;
    for (int n : {32, 64, 128}) {
      const NewtonianSolver solver(geometry::generate_shape("sphere", {{"radius", R}}, geometry::Resolution{n, 0.0}));
      const RateDerivatives d = rate_derivatives(solver, Attitude{a * kDeg, 0.0}, newtonian_case(ref));
      CAPTURE(a, n, d);
      CHECK(std::abs(d.Cm_q) < kCentreTol * faceting(n));
      CHECK(std::abs(d.CN_q) < kCentreTol * faceting(n));
      CHECK(std::abs(d.CA_q) < kCentreTol * faceting(n));
      CHECK(d.CM_B_q.norm() < 2 * kCentreTol * faceting(n));
      err.push_back(std::abs(d.Cm_q));
    }
    CAPTURE(a, err[0], err[1], err[2]);
    CHECK(order(err[0], err[1]) > kOrderLo);
    CHECK(order(err[1], err[2]) > kOrderLo);
    CHECK(order(err[1], err[2]) < kOrderHi);
  }
}

TEST_CASE("rate derivatives: sphere pitching about an off-centre point", "[rate]") {
  // P = O - l, l = (L, 0, 0) (the centre ahead of P), C_D = Cp_max/2 along the stream:
  // CF = -(Cp_max/2)(cos a, 0, sin a), CF_a = -(Cp_max/2)(-sin a, 0, cos a), g = (0, 0, -L/c):
  //   C_N_q = -(Cp_max/2)(L/c)(1 + sin^2 a),  C_A_q = -(Cp_max/2)(L/c) sin a cos a,
  //   C_m_q = -(Cp_max/2)(L/c)^2 (1 + sin^2 a)   (damping: the centre plunges against q).
  // The fixed shadow mask of the hemisphere facing v_hat gives the derivative of the tilting
  // one: its boundary has s = 0.
  const double R = 1.0, L = 0.6, cp = 2.0;
  const Reference ref{kPi * R * R, R, Eigen::Vector3d(-R - L, 0, 0)};
  // Measured errors <= 0.65 (pi/n)^2 (C_N_q at 30 deg, where the terminator cuts panels).
  constexpr double kOffCentreTol = 1.0;
  for (double a : {0.0, 30.0, 60.0}) {
    const double sa = std::sin(a * kDeg), ca = std::cos(a * kDeg);
    const double cm = -(cp / 2) * std::pow(L / R, 2) * (1 + sa * sa);
    const double cn = -(cp / 2) * (L / R) * (1 + sa * sa), cax = -(cp / 2) * (L / R) * sa * ca;
    // The same from the general sphere-centre formula (a check of that formula, used below).
    const SphereCentreRate pr = sphere_centre_rate(a * kDeg, cp / 2 * ca, cp / 2 * sa, -cp / 2 * sa, cp / 2 * ca, {L, 0, 0}, R);
    CHECK(pr.Cm_q == Approx(cm).epsilon(1e-14));
    CHECK(pr.CN_q == Approx(cn).epsilon(1e-14));
    CHECK(pr.CA_q == Approx(cax).epsilon(0).margin(1e-14));
    std::vector<double> em, en;
    for (int n : {32, 64, 128}) {
      const NewtonianSolver solver(geometry::generate_shape("sphere", {{"radius", R}}, geometry::Resolution{n, 0.0}));
      const RateDerivatives d = rate_derivatives(solver, Attitude{a * kDeg, 0.0}, newtonian_case(ref));
      CAPTURE(a, n, d, cm, cn, cax);
      CHECK(d.Cm_q == Approx(cm).epsilon(0).margin(kOffCentreTol * faceting(n)));
      CHECK(d.CN_q == Approx(cn).epsilon(0).margin(kOffCentreTol * faceting(n)));
      CHECK(d.CA_q == Approx(cax).epsilon(0).margin(kOffCentreTol * faceting(n)));
      // Wind axes at beta = 0: C_L = C_N cos a - C_A sin a, C_D = C_A cos a + C_N sin a.
      CHECK(d.CL_q == Approx(d.CN_q * ca - d.CA_q * sa).epsilon(0).margin(1e-14));
      CHECK(d.CD_q == Approx(d.CA_q * ca + d.CN_q * sa).epsilon(0).margin(1e-14));
      em.push_back(std::abs(d.Cm_q - cm));
      en.push_back(std::abs(d.CN_q - cn));
    }
    CAPTURE(a, em[0], em[1], em[2], en[0], en[1], en[2]);
    if (a == 0.0) {  // the terminator is the equator, a ring of the mesh: clean second order
      CHECK(order(em[1], em[2]) > kOrderLo);
      CHECK(order(em[1], em[2]) < kOrderHi);
      CHECK(order(en[1], en[2]) > kOrderLo);
      CHECK(order(en[1], en[2]) < kOrderHi);
    }
  }
}

TEST_CASE("rate derivatives: spherical cap (the Gemini heat shield alone) about the Gemini CG", "[rate]") {
  // The plunge identity with the cap's closed form (reference/newtonian.hpp, reference its
  // base area): C_A = Cp [cos^2 a (1 + cos^2 t)/2 + sin^2 a sin^2 t/4], C_N = Cp cos a sin a sin^2 t/2,
  // C_A_a = Cp cos a sin a [sin^2 t/2 - (1 + cos^2 t)], C_N_a = Cp cos 2a sin^2 t/2. The flat
  // base is leeward for |a| < 90 deg and the cap is wetted entirely for a <= 90 deg - t.
  const double Rn = 3.658, Rb = 1.143, t = std::asin(Rb / Rn), cp = 2.0;
  AeroCase c = case_preset("gemini");
  c.flow.cp_max_law = CpMaxLaw::newtonian;
  const Eigen::Vector3d l = Eigen::Vector3d(-Rn, 0, 0) - c.ref.point_B;
  REQUIRE(c.ref.area_m2 == Approx(kPi * Rb * Rb).epsilon(1e-4));
  const double area_ratio = kPi * Rb * Rb / c.ref.area_m2;  // the closed form's reference is the base
  // Measured: C_m_q relative error 1.8 (pi/n)^2 at n = 45..180 (the cap's panels are sized
  // by its base radius), C_N_q and C_A_q errors <= 0.9 (pi/n)^2 |C_m_q|; 3 is a margin of 1.6.
  constexpr double kCapTol = 3.0;
  for (double a : {0.0, 13.0, 40.0}) {
    const double al = a * kDeg, sa = std::sin(al), ca = std::cos(al), st2 = std::pow(std::sin(t), 2);
    const auto k = reference::spherical_cap(cp, t, al);
    const double CA_a = cp * ca * sa * (st2 / 2 - (1 + std::cos(t) * std::cos(t)));
    const double CN_a = cp * std::cos(2 * al) * st2 / 2;
    const SphereCentreRate pr = sphere_centre_rate(al, k.CA * area_ratio, k.CN * area_ratio, CA_a * area_ratio,
                                      CN_a * area_ratio, l, c.ref.length_m);
    std::vector<double> em, en;
    for (int n : {45, 90, 180}) {
      const NewtonianSolver solver(geometry::generate_shape("spherical-cap", {}, geometry::Resolution{n, 0.0}));
      const RateDerivatives d = rate_derivatives(solver, Attitude{al, 0.0}, c);
      CAPTURE(a, n, d, pr.Cm_q, pr.CN_q, pr.CA_q);
      CHECK(d.Cm_q == Approx(pr.Cm_q).epsilon(kCapTol * faceting(n)));
      CHECK(d.CN_q == Approx(pr.CN_q).epsilon(0).margin(kCapTol * faceting(n) * std::abs(pr.Cm_q)));
      CHECK(d.CA_q == Approx(pr.CA_q).epsilon(0).margin(kCapTol * faceting(n) * std::abs(pr.Cm_q)));
      CHECK(part(d, geometry::Part::base).Cm_q == 0.0);  // leeward: no rate
      em.push_back(std::abs(d.Cm_q - pr.Cm_q));
      en.push_back(std::abs(d.CN_q - pr.CN_q));
    }
    CAPTURE(a, em[0], em[1], em[2], en[0], en[1], en[2]);
    CHECK(order(em[0], em[1]) > kOrderLo);
    CHECK(order(em[1], em[2]) > kOrderLo);
    CHECK(order(em[1], em[2]) < kOrderHi);
  }
}

TEST_CASE("rate derivatives: flat disc C_m_q = -Cp_max cos(a) / 2, second-order convergence", "[rate]") {
  // Front face x = 0, n = x_B, P = (x_P, 0, 0) on the axis, S = pi R^2, c = R. With
  // r - P = (-x_P, y, z), y_B x (r - P) = (z, 0, x_P), so s = cos a + q_hat z / R and
  // dCp/dq_hat = 2 Cp_max cos a z / R: the face's force (along -x_B) does not change,
  // dF_z = 0, and dM_y = integral of z dF_x = -2 Cp_max cos a (pi R^4 / 4) / R, so
  //   C_m_q = -Cp_max cos(a) / 2,   C_N_q = C_A_q = 0,   whatever x_P.
  // At a = 0 the rim and the back face are not windward, so the total is the face's.
  const double R = 1.0, cp = 2.0;
  for (double xp : {0.0, -0.4}) {
    const Reference ref{kPi * R * R, R, Eigen::Vector3d(xp, 0, 0)};
    for (double a : {0.0, 10.0}) {
      const double exact = -cp * std::cos(a * kDeg) / 2;
      std::vector<double> err;
      for (int n : {32, 64, 128, 256}) {
        const NewtonianSolver solver(geometry::generate_shape("disc", {{"radius", R}}, geometry::Resolution{n, 0.0}));
        const RateDerivatives d = rate_derivatives(solver, Attitude{a * kDeg, 0.0}, newtonian_case(ref));
        const RateCoefficients& face = part(d, geometry::Part::heat_shield);
        CAPTURE(xp, a, n, d);
        // Planar face, exact normals: the in-plane force terms cancel to rounding.
        constexpr double kRoundingTol = 1e-13;
        CHECK(std::abs(face.CN_q) < kRoundingTol);
        CHECK(std::abs(face.CA_q) < kRoundingTol);
        // Inscribed polygon and centroid collocation both lose second moment: |C_m_q| is low.
        CHECK(face.Cm_q > exact);
        if (a == 0.0) CHECK(d.Cm_q == face.Cm_q);
        err.push_back(std::abs(face.Cm_q - exact));
      }
      CAPTURE(xp, a, err[0], err[1], err[2], err[3]);
      // Measured 3.0e-4 at n = 256 (~2.0 (pi/n)^2).
      CHECK(err[3] < 5e-4);
      for (int i = 0; i + 1 < 4; ++i) {
        CHECK(order(err[i], err[i + 1]) > kOrderLo);
        CHECK(order(err[i], err[i + 1]) < kOrderHi);
      }
    }
  }
}

TEST_CASE("rate derivatives: analytic = central difference of the pitching body (Gemini)", "[rate][gemini]") {
  // Each coefficient of evaluate_pitching is exactly quadratic in q_hat while no wetted
  // panel's s = s0 + q_hat s1 crosses 0 (Cp = Cp_max max(0, s)^2), so the central
  // difference has no truncation error there. |s1| <= |r - P| / c < 3 on Gemini, so a step
  // h = 1e-3 clamps only panels of s0 < 3e-3, whose share of the coefficients is ~s0^2
  // (none at these attitudes: the difference agrees to 1e-12, against 7e-5 at h = 1e-2, where
  // grazing afterbody panels at 17 deg clamp). Rounding: ~1e-16 |C| / h ~ 1e-13.
  constexpr double kStep = 1e-3;
  constexpr double kCentralTol = 1e-9;    // rounding ~1e-12 measured, 1000x margin
  constexpr double kFloatPassTol = 1e-6;  // the solver's float integration pass (test_newtonian.cpp)
  AeroCase c = case_preset("gemini");
  for (const LeewardLaw lee : {LeewardLaw{}, LeewardLaw{LeewardLaw::Kind::base, -0.2}}) {
    c.model = PressureModel::uniform(lee);
    for (double a : {13.0, 17.0}) {
      const ShadowMask mask = gemini_solver().shadow({a * kDeg, 0.0});
      const RateDerivatives d = rate_derivatives(gemini_solver(), mask, c);
      const AeroResult r0 = evaluate_pitching(gemini_solver(), mask, c, 0.0);
      const AeroResult e0 = evaluate(gemini_solver().integrate(mask), c.flow, c.model, c.ref);
      const AeroResult rp = evaluate_pitching(gemini_solver(), mask, c, kStep);
      const AeroResult rm = evaluate_pitching(gemini_solver(), mask, c, -kStep);
      const auto cd = [&](const Coefficients& p, const Coefficients& m, double Coefficients::*f) {
        return (p.*f - m.*f) / (2 * kStep);
      };
      CAPTURE(to_string(lee), a, d, r0.total, e0.total);
      // At q = 0 the second path is the solver's integration.
      CHECK(r0.total.Cm == Approx(e0.total.Cm).epsilon(0).margin(kFloatPassTol));
      CHECK(r0.total.CN == Approx(e0.total.CN).epsilon(0).margin(kFloatPassTol));
      CHECK(r0.total.CA == Approx(e0.total.CA).epsilon(0).margin(kFloatPassTol));
      CHECK(r0.wetted_fraction == Approx(e0.wetted_fraction).epsilon(0).margin(kFloatPassTol));
      CHECK(d.Cm_q == Approx(cd(rp.total, rm.total, &Coefficients::Cm)).epsilon(0).margin(kCentralTol));
      CHECK(d.CN_q == Approx(cd(rp.total, rm.total, &Coefficients::CN)).epsilon(0).margin(kCentralTol));
      CHECK(d.CA_q == Approx(cd(rp.total, rm.total, &Coefficients::CA)).epsilon(0).margin(kCentralTol));
      CHECK(d.CL_q == Approx(cd(rp.total, rm.total, &Coefficients::CL)).epsilon(0).margin(kCentralTol));
      CHECK(d.CD_q == Approx(cd(rp.total, rm.total, &Coefficients::CD)).epsilon(0).margin(kCentralTol));
      for (std::size_t k = 0; k < kNumParts; ++k) {
        REQUIRE(d.parts[k].has_value() == rp.parts[k].has_value());
        if (!d.parts[k]) continue;
        CAPTURE(k);
        CHECK(d.parts[k]->Cm_q == Approx(cd(*rp.parts[k], *rm.parts[k], &Coefficients::Cm)).epsilon(0).margin(kCentralTol));
        CHECK(d.parts[k]->CN_q == Approx(cd(*rp.parts[k], *rm.parts[k], &Coefficients::CN)).epsilon(0).margin(kCentralTol));
      }
      // Damping; the afterbody is loaded only above the 13.2 deg hull-line angle.
      CHECK(d.Cm_q < 0.0);
      CHECK((part(d, geometry::Part::afterbody).Cm_q == 0.0) == (a < 13.2));
    }
  }
}

TEST_CASE("rate derivatives: partly shadowed panels use their wetted fraction and centroid", "[rate]") {
  // The stepped Gemini shadows its RCS cylinder and frustum; with 4 x 4 sub-samples the
  // cut panels carry fractions in (0, 1) at wetted centroids, which both paths must use.
  // Not at 20 deg: there the 20-deg cabin cone's windward generator grazes (s0 = 0), its
  // panels clamp at s = 0 on one side of any step, and the central difference is off by
  // O(h) (measured 7.6e-6 at h = 1e-3, 7.6e-7 at 1e-4): the kink of max(0, s)^2.
  ShadowOptions o;
  o.mode = ShadowMode::subsample;
  o.subsamples = 4;
  const NewtonianSolver solver(geometry::generate_shape("gemini-stepped"), o);
  const AeroCase c = case_preset("gemini");
  constexpr double kStep = 1e-3, kCentralTol = 1e-9;  // as for Gemini above
  for (double a : {25.0, 40.0}) {
    const ShadowMask mask = solver.shadow({a * kDeg, 0.0});
    std::size_t partial = 0;
    for (const auto& p : mask.not_wetted) partial += p.wetted > 0.0f;
    CAPTURE(a, mask.not_wetted.size(), partial);
    REQUIRE(partial > 0);
    const RateDerivatives d = rate_derivatives(solver, mask, c);
    const AeroResult rp = evaluate_pitching(solver, mask, c, kStep), rm = evaluate_pitching(solver, mask, c, -kStep);
    CAPTURE(d);
    CHECK(d.Cm_q == Approx((rp.total.Cm - rm.total.Cm) / (2 * kStep)).epsilon(0).margin(kCentralTol));
    CHECK(d.CN_q == Approx((rp.total.CN - rm.total.CN) / (2 * kStep)).epsilon(0).margin(kCentralTol));
    // Ignoring the shadows (all facing panels wetted) changes the answer: the mask matters.
    ShadowMask unshadowed = mask;
    unshadowed.not_wetted.clear();
    CHECK(std::abs(rate_derivatives(solver, unshadowed, c).Cm_q - d.Cm_q) > 1e3 * kCentralTol);
  }
}

TEST_CASE("rate derivatives: moving shadow = the solver's at q = 0, the fixed mask exact on the convex Gemini",
          "[rate][gemini]") {
  // Without culling every facing panel casts its shadow ray (the curved path, 32 chords),
  // so the moving shadow is traced, not assumed: on the convex Gemini no ray may hit. A
  // straight ray leaving a facet of a convex polyhedron never meets it again; the path
  // bends by q_hat tau^2 / (2c), ~1e-2 m over the body (tau ~ 4.7 m) at h = 1e-3, so only a
  // sample leaving at s < q_hat tau / (2c) ~ 2e-3 could come back across its own plane. Then
  // the moving-shadow difference is the fixed-mask derivative: the only shadow boundary is
  // the terminator (s = 0). Centroid mode: the samples are the panels.
  ShadowOptions o;
  o.cull_supporting = false;
  const NewtonianSolver solver(geometry::generate_shape("gemini"), o);
  const AeroCase c = case_preset("gemini");
  // h = 1e-3 and 1e-9 as in "analytic = central difference of the pitching body (Gemini)":
  // no wetted panel's s crosses 0 within the step, rounding ~1e-12 (measured <= 8e-13 in
  // C_m_q and C_N_q, 5e-12 in C_A_q); one spurious hit on a panel of s > 0.05 would move the
  // difference by more than 1e-3, and one on a grazing panel of s ~ 2e-3 by ~1e-6.
  constexpr double kStep = 1e-3, kCentralTol = 1e-9;
  constexpr double kFloatPassTol = 1e-6;  // the solver's float integration pass (test_newtonian.cpp)
  for (double a : {0.0, 13.0, 17.0, 25.0, 40.0}) {
    const Attitude at{a * kDeg, 0.0};
    const ShadowMask mask = solver.shadow(at);
    REQUIRE(mask.rays_cast == mask.facing);  // a ray per facing panel
    CHECK(mask.not_wetted.empty());          // convex: nothing shadowed at q = 0
    const RateDerivatives d = rate_derivatives(solver, mask, c);
    const AeroResult e0 = evaluate(solver.integrate(mask), c.flow, c.model, c.ref);
    const AeroResult r0 = evaluate_pitching_moving_shadow(solver, c, at, 0.0);
    const AeroResult rp = evaluate_pitching_moving_shadow(solver, c, at, kStep);
    const AeroResult rm = evaluate_pitching_moving_shadow(solver, c, at, -kStep);
    CAPTURE(a, d, r0.total, e0.total);
    CHECK(r0.total.Cm == Approx(e0.total.Cm).epsilon(0).margin(kFloatPassTol));
    CHECK(r0.total.CN == Approx(e0.total.CN).epsilon(0).margin(kFloatPassTol));
    CHECK(r0.total.CA == Approx(e0.total.CA).epsilon(0).margin(kFloatPassTol));
    CHECK(r0.wetted_fraction == Approx(e0.wetted_fraction).epsilon(0).margin(kFloatPassTol));
    CHECK(d.Cm_q == Approx((rp.total.Cm - rm.total.Cm) / (2 * kStep)).epsilon(0).margin(kCentralTol));
    CHECK(d.CN_q == Approx((rp.total.CN - rm.total.CN) / (2 * kStep)).epsilon(0).margin(kCentralTol));
    CHECK(d.CA_q == Approx((rp.total.CA - rm.total.CA) / (2 * kStep)).epsilon(0).margin(kCentralTol));
  }
  // With culling (the default) no panel of the convex Gemini casts a ray at all.
  CHECK(gemini_solver().num_shadow_candidates() == 0);
}

TEST_CASE("rate derivatives: the fixed mask's error on the stepped Gemini is the rim shadow's boundary term",
          "[rate]") {
  // Below the 13.2-deg hull-line angle the shoulder rim's shadow covers the whole afterbody
  // at any small rate: the moving shadow is the fixed one and so is the derivative. Between
  // 13.2 and 20 deg the rim's shadow boundary crosses the loaded RCS cylinder and frustum
  // and moves with q: moving - fixed must be the closed-form boundary term
  // (rim_shadow_boundary_term) at every step of the ladder for the particle path, and at
  // its smallest for the tangent (whose boundary moves 2.5 times faster).
  const NewtonianSolver& solver = stepped_solver();
  const AeroCase c = case_preset("gemini");
  constexpr double kFloatPassTol = 1e-6, kCentralTol = 1e-9;  // as for the convex Gemini
  for (double a : {10.0, 15.0, 19.0}) {
    const Attitude at{a * kDeg, 0.0};
    const ShadowMask mask = solver.shadow(at);
    const RateDerivatives d = rate_derivatives(solver, mask, c);
    const AeroResult e0 = evaluate(solver.integrate(mask), c.flow, c.model, c.ref);
    const AeroResult r0 = evaluate_pitching_moving_shadow(solver, c, at, 0.0);
    CAPTURE(a, d);
    CHECK(r0.total.Cm == Approx(e0.total.Cm).epsilon(0).margin(kFloatPassTol));
    CHECK(r0.total.CN == Approx(e0.total.CN).epsilon(0).margin(kFloatPassTol));
    CHECK(r0.wetted_fraction == Approx(e0.wetted_fraction).epsilon(0).margin(kFloatPassTol));
    // Not vacuous: the shadow's whole effect on the derivatives (every facing panel
    // wetted, no rays) is far beyond the comparison's tolerance; a moving shadow that cast
    // no ray would be off by it.
    ShadowMask unshadowed = mask;
    unshadowed.not_wetted.clear();
    const RateDerivatives u = rate_derivatives(solver, unshadowed, c);
    CAPTURE(u.Cm_q, u.CN_q);
    CHECK(std::abs(u.Cm_q - d.Cm_q) > 8 * kBoundaryTermTol);
    CHECK(std::abs(u.CN_q - d.CN_q) > 8 * kBoundaryTermTol);
    if (a == 10.0) {
      const MaskError e = mask_error(solver, mask, c, kLadder[0]);
      CAPTURE(e.Cm_q, e.CN_q);
      CHECK(std::abs(e.Cm_q) < kCentralTol);
      CHECK(std::abs(e.CN_q) < kCentralTol);
      continue;
    }
    const BoundaryTerm b = rim_shadow_boundary_term(a * kDeg, c, PitchingShadowPath::particle_path);
    const BoundaryTerm bt = rim_shadow_boundary_term(a * kDeg, c, PitchingShadowPath::local_tangent);
    CAPTURE(b.Cm_q, b.CN_q, bt.Cm_q, bt.CN_q);
    // The term is resolved (a mask held fixed, error 0, fails the comparison), within the
    // bound, and the path's bending matters (the tangent's term is 4-22 times larger).
    CHECK(std::abs(b.Cm_q) > 3 * kBoundaryTermTol);
    CHECK(std::abs(b.CN_q) > 2 * kBoundaryTermTol);
    CHECK(std::abs(b.Cm_q) < kFixedMaskCmqBound);
    CHECK(std::abs(b.CN_q) < kFixedMaskCNqBound);
    CHECK(std::abs(bt.Cm_q - b.Cm_q) > 30 * kBoundaryTermTol);
    // No shadow at all is not the moving shadow either.
    CHECK(std::abs((u.Cm_q - d.Cm_q) - b.Cm_q) > 8 * kBoundaryTermTol);
    for (double h : kLadder) {
      const MaskError e = mask_error(solver, mask, c, h);
      CAPTURE(h, e.Cm_q, e.CN_q);
      CHECK(e.Cm_q == Approx(b.Cm_q).epsilon(0).margin(kBoundaryTermTol));
      CHECK(e.CN_q == Approx(b.CN_q).epsilon(0).margin(kBoundaryTermTol));
      CHECK(std::abs(e.Cm_q) < kFixedMaskCmqBound);
      CHECK(std::abs(e.CN_q) < kFixedMaskCNqBound);
    }
    // The straight tangent rays give the tangent's term (one step): both paths are traced
    // as modelled, and the comparison tells them apart.
    const MaskError t = mask_error(solver, mask, c, kLadder[2], PitchingShadowPath::local_tangent);
    CAPTURE(t.Cm_q, t.CN_q);
    CHECK(t.Cm_q == Approx(bt.Cm_q).epsilon(0).margin(kBoundaryTermTol));
    CHECK(t.CN_q == Approx(bt.CN_q).epsilon(0).margin(kBoundaryTermTol));
  }
}

TEST_CASE("rate derivatives: the fixed mask's error on the stepped Gemini at the cabin cone's grazing (20 deg) and "
          "beyond (25 deg)",
          "[rate]") {
  // At 20 deg the 20-deg cabin cone's windward generator is parallel to the stream (s0 = 0,
  // its facets just leeward) and the rim's shadow boundary on the RCS cylinder starts at the
  // concave corner behind it, so within a step the geometry of the boundary changes. The
  // slope for q_hat > 0 converges like those below 20 deg, to the closed form's limit from
  // below; the one for q_hat < 0 approaches the same limit from below only as ~sqrt(h)
  // (0.007, 0.015, 0.023, 0.029 at h = 0.02, 0.01, 0.005, 0.002, measured), and so does the
  // central difference. At 25 deg the cone is lit and the error is small.
  const NewtonianSolver& solver = stepped_solver();
  const AeroCase c = case_preset("gemini");
  // At 25 deg the ladder's steps must agree to a third of kBoundaryTermTol: over ten times
  // the spread measured (7e-5 in C_m_q, 4e-5 in C_N_q), a fiftieth of the bound.
  constexpr double kLadderTol = 1e-3;
  // Per halving of h the slow side's distance to the limit must shrink by more than 1.2
  // (sqrt(2) = 1.41 expected; measured 1.38 and 1.50 at 180 segments, 1.39 at 360).
  constexpr double kSqrtConvergence = 1.2;
  {
    const ShadowMask mask = solver.shadow({20 * kDeg, 0.0});
    const RateDerivatives d = rate_derivatives(solver, mask, c);
    ShadowMask unshadowed = mask;
    unshadowed.not_wetted.clear();
    const RateDerivatives u = rate_derivatives(solver, unshadowed, c);
    // The limit from below (the closed form holds for alpha < 20 deg).
    const BoundaryTerm b = rim_shadow_boundary_term(19.999 * kDeg, c, PitchingShadowPath::particle_path);
    CAPTURE(d.Cm_q, d.CN_q, u.Cm_q, u.CN_q, b.Cm_q, b.CN_q);
    CHECK(std::abs((u.Cm_q - d.Cm_q) - b.Cm_q) > 8 * kBoundaryTermTol);  // not vacuous, as above
    double last_distance = 0.0;
    for (double h : kLadder) {
      const MaskError e = mask_error(solver, mask, c, h);
      CAPTURE(h, e.Cm_q, e.Cm_q_fwd, e.Cm_q_bwd, e.CN_q, e.CN_q_fwd, e.CN_q_bwd);
      for (double x : {e.Cm_q, e.Cm_q_fwd, e.Cm_q_bwd}) CHECK(std::abs(x) < kFixedMaskCmqBound);
      for (double x : {e.CN_q, e.CN_q_fwd, e.CN_q_bwd}) CHECK(std::abs(x) < kFixedMaskCNqBound);
      // q_hat > 0; at h = 0.02 its O(h) term still shows (+2.8e-3 in C_m_q, measured).
      if (h <= 0.01) {
        CHECK(e.Cm_q_fwd == Approx(b.Cm_q).epsilon(0).margin(kBoundaryTermTol));
        CHECK(e.CN_q_fwd == Approx(b.CN_q).epsilon(0).margin(kBoundaryTermTol));
      }
      // q_hat < 0: from below the limit, closing in as sqrt(h).
      const double distance = b.Cm_q - e.Cm_q_bwd;
      CHECK(distance > 0.0);
      if (last_distance > 0.0) CHECK(distance * kSqrtConvergence < last_distance);
      last_distance = distance;
    }
  }
  {
    const ShadowMask mask = solver.shadow({25 * kDeg, 0.0});
    const RateDerivatives d = rate_derivatives(solver, mask, c);
    std::vector<MaskError> ladder;
    for (double h : kLadder) ladder.push_back(mask_error(solver, mask, c, h));
    for (std::size_t k = 0; k < kLadder.size(); ++k) {
      const MaskError& e = ladder[k];
      CAPTURE(d.Cm_q, d.CN_q, kLadder[k], e.Cm_q, e.CN_q);
      CHECK(std::abs(e.Cm_q) < kFixedMaskCmqBound);
      CHECK(std::abs(e.CN_q) < kFixedMaskCNqBound);
      if (k == 0) continue;
      CHECK(e.Cm_q == Approx(ladder[k - 1].Cm_q).epsilon(0).margin(kLadderTol));
      CHECK(e.CN_q == Approx(ladder[k - 1].CN_q).epsilon(0).margin(kLadderTol));
    }
    // The shadow hardly matters to the derivatives here (every facing panel wetted moves
    // C_m_q by 1.1e-3) and the error, 2.3e-3, is of the shadow's own size: what is checked
    // is that it converges, is resolved (above twice the ladder's tolerance) and is small.
    CHECK(std::abs(ladder.back().Cm_q) > 2 * kLadderTol);
  }
}

TEST_CASE("rate derivatives: conversion to NASA's q D/(2V) convention", "[rate]") {
  // By hand: C_m[D] = M/(q S D) = C_m[c] c/D, and q D/(2V) = (D/(2c)) q c/V, so
  // C_m_q[2V/D] = (c/D)(2c/D) C_m_q[c/V] = 2 c^2/D^2 C_m_q[c/V]: 1/2 for D = 2c.
  CHECK(cmq_2VD_from_cV(1.0, 1.143, 2.286) == Approx(0.5).epsilon(1e-15));
  CHECK(cmq_2VD_from_cV(-0.8, 1.0, 2.0) == Approx(-0.4).epsilon(1e-15));
  CHECK(cmq_2VD_from_cV(1.0, 1.0, 1.0) == Approx(2.0).epsilon(1e-15));  // c = D: only the 2V
  // The same from the model itself: with reference length D, rate_derivatives gives
  // dC_m[D]/d(q D/V), which is half of dC_m[D]/d(q D/(2V)).
  const double R = 1.0, D = 2 * R;
  const NewtonianSolver solver(geometry::generate_shape("disc", {{"radius", R}}, geometry::Resolution{64, 0.0}));
  const Reference ref_c{kPi * R * R, R, Eigen::Vector3d(-0.4, 0, 0)};
  Reference ref_D = ref_c;
  ref_D.length_m = D;
  for (double a : {0.0, 10.0}) {
    const double cmq_c = rate_derivatives(solver, Attitude{a * kDeg, 0.0}, newtonian_case(ref_c)).Cm_q;
    const double cmq_D = rate_derivatives(solver, Attitude{a * kDeg, 0.0}, newtonian_case(ref_D)).Cm_q;
    CAPTURE(a, cmq_c, cmq_D);
    CHECK(cmq_2VD_from_cV(cmq_c, R, D) == Approx(2 * cmq_D).epsilon(1e-12));
  }
  CHECK_THROWS_AS(cmq_2VD_from_cV(1.0, 0.0, 2.0), InputError);
  CHECK_THROWS_AS(cmq_2VD_from_cV(1.0, 1.0, std::nan("")), InputError);
}

TEST_CASE("rate derivatives: invalid inputs throw", "[rate]") {
  AeroCase c = case_preset("gemini");
  const ShadowMask mask = gemini_solver().shadow({13 * kDeg, 0.0});
  CHECK_THROWS_AS(evaluate_pitching(gemini_solver(), mask, c, std::nan("")), InputError);
  const Attitude at{13 * kDeg, 0.0};
  CHECK_THROWS_AS(evaluate_pitching_moving_shadow(gemini_solver(), c, at, std::nan("")), InputError);
  CHECK_THROWS_AS(evaluate_pitching_moving_shadow(gemini_solver(), c, {std::nan(""), 0.0}, 0.01), InputError);
  ShadowOptions bad = subsample4();
  bad.subsamples = 0;
  CHECK_THROWS_AS(evaluate_pitching_moving_shadow(gemini_solver(), c, at, 0.01, bad), InputError);
  c.ref.length_m = 0.0;
  CHECK_THROWS_AS(evaluate_pitching_moving_shadow(gemini_solver(), c, at, 0.01), InputError);
  CHECK_THROWS_AS(rate_derivatives(gemini_solver(), mask, c), InputError);
}

TEST_CASE("rate derivatives: Gemini heat-shield C_m_q (report)", "[.][report]") {
  const AeroCase c = case_preset("gemini");  // M 20, modified Newtonian, the report's CG
  for (double a : {13.0, 16.4}) {
    const RateDerivatives d = rate_derivatives(gemini_solver(), Attitude{a * kDeg, 0.0}, c);
    const double D = 2 * c.ref.length_m;
    WARN("alpha " << a << " deg: " << d << "\n  C_m_q [c/V] total " << d.Cm_q << ", heat shield "
                  << part(d, geometry::Part::heat_shield).Cm_q << "; [q D/(2V), D] total "
                  << cmq_2VD_from_cV(d.Cm_q, c.ref.length_m, D) << ", heat shield "
                  << cmq_2VD_from_cV(part(d, geometry::Part::heat_shield).Cm_q, c.ref.length_m, D));
  }
}

TEST_CASE("rate derivatives: moving-shadow ladder on the stepped Gemini (report)", "[.][report]") {
  // The figures of docs/dynamic_stability.md ("The fixed shadow mask on a concave body").
  const NewtonianSolver& solver = stepped_solver();
  const AeroCase c = case_preset("gemini");
  for (double a : {10.0, 13.5, 15.0, 17.0, 19.0, 20.0, 20.2, 21.0, 23.0, 25.0, 30.0}) {
    const Attitude at{a * kDeg, 0.0};
    const ShadowMask mask = solver.shadow(at);
    const RateDerivatives d = rate_derivatives(solver, mask, c);
    ShadowMask unshadowed = mask;
    unshadowed.not_wetted.clear();
    const RateDerivatives u = rate_derivatives(solver, unshadowed, c);
    const AeroResult r0 = evaluate(solver.integrate(mask), c.flow, c.model, c.ref);
    const AeroResult u0 = evaluate(solver.integrate(unshadowed), c.flow, c.model, c.ref);
    std::ostringstream os;
    os << "alpha " << a << " deg: fixed-mask Cm_q " << d.Cm_q << ", CN_q " << d.CN_q << "; unshadowed Cm_q " << u.Cm_q
       << ", CN_q " << u.CN_q << "; Cm " << r0.total.Cm << " (unshadowed " << u0.total.Cm << "), CN " << r0.total.CN
       << " (unshadowed " << u0.total.CN << ")";
    if (a > 13.2 && a <= 20.0) {  // at 20 deg: the limit from below
      const double ab = std::min(a, 19.999) * kDeg;
      const BoundaryTerm b = rim_shadow_boundary_term(ab, c, PitchingShadowPath::particle_path);
      const BoundaryTerm bt = rim_shadow_boundary_term(ab, c, PitchingShadowPath::local_tangent);
      os << "\n  boundary term (closed form, alpha " << ab / kDeg << " deg): path Cm_q " << b.Cm_q << ", CN_q " << b.CN_q
         << "; tangent Cm_q " << bt.Cm_q << ", CN_q " << bt.CN_q;
    }
    for (const auto path : {PitchingShadowPath::particle_path, PitchingShadowPath::local_tangent})
      for (double h : {0.02, 0.01, 0.005, 0.002, 0.001}) {
        const MaskError e = mask_error(solver, mask, c, h, path);
        os << "\n  " << (path == PitchingShadowPath::particle_path ? "path   " : "tangent") << " h " << h
           << ": moving - fixed Cm_q " << e.Cm_q << " (fwd " << e.Cm_q_fwd << ", bwd " << e.Cm_q_bwd << "), CN_q "
           << e.CN_q << " (fwd " << e.CN_q_fwd << ", bwd " << e.CN_q_bwd << ")";
      }
    WARN(os.str());
  }
}
