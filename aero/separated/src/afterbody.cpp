#include "capsule/aero/afterbody.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>
#include <tbb/parallel_for.h>

#include "capsule/common/angles.hpp"
#include "capsule/common/atomic_file.hpp"
#include "capsule/common/csv.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/input_file.hpp"
#include "capsule/geometry/convex_hull.hpp"
#include "capsule/geometry/ray_scene.hpp"
#include "capsule/geometry/transform.hpp"

namespace capsule::aero {
namespace {


bool is_front(Part p) { return p == Part::heat_shield || p == Part::shoulder; }
bool is_aft(Part p) { return p == Part::afterbody || p == Part::base; }

geometry::Mesh select(const geometry::Mesh& mesh, bool (*keep)(Part)) {
  geometry::Mesh out;
  std::vector<std::int64_t> index(mesh.vertices_B.size(), -1);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!keep(mesh.parts[t])) continue;
    geometry::Triangle tri{};
    for (int k = 0; k < 3; ++k) {
      std::int64_t& i = index[mesh.triangles[t][k]];
      if (i < 0) {
        i = static_cast<std::int64_t>(out.vertices_B.size());
        out.vertices_B.push_back(mesh.vertices_B[mesh.triangles[t][k]]);
      }
      tri[k] = static_cast<std::uint32_t>(i);
    }
    out.triangles.push_back(tri);
    out.parts.push_back(mesh.parts[t]);
  }
  return out;
}

const char* kTagHint =
    " (tag the parts: OBJ groups or GLB mesh names heat_shield, shoulder, afterbody, base; an untagged mesh is "
    "tagged by its geometry on reading; `capsule mesh generate` tags its shapes; docs/shapes.md)";

// The shoulder edge: edges shared by a front-panel and an afterbody triangle.
std::vector<RimStation> find_rim(const geometry::Mesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<int, int>> edges;  // -> (front tri, aft tri)
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Part p = mesh.parts[t];
    if (!is_front(p) && !is_aft(p)) continue;
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
      auto& e = edges.try_emplace({std::min(a, b), std::max(a, b)}, -1, -1).first->second;
      (is_front(p) ? e.first : e.second) = static_cast<int>(t);
    }
  }
  std::vector<RimStation> rim;
  for (const auto& [key, tris] : edges) {
    if (tris.first < 0 || tris.second < 0) continue;
    const auto& tri = mesh.triangles[static_cast<std::size_t>(tris.first)];
    const Eigen::Vector3d &v0 = mesh.vertices_B[tri[0]], &v1 = mesh.vertices_B[tri[1]], &v2 = mesh.vertices_B[tri[2]];
    const Eigen::Vector3d n = (v1 - v0).cross(v2 - v0);
    if (!(n.norm() > 0)) continue;
    RimStation s;
    s.point_B = 0.5 * (mesh.vertices_B[key.first] + mesh.vertices_B[key.second]);
    s.normal_B = n.normalized();
    s.azimuth_rad = std::atan2(s.point_B.z(), s.point_B.y());
    rim.push_back(s);
  }
  std::sort(rim.begin(), rim.end(), [](const RimStation& a, const RimStation& b) { return a.azimuth_rad < b.azimuth_rad; });
  return rim;
}

// The two rim stations that bracket azimuth phi (stations sorted by azimuth; the azimuth wraps)
// and the weight of the second: phi = (1 - w) phi_lo + w phi_hi along the shorter arc.
struct StationBracket {
  std::size_t lo, hi;
  double w;
};
StationBracket bracket_stations(const std::vector<double>& azimuths, double phi) {
  const std::size_t n = azimuths.size();
  const auto it = std::upper_bound(azimuths.begin(), azimuths.end(), phi);
  const std::size_t hi = it == azimuths.end() ? 0 : static_cast<std::size_t>(it - azimuths.begin());
  const std::size_t lo = (hi + n - 1) % n;
  double span = azimuths[hi] - azimuths[lo], from = phi - azimuths[lo];
  if (span <= 0) span += 2 * kPi;  // across the seam
  if (from < 0) from += 2 * kPi;
  return {lo, hi, std::clamp(from / span, 0.0, 1.0)};
}

// The table model's load, F/q (m^2) and M/q about the nose (m^3): C_S normal to the afterbody's
// axis (toward -z_B) at x_S on the axis.
std::pair<Eigen::Vector3d, Eigen::Vector3d> table_load(const AfterbodyTable& t, double aS, double aN, const Reference& ref) {
  const auto [CS, xS] = t.lookup(aS, aN);
  const Eigen::Vector3d F(0.0, 0.0, -CS * ref.area_m2);
  return {F, Eigen::Vector3d(xS, 0.0, 0.0).cross(F)};
}

}  // namespace

// ---- Prandtl-Meyer ---------------------------------------------------------------------------

double prandtl_meyer_rad(double mach, double gamma) {
  if (!(mach >= 1.0)) throw InputError("Prandtl-Meyer: M must be >= 1, got " + rounded_text(mach));
  const double g = std::sqrt((gamma + 1) / (gamma - 1)), m = std::sqrt(mach * mach - 1);
  return g * std::atan(m / g) - std::atan(m);
}

