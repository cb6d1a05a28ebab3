// capsule mesh generate | check | convert | shapes
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/core.h>
#include <fmt/ostream.h>

#include "capsule/common/error.hpp"
#include "capsule/geometry/mass_properties.hpp"
#include "capsule/geometry/mesh_check.hpp"
#include "capsule/geometry/mesh_io.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/studies/json.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace capsule::cli {
namespace {

namespace fs = std::filesystem;
using geometry::Mesh;

void require_writable_output(const fs::path& out) {
  if (!geometry::is_writable_extension(out))
    throw UsageError("-o " + out.string() + ": unsupported output format (use .stl, .ply, .obj or .glb)");
}

// ---- generate ---------------------------------------------------------------------------

struct GenerateArgs {
  std::string shape;
  ShapeOptions shape_options;
  fs::path output;
  bool json = false;
};

void run_generate(const GenerateArgs& a) {
  require_writable_output(a.output);
  const geometry::ShapeValues values = a.shape_options.overrides_for(a.shape);
  const geometry::Profile profile = geometry::make_profile(a.shape, values);
  const Mesh mesh = geometry::revolve(profile, a.shape_options.resolution());
  geometry::write_mesh(mesh, a.output);

  const geometry::ProfileProperties exact = profile.properties();
  const double area = geometry::surface_area_m2(mesh), volume = geometry::enclosed_volume_m3(mesh);
  if (a.json) {
    nlohmann::json params = nlohmann::json::object();
    for (const auto& p : geometry::shape_preset(a.shape).parameters)
      params[p.name] = values.count(p.name) ? values.at(p.name) : p.default_value;
    print_json({{"shape", a.shape},
                {"parameters", params},
                {"file", a.output.string()},
                {"triangles", mesh.num_triangles()},
                {"vertices", mesh.num_vertices()},
                {"parts", parts_json(mesh)},
                {"max_edge_m", geometry::max_edge_length(mesh)},
                {"area_m2", area},
                {"volume_m3", volume},
                {"exact_area_m2", exact.area_m2},
                {"exact_volume_m3", exact.volume_m3},
                {"max_radius_m", exact.max_radius_m},
                {"length_m", exact.length_m}});
    return;
  }
  fmt::print("{}: {} triangles, {} vertices -> {}\n", a.shape, mesh.num_triangles(), mesh.num_vertices(),
             a.output.string());
  fmt::print("  max radius {:.4f} m, length {:.4f} m, longest edge {:.4f} m\n", exact.max_radius_m, exact.length_m,
             geometry::max_edge_length(mesh));
  fmt::print("  area   {:.6f} m^2 (exact {:.6f}, {:+.2e})\n", area, exact.area_m2, area / exact.area_m2 - 1);
  fmt::print("  volume {:.6f} m^3 (exact {:.6f}, {:+.2e})\n", volume, exact.volume_m3, volume / exact.volume_m3 - 1);
}

// ---- check ------------------------------------------------------------------------------

struct CheckArgs {
  fs::path input;
  std::string units = "m";
  std::optional<double> mass_kg;
  std::optional<double> density;
  bool shell = false;
  bool repair = false;
  fs::path output;
  bool json = false;
};

void run_check(const CheckArgs& a) {
  if (a.repair && a.output.empty()) throw UsageError("--repair needs -o OUT for the repaired mesh");
  if (!a.repair && !a.output.empty()) throw UsageError("-o is only used with --repair");
  if (a.repair) require_writable_output(a.output);
  geometry::ReadOptions ro;
  ro.units = capsule::parse_length_unit(a.units);
  geometry::ReadReport rr;
  Mesh mesh = geometry::read_mesh(a.input, ro, &rr);
  const geometry::MeshCheck check = geometry::check_mesh(mesh);

  std::optional<geometry::RepairReport> repair;
  if (a.repair) {
    geometry::RepairReport report;
    mesh = geometry::repair_mesh(mesh, &report);
    geometry::write_mesh(mesh, a.output);
    repair = report;
  }
  const geometry::MeshCheck after = repair ? geometry::check_mesh(mesh) : check;

  const geometry::VolumeIntegrals vol = geometry::volume_integrals(mesh);
  const double area = geometry::surface_area_m2(mesh);
  const geometry::Bounds box = geometry::bounds(mesh);
  std::optional<geometry::MassProperties> mass;
  std::string mass_note;
  if (a.mass_kg || a.density) {
    const geometry::MassSpec spec{a.mass_kg.value_or(0.0), a.density.value_or(0.0)};
    if (!a.shell && !after.valid_solid())
      mass_note = "the mesh is not a valid closed outward solid: solid mass properties are not computed";
    else
      mass = a.shell ? geometry::shell_mass_properties(mesh, spec) : geometry::solid_mass_properties(mesh, spec);
  }
  const Eigen::Vector3d centroid = vol.volume_m3 != 0.0 ? Eigen::Vector3d(vol.first_moment_m4 / vol.volume_m3)
                                                        : Eigen::Vector3d::Zero();

  if (a.json) {
    nlohmann::json j = studies::mesh_check_json(check);
    j["file"] = a.input.string();
    j["units"] = a.units;
    j["parts_from_file"] = rr.parts_from_file;
    j["area_m2"] = area;
    j["volume_m3"] = vol.volume_m3;
    j["centroid_m"] = vector_json(centroid);
    j["parts"] = parts_json(mesh);
    j["bounds_m"] = {{"min", vector_json(box.min_B)}, {"max", vector_json(box.max_B)}};
    if (mass) {
      j["mass_kg"] = mass->mass_kg;
      j["model"] = a.shell ? "thin shell" : "uniform solid";
      j["center_of_mass_m"] = vector_json(mass->centroid_B);
      j["inertia_kgm2"] = matrix_json(mass->inertia_about_centroid);
      j["principal_moments_kgm2"] = vector_json(mass->principal_moments);
    }
    if (!mass_note.empty()) j["mass_note"] = mass_note;
    if (repair) {
      j["repair"] = {{"output", a.output.string()},
                     {"removed_degenerate_faces", repair->removed_degenerate_faces},
                     {"removed_duplicate_faces", repair->removed_duplicate_faces},
                     {"reoriented_faces", repair->reoriented_faces},
                     {"orientation_fixed_outward", repair->orientation_fixed_outward},
                     {"notes", repair->notes},
                     {"after", studies::mesh_check_json(after)}};
    }
    print_json(j);
    return;
  }
  auto yes = [](bool b) { return b ? "yes" : "NO"; };
  // Rounding noise of an axisymmetric mesh (1e-17 m) would print as "-0.0000".
  auto c = [](double x) { return std::abs(x) < 1e-12 ? 0.0 : x; };
  fmt::print("{}: {} triangles, {} vertices{}\n", a.input.string(), check.triangles, check.vertices,
             rr.parts_from_file ? "" : " (parts tagged by geometry)");
  fmt::print("  closed {} ({} boundary edges), manifold {} ({} edges, {} vertices non-manifold)\n", yes(check.closed()),
             check.boundary_edges, yes(check.manifold()), check.non_manifold_edges, check.non_manifold_vertices);
  fmt::print("  outward {} ({} inconsistent edges), self-intersections {}, degenerate {}, duplicate {}, components {}\n",
             yes(check.outward_oriented()), check.inconsistent_edges, check.self_intersections, check.degenerate_faces,
             check.duplicate_faces, check.connected_components);
  fmt::print("  parts:");
  for (const auto& [part, n] : mesh.part_counts()) fmt::print(" {} {}", geometry::to_string(part), n);
  fmt::print("\n  bounds [{:.4f} {:.4f} {:.4f}] .. [{:.4f} {:.4f} {:.4f}] m\n", c(box.min_B.x()), c(box.min_B.y()),
             c(box.min_B.z()), c(box.max_B.x()), c(box.max_B.y()), c(box.max_B.z()));
  fmt::print("  area {:.6f} m^2, volume {:.6f} m^3, volume centroid [{:.5f} {:.5f} {:.5f}] m\n", area, vol.volume_m3,
             c(centroid.x()), c(centroid.y()), c(centroid.z()));
  if (mass) {
    const auto& I = mass->inertia_about_centroid;
    fmt::print("  {} of {:.3f} kg: centre of mass [{:.5f} {:.5f} {:.5f}] m\n", a.shell ? "thin shell" : "uniform solid",
               mass->mass_kg, c(mass->centroid_B.x()), c(mass->centroid_B.y()), c(mass->centroid_B.z()));
    // Products of inertia below 1e-12 of the largest moment are rounding noise.
    auto ci = [&](double x) { return std::abs(x) < 1e-12 * I.cwiseAbs().maxCoeff() ? 0.0 : x; };
    fmt::print("  inertia about it, kg m^2: [[{:.4g} {:.4g} {:.4g}] [{:.4g} {:.4g} {:.4g}] [{:.4g} {:.4g} {:.4g}]]\n",
               ci(I(0, 0)), ci(I(0, 1)), ci(I(0, 2)), ci(I(1, 0)), ci(I(1, 1)), ci(I(1, 2)), ci(I(2, 0)), ci(I(2, 1)),
               ci(I(2, 2)));
  }
  if (!mass_note.empty()) fmt::print("  {}\n", mass_note);
  if (repair) {
    fmt::print("  repair -> {}: removed {} degenerate and {} duplicate faces, reoriented {} faces\n", a.output.string(),
               repair->removed_degenerate_faces, repair->removed_duplicate_faces, repair->reoriented_faces);
    for (const auto& n : repair->notes) fmt::print("    note: {}\n", n);
    fmt::print("  after repair: closed {}, manifold {}, outward {}\n", yes(after.closed()), yes(after.manifold()),
               yes(after.outward_oriented()));
  }
}

// ---- convert ----------------------------------------------------------------------------

struct ConvertArgs {
  fs::path input, output;
  std::string units = "m";
  bool json = false;
};

void run_convert(const ConvertArgs& a) {
  require_writable_output(a.output);
  geometry::ReadOptions ro;
  ro.units = capsule::parse_length_unit(a.units);
  geometry::ReadReport rr;
  const Mesh mesh = geometry::read_mesh(a.input, ro, &rr);
  geometry::write_mesh(mesh, a.output);
  if (a.json) {
    print_json({{"input", a.input.string()},
                {"output", a.output.string()},
                {"triangles", mesh.num_triangles()},
                {"vertices", mesh.num_vertices()},
                {"parts", parts_json(mesh)},
                {"parts_from_file", rr.parts_from_file}});
    return;
  }
  fmt::print("{} -> {}: {} triangles, {} vertices (units {} -> m)\n", a.input.string(), a.output.string(),
             mesh.num_triangles(), mesh.num_vertices(), a.units);
}

// ---- shapes -----------------------------------------------------------------------------

void run_shapes(bool json) {
  if (json) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& p : geometry::shape_presets()) {
      nlohmann::json params = nlohmann::json::array();
      for (const auto& q : p.parameters)
        params.push_back({{"name", q.name}, {"default", q.default_value}, {"description", q.description}});
      j.push_back({{"name", p.name}, {"description", p.description}, {"parameters", params}});
    }
    print_json({{"shapes", j}});
    return;
  }
  for (const auto& p : geometry::shape_presets()) {
    fmt::print("{}: {}\n", p.name, p.description);
    for (const auto& q : p.parameters) fmt::print("    --{:<26} {:>9g}  {}\n", q.name, q.default_value, q.description);
  }
}

}  // namespace

