// capsule.geometry: meshes (read, generated, checked), their arrays, mass properties.
#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/units.hpp"
#include "capsule/geometry/mass_properties.hpp"
#include "capsule/geometry/mesh.hpp"
#include "capsule/geometry/mesh_check.hpp"
#include "capsule/geometry/mesh_io.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/studies/json.hpp"

namespace capsule::python {
namespace {

using geometry::Mesh;

// Keyword spelling of a preset parameter: "shoulder-radius" -> "shoulder_radius".
std::string keyword(std::string name) {
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

Mesh mesh_from_arrays(py::handle vertices, py::handle triangles, py::handle parts) {
  Mesh mesh;
  const auto v = as_doubles(vertices, "vertices");
  if (v.ndim() != 2 || v.shape(1) != 3) throw InputError("vertices", "an (n, 3) array of positions in metres is needed");
  mesh.vertices_B.resize(static_cast<std::size_t>(v.shape(0)));
  for (std::size_t i = 0; i < mesh.vertices_B.size(); ++i)
    mesh.vertices_B[i] = {v.data()[3 * i], v.data()[3 * i + 1], v.data()[3 * i + 2]};
  const auto t = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(triangles);
  if (!t || t.ndim() != 2 || t.shape(1) != 3)
    throw InputError("triangles", "an (m, 3) array of vertex indices is needed");
  mesh.triangles.resize(static_cast<std::size_t>(t.shape(0)));
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::int64_t i = t.data()[3 * f + static_cast<std::size_t>(k)];
      if (i < 0 || static_cast<std::size_t>(i) >= mesh.vertices_B.size())
        throw InputError("triangles", "triangle " + std::to_string(f) + " names vertex " + std::to_string(i) +
                                          " of " + std::to_string(mesh.vertices_B.size()));
      mesh.triangles[f][static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(i);
    }
  if (parts.is_none()) {
    mesh.parts.assign(mesh.triangles.size(), geometry::Part::other);
    if (!mesh.triangles.empty()) geometry::tag_parts_by_geometry(mesh);
  } else {
    for (py::handle p : parts) {
      if (py::isinstance<py::str>(p)) {
        const auto part = geometry::part_from_string(p.cast<std::string>());
        if (!part) throw InputError("parts", "unknown part '" + p.cast<std::string>() + "'");
        mesh.parts.push_back(*part);
      } else {
        const auto code = p.cast<long>();
        if (code < 0 || code >= static_cast<long>(geometry::kAllParts.size()))
          throw InputError("parts", "part codes are 0..4 (capsule.PART_NAMES), got " + std::to_string(code));
        mesh.parts.push_back(static_cast<geometry::Part>(code));
      }
    }
    if (mesh.parts.size() != mesh.triangles.size())
      throw InputError("parts", "one part per triangle is needed: " + std::to_string(mesh.parts.size()) + " for " +
                                    std::to_string(mesh.triangles.size()) + " triangles");
  }
  if (const std::string error = geometry::validate_arrays(mesh); !error.empty()) throw InputError("mesh", error);
  return mesh;
}

py::dict part_counts(const Mesh& mesh) {
  py::dict d;
  for (const auto& [part, n] : mesh.part_counts()) d[py::str(std::string(geometry::to_string(part)))] = n;
  return d;
}

std::string mesh_repr(const Mesh& mesh) {
  std::ostringstream s;
  s << "<capsule.Mesh: " << mesh.num_vertices() << " vertices, " << mesh.num_triangles() << " triangles";
  const char* sep = " (";
  for (const auto& [part, n] : mesh.part_counts()) {
    s << sep << geometry::to_string(part) << ' ' << n;
    sep = ", ";
  }
  if (!mesh.part_counts().empty()) s << ")";
  s << ">";
  return s.str();
}

py::dict mass_dict(const geometry::MassProperties& m, bool shell) {
  py::dict d;
  d["mass_kg"] = m.mass_kg;
  d["model"] = shell ? "thin shell" : "uniform solid";
  d["center_of_mass_m"] = to_numpy(m.centroid_B);
  d["inertia_kgm2"] = to_numpy(m.inertia_about_centroid);
  d["principal_moments_kgm2"] = to_numpy(m.principal_moments);
  d["principal_axes_B"] = to_numpy(m.principal_axes_B);
  return d;
}

}  // namespace

void bind_geometry(py::module_& m) {
  py::module_ g = make_area(m, "geometry",
                            "Meshes of capsules in body axes B (docs/notation.md), metres: read from files, generated "
                            "from the shape presets, checked, and their mass properties.");
  py::tuple names(geometry::kAllParts.size());
  for (std::size_t k = 0; k < geometry::kAllParts.size(); ++k) names[k] = std::string(geometry::to_string(geometry::kAllParts[k]));
  g.attr("PART_NAMES") = names;

  py::class_<Mesh>(g, "Mesh", R"doc(A triangle mesh in body axes B, metres.

Origin at the heat-shield apex, x_B forward out of the heat shield (the afterbody at negative
x_B); triangles counter-clockwise seen from outside, so (v1 - v0) x (v2 - v0) points out.

Mesh(vertices, triangles, parts=None): from an (n, 3) float array of positions (m) and an
(m, 3) integer array of vertex indices; parts is one name or code (PART_NAMES) per triangle,
or None to tag them by geometry as the mesh readers do.)doc")
      .def(py::init([](py::handle vertices, py::handle triangles, py::handle parts) {
             return mesh_from_arrays(vertices, triangles, parts);
           }),
           py::arg("vertices"), py::arg("triangles"), py::arg("parts") = py::none())
      .def_property_readonly(
          "vertices", [](py::object self) { return view_vec3(self.cast<const Mesh&>().vertices_B, self); },
          "(n, 3) float64, metres, body axes: a read-only view of the mesh's own array (no copy).")
      .def_property_readonly(
          "triangles",
          [](py::object self) {
            const Mesh& mesh = self.cast<const Mesh&>();
            const std::uint32_t* p = mesh.triangles.empty() ? nullptr : mesh.triangles.front().data();
            return view(std::span<const std::uint32_t>(p, 3 * mesh.triangles.size()), self,
                        {static_cast<py::ssize_t>(mesh.triangles.size()), 3});
          },
          "(m, 3) uint32 vertex indices, outward (counter-clockwise from outside): a read-only view (no copy).")
      .def_property_readonly(
          "parts",
          [](py::object self) {
            const Mesh& mesh = self.cast<const Mesh&>();
            static_assert(sizeof(geometry::Part) == 1);
            return view(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(mesh.parts.data()),
                                                      mesh.parts.size()),
                        self);
          },
          "(m,) uint8 part code per triangle, an index into PART_NAMES: a read-only view (no copy).")
      .def_property_readonly(
          "part_names",
          [](const Mesh& mesh) {
            py::list l;
            for (geometry::Part p : mesh.parts) l.append(std::string(geometry::to_string(p)));
            return l;
          },
          "The part of each triangle by name (a list, one str per triangle).")
      .def_property_readonly(
          "normals",
          [](const Mesh& mesh) {
            std::vector<Eigen::Vector3d> n(mesh.num_triangles());
            for (std::size_t f = 0; f < n.size(); ++f) {
              const Eigen::Vector3d a = mesh.doubled_area_normal(f);
              const double len = a.norm();
              n[f] = len > 0 ? Eigen::Vector3d(a / len) : Eigen::Vector3d::Zero();
            }
            return adopt_vec3(std::move(n));
          },
          "(m, 3) unit outward normal of each triangle, body axes (zero for a degenerate one); computed.")
      .def_property_readonly(
          "areas",
          [](const Mesh& mesh) {
            std::vector<double> a(mesh.num_triangles());
            for (std::size_t f = 0; f < a.size(); ++f) a[f] = 0.5 * mesh.doubled_area_normal(f).norm();
            return adopt(std::move(a));
          },
          "(m,) area of each triangle, m^2; computed.")
      .def_property_readonly(
          "centroids",
          [](const Mesh& mesh) {
            std::vector<Eigen::Vector3d> c(mesh.num_triangles());
            for (std::size_t f = 0; f < c.size(); ++f)
              c[f] = (mesh.corner(f, 0) + mesh.corner(f, 1) + mesh.corner(f, 2)) / 3.0;
            return adopt_vec3(std::move(c));
          },
          "(m, 3) centroid of each triangle, m, body axes; computed.")
      .def_property_readonly("num_vertices", &Mesh::num_vertices, "The number of vertices.")
      .def_property_readonly("num_triangles", &Mesh::num_triangles, "The number of triangles.")
      .def("part_counts", &part_counts, "Triangles per part name, for the parts that occur.")
      .def(
          "bounds",
          [](const Mesh& mesh) {
            const geometry::Bounds b = geometry::bounds(mesh);
            return py::make_tuple(to_numpy(b.min_B), to_numpy(b.max_B));
          },
          "(min, max): the axis-aligned bounds of the vertices, m, body axes.")
      .def("max_diameter_m", &geometry::max_diameter_normal_to_x_m,
           "The largest diameter normal to x_B, m (twice the largest vertex distance from the x_B axis).")
      .def("area_m2", &geometry::surface_area_m2, "The surface area, m^2.")
      .def("volume_m3", &geometry::enclosed_volume_m3, "The enclosed volume, m^3 (signed: negative if inward).")
      .def(
          "check",
          [](const Mesh& mesh) {
            geometry::MeshCheck c;
            {
              py::gil_scoped_release release;
              c = geometry::check_mesh(mesh);
            }
            return from_json(studies::mesh_check_json(c));
          },
          "The mesh checks of `capsule mesh check` (CGAL): a dict with its JSON keys (closed, manifold, "
          "outward_oriented, self_intersections, ..., valid_solid).")
      .def("warnings", &geometry::surface_warnings,
           "What aero warns of for this surface (open, inside out, zero-area triangles): a list of str.")
      .def(
          "repair",
          [](const Mesh& mesh) {
            geometry::RepairReport r;
            Mesh out;
            {
              py::gil_scoped_release release;
              out = geometry::repair_mesh(mesh, &r);
            }
            py::dict d;
            d["removed_degenerate_faces"] = r.removed_degenerate_faces;
            d["removed_duplicate_faces"] = r.removed_duplicate_faces;
            d["reoriented_faces"] = r.reoriented_faces;
            d["orientation_fixed_outward"] = r.orientation_fixed_outward;
            d["notes"] = r.notes;
            return py::make_tuple(std::move(out), d);
          },
          "(repaired mesh, report): `capsule mesh check --repair` without the file.")
      .def(
          "mass_properties",
          [](const Mesh& mesh, std::optional<double> mass_kg, std::optional<double> density, bool shell) {
            const geometry::MassSpec spec{mass_kg.value_or(0.0), density.value_or(0.0)};
            return mass_dict(shell ? geometry::shell_mass_properties(mesh, spec)
                                   : geometry::solid_mass_properties(mesh, spec),
                             shell);
          },
          py::kw_only(), py::arg("mass_kg") = py::none(), py::arg("density") = py::none(), py::arg("shell") = false,
          "Mass properties of a uniform solid (density kg/m^3) or thin shell (kg/m^2), or of the given mass_kg: "
          "a dict with mass_kg, center_of_mass_m, inertia_kgm2 (about the centre of mass, body axes), "
          "principal_moments_kgm2 and principal_axes_B (columns).")
      .def(
          "write",
          [](const Mesh& mesh, const std::string& path) {
            py::gil_scoped_release release;
            geometry::write_mesh(mesh, path);
          },
          py::arg("path"),
          "Writes the mesh (m) as .stl, .ply, .obj or .glb by the extension; a failed write leaves no file.")
      .def("__repr__", &mesh_repr);