double prandtl_meyer_mach(double nu_rad, double gamma) {
  const double nu_max = 0.5 * kPi * (std::sqrt((gamma + 1) / (gamma - 1)) - 1);
  if (!(nu_rad >= 0 && nu_rad < nu_max))
    throw InputError("Prandtl-Meyer: turn " + rounded_text(nu_rad / kDeg) + " deg outside [0, " + rounded_text(nu_max / kDeg) + ") deg");
  // Bisection on log M: nu is monotone in M.
  double lo = 1.0, hi = 2.0;
  while (prandtl_meyer_rad(hi, gamma) < nu_rad) hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = std::sqrt(lo * hi);
    (prandtl_meyer_rad(mid, gamma) < nu_rad ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// ---- models ------------------------------------------------------------------------------------

void ReattachmentParams::validate() const {
  if (turn_rad && !(std::isfinite(*turn_rad) && *turn_rad > 0 && *turn_rad < kPi))
    throw InputError("afterbody", "reattachment turn_deg must lie in (0, 180), got " + rounded_text(*turn_rad / kDeg));
  if (q_ratio && !(std::isfinite(*q_ratio) && *q_ratio >= 0 && *q_ratio <= 10))
    throw InputError("afterbody", "reattachment q_ratio must lie in [0, 10], got " + rounded_text(*q_ratio));
  if (!(std::isfinite(edge_mach) && edge_mach >= 1.0 && edge_mach < 50))
    throw InputError("afterbody", "reattachment edge_mach must lie in [1, 50), got " + rounded_text(edge_mach));
  if (!(std::isfinite(base_cp) && base_cp > -10 && base_cp < 2))
    throw InputError("afterbody", "reattachment base_cp must lie in (-10, 2), got " + rounded_text(base_cp));
}

ShearLayer shear_layer(const ReattachmentParams& p, const FlowCondition& flow) {
  p.validate();
  ShearLayer s;
  if (p.turn_rad && p.q_ratio) {
    s.turn_rad = *p.turn_rad;
    s.from_surface_tangent = false;
    s.eta = *p.q_ratio;
    s.cp_stagnation = 2.0;
    return s;
  }
  if (!std::isfinite(flow.mach))
    throw InputError("afterbody", "the expansion of the reattachment model needs a finite Mach number (at M -> "
                     "infinity it gives q_ratio -> 0); give turn_deg and q_ratio");
  const double g = flow.gamma, M = flow.mach;
  // Total pressure behind the normal shock over p_inf (Rayleigh pitot), and the base pressure.
  const double p02 = 1.0 + 0.5 * g * M * M * rayleigh_pitot_cp_max(M, g);
  const double pb = 1.0 + 0.5 * g * M * M * p.base_cp;
  if (!(pb > 0 && pb < p02))
    throw InputError("afterbody", "base_cp " + rounded_text(p.base_cp) + " gives no expansion at M " + rounded_text(M));
  // Isentropic expansion from p02 to p_b: (1 + (g-1)/2 M_b^2)^(g/(g-1)) = p02 / p_b.
  const double Mb = std::sqrt((std::pow(p02 / pb, (g - 1) / g) - 1) * 2 / (g - 1));
  s.base_mach = Mb;
  const double nu = prandtl_meyer_rad(std::max(Mb, p.edge_mach), g) - prandtl_meyer_rad(p.edge_mach, g);
  s.turn_rad = p.turn_rad ? *p.turn_rad : nu;
  s.from_surface_tangent = !p.turn_rad;
  s.eta = p.q_ratio ? *p.q_ratio : pb * Mb * Mb / (M * M);
  s.cp_stagnation = Mb > 1.0 ? rayleigh_pitot_cp_max(Mb, g) : 2.0;
  return s;
}

std::pair<double, double> AfterbodyTable::lookup(double aS, double aN) const {
  auto bracket = [](const std::vector<double>& axis, double x, std::size_t& i, double& f) {
    if (axis.size() == 1) {
      i = 0;
      f = 0;
      return;
    }
    x = std::clamp(x, axis.front(), axis.back());
    i = static_cast<std::size_t>(std::upper_bound(axis.begin(), axis.end(), x) - axis.begin());
    i = std::clamp<std::size_t>(i, 1, axis.size() - 1) - 1;
    f = (x - axis[i]) / (axis[i + 1] - axis[i]);
  };
  std::size_t iS, iN;
  double fS, fN;
  bracket(alpha_S_rad, aS, iS, fS);
  bracket(alpha_N_rad, aN, iN, fN);
  const std::size_t nN = alpha_N_rad.size();
  auto at = [&](const std::vector<double>& v, std::size_t s, std::size_t n) {
    return v[std::min(s, alpha_S_rad.size() - 1) * nN + std::min(n, nN - 1)];
  };
  auto bil = [&](const std::vector<double>& v) {
    const double a = at(v, iS, iN) * (1 - fN) + at(v, iS, iN + 1) * fN;
    const double b = at(v, iS + 1, iN) * (1 - fN) + at(v, iS + 1, iN + 1) * fN;
    return a * (1 - fS) + b * fS;
  };
  return {bil(CS), bil(xS_m)};
}

AfterbodyTable AfterbodyTable::read(const std::filesystem::path& path) {
  std::istringstream in(read_input_file(path, "afterbody table", kMaxTableFileBytes));
  std::string line, header;
  std::size_t line_no = 0;
  std::vector<std::array<double, 4>> rows;
  bool two_d = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) {
      header = line;
      if (header == "alpha_S_deg,alpha_N_deg,CS,xS_m") two_d = true;
      else if (header != "alpha_deg,CS,xS_m")
        throw InputError(path.string() + ":" + std::to_string(line_no) +
                         ": the header must be 'alpha_deg,CS,xS_m' or 'alpha_S_deg,alpha_N_deg,CS,xS_m'");
      continue;
    }
    std::array<double, 4> r{};
    std::vector<std::string> fields = split_csv_line(line);
    if (!fields.empty() && !line.empty() && line.back() == ',') fields.pop_back();  // a trailing comma ends the row
    std::size_t k = 0;
    const std::size_t want = two_d ? 4 : 3;
    for (const std::string& field : fields) {
      double v = 0;
      const auto [p, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
      if (k >= want || ec != std::errc() || p != field.data() + field.size() || !std::isfinite(v))
        throw InputError(path.string() + ":" + std::to_string(line_no) + ": expected " + std::to_string(want) +
                         " finite numbers");
      r[k++] = v;
    }
    if (k != want)
      throw InputError(path.string() + ":" + std::to_string(line_no) + ": expected " + std::to_string(want) + " numbers");
    if (!two_d) r = {r[0], 0.0, r[1], r[2]};
    rows.push_back(r);
  }
  if (rows.empty()) throw InputError(path.string() + ": the afterbody table has no rows");
  AfterbodyTable t;
  for (const auto& r : rows) {
    t.alpha_S_rad.push_back(r[0] * kDeg);
    t.alpha_N_rad.push_back(r[1] * kDeg);
  }
  auto unique_sorted = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  };
  t.alpha_S_rad = unique_sorted(t.alpha_S_rad);
  t.alpha_N_rad = unique_sorted(t.alpha_N_rad);
  const std::size_t nS = t.alpha_S_rad.size(), nN = t.alpha_N_rad.size();
  if (rows.size() != nS * nN)
    throw InputError(path.string() + ": the rows do not form a full grid (" + std::to_string(rows.size()) + " rows for " +
                     std::to_string(nS) + " x " + std::to_string(nN) + " angles, or repeated angles)");
  t.CS.assign(nS * nN, std::numeric_limits<double>::quiet_NaN());
  t.xS_m = t.CS;
  for (const auto& r : rows) {
    const auto iS = std::lower_bound(t.alpha_S_rad.begin(), t.alpha_S_rad.end(), r[0] * kDeg) - t.alpha_S_rad.begin();
    const auto iN = std::lower_bound(t.alpha_N_rad.begin(), t.alpha_N_rad.end(), r[1] * kDeg) - t.alpha_N_rad.begin();
    t.CS[static_cast<std::size_t>(iS) * nN + static_cast<std::size_t>(iN)] = r[2];
    t.xS_m[static_cast<std::size_t>(iS) * nN + static_cast<std::size_t>(iN)] = r[3];
  }
  for (double v : t.CS)
    if (std::isnan(v)) throw InputError(path.string() + ": the rows do not form a full grid (a point is missing)");
  return t;
}

