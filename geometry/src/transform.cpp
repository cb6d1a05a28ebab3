#include "capsule/geometry/transform.hpp"

#include <cmath>

#include "capsule/common/error.hpp"

namespace capsule::geometry {

Eigen::Vector3d velocity_direction_B(double alpha_rad, double beta_rad) {
  const double ca = std::cos(alpha_rad), sa = std::sin(alpha_rad), cb = std::cos(beta_rad), sb = std::sin(beta_rad);
  return {ca * cb, sb, sa * cb};
}

Eigen::Matrix3d body_from_wind(double alpha_rad, double beta_rad) {
  const double ca = std::cos(alpha_rad), sa = std::sin(alpha_rad), cb = std::cos(beta_rad), sb = std::sin(beta_rad);
  Eigen::Matrix3d R;
  R.col(0) << ca * cb, sb, sa * cb;
  R.col(1) << -ca * sb, cb, -sa * sb;
  R.col(2) << -sa, 0.0, ca;
  return R;
}

RigidTransform pitch_about(double angle_rad, const Eigen::Vector3d& pivot_B) {
  RigidTransform X = RigidTransform::Identity();
  X.translate(pivot_B);
  X.rotate(Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitY()));
  X.translate(-pivot_B);
  return X;
}

Mesh transformed(const Mesh& mesh, const RigidTransform& dest_from_src) {
  Mesh out = mesh;
  for (auto& v : out.vertices_B) v = dest_from_src * v;
  return out;
}

Mesh scaled(const Mesh& mesh, double factor) {
  if (!std::isfinite(factor) || factor <= 0.0) throw InputError("scale factor must be positive and finite");
  Mesh out = mesh;
  for (auto& v : out.vertices_B) v *= factor;
  return out;
}

}  // namespace capsule::geometry
