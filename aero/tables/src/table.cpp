#include "capsule/common/angles.hpp"
#include "capsule/common/units.hpp"
#include "capsule/aero/table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "capsule/common/atomic_file.hpp"
#include "capsule/common/csv.hpp"
#include "capsule/common/interpolation.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/input_file.hpp"

namespace capsule::aero {
namespace {

constexpr int kSlots = 1 + static_cast<int>(kNumParts);

void check_axis(const std::vector<double>& axis, const char* name) {
  if (axis.empty()) throw InputError(std::string("aero table: the ") + name + " axis is empty");
  for (std::size_t i = 0; i < axis.size(); ++i) {
    if (!std::isfinite(axis[i])) throw InputError(std::string("aero table: non-finite ") + name + " value");
    if (i > 0 && !(axis[i] > axis[i - 1]))
      throw InputError(std::string("aero table: the ") + name + " axis must be strictly ascending");
  }
}


std::string slot_name(int slot) {
  return slot == 0 ? "total" : std::string(geometry::to_string(geometry::kAllParts[slot - 1]));
}


std::size_t find_index(const std::vector<double>& axis, double v) {
  const auto it = std::lower_bound(axis.begin(), axis.end(), v - 1e-9 * (1 + std::abs(v)));
  if (it == axis.end() || std::abs(*it - v) > 1e-9 * (1 + std::abs(v))) return axis.size();
  return static_cast<std::size_t>(it - axis.begin());
}

}  // namespace

AeroTable::AeroTable(std::vector<double> mach, std::vector<double> alpha_rad, std::vector<double> beta_rad,
                     Reference ref, std::array<bool, kNumParts> parts_present)
    : mach_(std::move(mach)), alpha_(std::move(alpha_rad)), beta_(std::move(beta_rad)), ref_(ref), parts_(parts_present) {
  check_axis(mach_, "Mach");
  check_axis(alpha_, "alpha");
  check_axis(beta_, "beta");
  data_.assign(mach_.size() * alpha_.size() * beta_.size() * kSlots * kNumCoefs, 0.0);
}

std::size_t AeroTable::index(std::size_t im, std::size_t ia, std::size_t ib, int slot, Coef c) const {
  return ((((im * alpha_.size()) + ia) * beta_.size() + ib) * kSlots + slot) * kNumCoefs + static_cast<std::size_t>(c);
}

double& AeroTable::at(std::size_t im, std::size_t ia, std::size_t ib, int slot, Coef c) {
  return data_[index(im, ia, ib, slot, c)];
}
double AeroTable::at(std::size_t im, std::size_t ia, std::size_t ib, int slot, Coef c) const {
  return data_[index(im, ia, ib, slot, c)];
}

void AeroTable::set(std::size_t im, std::size_t ia, std::size_t ib, const AeroResult& r) {
  auto put = [&](int slot, const Coefficients& k) {
    const std::array<double, kNumCoefs> v = {k.CA, k.CY, k.CN, k.Cl, k.Cm, k.Cn, k.CL, k.CD, k.CC};
    for (std::size_t j = 0; j < kNumCoefs; ++j) at(im, ia, ib, slot, static_cast<Coef>(j)) = v[j];
  };
  put(0, r.total);
  for (std::size_t k = 0; k < kNumParts; ++k)
    if (parts_[k] && r.parts[k]) put(1 + static_cast<int>(k), *r.parts[k]);
}

TableSample AeroTable::lookup(double mach, double alpha, double beta,
                              const std::function<void(const std::string&)>& warn) const {
  if (!std::isfinite(mach) || !std::isfinite(alpha) || !std::isfinite(beta))
    throw InputError("aero table lookup at a non-finite point (M " + std::to_string(mach) + ", alpha " +
                     std::to_string(alpha) + " rad, beta " + std::to_string(beta) + " rad)");
  const Bracket bm = bracket(mach_, mach), ba = bracket(alpha_, alpha), bb = bracket(beta_, beta);
  TableSample s;
  s.clamped = bm.clamped || ba.clamped || bb.clamped;
  if (s.clamped && warn) {
    std::ostringstream msg;
    msg << "aero table: (M " << mach << ", alpha " << alpha / kDeg << " deg, beta " << beta / kDeg
        << " deg) lies outside the table (M " << mach_.front() << ".." << mach_.back() << ", alpha "
        << alpha_.front() / kDeg << ".." << alpha_.back() / kDeg << " deg, beta " << beta_.front() / kDeg << ".."
        << beta_.back() / kDeg << " deg); clamped";
    warn(msg.str());
  }
  for (int slot = 0; slot < kSlots; ++slot) {
    for (std::size_t j = 0; j < kNumCoefs; ++j) {
      const Coef c = static_cast<Coef>(j);
      double v = 0.0;
      for (int dm = 0; dm < 2; ++dm)
        for (int da = 0; da < 2; ++da)
          for (int db = 0; db < 2; ++db) {
            const double w = (dm ? bm.w : 1 - bm.w) * (da ? ba.w : 1 - ba.w) * (db ? bb.w : 1 - bb.w);
            if (w == 0.0) continue;
            v += w * at(dm ? bm.i1 : bm.i0, da ? ba.i1 : ba.i0, db ? bb.i1 : bb.i0, slot, c);
          }
      s.values[slot][j] = v;
    }
  }
  return s;
}

void AeroTable::write(const std::filesystem::path& path) const {
  {
    std::ostringstream out;
    out.precision(17);
    out << kAeroTableMagic << "\n";
    out << "# ref_area_m2 = " << ref_.area_m2 << ", ref_length_m = " << ref_.length_m << ", moment_ref_m = "
        << ref_.point_B.x() << " " << ref_.point_B.y() << " " << ref_.point_B.z() << "\n";
    std::string d = description;
    std::replace(d.begin(), d.end(), '\n', ' ');
    out << "# description = " << d << "\n";
    out << "mach,alpha_deg,beta_deg,part";
    for (const char* n : kCoefNames) out << "," << n;
    out << "\n";
    for (std::size_t im = 0; im < mach_.size(); ++im)
      for (std::size_t ia = 0; ia < alpha_.size(); ++ia)
        for (std::size_t ib = 0; ib < beta_.size(); ++ib)
          for (int slot = 0; slot < kSlots; ++slot) {
            if (slot > 0 && !parts_[slot - 1]) continue;
            out << mach_[im] << "," << capsule::degrees_text(alpha_[ia]) << "," << capsule::degrees_text(beta_[ib])
                << "," << slot_name(slot);
            for (std::size_t j = 0; j < kNumCoefs; ++j) out << "," << at(im, ia, ib, slot, static_cast<Coef>(j));
            out << "\n";
          }
    capsule::write_file_atomically(path, out.str());
  }
}

AeroTable AeroTable::read_csv(const std::filesystem::path& path) {
  std::istringstream in(read_input_file(path, "aero table", kMaxTableFileBytes));
  const std::string where = "aero table '" + path.string() + "'";
  TableComments head;
  std::vector<std::string> header;
  struct Row {
    double m, a, b;
    int slot;
    std::array<double, kNumCoefs> v;
  };
  std::vector<Row> rows;
  for_each_csv_line(in, [&](int lineno, const std::string& line) {
    const std::string at_line = where + " line " + std::to_string(lineno);
    if (line[0] == '#') {
      head.read(line, kAeroTableMagic, at_line);
      return;
    }
    if (header.empty()) {
      header = split_csv_line(line);
      std::vector<std::string> expect = {"mach", "alpha_deg", "beta_deg", "part"};
      for (const char* n : kCoefNames) expect.emplace_back(n);
      if (header != expect) throw InputError(at_line + ": unexpected header row");
      return;
    }
    const auto f = split_csv_line(line);
    if (f.size() != header.size()) throw InputError(at_line + ": expected " + std::to_string(header.size()) + " fields");
    Row r;
    r.m = parse_csv_number(f[0], at_line);
    r.a = parse_csv_number(f[1], at_line) * kDeg;
    r.b = parse_csv_number(f[2], at_line) * kDeg;
    r.slot = -1;
    for (int s = 0; s < kSlots; ++s)
      if (f[3] == slot_name(s)) r.slot = s;
    if (r.slot < 0) throw InputError(at_line + ": unknown part '" + f[3] + "'");
    for (std::size_t j = 0; j < kNumCoefs; ++j) r.v[j] = parse_csv_number(f[4 + j], at_line);
    rows.push_back(r);
  });
  if (!head.magic) throw InputError(where + ": not a capsule aero table (no '# capsule aero table 1' line)");
  if (!head.have_ref) throw InputError(where + ": no reference line");
  head.check_reference(where);
  if (rows.empty()) throw InputError(where + ": no data rows");
  std::vector<double> M, A, B;
  std::array<bool, kNumParts> parts{};
  for (const Row& r : rows) {
    M.push_back(r.m);
    A.push_back(r.a);
    B.push_back(r.b);
    if (r.slot > 0) parts[r.slot - 1] = true;
  }
  auto uniq = [](std::vector<double>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end(), [](double x, double y) { return std::abs(x - y) <= 1e-9 * (1 + std::abs(x)); }),
            v.end());
  };
  uniq(M);
  uniq(A);
  uniq(B);
  AeroTable t(M, A, B, head.ref, parts);
  t.description = head.description;
  std::vector<char> seen(M.size() * A.size() * B.size() * kSlots, 0);
  for (const Row& r : rows) {
    const std::size_t im = find_index(M, r.m), ia = find_index(A, r.a), ib = find_index(B, r.b);
    if (im == M.size() || ia == A.size() || ib == B.size()) throw InputError(where + ": a row lies off the grid");
    const std::size_t key = ((im * A.size() + ia) * B.size() + ib) * kSlots + r.slot;
    if (seen[key]) throw InputError(where + ": duplicate row for a grid point");
    seen[key] = 1;
    for (std::size_t j = 0; j < kNumCoefs; ++j) t.at(im, ia, ib, r.slot, static_cast<Coef>(j)) = r.v[j];
  }
  for (std::size_t key = 0; key < seen.size(); ++key) {
    const int slot = static_cast<int>(key % kSlots);
    if (!seen[key] && (slot == 0 || parts[slot - 1])) throw InputError(where + ": the grid is incomplete");
  }
  return t;
}