AfterbodyModel parse_afterbody_model(std::string_view text) {
  AfterbodyModel m;
  if (text == "newtonian") return m;
  if (text.starts_with("table:")) {
    m.kind = AfterbodyModel::Kind::table;
    m.table = std::make_shared<const AfterbodyTable>(AfterbodyTable::read(std::string(text.substr(6))));
    return m;
  }
  if (text == "reattachment" || text.starts_with("reattachment:")) {
    m.kind = AfterbodyModel::Kind::reattachment;
    std::string_view rest = text.size() > 12 ? text.substr(13) : std::string_view{};
    while (!rest.empty()) {
      const std::size_t comma = rest.find(',');
      const std::string_view item = rest.substr(0, comma);
      rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
      const std::size_t eq = item.find('=');
      double v = 0;
      const std::string_view key = item.substr(0, eq);
      const std::string_view val = eq == std::string_view::npos ? std::string_view{} : item.substr(eq + 1);
      const auto [p, ec] = std::from_chars(val.data(), val.data() + val.size(), v);
      if (eq == std::string_view::npos || ec != std::errc() || p != val.data() + val.size())
        throw InputError("afterbody", "'" + std::string(item) +
                         "' is not KEY=NUMBER (keys: turn_deg, q_ratio, edge_mach, base_cp)");
      if (key == "turn_deg") m.reattachment.turn_rad = v * kDeg;
      else if (key == "q_ratio") m.reattachment.q_ratio = v;
      else if (key == "edge_mach") m.reattachment.edge_mach = v;
      else if (key == "base_cp") m.reattachment.base_cp = v;
      else
        throw InputError("afterbody", "unknown reattachment parameter '" + std::string(key) +
                         "' (keys: turn_deg, q_ratio, edge_mach, base_cp)");
    }
    m.reattachment.validate();
    return m;
  }
  throw InputError("afterbody", "expected newtonian, reattachment[:KEY=V,...] or table:FILE, got '" +
                   std::string(text) + "'");
}

std::string to_string(const AfterbodyModel& m) {
  switch (m.kind) {
    case AfterbodyModel::Kind::newtonian: return "newtonian";
    case AfterbodyModel::Kind::table: return "table";
    case AfterbodyModel::Kind::reattachment: {
      std::string s = "reattachment";
      std::string sep = ":";
      const auto& r = m.reattachment;
      if (r.turn_rad) s += sep + "turn_deg=" + rounded_text(*r.turn_rad / kDeg), sep = ",";
      if (r.q_ratio) s += sep + "q_ratio=" + rounded_text(*r.q_ratio), sep = ",";
      if (r.edge_mach != 1.0) s += sep + "edge_mach=" + rounded_text(r.edge_mach), sep = ",";
      if (r.base_cp != 0.0) s += sep + "base_cp=" + rounded_text(r.base_cp);
      return s;
    }
  }
  return "?";
}

