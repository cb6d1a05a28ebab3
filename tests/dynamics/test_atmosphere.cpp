// Atmosphere models against published values: the U.S. Standard Atmosphere 1976 tables
// (NOAA-S/T 76-1562 = NASA-TM-X-74335, "the standard"), the exponential model's closed form,
// Sutherland's law, the factory and input validation.
//
// Where the reference numbers come from:
//  * "Table I" rows: the standard's Part 4, Table I (geometric altitude, metric units), as
//    transcribed with their document pages (pp. 53-73) in a public regeneration script of
//    golden USSA76 data; the 86, 92, 230 and 1000 km rows are also transcribed (T, p, rho) in
//    poliastro's COESA76 tests ("solutions directly taken from COESA76 report"), and the
//    pressures at 100-1000 km are the standard's table values used by Pietrobon's
//    unofficial Australian Standard Atmosphere 2000 (sworld.com.au), which takes them from
//    the standard's tables.
//  * "Table III" rows (speed of sound, viscosity): poliastro's COESA76 tests ("data directly
//    taken from Table III"); the sea-level speed of sound 340.29 m/s from the standard's
//    Table I/III as reproduced on launchloop.com/AtmosphereTable.
//  * Layer bases: Table 4's geopotential heights with the base pressures the standard
//    derives from them, printed to 6 figures (e.g. 22632.1 Pa at 11 km'), as reproduced on
//    av8n.com/physics/altimetry.htm and in atmopy's COESA76 constants.
//  * Defining constants above 86 km (Table 5): T7 = 186.8673 K, T9 = 240 K at 110 km,
//    T10 = 360 K at 120 km, T_inf = 1000 K, lambda = 0.01875 /km.
//
// Tolerances are counted in units of the last printed digit ("print units"), see print_unit.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "capsule/dynamics/atmosphere.hpp"
#include "capsule/common/error.hpp"

using namespace capsule::dynamics;

namespace {

/// One unit in the last digit of `printed` when printed to `digits` significant figures.
double print_unit(double printed, int digits) {
  return std::pow(10.0, std::floor(std::log10(std::abs(printed))) - (digits - 1));
}

/// Geometric altitude [m] of a geopotential height [m'] (the standard's eq 18 inverted).
double geometric_of_geopotential(double H_m) {
  constexpr double r0 = 6356766.0;
  return r0 * H_m / (r0 - H_m);
}

const StandardAtmosphere1976& us76() {
  static const StandardAtmosphere1976 atmosphere;
  return atmosphere;
}

// Below 86 km the model is the standard's closed form; its printed last digit is reproduced
// to within one unit (measured worst 0.99 of a unit: rho at 85 km; pressures sit up to 0.96
// of a unit above the print, as if the tables had rounded intermediate values).
constexpr double kBelow86PrintUnits = 1.0;
// Above 86 km the printed densities have 4 figures; over the 104 rows of Table I from 86 to
// 1000 km the model (integrated to ~4e-9, see us76.cpp) is within 1.01 units (850 km), and
// within 0.54 units below 800 km.
constexpr double kUpperRhoPrintUnits = 1.5;
// Upper pressures (5 figures) are within 1.00 unit up to 500 km (measured worst: 200 km);
// above, the model's pressure falls progressively below the print, to 3.2e-4 at 1000 km. The
// densities there agree, so the difference is in the number density of the lightest species
// (it matches H about 0.3 % low at 1000 km); we do not know which detail of the standard's
// own integration causes it.
constexpr double kUpperPressurePrintUnits = 1.5;
constexpr double kUpperPressureRelTolAbove500km = 4.0e-4;

}  // namespace

