// Aerodynamic tables: round trip through the file, interpolation, range warnings.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "capsule/common/angles.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/table.hpp"
#include "capsule/common/error.hpp"
#include "capsule/geometry/shapes.hpp"
#include "../support/run_program.hpp"

using capsule::kDeg;
using namespace capsule;
using namespace capsule::aero;

namespace {
// In this file's scratch folder (tests/support/run_program.hpp: removed when the test ends).
std::filesystem::path scratch(const std::string& name) { return capsule::test::scratch_dir("table") / name; }
}  // namespace

TEST_CASE("table: built from the solver, written, read back identical, interpolated", "[table]") {
  const NewtonianSolver solver(geometry::generate_shape("gemini", {}, geometry::Resolution{48, 0.0}));
  const AeroCase c = case_preset("gemini");
  const std::vector<double> mach = {5, 10, 20}, alpha = {0, 5 * kDeg, 10 * kDeg, 15 * kDeg, 20 * kDeg},
                            beta = {0, 5 * kDeg};
  const AeroTable t = build_table(solver, mach, alpha, beta, c);
  const auto path = scratch("gemini.csv");
  t.write(path);
  const AeroTable back = AeroTable::read(path);
  REQUIRE(back.mach().size() == 3);
  REQUIRE(back.alpha_rad().size() == 5);
  for (std::size_t im = 0; im < 3; ++im)
    for (std::size_t ia = 0; ia < 5; ++ia)
      for (std::size_t ib = 0; ib < 2; ++ib)
        for (int slot : {0, 1 + int(part_index(geometry::Part::afterbody))}) {
          // 17 significant digits are written: the round trip is exact.
          CHECK(back.at(im, ia, ib, slot, Coef::Cm) == t.at(im, ia, ib, slot, Coef::Cm));
          CHECK(back.at(im, ia, ib, slot, Coef::CA) == t.at(im, ia, ib, slot, Coef::CA));
        }
  CHECK(back.reference().point_B.z() == 0.038);

  // At a node the lookup returns the node.
  const TableSample s = back.lookup(10, 10 * kDeg, 0);
  CHECK(s.get(Coef::CA) == t.at(1, 2, 0, 0, Coef::CA));
  CHECK_FALSE(s.clamped);
  // Multilinear interpolation reproduces the bilinear blend of the four neighbours.
  const TableSample mid = back.lookup(7.5, 12.5 * kDeg, 2.5 * kDeg);
  double expect = 0;
  for (int dm : {0, 1})
    for (int da : {2, 3})
      for (int db : {0, 1}) expect += 0.125 * t.at(dm, da, db, 0, Coef::Cm);
  CHECK(mid.get(Coef::Cm) == Approx(expect).epsilon(1e-14));
  // Outside: clamped, and the warning names the point.
  std::string warning;
  const TableSample out = back.lookup(30, 25 * kDeg, 0, [&](const std::string& w) { warning = w; });
  CHECK(out.clamped);
  CHECK(out.get(Coef::Cm) == t.at(2, 4, 0, 0, Coef::Cm));
  CHECK_THAT(warning, Catch::Contains("outside the table"));
  // A NaN coordinate (a trajectory gone wrong) is an error, not a read past the table.
  CHECK_THROWS_AS(back.lookup(std::nan(""), 0, 0), InputError);
  CHECK_THROWS_AS(back.lookup(10, std::nan(""), 0), InputError);
}

TEST_CASE("table: a bad table file is an input error naming it", "[table]") {
  const auto path = scratch("bad.csv");
  std::ofstream(path) << "# capsule aero table 1\n# ref_area_m2 = 1, ref_length_m = 1, moment_ref_m = 0 0 0\n"
                         "mach,alpha_deg,beta_deg,part,CA,CY,CN,Cl,Cm,Cn,CL,CD,CC\n"
                         "10,0,0,total,1,0,0,0,0,0,0,1,x\n";
  CHECK_THROWS_WITH(AeroTable::read(path), Catch::Contains("bad.csv") && Catch::Contains("line 4"));
  CHECK_THROWS_AS(AeroTable::read(scratch("missing.csv")), InputError);
}

TEST_CASE("table: a sweep over attitudes x Mach x CG equals separate solutions", "[table][sweep]") {
  const auto mesh = geometry::generate_shape("gemini-stepped", {}, geometry::Resolution{48, 0.0});
  const NewtonianSolver solver(mesh);
  const std::vector<Attitude> atts = {{5 * kDeg, 0}, {18 * kDeg, 3 * kDeg}};
  std::vector<FlowCondition> flows(3);
  flows[0].mach = 3;
  flows[1].mach = 10;
  flows[2].cp_max_law = CpMaxLaw::newtonian;
  const std::vector<Reference> refs = {{4.1043, 1.143, Eigen::Vector3d(-1.145, 0, 0.038)},
                                       {4.1043, 1.143, Eigen::Vector3d(-1.245, 0, 0.020)}};
  const PressureModel model = PressureModel::uniform(LeewardLaw{LeewardLaw::Kind::vacuum, 0.0});
  const auto results = sweep(solver, atts, flows, model, refs);
  REQUIRE(results.size() == 12);
  for (std::size_t a = 0; a < atts.size(); ++a)
    for (std::size_t f = 0; f < flows.size(); ++f)
      for (std::size_t r = 0; r < refs.size(); ++r) {
        // A fresh, separate solution for this one case: the same numbers to rounding.
        const AeroResult one = evaluate(solver.geometry(atts[a]), flows[f], model, refs[r]);
        const AeroResult& s = results[(a * flows.size() + f) * refs.size() + r];
        CAPTURE(a, f, r);
        CHECK(s.total.Cm == Approx(one.total.Cm).margin(1e-14));
        CHECK(s.total.CD == Approx(one.total.CD).margin(1e-14));
        CHECK(s.mach == flows[f].mach);
      }
}
