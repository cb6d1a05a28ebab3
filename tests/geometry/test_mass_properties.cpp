// Mass properties against closed forms: a box exactly, and sphere, cylinder and cone in
// the limit of refinement (inscribed facets converge at second order).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/geometry/mass_properties.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/geometry/transform.hpp"
#include "simple_meshes.hpp"

using capsule::kPi;
using namespace capsule::geometry;

namespace {

struct Closed {
  double volume, centroid_x, I_axial, I_transverse;  // inertia per unit density about the centroid
};

// Textbook closed forms (e.g. Meriam & Kraige, appendix D), per unit density.
Closed sphere_exact(double R) {
  const double V = 4.0 / 3 * kPi * R * R * R;
  return {V, -R, 0.4 * V * R * R, 0.4 * V * R * R};
}
Closed cylinder_exact(double R, double h) {
  const double V = kPi * R * R * h;
  return {V, -h / 2, 0.5 * V * R * R, V * (3 * R * R + h * h) / 12};
}
Closed cone_exact(double R, double h) {  // apex at the nose, base aft
  const double V = kPi * R * R * h / 3;
  return {V, -0.75 * h, 0.3 * V * R * R, V * (3 * R * R / 20 + 3 * h * h / 80)};
}

struct Errors {
  double volume, centroid, axial, transverse;
};
Errors errors(const Mesh& m, const Closed& c, double length_scale) {
  const auto mp = solid_mass_properties(m, MassSpec{0.0, 1.0});
  return {std::abs(mp.mass_kg - c.volume) / c.volume, std::abs(mp.centroid_B.x() - c.centroid_x) / length_scale,
          std::abs(mp.inertia_about_centroid(0, 0) - c.I_axial) / c.I_axial,
          std::abs(mp.inertia_about_centroid(1, 1) - c.I_transverse) / c.I_transverse};
}

}  // namespace

TEST_CASE("mass: unit-density box is exact to rounding", "[mass]") {
  constexpr double kRoundingTol = 1e-12;
  const double a = 2.0, b = 3.0, c = 5.0;
  const Mesh m = capsule::test::box(a, b, c, Eigen::Vector3d(10, -20, 30));  // far from the origin
  const auto mp = solid_mass_properties(m, MassSpec{0.0, 7.0});
  const double mass = 7.0 * a * b * c;
  CHECK(mp.mass_kg == Approx(mass).epsilon(kRoundingTol));
  CHECK(mp.centroid_B.x() == Approx(11.0).epsilon(kRoundingTol));
  CHECK(mp.centroid_B.y() == Approx(-18.5).epsilon(kRoundingTol));
  CHECK(mp.centroid_B.z() == Approx(32.5).epsilon(kRoundingTol));
  CHECK(mp.inertia_about_centroid(0, 0) == Approx(mass * (b * b + c * c) / 12).epsilon(kRoundingTol));
  CHECK(mp.inertia_about_centroid(1, 1) == Approx(mass * (a * a + c * c) / 12).epsilon(kRoundingTol));
  CHECK(mp.inertia_about_centroid(2, 2) == Approx(mass * (a * a + b * b) / 12).epsilon(kRoundingTol));
  CHECK(std::abs(mp.inertia_about_centroid(0, 1)) < kRoundingTol * mass);
  // Parallel axis: about a corner, I_xx = m (b^2 + c^2) / 3.
  CHECK(mp.inertia_about(Eigen::Vector3d(10, -20, 30))(0, 0) == Approx(mass * (b * b + c * c) / 3).epsilon(kRoundingTol));
  // A given total mass instead of a density.
  CHECK(solid_mass_properties(m, MassSpec{42.0, 0.0}).inertia_about_centroid(0, 0) ==
        Approx(42.0 * (b * b + c * c) / 12).epsilon(kRoundingTol));
}

TEST_CASE("mass: sphere, cylinder and cone converge to closed forms at second order", "[mass][convergence]") {
  // Default-like resolution: within 0.5 % (inscribed facets, error ~ (pi/N)^2 scale);
  // refinement 64 -> 128 -> 256 must show order 2 (accepted in [1.8, 2.2]).
  constexpr double kFineTol = 2e-3;
  constexpr double kOrderLo = 1.8, kOrderHi = 2.2;
  struct Case {
    const char* name;
    std::string preset;
    ShapeValues values;
    Closed exact;
    double scale;
  };
  const std::vector<Case> cases = {
      {"sphere R=0.7", "sphere", {{"radius", 0.7}}, sphere_exact(0.7), 0.7},
      {"cylinder R=0.5 h=2", "disc", {{"radius", 0.5}, {"thickness", 2.0}}, cylinder_exact(0.5, 2.0), 2.0},
      {"cone 25 deg L=1.5", "cone", {{"cone-half-angle-deg", 25.0}, {"length", 1.5}},
       cone_exact(1.5 * std::tan(25 * kPi / 180), 1.5), 1.5},
  };
  for (const auto& c : cases) {
    CAPTURE(c.name);
    const Profile profile = make_profile(c.preset, c.values);
    Errors prev{};
    for (int n : {64, 128, 256}) {
      const Errors e = errors(revolve(profile, Resolution{n, 0.0}), c.exact, c.scale);
      CAPTURE(n, e.volume, e.centroid, e.axial, e.transverse);
      if (n == 256) {
        CHECK(e.volume < kFineTol);
        CHECK(e.axial < kFineTol);
        CHECK(e.transverse < kFineTol);
        CHECK(e.centroid < kFineTol);
      }
      if (n > 64) {
        for (auto [now, before] : {std::pair{e.volume, prev.volume}, {e.axial, prev.axial}, {e.transverse, prev.transverse}}) {
          const double order = std::log2(before / now);
          CAPTURE(order);
          CHECK(order > kOrderLo);
          CHECK(order < kOrderHi);
        }
      }
      prev = e;
    }
  }
}

