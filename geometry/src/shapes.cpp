#include "capsule/geometry/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <set>
#include <sstream>

#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"

namespace capsule::geometry {
namespace {

/// A shape parameter's case-layer field: its name with '_' for '-' ("nose-radius" -> "nose_radius").
std::string field_of(std::string name) {
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}


// Parameter values of one preset: defaults, then the user's overrides.
class Params {
 public:
  Params(const ShapePreset& preset, const ShapeValues& overrides) : preset_(preset), given_(overrides) {
    for (const auto& p : preset.parameters) values_[p.name] = p.default_value;
    for (const auto& [name, value] : overrides) {
      if (!values_.count(name)) {
        std::string known;
        for (const auto& p : preset.parameters) known += (known.empty() ? "" : ", ") + p.name;
        throw InputError(field_of(name), "shape '" + preset.name + "' has no such parameter (its parameters: " + known + ")");
      }
      if (!std::isfinite(value)) throw InputError(field_of(name), "must be a finite number");
      values_[name] = value;
    }
  }
  double operator()(const std::string& name) const { return values_.at(name); }
  bool given(const std::string& name) const { return given_.count(name) > 0; }
  /// A length that must be > 0 (or >= 0 when `allow_zero`).
  double length(const std::string& name, bool allow_zero = false) const {
    const double v = values_.at(name);
    if (v < 0.0 || (!allow_zero && v == 0.0))
      fail(name, std::string("must be ") + (allow_zero ? "non-negative" : "positive") + " (got " + number_text(v) + " m)");
    return v;
  }
  /// An angle in degrees, strictly inside (lo, hi), returned in radians.
  double angle(const std::string& name, double lo_deg, double hi_deg) const {
    const double v = values_.at(name);
    if (!(v > lo_deg && v < hi_deg))
      fail(name, "must lie strictly between " + number_text(lo_deg) + " and " + number_text(hi_deg) + " deg (got " +
                     number_text(v) + ")");
    return v * kDeg;
  }
  [[noreturn]] void fail(const std::string& why) const { throw InputError("shape '" + preset_.name + "': " + why); }
  /// An error about parameter `name`'s value (its field: the name with '_' for '-').
  [[noreturn]] void fail(const std::string& name, const std::string& why) const {
    throw InputError(field_of(name), "shape '" + preset_.name + "': " + why);
  }

