// Aerodynamic databases (issue 8): the chunks partition the grid, their rows come back as the
// tables build_table computes directly, a CG moves only the moment, and the trims and slopes of
// a table follow its interpolant.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

#include "capsule/common/angles.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/database.hpp"
#include "capsule/common/error.hpp"
#include "capsule/geometry/shapes.hpp"

using capsule::kDeg;
using namespace capsule;
using namespace capsule::aero;

namespace {

const geometry::Mesh& gemini72() {
  static const geometry::Mesh m = geometry::generate_shape("gemini", {}, geometry::Resolution{72, 0.0});
  return m;
}

DatabaseGrid small_grid() {
  const AeroCase c = case_preset("gemini");
  DatabaseGrid g;
  g.mach = {3.0, 10.0, 20.0};
  for (int a = 0; a <= 30; a += 5) g.alpha_rad.push_back(a * kDeg);
  g.beta_rad = {-4 * kDeg, 0.0, 4 * kDeg};
  g.refs = {c.ref, c.ref};
  g.refs[1].point_B.z() = 0.028;  // the CG 1 cm nearer the axis
  g.flow = c.flow;
  g.model = c.model;
  g.chunk_attitudes = 4;  // 21 attitudes: 6 chunks, the last one short
  return g;
}
}  // namespace

TEST_CASE("database: shards partition the chunks deterministically", "[database]") {
  for (std::size_t n_chunks : {1u, 6u, 97u})
    for (std::size_t n : {1u, 2u, 5u, 8u}) {
      std::multiset<std::size_t> all;
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t k : shard_chunks(n_chunks, i, n)) {
          CHECK(k % n == i);
          all.insert(k);
        }
      REQUIRE(all.size() == n_chunks);  // every chunk once
      for (std::size_t k = 0; k < n_chunks; ++k) CHECK(all.count(k) == 1);
    }
  CHECK_THROWS_AS(shard_chunks(5, 2, 2), InputError);
  CHECK_THROWS_AS(shard_chunks(5, 0, 0), InputError);
}

TEST_CASE("database: chunk rows read back as build_table's tables at each CG", "[database]") {
  const NewtonianSolver solver(gemini72());
  const DatabaseGrid g = small_grid();
  g.validate();
  REQUIRE(g.chunk_count() == 6);
  std::vector<std::pair<std::string, std::string>> chunks;
  for (std::size_t k = 0; k < g.chunk_count(); ++k) chunks.emplace_back("chunk" + std::to_string(k), database_chunk_csv(solver, g, k));
  const auto present = parts_present(solver);
  const std::vector<AeroTable> t = database_tables(chunks, g, present);
  // The documented row order: attitude outermost (alpha before beta), then Mach, then CG.
  {
    std::istringstream in(chunks[0].second);
    std::string line;
    std::vector<std::string> keys;
    while (std::getline(in, line)) {
      std::size_t pos = 0;
      for (int f = 0; f < 4; ++f) pos = line.find(',', pos) + 1;
      keys.push_back(line.substr(0, pos));
    }
    REQUIRE(keys.size() >= 7);
    CHECK(keys[0] == "0,3,0,-4,");
    CHECK(keys[1] == "1,3,0,-4,");
    CHECK(keys[2] == "0,10,0,-4,");
    CHECK(keys[6] == "0,3,0,0,");
  }
  REQUIRE(t.size() == 2);
  for (std::size_t ic = 0; ic < 2; ++ic) {
    AeroCase c{g.flow, g.model, g.refs[ic]};
    // A table built directly by build_table (the same solver and evaluation, not through the
    // chunks): what this checks is the chunking, the CSV and its parsing back.
    const AeroTable direct = build_table(solver, g.mach, g.alpha_rad, g.beta_rad, c);
    for (std::size_t im = 0; im < g.mach.size(); ++im)
      for (std::size_t ia = 0; ia < g.alpha_rad.size(); ++ia)
        for (std::size_t ib = 0; ib < g.beta_rad.size(); ++ib)
          for (int slot = 0; slot <= static_cast<int>(kNumParts); ++slot) {
            if (slot > 0 && !present[static_cast<std::size_t>(slot - 1)]) continue;
            for (std::size_t j = 0; j < kNumCoefs; ++j) {
              // 17 significant digits round-trip a double exactly: bitwise.
              const Coef co = static_cast<Coef>(j);
              CHECK(t[ic].at(im, ia, ib, slot, co) == direct.at(im, ia, ib, slot, co));
            }
          }
  }
  // A CG moves only the moment: M_p = M_o + (o - p) x F. From CG o to p = o + (0, 0, dz), the
  // pitch component of (o - p) x F is -dz F_x = dz C_A q S, so C_m(p) = C_m(o) + dz C_A / c, with
  // the force unchanged (closed form; rounding only).
  const double dz = g.refs[1].point_B.z() - g.refs[0].point_B.z(), c = g.refs[0].length_m;
  for (std::size_t ia = 0; ia < g.alpha_rad.size(); ++ia) {
    const double CA = t[0].at(1, ia, 1, 0, Coef::CA), Cm0 = t[0].at(1, ia, 1, 0, Coef::Cm);
    CHECK(t[1].at(1, ia, 1, 0, Coef::Cm) == Approx(Cm0 + dz * CA / c).epsilon(0).margin(1e-13));
    CHECK(t[1].at(1, ia, 1, 0, Coef::CN) == t[0].at(1, ia, 1, 0, Coef::CN));
  }
  // A missing chunk, a repeated one and a damaged row are reported, the last two by chunk and line.
  CHECK_THROWS_WITH(database_tables({chunks[0]}, g, present), Catch::Contains("have no row"));
  auto twice = chunks;
  twice.push_back({"again", chunks[2].second});
  CHECK_THROWS_WITH(database_tables(twice, g, present), Catch::Contains("again:1") && Catch::Contains("appears twice"));
  auto damaged = chunks;
  std::size_t third = 0;
  for (int i = 0; i < 2; ++i) third = damaged[1].second.find('\n', third) + 1;
  damaged[1].second[third + 12] = 'x';  // a digit of the third row's alpha or beyond
  CHECK_THROWS_WITH(database_tables(damaged, g, present), Catch::Contains("chunk1:3"));
  CHECK_THROWS_WITH(database_tables({{"neg", "-1,3,0,-4\n"}}, g, present), Catch::Contains("neg:1"));
}

