#include "capsule/aero/vtk.hpp"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <random>
#include <string_view>

#include "capsule/aero/solver.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/units.hpp"

#include <fmt/core.h>
#include "capsule/common/atomic_file.hpp"
#include "capsule/common/error.hpp"

namespace capsule::aero {
namespace {

namespace fs = std::filesystem;

std::string extension_lower(const fs::path& path) {
  std::string e = path.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

/// Shortest text that reads back to the same value.
template <class T>
void put_number(std::string& out, T v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

/// One value per line, each after `indent`.
template <class T>
void put_lines(std::string& out, const std::vector<T>& values, std::string_view indent) {
  for (const T& v : values) {
    out += indent;
    put_number(out, v);
    out += '\n';
  }
}

/// One vector per line, "x y z", each after `indent`.
void put_lines(std::string& out, const std::vector<Eigen::Vector3d>& vectors, std::string_view indent) {
  for (const auto& v : vectors) {
    out += indent;
    put_number(out, v.x());
    out += ' ';
    put_number(out, v.y());
    out += ' ';
    put_number(out, v.z());
    out += '\n';
  }
}

std::string xml_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

/// Text inside an XML comment may not contain "--".
std::string comment_safe(std::string s) {
  for (std::size_t i = s.find("--"); i != std::string::npos; i = s.find("--", i)) s.replace(i, 2, "- ");
  return s;
}

std::string part_list() {
  std::string s;
  for (geometry::Part p : geometry::kAllParts) {
    if (!s.empty()) s += ", ";
    s += std::to_string(part_index(p)) + " " + std::string(geometry::to_string(p));
  }
  return s;
}


struct CellArrays {
  std::vector<double> cp;
  std::vector<float> wetted;
  std::vector<int> part;
  std::vector<Eigen::Vector3d> normal;
};

CellArrays by_triangle(const geometry::Mesh& mesh, const Panels& panels, std::span<const double> cp,
                       std::span<const float> wetted, const fs::path& path) {
  const std::size_t nf = mesh.num_triangles();
  if (panels.size() != nf || cp.size() != nf || wetted.size() != nf)
    throw InputError(path.string() + ": " + std::to_string(nf) + " triangles but " + std::to_string(panels.size()) +
                     " panels, " + std::to_string(cp.size()) + " Cp values and " + std::to_string(wetted.size()) +
                     " wetted fractions");
  CellArrays c;
  c.cp.assign(nf, 0.0);
  c.wetted.assign(nf, 0.0f);
  c.part.assign(nf, 0);
  c.normal.assign(nf, Eigen::Vector3d::Zero());
  for (std::size_t p = 0; p < nf; ++p) {
    const std::uint32_t t = panels.triangle[p];
    if (t >= nf) throw InputError(path.string() + ": the panels do not belong to this mesh");
    c.cp[t] = cp[p];
    c.wetted[t] = wetted[p];
    c.part[t] = static_cast<int>(part_index(panels.part[p]));
    c.normal[t] = panels.normal_B[p];
  }
  return c;
}

// An empty text with room for a file of `mesh` in ASCII (about 160 characters a cell, 60 a point).
std::string text_with_room_for(const geometry::Mesh& mesh) {
  std::string s;
  s.reserve(mesh.num_triangles() * 160 + mesh.num_vertices() * 60 + 4096);
  return s;
}

std::string xml_text(const geometry::Mesh& mesh, const CellArrays& c, const VtkCaseInfo& info) {
  const std::size_t nf = mesh.num_triangles(), nv = mesh.num_vertices();
  std::string s = text_with_room_for(mesh);
  s += "<?xml version=\"1.0\"?>\n";
  s += "<!-- capsule surface results";
  if (!info.title.empty()) s += ": " + comment_safe(info.title);
  s += "\n     cell data: Cp, wetted_fraction, part (" + part_list() + "), normal (unit, outward)\n";
  s += "     body axes B, metres -->\n";
  s += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  s += "  <PolyData>\n    <FieldData>\n";
  s += "      <DataArray type=\"String\" Name=\"part_names\" NumberOfTuples=\"" + std::to_string(geometry::kAllParts.size()) +
       "\" format=\"ascii\">\n        ";
  // VTK's ASCII String arrays: each character's code, each string ended by 0.
  for (geometry::Part p : geometry::kAllParts) {
    for (char ch : geometry::to_string(p)) s += std::to_string(static_cast<int>(static_cast<unsigned char>(ch))) + " ";
    s += "0 ";
  }
  s += "\n      </DataArray>\n";
  for (const auto& [name, value] : info.values) {
    s += "      <DataArray type=\"Float64\" Name=\"" + xml_escape(name) +
         "\" NumberOfTuples=\"1\" NumberOfComponents=\"1\" format=\"ascii\">";
    put_number(s, value);
    s += "</DataArray>\n";
  }
  s += "    </FieldData>\n";
  s += "    <Piece NumberOfPoints=\"" + std::to_string(nv) +
       "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" + std::to_string(nf) +
       "\">\n";
  s += "      <Points>\n        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  put_lines(s, mesh.vertices_B, "          ");
  s += "        </DataArray>\n      </Points>\n";
  s += "      <Polys>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& t : mesh.triangles)
    s += "          " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  s += "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t f = 0; f < nf; ++f) s += (f % 16 == 0 ? "          " : "") + std::to_string(3 * (f + 1)) + (f % 16 == 15 || f + 1 == nf ? "\n" : " ");
  s += "        </DataArray>\n      </Polys>\n";
  s += "      <CellData Scalars=\"Cp\" Normals=\"normal\">\n";
  s += "        <DataArray type=\"Float64\" Name=\"Cp\" format=\"ascii\">\n";
  put_lines(s, c.cp, "          ");
  s += "        </DataArray>\n        <DataArray type=\"Float32\" Name=\"wetted_fraction\" format=\"ascii\">\n";
  put_lines(s, c.wetted, "          ");
  s += "        </DataArray>\n        <DataArray type=\"Int32\" Name=\"part\" format=\"ascii\">\n";
  for (std::size_t f = 0; f < nf; ++f) s += (f % 32 == 0 ? "          " : "") + std::to_string(c.part[f]) + (f % 32 == 31 || f + 1 == nf ? "\n" : " ");
  s += "        </DataArray>\n        <DataArray type=\"Float64\" Name=\"normal\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  put_lines(s, c.normal, "          ");
  s += "        </DataArray>\n      </CellData>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return s;
}

std::string legacy_text(const geometry::Mesh& mesh, const CellArrays& c, const VtkCaseInfo& info) {
  const std::size_t nf = mesh.num_triangles(), nv = mesh.num_vertices();
  std::string s = text_with_room_for(mesh);
  s += "# vtk DataFile Version 3.0\n";
  // The header: one line of at most 256 characters.
  std::string header = "capsule surface; part: " + part_list();
  if (!info.title.empty()) header += "; " + info.title;
  for (char& ch : header)
    if (ch == '\n' || ch == '\r') ch = ' ';
  if (header.size() > 255) header.resize(255);
  s += header + "\nASCII\nDATASET POLYDATA\n";
  if (!info.values.empty()) {
    s += "FIELD FieldData " + std::to_string(info.values.size()) + "\n";
    for (const auto& [name, value] : info.values) {
      std::string n = name;
      for (char& ch : n)
        if (std::isspace(static_cast<unsigned char>(ch))) ch = '_';
      s += n + " 1 1 double\n";
      put_number(s, value);
      s += '\n';
    }
  }
  s += "POINTS " + std::to_string(nv) + " double\n";
  put_lines(s, mesh.vertices_B, "");
  s += "POLYGONS " + std::to_string(nf) + " " + std::to_string(4 * nf) + "\n";
  for (const auto& t : mesh.triangles)
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  s += "CELL_DATA " + std::to_string(nf) + "\n";
  s += "SCALARS Cp double 1\nLOOKUP_TABLE default\n";
  put_lines(s, c.cp, "");
  s += "SCALARS wetted_fraction float 1\nLOOKUP_TABLE default\n";
  put_lines(s, c.wetted, "");
  s += "SCALARS part int 1\nLOOKUP_TABLE default\n";
  for (int v : c.part) s += std::to_string(v) + "\n";
  s += "NORMALS normal double\n";
  put_lines(s, c.normal, "");
  return s;
}

}  // namespace

bool is_vtk_extension(const std::filesystem::path& path) {
  const std::string e = extension_lower(path);
  return e == ".vtp" || e == ".vtk";
}

void write_surface_vtk(const std::filesystem::path& path, const geometry::Mesh& mesh, const Panels& panels,
                       std::span<const double> cp, std::span<const float> wetted_fraction, const VtkCaseInfo& info) {
  const std::string e = extension_lower(path);
  if (e != ".vtp" && e != ".vtk")
    throw InputError(path.string() + ": unsupported surface format '" + e + "' (use .vtp or .vtk)");
  const CellArrays c = by_triangle(mesh, panels, cp, wetted_fraction, path);
  capsule::write_file_atomically(path, e == ".vtp" ? xml_text(mesh, c, info) : legacy_text(mesh, c, info));
}

void write_vtk_cases(const std::filesystem::path& dir, const geometry::Mesh& mesh, const NewtonianSolver& solver,
                     const AeroCase& c, const std::vector<Attitude>& atts) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) throw InputError("vtk", dir.string() + ": cannot create that folder");
  for (const auto& att : atts) {
    const ShadowMask mask = solver.shadow(att);
    const std::vector<double> cp = panel_cp(solver.panels(), mask, c.flow, c.model);
    const std::vector<float> w = mask.wetted_fraction(solver.panels());
    const std::string name = fmt::format("case_M{}_a{:g}_b{:g}.vtp", mach_text(c.flow.mach), att.alpha_rad / kDeg,
                                         att.beta_rad / kDeg);
    VtkCaseInfo info;
    info.title = fmt::format("capsule aero: M {} alpha {:g} deg beta {:g} deg Cp_max {}", mach_text(c.flow.mach),
                             att.alpha_rad / kDeg, att.beta_rad / kDeg, cp_max(c.flow));
    info.values = {{"alpha_deg", degrees_as_given(att.alpha_rad)},
                   {"beta_deg", degrees_as_given(att.beta_rad)},
                   {"cp_max", cp_max(c.flow)}};
    write_surface_vtk(dir / name, mesh, solver.panels(), cp, w, info);
  }
}

}  // namespace capsule::aero
