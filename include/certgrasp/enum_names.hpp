#pragma once
/// @file
/// The names of the library's enumerations, one table per enumeration, and the generic
/// to_string / parse_enum built from it (the spelling used in JSON results, settings and
/// messages).
///
/// An enumeration E is named by specialising EnumNames<E> next to its declaration:
///
///   template <> struct EnumNames<Arithmetic> {
///     static constexpr std::string_view field = "arith";   // the field of parse errors
///     static constexpr std::array<EnumName<Arithmetic>, 3> names{{
///         {Arithmetic::exact, "exact"}, {Arithmetic::filtered, "filtered"},
///         {Arithmetic::floating, "float"}}};
///   };
///
/// A specialisation may also give `static constexpr std::string_view expected`, the reason of
/// parse errors; the default is "expected 'a', 'b' or 'c'" from the names in table order.

#include <array>
#include <concepts>
#include <cstddef>
#include <string>
#include <string_view>
#include <type_traits>

#include "certgrasp/errors.hpp"

namespace certgrasp {

/// One entry of a name table.
template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

/// The name table of enumeration E (specialised per enumeration; see the file comment).
template <class E>
struct EnumNames;

/// An enumeration with a name table.
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires {
  { EnumNames<E>::names.size() } -> std::convertible_to<std::size_t>;
  { EnumNames<E>::field } -> std::convertible_to<std::string_view>;
};

/// The name of `value` in its table ("?" for a value outside the enumeration). Never throws
/// except std::bad_alloc.
template <NamedEnum E>
std::string to_string(E value) {
  for (const auto& entry : EnumNames<E>::names)
    if (entry.value == value) return std::string(entry.name);
  return "?";
}

/// The reason of a parse error of E: "expected 'a', 'b' or 'c'" (or the table's own `expected`).
template <NamedEnum E>
std::string enum_expected() {
  if constexpr (requires { EnumNames<E>::expected; }) {
    return std::string(EnumNames<E>::expected);
  } else {
    constexpr auto& names = EnumNames<E>::names;
    std::string s = "expected ";
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (i > 0) s += i + 1 == names.size() ? " or " : ", ";
      s += '\'';
      s += names[i].name;
      s += '\'';
    }
    return s;
  }
}

/// The value named `text` (exact, case-sensitive match). Throws InputError(field, text,
/// enum_expected<E>()) when no name matches; `field` defaults to the table's field.
template <NamedEnum E>
E parse_enum(std::string_view text, std::string_view field = EnumNames<E>::field) {
  for (const auto& entry : EnumNames<E>::names)
    if (entry.name == text) return entry.value;
  throw InputError(std::string(field), std::string(text), enum_expected<E>());
}

}  // namespace certgrasp
