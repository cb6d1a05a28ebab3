#pragma once
// Units at the edges: lengths (mesh files carry none; STL in particular) and angles in degrees.
#include <string>
#include <string_view>

namespace capsule {

enum class LengthUnit { m, cm, mm, in, ft };

/// Metres per unit: m 1, cm 0.01, mm 0.001, in 0.0254, ft 0.3048 (exact by definition).
double metres_per(LengthUnit unit);
/// Parses "m", "cm", "mm", "in", "ft"; throws capsule::InputError about `field` naming the
/// accepted values otherwise.
LengthUnit parse_length_unit(std::string_view text, std::string_view field = "units");
std::string_view to_string(LengthUnit unit);

/// The angle in degrees a user wrote, from the radians it became (deg * pi / 180): the shortest
/// decimal whose radians are these to 2 ulps, so 30 comes back as 30, not 29.999999999999996,
/// and a range's 0.30000000000000004 as 0.3. Radians that no short decimal gives (a computed
/// trim, say) come back as rad * 180 / pi. For echoing angles in JSON, CSV and table files;
/// computations keep the radians.
double degrees_as_given(double rad);
/// degrees_as_given() as the shortest text that reads back as it ("30", "0.3"), for files written
/// at full precision.
std::string degrees_text(double rad);

}  // namespace capsule