void add_mesh_commands(CLI::App& app) {
  CLI::App* mesh = app.add_subcommand("mesh", "generate, check, repair and convert meshes");
  mesh->require_subcommand(1);

  const auto [g, gen] = add_command(*mesh, "generate", "revolve a parametric shape into a mesh file", run_generate);
  std::string shape_list;
  for (const auto& p : geometry::shape_presets()) shape_list += (shape_list.empty() ? "" : ", ") + p.name;
  g->add_option("shape", gen->shape, "shape preset: " + shape_list)->required();
  gen->shape_options.add_to(*g);
  g->add_option("-o,--output", gen->output, "output mesh (.stl, .ply, .obj, .glb)")->required();
  add_json_flag(*g, gen->json);

  const auto [c, chk] = add_command(*mesh, "check", "check a mesh (CGAL) and compute its mass properties", run_check);
  c->add_option("file", chk->input, "mesh file (.stl, .obj, .ply, .off, .gltf, .glb)")->required();
  c->add_option("--units", chk->units, "unit of the file's coordinates: m, cm, mm, in, ft")->capture_default_str();
  auto* m = c->add_option("--mass", chk->mass_kg, "total mass, kg");
  auto* d = c->add_option("--density", chk->density, "density, kg/m^3 (kg/m^2 with --shell)");
  m->excludes(d);
  c->add_flag("--shell", chk->shell, "thin-shell mass model instead of a uniform solid");
  c->add_flag("--repair", chk->repair, "orient outward, remove degenerate and duplicate faces; needs -o");
  c->add_option("-o,--output", chk->output, "repaired mesh (with --repair)");
  add_json_flag(*c, chk->json);

  const auto [v, conv] = add_command(*mesh, "convert", "convert between mesh formats", run_convert);
  v->add_option("input", conv->input, "input mesh")->required();
  v->add_option("output", conv->output, "output mesh (.stl, .ply, .obj, .glb)")->required();
  v->add_option("--units", conv->units, "unit of the input's coordinates: m, cm, mm, in, ft")->capture_default_str();
  add_json_flag(*v, conv->json);

  auto shapes_json = std::make_shared<bool>(false);
  CLI::App* s = mesh->add_subcommand("shapes", "list the shape presets and their parameters");
  s->add_flag("--json", *shapes_json, "one JSON object on stdout");
  s->callback([shapes_json] { run_shapes(*shapes_json); });
}

}  // namespace capsule::cli
