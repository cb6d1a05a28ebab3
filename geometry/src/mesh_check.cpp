#include "capsule/geometry/mesh_check.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <optional>
#include <unordered_map>
#include <utility>

#include "capsule/common/error.hpp"

namespace capsule::geometry {

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using FaceIndex = SurfaceMesh::Face_index;
using Polygon = std::array<std::size_t, 3>;

bool has_repeated_index(const Triangle& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; }

std::vector<Point> cgal_points(const Mesh& mesh) {
  std::vector<Point> points;
  points.reserve(mesh.num_vertices());
  for (const Eigen::Vector3d& v : mesh.vertices_B) points.emplace_back(v.x(), v.y(), v.z());
  return points;
}

/// Edge and vertex-fan counts of MeshCheck, from the triangles without a repeated index.
struct Topology {
  std::size_t boundary_edges = 0;
  std::size_t non_manifold_edges = 0;
  std::size_t inconsistent_edges = 0;
  std::size_t non_manifold_vertices = 0;

  bool polygon_mesh() const { return non_manifold_edges == 0 && inconsistent_edges == 0 && non_manifold_vertices == 0; }
};

/// Union-find over the triangles of one vertex's star (a handful of entries).
std::size_t find_root(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

/// Walks the star of every vertex v: the spokes (v, w) of its triangles give each undirected
/// edge once, at its lower endpoint, and the fans are the star's triangles joined across
/// shared spokes. O(sum of d log d) over the vertex degrees d.
Topology topology(const Mesh& mesh) {
  const std::size_t nv = mesh.num_vertices();
  std::vector<std::size_t> offset(nv + 1, 0);
  for (const Triangle& t : mesh.triangles)
    if (!has_repeated_index(t))
      for (auto v : t) ++offset[v + 1];
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  std::vector<std::size_t> star(offset[nv]);
  {
    std::vector<std::size_t> cursor(offset.begin(), offset.end() - 1);
    for (std::size_t f = 0; f < mesh.num_triangles(); ++f)
      if (!has_repeated_index(mesh.triangles[f]))
        for (auto v : mesh.triangles[f]) star[cursor[v]++] = f;
  }

  struct Spoke {
    std::uint32_t to;
    std::uint32_t local;  ///< triangle's position in the star
    bool outgoing;        ///< the triangle runs v -> to
  };
  Topology topo;
  std::vector<Spoke> spokes;
  std::vector<std::size_t> parent;
  for (std::size_t v = 0; v < nv; ++v) {
    const std::size_t degree = offset[v + 1] - offset[v];
    if (degree == 0) continue;
    spokes.clear();
    parent.resize(degree);
    std::iota(parent.begin(), parent.end(), std::size_t{0});
    for (std::size_t i = 0; i < degree; ++i) {
      const Triangle& t = mesh.triangles[star[offset[v] + i]];
      const int k = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
      spokes.push_back({t[(k + 1) % 3], static_cast<std::uint32_t>(i), true});
      spokes.push_back({t[(k + 2) % 3], static_cast<std::uint32_t>(i), false});
    }
    std::sort(spokes.begin(), spokes.end(), [](const Spoke& a, const Spoke& b) { return a.to < b.to; });
    for (std::size_t begin = 0; begin < spokes.size();) {
      std::size_t end = begin;
      std::size_t outgoing = 0;
      for (; end < spokes.size() && spokes[end].to == spokes[begin].to; ++end) {
        outgoing += spokes[end].outgoing ? 1 : 0;
        parent[find_root(parent, spokes[end].local)] = find_root(parent, spokes[begin].local);
      }
      const std::size_t uses = end - begin;
      if (spokes[begin].to > v) {
        if (uses == 1) ++topo.boundary_edges;
        if (uses >= 3) ++topo.non_manifold_edges;
        if (uses == 2 && outgoing != 1) ++topo.inconsistent_edges;
      }
      begin = end;
    }
    std::size_t fans = 0;
    for (std::size_t i = 0; i < degree; ++i) fans += find_root(parent, i) == i ? 1 : 0;
    if (fans > 1) ++topo.non_manifold_vertices;
  }
  return topo;
}

std::vector<bool> degenerate_mask(const Mesh& mesh, const std::vector<Point>& points) {
  const auto collinear = Kernel().collinear_3_object();
  std::vector<bool> degenerate(mesh.num_triangles());
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
    const Triangle& t = mesh.triangles[f];
    degenerate[f] = has_repeated_index(t) || collinear(points[t[0]], points[t[1]], points[t[2]]);
  }
  return degenerate;
}

/// True for each triangle with distinct indices whose vertex set an earlier triangle has.
std::vector<bool> later_duplicate_mask(const Mesh& mesh) {
  std::vector<std::pair<Triangle, std::size_t>> keyed;
  keyed.reserve(mesh.num_triangles());
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
    Triangle key = mesh.triangles[f];
    if (has_repeated_index(key)) continue;
    std::sort(key.begin(), key.end());
    keyed.emplace_back(key, f);
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<bool> later(mesh.num_triangles(), false);
  for (std::size_t i = 1; i < keyed.size(); ++i)
    if (keyed[i].first == keyed[i - 1].first) later[keyed[i].second] = true;
  return later;
}

double signed_tetra_volume(const Mesh& mesh, std::size_t f) {
  return mesh.corner(f, 0).dot(mesh.corner(f, 1).cross(mesh.corner(f, 2))) / 6.0;
}

/// Records which polygons orient_polygon_soup reversed (an odd number of times).
struct ReversalRecorder : PMP::Default_orientation_visitor {
  explicit ReversalRecorder(std::vector<bool>* reversed_polygons) : reversed(reversed_polygons) {}
  void polygon_orientation_reversed(std::size_t p) { (*reversed)[p] = !(*reversed)[p]; }
  std::vector<bool>* reversed;
};

/// A CGAL surface built from a subset of the input triangles. Face i of `mesh` is polygon i
/// of `polygons` and input triangle `triangle_of_face[i]`; vertices are compacted (no
/// isolated vertex) and may be duplicated where orient_polygon_soup had to cut the soup.
struct Surface {
  SurfaceMesh mesh;
  std::vector<Point> points;
  std::vector<Polygon> polygons;
  std::vector<std::size_t> triangle_of_face;
  std::vector<bool> reversed;      ///< polygon i was reversed by orient_polygon_soup
  std::size_t duplicated_points = 0;
};

/// Builds the surface of the triangles with include[f]. Unless `known_polygon_mesh`, the soup
/// goes through orient_polygon_soup first. nullopt if CGAL still sees no polygon mesh.
std::optional<Surface> build_surface(const Mesh& mesh, const std::vector<Point>& points,
                                     const std::vector<bool>& include, bool known_polygon_mesh) {
  Surface s;
  constexpr std::size_t kUnused = static_cast<std::size_t>(-1);
  std::vector<std::size_t> compact(mesh.num_vertices(), kUnused);
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
    if (!include[f]) continue;
    Polygon polygon{};
    for (int k = 0; k < 3; ++k) {
      const auto v = mesh.triangles[f][k];
      if (compact[v] == kUnused) {
        compact[v] = s.points.size();
        s.points.push_back(points[v]);
      }
      polygon[k] = compact[v];
    }
    s.polygons.push_back(polygon);
    s.triangle_of_face.push_back(f);
  }
  s.reversed.assign(s.polygons.size(), false);
  if (!known_polygon_mesh) {
    const std::size_t before = s.points.size();
    PMP::orient_polygon_soup(s.points, s.polygons, CGAL::parameters::visitor(ReversalRecorder(&s.reversed)));
    s.duplicated_points = s.points.size() - before;
    if (!PMP::is_polygon_soup_a_polygon_mesh(s.polygons)) return std::nullopt;
  }
  PMP::polygon_soup_to_polygon_mesh(s.points, s.polygons, s.mesh);
  if (s.mesh.number_of_faces() != s.polygons.size()) return std::nullopt;
  return s;
}

