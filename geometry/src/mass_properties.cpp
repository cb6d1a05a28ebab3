#include "capsule/geometry/mass_properties.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "capsule/common/error.hpp"

namespace capsule::geometry {
namespace {

Eigen::Vector3d bbox_centre(const Mesh& mesh) {
  if (mesh.vertices_B.empty()) return Eigen::Vector3d::Zero();
  const Bounds b = bounds(mesh);
  return 0.5 * (b.min_B + b.max_B);
}

// Moves integrals taken about `o` to the origin of B.
Eigen::Matrix3d shift_second_moment(const Eigen::Matrix3d& S_o, const Eigen::Vector3d& M_o, double V,
                                    const Eigen::Vector3d& o) {
  // r = o + u: int r r^T = int u u^T + o M^T + M o^T + V o o^T
  return S_o + o * M_o.transpose() + M_o * o.transpose() + V * o * o.transpose();
}

Eigen::Matrix3d inertia_from_second_moment(const Eigen::Matrix3d& S) {
  return S.trace() * Eigen::Matrix3d::Identity() - S;
}

double mass_from(const MassSpec& spec, double measure, const char* what_measure) {
  const bool has_mass = spec.mass_kg != 0.0, has_density = spec.density != 0.0;
  if (has_mass == has_density) throw InputError("mass", "give exactly one of a mass or a density");
  const double v = has_mass ? spec.mass_kg : spec.density;
  if (!std::isfinite(v) || v <= 0.0)
    throw InputError(has_mass ? "mass" : "density", "must be positive and finite (got " + number_text(v) + ")");
  if (!(measure > 0.0))
    throw InputError(std::string("the mesh has no positive ") + what_measure +
                     " (is it closed and outward? see 'capsule mesh check')");
  return has_mass ? v : v * measure;
}

MassProperties finish(double mass, double measure, const Eigen::Vector3d& first, const Eigen::Matrix3d& second) {
  MassProperties m;
  m.mass_kg = mass;
  const double rho = mass / measure;
  m.centroid_B = first / measure;
  const Eigen::Matrix3d S_c = second - measure * m.centroid_B * m.centroid_B.transpose();
  m.inertia_about_centroid = rho * inertia_from_second_moment(S_c);
  m.inertia_about_centroid = 0.5 * (m.inertia_about_centroid + m.inertia_about_centroid.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m.inertia_about_centroid);
  m.principal_moments = eig.eigenvalues();
  m.principal_axes_B = eig.eigenvectors();
  return m;
}

}  // namespace

namespace {

/// The measure of the triangles' elements about `o` and its first and second moments there: for
/// the element of corners a, b, c (relative to o) of measure w, w (a + b + c) / k1 and
/// w / k2 (a a^T + b b^T + c c^T + s s^T), s = a + b + c. The tetrahedron (o, a, b, c) has
/// k1 = 4, k2 = 20; the triangle k1 = 3, k2 = 12.
struct Moments {
  double measure = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
};

/// The elements of the two integrals: the tetrahedron (o, a, b, c) and the triangle (a, b, c),
/// their measure and the divisors of their moments (Moments).
struct Tetrahedra {
  static constexpr double k1 = 4.0, k2 = 20.0;
  static double measure(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    return a.dot(b.cross(c)) / 6.0;
  }
};
struct Triangles {
  static constexpr double k1 = 3.0, k2 = 12.0;
  static double measure(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    return 0.5 * (b - a).cross(c - a).norm();
  }
};

/// The moments about the origin of B, summed about the bounding-box centre o (for accuracy).
/// The element is a type, so that its measure inlines and its divisors are constants.
template <class Element>
Moments element_moments(const Mesh& mesh) {
  const Eigen::Vector3d o = bbox_centre(mesh);
  Moments m;
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
    const Eigen::Vector3d a = mesh.corner(f, 0) - o, b = mesh.corner(f, 1) - o, c = mesh.corner(f, 2) - o;
    const double w = Element::measure(a, b, c);
    const Eigen::Vector3d sum = a + b + c;
    m.measure += w;
    m.first += w * sum / Element::k1;
    m.second += w / Element::k2 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
  }
  m.second = shift_second_moment(m.second, m.first, m.measure, o);
  m.first += m.measure * o;
  return m;
}

}  // namespace

VolumeIntegrals volume_integrals(const Mesh& mesh) {
  const Moments m = element_moments<Tetrahedra>(mesh);
  return {m.measure, m.first, m.second};
}

SurfaceIntegrals surface_integrals(const Mesh& mesh) {
  const Moments m = element_moments<Triangles>(mesh);
  return {m.measure, m.first, m.second};
}

double surface_area_m2(const Mesh& mesh) {
  double A = 0.0;
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f) A += 0.5 * mesh.doubled_area_normal(f).norm();
  return A;
}

double enclosed_volume_m3(const Mesh& mesh) { return volume_integrals(mesh).volume_m3; }

Eigen::Matrix3d MassProperties::inertia_about(const Eigen::Vector3d& p_B) const {
  const Eigen::Vector3d d = centroid_B - p_B;
  return inertia_about_centroid + mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

std::ostream& operator<<(std::ostream& os, const MassProperties& m) {
  return os << "MassProperties{mass " << m.mass_kg << " kg, centroid [" << m.centroid_B.transpose()
            << "] m, principal moments [" << m.principal_moments.transpose() << "] kg m^2}";
}

MassProperties solid_mass_properties(const Mesh& mesh, const MassSpec& spec) {
  const VolumeIntegrals I = volume_integrals(mesh);
  const double mass = mass_from(spec, I.volume_m3, "enclosed volume");
  return finish(mass, I.volume_m3, I.first_moment_m4, I.second_moment_m5);
}

MassProperties shell_mass_properties(const Mesh& mesh, const MassSpec& spec) {
  const SurfaceIntegrals I = surface_integrals(mesh);
  const double mass = mass_from(spec, I.area_m2, "surface area");
  return finish(mass, I.area_m2, I.first_moment_m3, I.second_moment_m4);
}

}  // namespace capsule::geometry
