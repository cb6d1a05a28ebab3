// The pitching motion's tables and rate diameter (TR-651 sec. 6.3).
#include "capsule/studies/pitch.hpp"

#include <filesystem>
#include <vector>

#include "capsule/aero/afterbody.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/damping.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/dynamics/pitch_scenario.hpp"
#include "capsule/geometry/shapes.hpp"

namespace capsule::studies {

PitchTableSet load_pitch_tables(const std::optional<std::string>& folder, const std::string& afterbody) {
  PitchTableSet t;
  if (folder) {
    const std::filesystem::path dir(*folder);
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw InputError("tables", "'" + *folder + "' is not a folder");
    const auto st = dir / "aero_table.csv", dm = dir / "damping_table.csv";
    if (!std::filesystem::exists(st, ec))
      throw InputError("tables", "no " + st.string() + " (write it with `capsule aero ... --table`)");
    if (!std::filesystem::exists(dm, ec))
      throw InputError("tables", "no " + dm.string() + " (write it with `capsule derivs ... --damping-table`)");
    t.statics = aero::AeroTable::read(st);
    const aero::DampingTable damping = aero::DampingTable::read(dm);
    if (damping.diameter_m) t.diameter = RateDiameter{*damping.diameter_m, "damping table: " + damping.diameter_source};
    t.tables = std::make_unique<dynamics::PitchTables>(t.statics, damping);
    t.source = *folder;
    return t;
  }
  // The gemini preset: the Newtonian table over the Mach numbers of the entry, the damping of the
  // separated-flow model at each Mach's trim. The case as `--shape gemini --case gemini --mach 20`.
  const geometry::Mesh mesh = geometry::generate_shape("gemini");
  aero::AeroCase c = aero::case_preset("gemini");
  c.flow.mach = 20.0;
  c.flow.validate();
  c.ref.validate();
  c.model = aero::PressureModel::uniform(aero::parse_leeward_law("zero"));
  t.diameter = rate_diameter(std::nullopt, mesh, "");
  const aero::ShadowOptions shadow = aero::parse_shadow_options("centroid");
  const aero::NewtonianSolver solver(mesh, shadow);
  std::vector<double> alpha;
  for (int d = -10; d <= 45; ++d) alpha.push_back(d * kDeg);
  const aero::AfterbodyModel model = aero::parse_afterbody_model(afterbody);
  const aero::SplitBody body(mesh, shadow);
  dynamics::BuiltPitchTables built = dynamics::build_pitch_tables(solver, body, c, model, {1.5, 2, 3, 5, 10, 20, 30}, alpha);
  t.statics = std::move(built.statics);
  t.tables = std::move(built.tables);
  t.source = "gemini preset (Newtonian statics, damping with afterbody " + aero::to_string(model) + ")";
  return t;
}

RateDiameter pitch_rate_diameter(const std::optional<double>& given_m, const std::string& given_source,
                                 const PitchTableSet* tables, double ref_length_m) {
  if (given_m) return {*given_m, given_source};
  if (tables && tables->diameter) return *tables->diameter;
  return {2 * ref_length_m, "2 x ref_length_m (the report's c is the maximum radius)"};
}

}  // namespace capsule::studies
