#include "capsule/aero/damping.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <tuple>
#include <utility>

#include "capsule/common/angles.hpp"
#include "capsule/aero/calibration.hpp"
#include "capsule/aero/rate_derivatives.hpp"
#include "capsule/common/atomic_file.hpp"
#include "capsule/common/csv.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/input_file.hpp"
#include "capsule/common/interpolation.hpp"

namespace capsule::aero {
namespace {

constexpr const char* kHeader =
    "mach,alpha_trim_deg,CL_alpha_per_rad,Cm_alpha_per_rad,Cmq_cV,Cmalphadot_cV,Cmq_plus_Cmalphadot_cV";
constexpr std::size_t kFields = 7;

// The front panel's own C_L_alpha and C_m_alpha (heat shield and shoulder), central differences
// at h = 0.5 deg with Richardson extrapolation (as static_derivatives).
std::pair<double, double> front_derivatives(const SplitBody& body, double a0, const AeroCase& c) {
  auto coef = [&](double a) {
    const auto [F, M] = body.front_load(a, c.flow);
    return make_coefficients(F, M, Attitude{a, 0.0}, c.ref);
  };
  auto diff = [&](double h) {
    const auto p = coef(a0 + h), m = coef(a0 - h);
    return std::pair{(p.CL - m.CL) / (2 * h), (p.Cm - m.Cm) / (2 * h)};
  };
  const double h = kDefaultDerivativeStepRad;
  const auto d1 = diff(h), d2 = diff(h / 2);
  return {(4 * d2.first - d1.first) / 3, (4 * d2.second - d1.second) / 3};
}

// A number for a message (6 significant digits).
std::string number_text(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}


}  // namespace

// ---- the derivatives at one angle -------------------------------------------------------------

DampingDerivatives damping_derivatives(const SplitBody& body, double a0, const AeroCase& c, const AfterbodyModel& model,
                                       const DampingOptions& opt) {
  EricssonInput ei;
  ei.vbar_ratio = opt.vbar_ratio;
  ei.validate();  // before the split-model experiment, not after it
  DampingDerivatives d;
  d.alpha0_rad = a0;
  d.split = split_derivatives(body, a0, c.flow, model, c.ref, opt.step_rad);
  const SplitDerivatives& s = d.split;
  std::tie(d.CLbar_alpha, d.Cmbar_alpha) = front_derivatives(body, a0, c);
  ei.dCS_dalphaS = s.CS_aS.value;
  ei.dCS_dalphaN = s.CS_aN.value;
  ei.xi_S = std::isfinite(s.xi_S) ? s.xi_S : 0.0;  // no afterbody force: no arm either
  ei.xi_N = s.xi_N;
  ei.alpha0_rad = a0;
  ei.CLbar_alpha = d.CLbar_alpha;
  ei.Cmbar_alpha = d.Cmbar_alpha;
  d.ericsson = ericsson(ei);
  d.afterbody_Cm = lagged(s.Cm_aS.value, s.Cm_aN.value, ei.xi_S, ei.xi_N, opt.vbar_ratio);
  d.afterbody_CL = lagged(s.CL_aS.value, s.CL_aN.value, ei.xi_S, ei.xi_N, opt.vbar_ratio);

  // The forebody's quasi-steady rotational damping from its panels (heat shield and shoulder).
  const RateDerivatives rate = rate_derivatives(body.solver(), Attitude{a0, 0.0}, c);
  d.forebody_Cmq_cV = 0.0;
  for (geometry::Part p : {geometry::Part::heat_shield, geometry::Part::shoulder})
    if (const auto& r = rate.parts[part_index(p)]) d.forebody_Cmq_cV += r->Cm_q;
  d.CL_alpha = d.CLbar_alpha + d.afterbody_CL.alpha;
  d.Cm_alpha = d.Cmbar_alpha + d.afterbody_Cm.alpha;
  d.Cmq_cV = d.afterbody_Cm.q_cV + d.forebody_Cmq_cV;
  d.Cmalphadot_cV = d.afterbody_Cm.alphadot_cV;
  d.Cmq_plus_Cmalphadot_error_cV =
      std::abs(ei.xi_S) * s.Cm_aS.error + (std::abs(ei.xi_N) + std::abs(d.ericsson.lag_V_over_c)) * s.Cm_aN.error;
  d.dropped.CL_alpha = d.CL_alpha - d.ericsson.CL_alpha;
  d.dropped.CL_alpha_CS0_sin_alpha0 = -s.CS0 * std::sin(a0);
  d.dropped.Cm_alpha = d.Cm_alpha - d.ericsson.Cm_alpha;
  d.dropped.Cmq_cV = d.Cmq_cV - (d.ericsson.Cmq_cV + d.forebody_Cmq_cV);
  d.dropped.Cmalphadot_cV = d.Cmalphadot_cV - d.ericsson.Cmalphadot_cV;
  const double CA_alpha = s.CA_aS.value + s.CA_aN.value, zc = c.ref.point_B.z() / c.ref.length_m;
  d.dropped.CL_alpha_axial = -CA_alpha * std::sin(a0) - s.afterbody.CA * std::cos(a0);
  const LaggedCoefficient axial = lagged(zc * s.CA_aS.value, zc * s.CA_aN.value, ei.xi_S, ei.xi_N, opt.vbar_ratio);
  d.dropped.Cm_alpha_axial = axial.alpha;
  d.dropped.Cmq_axial_cV = axial.q_cV;
  d.dropped.Cmalphadot_axial_cV = axial.alphadot_cV;
  return d;
}

std::ostream& operator<<(std::ostream& os, const DampingDerivatives& d) {
  return os << "DampingDerivatives{alpha0 " << d.alpha0_rad / kDeg << " deg, CLbar_alpha " << d.CLbar_alpha
            << ", Cmbar_alpha " << d.Cmbar_alpha << ", CL_alpha " << d.CL_alpha << ", Cm_alpha " << d.Cm_alpha
            << ", forebody Cmq " << d.forebody_Cmq_cV << ", Cmq " << d.Cmq_cV << ", Cmalphadot " << d.Cmalphadot_cV
            << " (c/V); (6.31): " << d.ericsson << "}";
}

std::ostream& operator<<(std::ostream& os, const DampingRow& r) {
  return os << "DampingRow{M " << r.mach << ", trim " << r.alpha_trim_rad / kDeg << " deg, CL_alpha " << r.CL_alpha
            << ", Cm_alpha " << r.Cm_alpha << ", Cmq " << r.Cmq_cV << ", Cmalphadot " << r.Cmalphadot_cV << " (c/V)}";
}

// ---- the table --------------------------------------------------------------------------------

DampingTable::DampingTable(std::vector<DampingRow> rows, Reference ref, std::string afterbody)
    : rows_(std::move(rows)), ref_(ref), afterbody_(std::move(afterbody)) {
  if (rows_.empty()) throw InputError("damping table: no rows");
  for (const DampingRow& r : rows_) mach_.push_back(r.mach);
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    const DampingRow& r = rows_[i];
    const std::string row = "damping table: row " + std::to_string(i + 1) + " (M " + number_text(r.mach) + ")";
    if (!(std::isfinite(r.mach) && r.mach > 1.0)) throw InputError(row + ": the Mach number must be finite and above 1");
    if (i > 0 && !(r.mach > rows_[i - 1].mach))
      throw InputError(row + ": the Mach numbers must ascend strictly (previous row M " + number_text(rows_[i - 1].mach) +
                       ")");
    for (double v : {r.alpha_trim_rad, r.CL_alpha, r.Cm_alpha, r.Cmq_cV, r.Cmalphadot_cV})
      if (!std::isfinite(v)) throw InputError(row + ": a non-finite value");
  }
}

