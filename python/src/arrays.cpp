#include <array>
#include <optional>
#include <string>

#include "capsule/common/angles.hpp"

#include "bindings.hpp"
#include "capsule/common/error.hpp"

namespace capsule::python {

py::module_ make_area(py::module_& m, const char* name, const char* doc) {
  py::module_ sub = m.def_submodule(name, doc);
  // pybind11 takes a class's __module__ from its scope's __name__ when the class is defined.
  sub.attr("__name__") = std::string("capsule.") + name;
  return sub;
}

namespace {
std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}
}  // namespace

py::array_t<double> adopt_degrees(std::span<const double> rad) {
  std::vector<double> v;
  v.reserve(rad.size());
  for (double x : rad) v.push_back(x / kDeg);
  return adopt(std::move(v));
}

py::array_t<double> adopt_vec3(std::vector<Eigen::Vector3d>&& v) {
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "Eigen::Vector3d is three packed doubles");
  auto* heap = new std::vector<Eigen::Vector3d>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<Eigen::Vector3d>*>(p); });
  return py::array_t<double>({static_cast<py::ssize_t>(heap->size()), py::ssize_t{3}},
                             heap->empty() ? nullptr : heap->front().data(), owner);
}

py::array_t<double> view_vec3(const std::vector<Eigen::Vector3d>& v, py::handle owner) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}}, v.empty() ? nullptr : v.front().data(),
                        owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::array_t<double> to_numpy(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  for (int i = 0; i < 3; ++i) a.mutable_at(i) = v[i];
  return a;
}

py::array_t<double> to_numpy(const Eigen::Matrix3d& m) {
  py::array_t<double> a({3, 3});
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a.mutable_at(i, j) = m(i, j);
  return a;
}