TEST_CASE("us76: Table I rows below 86 km (T, p, rho)", "[atmosphere][us76]") {
  struct Row {
    double z_km;
    double T_K;  // NaN where not asserted
    double p_mb;
    double rho;
    int page;
  };
  const double skip = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Row> rows = {
      {0, 288.150, 1.01325e3, 1.2250e0, 53},    {1, 281.651, 8.9876e2, 1.1117e0, 53},
      {5, 255.676, 5.4048e2, 7.3643e-1, 55},    {10, 223.252, 2.6499e2, 4.1351e-1, 57},
      {11, 216.774, 2.2699e2, 3.6480e-1, 59},   {15, 216.650, 1.2111e2, 1.9476e-1, 59},
      {20, 216.650, 5.5293e1, 8.8910e-2, 61},   {25, 221.552, 2.5492e1, 4.0084e-2, 61},
      {30, 226.509, 1.1970e1, 1.8410e-2, 63},   {32, 228.490, 8.8906e0, 1.3555e-2, 63},
      {36, 239.282, 4.9852e0, 7.2579e-3, 63},   {40, 250.350, 2.8714e0, 3.9957e-3, 65},
      {45, 264.164, 1.4910e0, 1.9663e-3, 65},   {47.4, 270.650, 1.1022e0, 1.4187e-3, 65},
      {50, 270.650, 7.9779e-1, 1.0269e-3, 65},  {55, 260.771, 4.2525e-1, 5.6810e-4, 65},
      {60, 247.021, 2.1958e-1, 3.0968e-4, 67},  {65, 233.292, 1.0929e-1, 1.6321e-4, 67},
      {70, 219.585, 5.2209e-2, 8.2829e-5, 67},  {75, 208.399, 2.3881e-2, 3.9921e-5, 67},
      {80, 198.639, 1.0524e-2, 1.8458e-5, 67},
      // At 85 km the transcribed T (188.893 K) is the molecular-scale T_M; the kinetic T of
      // the standard's Table 8 (M/M0 = 0.999694) is 188.835 K, so T is not asserted here.
      {85, skip, 4.4568e-3, 8.2196e-6, 67},
  };
  for (const Row& r : rows) {
    CAPTURE(r.z_km, r.page);
    const AtmosphereState s = us76().state(r.z_km * 1000.0);
    if (!std::isnan(r.T_K)) CHECK(std::abs(s.temperature_K - r.T_K) <= kBelow86PrintUnits * 1e-3);
    const double p_Pa = r.p_mb * 100.0;
    CHECK(std::abs(s.pressure_Pa - p_Pa) <= kBelow86PrintUnits * print_unit(p_Pa, 5));
    CHECK(std::abs(s.density_kg_m3 - r.rho) <= kBelow86PrintUnits * print_unit(r.rho, 5));
    CHECK(us76().density_kg_m3(r.z_km * 1000.0) == s.density_kg_m3);
  }
}

TEST_CASE("us76: layer bases of Table 4 (T_M, p at 0, 11, 20, 32, 47, 51, 71, 84.852 km')", "[atmosphere][us76]") {
  struct Base {
    double H_m;
    double T_K;
    double p_Pa;  // 6 figures
  };
  // T at the bases is T_M (= kinetic below 80 km); the last base is the 86 km top, where the
  // kinetic temperature is the standard's T7 = 186.8673 K (T_M 186.946 K times M/M0 0.999579).
  const std::vector<Base> bases = {{0, 288.15, 101325.0},    {11000, 216.65, 22632.1},
                                   {20000, 216.65, 5474.89}, {32000, 228.65, 868.019},
                                   {47000, 270.65, 110.906}, {51000, 270.65, 66.9389},
                                   {71000, 214.65, 3.95642}, {84852, 186.8673, 0.373384}};
  for (const Base& b : bases) {
    const double z = geometric_of_geopotential(b.H_m);
    CAPTURE(b.H_m, z);
    const AtmosphereState s = us76().state(z);
    CHECK(s.temperature_K == Approx(b.T_K).epsilon(0).margin(1e-4));  // the defining values are exact
    // Half a unit of the 6-figure print.
    CHECK(std::abs(s.pressure_Pa - b.p_Pa) <= 0.5 * print_unit(b.p_Pa, 6));
    // rho = p M0 / (R* T_M), eq 42.
    const double TM = (b.H_m == 84852) ? 186.946 : b.T_K;
    CHECK(s.density_kg_m3 == Approx(s.pressure_Pa * 28.9644 / (8314.32 * TM)).epsilon(1e-12));
  }
}

TEST_CASE("us76: speed of sound and viscosity, Table III", "[atmosphere][us76]") {
  struct Row {
    double z_km;
    double a_m_s;  // 5 figures
    double mu;     // 5 figures; NaN where not asserted
  };
  const double skip = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Row> rows = {
      {0.0, 340.29, skip},        {0.5, 338.37, 1.7737e-5}, {10, 299.53, 1.4577e-5},
      {24, 297.72, 1.4430e-5},    {41, 318.94, 1.6151e-5},  {50, 329.80, 1.7037e-5},
      {67, 302.57, 1.4823e-5},
      // At 85 km the printed viscosity 1.2647e-5 is Sutherland at T_M (188.893 K); ours is at
      // the kinetic T 188.835 K (1.2644e-5), so only the speed of sound (T_M, eq 50) is asserted.
      {85, 275.52, skip},
  };
  for (const Row& r : rows) {
    CAPTURE(r.z_km);
    const AtmosphereState s = us76().state(r.z_km * 1000.0);
    CHECK(std::abs(s.speed_of_sound_m_s - r.a_m_s) <= 0.5 * print_unit(r.a_m_s, 5));
    if (!std::isnan(r.mu)) CHECK(std::abs(s.dynamic_viscosity_Pa_s - r.mu) <= 0.5 * print_unit(r.mu, 5));
  }
  // At 86 km the standard's own formula, sqrt(gamma R* T_M / M0) with T_M = 186.946 K.
  CHECK(us76().state(86000.0).speed_of_sound_m_s ==
        Approx(std::sqrt(1.4 * 8314.32 * 186.946 / 28.9644)).epsilon(1e-5));
}

