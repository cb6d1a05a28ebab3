// capsule.studies: the database and the what-if runs from a case (docs/database.md,
// docs/whatif.md). A case is read by the library's one reader (studies::read_case for a file,
// studies::read_case_text for TOML text or a dict turned into TOML by capsule.studies.to_toml);
// the runs compute in memory and return numpy arrays (capsule.Results), and write the program's
// folder only when an output folder is given (studies::run_database, studies::run_whatif_job:
// the program's own jobs).
#include <charconv>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/core.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <tbb/global_control.h>

#include "bindings.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/damping.hpp"
#include "capsule/aero/database.hpp"
#include "capsule/aero/flow.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/atomic_file.hpp"
#include "capsule/common/budget.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/input_file.hpp"
#include "capsule/studies/case.hpp"
#include "capsule/studies/database_job.hpp"
#include "capsule/studies/whatif.hpp"
#include "capsule/studies/whatif_job.hpp"

namespace capsule::python {

namespace {

namespace fs = std::filesystem;
using studies::CaseJob;
constexpr double km = 1e3;

int threads() {
  return static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

// ---- the case ------------------------------------------------------------------------------

/// A case as read, with where it came from: a file (path), or TOML text (a dict's as well).
struct PyCase {
  studies::Case c;
  CaseJob job = CaseJob::whatif;
  std::string path;      ///< the case file, when read from one
  std::string text;      ///< the TOML text, when read from text or a dict
  std::string folder;    ///< the folder relative mesh paths are taken from
};

CaseJob parse_job(const std::string& job) {
  if (job == "whatif") return CaseJob::whatif;
  if (job == "database") return CaseJob::database;
  throw InputError("job", "'" + job + "' is not a job (whatif or database)");
}
const char* job_name(CaseJob j) { return j == CaseJob::database ? "database" : "whatif"; }

/// The case: a Case (re-read from its source when it was read for the other job), a dict, TOML
/// text (a str holding a newline or '='), or a file path (os.PathLike or any other str).
PyCase get_case(py::handle obj, CaseJob job, const std::optional<std::string>& folder, const std::optional<std::string>& name) {
  PyCase p;
  p.job = job;
  if (py::isinstance<PyCase>(obj)) {
    const PyCase& q = obj.cast<const PyCase&>();
    if (q.job == job && !folder && !name) return q;
    p.path = q.path;
    p.text = q.text;
    p.folder = folder.value_or(q.folder);
    if (!q.path.empty()) {
      p.c = studies::read_case(p.path, p.folder, job);
    } else {
      p.c = studies::read_case_text(p.text, name.value_or(q.c.file), p.folder, job);
    }
    return p;
  }
  std::optional<std::string> text;
  std::string default_name;
  if (py::isinstance<py::dict>(obj)) {
    text = py::module_::import("capsule.studies").attr("to_toml")(obj).cast<std::string>();
    default_name = "<dict>";
  } else if (py::isinstance<py::str>(obj)) {
    const std::string s = obj.cast<std::string>();
    if (s.find('\n') != std::string::npos || s.find('=') != std::string::npos) {
      text = s;
      default_name = "<text>";
    } else {
      p.path = s;
    }
  } else if (py::isinstance(obj, py::module_::import("os").attr("PathLike"))) {
    p.path = py::str(py::module_::import("os").attr("fspath")(obj)).cast<std::string>();
  } else {
    throw InputError("case", "a case is a file path, TOML text, a dict of the case file's keys or a capsule.studies.Case");
  }
  if (text) {
    p.text = *text;
    p.folder = folder.value_or("");
    p.c = studies::read_case_text(p.text, name.value_or(default_name), p.folder, job);
    return p;
  }
  // As the programs take the folder: the what-if the file's folder or ".", the database the
  // file's parent path.
  const fs::path file(p.path);
  p.folder = folder.value_or(job == CaseJob::whatif ? (file.has_parent_path() ? file.parent_path().string() : std::string("."))
                                                    : file.parent_path().string());
  p.c = studies::read_case(file, p.folder, job);
  return p;
}

/// The case file a job reads: the case's own, or, for a case given as text, `dir`/case.toml
/// holding its text (relative mesh paths made absolute, so that it reads as the text did).
std::string case_file_for_job(const PyCase& p, const fs::path& dir) {
  if (!p.path.empty()) return p.path;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw InputError("output", "cannot create the folder '" + dir.string() + "'");
  const std::string text =
      py::module_::import("capsule.studies").attr("_case_file_text")(p.text, p.folder).cast<std::string>();
  const fs::path f = dir / "case.toml";
  capsule::write_file_atomically(f, text);
  return f.string();
}

/// The job's field "output" is the output keyword.
[[noreturn]] void rethrow_output(const InputError& e) {
  if (e.field() == "output") throw InputError("output", e.message());
  throw;
}


py::object path_or_none(const std::filesystem::path& p) { return p.empty() ? py::object(py::none()) : py::str(p.string()); }

py::dict body_dict(const studies::Body& b) {
  py::dict d;
  d["shape"] = b.shape.empty() ? py::object(py::none()) : py::str(b.shape);
  d["mesh"] = path_or_none(b.mesh_file);
  py::dict params;
  for (const auto& [k, v] : b.parameters) params[py::str(k)] = v;
  d["parameters"] = params;
  d["segments"] = b.resolution.azimuthal_segments;
  d["max_edge_m"] = b.resolution.max_edge_m > 0 ? py::object(py::float_(b.resolution.max_edge_m)) : py::object(py::none());
  return d;
}

// ---- the what-if ----------------------------------------------------------------------------

struct PyWhatIf {
  py::object case_;
  std::optional<studies::WhatIfResult> result;
  std::vector<studies::DeorbitPoint> deorbit_points;
  py::object points = py::none(), curves = py::none(), deorbit = py::none();
  py::list axes;
  std::vector<py::ssize_t> shape;
  py::object json = py::none();
  std::vector<std::string> outputs;
  py::object output_dir = py::none();
  double elapsed_s = 0.0;
};

double nan_unless(bool ok, double x) { return ok ? x : std::nan(""); }

// A column of whatif.csv that is one member of T, in the library's units over `unit` (deg, km).
template <typename T>
struct Column {
  const char* key;
  double T::*member;
  double unit = 1.0;
};
using studies::EntryOutcome;
using studies::WhatIfPoint;
// In whatif.csv's order (Cmq_plus_Cmalphadot_cV, a sum, follows them).
constexpr Column<WhatIfPoint> kPointColumns[] = {
    {"alpha_trim_deg", &WhatIfPoint::alpha_trim_rad, kDeg}, {"CL", &WhatIfPoint::CL}, {"CD", &WhatIfPoint::CD},
    {"L_over_D", &WhatIfPoint::L_over_D}, {"Cm_alpha_per_rad", &WhatIfPoint::Cm_alpha},
    {"CL_alpha_per_rad", &WhatIfPoint::CL_alpha}, {"Cm_alpha_error_per_rad", &WhatIfPoint::Cm_alpha_error},
    {"x_cp_minus_cg_m", &WhatIfPoint::x_cp_minus_cg_m}, {"Cmq_cV", &WhatIfPoint::Cmq_cV},
    {"Cmalphadot_cV", &WhatIfPoint::Cmalphadot_cV}};
// The entry's columns, NaN at a point without the entry.
constexpr Column<EntryOutcome> kEntryColumns[] = {
    {"ballistic_coefficient_m2_kg", &EntryOutcome::ballistic_coefficient_m2_kg},
    {"lift_up_L_over_D", &EntryOutcome::lift_up_L_over_D}, {"max_deceleration_g", &EntryOutcome::max_deceleration_g},
    {"max_load_factor_g", &EntryOutcome::max_load_factor_g},
    {"t_max_deceleration_s", &EntryOutcome::t_max_deceleration_s}, {"max_q_Pa", &EntryOutcome::max_q_Pa},
    {"t_max_q_s", &EntryOutcome::t_max_q_s}, {"altitude_max_q_km", &EntryOutcome::altitude_max_q_m, km},
    {"max_heat_flux_W_m2", &EntryOutcome::max_heat_flux_W_m2}, {"heat_load_J_m2", &EntryOutcome::heat_load_J_m2},
    {"entry_duration_s", &EntryOutcome::duration_s}, {"range_earth_km", &EntryOutcome::range_earth_m, km}};

py::object points_results(const studies::WhatIfResult& r, const studies::WhatIfCase& c) {
  using studies::SweepAxis;
  const std::size_t n = r.points.size();
  py::dict d;
  std::vector<std::int64_t> index;
  for (std::size_t i = 0; i < n; ++i) index.push_back(static_cast<std::int64_t>(i));
  d["point"] = adopt(std::move(index));
  for (std::size_t k = 0; k < r.axes.size(); ++k) {
    if (r.axes[k].kind != SweepAxis::Kind::shape_parameter) continue;
    std::vector<double> v;
    for (const auto& p : r.points) v.push_back(r.axes[k].values[p.index[k]]);
    d[py::str(r.axes[k].key)] = adopt(std::move(v));
  }
  auto col = [&](const char* key, auto f) {
    std::vector<double> v;
    for (const auto& p : r.points) v.push_back(f(p));
    d[key] = adopt(std::move(v));
  };
  auto flag = [&](const char* key, auto f) {
    std::vector<bool> b;
    for (const auto& p : r.points) b.push_back(f(p));
    py::array_t<bool> a(static_cast<py::ssize_t>(n));
    for (std::size_t i = 0; i < n; ++i) a.mutable_at(i) = b[i];
    d[key] = a;
  };
  using P = studies::WhatIfPoint;
  col("cg_x_m", [](const P& p) { return p.cg_B.x(); });
  col("cg_y_m", [](const P& p) { return p.cg_B.y(); });
  col("cg_z_m", [](const P& p) { return p.cg_B.z(); });
  {
    std::vector<std::int64_t> t;
    for (const auto& p : r.points) t.push_back(static_cast<std::int64_t>(p.trims_found));
    d["trims_found"] = adopt(std::move(t));
  }
  flag("trimmed", [](const P& p) { return p.trimmed; });
  flag("stable", [](const P& p) { return p.stable; });
  for (const Column<P>& column : kPointColumns)
    col(column.key, [&](const P& p) { return p.*column.member / column.unit; });
  col("Cmq_plus_Cmalphadot_cV", [](const P& p) { return p.Cmq_plus_Cmalphadot_cV(); });
  if (c.entry.enabled) {
    flag("entry_reached_end", [](const P& p) { return p.entry && p.entry->reached_end; });
    for (const Column<EntryOutcome>& column : kEntryColumns)
      col(column.key, [&](const P& p) { return p.entry ? (*p.entry).*column.member / column.unit : std::nan(""); });
  }
  return results_object(d, py::dict(), "what-if points", {static_cast<py::ssize_t>(n)});
}

py::object curves_results(const studies::WhatIfResult& r) {
  const std::size_t n = r.points.size(), m = r.curve_alpha_rad.size();
  std::vector<std::int64_t> point;
  std::vector<double> alpha, cm;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t a = 0; a < m; ++a) {
      point.push_back(static_cast<std::int64_t>(i));
      alpha.push_back(r.curve_alpha_rad[a] / kDeg);
      cm.push_back(r.points[i].Cm_curve[a]);
    }
  const std::vector<py::ssize_t> shape = {static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(m)};
  py::dict d;
  d["point"] = adopt(std::move(point), shape);
  d["alpha_deg"] = adopt(std::move(alpha), shape);
  d["Cm"] = adopt(std::move(cm), shape);
  return results_object(d, py::dict(), "what-if C_m(alpha)", shape);
}

py::object deorbit_results(const std::vector<studies::DeorbitPoint>& d, double interface_km) {
  const std::string h = fmt::format("{:g}km", interface_km);
  const std::size_t n = d.size();
  py::dict v;
  using D = studies::DeorbitPoint;
  auto col = [&](const std::string& key, auto f) {
    std::vector<double> x;
    for (const auto& p : d) x.push_back(f(p));
    v[py::str(key)] = adopt(std::move(x));
  };
  auto flag = [&](const std::string& key, auto f) {
    py::array_t<bool> a(static_cast<py::ssize_t>(n));
    for (std::size_t i = 0; i < n; ++i) a.mutable_at(i) = f(d[i]);
    v[py::str(key)] = a;
  };
  col("dv_mps", [](const D& p) { return p.dv_m_s; });
  col("phi_deg", [](const D& p) { return p.phi_rad / kDeg; });
  flag("phi_is_optimal", [](const D& p) { return p.optimal; });
  col("phi_opt_deg", [](const D& p) { return p.phi_opt_rad / kDeg; });
  col("phi_limit_deg", [](const D& p) { return p.phi_limit_rad / kDeg; });
  col("k_nH_over_dV", [](const D& p) { return p.k; });
  flag("eh_reaches_ground", [](const D& p) { return p.euler_hill.reaches_ground; });
  col("eh_T_min", [](const D& p) { return nan_unless(p.euler_hill.reaches_ground, p.euler_hill.T_s / 60); });
  col("eh_yT_km", [](const D& p) { return nan_unless(p.euler_hill.reaches_ground, p.euler_hill.y_T_m / km); });
  col("eh_range_km", [](const D& p) { return nan_unless(p.euler_hill.reaches_ground, p.euler_hill.range_m / km); });
  col("eh_dRange_per_eps_km",
      [](const D& p) { return nan_unless(p.euler_hill.reaches_ground, p.euler_hill.dRange_d_eps_m / km); });
  flag("kepler_reaches_ground", [](const D& p) { return p.kepler_reaches_ground; });
  col("kepler_T_min", [](const D& p) { return p.kepler_T_s / 60; });
  col("kepler_range_km", [](const D& p) { return p.kepler_range_m / km; });
  flag("reaches_interface", [](const D& p) { return p.reaches_interface; });
  col("t_" + h + "_min", [](const D& p) { return p.t_interface_s / 60; });
  col("range_" + h + "_km", [](const D& p) { return p.range_interface_m / km; });
  col("V_" + h + "_mps", [](const D& p) { return p.V_interface_m_s; });
  col("gamma_" + h + "_deg", [](const D& p) { return p.gamma_interface_rad / kDeg; });
  col("V_rel_" + h + "_mps", [](const D& p) { return p.V_rel_interface_m_s; });
  col("gamma_rel_" + h + "_deg", [](const D& p) { return p.gamma_rel_interface_rad / kDeg; });
  return results_object(v, py::dict(), "what-if deorbit", {static_cast<py::ssize_t>(n)});
}

PyWhatIf whatif(py::handle case_obj, const std::optional<std::string>& output, bool plots, const std::optional<std::string>& folder,
                const std::optional<std::string>& name) {
  PyCase pc = get_case(case_obj, CaseJob::whatif, folder, name);
  PyWhatIf w;
  const studies::Case* c = &pc.c;
  std::optional<studies::WhatIfRun> run;
  if (output) {
    studies::WhatIfRequest rq;
    rq.case_file = case_file_for_job(pc, *output);
    rq.out_dir = *output;
    rq.plots = plots;
    rq.command = {"python", "capsule.studies.run_whatif"};
    rq.threads = threads();
    try {
      py::gil_scoped_release release;
      run.emplace(studies::run_whatif_job(rq));
    } catch (const InputError& e) {
      rethrow_output(e);
    }
    w.result = run->result;
    w.deorbit_points = run->deorbit;
    w.json = from_json(run->json);
    w.outputs = run->outputs;
    w.output_dir = py::str(run->dir.string());
    w.elapsed_s = run->elapsed_s;
    pc.c = run->c;
    c = &pc.c;
  } else {
    // The job's computation without its files, with its messages (studies::compute_whatif).
    studies::WhatIfComputation computed;
    {
      py::gil_scoped_release release;
      computed = studies::compute_whatif(*c);
    }
    w.result = std::move(computed.result);
    w.deorbit_points = std::move(computed.deorbit);
    w.elapsed_s = computed.elapsed_s;
  }
  if (w.result) {
    const auto& r = *w.result;
    w.points = points_results(r, c->whatif);
    if (!r.curve_alpha_rad.empty()) w.curves = curves_results(r);
    for (std::size_t k = 0; k < r.axes.size(); ++k) {
      const auto& ax = r.axes[k];
      py::dict a;
      a["key"] = ax.key;
      a["kind"] = ax.kind == studies::SweepAxis::Kind::cg_x   ? "cg_x"
                  : ax.kind == studies::SweepAxis::Kind::cg_z ? "cg_z"
                                                               : "shape_parameter";
      a["parameter"] = ax.parameter.empty() ? py::object(py::none()) : py::str(ax.parameter);
      a["values"] = adopt(std::vector<double>(ax.values));
      a["trim_slope_deg_per_unit"] = studies::trim_slope(r, k) / kDeg;
      w.axes.append(a);
      w.shape.push_back(static_cast<py::ssize_t>(ax.values.size()));
    }
  }
  if (c->deorbit) w.deorbit = deorbit_results(w.deorbit_points, c->deorbit->interface_altitude_m / km);
  w.case_ = py::cast(std::move(pc));
  return w;
}

// ---- the database ---------------------------------------------------------------------------

// The database's computation, checks and messages are the job's (studies::compute_database,
// studies::load_database for a folder written, capsule/studies/database_job.hpp); this file
// only turns them into arrays.
using studies::DatabaseData;

struct PyDatabase {
  py::object case_;
  py::object rows = py::none(), per_mach = py::none();
  py::list tables;
  py::list damping_missing;
  py::object summary = py::none();
  std::vector<std::string> files;
  py::object output_dir = py::none();
  bool complete = true;
};

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (true) {
    const std::size_t b = line.find(',', a);
    out.push_back(line.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return out;
}

void fill_database(PyDatabase& out, const DatabaseData& d) {
  const aero::DatabaseGrid& g = d.grid;
  // The rows: the chunks' numbers (each in the shortest form that reads back as the same double).
  std::string header = aero::database_csv_header(d.present);
  header.pop_back();
  const std::vector<std::string> cols = split_csv(header);
  const std::size_t nrows = g.attitude_count() * g.mach.size() * g.refs.size();
  std::vector<std::vector<double>> values(cols.size());
  for (auto& v : values) v.reserve(nrows);
  for (const auto& [name, text] : d.chunks) {
    std::size_t a = 0, line = 0;
    while (a < text.size()) {
      std::size_t e = text.find('\n', a);
      if (e == std::string::npos) e = text.size();
      ++line;
      const char* p = text.data() + a;
      const char* end = text.data() + e;
      for (std::size_t k = 0; k < cols.size(); ++k) {
        double x = 0;
        const auto r = std::from_chars(p, end, x);
        if (r.ec != std::errc()) throw InputError(fmt::format("{}:{}: column {} is not a number", name, line, cols[k]));
        values[k].push_back(x);
        p = r.ptr;
        if (k + 1 < cols.size()) {
          if (p == end || *p != ',') throw InputError(fmt::format("{}:{}: expected {} columns", name, line, cols.size()));
          ++p;
        }
      }
      a = e + 1;
    }
  }
  if (values[0].size() != nrows) throw InputError(fmt::format("database: {} rows, expected {}", values[0].size(), nrows));
  const std::vector<py::ssize_t> shape = {static_cast<py::ssize_t>(g.alpha_rad.size()), static_cast<py::ssize_t>(g.beta_rad.size()),
                                          static_cast<py::ssize_t>(g.mach.size()), static_cast<py::ssize_t>(g.refs.size())};
  py::dict total;
  py::dict parts;
  for (std::size_t k = 0; k < cols.size(); ++k) {
    const std::string& col = cols[k];
    py::object arr;
    if (col == "cg_index") {
      std::vector<std::int64_t> ci(values[k].begin(), values[k].end());
      arr = adopt(std::move(ci), shape);
    } else {
      arr = adopt(std::move(values[k]), shape);
    }
    bool part_col = false;
    for (std::size_t q = 0; q < aero::kNumParts; ++q) {
      if (!d.present[q]) continue;
      const std::string prefix = std::string(geometry::to_string(geometry::kAllParts[q])) + "_";
      if (col.starts_with(prefix)) {
        const py::str pn(std::string(geometry::to_string(geometry::kAllParts[q])));
        if (!parts.contains(pn)) parts[pn] = py::dict();
        parts[pn].cast<py::dict>()[py::str(col.substr(prefix.size()))] = arr;
        part_col = true;
      }
    }
    if (!part_col) total[py::str(col)] = arr;
  }
  // The parts' rows carry the grid's columns too (their DataFrames stand alone).
  for (auto item : parts)
    for (const char* k : {"cg_index", "mach", "alpha_deg", "beta_deg"}) item.second.cast<py::dict>()[k] = total[k];
  out.rows = results_object(total, parts, "database rows", shape);

  // Per CG and Mach: the table's trim and slopes, and the damping table at that Mach
  // (studies::per_mach_rows: per_mach.csv's rows).
  const std::vector<aero::AeroTable> tables = aero::database_tables(d.chunks, g, d.present);
  const std::size_t nc = g.refs.size(), nm = g.mach.size();
  std::vector<std::int64_t> cg_index;
  std::vector<std::vector<double>> pm(14);
  const char* pm_keys[] = {"cg_x_m", "cg_y_m", "cg_z_m", "mach", "alpha_trim_deg", "CL_trim", "CD_trim", "L_over_D_trim",
                           "Cm_alpha_per_rad", "CL_alpha_per_rad", "damping_alpha_trim_deg", "Cmq_cV", "Cmalphadot_cV",
                           "Cmq_plus_Cmalphadot_cV"};
  for (const studies::PerMachRow& r : studies::per_mach_rows(g, tables, d.damping)) {
    cg_index.push_back(static_cast<std::int64_t>(r.cg_index));
    const double row[] = {r.cg_m.x(),         r.cg_m.y(),        r.cg_m.z(),
                          r.mach,             r.alpha_trim_deg,  r.CL_trim,
                          r.CD_trim,          r.L_over_D_trim,   r.Cm_alpha_per_rad,
                          r.CL_alpha_per_rad, r.damping_alpha_trim_deg, r.Cmq_cV,
                          r.Cmalphadot_cV,    r.Cmq_plus_Cmalphadot_cV};
    for (std::size_t k = 0; k < 14; ++k) pm[k].push_back(row[k]);
  }
  for (std::size_t i = 0; i < tables.size(); ++i) {
    out.tables.append(py::cast(tables[i]));
    if (!d.missing[i].empty()) {
      py::dict m;
      m["cg_index"] = i;
      m["reason"] = d.missing[i];
      out.damping_missing.append(m);
    }
  }
  const std::vector<py::ssize_t> pshape = {static_cast<py::ssize_t>(nc), static_cast<py::ssize_t>(nm)};
  py::dict p;
  p["cg_index"] = adopt(std::move(cg_index), pshape);
  for (std::size_t k = 0; k < 14; ++k) p[pm_keys[k]] = adopt(std::move(pm[k]), pshape);
  out.per_mach = results_object(p, py::dict(), "database per Mach", pshape);
}

PyDatabase database(py::handle case_obj, const std::optional<std::string>& output, bool resume, const std::optional<std::string>& shard,
                    std::optional<long long> max_chunks, const std::optional<std::string>& folder,
                    const std::optional<std::string>& name) {
  PyCase pc = get_case(case_obj, CaseJob::database, folder, name);
  PyDatabase out;
  if (!output) {
    if (resume || shard || max_chunks)
      throw InputError(resume ? "resume" : shard ? "shard" : "max_chunks", "needs an output folder (output=)");
    DatabaseData d;
    {
      py::gil_scoped_release release;
      d = studies::compute_database(pc.c);
    }
    fill_database(out, d);
  } else {
    studies::DatabaseRequest rq;
    if (shard) {
      const studies::Shard sh = studies::parse_shard(*shard, "shard");
      rq.shard_index = sh.index;
      rq.shard_count = sh.count;
    }
    if (max_chunks && *max_chunks < 1) throw InputError("max_chunks", fmt::format("must be at least 1, got {}", *max_chunks));
    rq.case_file = case_file_for_job(pc, *output);
    rq.out_dir = *output;
    rq.resume = resume;
    rq.max_chunks = max_chunks;
    rq.command = "python capsule.studies.run_database";
    rq.threads = threads();
    std::vector<std::string> warnings;
    rq.warning = [&warnings](const std::string& w) { warnings.push_back(w); };
    studies::DatabaseRun r;
    std::optional<DatabaseData> d;
    try {
      py::gil_scoped_release release;
      r = studies::run_database(rq);
      if (r.complete) d = studies::load_database(r.output_dir);
    } catch (const InputError& e) {
      rethrow_output(e);
    }
    for (const auto& w : warnings)
      if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) < 0) throw py::error_already_set();
    out.complete = r.complete;
    out.summary = from_json(r.summary);
    out.files = r.files;
    out.output_dir = py::str(r.output_dir);
    if (d) fill_database(out, *d);
  }
  if (!output)
    for (auto m : out.damping_missing)
      if (PyErr_WarnEx(PyExc_UserWarning,
                       ("laws.damping: no damping table for " + m.cast<py::dict>()["reason"].cast<std::string>()).c_str(), 1) < 0)
        throw py::error_already_set();
  out.case_ = py::cast(std::move(pc));
  return out;
}

}  // namespace

