#include "capsule/aero/database.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "capsule/common/fingerprint.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"

namespace capsule::aero {
namespace {


// `field`: the axis's case-layer field ("mach", "alpha_deg", "beta_deg"; the grid keeps the
// angles in radians, the case gives them in degrees).
void check_axis(const std::vector<double>& axis, const char* field) {
  if (axis.empty()) throw InputError(field, "the range is empty");
  for (std::size_t i = 0; i < axis.size(); ++i) {
    if (!std::isfinite(axis[i])) throw InputError(field, fmt::format("{} is not finite", axis[i]));
    if (i > 0 && !(axis[i] > axis[i - 1])) throw InputError(field, "values must ascend strictly");
  }
}

void append_number(std::string& out, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);  // shortest round-trip form
  out.append(buf, r.ptr);
}

// The total's columns after the coordinates; the parts' after them.
constexpr std::array<const char*, 11> kTotalColumns = {"CA", "CY", "CN", "Cl", "Cm", "Cn",
                                                       "CL", "CD", "CC", "L_over_D", "x_cp_m"};

std::size_t nearest_index(const std::vector<double>& axis, double v) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < axis.size(); ++i)
    if (std::abs(axis[i] - v) < std::abs(axis[best] - v)) best = i;
  return best;
}

}  // namespace

void DatabaseGrid::validate() const {
  check_axis(mach, "mach");
  check_axis(alpha_rad, "alpha_deg");
  check_axis(beta_rad, "beta_deg");
  if (refs.empty()) throw InputError("cg_m", "at least one CG is needed");
  for (const Reference& r : refs) {
    r.validate();
    if (r.area_m2 != refs[0].area_m2 || r.length_m != refs[0].length_m)
      throw InputError("cg_m", "every CG shares the reference area and length");
  }
  for (double m : mach) {
    FlowCondition f = flow;
    f.mach = m;
    try {
      f.validate();
    } catch (const InputError& e) {
      throw InputError("mach", fmt::format("{} ({})", m, e.what()));
    }
  }
  if (chunk_attitudes == 0) throw InputError("chunk_attitudes", "must be at least 1");
}

std::vector<std::size_t> shard_chunks(std::size_t n_chunks, std::size_t index, std::size_t count) {
  if (count == 0 || index >= count)
    throw InputError("shard", fmt::format("expected I/N with 0 <= I < N, got {}/{}", index, count));
  std::vector<std::size_t> out;
  for (std::size_t k = index; k < n_chunks; k += count) out.push_back(k);
  return out;
}

std::array<bool, kNumParts> parts_present(const NewtonianSolver& solver) {
  std::array<bool, kNumParts> present{};
  const Panels& P = solver.panels();
  for (std::size_t k = 0; k < kNumParts; ++k) present[k] = P.part_begin[k + 1] > P.part_begin[k];
  return present;
}

std::string database_csv_header(const std::array<bool, kNumParts>& present) {
  std::string h = "cg_index,mach,alpha_deg,beta_deg";
  for (const char* c : kTotalColumns) (h += ',') += c;
  for (std::size_t k = 0; k < kNumParts; ++k)
    if (present[k])
      for (const char* c : kCoefNames) {
        h += ',';
        h += geometry::to_string(geometry::kAllParts[k]);
        (h += '_') += c;
      }
  return h + '\n';
}

