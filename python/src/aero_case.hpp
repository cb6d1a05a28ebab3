#pragma once
// The case keywords of the Python queries (mach, gamma, cp_max, reference, leeward, case=) as
// the library's AeroCase: the command line's AeroOptions::aero_case, keyword for flag.
#include <optional>
#include <string>
#include <utility>

#include "capsule/aero/trim.hpp"

namespace capsule::python {

struct CaseArgs {
  std::optional<std::string> case_name;
  std::optional<double> mach, gamma;
  std::optional<std::string> cp_max;
  std::optional<double> ref_area_m2, ref_length_m;
  std::string leeward = "zero";
};

/// The keywords in CaseArgs' order (case, mach, gamma, cp_max, ref_area_m2, ref_length_m, leeward).
inline CaseArgs case_args(std::optional<std::string> case_name, std::optional<double> mach,
                          std::optional<double> gamma, std::optional<std::string> cp_max,
                          std::optional<double> ref_area_m2, std::optional<double> ref_length_m, std::string leeward) {
  return CaseArgs{std::move(case_name), mach, gamma, std::move(cp_max), ref_area_m2, ref_length_m, std::move(leeward)};
}

// The case keywords as the queries' lambdas take them and as their pybind11 argument lists name
// them (the same names, in the same order; bindings.hpp's py): the laws last (case=, gamma,
// cp_max, leeward), before them the CG and the reference (cg_m, ref_area_m2, ref_length_m), and
// before those mach.
#define CAPSULE_LAW_PARAMS                                                                                            \
  std::optional<std::string> case_name, std::optional<double> gamma, std::optional<std::string> cp_max,               \
      std::string leeward
#define CAPSULE_LAW_ARGS                                                                                              \
  py::arg("case") = py::none(), py::arg("gamma") = py::none(), py::arg("cp_max") = py::none(),                        \
      py::arg("leeward") = "zero"
#define CAPSULE_REFERENCE_PARAMS                                                                                      \
  py::handle cg_m, std::optional<double> ref_area_m2, std::optional<double> ref_length_m, CAPSULE_LAW_PARAMS
#define CAPSULE_REFERENCE_ARGS                                                                                        \
  py::arg("cg_m") = py::none(), py::arg("ref_area_m2") = py::none(), py::arg("ref_length_m") = py::none(),            \
      CAPSULE_LAW_ARGS
#define CAPSULE_CASE_PARAMS std::optional<double> mach, CAPSULE_REFERENCE_PARAMS
#define CAPSULE_CASE_ARGS py::arg("mach") = py::none(), CAPSULE_REFERENCE_ARGS

/// The named case's values, replaced by every keyword given; validated (capsule.InputError
/// naming the keyword). Without reference_required the area and length may stay unset.
aero::AeroCase make_aero_case(const CaseArgs& a, bool reference_required);

}  // namespace capsule::python
