#pragma once
// Surface export for ParaView: the mesh with per-cell (per-triangle) results of one case.
//
// Cells are the mesh's triangles in the mesh's order (not the panels' part-grouped order);
// points are its vertices, body axes B, metres. Cell data:
//   Cp               Float64   pressure coefficient (aero::panel_cp)
//   wetted_fraction  Float32   wetted share of the panel's area, 0..1
//   part             Int32     0 heat_shield, 1 shoulder, 2 afterbody, 3 base, 4 other
//   normal           Float64x3 unit outward normal (the cells' Normals attribute)
// The part names are in the file: in .vtp as a FieldData String array "part_names"
// (index = part id) and an XML comment; in legacy .vtk in the header line. The case's
// scalars (Mach, alpha_deg, ...) go to FieldData, one single-value Float64 array each.
// Numbers are written in ASCII with the shortest representation that reads back to the
// same double (float for wetted_fraction), so a reader gets the values exactly.
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "capsule/aero/panels.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/aero/trim.hpp"
#include "capsule/geometry/mesh.hpp"

namespace capsule::aero {

struct VtkCaseInfo {
  std::string title;  ///< one line describing the case (legacy header, XML comment)
  std::vector<std::pair<std::string, double>> values;  ///< FieldData scalars; names without spaces
};

/// Writes `mesh` with per-panel `cp` and `wetted_fraction` (panel order, panels of `mesh`
/// from make_panels) mapped to its triangles. The format follows the extension
/// (case-insensitive): .vtp VTK XML PolyData, .vtk legacy VTK 3.0 POLYDATA, both ASCII.
/// Written to a temporary file beside `path` and renamed into place. Throws
/// capsule::InputError naming the path for another extension or an unwritable place, and
/// for array sizes that do not match the mesh.
void write_surface_vtk(const std::filesystem::path& path, const geometry::Mesh& mesh, const Panels& panels,
                       std::span<const double> cp, std::span<const float> wetted_fraction,
                       const VtkCaseInfo& info = {});

/// One ParaView surface per attitude into `dir` (created if missing): case_M<mach>_a<alpha>_b<beta>.vtp,
/// Cp and the wetted fraction under c's flow and pressure model. InputError of field "vtk" when
/// the folder cannot be made.
void write_vtk_cases(const std::filesystem::path& dir, const geometry::Mesh& mesh, const NewtonianSolver& solver,
                     const AeroCase& c, const std::vector<Attitude>& attitudes);

/// True for .vtp and .vtk (case-insensitive).
bool is_vtk_extension(const std::filesystem::path& path);

}  // namespace capsule::aero
