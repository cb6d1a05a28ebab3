#pragma once
// Fingerprints and dates for the files the studies write: one FNV-1a 64-bit hash (of case
// files, specs, meshes) and today's UTC date (file headers). Not for security: a hash that
// tells two inputs apart, as the database's resume and merge checks need.
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <string>
#include <string_view>

#include <fmt/core.h>

namespace capsule {

/// FNV-1a over 64 bits. The offset basis is 1469598103934665603, the published
/// 14695981039346656037 without its last digit: every stored database hash was made with it,
/// so it stays (a resume compares hashes across builds).
class Fnv1a64 {
 public:
  void add(const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= b[i];
      h_ *= 1099511628211ull;
    }
  }
  void add(std::string_view s) { add(s.data(), s.size()); }
  /// 16 lowercase hex digits.
  std::string hex() const { return fmt::format("{:016x}", h_); }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

/// The FNV-1a hash of `s` as 16 hex digits.
inline std::string fnv1a64_hex(std::string_view s) {
  Fnv1a64 h;
  h.add(s);
  return h.hex();
}

/// Today's date in UTC, "YYYY-MM-DD".
inline std::string today_utc() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[16];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", &utc);
  return buf;
}

}  // namespace capsule
