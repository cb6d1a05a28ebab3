// Rigid transforms and the attitude convention of docs/notation.md.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "capsule/common/angles.hpp"
#include "capsule/geometry/transform.hpp"
#include "capsule/common/units.hpp"

using capsule::kPi;
using capsule::kDeg;
using namespace capsule::geometry;
constexpr double kRoundingTol = 1e-14;

TEST_CASE("transform: wind axes are orthonormal, right-handed, and match DESIGN.md", "[transform]") {
  for (double a : {-0.7, 0.0, 0.23, 1.9}) {
    for (double b : {-0.4, 0.0, 0.3}) {
      CAPTURE(a, b);
      const Eigen::Matrix3d R = body_from_wind(a, b);
      CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < kRoundingTol);
      CHECK(R.determinant() == Approx(1.0).epsilon(kRoundingTol));
      CHECK((R.col(0) - velocity_direction_B(a, b)).norm() < kRoundingTol);
      CHECK((R.col(2) - Eigen::Vector3d(-std::sin(a), 0.0, std::cos(a))).norm() < kRoundingTol);
    }
  }
  // alpha = 90 deg: the capsule moves along +z_B.
  CHECK((velocity_direction_B(kPi / 2, 0.0) - Eigen::Vector3d::UnitZ()).norm() < kRoundingTol);
}

TEST_CASE("transform: pitch_about rotates nose-up about +y_B and keeps the pivot", "[transform]") {
  const Eigen::Vector3d pivot(-1.145, 0.0, 0.038);
  const RigidTransform X = pitch_about(0.25, pivot);
  CHECK((X * pivot - pivot).norm() < kRoundingTol);
  // Right-handed about +y_B: x_B turns toward -z of the frame before the rotation. The air's
  // velocity, fixed in space, then reads alpha = +angle in the new body axes: a positive
  // pitch raises the angle of attack.
  const Eigen::Vector3d nose = X * (pivot + Eigen::Vector3d::UnitX()) - pivot;
  CHECK((nose - Eigen::Vector3d(std::cos(0.25), 0.0, -std::sin(0.25))).norm() < kRoundingTol);
  CHECK((X.linear().transpose() * Eigen::Vector3d::UnitX() - velocity_direction_B(0.25, 0.0)).norm() < kRoundingTol);
}

TEST_CASE("units: degrees come back as written", "[units]") {
  // deg -> rad -> deg rounds: 30 comes back as 29.999999999999996 by plain division.
  for (double d : {30.0, 0.1, 0.3, 14.0, -12.5, 179.9, 1e-3, 45.0, 90.0, 180.0, 13.2}) {
    CAPTURE(d);
    CHECK(capsule::degrees_as_given(d * kDeg) == d);
  }
  CHECK(capsule::degrees_as_given(0.0) == 0.0);
  // A range's third step of 0.1 (0.30000000000000004) is 0.3 to two ulps of its radians.
  CHECK(capsule::degrees_as_given((0.1 + 0.1 + 0.1) * kDeg) == 0.3);
  CHECK(capsule::degrees_text(30 * kDeg) == "30");
  CHECK(capsule::degrees_text(0.3 * kDeg) == "0.3");
  // Radians no short decimal gives come back as plain rad * 180 / pi, to rounding.
  const double r = 0.28547193857;
  CHECK(capsule::degrees_as_given(r) == Approx(r / kDeg).epsilon(1e-15));
}
