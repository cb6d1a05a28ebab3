#pragma once
// Mass properties of a closed, outward mesh: uniform solid (signed-tetrahedron sums) or
// uniform thin shell (exact per-triangle integrals). CGAL has no inertia function.
//
// Frames and units: body axes B, metres, kilograms; inertia tensors in kg m^2 about the
// stated point, I = integral of (|r|^2 1 - r r^T) dm.
#include <ostream>

#include <Eigen/Core>

#include "capsule/geometry/mesh.hpp"

namespace capsule::geometry {

/// Raw volume integrals of the region a closed outward mesh bounds (signed sums; a mesh
/// oriented inward gives a negative volume).
struct VolumeIntegrals {
  double volume_m3 = 0.0;
  Eigen::Vector3d first_moment_m4 = Eigen::Vector3d::Zero();   ///< integral of r dV, about the origin of B
  Eigen::Matrix3d second_moment_m5 = Eigen::Matrix3d::Zero();  ///< integral of r r^T dV, about the origin of B
};
/// Sums of signed tetrahedra (origin shifted to the bounding-box centre for accuracy).
VolumeIntegrals volume_integrals(const Mesh& mesh);

/// The same integrals over the surface: area, integral of r dA, integral of r r^T dA.
struct SurfaceIntegrals {
  double area_m2 = 0.0;
  Eigen::Vector3d first_moment_m3 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second_moment_m4 = Eigen::Matrix3d::Zero();
};
SurfaceIntegrals surface_integrals(const Mesh& mesh);

double surface_area_m2(const Mesh& mesh);
/// Signed enclosed volume, m^3.
double enclosed_volume_m3(const Mesh& mesh);

/// Either a total mass or a density; exactly one is positive.
struct MassSpec {
  double mass_kg = 0.0;
  double density = 0.0;  ///< kg/m^3 for a solid, kg/m^2 for a shell
};

struct MassProperties {
  double mass_kg = 0.0;
  Eigen::Vector3d centroid_B = Eigen::Vector3d::Zero();        ///< centre of mass, m
  Eigen::Matrix3d inertia_about_centroid = Eigen::Matrix3d::Zero();  ///< kg m^2, body axes
  Eigen::Vector3d principal_moments = Eigen::Vector3d::Zero();       ///< kg m^2, ascending
  Eigen::Matrix3d principal_axes_B = Eigen::Matrix3d::Identity();    ///< columns, unit
  /// Inertia about another point p (parallel-axis theorem).
  Eigen::Matrix3d inertia_about(const Eigen::Vector3d& p_B) const;
};
std::ostream& operator<<(std::ostream& os, const MassProperties& m);

/// Uniform solid. Throws capsule::InputError if the mass spec is not one positive finite
/// value, or the mesh encloses no positive volume (open or inward).
MassProperties solid_mass_properties(const Mesh& mesh, const MassSpec& spec);
/// Uniform thin shell (areal density or total mass).
MassProperties shell_mass_properties(const Mesh& mesh, const MassSpec& spec);

}  // namespace capsule::geometry
