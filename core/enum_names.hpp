// Two-way lookup between an enum and the names a user types in YAML.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace hst {

template <typename Enum, std::size_t Size>
using EnumNames = std::array<std::pair<Enum, std::string_view>, Size>;

template <typename Enum, std::size_t Size>
std::optional<Enum> enum_from_name(const EnumNames<Enum, Size>& names, std::string_view name) {
  for (const auto& [value, text] : names) {
    if (text == name) return value;
  }
  return std::nullopt;
}

template <typename Enum, std::size_t Size>
std::string_view enum_name(const EnumNames<Enum, Size>& names, Enum value) {
  for (const auto& [v, text] : names) {
    if (v == value) return text;
  }
  return "unknown";
}

// "a, b or c": the accepted names, for error messages.
template <typename Enum, std::size_t Size>
std::string enum_choices(const EnumNames<Enum, Size>& names) {
  std::string out;
  for (std::size_t i = 0; i < Size; ++i) {
    if (i > 0) out += (i + 1 == Size) ? " or " : ", ";
    out += names[i].second;
  }
  return out;
}

}  // namespace hst
