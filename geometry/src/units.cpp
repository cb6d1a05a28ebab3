#include "capsule/geometry/units.hpp"

#include "capsule/geometry/error.hpp"

namespace capsule::geometry {

double metres_per(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::m: return 1.0;
    case LengthUnit::cm: return 0.01;
    case LengthUnit::mm: return 0.001;
    case LengthUnit::in: return 0.0254;  // exact, international inch (1959)
    case LengthUnit::ft: return 0.3048;  // exact, international foot
  }
  return 1.0;
}

std::string_view to_string(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::m: return "m";
    case LengthUnit::cm: return "cm";
    case LengthUnit::mm: return "mm";
    case LengthUnit::in: return "in";
    case LengthUnit::ft: return "ft";
  }
  return "m";
}

LengthUnit parse_length_unit(std::string_view text, std::string_view what) {
  for (LengthUnit u : {LengthUnit::m, LengthUnit::cm, LengthUnit::mm, LengthUnit::in, LengthUnit::ft})
    if (to_string(u) == text) return u;
  throw InputError(std::string(what) + ": unknown length unit '" + std::string(text) +
                   "' (expected one of m, cm, mm, in, ft)");
}

}  // namespace capsule::geometry