void bind_studies(py::module_& m) {
  py::module_ s = make_area(m, "studies",
                            R"doc(The database and the what-if runs from a case (docs/database.md, docs/whatif.md).

A case is a TOML case file's path, its TOML text, or a dict with the same keys as the file
(capsule.studies.to_toml turns one into the other); the one reader of the program reads it, and
its messages name the file (or "<dict>", "<text>"), the line and the key. The runs compute in
memory and return numpy arrays (capsule.Results, .to_dataframe() with pandas); they write the
program's folder only when output= is given.)doc");

  py::class_<PyCase>(s, "Case", R"doc(A case as the program's reader read it (capsule.studies.read_case).)doc")
      .def_property_readonly("job", [](const PyCase& p) { return job_name(p.job); }, "'whatif' or 'database': the sections read")
      .def_property_readonly("file", [](const PyCase& p) { return p.c.file; }, "the case file, or the name a text was read as")
      .def_property_readonly("path", [](const PyCase& p) { return p.path.empty() ? py::object(py::none()) : py::str(p.path); },
                             "the case file's path; None for a text or a dict")
      .def_property_readonly("text", [](const PyCase& p) { return p.text.empty() ? py::object(py::none()) : py::str(p.text); },
                             "the TOML text read (a dict's as to_toml wrote it); None for a file")
      .def_property_readonly("name", [](const PyCase& p) { return p.c.name; }, "the database's name or the what-if's title")
      .def_property_readonly("description", [](const PyCase& p) { return p.c.description; }, "The database's description.")
      .def_property_readonly("preset", [](const PyCase& p) { return p.c.preset.empty() ? py::object(py::none()) : py::str(p.c.preset); },
                             "the named case ('gemini') or None")
      .def_property_readonly("body", [](const PyCase& p) { return p.c.body ? py::object(body_dict(*p.c.body)) : py::object(py::none()); },
                             "the body: shape, mesh, parameters, segments, max_edge_m (None without [body])")
      .def_property_readonly("mach", [](const PyCase& p) { return adopt(std::vector<double>(p.c.mach)); },
                             "the Mach numbers as read (a database's list, sorted; a what-if's one)")
      .def_property_readonly("alpha_deg", [](const PyCase& p) { return adopt(std::vector<double>(p.c.alpha_deg)); },
                             "a database's angles of attack, deg")
      .def_property_readonly("beta_deg", [](const PyCase& p) { return adopt(std::vector<double>(p.c.beta_deg)); },
                             "a database's sideslip angles, deg")
      .def_property_readonly("cg_m",
                             [](const PyCase& p) {
                               std::vector<Eigen::Vector3d> v = p.c.cgs_m;
                               if (v.empty()) v.push_back(p.c.aero.ref.point_B);
                               return adopt_vec3(std::move(v));
                             },
                             "the CGs, (n, 3), body axes, m (the named case's when the file gives none)")
      .def_property_readonly("ref_area_m2", [](const PyCase& p) { return p.c.aero.ref.area_m2; }, "Reference area S, m^2.")
      .def_property_readonly("ref_length_m", [](const PyCase& p) { return p.c.aero.ref.length_m; }, "Reference length c, m.")
      .def_property_readonly("gamma", [](const PyCase& p) { return p.c.aero.flow.gamma; }, "Ratio of specific heats.")
      .def_property_readonly("cp_max", [](const PyCase& p) { return p.c.cp_max_text.value_or("modified"); }, "the Cp_max law as given")
      .def_property_readonly("shadow", [](const PyCase& p) { return p.c.shadow_text; }, "The shadow law as given (centroid or subsample:K).")
      .def_property_readonly("leeward", [](const PyCase& p) { return p.c.leeward_text; }, "The leeward law as given (zero, vacuum or base:CP).")
      .def_property_readonly("afterbody", [](const PyCase& p) { return p.c.afterbody.text; }, "The afterbody model as given (newtonian, reattachment[:...] or table:FILE).")
      .def_property_readonly("damping", [](const PyCase& p) { return p.c.damping; }, "laws.damping / [damping] enabled; None if not given")
      .def_property_readonly("sweep",
                             [](const PyCase& p) {
                               py::dict d;
                               for (const auto& a : p.c.whatif.sweep) d[py::str(a.key)] = adopt(std::vector<double>(a.values));
                               return d;
                             },
                             "a what-if's swept axes: key -> values (the file's order)")
      .def_property_readonly("num_points", [](const PyCase& p) { return p.c.body ? p.c.whatif.num_points() : std::size_t{0}; },
                             "a what-if's points (0 without [body])")
      .def_property_readonly("has_deorbit", [](const PyCase& p) { return p.c.deorbit.has_value(); }, "a what-if with [deorbit]")
      .def("__repr__", [](const PyCase& p) {
        return fmt::format("<capsule.studies.Case {} '{}' ({})>", job_name(p.job), p.c.name, p.c.file);
      });

  s.def("read_case",
        [](py::handle c, const std::string& job, std::optional<std::string> folder, std::optional<std::string> name) {
          return get_case(c, parse_job(job), folder, name);
        },
        py::arg("case"), py::arg("job") = "whatif", py::kw_only(), py::arg("folder") = py::none(), py::arg("name") = py::none(),
        R"doc(Reads a case with the program's reader: a file path, TOML text (a str with a newline or '='),
or a dict of the case file's keys. job: 'whatif' or 'database' (the sections allowed).
folder: where relative mesh paths start (default: the file's folder; for a text, the current
folder). name: what the messages call a text ("<text>", "<dict>"). capsule.InputError names
the file, line and key.)doc");

  py::class_<PyWhatIf>(s, "WhatIf", R"doc(A what-if run (capsule.studies.run_whatif): its points, C_m curves and deorbit rows.)doc")
      .def_readonly("case", &PyWhatIf::case_, "the Case run")
      .def_readonly("points", &PyWhatIf::points,
                    "Results, one value per point (whatif.csv's columns, flat in its order; .shape of the run for the grid); None without [body]")
      .def_readonly("curves", &PyWhatIf::curves, "Results (points, alpha): point, alpha_deg, Cm (whatif_cm_alpha.csv); None without curves")
      .def_readonly("deorbit", &PyWhatIf::deorbit, "Results per (dV, phi), whatif_deorbit.csv's columns; None without [deorbit]")
      .def_readonly("axes", &PyWhatIf::axes, "the swept axes: dicts of key, kind, parameter, values, trim_slope_deg_per_unit")
      .def_property_readonly("shape", [](const PyWhatIf& w) {
        py::tuple t(w.shape.size());
        for (std::size_t i = 0; i < w.shape.size(); ++i) t[i] = w.shape[i];
        return t;
      }, "the grid's shape (one entry per axis; the last varies fastest)")
      .def_property_readonly("meshes_built", [](const PyWhatIf& w) { return w.result ? w.result->meshes_built : std::size_t{0}; }, "How many meshes the sweep built (one per shape point).")
      .def_property_readonly("triangles", [](const PyWhatIf& w) { return w.result ? w.result->triangles : std::vector<std::size_t>{}; },
                             "triangles per mesh built")
      .def_property_readonly("attitudes_evaluated", [](const PyWhatIf& w) { return w.result ? w.result->attitudes_evaluated : std::size_t{0}; }, "How many attitudes the sweep evaluated.")
      .def_readonly("elapsed_s", &PyWhatIf::elapsed_s, "the computation's wall time, s")
      .def_readonly("json", &PyWhatIf::json, "whatif.json's contents when written (output=), else None")
      .def_readonly("outputs", &PyWhatIf::outputs, "the files written, whatif.json last (empty without output=)")
      .def_readonly("output_dir", &PyWhatIf::output_dir, "the folder written, or None")
      .def("trim_slope",
           [](const PyWhatIf& w, py::handle axis) {
             if (!w.result) throw InputError("axis", "the run has no sweep (no [body])");
             const auto& axes = w.result->axes;
             std::size_t k = axes.size();
             if (py::isinstance<py::str>(axis)) {
               const std::string key = axis.cast<std::string>();
               for (std::size_t i = 0; i < axes.size(); ++i)
                 if (axes[i].key == key) k = i;
               if (k == axes.size()) throw InputError("axis", "'" + key + "' is not a swept axis");
             } else {
               const long long i = axis.cast<long long>();
               if (i < 0 || static_cast<std::size_t>(i) >= axes.size())
                 throw InputError("axis", fmt::format("{} is not an axis index (0..{})", i, axes.size()));
               k = static_cast<std::size_t>(i);
             }
             return studies::trim_slope(*w.result, k) / kDeg;
           },
           py::arg("axis"), "The pooled trim slope along an axis (index or key), deg per unit of the axis (studies::trim_slope).")
      .def("__repr__", [](const PyWhatIf& w) {
        std::string text = "<capsule.studies.WhatIf: ";
        std::string grid;
        for (py::ssize_t n : w.shape) grid += (grid.empty() ? "" : " x ") + std::to_string(n);
        text += w.points.is_none() ? "no body sweep" : "points " + (grid.empty() ? std::string("1") : grid);
        if (!w.curves.is_none()) text += ", C_m curves";
        if (!w.deorbit.is_none()) text += ", deorbit rows";
        if (!w.output_dir.is_none()) text += ", in " + py::str(w.output_dir).cast<std::string>();
        return text + ">";
      });

  s.def("run_whatif", &whatif, py::arg("case"), py::kw_only(), py::arg("output") = py::none(), py::arg("plots") = true,
        py::arg("folder") = py::none(), py::arg("name") = py::none(),
        R"doc(Runs a what-if case (`capsule whatif`): the shape/CG sweep and the deorbit's dV and phi.
In memory unless output= names a folder, which then gets the program's files (whatif.csv, ...,
whatif.json; plots=False leaves out the figures); a case given as text or a dict is written
there as case.toml for the job to read.)doc");

  py::class_<PyDatabase>(s, "Database", R"doc(An aerodynamic database (capsule.studies.run_database).)doc")
      .def_readonly("case", &PyDatabase::case_, "the Case run")
      .def_readonly("rows", &PyDatabase::rows,
                    "Results of shape (alpha, beta, mach, cg): database.csv's columns (parts under .parts); None if incomplete")
      .def_readonly("per_mach", &PyDatabase::per_mach, "Results of shape (cg, mach): per_mach.csv's columns; None if incomplete")
      .def_readonly("tables", &PyDatabase::tables, "one capsule.AeroTable per CG (aero_table_cg<i>.csv)")
      .def_readonly("damping_missing", &PyDatabase::damping_missing, "the CGs without a damping table: dicts of cg_index, reason")
      .def_readonly("complete", &PyDatabase::complete, "False for a shard or a run stopped by max_chunks")
      .def_readonly("summary", &PyDatabase::summary, "the program's --json summary when a folder was written, else None")
      .def_readonly("files", &PyDatabase::files, "the files written (empty without output=)")
      .def_readonly("output_dir", &PyDatabase::output_dir, "the folder written, or None")
      .def("__repr__", [](const PyDatabase& d) {
        std::string text = "<capsule.studies.Database: ";
        if (d.rows.is_none()) text += "incomplete (a shard or stopped)";
        else text += std::to_string(d.rows.attr("__getitem__")("mach").attr("size").cast<long long>()) + " rows";
        text += ", " + std::to_string(py::len(d.tables)) + " tables";
        if (py::len(d.damping_missing)) text += ", " + std::to_string(py::len(d.damping_missing)) + " CGs without damping";
        if (!d.output_dir.is_none()) text += ", in " + py::str(d.output_dir).cast<std::string>();
        return text + ">";
      });

  s.def("run_database", &database, py::arg("case"), py::kw_only(), py::arg("output") = py::none(), py::arg("resume") = false,
        py::arg("shard") = py::none(), py::arg("max_chunks") = py::none(), py::arg("folder") = py::none(),
        py::arg("name") = py::none(),
        R"doc(Computes an aerodynamic database (`capsule database`): the rows over Mach x alpha x beta x CG,
the per-Mach trims and damping, the aero tables. In memory unless output= names a folder, which
then gets the program's files, chunks and manifest (resume=, shard='I/N', max_chunks= as on the
command line); a case given as text or a dict is written there as case.toml for the job to read.)doc");
}

}  // namespace capsule::python