AfterbodyForce afterbody_force(const AfterbodyLoad& load, const Reference& ref) {
  AfterbodyForce f;
  f.coefficients = make_coefficients(load.F_over_q(), load.M_over_q(), Attitude{load.alpha_S_rad, 0.0}, ref);
  f.CS = f.coefficients.CN;
  f.xS_m = f.coefficients.x_cp_m;
  f.xi_S = (f.xS_m - ref.point_B.x()) / ref.length_m;
  return f;
}

// ---- the split body ----------------------------------------------------------------------------

SplitBody::SplitBody(const geometry::Mesh& mesh, const ShadowOptions& shadow) {
  std::size_t front = 0, aft = 0;
  for (Part p : mesh.parts) front += is_front(p), aft += is_aft(p);
  if (front == 0 || aft == 0)
    throw InputError(std::string("the mesh has no ") + (front == 0 ? "front panel (heat_shield/shoulder)" : "afterbody (afterbody/base)") +
                     " part, so the heat shield and the afterbody cannot be split" + kTagHint);
  rim_ = find_rim(mesh);
  if (rim_.size() < 8)
    throw InputError("the mesh's heat-shield and afterbody parts share no shoulder edge (" + std::to_string(rim_.size()) +
                     " edges; they must share vertices)" + kTagHint);
  for (const RimStation& s : rim_) {
    x_N_ += s.point_B.x();
    rim_azimuth_.push_back(s.azimuth_rad);
  }
  x_N_ /= static_cast<double>(rim_.size());
  ShadowOptions whole = shadow;
  whole_ = std::make_unique<NewtonianSolver>(mesh, whole);
  const geometry::Mesh front_mesh = select(mesh, is_front), aft_mesh = select(mesh, is_aft);
  aft_ = make_panels(aft_mesh);
  front_scene_ = std::make_unique<geometry::RayScene>(front_mesh);
  aft_scene_ = std::make_unique<geometry::RayScene>(aft_mesh);
  ray_offset_m_ = std::max(front_scene_->ray_offset_m(), aft_scene_->ray_offset_m());
  const std::vector<std::uint8_t> supporting = geometry::ConvexHull(aft_mesh).supporting_triangles(aft_mesh);
  aft_self_.resize(aft_.size());
  aft_azimuth_.resize(aft_.size());
  for (std::size_t i = 0; i < aft_.size(); ++i) {
    aft_self_[i] = supporting[aft_.triangle[i]] ? 0 : 1;
    aft_azimuth_[i] = std::atan2(aft_.centroid_B[i].z(), aft_.centroid_B[i].y());
  }
  // Edge neighbours of each afterbody panel (through the mesh's triangles).
  std::vector<std::uint32_t> panel_of(aft_mesh.triangles.size());
  for (std::uint32_t i = 0; i < aft_.size(); ++i) panel_of[aft_.triangle[i]] = i;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edges;
  for (std::uint32_t t = 0; t < aft_mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = aft_mesh.triangles[t][k], b = aft_mesh.triangles[t][(k + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back(panel_of[t]);
    }
  std::vector<std::vector<std::uint32_t>> nb(aft_.size());
  for (const auto& [e, ps] : edges)
    for (std::uint32_t p : ps)
      for (std::uint32_t q : ps)
        if (p != q) nb[p].push_back(q);
  neighbour_begin_.assign(1, 0);
  for (const auto& v : nb) {
    neighbours_.insert(neighbours_.end(), v.begin(), v.end());
    neighbour_begin_.push_back(static_cast<std::uint32_t>(neighbours_.size()));
  }
  band_subsamples_ = shadow.mode == ShadowMode::subsample ? shadow.subsamples : 4;
}

std::vector<SplitBody::Exposure> SplitBody::exposure(std::span<const std::uint32_t> panels,
                                                     std::span<const Eigen::Vector3f> dirs,
                                                     std::span<const Eigen::Vector3f> front_dirs,
                                                     std::span<const EdgePlane> planes, std::size_t& rays,
                                                     std::size_t& blocked) const {
  const std::size_t n = panels.size();
  const double offset = ray_offset_m_;
  auto far = [&](std::size_t k, const Eigen::Vector3d& o) {
    const EdgePlane& e = planes[k];
    return static_cast<float>(std::max((e.point - o).dot(e.axis) / e.closing - 2 * offset, 0.0));
  };
  // Centroid rays.
  std::vector<Eigen::Vector3f> origins(n);
  std::vector<float> tfar(planes.empty() ? 0 : n);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d o = aft_.centroid_B[panels[k]] + offset * aft_.normal_B[panels[k]];
    origins[k] = o.cast<float>();
    if (!planes.empty()) tfar[k] = far(k, o);
  }
  std::vector<std::uint8_t> hit(n, 0);
  if (n) occluded(origins, dirs, front_dirs, panels, hit, tfar);
  rays += n;
  std::vector<Exposure> out(n);
  std::vector<std::int32_t> slot(aft_.size(), -1);
  for (std::size_t k = 0; k < n; ++k) {
    slot[panels[k]] = static_cast<std::int32_t>(k);
    out[k] = {hit[k] ? 0.0 : 1.0, aft_.centroid_B[panels[k]]};
    blocked += hit[k];
  }
  // The band a shadow edge crosses: panels whose centroid result differs from a neighbour's.
  std::vector<std::size_t> band;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = panels[k];
    for (std::uint32_t m = neighbour_begin_[i]; m < neighbour_begin_[i + 1]; ++m) {
      const std::int32_t j = slot[neighbours_[m]];
      if (j >= 0 && hit[static_cast<std::size_t>(j)] != hit[k]) {
        band.push_back(k);
        break;
      }
    }
  }
  if (band.empty()) return out;
  const std::vector<Eigen::Vector2d> pattern = subsample_pattern(band_subsamples_);
  const std::size_t ms = pattern.size();
  std::vector<Eigen::Vector3f> so(band.size() * ms), sd(dirs.size() == 1 ? 1 : band.size() * ms);
  std::vector<Eigen::Vector3f> sfd(front_dirs.size() == 1 ? 1 : band.size() * ms);
  std::vector<float> sf(planes.empty() ? 0 : so.size());
  std::vector<std::uint32_t> sp(so.size());
  if (dirs.size() == 1) sd[0] = dirs[0];
  if (front_dirs.size() == 1) sfd[0] = front_dirs[0];
  for (std::size_t b = 0; b < band.size(); ++b) {
    const std::size_t k = band[b];
    const std::uint32_t i = panels[k];
    const auto c = aft_.corners_B(i);
    for (std::size_t q = 0; q < ms; ++q) {
      const Eigen::Vector3d o = c[0] + pattern[q].x() * (c[1] - c[0]) + pattern[q].y() * (c[2] - c[0]) +
                                offset * aft_.normal_B[i];
      so[b * ms + q] = o.cast<float>();
      if (dirs.size() != 1) sd[b * ms + q] = dirs[k];
      if (front_dirs.size() != 1) sfd[b * ms + q] = front_dirs[k];
      if (!planes.empty()) sf[b * ms + q] = far(k, o);
      sp[b * ms + q] = i;
    }
  }
  std::vector<std::uint8_t> sh(so.size(), 0);
  occluded(so, sd, sfd, sp, sh, sf);
  rays += so.size();
  for (std::size_t b = 0; b < band.size(); ++b) {
    const std::size_t k = band[b];
    std::size_t reached = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t q = 0; q < ms; ++q)
      if (!sh[b * ms + q]) {
        ++reached;
        sum += so[b * ms + q].cast<double>();
      }
    out[k].fraction = static_cast<double>(reached) / static_cast<double>(ms);
    if (reached) out[k].centroid_B = sum / static_cast<double>(reached) - offset * aft_.normal_B[panels[k]];
  }
  return out;
}