/// CGAL's do_faces_intersect rule on input indices: triangles sharing an edge intersect
/// when they fold onto each other (coplanar, third corners on the same side of the edge);
/// sharing a vertex, when an opposite edge meets the other triangle; else when they meet.
/// Both triangles are non-degenerate and not the same vertex set.
bool triangles_intersect(const std::vector<Point>& p, const Triangle& s, const Triangle& t) {
  std::array<int, 3> in_t{-1, -1, -1};
  int shared = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (s[i] == t[j]) {
        in_t[i] = j;
        ++shared;
      }
  const Kernel kernel;
  const auto triangle = [&](const Triangle& u) { return Kernel::Triangle_3(p[u[0]], p[u[1]], p[u[2]]); };
  if (shared == 0) return kernel.do_intersect_3_object()(triangle(s), triangle(t));
  if (shared == 3) return false;
  if (shared == 2) {
    const int c = in_t[0] < 0 ? 0 : (in_t[1] < 0 ? 1 : 2);
    const int d = 3 - in_t[(c + 1) % 3] - in_t[(c + 2) % 3];
    const Point& a = p[s[(c + 1) % 3]];
    const Point& b = p[s[(c + 2) % 3]];
    return CGAL::coplanar(a, b, p[s[c]], p[t[d]]) && CGAL::coplanar_orientation(a, b, p[s[c]], p[t[d]]) == CGAL::POSITIVE;
  }
  const int i = in_t[0] >= 0 ? 0 : (in_t[1] >= 0 ? 1 : 2);
  const int j = in_t[i];
  const Kernel::Segment_3 opposite_s(p[s[(i + 1) % 3]], p[s[(i + 2) % 3]]);
  const Kernel::Segment_3 opposite_t(p[t[(j + 1) % 3]], p[t[(j + 2) % 3]]);
  const auto do_intersect = kernel.do_intersect_3_object();
  return do_intersect(triangle(s), opposite_t) || do_intersect(triangle(t), opposite_s);
}

