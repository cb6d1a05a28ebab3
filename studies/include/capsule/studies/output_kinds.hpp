#pragma once
// The JSON documents of the `capsule` commands that the report (report.hpp) reads, declared
// once: for each, the command that writes it and the keys that command always writes and no
// earlier entry's command does. The report recognises a document by these keys, in this
// order; tests/studies/test_output_kinds.cpp runs every command listed and checks that its
// JSON is recognised as its kind, so a command that renames one of these keys breaks that
// test rather than quietly dropping out of the report.
#include <array>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

namespace capsule::studies {

struct OutputKind {
  std::string_view kind;     ///< the report's name for it (its section)
  std::string_view command;  ///< the command that writes it with --json
  std::string_view key;      ///< a key it always carries
  std::string_view also;     ///< a second key it always carries ("" if one suffices)
};

inline constexpr std::array<OutputKind, 8> kOutputKinds{{
    {"trim", "trim", "trims", ""},  // "trims" is an array
    {"pitch", "pitch", "omega_n_at_max_q_rad_s", ""},
    {"entry", "entry", "t_90_15_min", "max_q_Pa"},
    {"calibrate", "calibrate", "calibrated", "newtonian"},
    {"derivs", "derivs", "Cmq_plus_Cmalphadot_cV", "alpha0_deg"},
    {"tunnel", "tunnel", "test_section", "method"},
    {"deorbit", "deorbit", "phi_opt_deg", "kepler"},
    {"coast", "coast", "rows", "j2_correction"},
}};

/// The kind of a JSON document (kOutputKinds' first match), "other" if none matches.
std::string_view output_kind(const nlohmann::json& j);

}  // namespace capsule::studies
