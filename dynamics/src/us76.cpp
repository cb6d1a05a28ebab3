// U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562 = NASA-TM-X-74335), 0 to 1000 km.
//
// Equation and table numbers below are those of Part 1 of the standard. The number-density
// model above 86 km was written from the standard's equations; the reading of two details
// the printed text leaves to the reader (which mixture the mean molecular weight and the
// number density in D_i refer to, eqs 31-34) follows the implementation of S. S. Pietrobon
// (ussa1976.pas, Public Domain Aeronautical Software), whose tables reproduce the standard's.
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "capsule/dynamics/atmosphere.hpp"
#include "capsule/common/error.hpp"

namespace capsule::dynamics {
namespace {

// ---- Defining constants (Table 2) ----------------------------------------------------------
constexpr double kG0 = 9.80665;           // m/s^2 (and g0' in m^2/(s^2 m'))
constexpr double kR0_m = 6356766.0;       // effective Earth radius for geopotential
constexpr double kRstar = 8314.32;        // J/(kmol K)
constexpr double kM0 = 28.9644;           // kg/kmol, sea-level mean molecular weight
constexpr double kT0_K = 288.15;
constexpr double kP0_Pa = 101325.0;
constexpr double kAvogadro = 6.022169e26;  // 1/kmol
constexpr double kBoltzmann = 1.380622e-23;  // J/K (the standard's value; not exactly R*/N_A)
constexpr double kGamma = 1.4;
constexpr double kGMR = kG0 * kM0 / kRstar;  // K/m', the hydrostatic constant of eqs 33a/b

// ---- Below 86 km: Table 4 -------------------------------------------------------------------
constexpr int kLayers = 7;
constexpr std::array<double, kLayers + 1> kLayerBase_mgp = {0.0,     11000.0, 20000.0, 32000.0,
                                                            47000.0, 51000.0, 71000.0, 84852.0};
constexpr std::array<double, kLayers> kLapse_K_per_mgp = {-6.5e-3, 0.0,     1.0e-3, 2.8e-3,
                                                          0.0,     -2.8e-3, -2.0e-3};
constexpr double kZ86_m = 86000.0;
// The standard's tables begin at -5 km (the first layer's lapse rate continued below sea level);
// an integrator's stages may step a little below a zero end altitude.
constexpr double kZbottom_m = -5000.0;  // geometric top of the layers (84.852 km')

// Table 8: M/M0 from 80 to 86 km geometric altitude in 0.5 km steps.
constexpr double kTable8Start_m = 80000.0;
constexpr double kTable8Step_m = 500.0;
constexpr std::array<double, 13> kTable8MolarRatio = {1.000000, 0.999996, 0.999989, 0.999971,
                                                      0.999941, 0.999909, 0.999870, 0.999829,
                                                      0.999786, 0.999741, 0.999694, 0.999641,
                                                      0.999579};

// ---- Above 86 km: Table 5 (temperature) -----------------------------------------------------
constexpr double kT7_K = 186.8673;   // kinetic temperature 86-91 km
constexpr double kZ8_m = 91000.0;    // start of the elliptical segment
constexpr double kTc_K = 263.1905;   // eq 27 constants
constexpr double kAellipse_K = -76.3232;
constexpr double kaEllipse_m = -19942.9;
constexpr double kZ9_m = 110000.0;   // start of the linear segment
constexpr double kT9_K = 240.0;
constexpr double kLK9_K_per_m = 12.0e-3;
constexpr double kZ10_m = 120000.0;  // start of the exponential segment
constexpr double kT10_K = 360.0;
constexpr double kTinf_K = 1000.0;
constexpr double kLambda_per_m = kLK9_K_per_m / (kTinf_K - kT10_K);  // 0.01875 /km
constexpr double kZtop_m = 1.0e6;

// ---- Above 86 km: species (Tables 3, 6, 7; section 1.3) -------------------------------------
enum Species : int { kN2 = 0, kO, kO2, kAr, kHe, kH, kSpecies };
constexpr int kDiffusing = 5;  // N2..He are integrated upward from 86 km; H separately
constexpr std::array<double, kSpecies> kMolarMass = {28.0134, 15.9994, 31.9988,
                                                     39.948,  4.0026,  1.00797};
// Number densities at 86 km [1/m^3] (N2, O, O2, Ar, He; O is the standard's defining value).
constexpr std::array<double, kDiffusing> kN86 = {1.129794e20, 8.6e16, 3.030898e19, 1.3514e18,
                                                 7.58173e14};
constexpr std::array<double, kSpecies> kThermalDiffusion = {0.0, 0.0, 0.0, 0.0, -0.40, -0.25};
// Molecular diffusion D_i = a_i (T / 273.15)^b_i / n (Table 6), a_i in 1/(m s); by Species.
constexpr std::array<double, kSpecies> kDiffA = {0.0, 6.986e20, 4.863e20, 4.487e20, 1.700e21,
                                                 3.305e21};
constexpr std::array<double, kSpecies> kDiffB = {0.0, 0.750, 0.750, 0.870, 0.691, 0.500};
// Flux term v_i/(D_i+K) = Q_i (z-U_i)^2 exp(-W_i (z-U_i)^3) [+ O only, z < 97 km:
// q (u-z)^2 exp(-w (u-z)^3)] (Table 7), SI: Q, W, q, w in 1/m^3, U, u in m.
constexpr std::array<double, kSpecies> kFluxQ = {0.0, -5.809644e-13, 1.366212e-13,
                                                 9.434079e-14, -2.457369e-13, 0.0};
constexpr std::array<double, kSpecies> kFluxU = {0.0, 56903.11, 86000.0, 86000.0, 86000.0, 0.0};
constexpr std::array<double, kSpecies> kFluxW = {0.0, 2.706240e-14, 8.333333e-14, 8.333333e-14,
                                                 6.666667e-13, 0.0};
constexpr double kFluxqO = -3.416248e-12;
constexpr double kFluxuO_m = 97000.0;
constexpr double kFluxwO = 5.008765e-13;
// Eddy diffusion: K7 to 95 km, then K7 exp(1 - A/(A - (z-95 km)^2)), 0 from 115 km.
constexpr double kK7_m2_s = 120.0;
constexpr double kEddyZ_m = 95000.0;
constexpr double kEddyA_m2 = 4.0e8;
constexpr double kEddyTop_m = 115000.0;
// Below this height the equations use M0 for the mean molecular weight of the mixture.
constexpr double kMixedTop_m = 100000.0;
// Hydrogen.
constexpr double kZH_start_m = 150000.0;
constexpr double kZ11_m = 500000.0;
constexpr double kNH11 = 8.0e10;    // 1/m^3 at 500 km
constexpr double kPhiH = 7.2e11;    // 1/(m^2 s), vertical flux

// The 86-1000 km grid: 100 m cells (all of the model's breakpoints are grid points).
constexpr double kGridStep_m = 100.0;
constexpr std::size_t kCells = 9140;  // (1000 - 86) km / 100 m

double sq(double x) { return x * x; }

double gravity_m_s2(double z_m) { return kG0 * sq(kR0_m / (kR0_m + z_m)); }

struct TemperatureAndSlope {
  double T_K;
  double dT_dz_K_m;
};

/// Kinetic temperature above 86 km (the four segments of Table 5). `segment_z_m` selects the segment, so that a
/// step that ends on a breakpoint is evaluated with the formula of its own interval.
TemperatureAndSlope upper_temperature(double z_m, double segment_z_m) {
  if (segment_z_m < kZ8_m) return {kT7_K, 0.0};
  if (segment_z_m < kZ9_m) {
    const double b = (z_m - kZ8_m) / kaEllipse_m;
    const double root = std::sqrt(1.0 - b * b);
    return {kTc_K + kAellipse_K * root, -kAellipse_K * b / (kaEllipse_m * root)};
  }
  if (segment_z_m < kZ10_m) return {kT9_K + kLK9_K_per_m * (z_m - kZ9_m), kLK9_K_per_m};
  const double ratio = (kR0_m + kZ10_m) / (kR0_m + z_m);
  const double e = (kTinf_K - kT10_K) * std::exp(-kLambda_per_m * (z_m - kZ10_m) * ratio);
  return {kTinf_K - e, kLambda_per_m * ratio * ratio * e};
}

double eddy_diffusion_m2_s(double z_m) {
  if (z_m < kEddyZ_m) return kK7_m2_s;
  if (z_m >= kEddyTop_m) return 0.0;
  return kK7_m2_s * std::exp(1.0 - kEddyA_m2 / (kEddyA_m2 - sq(z_m - kEddyZ_m)));
}

double flux_term_per_m(int species, double z_m, double segment_z_m) {
  const double d = z_m - kFluxU[species];
  double f = kFluxQ[species] * d * d * std::exp(-kFluxW[species] * d * d * d);
  if (species == kO && segment_z_m < kFluxuO_m) {
    const double u = kFluxuO_m - z_m;
    f += kFluxqO * u * u * std::exp(-kFluxwO * u * u * u);
  }
  return f;
}

using DiffusingState = std::array<double, kDiffusing>;  // ln n_i, N2..He

/// d(ln n_i)/dz for N2..He (the standard's diffusion equation): -(f_i + T'/T), with
/// f_i = g/(R* T) (D_i (M_i + alpha_i R* T'/g) + M K) / (D_i + K) + v_i/(D_i + K)
/// and, for N2, f = M g/(R* T) with M = M0 below 100 km and M(N2) above.
/// The mixture behind D_i and M: N2 for O and O2; N2, O and O2 for Ar and He.
DiffusingState diffusing_slopes(double z_m, double segment_z_m, const DiffusingState& ln_n) {
  const TemperatureAndSlope t = upper_temperature(z_m, segment_z_m);
  const double g = gravity_m_s2(z_m);
  const double g_over_RT = g / (kRstar * t.T_K);
  const double dlnT = t.dT_dz_K_m / t.T_K;
  const double K = eddy_diffusion_m2_s(z_m);
  const bool mixed = segment_z_m < kMixedTop_m;
  std::array<double, kDiffusing> n{};
  for (int i = 0; i < kDiffusing; ++i) n[i] = std::exp(ln_n[i]);

  DiffusingState slope{};
  slope[kN2] = -((mixed ? kM0 : kMolarMass[kN2]) * g_over_RT + dlnT);
  const double n_heavy = n[kN2] + n[kO] + n[kO2];
  for (int i = kO; i <= kHe; ++i) {
    const bool light_mixture = (i == kO || i == kO2);
    const double n_mix = light_mixture ? n[kN2] : n_heavy;
    double M_mix = kM0;
    if (!mixed) {
      M_mix = light_mixture ? kMolarMass[kN2]
                            : (n[kN2] * kMolarMass[kN2] + n[kO] * kMolarMass[kO] +
                               n[kO2] * kMolarMass[kO2]) / n_heavy;
    }
    const double D = kDiffA[i] * std::pow(t.T_K / 273.15, kDiffB[i]) / n_mix;
    const double f = g_over_RT *
                         (D * (kMolarMass[i] + kThermalDiffusion[i] * kRstar * t.dT_dz_K_m / g) +
                          M_mix * K) /
                         (D + K) +
                     flux_term_per_m(i, z_m, segment_z_m);
    slope[i] = -(f + dlnT);
  }
  return slope;
}

DiffusingState axpy(const DiffusingState& y, double a, const DiffusingState& k) {
  DiffusingState r{};
  for (int i = 0; i < kDiffusing; ++i) r[i] = y[i] + a * k[i];
  return r;
}

/// Cubic Hermite of y on [0, 1] from end values and end slopes (per unit t).
struct Cubic {
  double c0, c1, c2, c3;
  static Cubic hermite(double y0, double d0, double y1, double d1) {
    return {y0, d0, 3.0 * (y1 - y0) - 2.0 * d0 - d1, 2.0 * (y0 - y1) + d0 + d1};
  }
  double operator()(double t) const { return c0 + t * (c1 + t * (c2 + t * c3)); }
};

std::string km_text(double altitude_m) {
  std::ostringstream s;
  s.precision(10);
  s << altitude_m / 1000.0;
  return s.str();
}

[[noreturn]] void throw_out_of_range(double altitude_m) {
  throw InputError("us76 atmosphere: altitude " + km_text(altitude_m) +
                   " km is outside the model's range -5 to 1000 km");
}

}  // namespace

struct StandardAtmosphere1976::Tables {
  // Below 86 km: molecular-scale temperature and pressure at each layer base.
  std::array<double, kLayers + 1> base_TM_K{};
  std::array<double, kLayers + 1> base_p_Pa{};
  // Above 86 km: per 100 m cell, ln(rho) and ln(n) as cubics in the cell's t in [0, 1].
  struct Cell {
    Cubic ln_rho;
    Cubic ln_n;
  };
  std::vector<Cell> cells;

