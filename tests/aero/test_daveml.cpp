// DAVE-ML 2.0 and JSBSim output of aero tables; the DAVE-ML reader against AeroTable::lookup,
// against its own checkData, against closed forms from hand-written files, and on bad files.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>

#include <pugixml.hpp>

#include "capsule/common/angles.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/daveml.hpp"
#include "capsule/aero/panels.hpp"
#include "capsule/aero/table.hpp"
#include "capsule/common/error.hpp"
#include "capsule/geometry/shapes.hpp"
#include "../support/run_program.hpp"

using capsule::kDeg;
using namespace capsule;
using namespace capsule::aero;
constexpr int kSlots = 1 + static_cast<int>(kNumParts);

namespace {

// In this file's scratch folder (tests/support/run_program.hpp: removed when the test ends).
std::filesystem::path scratch(const std::string& name) { return capsule::test::scratch_dir("daveml") / name; }

void write_text(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string varid(int slot, std::size_t j) {
  return slot == 0 ? std::string(kCoefNames[j])
                   : std::string(kCoefNames[j]) + "_" + std::string(geometry::to_string(geometry::kAllParts[slot - 1]));
}

// A table with known values: affine in Mach, alpha and beta with a trilinear term (which
// multilinear interpolation reproduces) and, for every other coefficient, an alpha^2 term (which
// it does not: then the two interpolators must still agree with each other). Two parts present.
AeroTable hand_table() {
  const std::vector<double> mach = {2, 6, 20}, alpha = {-10 * kDeg, 0, 10 * kDeg, 25 * kDeg}, beta = {0, 4 * kDeg};
  Reference ref;
  ref.area_m2 = 4.1043;
  ref.length_m = 1.143;
  ref.point_B = {-1.145, 0.0, 0.038};
  std::array<bool, kNumParts> parts{};
  parts[part_index(geometry::Part::heat_shield)] = true;
  parts[part_index(geometry::Part::afterbody)] = true;
  AeroTable t(mach, alpha, beta, ref, parts);
  t.description = "hand-made test table";
  for (std::size_t im = 0; im < mach.size(); ++im)
    for (std::size_t ia = 0; ia < alpha.size(); ++ia)
      for (std::size_t ib = 0; ib < beta.size(); ++ib)
        for (int slot = 0; slot < kSlots; ++slot)
          for (std::size_t j = 0; j < kNumCoefs; ++j) {
            const double M = mach[im], a = alpha[ia], b = beta[ib];
            double v = 1 + 0.01 * M + 0.1 * a;  // CA = 1 + 0.01 M + 0.1 alpha_rad
            if (j > 0) v = 0.1 * double(j) - 0.2 * a + 0.05 * b + 0.002 * M * a * b + 0.3 * a * a * double(j % 2);
            t.at(im, ia, ib, slot, static_cast<Coef>(j)) = v + 0.001 * slot;
          }
  return t;
}

const AeroTable& gemini_table() {
  static const AeroTable t = [] {
    const NewtonianSolver solver(geometry::generate_shape("gemini", {}, geometry::Resolution{48, 0.0}));
    const AeroCase c = case_preset("gemini");
    return build_table(solver, {5, 10, 20}, {0, 5 * kDeg, 10 * kDeg, 15 * kDeg, 20 * kDeg}, {0, 5 * kDeg}, c);
  }();
  return t;
}

// Every output at every node: the reader's evaluate against the table's own lookup.
void check_nodes_exact(const AeroTable& t, const DaveMLModel& m) {
  for (std::size_t im = 0; im < t.mach().size(); ++im)
    for (std::size_t ia = 0; ia < t.alpha_rad().size(); ++ia)
      for (std::size_t ib = 0; ib < t.beta_rad().size(); ++ib) {
        const double M = t.mach()[im], a = t.alpha_rad()[ia], b = t.beta_rad()[ib];
        const TableSample s = t.lookup(M, a, b);
        for (int slot = 0; slot < kSlots; ++slot) {
          if (slot > 0 && !t.parts_present()[slot - 1]) continue;
          for (std::size_t j = 0; j < kNumCoefs; ++j) {
            CAPTURE(M, a / kDeg, b / kDeg, varid(slot, j));
            // 17 significant digits round-trip every double, and at a node both interpolators
            // weight one value by exactly 1: bitwise equal.
            CHECK(m.evaluate(varid(slot, j), M, a / kDeg, b / kDeg) == s.values[slot][j]);
          }
        }
      }
}

// Between the nodes (and a little outside, clamped): the same multilinear interpolation.
void check_between(const AeroTable& t, const DaveMLModel& m, unsigned seed) {
  std::mt19937 rng(seed);
  auto in = [&](const std::vector<double>& axis) {
    const double span = axis.back() - axis.front();
    return std::uniform_real_distribution<double>(axis.front() - 0.1 * span, axis.back() + 0.1 * span)(rng);
  };
  for (int n = 0; n < 200; ++n) {
    const double M = in(t.mach()), a = in(t.alpha_rad()), b = in(t.beta_rad());
    const TableSample s = t.lookup(M, a, b);
    for (int slot = 0; slot < kSlots; ++slot) {
      if (slot > 0 && !t.parts_present()[slot - 1]) continue;
      for (std::size_t j = 0; j < kNumCoefs; ++j) {
        CAPTURE(M, a / kDeg, b / kDeg, varid(slot, j));
        // The reader brackets alpha and beta converted deg -> rad, the table in rad: weights
        // differ by a few ulps, values of order 1: 1e-12 is three decades above that.
        CHECK(m.evaluate(varid(slot, j), M, a / kDeg, b / kDeg) == Approx(s.values[slot][j]).epsilon(0).margin(1e-12));
      }
    }
  }
}

void check_tables_equal(const AeroTable& back, const AeroTable& t) {
  REQUIRE(back.mach() == t.mach());  // Mach is written as is: exact
  REQUIRE(back.alpha_rad().size() == t.alpha_rad().size());
  REQUIRE(back.beta_rad().size() == t.beta_rad().size());
  // Angles go rad -> deg (written) -> rad: two roundings, at most a few ulps of |angle| < 1 rad.
  constexpr double kAngleTol = 1e-15;
  for (std::size_t i = 0; i < t.alpha_rad().size(); ++i)
    CHECK(back.alpha_rad()[i] == Approx(t.alpha_rad()[i]).epsilon(0).margin(kAngleTol));
  for (std::size_t i = 0; i < t.beta_rad().size(); ++i)
    CHECK(back.beta_rad()[i] == Approx(t.beta_rad()[i]).epsilon(0).margin(kAngleTol));
  CHECK(back.parts_present() == t.parts_present());
  CHECK(back.reference().area_m2 == t.reference().area_m2);
  CHECK(back.reference().length_m == t.reference().length_m);
  CHECK(back.reference().point_B == t.reference().point_B);
  for (std::size_t im = 0; im < t.mach().size(); ++im)
    for (std::size_t ia = 0; ia < t.alpha_rad().size(); ++ia)
      for (std::size_t ib = 0; ib < t.beta_rad().size(); ++ib)
        for (int slot = 0; slot < kSlots; ++slot) {
          if (slot > 0 && !t.parts_present()[slot - 1]) continue;
          for (std::size_t j = 0; j < kNumCoefs; ++j) {
            CAPTURE(im, ia, ib, varid(slot, j));
            // Node values are copied from the dataTable, 17 digits: exact.
            CHECK(back.at(im, ia, ib, slot, static_cast<Coef>(j)) == t.at(im, ia, ib, slot, static_cast<Coef>(j)));
          }
        }
}

}  // namespace

TEST_CASE("daveml: written, read back, evaluated as AeroTable::lookup (hand table)", "[daveml]") {
  const AeroTable t = hand_table();
  const auto path = scratch("hand.dml");
  DaveMLOptions o;
  o.name = "hand";
  o.creation_date = "2024-01-02";
  o.check_points_mach_alpha_rad_beta_rad = {{4, 3 * kDeg, 1 * kDeg}, {15, 20 * kDeg, 2 * kDeg}, {30, 40 * kDeg, -1 * kDeg}};
  write_daveml(t, path, o);
  const DaveMLModel m = DaveMLModel::read(path);

  // The outputs: the nine totals, then the nine of each part present.
  const auto outs = m.outputs();
  REQUIRE(outs.size() == 27);
  CHECK(outs[0] == "CA");
  CHECK(outs[3] == "Cl");
  CHECK(outs[9] == "CA_heat_shield");
  CHECK(outs[26] == "CC_afterbody");
  CHECK(m.description() == "hand-made test table");

  check_nodes_exact(t, m);
  check_between(t, m, 7);

  // A closed form of the affine CA: 1 + 0.01 M + 0.1 alpha_rad (multilinear reproduces it inside).
  CHECK(m.evaluate("CA", 4, 3, 1) == Approx(1 + 0.04 + 0.1 * 3 * kDeg).epsilon(0).margin(1e-14));  // rounding only
  // Outside the table the reader clamps, as lookup does.
  CHECK(m.evaluate("CA", 100, 90, 0) == t.lookup(20, 25 * kDeg, 0).get(Coef::CA));
  // The reference quantities are constants.
  CHECK(m.evaluate("REF_AREA", 0, 0, 0) == 4.1043);
  CHECK(m.evaluate("MRC_Z", 0, 0, 0) == 0.038);

  // The document's skeleton, as another tool would see it.
  pugi::xml_document doc;
  REQUIRE(doc.load_file(path.c_str()));
  const pugi::xml_node root = doc.document_element();
  CHECK(std::string(root.name()) == "DAVEfunc");
  CHECK(std::string(root.attribute("xmlns").value()) == "http://daveml.org/2010/DAVEML");
  CHECK(std::string(root.child("fileHeader").child("creationDate").attribute("date").value()) == "2024-01-02");
  CHECK(std::distance(root.children("griddedTableDef").begin(), root.children("griddedTableDef").end()) == 27);
  CHECK(std::distance(root.children("function").begin(), root.children("function").end()) == 27);
  CHECK(std::distance(root.children("breakpointDef").begin(), root.children("breakpointDef").end()) == 3);
  // No temporary file is left beside it.
  CHECK(std::distance(std::filesystem::directory_iterator(path.parent_path()), std::filesystem::directory_iterator()) ==
        1);
}

TEST_CASE("daveml: the written checkData reproduces through the reader", "[daveml]") {
  const AeroTable t = hand_table();
  const auto path = scratch("check.dml");
  DaveMLOptions o;
  o.check_points_mach_alpha_rad_beta_rad = {{4, 3 * kDeg, 1 * kDeg}, {15, 20 * kDeg, 2 * kDeg}, {30, 40 * kDeg, -1 * kDeg}};
  write_daveml(t, path, o);
  const DaveMLModel m = DaveMLModel::read(path);
  REQUIRE(m.check_shots().size() == 3);
  const auto& shot = m.check_shots()[1];
  CHECK(shot.inputs.at("MACH") == 15);
  CHECK(shot.inputs.at("ALPHA") == Approx(20).epsilon(0).margin(1e-13));  // rad -> deg, one rounding
  CHECK(shot.outputs.size() == 27);
  for (const auto& [id, tol] : shot.tolerances) {
    CAPTURE(id);
    CHECK(tol == 1e-12);  // DaveMLOptions::check_tolerance, justified in daveml.hpp
  }
  // The expected outputs are AeroTable::lookup at the point (17 digits: exact) ...
  CHECK(shot.outputs.at("Cm") == t.lookup(15, 20 * kDeg, 2 * kDeg).get(Coef::Cm));
  // ... and the reader reproduces them far inside the written tolerance (a few ulps).
  CHECK(m.max_check_error() < 1e-14);
  CHECK(m.max_check_error() < shot.tolerances.at("CA"));

  // Without check points the writer makes three: first node, centre of the middle cell, last node.
  const auto path2 = scratch("default_checks.dml");
  write_daveml(t, path2);
  const DaveMLModel m2 = DaveMLModel::read(path2);
  REQUIRE(m2.check_shots().size() == 3);
  CHECK(m2.check_shots()[2].outputs.at("CA") == t.at(2, 3, 1, 0, Coef::CA));
  CHECK(m2.max_check_error() < 1e-14);  // a few ulps, as above
}

TEST_CASE("daveml: to_aero_table and AeroTable::read give the table back node by node", "[daveml]") {
  const AeroTable t = hand_table();
  const auto path = scratch("roundtrip.dml");
  write_daveml(t, path);
  check_tables_equal(DaveMLModel::read(path).to_aero_table(), t);
  // AeroTable::read dispatches on the extension ...
  const AeroTable back = AeroTable::read(path);
  check_tables_equal(back, t);
  CHECK(back.description == "hand-made test table");
  // ... and on the content (an XML declaration), whatever the extension.
  const auto xml = scratch("roundtrip.xml");
  std::filesystem::copy_file(path, xml);
  check_tables_equal(AeroTable::read(xml), t);
  // The CSV path is untouched.
  const auto csv = scratch("roundtrip.csv");
  t.write(csv);
  CHECK(AeroTable::read(csv).at(1, 2, 1, 0, Coef::Cm) == t.at(1, 2, 1, 0, Coef::Cm));
}

TEST_CASE("daveml: a Gemini table from the solver through DAVE-ML", "[daveml]") {
  const AeroTable& t = gemini_table();
  const auto path = scratch("gemini.dml");
  DaveMLOptions o;
  o.name = "gemini";
  o.check_points_mach_alpha_rad_beta_rad = {{7.5, 12.5 * kDeg, 2.5 * kDeg}, {20, 15 * kDeg, 0}, {12, 3 * kDeg, 1 * kDeg}};
  write_daveml(t, path, o);
  const DaveMLModel m = DaveMLModel::read(path);
  CHECK(m.outputs().size() == 9 * (1 + std::size_t(std::count(t.parts_present().begin(), t.parts_present().end(), true))));
  check_nodes_exact(t, m);
  check_between(t, m, 11);
  CHECK(m.max_check_error() < 1e-14);  // a few ulps of |C| < 2 (see the hand-table test)
  check_tables_equal(AeroTable::read(path), t);
  // The capsule's sign convention survives: lift toward +z_B at alpha 15 deg, C_L < 0.
  CHECK(m.evaluate("CL", 20, 15, 0) < 0);
}

TEST_CASE("daveml: hand-written files are read and evaluated in closed form", "[daveml]") {
  // 1-D in ALPHA with radians, breakpoints in radians, check data by signalName in radians.
  // Cm = 0.02 - 0.3 alpha_rad is linear, so interpolation gives it exactly up to rounding.
  const auto path = scratch("tiny.dml");
  write_text(path, R"(<?xml version="1.0" encoding="UTF-8"?>
<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">
  <fileHeader>
    <author name="a test"/>
    <creationDate date="2024-01-01"/>
    <description>  tiny   pitching-moment model </description>
  </fileHeader>
  <variableDef name="angleOfAttack" varID="ALPHA" units="rad"><isInput/></variableDef>
  <variableDef name="pitchingMomentCoefficient" varID="Cm" units="nd"><isOutput/></variableDef>
  <breakpointDef bpID="ALPHA_PTS" units="rad"><bpVals> 0, 0.1, 0.2 </bpVals></breakpointDef>
  <griddedTableDef gtID="Cm_table">
    <breakpointRefs><bpRef bpID="ALPHA_PTS"/></breakpointRefs>
    <dataTable> 0.02, <!-- alpha 0.1 --> -0.01,
                -0.04 </dataTable>
  </griddedTableDef>
  <function name="Cm_fn">
    <independentVarRef varID="ALPHA"/>
    <dependentVarRef varID="Cm"/>
    <functionDefn><griddedTableRef gtID="Cm_table"/></functionDefn>
  </function>
  <checkData>
    <staticShot name="mid">
      <checkInputs>
        <signal><signalName>angleOfAttack</signalName><signalUnits>rad</signalUnits><signalValue>0.15</signalValue></signal>
      </checkInputs>
      <checkOutputs>
        <signal><signalName>pitchingMomentCoefficient</signalName><signalUnits>nd</signalUnits>
          <signalValue>-0.025</signalValue><tol>1e-9</tol></signal>
      </checkOutputs>
    </staticShot>
  </checkData>
</DAVEfunc>
)");
  const DaveMLModel m = DaveMLModel::read(path);
  REQUIRE(m.outputs() == std::vector<std::string>{"Cm"});
  CHECK(m.description() == "tiny pitching-moment model");
  auto closed = [](double alpha_rad) { return 0.02 - 0.3 * std::clamp(alpha_rad, 0.0, 0.2); };
  for (double a_deg : {0.0, 1.0, 3.7, 5.0, 7.0, 11.0}) {
    CAPTURE(a_deg);
    // Rounding in the data (0.02 - 0.3 x is not exact in binary) and the conversion: ~1e-17.
    CHECK(m.evaluate("Cm", 10, a_deg, 0) == Approx(closed(a_deg * kDeg)).epsilon(0).margin(1e-15));
  }
  // Clamped at both ends; Mach and beta are ignored (Cm does not depend on them).
  CHECK(m.evaluate("Cm", 99, 30, 45) == -0.04);
  CHECK(m.evaluate("Cm", 0, -5, 0) == 0.02);
  // The check shot: input converted to degrees for the caller, output reproduced.
  REQUIRE(m.check_shots().size() == 1);
  CHECK(m.check_shots()[0].inputs.at("ALPHA") == Approx(0.15 / kDeg).epsilon(0).margin(1e-12));  // one division
  CHECK(m.check_shots()[0].tolerances.at("Cm") == 1e-9);
  CHECK(m.max_check_error() < 1e-15);  // -0.025 is the closed form at 0.15 rad; rounding only
  // It carries no reference quantities and no CA..CC: not an aero table, and it says why.
  CHECK_THROWS_WITH(m.to_aero_table(), Catch::Contains("tiny.dml") && Catch::Contains("CA"));

  // 2-D in (MACH, ALPHA deg): the LAST breakpoint varies fastest in the dataTable. Also the
  // simple form (independentVarPts / dependentVarPts) and linear extrapolation on one side.
  const auto path2 = scratch("order.dml");
  write_text(path2, R"(<?xml version="1.0"?>
<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">
  <fileHeader><author name="a test"/><creationDate date="2024-01-01"/></fileHeader>
  <variableDef name="mach" varID="XMACH" units="nd"/>
  <variableDef name="angleOfAttack" varID="ALP" units="deg"/>
  <variableDef name="liftCoefficient" varID="CL" units="nd"/>
  <variableDef name="dragCoefficient" varID="CD" units="nd"/>
  <variableDef name="sideForceCoefficient" varID="CY" units="nd"/>
  <variableDef name="pitchingMomentCoefficient" varID="Cm" units="nd"/>
  <breakpointDef bpID="M_PTS"><bpVals>1 2</bpVals></breakpointDef>
  <breakpointDef bpID="A_PTS" units="rad"><bpVals>0 0.17453292519943295</bpVals></breakpointDef>
  <griddedTableDef gtID="CL_table">
    <breakpointRefs><bpRef bpID="M_PTS"/><bpRef bpID="A_PTS"/></breakpointRefs>
    <dataTable>1, 2, 3, 4</dataTable>
  </griddedTableDef>
  <function name="CL_fn">
    <independentVarRef varID="XMACH"/>
    <independentVarRef varID="ALP" extrapolate="max"/>
    <dependentVarRef varID="CL"/>
    <functionDefn><griddedTableRef gtID="CL_table"/></functionDefn>
  </function>
  <function name="CD_fn">
    <independentVarPts varID="ALP">0, 10, 20</independentVarPts>
    <dependentVarPts varID="CD">1.5, 1.6, 1.8</dependentVarPts>
  </function>
  <function name="CY_fn">
    <independentVarRef varID="ALP" interpolate="floor"/>
    <dependentVarRef varID="CY"/>
    <functionDefn><griddedTableDef><breakpointRefs><bpRef bpID="A_PTS"/></breakpointRefs>
      <dataTable>7 9</dataTable></griddedTableDef></functionDefn>
  </function>
  <function name="Cm_fn">
    <independentVarPts varID="XMACH" interpolate="discrete">1, 2, 4</independentVarPts>
    <dependentVarPts varID="Cm">-0.1, -0.2, -0.4</dependentVarPts>
  </function>
</DAVEfunc>
)");
  const DaveMLModel m2 = DaveMLModel::read(path2);
  CHECK(m2.evaluate("CL", 1, 0, 0) == 1);
  CHECK(m2.evaluate("CL", 1, 10, 0) == Approx(2).epsilon(0).margin(1e-15));  // the deg -> rad conversion
  CHECK(m2.evaluate("CL", 2, 0, 0) == 3);
  CHECK(m2.evaluate("CL", 1.5, 5, 0) == Approx(2.5).epsilon(0).margin(1e-15));
  CHECK(m2.evaluate("CL", 2, 20, 0) == Approx(5).epsilon(0).margin(1e-14));  // extrapolated in alpha
  CHECK(m2.evaluate("CL", 3, -10, 0) == 3);                                  // clamped in Mach and below
  CHECK(m2.evaluate("CD", 7, 15, 0) == Approx(1.7).epsilon(0).margin(1e-15));  // rounding only
  // Step interpolations (no rounding: one value is picked).
  CHECK(m2.evaluate("CY", 0, 9.9, 0) == 7);   // floor: the breakpoint at or below
  CHECK(m2.evaluate("CY", 0, 10.5, 0) == 9);  // clamped at the last breakpoint
  CHECK(m2.evaluate("Cm", 1.49, 0, 0) == -0.1);  // discrete: the nearest breakpoint
  CHECK(m2.evaluate("Cm", 3, 0, 0) == -0.4);     // a midpoint rounds up
  CHECK(m2.outputs() == std::vector<std::string>{"CL", "CD", "CY", "Cm"});
  CHECK(m2.check_shots().empty());
  CHECK(m2.max_check_error() == 0);
}

TEST_CASE("daveml: JSBSim aerodynamics parse as XML with the table's breakpoints and values", "[daveml]") {
  const AeroTable t = hand_table();
  const auto path = scratch("capsule_aero.xml");
  JSBSimOptions o;
  o.name = "hand";
  write_jsbsim_aerodynamics(t, path, o);
  pugi::xml_document doc;
  const pugi::xml_parse_result r = doc.load_file(path.c_str());
  INFO(r.description());
  REQUIRE(r);
  const pugi::xml_node root = doc.document_element();
  REQUIRE(std::string(root.name()) == "aerodynamics");

  // The mapping written in the file's comment and daveml.hpp: no sign changes.
  const std::map<std::string, std::pair<Coef, std::string>> mapping = {
      {"DRAG", {Coef::CD, ""}},  {"SIDE", {Coef::CC, ""}},
      {"LIFT", {Coef::CL, ""}},  {"ROLL", {Coef::Cl, "metrics/bw-ft"}},
      {"PITCH", {Coef::Cm, "metrics/cbarw-ft"}}, {"YAW", {Coef::Cn, "metrics/bw-ft"}}};
  std::map<std::string, int> seen;
  for (pugi::xml_node axis : root.children("axis")) {
    const std::string name = axis.attribute("name").value();
    CAPTURE(name);
    REQUIRE(mapping.count(name) == 1);
    ++seen[name];
    const Coef coef = mapping.at(name).first;
    const pugi::xml_node prod = axis.child("function").child("product");
    std::vector<std::string> props;
    for (pugi::xml_node p : prod.children("property")) props.emplace_back(p.text().get());
    std::vector<std::string> expect = {"aero/qbar-psf", "metrics/Sw-sqft"};
    if (!mapping.at(name).second.empty()) expect.push_back(mapping.at(name).second);
    CHECK(props == expect);
    const pugi::xml_node table = prod.child("table");
    std::map<std::string, std::string> lookup;
    for (pugi::xml_node iv : table.children("independentVar")) lookup[iv.attribute("lookup").value()] = iv.text().get();
    CHECK(lookup["row"] == "velocities/mach");
    CHECK(lookup["column"] == "aero/alpha-deg");
    CHECK(lookup["table"] == "aero/beta-deg");  // beta has two values here
    std::size_t ib = 0;
    for (pugi::xml_node data : table.children("tableData")) {
      REQUIRE(ib < t.beta_rad().size());
      CHECK(data.attribute("breakPoint").as_double() == t.beta_rad()[ib] / kDeg);  // 17 digits: exact
      std::istringstream is(data.text().get());
      std::string line;
      std::vector<std::vector<double>> rows;
      while (std::getline(is, line)) {
        std::istringstream ls(line);
        std::vector<double> row;
        for (std::string tok; ls >> tok;) row.push_back(std::stod(tok));
        if (!row.empty()) rows.push_back(row);
      }
      REQUIRE(rows.size() == 1 + t.mach().size());
      REQUIRE(rows[0].size() == t.alpha_rad().size());
      for (std::size_t ia = 0; ia < t.alpha_rad().size(); ++ia) CHECK(rows[0][ia] == t.alpha_rad()[ia] / kDeg);
      for (std::size_t im = 0; im < t.mach().size(); ++im) {
        REQUIRE(rows[1 + im].size() == 1 + t.alpha_rad().size());
        CHECK(rows[1 + im][0] == t.mach()[im]);
        for (std::size_t ia = 0; ia < t.alpha_rad().size(); ++ia)
          CHECK(rows[1 + im][1 + ia] == t.at(im, ia, ib, 0, coef));  // the coefficient itself, 17 digits
      }
      ++ib;
    }
    CHECK(ib == t.beta_rad().size());
  }
  CHECK(seen.size() == 6);

  // One beta and one Mach: the table is 1-D in alpha (JSBSim needs no axis of a single value).
  AeroTable flat({20}, {0, 10 * kDeg, 20 * kDeg}, {0}, t.reference(), {});
  for (std::size_t ia = 0; ia < 3; ++ia) flat.at(0, ia, 0, 0, Coef::CL) = -0.1 * double(ia);
  const auto path2 = scratch("flat.xml");
  write_jsbsim_aerodynamics(flat, path2);
  pugi::xml_document doc2;
  REQUIRE(doc2.load_file(path2.c_str()));
  pugi::xml_node lift;
  for (pugi::xml_node axis : doc2.document_element().children("axis"))
    if (std::string(axis.attribute("name").value()) == "LIFT") lift = axis;
  const pugi::xml_node table = lift.child("function").child("product").child("table");
  CHECK(std::string(table.child("independentVar").attribute("lookup").value()) == "row");
  CHECK(std::string(table.child("independentVar").text().get()) == "aero/alpha-deg");
  std::istringstream is(table.child("tableData").text().get());
  std::vector<double> v;
  for (double x; is >> x;) v.push_back(x);
  CHECK(v == std::vector<double>{0, 0, 10, -0.1, 20, -0.2});
}

TEST_CASE("daveml: bad files are input errors naming the file", "[daveml]") {
  auto bad = [](const std::string& name, const std::string& text) {
    const auto p = scratch(name);
    write_text(p, text);
    return p;
  };
  const std::string head = R"(<?xml version="1.0"?>
<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">
  <fileHeader><author name="t"/><creationDate date="2024-01-01"/></fileHeader>
  <variableDef name="angleOfAttack" varID="ALPHA" units="deg"/>
  <variableDef name="pitchingMomentCoefficient" varID="Cm" units="nd"/>
  <breakpointDef bpID="A"><bpVals>0 10 20</bpVals></breakpointDef>
)";
  const std::string fn = R"(  <function name="f"><independentVarRef varID="ALPHA"/><dependentVarRef varID="Cm"/>
    <functionDefn><griddedTableRef gtID="T"/></functionDefn></function>
</DAVEfunc>
)";

  // Not XML: pugixml's message and where.
  const auto p1 = bad("notxml.dml", "<DAVEfunc><fileHeader></DAVEfunc>");
  CHECK_THROWS_AS(DaveMLModel::read(p1), InputError);
  CHECK_THROWS_WITH(DaveMLModel::read(p1), Catch::Contains("notxml.dml") && Catch::Contains("not XML") &&
                                               Catch::Contains("line 1"));
  // A CSV given a .dml name is not XML either.
  CHECK_THROWS_WITH(AeroTable::read(bad("table.dml", "mach,alpha_deg\n1,2\n")), Catch::Contains("table.dml"));
  // Wrong root.
  CHECK_THROWS_WITH(DaveMLModel::read(bad("root.xml", "<?xml version=\"1.0\"?>\n<aerodynamics/>\n")),
                    Catch::Contains("root.xml") && Catch::Contains("DAVEfunc"));
  // Through AeroTable::read too (the content dispatches).
  CHECK_THROWS_WITH(AeroTable::read(bad("root2.xml", "<?xml version=\"1.0\"?>\n<aerodynamics/>\n")),
                    Catch::Contains("root2.xml") && Catch::Contains("DAVEfunc"));
  // Table size against its breakpoints.
  const auto p3 = bad("size.dml", head + R"(  <griddedTableDef gtID="T"><breakpointRefs><bpRef bpID="A"/></breakpointRefs>
    <dataTable>1, 2</dataTable></griddedTableDef>
)" + fn);
  CHECK_THROWS_WITH(DaveMLModel::read(p3), Catch::Contains("size.dml") && Catch::Contains("2 values") &&
                                               Catch::Contains("need 3") && Catch::Contains("line 7"));
  // Unknown varID: referenced by a function, and asked of evaluate.
  const std::string table = R"(  <griddedTableDef gtID="T"><breakpointRefs><bpRef bpID="A"/></breakpointRefs>
    <dataTable>1, 2, 3</dataTable></griddedTableDef>
)";
  const auto p4 = bad("unknown_var.dml", head + table +
                                             R"(  <function name="f"><independentVarRef varID="ALPHA"/><dependentVarRef varID="CX"/>
    <functionDefn><griddedTableRef gtID="T"/></functionDefn></function>
</DAVEfunc>
)");
  CHECK_THROWS_WITH(DaveMLModel::read(p4), Catch::Contains("unknown_var.dml") && Catch::Contains("'CX'"));
  const auto p5 = bad("good.dml", head + table + fn);
  const DaveMLModel good = DaveMLModel::read(p5);
  CHECK(good.evaluate("Cm", 0, 15, 0) == 2.5);
  CHECK_THROWS_WITH(good.evaluate("CX", 0, 15, 0), Catch::Contains("good.dml") && Catch::Contains("unknown output 'CX'"));
  CHECK_THROWS_AS(good.evaluate("Cm", 0, std::nan(""), 0), InputError);
  // An input that is not Mach, alpha or beta; an unknown table; a bad number; a check signal
  // naming nothing; unsupported interpolation.
  CHECK_THROWS_WITH(DaveMLModel::read(bad("alt.dml", head + R"(  <variableDef name="altitude" varID="H" units="m"/>
  <griddedTableDef gtID="T"><breakpointRefs><bpRef bpID="A"/></breakpointRefs><dataTable>1 2 3</dataTable></griddedTableDef>
  <function name="f"><independentVarRef varID="H"/><dependentVarRef varID="Cm"/>
    <functionDefn><griddedTableRef gtID="T"/></functionDefn></function>
</DAVEfunc>)")),
                    Catch::Contains("alt.dml") && Catch::Contains("'H'"));
  CHECK_THROWS_WITH(DaveMLModel::read(bad("gt.dml", head + fn)), Catch::Contains("gt.dml") && Catch::Contains("gtID 'T'"));
  CHECK_THROWS_WITH(DaveMLModel::read(bad("num.dml", head + R"(  <griddedTableDef gtID="T"><breakpointRefs><bpRef bpID="A"/></breakpointRefs>
    <dataTable>1, x, 3</dataTable></griddedTableDef>
)" + fn)),
                    Catch::Contains("num.dml") && Catch::Contains("'x'"));
  CHECK_THROWS_WITH(DaveMLModel::read(bad("sig.dml", head + table + R"(  <function name="f"><independentVarRef varID="ALPHA"/><dependentVarRef varID="Cm"/>
    <functionDefn><griddedTableRef gtID="T"/></functionDefn></function>
  <checkData><staticShot name="s"><checkInputs><signal><signalName>angleOfAttack</signalName><signalUnits>deg</signalUnits>
    <signalValue>1</signalValue></signal></checkInputs><checkOutputs><signal><signalName>nothing</signalName>
    <signalValue>1</signalValue></signal></checkOutputs></staticShot></checkData>
</DAVEfunc>)")),
                    Catch::Contains("sig.dml") && Catch::Contains("'nothing'"));
  CHECK_THROWS_WITH(DaveMLModel::read(bad("interp.dml", head + table + R"(  <function name="f"><independentVarRef varID="ALPHA" interpolate="cubic"/><dependentVarRef varID="Cm"/>
    <functionDefn><griddedTableRef gtID="T"/></functionDefn></function>
</DAVEfunc>)")),
                    Catch::Contains("interp.dml") && Catch::Contains("cubic"));
  // A missing file.
  CHECK_THROWS_WITH(DaveMLModel::read(scratch("missing.dml")), Catch::Contains("missing.dml"));
  // The writers name their file too: an empty table, a folder that does not exist.
  CHECK_THROWS_WITH(write_daveml(AeroTable{}, scratch("empty.dml")), Catch::Contains("empty.dml"));
  const auto nowhere = scratch("x") / "no" / "such" / "folder" / "t.dml";
  CHECK_THROWS_WITH(write_daveml(hand_table(), nowhere), Catch::Contains("t.dml"));
  CHECK_THROWS_WITH(write_jsbsim_aerodynamics(hand_table(), nowhere.parent_path() / "j.xml"), Catch::Contains("j.xml"));
}