std::vector<AeroResult> sweep(const NewtonianSolver& solver, std::span<const Attitude> attitudes,
                              std::span<const FlowCondition> flows, const PressureModel& model,
                              std::span<const Reference> refs) {
  for (const auto& f : flows) f.validate();
  for (const auto& r : refs) r.validate();
  const auto geo = solver.geometry(attitudes);
  std::vector<AeroResult> out;
  out.reserve(geo.size() * flows.size() * refs.size());
  for (const auto& g : geo)
    for (const auto& f : flows)
      for (const auto& r : refs) out.push_back(evaluate(g, f, model, r));
  return out;
}

AeroTable build_table(const NewtonianSolver& solver, const std::vector<double>& mach,
                      const std::vector<double>& alpha_rad, const std::vector<double>& beta_rad, const AeroCase& c) {
  std::array<bool, kNumParts> present{};
  const Panels& P = solver.panels();
  for (std::size_t k = 0; k < kNumParts; ++k) present[k] = P.part_begin[k + 1] > P.part_begin[k];
  AeroTable t(mach, alpha_rad, beta_rad, c.ref, present);
  std::vector<Attitude> atts;
  for (double a : alpha_rad)
    for (double b : beta_rad) atts.push_back({a, b});
  const auto geo = solver.geometry(atts);
  for (std::size_t im = 0; im < mach.size(); ++im) {
    FlowCondition f = c.flow;
    f.mach = mach[im];
    f.validate();
    for (std::size_t ia = 0; ia < alpha_rad.size(); ++ia)
      for (std::size_t ib = 0; ib < beta_rad.size(); ++ib)
        t.set(im, ia, ib, evaluate(geo[ia * beta_rad.size() + ib], f, c.model, c.ref));
  }
  return t;
}

}  // namespace capsule::aero