/// CGAL's self_intersections on the surface, each pair re-judged on the input indices
/// (the surface may have cut apart triangles that share an input vertex or edge).
std::size_t count_self_intersections(const Surface& s, const Mesh& mesh, const std::vector<Point>& points) {
  std::vector<std::pair<FaceIndex, FaceIndex>> face_pairs;
  PMP::self_intersections<CGAL::Parallel_if_available_tag>(s.mesh, std::back_inserter(face_pairs));
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  pairs.reserve(face_pairs.size());
  for (const auto& [f, g] : face_pairs) {
    const std::size_t a = s.triangle_of_face[f.idx()];
    const std::size_t b = s.triangle_of_face[g.idx()];
    pairs.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return static_cast<std::size_t>(std::count_if(pairs.begin(), pairs.end(), [&](const auto& ab) {
    return triangles_intersect(points, mesh.triangles[ab.first], mesh.triangles[ab.second]);
  }));
}

/// Component id per face of the surface (CGAL connected_components); returns the count.
std::size_t label_components(const SurfaceMesh& sm, std::vector<std::size_t>& component_of_face) {
  component_of_face.assign(sm.number_of_faces(), 0);
  return PMP::connected_components(
      sm, CGAL::bind_property_maps(get(CGAL::face_index, sm), CGAL::make_property_map(component_of_face)));
}

bool on_border(const SurfaceMesh& sm, FaceIndex f) {
  for (auto h : CGAL::halfedges_around_face(sm.halfedge(f), sm))
    if (sm.is_border(sm.opposite(h))) return true;
  return false;
}

/// Closed components of the surface (n of them, id per face) whose input triangles enclose
/// a negative volume.
std::size_t count_inward_components(const Surface& s, const Mesh& mesh, const std::vector<std::size_t>& component,
                                    std::size_t n) {
  std::vector<double> volume(n, 0.0);
  std::vector<bool> closed(n, true);
  for (FaceIndex f : s.mesh.faces()) {
    volume[component[f.idx()]] += signed_tetra_volume(mesh, s.triangle_of_face[f.idx()]);
    if (on_border(s.mesh, f)) closed[component[f.idx()]] = false;
  }
  std::size_t inward = 0;
  for (std::size_t c = 0; c < n; ++c) inward += closed[c] && volume[c] < 0.0 ? 1 : 0;
  return inward;
}

bool same_winding(const Polygon& p, const std::array<std::size_t, 3>& q) {
  for (int k = 0; k < 3; ++k)
    if (q[k] == p[0]) return q[(k + 1) % 3] == p[1];
  return true;
}

std::array<std::size_t, 3> face_vertices(const SurfaceMesh& sm, FaceIndex f) {
  std::array<std::size_t, 3> v{};
  int k = 0;
  for (auto vd : CGAL::vertices_around_face(sm.halfedge(f), sm))
    if (k < 3) v[k++] = vd.idx();
  return v;
}

/// Surface faces to flip so that every component bounds its volume outward: CGAL
/// orient_to_bound_a_volume for a closed self-intersection-free surface, otherwise the
/// sign of each component's volume. Sets *by_volume_sign when the fallback was taken.
std::vector<bool> outward_flips(Surface& s, bool* by_volume_sign) {
  std::vector<bool> flip(s.polygons.size(), false);
  *by_volume_sign = !s.polygons.empty();
  if (s.polygons.empty()) return flip;
  if (CGAL::is_closed(s.mesh) && !PMP::does_self_intersect<CGAL::Parallel_if_available_tag>(s.mesh)) {
    try {
      PMP::orient_to_bound_a_volume(s.mesh);
      for (FaceIndex f : s.mesh.faces()) flip[f.idx()] = !same_winding(s.polygons[f.idx()], face_vertices(s.mesh, f));
      *by_volume_sign = false;
      return flip;
    } catch (const CGAL::Failure_exception&) {
      std::fill(flip.begin(), flip.end(), false);
    }
  }
  std::vector<std::size_t> component;
  const std::size_t n = label_components(s.mesh, component);
  std::vector<double> volume(n, 0.0);
  for (std::size_t i = 0; i < s.polygons.size(); ++i) {
    const Polygon& p = s.polygons[i];
    const auto& a = s.points[p[0]];
    const auto& b = s.points[p[1]];
    const auto& c = s.points[p[2]];
    const Eigen::Vector3d va(a.x(), a.y(), a.z()), vb(b.x(), b.y(), b.z()), vc(c.x(), c.y(), c.z());
    volume[component[i]] += va.dot(vb.cross(vc)) / 6.0;
  }
  for (std::size_t i = 0; i < s.polygons.size(); ++i) flip[i] = volume[component[i]] < 0.0;
  return flip;
}

/// Marks for removal the collinear triangles (distinct indices, include[f]) whose removal
/// leaves no edge with a single triangle, judged one after the other; returns how many
/// such triangles were kept.
std::size_t remove_safe_collinear(const Mesh& mesh, const std::vector<bool>& degenerate, std::vector<bool>& include,
                                  std::size_t* removed) {
  const auto key = [](std::uint32_t a, std::uint32_t b) {
    return (std::uint64_t{std::min(a, b)} << 32) | std::uint64_t{std::max(a, b)};
  };
  std::unordered_map<std::uint64_t, std::size_t> uses;
  std::vector<std::size_t> candidates;
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
    if (!include[f] || !degenerate[f]) continue;
    candidates.push_back(f);
    const Triangle& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) uses.emplace(key(t[k], t[(k + 1) % 3]), 0);
  }
  if (candidates.empty()) return 0;
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
    if (!include[f]) continue;
    const Triangle& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k)
      if (auto it = uses.find(key(t[k], t[(k + 1) % 3])); it != uses.end()) ++it->second;
  }
  std::size_t kept = 0;
  for (std::size_t f : candidates) {
    const Triangle& t = mesh.triangles[f];
    bool opens_edge = false;
    for (int k = 0; k < 3; ++k) opens_edge = opens_edge || uses[key(t[k], t[(k + 1) % 3])] == 2;
    if (opens_edge) {
      ++kept;
      continue;
    }
    include[f] = false;
    ++*removed;
    for (int k = 0; k < 3; ++k) --uses[key(t[k], t[(k + 1) % 3])];
  }
  return kept;
}

