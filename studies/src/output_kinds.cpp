#include "capsule/studies/output_kinds.hpp"

#include <string>

#include <nlohmann/json.hpp>

namespace capsule::studies {

std::string_view output_kind(const nlohmann::json& j) {
  if (!j.is_object()) return "other";
  for (const OutputKind& k : kOutputKinds) {
    const auto it = j.find(std::string(k.key));
    if (it == j.end()) continue;
    if (k.kind == "trim" && !it->is_array()) continue;
    if (!k.also.empty() && !j.contains(std::string(k.also))) continue;
    return k.kind;
  }
  return "other";
}

}  // namespace capsule::studies