  struct Lower {
    double TM_K;
    double p_Pa;
  };
  Lower lower(double z_m) const {
    const double H = kR0_m * z_m / (kR0_m + z_m);  // eq 18
    int b = kLayers - 1;
    while (b > 0 && H < kLayerBase_mgp[b]) --b;
    const double L = kLapse_K_per_mgp[b];
    const double TM = base_TM_K[b] + L * (H - kLayerBase_mgp[b]);
    const double p = (L == 0.0) ? base_p_Pa[b] * std::exp(-kGMR * (H - kLayerBase_mgp[b]) / base_TM_K[b])
                                : base_p_Pa[b] * std::pow(base_TM_K[b] / TM, kGMR / L);
    return {TM, p};
  }

  const Cell& cell(double z_m, double& t) const {
    const double s = (z_m - kZ86_m) / kGridStep_m;
    std::size_t k = static_cast<std::size_t>(s);
    if (k >= kCells) k = kCells - 1;
    t = s - static_cast<double>(k);
    return cells[k];
  }

  static std::shared_ptr<const Tables> build();
};

std::shared_ptr<const StandardAtmosphere1976::Tables> StandardAtmosphere1976::Tables::build() {
  auto tables = std::make_shared<Tables>();
  Tables& T = *tables;

  // Layer bases (eqs 23, 33a, 33b).
  T.base_TM_K[0] = kT0_K;
  T.base_p_Pa[0] = kP0_Pa;
  for (int b = 0; b < kLayers; ++b) {
    const double dH = kLayerBase_mgp[b + 1] - kLayerBase_mgp[b];
    const double L = kLapse_K_per_mgp[b];
    T.base_TM_K[b + 1] = T.base_TM_K[b] + L * dH;
    T.base_p_Pa[b + 1] = (L == 0.0) ? T.base_p_Pa[b] * std::exp(-kGMR * dH / T.base_TM_K[b])
                                    : T.base_p_Pa[b] * std::pow(T.base_TM_K[b] / T.base_TM_K[b + 1], kGMR / L);
  }

  // N2..He: classical Runge-Kutta in ln n_i on the grid; each step uses the formulas of its
  // own cell (segment_z = cell midpoint), so the kinks at 91, 97, 100, 110, 120 km fall on
  // step ends. Knot values and one-sided slopes are kept for the Hermite cells.
  const std::size_t knots = kCells + 1;
  std::vector<DiffusingState> ln_n(knots);
  std::vector<DiffusingState> slope_start(kCells), slope_end(kCells);
  for (int i = 0; i < kDiffusing; ++i) ln_n[0][i] = std::log(kN86[i]);
  const double h = kGridStep_m;
  for (std::size_t k = 0; k < kCells; ++k) {
    const double z = kZ86_m + h * static_cast<double>(k);
    const double mid = z + 0.5 * h;
    const DiffusingState& y = ln_n[k];
    // The previous cell's end slope is this cell's start slope unless z is a breakpoint.
    const bool breakpoint = k == 0 || z == kZ8_m || z == kFluxuO_m || z == kMixedTop_m ||
                            z == kZ9_m || z == kZ10_m;
    const DiffusingState k1 = breakpoint ? diffusing_slopes(z, mid, y) : slope_end[k - 1];
    const DiffusingState k2 = diffusing_slopes(mid, mid, axpy(y, 0.5 * h, k1));
    const DiffusingState k3 = diffusing_slopes(mid, mid, axpy(y, 0.5 * h, k2));
    const DiffusingState k4 = diffusing_slopes(z + h, mid, axpy(y, h, k3));
    DiffusingState next{};
    for (int i = 0; i < kDiffusing; ++i) next[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    ln_n[k + 1] = next;
    slope_start[k] = k1;
    slope_end[k] = diffusing_slopes(z + h, mid, next);
  }

  // H (the standard's hydrogen equation), on the knots from 150 km:
  //   n_H(z) = [n_H(500) - int_500^z phi/D_H (T/T11)^(1+alpha) e^tau dz] (T11/T)^(1+alpha) e^-tau,
  //   tau(z) = int_500^z g M_H / (R* T) dz, D_H with n = n(N2)+...+n(He).
  // tau: Simpson per cell (its integrand is analytic); the flux integral: trapezoid on the
  // 100 m knots (its integrand varies on scales of 20 km and more: relative error < 1e-5).
  const std::size_t kH0 = static_cast<std::size_t>((kZH_start_m - kZ86_m) / h + 0.5);
  const std::size_t k11 = static_cast<std::size_t>((kZ11_m - kZ86_m) / h + 0.5);
  const double alphaH = kThermalDiffusion[kH];
  const double T11 = upper_temperature(kZ11_m, kZ11_m).T_K;
  auto tau_integrand = [](double z) {
    return gravity_m_s2(z) * kMolarMass[kH] / (kRstar * upper_temperature(z, z).T_K);
  };
  auto D_H = [&](std::size_t k, double T_K) {
    double n_sum = 0.0;
    for (int i = 0; i < kDiffusing; ++i) n_sum += std::exp(ln_n[k][i]);
    return kDiffA[kH] * std::pow(T_K / 273.15, kDiffB[kH]) / n_sum;
  };
  std::vector<double> tau(knots, 0.0), flux_integral(knots, 0.0), G(knots, 0.0);
  std::vector<double> nH(knots, 0.0), dnH(knots, 0.0);
  for (std::size_t k = kH0; k + 1 < knots; ++k) {
    const double z = kZ86_m + h * static_cast<double>(k);
    tau[k + 1] = tau[k] + h / 6.0 * (tau_integrand(z) + 4.0 * tau_integrand(z + 0.5 * h) + tau_integrand(z + h));
  }
  const double tau11 = tau[k11];
  for (std::size_t k = kH0; k < knots; ++k) {
    tau[k] -= tau11;
    const double z = kZ86_m + h * static_cast<double>(k);
    const double Tk = upper_temperature(z, z).T_K;
    G[k] = kPhiH / D_H(k, Tk) * std::pow(Tk / T11, 1.0 + alphaH) * std::exp(tau[k]);
  }
  for (std::size_t k = kH0; k + 1 < knots; ++k) flux_integral[k + 1] = flux_integral[k] + 0.5 * h * (G[k] + G[k + 1]);
  const double flux11 = flux_integral[k11];
  for (std::size_t k = kH0; k < knots; ++k) {
    const double z = kZ86_m + h * static_cast<double>(k);
    const TemperatureAndSlope t = upper_temperature(z, z);
    nH[k] = (kNH11 - (flux_integral[k] - flux11)) * std::pow(T11 / t.T_K, 1.0 + alphaH) * std::exp(-tau[k]);
    dnH[k] = -kPhiH / D_H(k, t.T_K) -
             nH[k] * ((1.0 + alphaH) * t.dT_dz_K_m / t.T_K + gravity_m_s2(z) * kMolarMass[kH] / (kRstar * t.T_K));
  }

  // Cells: ln(rho), ln(n) and their slopes at both ends, from the cell's own side.
  T.cells.resize(kCells);
  for (std::size_t k = 0; k < kCells; ++k) {
    const bool with_H = kZ86_m + h * (static_cast<double>(k) + 0.5) > kZH_start_m;
    double ln_rho_end[2], dln_rho_end[2], ln_n_end[2], dln_n_end[2];
    for (int e = 0; e < 2; ++e) {
      const std::size_t knot = k + static_cast<std::size_t>(e);
      const DiffusingState& y = ln_n[knot];
      const DiffusingState& dy = (e == 0) ? slope_start[k] : slope_end[k];
      double mass = 0.0, dmass = 0.0, count = 0.0, dcount = 0.0;
      for (int i = 0; i < kDiffusing; ++i) {
        const double ni = std::exp(y[i]);
        mass += ni * kMolarMass[i];
        dmass += ni * dy[i] * kMolarMass[i];
        count += ni;
        dcount += ni * dy[i];
      }
      if (with_H) {
        mass += nH[knot] * kMolarMass[kH];
        dmass += dnH[knot] * kMolarMass[kH];
        count += nH[knot];
        dcount += dnH[knot];
      }
      ln_rho_end[e] = std::log(mass / kAvogadro);
      dln_rho_end[e] = dmass / mass * h;  // per unit t
      ln_n_end[e] = std::log(count);
      dln_n_end[e] = dcount / count * h;
    }
    T.cells[k].ln_rho = Cubic::hermite(ln_rho_end[0], dln_rho_end[0], ln_rho_end[1], dln_rho_end[1]);
    T.cells[k].ln_n = Cubic::hermite(ln_n_end[0], dln_n_end[0], ln_n_end[1], dln_n_end[1]);
  }
  return tables;
}

std::shared_ptr<const StandardAtmosphere1976::Tables> StandardAtmosphere1976::shared_tables() {
  static const std::shared_ptr<const Tables> tables = Tables::build();  // thread-safe, once
  return tables;
}

StandardAtmosphere1976::StandardAtmosphere1976() : tables_(shared_tables()) {}

double StandardAtmosphere1976::density_kg_m3(double altitude_m) const {
  if (altitude_m > kZtop_m && altitude_m < std::numeric_limits<double>::infinity()) return 0.0;  // Atmosphere's contract
  if (!(altitude_m >= kZbottom_m && altitude_m <= kZtop_m)) throw_out_of_range(altitude_m);
  if (altitude_m < kZ86_m) {
    const Tables::Lower s = tables_->lower(altitude_m);
    return s.p_Pa * kM0 / (kRstar * s.TM_K);  // eq 42
  }
  double t = 0.0;
  return std::exp(tables_->cell(altitude_m, t).ln_rho(t));
}

AtmosphereState StandardAtmosphere1976::state(double altitude_m) const {
  if (!(altitude_m >= kZbottom_m && altitude_m <= kZtop_m)) throw_out_of_range(altitude_m);
  AtmosphereState s;
  if (altitude_m < kZ86_m) {
    const Tables::Lower low = tables_->lower(altitude_m);
    double molar_ratio = 1.0;  // M/M0, Table 8
    if (altitude_m > kTable8Start_m) {
      const double x = (altitude_m - kTable8Start_m) / kTable8Step_m;
      std::size_t i = static_cast<std::size_t>(x);
      if (i >= kTable8MolarRatio.size() - 1) i = kTable8MolarRatio.size() - 2;
      const double f = x - static_cast<double>(i);
      molar_ratio = kTable8MolarRatio[i] + f * (kTable8MolarRatio[i + 1] - kTable8MolarRatio[i]);
    }
    s.pressure_Pa = low.p_Pa;
    s.density_kg_m3 = low.p_Pa * kM0 / (kRstar * low.TM_K);
    s.temperature_K = low.TM_K * molar_ratio;
    s.speed_of_sound_m_s = std::sqrt(kGamma * kRstar * low.TM_K / kM0);  // eq 50
    s.dynamic_viscosity_Pa_s = sutherland_viscosity_Pa_s(s.temperature_K);
    return s;
  }
  double t = 0.0;
  const Tables::Cell& c = tables_->cell(altitude_m, t);
  const double n = std::exp(c.ln_n(t));
  s.density_kg_m3 = std::exp(c.ln_rho(t));
  s.temperature_K = upper_temperature(altitude_m, altitude_m).T_K;
  s.pressure_Pa = n * kBoltzmann * s.temperature_K;
  const double molar_mass = s.density_kg_m3 * kAvogadro / n;
  s.speed_of_sound_m_s = std::sqrt(kGamma * kRstar * s.temperature_K / molar_mass);
  s.dynamic_viscosity_Pa_s = sutherland_viscosity_Pa_s(s.temperature_K);
  return s;
}

double StandardAtmosphere1976::ceiling_m() const { return kZtop_m; }

}  // namespace capsule::dynamics