std::string database_chunk_csv(const NewtonianSolver& solver, const DatabaseGrid& grid, std::size_t chunk) {
  if (chunk >= grid.chunk_count()) throw InputError(fmt::format("database: no chunk {}", chunk));
  const std::size_t nb = grid.beta_rad.size();
  const std::size_t first = chunk * grid.chunk_attitudes;
  const std::size_t last = std::min(first + grid.chunk_attitudes, grid.attitude_count());
  std::vector<Attitude> atts;
  for (std::size_t i = first; i < last; ++i) atts.push_back({grid.alpha_rad[i / nb], grid.beta_rad[i % nb]});
  std::vector<FlowCondition> flows;
  for (double m : grid.mach) {
    FlowCondition f = grid.flow;
    f.mach = m;
    flows.push_back(f);
  }
  const auto present = parts_present(solver);
  const std::vector<AeroResult> res = sweep(solver, atts, flows, grid.model, grid.refs);
  auto label = [&](const std::vector<double>& deg, const std::vector<double>& rad, double x_rad) {
    if (deg.size() == rad.size())
      for (std::size_t i = 0; i < rad.size(); ++i)
        if (rad[i] == x_rad) return deg[i];
    return x_rad / kDeg;
  };
  std::string out;
  out.reserve(res.size() * 600);
  std::size_t n = 0;
  for (std::size_t ia = 0; ia < atts.size(); ++ia)
    for (std::size_t im = 0; im < flows.size(); ++im)
      for (std::size_t ic = 0; ic < grid.refs.size(); ++ic) {
        const AeroResult& r = res[n++];
        out += std::to_string(ic);
        for (double x : {grid.mach[im], label(grid.alpha_deg, grid.alpha_rad, atts[ia].alpha_rad),
                         label(grid.beta_deg, grid.beta_rad, atts[ia].beta_rad)}) {
          out += ',';
          append_number(out, x);
        }
        const Coefficients& t = r.total;
        for (double x : {t.CA, t.CY, t.CN, t.Cl, t.Cm, t.Cn, t.CL, t.CD, t.CC, t.L_over_D, t.x_cp_m}) {
          out += ',';
          append_number(out, x);
        }
        for (std::size_t k = 0; k < kNumParts; ++k) {
          if (!present[k]) continue;
          const Coefficients p = r.parts[k] ? *r.parts[k] : Coefficients{};
          for (double x : {p.CA, p.CY, p.CN, p.Cl, p.Cm, p.Cn, p.CL, p.CD, p.CC}) {
            out += ',';
            append_number(out, x);
          }
        }
        out += '\n';
      }
  return out;
}

std::vector<AeroTable> database_tables(const std::vector<std::pair<std::string, std::string>>& chunks,
                                       const DatabaseGrid& grid, const std::array<bool, kNumParts>& present) {
  std::vector<AeroTable> tables;
  for (const Reference& r : grid.refs) tables.emplace_back(grid.mach, grid.alpha_rad, grid.beta_rad, r, present);
  std::size_t nparts = 0;
  for (bool p : present) nparts += p;
  const std::size_t ncol = 4 + kTotalColumns.size() + nparts * kNumCoefs;
  std::vector<char> seen(grid.refs.size() * grid.mach.size() * grid.attitude_count(), 0);
  std::vector<double> v(ncol);
  for (const auto& [what, rows] : chunks) {
    std::istringstream in(rows);
    std::string line;
    std::size_t lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      if (line.empty()) continue;
      const char* p = line.data();
      const char* end = p + line.size();
      std::size_t c = 0;
      bool last = false;
      for (; c < ncol && !last; ++c) {
        const char* comma = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
        const char* stop = comma ? comma : end;
        const auto r = std::from_chars(p, stop, v[c]);
        if (r.ec != std::errc() || r.ptr != stop)
          throw InputError(fmt::format("{}:{}: field {} is not a number (a damaged chunk: delete it and --resume)", what,
                                       lineno, c + 1));
        last = comma == nullptr;
        p = stop + 1;
      }
      if (c != ncol || !last)
        throw InputError(fmt::format("{}:{}: expected {} fields (a damaged chunk: delete it and --resume)", what, lineno, ncol));
      if (!(v[0] >= 0 && v[0] < static_cast<double>(grid.refs.size()) && v[0] == std::floor(v[0])))
        throw InputError(fmt::format("{}:{}: no CG {}", what, lineno, v[0]));
      const auto ic = static_cast<std::size_t>(v[0]);
      const std::size_t im = nearest_index(grid.mach, v[1]);
      const std::size_t ia = nearest_index(grid.alpha_rad, v[2] * kDeg);
      const std::size_t ib = nearest_index(grid.beta_rad, v[3] * kDeg);
      auto off = [](double x, double y) { return !(std::abs(x - y) <= 1e-9 * (1 + std::abs(y))); };
      if (off(v[1], grid.mach[im]) || off(v[2] * kDeg, grid.alpha_rad[ia]) || off(v[3] * kDeg, grid.beta_rad[ib]))
        throw InputError(fmt::format("{}:{}: (M {}, alpha {} deg, beta {} deg) is not a grid point", what, lineno, v[1],
                                     v[2], v[3]));
      char& mark = seen[(ic * grid.mach.size() + im) * grid.attitude_count() + ia * grid.beta_rad.size() + ib];
      if (mark)
        throw InputError(fmt::format("{}:{}: (CG {}, M {}, alpha {} deg, beta {} deg) appears twice", what, lineno, ic,
                                     v[1], v[2], v[3]));
      mark = 1;
      AeroTable& t = tables[ic];
      for (std::size_t j = 0; j < kNumCoefs; ++j) t.at(im, ia, ib, 0, static_cast<Coef>(j)) = v[4 + j];
      std::size_t col = 4 + kTotalColumns.size();
      for (std::size_t k = 0; k < kNumParts; ++k) {
        if (!present[k]) continue;
        for (std::size_t j = 0; j < kNumCoefs; ++j)
          t.at(im, ia, ib, 1 + static_cast<int>(k), static_cast<Coef>(j)) = v[col + j];
        col += kNumCoefs;
      }
    }
  }
  if (std::find(seen.begin(), seen.end(), 0) != seen.end())
    throw InputError(fmt::format("database: {} grid points have no row in the chunks", std::count(seen.begin(), seen.end(), 0)));
  return tables;
}

