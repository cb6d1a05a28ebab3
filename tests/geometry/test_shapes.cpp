// Parametric shapes: exact profile properties, mesh convergence to them, preset dimensions.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/geometry/mass_properties.hpp"
#include "capsule/geometry/shapes.hpp"
#include "../input_error_flag.hpp"

using capsule::kPi;
using namespace capsule::geometry;
using Catch::Matchers::Contains;

namespace {

double rel_err(double value, double exact) { return std::abs(value - exact) / std::abs(exact); }

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  for (const auto& p : shape_presets()) names.push_back(p.name);
  return names;
}

}  // namespace

TEST_CASE("shapes: closed-form segment area and volume agree with quadrature", "[shapes]") {
  // Two independent paths: Pappus / Green closed forms against 64-point Gauss-Legendre of
  // smooth integrands; agreement to rounding.
  constexpr double kTwoPathTol = 1e-12;
  for (const auto& name : preset_names()) {
    for (const ShapeValues& v : {ShapeValues{}, name == "gemini" ? ShapeValues{{"shoulder-radius", 0.1}} : ShapeValues{}}) {
      const Profile profile = make_profile(name, v);
      for (const auto& seg : profile.segments()) {
        CAPTURE(name, seg.name);
        const SegmentIntegrals q = seg.quadrature_integrals();
        CHECK(q.area == Approx(seg.closed_form_area_m2()).epsilon(kTwoPathTol));
        // Flat discs add no volume; compare those with a margin of the profile's scale.
        CHECK(q.volume == Approx(seg.closed_form_volume_m3()).epsilon(kTwoPathTol).margin(1e-15));
      }
    }
  }
}

TEST_CASE("shapes: exact properties of simple solids match textbook closed forms", "[shapes]") {
  constexpr double kRoundingTol = 1e-12;  // quadrature of trigonometric polynomials: exact to rounding
  SECTION("sphere R = 1.3") {
    const double R = 1.3;
    const auto p = make_profile("sphere", {{"radius", R}}).properties();
    CHECK(p.area_m2 == Approx(4 * kPi * R * R).epsilon(kRoundingTol));
    CHECK(p.volume_m3 == Approx(4.0 / 3 * kPi * R * R * R).epsilon(kRoundingTol));
    CHECK(p.volume_centroid_x_m == Approx(-R).epsilon(kRoundingTol));
    const double V = p.volume_m3;
    CHECK(p.solid_axial_per_density == Approx(0.4 * V * R * R).epsilon(kRoundingTol));
    CHECK(p.solid_transverse_per_density == Approx(0.4 * V * R * R).epsilon(kRoundingTol));
    CHECK(p.shell_axial_per_density == Approx(2.0 / 3 * p.area_m2 * R * R).epsilon(kRoundingTol));
  }
  SECTION("cone: half-angle 20 deg, length 2") {
    const double h = 2.0, R = h * std::tan(20 * kPi / 180);
    const auto p = make_profile("cone", {{"cone-half-angle-deg", 20.0}, {"length", h}}).properties();
    const double V = kPi * R * R * h / 3;
    CHECK(p.volume_m3 == Approx(V).epsilon(kRoundingTol));
    CHECK(p.area_m2 == Approx(kPi * R * std::hypot(R, h) + kPi * R * R).epsilon(kRoundingTol));
    CHECK(p.volume_centroid_x_m == Approx(-0.75 * h).epsilon(kRoundingTol));
    CHECK(p.solid_axial_per_density == Approx(0.3 * V * R * R).epsilon(kRoundingTol));
    CHECK(p.solid_transverse_per_density == Approx(V * (3 * R * R / 20 + 3 * h * h / 80)).epsilon(kRoundingTol));
  }
  SECTION("disc as a cylinder: radius 0.5, thickness 2") {
    const double R = 0.5, h = 2.0;
    const auto p = make_profile("disc", {{"radius", R}, {"thickness", h}}).properties();
    const double V = kPi * R * R * h;
    CHECK(p.volume_m3 == Approx(V).epsilon(kRoundingTol));
    CHECK(p.volume_centroid_x_m == Approx(-h / 2).epsilon(kRoundingTol));
    CHECK(p.solid_axial_per_density == Approx(0.5 * V * R * R).epsilon(kRoundingTol));
    CHECK(p.solid_transverse_per_density == Approx(V * (3 * R * R + h * h) / 12).epsilon(kRoundingTol));
  }
  SECTION("spherical cap: area 2 pi R h + base, volume pi h^2 (3R - h)/3") {
    const double R = 3.658, a = 1.143, h = R - std::sqrt(R * R - a * a);
    const auto p = make_profile("spherical-cap").properties();
    CHECK(p.area_m2 == Approx(2 * kPi * R * h + kPi * a * a).epsilon(kRoundingTol));
    CHECK(p.volume_m3 == Approx(kPi * h * h * (3 * R - h) / 3).epsilon(kRoundingTol));
  }
}

