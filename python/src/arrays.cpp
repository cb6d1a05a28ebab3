#include <string>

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
