#pragma once
// The what-if tests' CG sweep axis (studies::SweepAxis of cg_x_m or cg_z_m), as the case reader
// builds it from [sweep].
#include <utility>
#include <vector>

#include "capsule/studies/whatif.hpp"

namespace capsule::test {

inline studies::SweepAxis cg_axis(studies::SweepAxis::Kind kind, std::vector<double> values) {
  studies::SweepAxis a;
  a.kind = kind;
  a.key = kind == studies::SweepAxis::Kind::cg_x ? "cg_x_m" : "cg_z_m";
  a.values = std::move(values);
  return a;
}

}  // namespace capsule::test
