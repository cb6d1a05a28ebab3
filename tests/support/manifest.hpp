#pragma once
// A job folder's manifest.json as another build would have written it (studies/job.hpp): the
// tests' way to show that a resume or a merge refuses the chunks of a program built from other
// sources, without building one.
#include <cstdint>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

namespace capsule::test {

/// The manifest's spec hash: FNV-1a 64 over the spec's JSON text with the program's offset basis,
/// 1469598103934665603 (common/fingerprint.hpp, used by studies/src/job.cpp), which is the published 14695981039346656037 without
/// its last digit. Callers check first that it reproduces the hash of a manifest the program wrote.
inline std::string fnv1a64(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

/// `manifest` with another source identity in its spec and the spec hashed again, as a build of
/// other sources would write it.
inline nlohmann::json as_another_build(nlohmann::json manifest) {
  const std::string id = manifest["spec"]["source_identity"].get<std::string>();
  manifest["spec"]["source_identity"] = id == "000000000000" ? "111111111111" : "000000000000";
  manifest["spec_hash"] = fnv1a64(manifest["spec"].dump());
  return manifest;
}

}  // namespace capsule::test