void note_remaining(const MeshCheck& after, RepairReport& report) {
  auto note = [&](std::size_t n, const std::string& what) {
    if (n > 0) report.notes.push_back(std::to_string(n) + " " + what);
  };
  note(after.boundary_edges, "boundary edges left open: filling a hole needs new triangles");
  note(after.non_manifold_edges, "non-manifold edges left: which sheets belong together is a modelling decision");
  note(after.non_manifold_vertices, "non-manifold (pinched) vertices left: separating them would add vertices");
  note(after.inconsistent_edges, "edges still inconsistently oriented: no consistent winding exists across them");
  note(after.self_intersections, "self-intersecting triangle pairs left: resolving them needs remeshing");
  note(report.kept_degenerate_faces, "degenerate faces kept: removing them would open the surface (collapse needs remeshing)");
  if (!after.self_intersections_checked) report.notes.push_back("self-intersections could not be checked");
}

}  // namespace

bool MeshCheck::outward_oriented() const {
  return closed() && consistently_oriented() && signed_volume_m3 > 0.0 && inward_components == 0;
}

bool MeshCheck::valid_solid() const {
  return triangles > 0 && outward_oriented() && manifold() && self_intersections_checked && self_intersections == 0 &&
         degenerate_faces == 0 && duplicate_faces == 0;
}

