#pragma once
// Errors at the boundary. InputError is what a user's file, flag or value provokes: the
// program reports its message on one line and exits 3. Inside the libraries, our own
// assumptions are checked with assert.
//
// The libraries do not know how a value reached them (a flag, a TOML key, a Python
// argument), so an error about a value names its *field*: the value's name in the case
// layer, lower_snake_case with its unit suffix ("alpha_range_deg", "afterbody",
// "cg_m"). The programs map the field to their own vocabulary: the command line to
// "--alpha-range-deg" (underscores to dashes, see field_as_flag), a TOML reader to
// "[section] key". Errors about a file name the file instead and carry no field.
#include <cctype>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace capsule {

/// Invalid user input: a bad or unreadable file, an impossible value. The message names
/// the file or quantity and what is wrong with it.
class InputError : public std::runtime_error {
 public:
  /// A message that names its file or value itself.
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
  /// A value's error: what() is "field: message" until a program re-labels it.
  InputError(std::string_view field, const std::string& message)
      : std::runtime_error(std::string(field) + ": " + message), field_(field), message_(message) {}

  /// The case-layer field the error is about; empty for an error that names a file.
  const std::string& field() const noexcept { return field_; }
  /// The message without the field's name.
  const std::string& message() const noexcept { return message_.empty() ? whole_ : message_; }

  /// The same error under another label (a flag, a TOML key): "label: message".
  InputError relabelled(std::string_view label) const {
    InputError e{std::string(label) + ": " + message()};
    e.field_ = field_;
    e.message_ = message();
    return e;
  }

 private:
  std::string field_;
  std::string message_;
  std::string whole_ = what();
};

/// A number as a message shows it: the shortest text that reads back as the same double
/// ("5e-324", "1e+308", "0.1"), never a fixed six decimals ("0.000000") or 309 digits.
inline std::string number_text(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

/// A number to six significant digits ("%.6g": "123.457", "1e-06"), for values computed on the
/// way (an altitude reached, a sample count) and for the texts that carry a model's parameters.
inline std::string rounded_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

/// The number a text spells (the whole text; C's strtod syntax, "inf" and "nan" included), or
/// nullopt. A value too small for a double reads as the nearest one (1e-308 is 1e-308, 1e-400
/// is 0), one too large as +-inf: the callers' own checks (finite, positive) then name it.
inline std::optional<double> number_from_text(std::string_view text) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return std::nullopt;
  const std::string s(text);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return std::nullopt;
  return v;  // ERANGE only says it under- or overflowed: v is then the nearest double or +-inf
}

/// The command-line spelling of a field: "--" and the field with '_' as '-'
/// ("alpha_range_deg" -> "--alpha-range-deg").
inline std::string field_as_flag(std::string_view field) {
  std::string flag = "--";
  for (char c : field) flag += c == '_' ? '-' : c;
  return flag;
}

}  // namespace capsule