TEST_CASE("database: a table's trims and slopes are its interpolant's", "[database]") {
  // C_m = -0.2 (alpha - 12 deg) exactly on a 2-deg grid: the root is 12 deg, the slopes exact.
  Reference ref;
  ref.area_m2 = 1;
  ref.length_m = 1;
  std::vector<double> alpha;
  for (int a = -10; a <= 40; a += 2) alpha.push_back(a * kDeg);
  AeroTable t({5.0, 10.0}, alpha, {0.0}, ref, {});
  for (std::size_t im = 0; im < 2; ++im)
    for (std::size_t ia = 0; ia < alpha.size(); ++ia) {
      t.at(im, ia, 0, 0, Coef::Cm) = -0.2 * (alpha[ia] - 12 * kDeg) * (im + 1);
      t.at(im, ia, 0, 0, Coef::CL) = -1.4 * alpha[ia];
      t.at(im, ia, 0, 0, Coef::CD) = 1.5;
    }
  const auto tr = table_trims(t);
  REQUIRE(tr.size() == 2);
  for (std::size_t im = 0; im < 2; ++im) {
    REQUIRE(tr[im].found);
    CHECK(tr[im].alpha_rad == Approx(12 * kDeg).epsilon(1e-12));
    CHECK(tr[im].Cm_alpha == Approx(-0.2 * (im + 1)).epsilon(1e-12));
    CHECK(tr[im].CL_alpha == Approx(-1.4).epsilon(1e-12));
    CHECK(tr[im].L_over_D == Approx(-1.4 * 12 * kDeg / 1.5).epsilon(1e-12));
  }
}

TEST_CASE("database: the mesh fingerprint changes with the mesh", "[database]") {
  geometry::Mesh m = gemini72();
  const std::string a = mesh_fingerprint(m);
  CHECK(a == mesh_fingerprint(gemini72()));
  CHECK(a.rfind("fnv1a64:", 0) == 0);
  m.vertices_B[3].x() += 1e-12;
  CHECK(mesh_fingerprint(m) != a);
}

TEST_CASE("database: bad grids name the case-file key", "[database]") {
  DatabaseGrid g = small_grid();
  g.mach.clear();
  CHECK_THROWS_WITH(g.validate(), Catch::Contains("mach"));
  g = small_grid();
  g.alpha_rad = {0.2, 0.1};
  CHECK_THROWS_WITH(g.validate(), Catch::Contains("alpha_deg"));
  g = small_grid();
  g.refs[1].area_m2 = 2;
  CHECK_THROWS_WITH(g.validate(), Catch::Contains("cg_m"));
  g = small_grid();
  g.mach = {0.5};  // the modified law needs M > 1
  CHECK_THROWS_WITH(g.validate(), Catch::Contains("mach"));
  g = small_grid();
  g.chunk_attitudes = 0;
  CHECK_THROWS_WITH(g.validate(), Catch::Contains("chunk_attitudes"));
}
