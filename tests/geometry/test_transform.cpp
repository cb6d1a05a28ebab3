// Rigid transforms and the attitude convention of docs/notation.md.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "capsule/geometry/transform.hpp"

using namespace capsule::geometry;
constexpr double kPi = std::numbers::pi;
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