  g.def(
      "load_mesh",
      [](const std::string& path, const std::string& units, bool retag_parts) {
        geometry::ReadOptions o;
        o.units = parse_length_unit(units, "units");
        o.retag_parts = retag_parts;
        py::gil_scoped_release release;
        return geometry::read_mesh(path, o);
      },
      py::arg("path"), py::arg("units") = "m", py::kw_only(), py::arg("retag_parts") = false,
      "Reads a mesh file (STL, OBJ, PLY, OFF, glTF/GLB; assimp) whose coordinates are in `units` (m, cm, mm, in, "
      "ft) into body axes, metres. Parts come from the file's groups where it has them, else from the geometry.");

  g.def(
      "shape",
      [](const std::string& name, std::optional<int> segments, std::optional<double> max_edge_m, py::kwargs params) {
        const geometry::ShapePreset& preset = geometry::shape_preset(name);
        geometry::ShapeValues values;
        for (const auto& [k, v] : params) {
          const std::string key = k.cast<std::string>();
          std::string param;
          for (const auto& p : preset.parameters)
            if (keyword(p.name) == key || p.name == key) param = p.name;
          if (param.empty()) {
            std::string list;
            for (const auto& p : preset.parameters) list += (list.empty() ? "" : ", ") + keyword(p.name);
            throw InputError(key, "shape '" + name + "' has no such parameter (its parameters: " + list + ")");
          }
          values[param] = as_vec3(py::make_tuple(v, 0, 0), key).x();
        }
        geometry::Resolution r;
        if (segments) r.azimuthal_segments = *segments;
        if (max_edge_m && !(std::isfinite(*max_edge_m) && *max_edge_m > 0))
          throw InputError("max_edge_m", "must be a positive length in metres (got " + number_text(*max_edge_m) + ")");
        if (max_edge_m) r.max_edge_m = *max_edge_m;
        py::gil_scoped_release release;
        return geometry::generate_shape(name, values, r);
      },
      py::arg("name"), py::kw_only(), py::arg("segments") = py::none(), py::arg("max_edge_m") = py::none(),
      "The mesh of a shape preset (capsule.shapes() lists them): shape('gemini', shoulder_radius=0.1, segments=90). "
      "Parameters are the presets' (docs/shapes.md), in metres or, ending in _deg, degrees; segments is the "
      "azimuthal count (180), max_edge_m the longest edge instead.");

  g.def(
      "shapes",
      [] {
        py::dict out;
        for (const auto& p : geometry::shape_presets()) {
          py::dict params;
          for (const auto& q : p.parameters) {
            py::dict d;
            d["default"] = q.default_value;
            d["description"] = q.description;
            params[py::str(keyword(q.name))] = d;
          }
          py::dict d;
          d["description"] = p.description;
          d["parameters"] = params;
          out[py::str(p.name)] = d;
        }
        return out;
      },
      "The shape presets: name -> {description, parameters: keyword -> {default, description}}.");
}

}  // namespace capsule::python