std::vector<TableTrim> table_trims(const AeroTable& t) {
  std::vector<TableTrim> out;
  const auto& alpha = t.alpha_rad();
  const bool has_zero_beta = t.beta_rad().front() <= 0.0 && t.beta_rad().back() >= 0.0;
  for (double m : t.mach()) {
    TableTrim tr;
    tr.mach = m;
    if (!has_zero_beta) {
      out.push_back(tr);
      continue;
    }
    std::vector<TableSample> s;
    for (double a : alpha) s.push_back(t.lookup(m, a, 0.0));
    // The one trim finder on the interpolant (linear between the alphas: its secant is exact).
    std::vector<double> cm;
    for (const TableSample& x : s) cm.push_back(x.get(Coef::Cm));
    if (const auto trim = nearest_stable_trim(find_trims(alpha, cm, nullptr))) {
      const std::size_t i = trim->cell;
      const double c0 = cm[i], c1 = cm[i + 1], da = alpha[i + 1] - alpha[i];
      tr.found = true;
      tr.alpha_rad = trim->alpha_rad;
      const TableSample at = t.lookup(m, tr.alpha_rad, 0.0);
      tr.CL = at.get(Coef::CL);
      tr.CD = at.get(Coef::CD);
      tr.L_over_D = tr.CD != 0 ? tr.CL / tr.CD : std::nan("");
      tr.Cm_alpha = (c1 - c0) / da;
      tr.CL_alpha = (s[i + 1].get(Coef::CL) - s[i].get(Coef::CL)) / da;
    }
    out.push_back(tr);
  }
  return out;
}

std::string mesh_fingerprint(const geometry::Mesh& mesh) {
  Fnv1a64 h;
  for (const auto& v : mesh.vertices_B) h.add(v.data(), 3 * sizeof(double));
  for (const auto& t : mesh.triangles) h.add(t.data(), sizeof(t));
  for (const auto& p : mesh.parts) h.add(&p, sizeof(p));
  return "fnv1a64:" + h.hex();
}

}  // namespace capsule::aero