TEST_CASE("shapes: Gemini preset has the dimensions derived in docs/shapes.md", "[shapes][gemini]") {
  const Profile gem = make_profile("gemini");
  const auto& segs = gem.segments();
  REQUIRE(segs.size() == 3);  // cap, hull cone, flat tail (sharp shoulder)
  constexpr double kPrintTol = 5e-4;  // the derivation prints 3-4 significant digits
  // Shoulder plane at the cap's sag R_s - sqrt(R_s^2 - 1.143^2) = 0.18316 m for R_s = 3.658 m
  // (docs/shapes.md): the closed form is the reference, a 3-digit s = 0.182 a check.
  const double sag = 3.658 - std::sqrt(3.658 * 3.658 - 1.143 * 1.143);
  CHECK(segs[0].end().s_m == Approx(sag).epsilon(1e-14));
  CHECK(segs[0].end().s_m == Approx(0.182).margin(1.5e-3));
  CHECK(segs[0].end().r_m == Approx(1.143).margin(1e-12));
  // Cap half-angle asin(1.143 / 3.658) = 18.21 deg.
  const auto& cap = std::get<Arc>(segs[0].shape);
  CHECK(cap.psi_end_rad * 180 / kPi == Approx(18.21).margin(0.005));
  // Hull-line half-angle atan((1.143 - 0.40) / (3.35 - 0.182)) = 13.2 deg: the shadow onset.
  const MeridianPoint a = segs[1].begin(), b = segs[1].end();
  CHECK(std::atan2(a.r_m - b.r_m, b.s_m - a.s_m) * 180 / kPi == Approx(13.2).margin(0.05));
  CHECK(b.s_m == 3.35);
  CHECK(b.r_m == 0.40);
  CHECK(gem.max_radius_m() == Approx(1.143).margin(1e-12));
  CHECK(gem.length_m() == Approx(3.35).margin(1e-12));
  // The cap's centre of curvature lies 0.308 m behind the tail (docs/shapes.md).
  CHECK(cap.centre.s_m - 3.35 == Approx(0.308).margin(kPrintTol));
}

TEST_CASE("shapes: a shoulder torus is tangent to its neighbours", "[shapes]") {
  // The normal angle is continuous across both ends of the torus (a G1 profile), for
  // variant B (tangent to the hull line through the tail corner) and variant A.
  constexpr double kTangencyTol = 1e-9;  // rad; closed-form tangency, rounding only
  for (const std::string name : {"gemini", "gemini-stepped", "apollo", "orion", "sphere-cone"}) {
    for (double r_sh : {0.02, 0.1, 0.3}) {
      CAPTURE(name, r_sh);
      const Profile p = make_profile(name, {{"shoulder-radius", r_sh}});
      const auto& segs = p.segments();
      auto direction = [](const ProfileSegment& s, double t) {  // tangent angle of the meridian
        const double dt = 1e-7;
        const MeridianPoint p0 = s.at(std::max(0.0, t - dt)), p1 = s.at(std::min(1.0, t + dt));
        return std::atan2(p1.r_m - p0.r_m, p1.s_m - p0.s_m);
      };
      bool found = false;
      for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
        if (segs[i].part != Part::shoulder && segs[i + 1].part != Part::shoulder) continue;
        found = true;
        CAPTURE(segs[i].name, segs[i + 1].name);
        CHECK(std::abs(direction(segs[i], 1.0) - direction(segs[i + 1], 0.0)) < 1e-5);  // finite-difference slope
        if (segs[i].is_arc() && segs[i + 1].is_arc())
          CHECK(std::abs(std::get<Arc>(segs[i].shape).psi_end_rad - std::get<Arc>(segs[i + 1].shape).psi_begin_rad) <
                kTangencyTol);
      }
      CHECK(found);
      // The torus reaches the maximum radius.
      CHECK(p.max_radius_m() == Approx(make_profile(name).max_radius_m()).epsilon(1e-12));
    }
  }
}

