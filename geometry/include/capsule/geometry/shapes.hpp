#pragma once
// Parametric capsule shapes (presets) and their parameters.
//
// Every preset is an axisymmetric Profile (profile.hpp) built from named parameters with
// documented defaults and sources (docs/shapes.md). Lengths are metres; angles are degrees at
// this edge (the parameter name ends in "-deg") and radians inside.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "capsule/geometry/profile.hpp"

namespace capsule::geometry {

struct ShapeParameter {
  std::string name;         ///< flag name without dashes, e.g. "shoulder-radius"
  double default_value = 0; ///< metres, or degrees for names ending in "-deg"
  std::string description;  ///< what it is and where the default comes from
};

struct ShapePreset {
  std::string name;         ///< "gemini", "apollo", ...
  std::string description;
  std::vector<ShapeParameter> parameters;
};

/// Parameter values by name (the overrides of a preset's defaults).
using ShapeValues = std::map<std::string, double>;

/// Every preset, in a fixed order.
const std::vector<ShapePreset>& shape_presets();
/// The preset of that name; throws capsule::InputError listing the known names otherwise.
const ShapePreset& shape_preset(std::string_view name);
/// Every parameter name of any preset (for the command line's flags).
std::vector<std::string> all_shape_parameter_names();

/// The preset's profile with `overrides` applied. Throws capsule::InputError for an unknown
/// preset or parameter (naming it and the preset), a non-finite value, or an impossible
/// combination (e.g. a shoulder radius as large as the maximum radius), with the reason.
Profile make_profile(std::string_view preset, const ShapeValues& overrides = {});

/// make_profile then revolve.
Mesh generate_shape(std::string_view preset, const ShapeValues& overrides = {}, const Resolution& resolution = {});

}  // namespace capsule::geometry
