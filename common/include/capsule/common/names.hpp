#pragma once
// The names of an enumeration's values: one table serves both ways, printing a value and reading a
// name; a value's first name is the one printed, the others are the names it is also read by.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace capsule {

template <class E>
struct Named {
  E value;
  std::string_view name;
};

/// The first name of `value` in `names`; `fallback` for a value without one.
template <class E, std::size_t N>
std::string name_of(E value, const std::array<Named<E>, N>& names, std::string_view fallback) {
  for (const Named<E>& n : names)
    if (n.value == value) return std::string(n.name);
  return std::string(fallback);
}

/// The value `names` names `name` (exactly), if any.
template <class E, std::size_t N>
std::optional<E> value_named(std::string_view name, const std::array<Named<E>, N>& names) {
  for (const Named<E>& n : names)
    if (n.name == name) return n.value;
  return std::nullopt;
}

}  // namespace capsule