TEST_CASE("shapes: every preset's mesh matches its exact area and volume", "[shapes][convergence]") {
  // Issue 2: within 0.5 % at the default resolution.
  constexpr double kDefaultResolutionTol = 5e-3;
  for (const auto& name : preset_names()) {
    CAPTURE(name);
    const Profile profile = make_profile(name);
    const ProfileProperties exact = profile.properties();
    const Mesh mesh = revolve(profile);
    const double area = surface_area_m2(mesh), volume = enclosed_volume_m3(mesh);
    CAPTURE(mesh.num_triangles(), area, exact.area_m2, volume, exact.volume_m3);
    CHECK(rel_err(area, exact.area_m2) < kDefaultResolutionTol);
    CHECK(rel_err(volume, exact.volume_m3) < kDefaultResolutionTol);
    // Inscribed facets: the mesh never exceeds the exact surface.
    CHECK(area <= exact.area_m2 * (1 + 1e-12));
    CHECK(volume <= exact.volume_m3 * (1 + 1e-12));
    REQUIRE(mesh.parts.size() == mesh.num_triangles());
  }
}

TEST_CASE("shapes: faceting error falls at second order under refinement", "[shapes][convergence]") {
  // Chordal error of an inscribed polygon is O(h^2); halving h must divide the error by
  // about 4. Accept a measured order in [1.8, 2.2]: the ratio tends to 4 only as h -> 0.
  constexpr double kOrderLo = 1.8, kOrderHi = 2.2;
  for (const auto& name : preset_names()) {
    const Profile profile = make_profile(name);
    const ProfileProperties exact = profile.properties();
    double prev_area_err = 0.0, prev_vol_err = 0.0;
    for (int n : {64, 128, 256}) {
      const Mesh mesh = revolve(profile, Resolution{n, 0.0});
      const double ea = rel_err(surface_area_m2(mesh), exact.area_m2);
      const double ev = rel_err(enclosed_volume_m3(mesh), exact.volume_m3);
      if (prev_area_err > 0.0) {
        const double order_a = std::log2(prev_area_err / ea), order_v = std::log2(prev_vol_err / ev);
        CAPTURE(name, n, ea, ev, order_a, order_v);
        // Shapes made only of flat faces along the meridian (cone, disc) have no meridian
        // chord error; their error is the azimuthal one alone, still second order.
        CHECK(order_a > kOrderLo);
        CHECK(order_a < kOrderHi);
        CHECK(order_v > kOrderLo);
        CHECK(order_v < kOrderHi);
      }
      prev_area_err = ea;
      prev_vol_err = ev;
    }
  }
}