TEST_CASE("us76: Sutherland's law at sea level", "[atmosphere]") {
  // Table III, sea level: 1.7894e-5 Pa s; half a unit of the 5-figure print.
  CHECK(std::abs(sutherland_viscosity_Pa_s(288.15) - 1.7894e-5) <= 0.5e-9);
  CHECK(std::abs(us76().state(0.0).dynamic_viscosity_Pa_s - 1.7894e-5) <= 0.5e-9);
}

TEST_CASE("us76: temperature above 86 km", "[atmosphere][us76]") {
  struct Row {
    double z_km;
    double T_K;
    double tol_K;
  };
  const std::vector<Row> rows = {
      {86, 186.8673, 1e-9},   // T7 (Table 5), the isothermal segment 86-91 km
      {90, 186.8673, 1e-9},   // Table I prints 186.87
      {92, 186.96, 0.005},    // Table I, half a unit of 2 decimals
      {100, 195.08, 0.005},   // Table I
      {110, 240.0, 1e-9},     // T9 (Table 5)
      {120, 360.0, 1e-9},     // T10 (Table 5)
      {150, 634.39, 0.005},   // Table I
      {200, 854.56, 0.005},   // Table I
      {230, 915.78, 0.005},   // Table I
      {1000, 1000.00, 0.005}, // Table I prints 1000.00 (T -> T_inf = 1000 K)
  };
  for (const Row& r : rows) {
    CAPTURE(r.z_km);
    CHECK(std::abs(us76().state(r.z_km * 1000.0).temperature_K - r.T_K) <= r.tol_K);
  }
  // Two paths: the exponential segment written out here from Table 5's constants.
  for (double z_km : {125.0, 300.0, 500.0, 777.0}) {
    const double r0_km = 6356.766;
    const double xi = (z_km - 120.0) * (r0_km + 120.0) / (r0_km + z_km);
    const double T = 1000.0 - 640.0 * std::exp(-0.01875 * xi);
    CAPTURE(z_km);
    CHECK(us76().state(z_km * 1000.0).temperature_K == Approx(T).epsilon(1e-13));
  }
}

TEST_CASE("us76: density above 86 km, Table I", "[atmosphere][us76]") {
  struct Row {
    double z_km;
    double rho;  // 4 figures as printed
    int page;
  };
  const std::vector<Row> rows = {
      {86, 6.958e-6, 68},    {90, 3.416e-6, 68},    {92, 2.393e-6, 68},    {95, 1.393e-6, 68},
      {97, 9.685e-7, 68},    {100, 5.604e-7, 68},   {106, 1.954e-7, 68},   {110, 9.708e-8, 68},
      {116, 3.720e-8, 68},   {120, 2.222e-8, 68},   {130, 8.152e-9, 68},   {140, 3.831e-9, 68},
      {150, 2.076e-9, 69},   {175, 6.339e-10, 69},  {200, 2.541e-10, 69},  {230, 1.029e-10, 70},
      {250, 6.073e-11, 70},  {300, 1.916e-11, 70},  {400, 2.803e-12, 71},  {500, 5.215e-13, 72},
      {600, 1.137e-13, 72},  {700, 3.070e-14, 72},  {800, 1.136e-14, 72},  {850, 7.824e-15, 73},
      {900, 5.759e-15, 73},  {1000, 3.561e-15, 73},
  };
  for (const Row& r : rows) {
    CAPTURE(r.z_km, r.page);
    const double rho = us76().density_kg_m3(r.z_km * 1000.0);
    CHECK(std::abs(rho - r.rho) <= kUpperRhoPrintUnits * print_unit(r.rho, 4));
    CHECK(us76().state(r.z_km * 1000.0).density_kg_m3 == rho);
  }
}

