#include "capsule/geometry/profile.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"

namespace capsule::geometry {
namespace {


// 16-point Gauss-Legendre nodes and weights on [-1, 1] (Abramowitz & Stegun 25.4.30).
constexpr std::array<double, 8> kGaussX = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                                           0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                                           0.9445750230732326, 0.9894009349916499};
constexpr std::array<double, 8> kGaussW = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                                           0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                                           0.0622535239386479, 0.0271524594117541};
// Sub-intervals per segment: the arc integrands are trigonometric polynomials of degree
// <= 5 over at most pi, so 4 x 16 points leave an error far below rounding.
constexpr int kQuadratureSubintervals = 4;

struct Derivative {
  double ds = 0.0;
  double dr = 0.0;
};

Derivative derivative_at(const ProfileSegment& seg, double t) {
  if (const Arc* a = std::get_if<Arc>(&seg.shape)) {
    const double dpsi = a->psi_end_rad - a->psi_begin_rad;
    const double psi = a->psi_begin_rad + t * dpsi;
    return {a->radius_m * std::sin(psi) * dpsi, a->radius_m * std::cos(psi) * dpsi};
  }
  const Line& l = std::get<Line>(seg.shape);
  return {l.end.s_m - l.begin.s_m, l.end.r_m - l.begin.r_m};
}

SegmentIntegrals quadrature(const ProfileSegment& seg) {
  SegmentIntegrals out;
  const double h = 1.0 / kQuadratureSubintervals;
  for (int k = 0; k < kQuadratureSubintervals; ++k) {
    const double mid = (k + 0.5) * h;
    for (std::size_t i = 0; i < kGaussX.size(); ++i) {
      for (double sign : {-1.0, 1.0}) {
        const double t = mid + sign * kGaussX[i] * h / 2;
        const double w = kGaussW[i] * h / 2;
        const MeridianPoint p = seg.at(t);
        const Derivative d = derivative_at(seg, t);
        const double dl = std::hypot(d.ds, d.dr);
        const double s = p.s_m, r = p.r_m;
        // Surface: dA = 2 pi r dl.
        out.area += w * 2 * kPi * r * dl;
        out.area_s += w * 2 * kPi * r * s * dl;
        out.area_s2 += w * 2 * kPi * r * s * s * dl;
        out.area_r2 += w * 2 * kPi * r * r * r * dl;
        // Volume by Green's theorem over the meridian region (clockwise traversal):
        // V = pi int r^2 ds, int s dV = pi int s r^2 ds, int s^2 dV = pi int s^2 r^2 ds,
        // int r^2 dV = (pi / 2) int r^4 ds.
        out.volume += w * kPi * r * r * d.ds;
        out.volume_s += w * kPi * s * r * r * d.ds;
        out.volume_s2 += w * kPi * s * s * r * r * d.ds;
        out.volume_r2 += w * kPi / 2 * r * r * r * r * d.ds;
      }
    }
  }
  return out;
}

std::string describe(const MeridianPoint& p) {
  std::ostringstream os;
  os << "(s = " << p.s_m << " m, r = " << p.r_m << " m)";
  return os.str();
}

}  // namespace

SegmentIntegrals& SegmentIntegrals::operator+=(const SegmentIntegrals& o) {
  area += o.area;
  area_s += o.area_s;
  area_s2 += o.area_s2;
  area_r2 += o.area_r2;
  volume += o.volume;
  volume_s += o.volume_s;
  volume_s2 += o.volume_s2;
  volume_r2 += o.volume_r2;
  return *this;
}

MeridianPoint ProfileSegment::at(double t) const {
  if (const Arc* a = std::get_if<Arc>(&shape)) {
    const double psi = a->psi_begin_rad + t * (a->psi_end_rad - a->psi_begin_rad);
    return {a->centre.s_m - a->radius_m * std::cos(psi), a->centre.r_m + a->radius_m * std::sin(psi)};
  }
  const Line& l = std::get<Line>(shape);
  return {l.begin.s_m + t * (l.end.s_m - l.begin.s_m), l.begin.r_m + t * (l.end.r_m - l.begin.r_m)};
}