TEST_CASE("shapes: resolution controls", "[shapes]") {
  SECTION("default Gemini is fine enough for aerodynamics") {
    const Mesh m = generate_shape("gemini");
    CHECK(m.num_triangles() > 35'000);
    CHECK(m.num_triangles() < 50'000);
    CHECK(m.part_counts().at(Part::heat_shield) > 0);
    CHECK(m.part_counts().at(Part::afterbody) > 0);
    CHECK(m.part_counts().at(Part::base) > 0);
    CHECK(m.part_counts().count(Part::shoulder) == 0);  // sharp shoulder by default
  }
  SECTION("--max-edge bounds every edge") {
    for (double M : {0.05, 0.2, 0.5}) {
      const Mesh m = generate_shape("gemini", {}, Resolution{0, M});
      CAPTURE(M);
      CHECK(max_edge_length(m) <= M * (1 + 1e-12));
      CHECK(max_edge_length(m) > 0.5 * M);  // and does not over-refine
    }
  }
  SECTION("a torus gets at least 8 meridian steps") {
    const Mesh m = generate_shape("gemini", {{"shoulder-radius", 0.01}}, Resolution{16, 0.0});
    // 8 steps x 16 azimuthal quads x 2 triangles
    CHECK(m.part_counts().at(Part::shoulder) >= 8u * 16 * 2);
  }
  SECTION("invalid resolutions are input errors") {
    CHECK_THROWS_AS(generate_shape("sphere", {}, Resolution{2, 0.0}), capsule::InputError);
    CHECK_THROWS_AS(generate_shape("sphere", {}, Resolution{0, -1.0}), capsule::InputError);
    CHECK_THROWS_AS(generate_shape("sphere", {}, Resolution{0, std::nan("")}), capsule::InputError);
    // Too fine to allocate: refused before any allocation, not an overflow or bad_alloc.
    CHECK_THROWS_WITH(generate_shape("gemini", {}, Resolution{0, 1e-9}), Contains("resolution too fine"));
    CHECK_THROWS_WITH(generate_shape("gemini", {}, Resolution{1'000'000, 0.0}), Contains("resolution too fine"));
  }
}

TEST_CASE("shapes: impossible parameters are input errors that say why", "[shapes]") {
  CHECK_THROWS_WITH(make_profile("gemin"), Contains("unknown shape 'gemin'"));
  CHECK(flag_of([] { make_profile("sphere", {{"shoulder-radius", 0.1}}); }) == "--shoulder-radius");
  CHECK(flag_of([] { make_profile("gemini", {{"shoulder-radius", 1.2}}); }) == "--shoulder-radius");
  CHECK_THROWS_WITH(make_profile("gemini", {{"shoulder-radius", 1.2}}), Contains("must be smaller than max-radius"));
  CHECK(flag_of([] { make_profile("gemini", {{"nose-radius", 1.0}}); }) == "--nose-radius");
  CHECK(flag_of([] { make_profile("sphere", {{"radius", -1.0}}); }) == "--radius");
  CHECK(flag_of([] { make_profile("sphere", {{"radius", std::nan("")}}); }) == "--radius");
  CHECK(flag_of([] { make_profile("cone", {{"cone-half-angle-deg", 95.0}}); }) == "--cone-half-angle-deg");
  CHECK_THROWS_AS(make_profile("gemini", {{"length", 0.1}}), capsule::InputError);
  CHECK_THROWS_AS(make_profile("apollo", {{"afterbody-length", 10.0}}), capsule::InputError);
}

TEST_CASE("shapes: a growing shoulder radius shrinks the cap and keeps the diameter", "[shapes]") {
  // The what-if runs over the shoulder radius rest on this: the torus takes over the
  // cap's rim (sin phi_t = (R_max - r_sh)/(R_n - r_sh) falls), the diameter stays 2.286 m.
  double prev_cap_deg = 90.0, prev_shoulder_area = -1.0;
  for (double r : {0.0, 0.05, 0.1, 0.2, 0.3}) {
    const Profile p = make_profile("gemini", {{"shoulder-radius", r}});
    const double cap_deg = std::get<Arc>(p.segments()[0].shape).psi_end_rad * 180 / kPi;
    const double expected_deg = std::asin((1.143 - r) / (3.658 - r)) * 180 / kPi;
    double shoulder_area = 0.0;
    for (const auto& seg : p.segments())
      if (seg.part == Part::shoulder) shoulder_area += seg.closed_form_area_m2();
    CAPTURE(r, cap_deg, shoulder_area);
    CHECK(cap_deg == Approx(expected_deg).epsilon(1e-14));
    CHECK(cap_deg < prev_cap_deg);
    CHECK(shoulder_area > prev_shoulder_area);
    CHECK(p.max_radius_m() == Approx(1.143).epsilon(1e-14));
    prev_cap_deg = cap_deg;
    prev_shoulder_area = shoulder_area;
  }
}

#include "capsule/geometry/mesh_check.hpp"
#include "expected_check.hpp"

TEST_CASE("shapes: every preset is a valid solid at the default resolution (CGAL checks)", "[shapes][check]") {
  for (const auto& name : preset_names()) {
    for (const ShapeValues& v : {ShapeValues{}, name.starts_with("gemini") ? ShapeValues{{"shoulder-radius", 0.05}}
                                                                           : ShapeValues{}}) {
      const Mesh mesh = generate_shape(name, v);
      const MeshCheck c = check_mesh(mesh);
      CAPTURE(name, c);
      capsule::test::require_clean_solid(c);
    }
  }
}
