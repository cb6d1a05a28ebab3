#include "capsule/common/units.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "capsule/common/error.hpp"
#include "capsule/common/angles.hpp"

namespace capsule {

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

LengthUnit parse_length_unit(std::string_view text, std::string_view field) {
  for (LengthUnit u : {LengthUnit::m, LengthUnit::cm, LengthUnit::mm, LengthUnit::in, LengthUnit::ft})
    if (to_string(u) == text) return u;
  throw InputError(field, "unknown length unit '" + std::string(text) + "' (expected one of m, cm, mm, in, ft)");
}

double degrees_as_given(double rad) {
  const double deg = rad * (180.0 / kPi);
  if (!std::isfinite(rad) || rad == 0.0) return deg;
  const double tol = 2.0 * (std::nextafter(std::abs(rad), INFINITY) - std::abs(rad));
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, deg);
    const double d = std::strtod(buf, nullptr);
    if (std::abs(d * (kPi / 180.0) - rad) <= tol) return d;
  }
  return deg;
}

std::string degrees_text(double rad) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, degrees_as_given(rad));  // the shortest round trip
  return std::string(buf, r.ptr);
}

}  // namespace capsule