TEST_CASE("mass: Gemini mesh against its exact profile, and a thin shell of a sphere", "[mass]") {
  constexpr double kDefaultResolutionTol = 5e-3;
  const Profile gem = make_profile("gemini");
  const ProfileProperties exact = gem.properties();
  const Mesh m = revolve(gem);
  const auto solid = solid_mass_properties(m, MassSpec{0.0, 1.0});
  CHECK(solid.mass_kg == Approx(exact.volume_m3).epsilon(kDefaultResolutionTol));
  CHECK(solid.centroid_B.x() == Approx(exact.volume_centroid_x_m).epsilon(kDefaultResolutionTol));
  CHECK(std::abs(solid.centroid_B.y()) < 1e-12);
  CHECK(std::abs(solid.centroid_B.z()) < 1e-12);
  CHECK(solid.inertia_about_centroid(0, 0) == Approx(exact.solid_axial_per_density).epsilon(kDefaultResolutionTol));
  CHECK(solid.inertia_about_centroid(1, 1) == Approx(exact.solid_transverse_per_density).epsilon(kDefaultResolutionTol));
  CHECK(solid.inertia_about_centroid(2, 2) == Approx(exact.solid_transverse_per_density).epsilon(kDefaultResolutionTol));
  const auto shell = shell_mass_properties(m, MassSpec{0.0, 1.0});
  CHECK(shell.mass_kg == Approx(exact.area_m2).epsilon(kDefaultResolutionTol));
  CHECK(shell.centroid_B.x() == Approx(exact.surface_centroid_x_m).epsilon(kDefaultResolutionTol));
  CHECK(shell.inertia_about_centroid(0, 0) == Approx(exact.shell_axial_per_density).epsilon(kDefaultResolutionTol));
  CHECK(shell.inertia_about_centroid(1, 1) == Approx(exact.shell_transverse_per_density).epsilon(kDefaultResolutionTol));

  // Thin spherical shell: I = (2/3) m R^2.
  const double R = 1.2;
  const auto sph = shell_mass_properties(generate_shape("sphere", {{"radius", R}}), MassSpec{10.0, 0.0});
  CHECK(sph.principal_moments(0) == Approx(2.0 / 3 * 10.0 * R * R).epsilon(kDefaultResolutionTol));
  CHECK(sph.principal_moments(2) == Approx(2.0 / 3 * 10.0 * R * R).epsilon(kDefaultResolutionTol));
}

TEST_CASE("mass: rigid motion moves the centroid and rotates the inertia", "[mass][transform]") {
  constexpr double kRoundingTol = 1e-10;
  const Mesh m = capsule::test::box(1.0, 2.0, 3.0);
  const auto before = solid_mass_properties(m, MassSpec{0.0, 1.0});
  const RigidTransform X = pitch_about(0.3, Eigen::Vector3d(0.2, 0.1, -0.4));
  const auto after = solid_mass_properties(transformed(m, X), MassSpec{0.0, 1.0});
  CHECK((after.centroid_B - X * before.centroid_B).norm() < kRoundingTol);
  const Eigen::Matrix3d R = X.linear();
  CHECK((after.inertia_about_centroid - R * before.inertia_about_centroid * R.transpose()).norm() < kRoundingTol);
}

TEST_CASE("mass: bad mass specs and open meshes are input errors", "[mass]") {
  const Mesh m = capsule::test::box();
  CHECK_THROWS_AS(solid_mass_properties(m, MassSpec{0.0, 0.0}), capsule::InputError);
  CHECK_THROWS_AS(solid_mass_properties(m, MassSpec{1.0, 1.0}), capsule::InputError);
  CHECK_THROWS_AS(solid_mass_properties(m, MassSpec{-1.0, 0.0}), capsule::InputError);
  CHECK_THROWS_AS(solid_mass_properties(m, MassSpec{std::nan(""), 0.0}), capsule::InputError);
  Mesh inverted = m;
  for (auto& t : inverted.triangles) std::swap(t[1], t[2]);
  CHECK_THROWS_AS(solid_mass_properties(inverted, MassSpec{1.0, 0.0}), capsule::InputError);
}