py::array_t<double, py::array::c_style | py::array::forcecast> as_doubles(py::handle obj, std::string_view what) {
  if (obj.is_none()) throw InputError(what, "a number or an array of numbers is needed, got None");
  if (py::isinstance<py::str>(obj) || py::isinstance<py::bytes>(obj))
    throw InputError(what, "a number or an array of numbers is needed, got a string");
  try {
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
    if (!a) throw py::error_already_set();
    return a;
  } catch (const py::error_already_set&) {
    throw InputError(what, "a number or an array of numbers is needed, got " +
                               std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
  }
}

std::vector<double> as_vector(py::handle obj, std::string_view what) {
  const auto a = as_doubles(obj, what);
  return std::vector<double>(a.data(), a.data() + a.size());
}

Eigen::Vector3d as_vec3(py::handle obj, std::string_view what) {
  const auto a = as_doubles(obj, what);
  if (a.ndim() != 1 || a.size() != 3)
    throw InputError(what, "three numbers (x, y, z) are needed, got an array of shape " +
                               shape_text(a));
  return {a.data()[0], a.data()[1], a.data()[2]};
}

std::vector<Eigen::Vector3d> as_points(py::handle obj, std::string_view what, bool& many) {
  const auto a = as_doubles(obj, what);
  many = a.ndim() == 2;
  if (!((a.ndim() == 1 && a.size() == 3) || (a.ndim() == 2 && a.shape(1) == 3 && a.shape(0) > 0)))
    throw InputError(what, "a point (x, y, z) or an (n, 3) array of points is needed, got an array of shape " +
                               shape_text(a));
  std::vector<Eigen::Vector3d> points(static_cast<std::size_t>(a.size() / 3));
  for (std::size_t i = 0; i < points.size(); ++i)
    points[i] = {a.data()[3 * i], a.data()[3 * i + 1], a.data()[3 * i + 2]};
  return points;
}

py::object results_object(py::dict values, py::dict parts, const std::string& title,
                          const std::vector<py::ssize_t>& shape) {
  py::tuple s(shape.size());
  for (std::size_t i = 0; i < shape.size(); ++i) s[i] = shape[i];
  return py::module_::import("capsule._results").attr("Results")(values, parts, title, s);
}

std::vector<py::ssize_t> with3(std::vector<py::ssize_t> shape) {
  shape.push_back(3);
  return shape;
}

namespace {
constexpr std::array<const char*, 12> kCoefficientKeys = {"CA", "CY", "CN", "Cl", "Cm", "Cn",
                                                          "CL", "CD", "CC", "L_over_D", "x_cp_m", "delta_cp_deg"};

double coefficient(const aero::Coefficients& c, std::size_t k) {
  switch (k) {
    case 0: return c.CA;
    case 1: return c.CY;
    case 2: return c.CN;
    case 3: return c.Cl;
    case 4: return c.Cm;
    case 5: return c.Cn;
    case 6: return c.CL;
    case 7: return c.CD;
    case 8: return c.CC;
    case 9: return c.L_over_D;
    case 10: return c.x_cp_m;
    default: return c.delta_cp_rad / kDeg;
  }
}

// Columns of coefficients, one value per result, as numpy arrays of `shape` (+ (3,) for vectors).
struct Columns {
  std::vector<std::vector<double>> scalar = std::vector<std::vector<double>>(kCoefficientKeys.size());
  std::vector<Eigen::Vector3d> CF_B, CM_B;
  void add(const aero::Coefficients& c) {
    for (std::size_t k = 0; k < kCoefficientKeys.size(); ++k) scalar[k].push_back(coefficient(c, k));
    CF_B.push_back(c.CF_B);
    CM_B.push_back(c.CM_B);
  }
  py::dict to_dict(const std::vector<py::ssize_t>& shape) {
    py::dict d;
    for (std::size_t k = 0; k < kCoefficientKeys.size(); ++k) d[kCoefficientKeys[k]] = adopt(std::move(scalar[k]), shape);
    d["CF_B"] = adopt_vec3(std::move(CF_B)).reshape(with3(shape));
    d["CM_B"] = adopt_vec3(std::move(CM_B)).reshape(with3(shape));
    return d;
  }
};

// The coefficients of `results`, laid out as aero::sweep leaves them (attitude, flow, ref).
}  // namespace

py::object coefficient_results(const std::vector<aero::AeroResult>& results, const std::vector<py::ssize_t>& shape,
                               const std::vector<double>& alpha_deg, const std::vector<double>& beta_deg,
                               std::size_t per_attitude, const std::string& title) {
  Columns total;
  std::array<std::optional<Columns>, aero::kNumParts> parts;
  std::vector<double> mach, cp_max, wetted, alpha, beta;
  std::vector<Eigen::Vector3d> F, M;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const aero::AeroResult& r = results[i];
    total.add(r.total);
    for (std::size_t k = 0; k < aero::kNumParts; ++k)
      if (r.parts[k]) {
        if (!parts[k]) parts[k].emplace();
        parts[k]->add(*r.parts[k]);
      }
    mach.push_back(r.mach);
    cp_max.push_back(r.cp_max);
    wetted.push_back(r.wetted_fraction);
    alpha.push_back(alpha_deg[i / per_attitude]);
    beta.push_back(beta_deg[i / per_attitude]);
    F.push_back(r.F_over_q_B);
    M.push_back(r.M_nose_over_q_B);
  }
  py::dict d = total.to_dict(shape);
  d["mach"] = adopt(std::move(mach), shape);
  d["alpha_deg"] = adopt(std::move(alpha), shape);
  d["beta_deg"] = adopt(std::move(beta), shape);
  d["cp_max"] = adopt(std::move(cp_max), shape);
  d["wetted_fraction"] = adopt(std::move(wetted), shape);
  d["F_over_q_B"] = adopt_vec3(std::move(F)).reshape(with3(shape));
  d["M_nose_over_q_B"] = adopt_vec3(std::move(M)).reshape(with3(shape));
  py::dict p;
  for (std::size_t k = 0; k < aero::kNumParts; ++k)
    if (parts[k] && parts[k]->CF_B.size() == results.size())
      p[py::str(std::string(geometry::to_string(geometry::kAllParts[k])))] = parts[k]->to_dict(shape);
  return results_object(d, p, title, shape);
}


py::object from_json(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(from_json(e));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = from_json(v);
      return d;
    }
    default: return py::none();
  }
}

}  // namespace capsule::python
