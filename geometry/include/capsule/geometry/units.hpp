#pragma once
// Length units at the edges (mesh files carry none; STL in particular).
#include <string>
#include <string_view>

namespace capsule::geometry {

enum class LengthUnit { m, cm, mm, in, ft };

/// Metres per unit: m 1, cm 0.01, mm 0.001, in 0.0254, ft 0.3048 (exact by definition).
double metres_per(LengthUnit unit);
/// Parses "m", "cm", "mm", "in", "ft"; throws capsule::InputError naming `what` (e.g.
/// "--units") and the accepted values otherwise.
LengthUnit parse_length_unit(std::string_view text, std::string_view what = "--units");
std::string_view to_string(LengthUnit unit);

}  // namespace capsule::geometry