 private:
  const ShapePreset& preset_;
  const ShapeValues& given_;
  std::map<std::string, double> values_;
};

ProfileSegment line(MeridianPoint a, MeridianPoint b, Part part, std::string name) {
  return {Line{a, b}, part, std::move(name)};
}
ProfileSegment arc(MeridianPoint centre, double radius, double psi0, double psi1, Part part, std::string name) {
  return {Arc{centre, radius, psi0, psi1}, part, std::move(name)};
}

// Heat-shield cap of radius R_n and a shoulder torus of radius r_sh tangent to it
// (sin phi_t = (R_max - r_sh) / (R_n - r_sh), docs/shapes.md), reaching R_max at
// psi = 90 deg. The torus ends where its outward normal is at psi_end; with r_sh = 0 the
// shoulder is a sharp corner at (sag, R_max). `psi_end_of` gives psi_end from the torus.
struct Forebody {
  std::vector<ProfileSegment> segments;
  MeridianPoint end;
};

struct Torus {
  MeridianPoint centre;
  double radius;
  double psi_begin;
};

Forebody forebody(const Params& P, double R_n, double R_max, double r_sh,
                  const std::function<double(const Torus&)>& psi_end_of) {
  if (!(R_n > R_max)) P.fail("nose-radius", "must exceed max-radius (a cap cannot reach a radius beyond its sphere's)");
  if (!(r_sh < R_max)) P.fail("shoulder-radius", "must be smaller than max-radius");
  const double phi_t = std::asin((R_max - r_sh) / (R_n - r_sh));
  Forebody fb;
  fb.segments.push_back(arc({R_n, 0.0}, R_n, 0.0, phi_t, Part::heat_shield, "heat-shield cap"));
  if (r_sh == 0.0) {
    fb.end = fb.segments.back().end();
    return fb;
  }
  const Torus torus{{R_n - (R_n - r_sh) * std::cos(phi_t), R_max - r_sh}, r_sh, phi_t};
  const double psi_end = psi_end_of(torus);
  if (!(psi_end > phi_t)) P.fail("the shoulder torus cannot reach the afterbody tangentially");
  fb.segments.push_back(arc(torus.centre, r_sh, phi_t, psi_end, Part::shoulder, "shoulder torus"));
  fb.end = fb.segments.back().end();
  return fb;
}

// Normal angle at which the tangent from the torus passes through the point T (beyond the
// torus): (T - C) x d + r_sh = 0 with d = (sin psi, cos psi), i.e.
// ds cos psi - dr sin psi = -r_sh; the root with the tangent running toward T.
double psi_tangent_to_point(const Params& P, const Torus& t, MeridianPoint T) {
  const double ds = T.s_m - t.centre.s_m, dr = T.r_m - t.centre.r_m;
  const double R = std::hypot(ds, dr);
  if (!(R > t.radius)) P.fail("the tail corner lies inside the shoulder torus");
  return std::acos(-t.radius / R) - std::atan2(dr, ds);
}

double psi_fixed(double psi) { return psi; }

Profile gemini(const Params& P) {
  const double R_n = P.length("nose-radius"), R_max = P.length("max-radius"), r_sh = P.length("shoulder-radius", true);
  const double L = P.length("length"), r_tail = P.length("tail-radius", true);
  const MeridianPoint tail{L, r_tail};
  Forebody fb = forebody(P, R_n, R_max, r_sh, [&](const Torus& t) { return psi_tangent_to_point(P, t, tail); });
  if (!(tail.s_m > fb.end.s_m) || !(tail.r_m < fb.end.r_m))
    P.fail("the tail corner (--length, --tail-radius) must lie aft of the shoulder and inside the maximum radius");
  auto segs = std::move(fb.segments);
  segs.push_back(line(fb.end, tail, Part::afterbody, "afterbody hull cone"));
  if (r_tail > 0.0) segs.push_back(line(tail, {L, 0.0}, Part::base, "flat tail"));
  return Profile(std::move(segs));
}

Profile gemini_stepped(const Params& P) {
  const double R_n = P.length("nose-radius"), R_max = P.length("max-radius"), r_sh = P.length("shoulder-radius", true);
  const double delta = P.angle("cone-half-angle-deg", 0.0, 90.0);
  const double r_rcs = P.length("rcs-radius"), s_rcs = P.length("rcs-aft-station");
  const double L = P.length("length"), r_tail = P.length("tail-radius", true);
  Forebody fb = forebody(P, R_n, R_max, r_sh, [&](const Torus&) { return psi_fixed(kPi / 2 + delta); });
  if (!(r_rcs < fb.end.r_m)) P.fail("rcs-radius", "must be smaller than the shoulder's radius");
  const MeridianPoint cabin_end{fb.end.s_m + (fb.end.r_m - r_rcs) / std::tan(delta), r_rcs};
  if (!(s_rcs > cabin_end.s_m)) P.fail("rcs-aft-station", "must lie aft of the cabin cone's end");
  if (!(L > s_rcs)) P.fail("length", "must exceed rcs-aft-station");
  if (!(r_tail <= r_rcs)) P.fail("tail-radius", "must not exceed rcs-radius");
  auto segs = std::move(fb.segments);
  segs.push_back(line(fb.end, cabin_end, Part::afterbody, "cabin cone"));
  segs.push_back(line(cabin_end, {s_rcs, r_rcs}, Part::afterbody, "RCS cylinder"));
  segs.push_back(line({s_rcs, r_rcs}, {L, r_tail}, Part::afterbody, "R&R frustum"));
  if (r_tail > 0.0) segs.push_back(line({L, r_tail}, {L, 0.0}, Part::base, "flat tail"));
  return Profile(std::move(segs));
}

// Apollo-type (Tudat's Capsule): cap, torus to the afterbody cone of half-angle delta and
// axial length l, rear spherical cap of radius r_end / cos(delta) tangent to the cone.
Profile apollo_type(const Params& P) {
  const double R_n = P.length("nose-radius"), R_max = P.length("max-radius"), r_sh = P.length("shoulder-radius", true);
  const double delta = P.angle("afterbody-half-angle-deg", 0.0, 90.0);
  const double l = P.length("afterbody-length");
  Forebody fb = forebody(P, R_n, R_max, r_sh, [&](const Torus&) { return psi_fixed(kPi / 2 + delta); });
  const MeridianPoint rim{fb.end.s_m + l, fb.end.r_m - l * std::tan(delta)};
  if (!(rim.r_m > 0.0)) P.fail("the afterbody cone reaches the axis before --afterbody-length");
  const double R_b = rim.r_m / std::cos(delta);
  auto segs = std::move(fb.segments);
  segs.push_back(line(fb.end, rim, Part::afterbody, "afterbody cone"));
  segs.push_back(arc({rim.s_m - R_b * std::sin(delta), 0.0}, R_b, kPi / 2 + delta, kPi, Part::base, "rear spherical cap"));
  return Profile(std::move(segs));
}

Profile sphere(const Params& P) {
  const double R = P.length("radius");
  return Profile({arc({R, 0.0}, R, 0.0, kPi / 2, Part::heat_shield, "front hemisphere"),
                  arc({R, 0.0}, R, kPi / 2, kPi, Part::afterbody, "rear hemisphere")});
}

// Sphere-cone (Viking / Stardust type): spherical nose tangent to a cone of half-angle
// theta, shoulder torus from the cone round to a flat base.
Profile sphere_cone(const Params& P) {
  const double R_n = P.length("nose-radius"), R_b = P.length("max-radius"), r_sh = P.length("shoulder-radius", true);
  const double theta = P.angle("cone-half-angle-deg", 0.0, 90.0);
  if (!(r_sh < R_b)) P.fail("shoulder-radius", "must be smaller than max-radius");
  const double psi_c = kPi / 2 - theta;  // outward normal of the cone
  const MeridianPoint nose_end{R_n - R_n * std::cos(psi_c), R_n * std::sin(psi_c)};
  // Along the cone, r grows by sin(theta) per metre; it meets the torus where the torus's
  // normal equals the cone's.
  const double r_torus_start = (R_b - r_sh) + r_sh * std::sin(psi_c);
  const double t = (r_torus_start - nose_end.r_m) / std::sin(theta);
  if (!(t > 0.0)) P.fail("the spherical nose reaches the shoulder before the cone starts (reduce --nose-radius)");
  const MeridianPoint cone_end{nose_end.s_m + t * std::cos(theta), r_torus_start};
  std::vector<ProfileSegment> segs;
  segs.push_back(arc({R_n, 0.0}, R_n, 0.0, psi_c, Part::heat_shield, "spherical nose"));
  segs.push_back(line(nose_end, cone_end, Part::heat_shield, "forebody cone"));
  MeridianPoint base_rim = cone_end;
  if (r_sh > 0.0) {
    const MeridianPoint c{cone_end.s_m + r_sh * std::cos(psi_c), R_b - r_sh};
    segs.push_back(arc(c, r_sh, psi_c, kPi, Part::shoulder, "shoulder torus"));
    base_rim = segs.back().end();
  }
  segs.push_back(line(base_rim, {base_rim.s_m, 0.0}, Part::base, "flat base"));
  return Profile(std::move(segs));
}

Profile cone(const Params& P) {
  const double theta = P.angle("cone-half-angle-deg", 0.0, 90.0), L = P.length("length");
  const MeridianPoint rim{L, L * std::tan(theta)};
  return Profile({line({0.0, 0.0}, rim, Part::heat_shield, "cone"), line(rim, {L, 0.0}, Part::base, "flat base")});
}

Profile disc(const Params& P) {
  const double R = P.length("radius");
  const double t = P.given("thickness") ? P.length("thickness") : 0.02 * R;  // 1 % of the diameter
  return Profile({line({0.0, 0.0}, {0.0, R}, Part::heat_shield, "front face"),
                  line({0.0, R}, {t, R}, Part::shoulder, "rim"),
                  line({t, R}, {t, 0.0}, Part::base, "back face")});
}

Profile spherical_cap(const Params& P) {
  const double R_n = P.length("nose-radius"), R_b = P.length("max-radius");
  if (!(R_n >= R_b)) P.fail("nose-radius", "must be at least max-radius");
  const double th = std::asin(R_b / R_n);
  const MeridianPoint rim{R_n - R_n * std::cos(th), R_b};
  return Profile({arc({R_n, 0.0}, R_n, 0.0, th, Part::heat_shield, "spherical cap"),
                  line(rim, {rim.s_m, 0.0}, Part::base, "flat base")});
}

Profile hemisphere_cylinder(const Params& P) {
  const double R = P.length("radius"), L = P.length("length");
  if (!(L > R)) P.fail("length", "(overall, nose to base) must exceed radius");
  return Profile({arc({R, 0.0}, R, 0.0, kPi / 2, Part::heat_shield, "hemispherical nose"),
                  line({R, R}, {L, R}, Part::afterbody, "cylinder"),
                  line({L, R}, {L, 0.0}, Part::base, "flat base")});
}

struct Builder {
  ShapePreset preset;
  std::function<Profile(const Params&)> build;
};

const std::vector<Builder>& builders() {
  static const std::vector<Builder> all = [] {
    const ShapeParameter gem_nose{"nose-radius", 3.658, "heat-shield sphere radius R_n (R_n/D = 1.60) [derived, docs/shapes.md]"};
    const ShapeParameter gem_max{"max-radius", 1.143, "maximum (heat-shield) radius, D = 2.286 m [TR-651 5.2, 6.1]"};
    const ShapeParameter gem_sh{"shoulder-radius", 0.0, "shoulder torus radius; 0 = sharp [assumed, docs/shapes.md]"};
    const ShapeParameter gem_len{"length", 3.35, "nose to tail, re-entry module length [astronautix; NASA fact sheet 291]"};
    const ShapeParameter gem_tail{"tail-radius", 0.40, "radius of the flat tail disc [derived, docs/shapes.md]"};
    std::vector<Builder> b;
    b.push_back({{"gemini", "Gemini re-entry module, variant B of docs/shapes.md: spherical heat shield, one hull cone to the tail, flat tail",
                  {gem_nose, gem_max, gem_sh, gem_len, gem_tail}},
                 gemini});
    b.push_back({{"gemini-stepped", "Gemini re-entry module, variant A of docs/shapes.md: 20-deg cabin cone, RCS cylinder, R&R frustum, flat tail",
                  {gem_nose, gem_max, gem_sh,
                   {"cone-half-angle-deg", 20.0, "cabin-section cone half-angle [assumed, docs/shapes.md]"},
                   {"rcs-radius", 0.50, "RCS-section cylinder radius (39.4 in diameter) [assumed]"},
                   {"rcs-aft-station", 2.74, "aft end of the RCS cylinder, the 9-ft length at landing [NASM]"},
                   gem_len, gem_tail}},
                 gemini_stepped});
    b.push_back({{"apollo", "Apollo command module as Tudat's Capsule defines it",
                  {{"nose-radius", 4.694, "heat-shield sphere radius [Tudat Apollo]"},
                   {"max-radius", 1.956, "maximum radius, D = 3.912 m [Tudat Apollo]"},
                   {"shoulder-radius", 0.196, "shoulder torus radius [Tudat Apollo]"},
                   {"afterbody-half-angle-deg", 33.0, "afterbody cone half-angle [Tudat Apollo, rear angle -33 deg]"},
                   {"afterbody-length", 2.662, "axial length of the afterbody cone [Tudat Apollo]"}}},
                 apollo_type});
    b.push_back({{"orion", "Orion-type: the Apollo forebody scaled to D = 5.029 m, 32.5-deg afterbody",
                  {{"nose-radius", 6.0348, "heat-shield sphere radius, 1.2 D [docs/shapes.md]"},
                   {"max-radius", 2.5145, "maximum radius, D = 5.029 m [docs/shapes.md]"},
                   {"shoulder-radius", 0.25145, "shoulder torus radius, 0.05 D [docs/shapes.md]"},
                   {"afterbody-half-angle-deg", 32.5, "afterbody cone half-angle [docs/shapes.md]"},
                   {"afterbody-length", 2.4, "axial length of the afterbody cone [assumed; 3.77 m overall]"}}},
                 apollo_type});
    b.push_back({{"sphere", "sphere (front hemisphere tagged heat_shield, rear afterbody)",
                  {{"radius", 1.0, "sphere radius"}}},
                 sphere});
    b.push_back({{"sphere-cone", "sphere-cone (Viking / Stardust type) with shoulder torus and flat base",
                  {{"nose-radius", 0.5, "spherical nose radius"},
                   {"cone-half-angle-deg", 60.0, "forebody cone half-angle"},
                   {"max-radius", 1.0, "base (maximum) radius"},
                   {"shoulder-radius", 0.05, "shoulder torus radius; 0 = sharp"}}},
                 sphere_cone});
    b.push_back({{"cone", "sharp cone with a flat base", {{"cone-half-angle-deg", 15.0, "half-angle"}, {"length", 1.0, "apex to base"}}},
                 cone});
    b.push_back({{"disc", "closed thin cylinder (a flat plate facing forward)",
                  {{"radius", 1.0, "radius"}, {"thickness", 0.02, "thickness; default 1 % of the diameter"}}},
                 disc});
    b.push_back({{"spherical-cap", "spherical cap closed by a flat base (default: the Gemini heat shield alone)",
                  {{"nose-radius", 3.658, "sphere radius"}, {"max-radius", 1.143, "base radius"}}},
                 spherical_cap});
    b.push_back({{"hemisphere-cylinder", "hemisphere on a cylinder, flat base",
                  {{"radius", 1.0, "radius"}, {"length", 3.0, "overall length, nose to base"}}},
                 hemisphere_cylinder});
    return b;
  }();
  return all;
}

const Builder& builder(std::string_view name) {
  for (const auto& b : builders())
    if (b.preset.name == name) return b;
  std::string known;
  for (const auto& b : builders()) known += (known.empty() ? "" : ", ") + b.preset.name;
  throw InputError("unknown shape '" + std::string(name) + "' (known shapes: " + known + ")");
}

}  // namespace

const std::vector<ShapePreset>& shape_presets() {
  static const std::vector<ShapePreset> all = [] {
    std::vector<ShapePreset> p;
    for (const auto& b : builders()) p.push_back(b.preset);
    return p;
  }();
  return all;
}

const ShapePreset& shape_preset(std::string_view name) { return builder(name).preset; }

std::vector<std::string> all_shape_parameter_names() {
  std::set<std::string> names;
  for (const auto& b : builders())
    for (const auto& p : b.preset.parameters) names.insert(p.name);
  return {names.begin(), names.end()};
}

Profile make_profile(std::string_view preset, const ShapeValues& overrides) {
  const Builder& b = builder(preset);
  return b.build(Params(b.preset, overrides));
}

Mesh generate_shape(std::string_view preset, const ShapeValues& overrides, const Resolution& resolution) {
  return revolve(make_profile(preset, overrides), resolution);
}

}  // namespace capsule::geometry
