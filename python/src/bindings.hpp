#pragma once
// Shared pieces of the extension _capsule: one bind_* function per library area (each in its own
// source file), and the conversions every area uses between the library's values and numpy.
//
// Conventions (docs/python.md): SI units and the body axes B of docs/notation.md; angles in
// degrees where the keyword ends in _deg, as on the command line; a library InputError becomes
// capsule.InputError (a ValueError) with the library's message.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "capsule/aero/coefficients.hpp"
#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace capsule::python {

namespace py = pybind11;

void bind_geometry(py::module_& m);
void bind_aero(py::module_& m);
void bind_stability(py::module_& m);
void bind_flight(py::module_& m);
void bind_studies(py::module_& m);

/// A submodule of _capsule whose classes and functions report themselves as capsule.<name>
/// (so help() and repr name the public package, not the extension).
py::module_ make_area(py::module_& m, const char* name, const char* doc);

/// A numpy array that takes over `v` (no copy): the array owns the vector's storage.
template <typename T>
py::array_t<T> adopt(std::vector<T>&& v, std::vector<py::ssize_t> shape = {}) {
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  if (shape.empty()) shape = {static_cast<py::ssize_t>(heap->size())};
  return py::array_t<T>(shape, heap->data(), owner);
}

/// A numpy array of the angles `rad` in degrees (a copy).
py::array_t<double> adopt_degrees(std::span<const double> rad);

/// A numpy (n, 3) array that takes over `v` (Eigen::Vector3d is three packed doubles).
py::array_t<double> adopt_vec3(std::vector<Eigen::Vector3d>&& v);

/// A read-only (n, 3) view of `v`, kept alive by `owner` (the Python object that owns v).
py::array_t<double> view_vec3(const std::vector<Eigen::Vector3d>& v, py::handle owner);

/// A read-only 1-D view of `v`, kept alive by `owner`.
template <typename T>
py::array_t<T> view(std::span<const T> v, py::handle owner, std::vector<py::ssize_t> shape = {}) {
  if (shape.empty()) shape = {static_cast<py::ssize_t>(v.size())};
  py::array_t<T> a(shape, v.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// Eigen vector and matrix as numpy (copies: they are small).
py::array_t<double> to_numpy(const Eigen::Vector3d& v);
py::array_t<double> to_numpy(const Eigen::Matrix3d& m);

/// A float array (any shape, C order) of an array-like or a number; capsule.InputError naming
/// `what` when it is not numeric.
py::array_t<double, py::array::c_style | py::array::forcecast> as_doubles(py::handle obj, std::string_view what);

/// The values of an array-like of numbers, flattened.
std::vector<double> as_vector(py::handle obj, std::string_view what);

/// Three numbers (a sequence or a (3,) array); capsule.InputError naming `what` otherwise.
Eigen::Vector3d as_vec3(py::handle obj, std::string_view what);

/// One or several points: a (3,) array gives one and `many` false; an (n, 3) array gives n.
std::vector<Eigen::Vector3d> as_points(py::handle obj, std::string_view what, bool& many);

/// A capsule.Results (python/capsule/_results.py): `values` key -> array over cases of `shape`,
/// `parts` part name -> a dict of the same keys, `title` what its repr calls it.
py::object results_object(py::dict values, py::dict parts, const std::string& title,
                          const std::vector<py::ssize_t>& shape);

/// `shape` with a last axis of 3 (the shape of a vector per case).
std::vector<py::ssize_t> with3(std::vector<py::ssize_t> shape);

/// A table class's file methods: the static read(path) and write(path) of the library's Table
/// (Table::read, Table::write), the GIL released while they work.
template <typename Table, typename Class>
Class& def_file_io(Class& cls, const char* read_doc, const char* write_doc) {
  cls.def_static(
      "read",
      [](const std::string& path) {
        py::gil_scoped_release release;
        return Table::read(path);
      },
      py::arg("path"), read_doc);
  cls.def(
      "write",
      [](const Table& t, const std::string& path) {
        py::gil_scoped_release release;
        t.write(path);
      },
      py::arg("path"), write_doc);
  return cls;
}

/// A JSON value as the Python value json.loads gives (dict, list, float, int, str, bool, None):
/// the command line's JSON, so a key reads the same from Python as from the program.
py::object from_json(const nlohmann::json& j);

/// The coefficients of `results` as a capsule.Results of `shape` with the keys of `capsule aero
/// --json` (CA ... delta_cp_deg, mach, alpha_deg, beta_deg, cp_max, wetted_fraction), the vectors
/// CF_B, CM_B, F_over_q_B, M_nose_over_q_B (last axis 3), and a part's coefficients per part
/// present. Result i is at attitude i / per_attitude of alpha_deg, beta_deg (degrees as given).
py::object coefficient_results(const std::vector<aero::AeroResult>& results, const std::vector<py::ssize_t>& shape,
                               const std::vector<double>& alpha_deg, const std::vector<double>& beta_deg,
                               std::size_t per_attitude, const std::string& title);

}  // namespace capsule::python