SplitBody::~SplitBody() = default;
SplitBody::SplitBody(SplitBody&&) noexcept = default;
SplitBody& SplitBody::operator=(SplitBody&&) noexcept = default;

std::pair<Eigen::Vector3d, Eigen::Vector3d> SplitBody::front_load(double alpha_rad, const FlowCondition& flow) const {
  const AttitudeGeometry g = whole_->geometry(Attitude{alpha_rad, 0.0});
  const double cpm = cp_max(flow);
  Eigen::Vector3d F = Eigen::Vector3d::Zero(), M = Eigen::Vector3d::Zero();
  for (Part p : {Part::heat_shield, Part::shoulder}) {
    const PartGeometry& pg = g.parts[part_index(p)];
    F -= cpm * pg.pressure_vector;
    M -= cpm * pg.pressure_moment;
  }
  return {F, M};
}

void SplitBody::occluded(std::span<const Eigen::Vector3f> origins, std::span<const Eigen::Vector3f> dirs,
                         std::span<const Eigen::Vector3f> front_dirs, std::span<const std::uint32_t> panels,
                         std::span<std::uint8_t> out, std::span<const float> tfar) const {
  const float tnear = static_cast<float>(ray_offset_m_);
  constexpr std::size_t kChunk = 2048;
  tbb::parallel_for(std::size_t(0), (origins.size() + kChunk - 1) / kChunk, [&](std::size_t c) {
    const std::size_t b = c * kChunk, e = std::min(origins.size(), b + kChunk);
    const std::span<const float> far = tfar.empty() ? tfar : tfar.subspan(b, e - b);
    std::vector<Eigen::Vector3f> fd(e - b);
    for (std::size_t i = b; i < e; ++i) fd[i - b] = front_dirs[front_dirs.size() == 1 ? 0 : i];
    front_scene_->occluded(origins.subspan(b, e - b), fd, tnear, out.subspan(b, e - b), far);
    // The afterbody's own shadow, only where its hull allows one.
    std::vector<Eigen::Vector3f> so, sd;
    std::vector<float> sf;
    std::vector<std::size_t> at;
    for (std::size_t i = b; i < e; ++i)
      if (!out[i] && aft_self_[panels[i]]) {
        so.push_back(origins[i]);
        sd.push_back(dirs[dirs.size() == 1 ? 0 : i]);
        if (!tfar.empty()) sf.push_back(tfar[i]);
        at.push_back(i);
      }
    if (so.empty()) return;
    std::vector<std::uint8_t> h(so.size());
    aft_scene_->occluded(so, sd, tnear, h, sf);
    for (std::size_t k = 0; k < at.size(); ++k) out[at[k]] = h[k];
  });
}