TEST_CASE("us76: pressure above 86 km, Table I", "[atmosphere][us76]") {
  struct Row {
    double z_km;
    double p_Pa;  // 5 figures as printed
  };
  const std::vector<Row> rows = {
      {86, 3.7338e-1},  {92, 1.2887e-1},  {100, 3.2011e-2}, {115, 4.0096e-3}, {130, 1.2505e-3},
      {150, 4.5422e-4}, {175, 1.7936e-4}, {200, 8.4736e-5}, {230, 3.9276e-5}, {250, 2.4767e-5},
      {300, 8.7704e-6}, {400, 1.4518e-6}, {500, 3.0236e-7}, {600, 8.2130e-8}, {700, 3.1908e-8},
      {800, 1.7036e-8}, {900, 1.0873e-8}, {1000, 7.5138e-9},
  };
  for (const Row& r : rows) {
    CAPTURE(r.z_km);
    const double p = us76().state(r.z_km * 1000.0).pressure_Pa;
    if (r.z_km <= 500)
      CHECK(std::abs(p - r.p_Pa) <= kUpperPressurePrintUnits * print_unit(r.p_Pa, 5));
    else
      CHECK(p == Approx(r.p_Pa).epsilon(kUpperPressureRelTolAbove500km));
  }
}

TEST_CASE("us76: continuity at the layer boundaries and at 86 km", "[atmosphere][us76]") {
  auto jumps = [](double z) {
    const AtmosphereState below = us76().state(std::nextafter(z, 0.0));
    const AtmosphereState above = us76().state(z);
    struct {
      double T, p, rho, a;
    } j{above.temperature_K / below.temperature_K - 1, above.pressure_Pa / below.pressure_Pa - 1,
        above.density_kg_m3 / below.density_kg_m3 - 1, above.speed_of_sound_m_s / below.speed_of_sound_m_s - 1};
    return j;
  };
  // Geopotential layer bases: the closed form is continuous to rounding.
  for (double H : {11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0}) {
    const double z = geometric_of_geopotential(H);
    CAPTURE(H);
    const auto j = jumps(z);
    CHECK(std::abs(j.T) < 1e-12);
    CHECK(std::abs(j.p) < 1e-12);
    CHECK(std::abs(j.rho) < 1e-12);
    CHECK(std::abs(j.a) < 1e-12);
  }
  {
    // 86 km: the lower model meets the species model. The standard's 86 km number densities
    // (7 figures) and Table 8's M/M0 (6 figures) reproduce the lower model's n and M to about
    // 1e-5 (measured: p 1.1e-5, rho 8e-6, T 5e-7, a 2e-7).
    const auto j = jumps(86000.0);
    CHECK(std::abs(j.T) < 2e-6);
    CHECK(std::abs(j.p) < 2e-5);
    CHECK(std::abs(j.rho) < 2e-5);
    CHECK(std::abs(j.a) < 2e-6);
  }
  {
    // 110 km: the elliptical segment with the standard's 7-figure constants ends at
    // 239.9997 K against the linear segment's 240 K.
    const auto j = jumps(110000.0);
    CHECK(std::abs(j.T) < 2e-6);
    CHECK(std::abs(j.rho) < 1e-12);
  }
  for (double z_km : {91.0, 100.0, 115.0, 120.0}) {
    CAPTURE(z_km);
    const auto j = jumps(z_km * 1000.0);
    CHECK(std::abs(j.T) < 1e-12);
    CHECK(std::abs(j.p) < 1e-12);
    CHECK(std::abs(j.rho) < 1e-12);
  }
  {
    // 150 km: the standard starts atomic hydrogen here, n_H = 3.8e11 /m^3 in n = 5.2e16:
    // a step of 7e-6 in p and 3e-7 in rho, upward.
    const auto j = jumps(150000.0);
    CHECK(j.p > 0);
    CHECK(j.p < 1e-5);
    CHECK(j.rho > 0);
    CHECK(j.rho < 5e-7);
  }
}

TEST_CASE("us76: density decreases monotonically from 0 to 1000 km", "[atmosphere][us76]") {
  // 25 m steps: the smallest decrease per step (at 1000 km, scale height ~ 200 km) is
  // 1.2e-4, far above the 3e-7 upward step of hydrogen at 150 km.
  double previous = us76().density_kg_m3(0.0);
  bool monotone = true;
  double where = 0.0;
  for (int i = 1; i <= 40000; ++i) {
    const double z = 25.0 * i;
    const double rho = us76().density_kg_m3(z);
    if (!(rho < previous) && monotone) {
      monotone = false;
      where = z;
    }
    previous = rho;
  }
  CAPTURE(where);
  CHECK(monotone);
}