std::ostream& operator<<(std::ostream& os, const MeshCheck& c) {
  os << c.triangles << " triangles, " << c.vertices << " vertices, connected components: " << c.connected_components
     << "\n";
  if (!c.array_error.empty()) return os << "invalid arrays: " << c.array_error << "\nNOT a valid solid\n";
  const auto yes = [](bool b) { return b ? "yes" : "NO"; };
  os << "closed: " << yes(c.closed()) << " (" << c.boundary_edges << " boundary edges)\n"
     << "manifold: " << yes(c.manifold()) << " (" << c.non_manifold_edges << " non-manifold edges, "
     << c.non_manifold_vertices << " non-manifold vertices)\n"
     << "consistently oriented: " << yes(c.consistently_oriented()) << " (" << c.inconsistent_edges
     << " inconsistent edges)\n"
     << "outward: " << yes(c.outward_oriented()) << " (signed volume " << c.signed_volume_m3 << " m^3, "
     << c.inward_components << " inward components)\n"
     << "degenerate faces: " << c.degenerate_faces << "\n"
     << "duplicate faces: " << c.duplicate_faces << "\n"
     << "self-intersecting triangle pairs: ";
  if (c.self_intersections_checked)
    os << c.self_intersections << "\n";
  else
    os << "not checked\n";
  return os << (c.valid_solid() ? "valid solid" : "NOT a valid solid") << "\n";
}

std::ostream& operator<<(std::ostream& os, const RepairReport& r) {
  os << "removed " << r.removed_degenerate_faces << " degenerate and " << r.removed_duplicate_faces
     << " duplicate faces, kept " << r.kept_degenerate_faces << " degenerate faces, flipped " << r.reoriented_faces
     << " faces" << (r.orientation_fixed_outward ? " (now outward)" : "") << "\n";
  for (const std::string& note : r.notes) os << "note: " << note << "\n";
  return os;
}

