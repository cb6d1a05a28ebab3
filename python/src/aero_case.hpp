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

/// The named case's values, replaced by every keyword given; validated (capsule.InputError
/// naming the keyword). Without reference_required the area and length may stay unset.
aero::AeroCase make_aero_case(const CaseArgs& a, bool reference_required);

}  // namespace capsule::python