DampingRow DampingTable::at(double mach, bool* clamped) const {
  if (!std::isfinite(mach)) throw InputError("damping table lookup at a non-finite Mach number (" + number_text(mach) + ")");
  const Bracket k = bracket(mach_, mach);
  if (clamped) *clamped = k.clamped;
  // At or beyond an end the end row itself, bit for bit.
  DampingRow r;
  r.mach = mach;
  return interpolate_rows(rows_[k.i0], rows_[k.i1], k.w, r, &DampingRow::alpha_trim_rad, &DampingRow::CL_alpha,
                          &DampingRow::Cm_alpha, &DampingRow::Cmq_cV, &DampingRow::Cmalphadot_cV);
}

void DampingTable::write(const std::filesystem::path& path) const {
  if (!(std::isfinite(ref_.area_m2) && ref_.area_m2 > 0 && std::isfinite(ref_.length_m) && ref_.length_m > 0 &&
        ref_.point_B.allFinite()))
    throw InputError("cannot write damping table '" + path.string() +
                     "': the reference area and length must be positive and the moment reference finite");
  std::ostringstream out;
  out.precision(std::numeric_limits<double>::max_digits10);
  out << kDampingTableMagic << "\n";
  out << "# ref_area_m2 = " << ref_.area_m2 << ", ref_length_m = " << ref_.length_m << ", moment_ref_m = "
      << ref_.point_B.x() << " " << ref_.point_B.y() << " " << ref_.point_B.z() << "\n";
  std::string ab = afterbody_, d = description;
  std::replace(ab.begin(), ab.end(), '\n', ' ');
  std::replace(d.begin(), d.end(), '\n', ' ');
  out << "# afterbody = " << ab << "\n";
  if (diameter_m) {
    if (!(std::isfinite(*diameter_m) && *diameter_m > 0))
      throw InputError("cannot write damping table '" + path.string() + "': the diameter must be positive");
    std::string src = diameter_source;
    std::replace(src.begin(), src.end(), '\n', ' ');
    out << "# diameter_m = " << *diameter_m << " (" << src << ")\n";
  }
  out << "# description = " << d << "\n";
  out << "# per rad at the stable trim; rates non-dimensional with c/V, moments with S c (TR-651)\n";
  out << kHeader << "\n";
  for (const DampingRow& r : rows_)
    out << r.mach << "," << r.alpha_trim_rad / kDeg << "," << r.CL_alpha << "," << r.Cm_alpha << "," << r.Cmq_cV << ","
        << r.Cmalphadot_cV << "," << r.Cmq_plus_Cmalphadot_cV() << "\n";
  capsule::write_file_atomically(path, out.str());
}