AfterbodyLoad SplitBody::load(double alpha_S, double alpha_N, const FlowCondition& flow,
                              const AfterbodyModel& model) const {
  flow.validate();
  AfterbodyLoad L;
  L.alpha_S_rad = alpha_S;
  L.alpha_N_rad = alpha_N;
  if (model.kind == AfterbodyModel::Kind::table)
    throw std::invalid_argument("SplitBody::load: the table model has no panel load (use its lookup)");
  ShearLayer layer;
  const bool turned = model.kind == AfterbodyModel::Kind::reattachment;
  if (turned) layer = shear_layer(model.reattachment, flow);
  L.eta = layer.eta;
  L.turn_rad = layer.turn_rad;

  // Body axes: the afterbody meets the free stream at alpha_S; the front panel, in place, shaped
  // the flow that reaches it while the body was at alpha_N (see the header).
  const Eigen::Vector3d v = geometry::velocity_direction_B(alpha_S, 0.0);
  const Eigen::Vector3f vf = v.cast<float>();
  const Eigen::Vector3d vN = geometry::velocity_direction_B(alpha_N, 0.0);
  const Eigen::Vector3f vNf = vN.cast<float>();
  const double cpm = cp_max(flow);
  const std::size_t n = aft_.size();

  // Free stream: the facing panels' shares that the front panel and the afterbody leave in the open.
  std::vector<std::uint32_t> facing;
  for (std::uint32_t i = 0; i < n; ++i)
    if (faces_flow(aft_, i, vf)) facing.push_back(i);
  std::size_t free_blocked = 0;
  const std::vector<Exposure> open = exposure(facing, std::span<const Eigen::Vector3f>(&vf, 1),
                                              std::span<const Eigen::Vector3f>(&vNf, 1), {}, L.rays_cast, free_blocked);
  // Per panel: its free-stream force (for the comparison with the turned stream below).
  std::vector<Eigen::Vector3d> free_dF(n, Eigen::Vector3d::Zero());
  std::vector<Exposure> free_share(n, Exposure{0.0, Eigen::Vector3d::Zero()});
  for (std::size_t k = 0; k < facing.size(); ++k) {
    if (!(open[k].fraction > 0)) continue;
    const std::uint32_t i = facing[k];
    const double s = aft_.normal_B[i].dot(v);
    free_share[i] = open[k];
    free_dF[i] = -cpm * s * s * open[k].fraction * aft_.area_m2[i] * aft_.normal_B[i];
    L.F_free_over_q += free_dF[i];
    L.M_free_over_q += open[k].centroid_B.cross(free_dF[i]);
    L.wetted_area_m2 += open[k].fraction * aft_.area_m2[i];
  }
  if (!turned) return L;

  // The turned stream. At each rim station the free stream that passes the edge, turned toward the
  // body axis by nu about the station's azimuthal direction; its strength is the front panel's
  // Newtonian pressure ratio at the edge at alpha_N.
  const Eigen::Vector3d u = -v;  // the air's velocity relative to the body
  const Eigen::Vector3d axis_front = Eigen::Vector3d::UnitX();
  const std::size_t m = rim_.size();
  std::vector<double> edge_s2(m, 0.0);
  std::vector<Eigen::Vector3d> dirs(m);
  for (std::size_t k = 0; k < m; ++k) {
    const Eigen::Vector3d& p = rim_[k].point_B;
    const Eigen::Vector3d e_r = Eigen::Vector3d(0.0, p.y(), p.z()).normalized();
    const Eigen::Vector3d e_phi = Eigen::Vector3d::UnitX().cross(e_r);
    // The turn from the free-stream direction: given, or the Prandtl-Meyer turn from the rim's
    // surface tangent less the angle between that tangent and the axis (pi/2 - psi_rim).
    const double psi = std::acos(std::clamp(rim_[k].normal_B.x(), -1.0, 1.0));
    const double nu = layer.from_surface_tangent ? layer.turn_rad - (0.5 * kPi - psi) : layer.turn_rad;
    dirs[k] = Eigen::AngleAxisd(nu, e_phi) * u;  // +nu about e_phi turns -x toward -e_r: inward
    // A station the free stream does not wet at alpha_N has no attached flow to shed. Its shear
    // layer's dynamic pressure scales with the front panel's Newtonian pressure there, eta s^2
    // (s = v(alpha_N) . n, the front panel's local incidence at the edge), which goes to 0
    // continuously as the station leaves the wetted side.
    const double sN = vN.dot(rim_[k].normal_B);
    if (sN > 0) edge_s2[k] = sN * sN;
  }

  // Each afterbody panel meets the stream of the rim between the two stations that bracket its
  // azimuth, interpolated linearly in azimuth (direction, edge pressure and emission point): the
  // load is then continuous as the front panel's tilt moves the stations past the panels.
  std::vector<std::uint32_t> cand;
  std::vector<Eigen::Vector3f> cand_dir;
  std::vector<EdgePlane> cand_plane;
  std::vector<double> cand_s2;
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto [a, b, w] = bracket_stations(rim_azimuth_, aft_azimuth_[i]);
    const double s2 = (1 - w) * edge_s2[a] + w * edge_s2[b];
    if (!(s2 > 0)) continue;
    const Eigen::Vector3d d = ((1 - w) * dirs[a] + w * dirs[b]).normalized();
    if (!(aft_.normal_B[i].dot(d) < 0)) continue;  // the stream moves into the panel
    // The ray runs upstream from the panel to the plane of the shoulder edge (through the
    // emission point, normal to the front panel's axis), where the layer is born, and no further:
    // the header says what may shadow a separated layer. Near the edge of a tilted front panel
    // (an overhang one way, a step the other) the segment shrinks to nothing, and the panel is
    // reached: the split model's mis-aligned joint is not part of the flow it models.
    const double closing = -d.dot(axis_front);
    if (!(closing > 0)) continue;  // a stream that does not leave the edge aft-ward
    cand.push_back(i);
    cand_dir.push_back((-d).cast<float>());
    cand_plane.push_back({(1 - w) * rim_[a].point_B + w * rim_[b].point_B, axis_front, closing});
    cand_s2.push_back(s2);
  }
  const std::vector<Exposure> reached = exposure(cand, cand_dir, cand_dir, cand_plane, L.rays_cast, L.turned_rays_blocked);
  // A panel that both streams reach takes the larger of their loads, so the load is continuous
  // where the windward afterbody comes out of the free stream's shadow (the shadow onset). Which
  // one is larger depends on eta: here for the model's eta, the turned part kept per unit eta.
  for (std::size_t k = 0; k < cand.size(); ++k) {
    if (!(reached[k].fraction > 0)) continue;
    const std::uint32_t i = cand[k];
    const double s = aft_.normal_B[i].dot(-cand_dir[k].cast<double>().normalized());
    const double cp_turned = layer.cp_stagnation * cand_s2[k] * s * s;  // per unit eta
    const Eigen::Vector3d dF = -cp_turned * reached[k].fraction * aft_.area_m2[i] * aft_.normal_B[i];
    if (free_share[i].fraction > 0) {
      if (!(layer.eta * dF.norm() > free_dF[i].norm())) continue;
      // Replace the free-stream load by the turned stream's.
      L.F_free_over_q -= free_dF[i];
      L.M_free_over_q -= free_share[i].centroid_B.cross(free_dF[i]);
      L.wetted_area_m2 -= free_share[i].fraction * aft_.area_m2[i];
    }
    L.F_turned_per_eta += dF;
    L.M_turned_per_eta += reached[k].centroid_B.cross(dF);
    L.reached_area_m2 += reached[k].fraction * aft_.area_m2[i];
  }
  return L;
}

