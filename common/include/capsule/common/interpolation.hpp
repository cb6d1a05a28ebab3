#pragma once
// The project's one interpolation bracket: where x falls on an ascending axis, for piecewise-linear
// interpolation (the aerodynamic and damping tables, DAVE-ML tables, the pitch model's grids).
#include <algorithm>
#include <cstddef>
#include <vector>

namespace capsule {

/// The value at x is (1 - w) v[i0] + w v[i1].
struct Bracket {
  std::size_t i0 = 0, i1 = 0;
  double w = 0.0;        ///< the weight of i1
  bool clamped = false;  ///< x lay outside the axis (and was not extrapolated)
};

/// The bracket of x on `axis` (ascending, not empty). Inside: the cell [axis[i0], axis[i1]] that
/// holds x (at a node, the cell that begins there). Outside: the end cell with w = 0 (below) or
/// w = 1 (above), clamped; with extrapolate_below / extrapolate_above the end cell's line extended
/// instead (w < 0 or > 1; not clamped). A single-node axis: i0 = i1 = 0, w = 0, clamped unless x
/// is that node.
inline Bracket bracket(const std::vector<double>& axis, double x, bool extrapolate_below = false,
                       bool extrapolate_above = false) {
  Bracket b;
  const std::size_t n = axis.size();
  if (n == 1) {
    b.clamped = x != axis[0];
    return b;
  }
  if (x <= axis.front()) {
    b.i1 = 1;
    if (x < axis.front()) {
      if (extrapolate_below) b.w = (x - axis[0]) / (axis[1] - axis[0]);
      else b.clamped = true;
    }
    return b;
  }
  if (x >= axis.back()) {
    b.i0 = n - 2;
    b.i1 = n - 1;
    b.w = 1.0;
    if (x > axis.back()) {
      if (extrapolate_above) b.w = (x - axis[n - 2]) / (axis[n - 1] - axis[n - 2]);
      else b.clamped = true;
    }
    return b;
  }
  const auto it = std::upper_bound(axis.begin(), axis.end(), x);
  b.i1 = static_cast<std::size_t>(it - axis.begin());
  b.i0 = b.i1 - 1;
  b.w = (x - axis[b.i0]) / (axis[b.i1] - axis[b.i0]);
  return b;
}

/// Two rows of a table interpolated at the weight w of the second (Bracket::w): `base` with each
/// of the fields `fields` set to a + w (b - a); at w = 0 or 1 the end row itself, bit for bit.
template <class Row, class... Fields>
Row interpolate_rows(const Row& a, const Row& b, double w, Row base, Fields Row::*... fields) {
  if (w == 0.0) return a;
  if (w == 1.0) return b;
  ((base.*fields = a.*fields + w * (b.*fields - a.*fields)), ...);
  return base;
}

}  // namespace capsule