MeridianPoint ProfileSegment::begin() const { return at(0.0); }
MeridianPoint ProfileSegment::end() const { return at(1.0); }

double ProfileSegment::length_m() const {
  if (const Arc* a = std::get_if<Arc>(&shape)) return a->radius_m * (a->psi_end_rad - a->psi_begin_rad);
  const Line& l = std::get<Line>(shape);
  return std::hypot(l.end.s_m - l.begin.s_m, l.end.r_m - l.begin.r_m);
}

double ProfileSegment::turning_rad() const {
  if (const Arc* a = std::get_if<Arc>(&shape)) return a->psi_end_rad - a->psi_begin_rad;
  return 0.0;
}

double ProfileSegment::closed_form_area_m2() const {
  if (const Arc* a = std::get_if<Arc>(&shape)) {
    // A = 2 pi rho [r_c (psi1 - psi0) - rho (cos psi1 - cos psi0)]
    const double rho = a->radius_m, rc = a->centre.r_m;
    return 2 * kPi * rho *
           (rc * (a->psi_end_rad - a->psi_begin_rad) - rho * (std::cos(a->psi_end_rad) - std::cos(a->psi_begin_rad)));
  }
  const Line& l = std::get<Line>(shape);
  return kPi * (l.begin.r_m + l.end.r_m) * length_m();  // frustum lateral area
}

double ProfileSegment::closed_form_volume_m3() const {
  if (const Arc* a = std::get_if<Arc>(&shape)) {
    // V = pi int r^2 ds with r = r_c + rho sin psi, ds = rho sin psi dpsi.
    const double rho = a->radius_m, rc = a->centre.r_m;
    auto F = [&](double psi) {
      const double c = std::cos(psi);
      return -rc * rc * c + 2 * rc * rho * (psi / 2 - std::sin(2 * psi) / 4) + rho * rho * (-c + c * c * c / 3);
    };
    return kPi * rho * (F(a->psi_end_rad) - F(a->psi_begin_rad));
  }
  const Line& l = std::get<Line>(shape);
  const double r0 = l.begin.r_m, r1 = l.end.r_m;
  return kPi * (l.end.s_m - l.begin.s_m) * (r0 * r0 + r0 * r1 + r1 * r1) / 3;
}

SegmentIntegrals ProfileSegment::quadrature_integrals() const { return quadrature(*this); }

SegmentIntegrals ProfileSegment::integrals() const {
  SegmentIntegrals out = quadrature(*this);
  out.area = closed_form_area_m2();
  out.volume = closed_form_volume_m3();
  return out;
}

Profile::Profile(std::vector<ProfileSegment> segments) : segments_(std::move(segments)) {
  if (segments_.empty()) throw InputError("profile has no segments");
  double scale = 0.0;
  for (const auto& seg : segments_) {
    scale = std::max({scale, std::abs(seg.begin().s_m), std::abs(seg.end().s_m), seg.begin().r_m, seg.end().r_m});
  }
  const double tol = 1e-9 * std::max(scale, 1e-3);
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const auto& seg = segments_[i];
    const std::string who = "profile segment " + std::to_string(i) + " (" + seg.name + ")";
    if (!(seg.length_m() > tol)) throw InputError(who + " has zero or negative length");
    if (const Arc* a = std::get_if<Arc>(&seg.shape)) {
      if (!(a->radius_m > 0.0) || !(a->psi_end_rad > a->psi_begin_rad))
        throw InputError(who + " is not a convex arc traversed nose to tail");
    }
    for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      const MeridianPoint p = seg.at(t);
      if (!std::isfinite(p.s_m) || !std::isfinite(p.r_m) || p.r_m < -tol)
        throw InputError(who + " reaches a negative or non-finite radius at " + describe(p));
    }
    if (i > 0) {
      const MeridianPoint a = segments_[i - 1].end(), b = seg.begin();
      if (std::hypot(a.s_m - b.s_m, a.r_m - b.r_m) > tol)
        throw InputError(who + " does not start where the previous one ends: " + describe(b) + " vs " + describe(a));
    }
  }
  if (std::abs(segments_.front().begin().r_m) > tol) throw InputError("profile does not start on the axis");
  if (std::abs(segments_.back().end().r_m) > tol) throw InputError("profile does not end on the axis");
}