TEST_CASE("us76: the domain is -5 to 1000 km, and outside it InputError names the altitude", "[atmosphere][us76]") {
  const StandardAtmosphere1976& a = us76();
  CHECK(a.ceiling_m() == 1.0e6);
  CHECK(a.name() == "us76");
  CHECK_NOTHROW(a.density_kg_m3(0.0));
  CHECK_NOTHROW(a.density_kg_m3(1.0e6));
  // Below sea level the first layer continues; at -1 km: 294.65 K, 1.1393e5 Pa, 1.3470 kg/m^3
  // (standard-atmosphere tables, 5 figures; half a unit of the last).
  CHECK(a.state(-1000.0).temperature_K == Approx(294.65).epsilon(0).margin(5e-3));
  CHECK(a.state(-1000.0).pressure_Pa == Approx(1.1393e5).epsilon(0).margin(5.0));
  CHECK(a.density_kg_m3(-1000.0) == Approx(1.3470).epsilon(0).margin(5e-5));
  CHECK_NOTHROW(a.state(-5000.0));
  // Above the ceiling the density is that of vacuum (the Atmosphere contract); the state is not defined.
  CHECK(a.density_kg_m3(1.0e6 + 1.0) == 0.0);
  CHECK_THROWS_AS(a.state(1.0e6 + 1.0), capsule::InputError);
  for (double bad : {-5001.0, std::nan(""), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    CAPTURE(bad);
    CHECK_THROWS_AS(a.density_kg_m3(bad), capsule::InputError);
    CHECK_THROWS_AS(a.state(bad), capsule::InputError);
  }
  CHECK_THROWS_WITH(a.density_kg_m3(-5001.0), Catch::Contains("-5.001 km"));
  CHECK_THROWS_WITH(a.state(1.0e6 + 1.0), Catch::Contains("1000.001 km"));
  CHECK_THROWS_WITH(a.density_kg_m3(std::nan("")), Catch::Contains("nan"));
}

TEST_CASE("exponential: the report's closed form and its isothermal state", "[atmosphere][exponential]") {
  const ExponentialAtmosphere e;
  CHECK(e.rho0_kg_m3() == 1.3906);
  CHECK(e.scale_height_m() == 7163.0);
  CHECK(e.beta_per_m() == Approx(1.0 / 7163.0).epsilon(1e-15));
  CHECK(std::isinf(e.ceiling_m()));
  for (double h : {0.0, 20e3, 50e3, 90e3, 120e3}) {
    CAPTURE(h);
    const AtmosphereState s = e.state(h);
    CHECK(e.density_kg_m3(h) == Approx(1.3906 * std::exp(-h / 7163.0)).epsilon(1e-14));
    CHECK(s.density_kg_m3 == e.density_kg_m3(h));
    // Isothermal with this scale height: p = rho g H_scale with the report's g = 9.587 m/s^2.
    CHECK(s.pressure_Pa == Approx(s.density_kg_m3 * 9.587 * 7163.0).epsilon(1e-12));
    CHECK(s.temperature_K == Approx(9.587 * 7163.0 / (8314.32 / 28.9644)).epsilon(1e-12));
    CHECK(s.speed_of_sound_m_s == Approx(std::sqrt(1.4 * 9.587 * 7163.0)).epsilon(1e-12));
    CHECK(s.dynamic_viscosity_Pa_s == sutherland_viscosity_Pa_s(s.temperature_K));
  }
  CHECK_THROWS_AS(ExponentialAtmosphere(-1.0), capsule::InputError);
  CHECK_THROWS_AS(ExponentialAtmosphere(1.0, 0.0), capsule::InputError);
}

TEST_CASE("make_atmosphere: names", "[atmosphere]") {
  const std::unique_ptr<Atmosphere> us = make_atmosphere("us76");
  CHECK(us->name() == "us76");
  CHECK(us->ceiling_m() == 1.0e6);
  CHECK(us->density_kg_m3(100e3) == us76().density_kg_m3(100e3));  // shared tables
  CHECK(make_atmosphere("exponential")->name() == "exponential");
  CHECK_THROWS_AS(make_atmosphere("bad"), capsule::InputError);
  CHECK_THROWS_WITH(make_atmosphere("bad", "atmosphere"),
                    Catch::Contains("atmosphere: unknown atmosphere") && Catch::Contains("'bad'"));
}