DampingTable DampingTable::read(const std::filesystem::path& path) {
  std::istringstream in(read_input_file(path, "damping table", kMaxTableFileBytes));
  const std::string where = "damping table '" + path.string() + "'";
  TableComments head;
  std::string afterbody, diameter_source;
  std::optional<double> diameter;
  bool have_header = false;
  std::vector<DampingRow> rows;
  for_each_csv_line(in, [&](int lineno, const std::string& line) {
    const std::string at_line = where + " line " + std::to_string(lineno);
    if (line[0] == '#') {
      head.read(line, kDampingTableMagic, at_line);
      if (line.rfind("# afterbody = ", 0) == 0) afterbody = line.substr(14);
      if (line.rfind("# diameter_m = ", 0) == 0) {
        const std::string rest = line.substr(15);
        const std::size_t open = rest.find(" (");
        const double D = parse_csv_number(rest.substr(0, open), at_line + " (the diameter)");
        if (!(D > 0)) throw InputError(at_line + ": the diameter must be positive");
        diameter = D;
        if (open != std::string::npos && rest.back() == ')') diameter_source = rest.substr(open + 2, rest.size() - open - 3);
      }
      return;
    }
    if (!have_header) {
      if (!head.magic) throw InputError(where + ": not a capsule damping table (no '" + std::string(kDampingTableMagic) + "' line before the data)");
      if (line != kHeader) throw InputError(at_line + ": unexpected header row (expected '" + kHeader + "')");
      have_header = true;
      return;
    }
    const auto f = split_csv_line(line);
    if (f.size() != kFields) throw InputError(at_line + ": expected " + std::to_string(kFields) + " fields");
    std::array<double, kFields> v{};
    for (std::size_t k = 0; k < kFields; ++k) v[k] = parse_csv_number(f[k], at_line);
    DampingRow r{v[0], v[1] * kDeg, v[2], v[3], v[4], v[5]};
    if (!(r.mach > 1.0)) throw InputError(at_line + ": the Mach number " + f[0] + " is not above 1");
    if (!rows.empty() && !(r.mach > rows.back().mach))
      throw InputError(at_line + ": the Mach number " + f[0] + " does not ascend (previous row M " +
                       number_text(rows.back().mach) + ")");
    // The sum column is redundant; a hand-edited file whose sum disagrees with its parts is refused.
    // 1e-9 relative: a file printed to 10 digits passes, a changed digit does not.
    if (std::abs(v[6] - (v[4] + v[5])) > 1e-9 * std::max(1.0, std::abs(v[4]) + std::abs(v[5])))
      throw InputError(at_line + ": Cmq_plus_Cmalphadot_cV " + f[6] + " is not Cmq_cV + Cmalphadot_cV");
    rows.push_back(r);
  });
  if (!head.magic) throw InputError(where + ": not a capsule damping table (no '" + std::string(kDampingTableMagic) + "' line)");
  if (!head.have_ref) throw InputError(where + ": no reference line ('# ref_area_m2 = S, ref_length_m = c, moment_ref_m = x y z')");
  head.check_reference(where);
  if (!have_header) throw InputError(where + ": no header row ('" + kHeader + "')");
  if (rows.empty()) throw InputError(where + ": no data rows");
  DampingTable t(std::move(rows), head.ref, afterbody);
  t.description = head.description;
  t.diameter_m = diameter;
  t.diameter_source = diameter_source;
  return t;
}

