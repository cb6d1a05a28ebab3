#pragma once
// Axisymmetric profiles: a chain of segments in the meridian half-plane, revolved about
// the body x axis into a watertight, outward triangle mesh.
//
// Meridian coordinates: s = distance aft of the nose along the axis (x_B = -s), r = radius
// (>= 0), metres. A profile starts on the axis at the nose and ends on the axis at the
// tail, running over the top (s forward-to-aft, body on its right when s points right and
// r up). Each segment carries its part tag.
//
// Exact properties: every segment knows its exact surface area and enclosed-volume
// contribution in closed form (Pappus / Green), and its moments (centroids, inertia) by
// Gauss-Legendre quadrature of a polynomial (line) or trigonometric polynomial (arc)
// integrand, exact to rounding.
#include <ostream>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "capsule/geometry/mesh.hpp"

namespace capsule::geometry {

struct MeridianPoint {
  double s_m = 0.0;  ///< axial distance aft of the nose
  double r_m = 0.0;  ///< radius
};

/// Circular arc (spherical cap, torus, rear sphere). Its points are
/// centre + radius * (-cos psi, sin psi) for psi from psi_begin to psi_end, where psi is the
/// angle of the outward normal from the forward axis (-s) toward +r: 0 = facing forward,
/// pi/2 = radial, pi = facing aft. psi_end > psi_begin (convex arc traversed nose-to-tail).
struct Arc {
  MeridianPoint centre;
  double radius_m = 0.0;
  double psi_begin_rad = 0.0;
  double psi_end_rad = 0.0;
};

/// Straight meridian segment: cone frustum (s and r change), cylinder (r fixed), flat
/// disc or annulus (s fixed).
struct Line {
  MeridianPoint begin;
  MeridianPoint end;
};

/// Exact integrals over the surface swept by one segment (full revolution), metres.
struct SegmentIntegrals {
  double area = 0.0;         ///< integral of dA, m^2
  double area_s = 0.0;       ///< integral of s dA, m^3
  double area_s2 = 0.0;      ///< integral of s^2 dA, m^4
  double area_r2 = 0.0;      ///< integral of r^2 dA, m^4
  double volume = 0.0;       ///< signed contribution to the enclosed volume, m^3
  double volume_s = 0.0;     ///< ... to the integral of s dV, m^4
  double volume_s2 = 0.0;    ///< ... to the integral of s^2 dV, m^5
  double volume_r2 = 0.0;    ///< ... to the integral of r^2 dV, m^5
  SegmentIntegrals& operator+=(const SegmentIntegrals& o);
};

struct ProfileSegment {
  std::variant<Arc, Line> shape;
  Part part = Part::other;
  std::string name;  ///< e.g. "heat-shield cap", "shoulder torus"

  MeridianPoint begin() const;
  MeridianPoint end() const;
  /// Point at parameter t in [0, 1] (uniform in psi for arcs, in length for lines).
  MeridianPoint at(double t) const;
  double length_m() const;
  bool is_arc() const { return std::holds_alternative<Arc>(shape); }
  /// Turning of the outward normal along the segment, rad (0 for lines).
  double turning_rad() const;
  /// Exact area and volume in closed form; moments by quadrature (exact to rounding).
  SegmentIntegrals integrals() const;
  /// Every integral by Gauss-Legendre quadrature (4 x 16 points), area and volume too:
  /// the second path against which the closed forms are tested.
  SegmentIntegrals quadrature_integrals() const;
  /// Closed-form area and volume only (Pappus; Green's theorem), for cross-checks.
  double closed_form_area_m2() const;
  double closed_form_volume_m3() const;
};

/// Exact properties of the solid of revolution and its surface.
struct ProfileProperties {
  double area_m2 = 0.0;
  double volume_m3 = 0.0;
  double surface_centroid_x_m = 0.0;  ///< body axes (x_B = -s)
  double volume_centroid_x_m = 0.0;   ///< body axes
  double max_radius_m = 0.0;
  double length_m = 0.0;              ///< axial extent
  /// Inertia of a uniform solid about its centroid, per unit density (m^5): axial (about x_B),
  /// transverse (about any axis through the centroid normal to x_B).
  double solid_axial_per_density = 0.0;
  double solid_transverse_per_density = 0.0;
  /// Inertia of a uniform thin shell about the shell's area centroid, per unit areal density (m^4).
  double shell_axial_per_density = 0.0;
  double shell_transverse_per_density = 0.0;
};

class Profile {
 public:
  /// Validates the chain: starts and ends on the axis, consecutive segments meet (to
  /// 1e-9 of the profile's size), radii non-negative, every segment of positive length.
  /// Throws capsule::InputError naming the segment otherwise. Zero-length segments (a
  /// shoulder torus of radius 0) are to be left out by the caller.
  explicit Profile(std::vector<ProfileSegment> segments);

  const std::vector<ProfileSegment>& segments() const { return segments_; }
  double max_radius_m() const;
  double length_m() const;
  SegmentIntegrals integrals() const;
  ProfileProperties properties() const;

 private:
  std::vector<ProfileSegment> segments_;
};

std::ostream& operator<<(std::ostream& os, const Profile& profile);

/// How finely to revolve a profile.
struct Resolution {
  /// Azimuthal segments. The meridian is divided so panels stay near square at the maximum
  /// radius (step 2 pi R_max / N), arcs also turn at most 2 pi / N per step, tori get at
  /// least 8 steps.
  int azimuthal_segments = 180;
  /// If > 0, overrides azimuthal_segments: every triangle edge is at most this long, m.
  double max_edge_m = 0.0;
};
inline constexpr int kMinTorusSteps = 8;
/// The largest mesh revolve() makes (about 3 GB of vertices and indices).
inline constexpr double kMaxRevolvedTriangles = 5e7;

/// Revolves the profile into a closed, manifold, outward mesh; each triangle tagged with
/// its segment's part; a single vertex at each pole. Throws capsule::InputError for an
/// invalid resolution (fewer than 3 azimuthal segments, non-positive or non-finite edge,
/// more than kMaxRevolvedTriangles triangles).
Mesh revolve(const Profile& profile, const Resolution& resolution = {});

}  // namespace capsule::geometry