double Profile::max_radius_m() const {
  double r = 0.0;
  for (const auto& seg : segments_) {
    r = std::max({r, seg.begin().r_m, seg.end().r_m});
    if (const Arc* a = std::get_if<Arc>(&seg.shape)) {
      if (a->psi_begin_rad < kPi / 2 && a->psi_end_rad > kPi / 2) r = std::max(r, a->centre.r_m + a->radius_m);
    }
  }
  return r;
}

double Profile::length_m() const {
  double lo = 0.0, hi = 0.0;
  for (const auto& seg : segments_) {
    for (int k = 0; k <= 64; ++k) {
      const double s = seg.at(k / 64.0).s_m;
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
  }
  return hi - lo;
}

SegmentIntegrals Profile::integrals() const {
  SegmentIntegrals total;
  for (const auto& seg : segments_) total += seg.integrals();
  return total;
}

ProfileProperties Profile::properties() const {
  const SegmentIntegrals I = integrals();
  ProfileProperties p;
  p.area_m2 = I.area;
  p.volume_m3 = I.volume;
  const double s_area = I.area_s / I.area;
  const double s_vol = I.volume_s / I.volume;
  p.surface_centroid_x_m = -s_area;
  p.volume_centroid_x_m = -s_vol;
  p.max_radius_m = max_radius_m();
  p.length_m = length_m();
  // Solid: I_axial = int r^2 dV; I_transverse(origin) = int s^2 dV + (1/2) int r^2 dV.
  p.solid_axial_per_density = I.volume_r2;
  p.solid_transverse_per_density = I.volume_s2 + I.volume_r2 / 2 - I.volume * s_vol * s_vol;
  p.shell_axial_per_density = I.area_r2;
  p.shell_transverse_per_density = I.area_s2 + I.area_r2 / 2 - I.area * s_area * s_area;
  return p;
}

std::ostream& operator<<(std::ostream& os, const Profile& profile) {
  os << "Profile{";
  for (const auto& seg : profile.segments()) {
    os << "\n  " << seg.name << " [" << to_string(seg.part) << "] " << (seg.is_arc() ? "arc" : "line") << " from "
       << describe(seg.begin()) << " to " << describe(seg.end());
  }
  return os << "\n}";
}

// ---------------------------------------------------------------------------------------
// Revolution.

namespace {

int meridian_steps(const ProfileSegment& seg, double step_m, double max_turn_rad) {
  const double by_length = std::ceil(seg.length_m() / step_m - 1e-9);
  const double by_turn = seg.is_arc() ? std::ceil(seg.turning_rad() / max_turn_rad - 1e-9) : 1.0;
  int n = static_cast<int>(std::max({1.0, by_length, by_turn}));
  if (seg.is_arc() && seg.part == Part::shoulder) n = std::max(n, kMinTorusSteps);
  return n;
}

}  // namespace

Mesh revolve(const Profile& profile, const Resolution& resolution) {
  const double r_max = profile.max_radius_m();
  double n_phi_d = resolution.azimuthal_segments;
  double step_m = 0.0;
  if (resolution.max_edge_m != 0.0) {
    if (!std::isfinite(resolution.max_edge_m) || resolution.max_edge_m <= 0.0)
      throw InputError("max_edge", "must be a positive length in metres (got " + number_text(resolution.max_edge_m) + ")");
    // Quad sides <= M / sqrt(2) keep the diagonals <= M as well.
    const double side = resolution.max_edge_m / std::sqrt(2.0);
    n_phi_d = std::max(8.0, std::ceil(2 * kPi * r_max / side));
    step_m = side;
  } else {
    if (n_phi_d < 3) throw InputError("segments", "must be at least 3 (got " + std::to_string(resolution.azimuthal_segments) + ")");
    step_m = 2 * kPi * r_max / n_phi_d;
  }
  // Estimate the size in double before any integer conversion or allocation.
  double station_estimate = 1.0;
  for (const auto& seg : profile.segments()) {
    const double by_turn = seg.is_arc() ? seg.turning_rad() / (2 * kPi / std::max(n_phi_d, 8.0)) + 1 : 1.0;
    station_estimate += std::max({1.0, std::ceil(seg.length_m() / step_m), by_turn});
  }
  const double triangles = 2.0 * n_phi_d * station_estimate;
  if (!(triangles <= kMaxRevolvedTriangles))
    throw InputError("resolution too fine: about " + std::to_string(static_cast<long long>(std::min(triangles, 9e18))) +
                     " triangles (more than " + std::to_string(static_cast<long long>(kMaxRevolvedTriangles)) +
                     "); raise --max-edge or lower --segments");
  const int n_phi = static_cast<int>(n_phi_d);
  const double max_turn = 2 * kPi / std::max(n_phi, 8);

  // Meridian stations: (point, part of the interval that ends at it).
  std::vector<MeridianPoint> stations;
  std::vector<Part> interval_part;
  stations.push_back(profile.segments().front().begin());
  for (const auto& seg : profile.segments()) {
    const int n = meridian_steps(seg, step_m, max_turn);
    for (int k = 1; k <= n; ++k) {
      stations.push_back(k == n ? seg.end() : seg.at(static_cast<double>(k) / n));
      interval_part.push_back(seg.part);
    }
  }
  const double pole_tol = 1e-12 * std::max(r_max, 1e-3);

  Mesh mesh;
  std::vector<std::vector<std::uint32_t>> ring(stations.size());
  std::vector<double> cos_phi(n_phi), sin_phi(n_phi);
  for (int j = 0; j < n_phi; ++j) {
    cos_phi[j] = std::cos(2 * kPi * j / n_phi);
    sin_phi[j] = std::sin(2 * kPi * j / n_phi);
  }
  for (std::size_t k = 0; k < stations.size(); ++k) {
    const MeridianPoint p = stations[k];
    if (p.r_m <= pole_tol) {
      ring[k].assign(n_phi, static_cast<std::uint32_t>(mesh.vertices_B.size()));
      mesh.vertices_B.emplace_back(-p.s_m, 0.0, 0.0);
    } else {
      for (int j = 0; j < n_phi; ++j) {
        ring[k].push_back(static_cast<std::uint32_t>(mesh.vertices_B.size()));
        mesh.vertices_B.emplace_back(-p.s_m, p.r_m * cos_phi[j], p.r_m * sin_phi[j]);
      }
    }
  }
  // Quad (a = ring k, j), (b = ring k, j+1), (c = ring k+1, j+1), (d = ring k+1, j):
  // triangles (a, d, c) and (a, c, b) are outward for a clockwise meridian traversal.
  for (std::size_t k = 0; k + 1 < stations.size(); ++k) {
    const bool pole_here = stations[k].r_m <= pole_tol;
    const bool pole_next = stations[k + 1].r_m <= pole_tol;
    if (pole_here && pole_next) continue;
    for (int j = 0; j < n_phi; ++j) {
      const int jn = (j + 1) % n_phi;
      const std::uint32_t a = ring[k][j], b = ring[k][jn], c = ring[k + 1][jn], d = ring[k + 1][j];
      if (!pole_next) {
        mesh.triangles.push_back({a, d, c});
        mesh.parts.push_back(interval_part[k]);
      }
      if (!pole_here) {
        mesh.triangles.push_back({a, c, b});
        mesh.parts.push_back(interval_part[k]);
      }
    }
  }
  return mesh;
}

}  // namespace capsule::geometry
