#pragma once
// One table of names per enum, read both ways: each enum's parse and print are this table,
// so a name is written once.

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace activeslam::common {

template <class E, std::size_t N>
using EnumNames = std::array<std::pair<E, const char*>, N>;

template <class E, std::size_t N>
const char* enum_name(const EnumNames<E, N>& names, E value) {
  for (const auto& [v, n] : names)
    if (v == value) return n;
  throw std::logic_error("an enum value without a name");
}

/// "a, b or c", for messages and help texts.
template <class E, std::size_t N>
std::string enum_choices(const EnumNames<E, N>& names) {
  std::string s;
  for (std::size_t i = 0; i < N; ++i) s += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(names[i].second);
  return s;
}

/// Throws std::invalid_argument "unknown <what> 'x' (a, b or c)".
template <class E, std::size_t N>
E parse_enum(const EnumNames<E, N>& names, const std::string& text, const char* what) {
  for (const auto& [v, n] : names)
    if (text == n) return v;
  throw std::invalid_argument(std::string("unknown ") + what + " '" + text + "' (" + enum_choices(names) + ")");
}

}  // namespace activeslam::common
