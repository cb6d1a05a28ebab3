#pragma once
// Rigid transforms, named destination_from_source (pbrt's renderFromObject; Drake's
// X_AB): p_A = A_from_B * p_B.
#include <Eigen/Geometry>

#include "capsule/geometry/mesh.hpp"

namespace capsule::geometry {

using RigidTransform = Eigen::Isometry3d;

/// Rotation taking free-stream axes to body axes for angle of attack alpha and sideslip
/// beta (radians): body_from_wind * x_W = v_B / |v_B| = (cos a cos b, sin b, sin a cos b),
/// with the wind axes of docs/notation.md (y_W = (-cos a sin b, cos b, -sin a sin b),
/// z_W = (-sin a, 0, cos a)).
Eigen::Matrix3d body_from_wind(double alpha_rad, double beta_rad);

/// Unit velocity of the body relative to the air, body axes: (cos a cos b, sin b, sin a cos b).
Eigen::Vector3d velocity_direction_B(double alpha_rad, double beta_rad);

/// A rotation about the body y axis by `angle_rad` (positive nose-up, right-handed about
/// +y_B) about the point `pivot_B`.
RigidTransform pitch_about(double angle_rad, const Eigen::Vector3d& pivot_B);

/// Applies `dest_from_src` to every vertex. Orientation is preserved (a rigid transform
/// has determinant +1).
Mesh transformed(const Mesh& mesh, const RigidTransform& dest_from_src);

/// Multiplies every coordinate by `factor` (> 0): unit conversion, model scale.
Mesh scaled(const Mesh& mesh, double factor);

}  // namespace capsule::geometry