AeroResult SplitBody::result(double alpha, const FlowCondition& flow, const AfterbodyModel& model,
                             const Reference& ref) const {
  flow.validate();
  const Attitude att{alpha, 0.0};
  const AttitudeGeometry g = whole_->geometry(att);
  const double cpm = cp_max(flow);
  AeroResult r;
  r.attitude = att;
  r.mach = flow.mach;
  r.cp_max = cpm;
  double wetted = 0.0;
  for (Part p : {Part::heat_shield, Part::shoulder}) {
    const PartGeometry& pg = g.parts[part_index(p)];
    if (pg.panels == 0) continue;
    const Eigen::Vector3d F = -cpm * pg.pressure_vector, M = -cpm * pg.pressure_moment;
    r.parts[part_index(p)] = make_coefficients(F, M, att, ref);
    r.F_over_q_B += F;
    r.M_nose_over_q_B += M;
    wetted += pg.wetted_area_m2;
  }
  Eigen::Vector3d Fa, Ma;
  if (model.kind == AfterbodyModel::Kind::table) {
    std::tie(Fa, Ma) = table_load(*model.table, alpha, alpha, ref);
  } else {
    const AfterbodyLoad L = load(alpha, alpha, flow, model);
    Fa = L.F_over_q();
    Ma = L.M_over_q();
    wetted += L.wetted_area_m2;
  }
  r.parts[part_index(Part::afterbody)] = make_coefficients(Fa, Ma, att, ref);
  r.F_over_q_B += Fa;
  r.M_nose_over_q_B += Ma;
  r.total = make_coefficients(r.F_over_q_B, r.M_nose_over_q_B, att, ref);
  r.wetted_fraction = g.area_m2() > 0 ? wetted / g.area_m2() : 0.0;
  return r;
}

Coefficients SplitBody::coefficients(double alpha, const FlowCondition& flow, const AfterbodyModel& model,
                                     const Reference& ref) const {
  return result(alpha, flow, model, ref).total;
}

// ---- the split-model experiment -------------------------------------------------------------------

AfterbodyForce afterbody_force(const SplitBody& body, double aS, double aN, const FlowCondition& flow,
                               const AfterbodyModel& model, const Reference& ref) {
  if (model.kind == AfterbodyModel::Kind::table) {
    const auto [F, M] = table_load(*model.table, aS, aN, ref);
    AfterbodyForce f;
    std::tie(f.CS, f.xS_m) = model.table->lookup(aS, aN);
    f.xi_S = (f.xS_m - ref.point_B.x()) / ref.length_m;
    f.coefficients = make_coefficients(F, M, Attitude{aS, 0.0}, ref);
    return f;
  }
  return afterbody_force(body.load(aS, aN, flow, model), ref);
}

AfterbodyTable SplitTable::as_table() const {
  AfterbodyTable t;
  t.alpha_S_rad = alpha_S_rad;
  t.alpha_N_rad = alpha_N_rad;
  t.CS = CS;
  t.xS_m = xS_m;
  return t;
}

void SplitTable::write(const std::filesystem::path& path) const {
  std::ostringstream out;
  out.precision(12);
  out << kSplitTableMagic << "\n";
  out << "alpha_S_deg,alpha_N_deg,CS,xS_m\n";
  for (std::size_t i = 0; i < alpha_S_rad.size(); ++i)
    for (std::size_t j = 0; j < alpha_N_rad.size(); ++j) {
      const std::size_t k = i * alpha_N_rad.size() + j;
      out << alpha_S_rad[i] / kDeg << ',' << alpha_N_rad[j] / kDeg << ',' << CS[k] << ',' << xS_m[k] << '\n';
    }
  capsule::write_file_atomically(path, out.str());
}

