// minimal MESH_FILE: the first file to read. A capsule's trim angle and its static stability
// there, from a mesh, in the five steps every command of the `capsule` program builds on:
// read the mesh, build the panel solver, state the case, find the trims, print.
// Try it on the committed Gemini mesh: build/release/examples/minimal meshes/gemini.glb
// (TR-651 sec. 6.2, Fig. 6.9: trim 17 deg; sec. 6.3: C_m_alpha -0.2 /rad; capsule gives
// 16.36 deg and -0.212 /rad, the difference being the afterbody, docs/shapes.md).
#include <cstdio>
#include <exception>

#include "capsule/aero/trim.hpp"
#include "capsule/geometry/mesh_io.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: minimal MESH_FILE (e.g. meshes/gemini.glb)\n");
    return 2;
  }
  try {
    // 1. The mesh, in body axes B (origin at the heat-shield apex, x_B forward; metres).
    const capsule::geometry::Mesh mesh = capsule::geometry::read_mesh(argv[1]);
    // 2. The modified Newtonian panel solver; Embree finds which panels the flow shadows.
    const capsule::aero::NewtonianSolver solver(mesh);
    // 3. The case: M 20 in air (Cp_max from the Rayleigh pitot formula), the report's
    //    reference area and length and its CG, 1.145 m aft of the nose, 0.038 m toward +z_B
    //    (TR-651 sec. 6.3). SI inside: metres, radians.
    capsule::aero::AeroCase c;
    c.flow.mach = 20.0;
    c.flow.gamma = 1.4;
    c.ref.area_m2 = 4.1043;
    c.ref.length_m = 1.143;
    c.ref.point_B = {-1.145, 0.0, 0.038};
    // 4. Every C_m = 0 between alpha 0 and 60 deg at beta 0; `primary` is the stable one.
    const capsule::aero::TrimAnalysis t = capsule::aero::find_trims(solver, 0.0, c);
    if (!t.primary) {
      std::fprintf(stderr, "minimal: no stable trim between 0 and 60 deg\n");
      return 1;
    }
    // 5. Degrees only here, at the edge.
    const capsule::aero::TrimPoint& p = t.trims[*t.primary];
    std::printf("trim alpha %.4f deg\nC_m_alpha %.5f /rad\n", p.alpha_rad / capsule::kDeg, p.derivatives.Cm_alpha);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "minimal: %s\n", e.what());
    return 3;
  }
}