DampingTable build_damping_table(const SplitBody& body, const AeroCase& c, const AfterbodyModel& model,
                                 const std::vector<double>& mach, const DampingOptions& opt) {
  if (mach.empty()) throw InputError("table_mach", "empty list");
  for (std::size_t i = 0; i < mach.size(); ++i) {
    if (!(std::isfinite(mach[i]) && mach[i] > 1.0))
      throw InputError("table_mach", "the damping table's Mach numbers must be finite and above 1, got " +
                       number_text(mach[i]));
    if (i > 0 && !(mach[i] > mach[i - 1])) throw InputError("table_mach", "the Mach numbers must ascend strictly");
  }
  std::vector<DampingRow> rows;
  rows.reserve(mach.size());
  for (double m : mach) {
    AeroCase cm = c;
    cm.flow.mach = m;
    cm.flow.validate();
    const auto t = find_model_trim(body, cm.flow, model, cm.ref);
    if (!t)
      throw InputError("table_mach", "no stable trim in 0..40 deg at Mach " + number_text(m) + " with --afterbody " +
                       to_string(model));
    const DampingDerivatives d = damping_derivatives(body, t->alpha_rad, cm, model, opt);
    rows.push_back({m, t->alpha_rad, d.CL_alpha, d.Cm_alpha, d.Cmq_cV, d.Cmalphadot_cV});
  }
  DampingTable table(std::move(rows), c.ref, to_string(model));
  std::ostringstream d;
  d << "stable trim per Mach; vbar_ratio = " << opt.vbar_ratio << ", step_deg = " << opt.step_rad / kDeg
    << ", gamma = " << c.flow.gamma << ", cp_max = " << to_string(c.flow.cp_max_law);
  if (c.flow.cp_max_law == CpMaxLaw::given) d << " " << c.flow.cp_max_given;
  table.description = d.str();
  return table;
}

}  // namespace capsule::aero