MeshCheck check_mesh(const Mesh& mesh) {
  MeshCheck c;
  c.triangles = mesh.num_triangles();
  c.vertices = mesh.num_vertices();
  c.array_error = validate_arrays(mesh);
  if (!c.array_error.empty()) return c;

  const Topology topo = topology(mesh);
  c.boundary_edges = topo.boundary_edges;
  c.non_manifold_edges = topo.non_manifold_edges;
  c.non_manifold_vertices = topo.non_manifold_vertices;
  c.inconsistent_edges = topo.inconsistent_edges;

  const std::vector<Point> points = cgal_points(mesh);
  const std::vector<bool> degenerate = degenerate_mask(mesh, points);
  const std::vector<bool> later_duplicate = later_duplicate_mask(mesh);
  std::vector<bool> include(mesh.num_triangles());
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
    c.degenerate_faces += degenerate[f] ? 1 : 0;
    c.duplicate_faces += later_duplicate[f] ? 1 : 0;
    c.signed_volume_m3 += signed_tetra_volume(mesh, f);
    include[f] = !degenerate[f] && !later_duplicate[f];
  }

  try {
    const bool known_polygon_mesh = topo.polygon_mesh() && c.degenerate_faces == 0 && c.duplicate_faces == 0;
    const std::optional<Surface> surface = build_surface(mesh, points, include, known_polygon_mesh);
    if (!surface) return c;
    c.self_intersections = count_self_intersections(*surface, mesh, points);
    c.self_intersections_checked = true;
    std::vector<std::size_t> component;
    c.connected_components = label_components(surface->mesh, component);
    if (c.closed() && c.consistently_oriented())
      c.inward_components = count_inward_components(*surface, mesh, component, c.connected_components);
  } catch (const CGAL::Failure_exception&) {
  }
  return c;
}

Mesh repair_mesh(const Mesh& mesh, RepairReport* report_out) {
  if (const std::string why = validate_arrays(mesh); !why.empty()) throw InputError("cannot repair the mesh: " + why);
  RepairReport report;
  const std::size_t n = mesh.num_triangles();
  const std::vector<Point> points = cgal_points(mesh);
  const std::vector<bool> degenerate = degenerate_mask(mesh, points);
  const std::vector<bool> later_duplicate = later_duplicate_mask(mesh);

  std::vector<bool> include(n, true);
  for (std::size_t f = 0; f < n; ++f) {
    if (has_repeated_index(mesh.triangles[f])) {
      include[f] = false;
      ++report.removed_degenerate_faces;
    } else if (later_duplicate[f]) {
      include[f] = false;
      ++report.removed_duplicate_faces;
    }
  }
  report.kept_degenerate_faces = remove_safe_collinear(mesh, degenerate, include, &report.removed_degenerate_faces);

  std::vector<bool> flip(n, false);
  try {
    std::optional<Surface> surface = build_surface(mesh, points, include, false);
    if (surface) {
      bool by_volume_sign = false;
      const std::vector<bool> outward = outward_flips(*surface, &by_volume_sign);
      for (std::size_t i = 0; i < surface->polygons.size(); ++i)
        flip[surface->triangle_of_face[i]] = surface->reversed[i] != outward[i];
      if (by_volume_sign)
        report.notes.push_back(
            "surface open or self-intersecting: each component oriented by the sign of its volume, "
            "not by orient_to_bound_a_volume");
      if (surface->duplicated_points > 0)
        report.notes.push_back("orient_polygon_soup had to cut the surface at " +
                               std::to_string(surface->duplicated_points) +
                               " vertices (non-manifold or non-orientable): orientation across the cuts is arbitrary");
    } else {
      report.notes.push_back("CGAL could not make a polygon mesh of the triangles: orientation left unchanged");
    }
  } catch (const CGAL::Failure_exception& e) {
    std::fill(flip.begin(), flip.end(), false);
    report.notes.push_back(std::string("CGAL failed while orienting, orientation left unchanged: ") + e.what());
  }

  Mesh repaired;
  repaired.vertices_B = mesh.vertices_B;
  for (std::size_t f = 0; f < n; ++f) {
    if (!include[f]) continue;
    Triangle t = mesh.triangles[f];
    if (flip[f]) {
      std::swap(t[1], t[2]);
      ++report.reoriented_faces;
    }
    repaired.triangles.push_back(t);
    repaired.parts.push_back(mesh.parts[f]);
  }

  const MeshCheck after = check_mesh(repaired);
  report.orientation_fixed_outward = report.reoriented_faces > 0 && after.outward_oriented();
  note_remaining(after, report);
  if (report_out) *report_out = std::move(report);
  return repaired;
}

}  // namespace capsule::geometry