SplitTable split_table(const SplitBody& body, const std::vector<double>& aS, const std::vector<double>& aN,
                       const FlowCondition& flow, const AfterbodyModel& model, const Reference& ref) {
  SplitTable t;
  t.alpha_S_rad = aS;
  t.alpha_N_rad = aN;
  t.CS.resize(aS.size() * aN.size());
  t.xS_m.resize(t.CS.size());
  t.Cm.resize(t.CS.size());
  flow.validate();
  // Points in parallel (each point's rays run in parallel too; TBB nests).
  tbb::parallel_for(std::size_t(0), t.CS.size(), [&](std::size_t k) {
    const AfterbodyForce f = afterbody_force(body, aS[k / aN.size()], aN[k % aN.size()], flow, model, ref);
    t.CS[k] = f.CS;
    t.xS_m[k] = f.xS_m;
    t.Cm[k] = f.coefficients.Cm;
  });
  return t;
}

std::ostream& operator<<(std::ostream& os, const SplitPartial& p) {
  return os << p.value << " +- " << p.error << " (forward " << p.forward << ", backward " << p.backward << ")";
}

SplitDerivatives split_derivatives(const SplitBody& body, double a0, const FlowCondition& flow, const AfterbodyModel& model,
                                   const Reference& ref, double h) {
  if (!(std::isfinite(h) && h >= kMinSplitStepRad * (1 - 1e-12) && h <= 5 * kDeg))
    throw InputError("step_deg", "the split-model step must lie in [0.01, 5] deg, got " + rounded_text(h / kDeg));
  if (!std::isfinite(a0)) throw InputError("alpha0_deg", "not a finite angle");
  SplitDerivatives d;
  d.alpha0_rad = a0;
  d.step_rad = h;
  // The loads: the centre, and a0 + k h/4 for k = +-1, 2, 4, 8 along each axis, in parallel.
  constexpr std::array<int, 4> kSteps = {1, 2, 4, 8};  // h/4, h/2, h, 2h in quarters of h
  std::vector<std::pair<double, double>> at = {{a0, a0}};
  for (bool S : {true, false})
    for (int k : kSteps)
      for (int sign : {1, -1}) {
        const double a = a0 + sign * k * h / 4;
        at.emplace_back(S ? a : a0, S ? a0 : a);
      }
  std::vector<AfterbodyForce> f(at.size());
  tbb::parallel_for(std::size_t(0), at.size(), [&](std::size_t i) {
    f[i] = afterbody_force(body, at[i].first, at[i].second, flow, model, ref);
  });
  const AfterbodyForce& f0 = f[0];
  d.CS0 = f0.CS;
  d.xS_m = f0.xS_m;
  d.xi_S = f0.xi_S;
  d.afterbody = f0.coefficients;
  d.x_N_m = body.x_N_m();
  d.xi_N = (d.x_N_m - ref.point_B.x()) / ref.length_m;
  // f[1 + 8 axis + 2 j + (0: +, 1: -)] at the step kSteps[j] h/4.
  auto partial = [&](bool S, double (*get)(const AfterbodyForce&)) {
    const std::size_t base = S ? 1 : 9;
    auto plus = [&](std::size_t j) { return get(f[base + 2 * j]); };
    auto minus = [&](std::size_t j) { return get(f[base + 2 * j + 1]); };
    std::array<double, 4> central{};
    for (std::size_t j = 0; j < 4; ++j) central[j] = (plus(j) - minus(j)) / (2 * kSteps[j] * h / 4);
    SplitPartial p;
    p.value = (4 * central[1] - central[2]) / 3;  // Richardson from h/2 and h
    const double g0 = get(f0);
    auto one_sided = [&](int sign) {
      const double dh = sign * (sign > 0 ? plus(2) - g0 : minus(2) - g0) / h;
      const double dh2 = sign * (sign > 0 ? plus(1) - g0 : minus(1) - g0) / (h / 2);
      return 2 * dh2 - dh;  // the O(h) term cancels
    };
    p.forward = one_sided(1);
    p.backward = one_sided(-1);
    double spread = std::max(std::abs(p.forward - p.value), std::abs(p.backward - p.value));
    for (double c : central) spread = std::max(spread, std::abs(p.value - c));
    p.error = 5.0 / 3.0 * spread;
    return p;
  };
  auto CS = [](const AfterbodyForce& x) { return x.CS; };
  auto Cm = [](const AfterbodyForce& x) { return x.coefficients.Cm; };
  auto CL = [](const AfterbodyForce& x) { return x.coefficients.CL; };
  auto CA = [](const AfterbodyForce& x) { return x.coefficients.CA; };
  d.CS_aS = partial(true, CS);
  d.CS_aN = partial(false, CS);
  d.Cm_aS = partial(true, Cm);
  d.Cm_aN = partial(false, Cm);
  d.CL_aS = partial(true, CL);
  d.CL_aN = partial(false, CL);
  d.CA_aS = partial(true, CA);
  d.CA_aN = partial(false, CA);
  // Without an afterbody force at alpha0 (a symmetric capsule at zero incidence) its action point
  // is undefined; the derivatives then act at the arm of the increment, dC_m,aft / dC_S along
  // alpha_S (the afterbody's C_m about the CG over its C_S).
  if (!std::isfinite(d.xi_S) && d.CS_aS.value != 0.0) {
    d.xi_S = d.Cm_aS.value / d.CS_aS.value;
    d.xS_m = ref.point_B.x() + d.xi_S * ref.length_m;
  }
  return d;
}

}  // namespace capsule::aero
