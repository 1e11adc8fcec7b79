// The names of an enum's values, for flags, model-file summaries and JSON
// reports: one table per enum and the two lookups every enum shares, so
// that printing and parsing cannot disagree and every bad name gets the
// same message. CENTRIST_ENUM_NAMES defines an enum's two public functions
// from its table in one place (in the enum's namespace, a .cpp file):
//
//   CENTRIST_ENUM_NAMES(Format, format_from_string, "feature format",
//                       {Format::binary, "binary"}, {Format::csv, "csv"})
//   to_string(Format::csv);                          // "csv"
//   format_from_string("xml");
//   // throws std::invalid_argument("feature format must be binary or csv, not 'xml'")
//
// name_of / value_of do the same for a table of one's own.
// Cost: a linear scan of the table (a handful of entries).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace centrist::core {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

/// The name of `value`, or "unknown" for a value outside the table.
template <class E, std::size_t N>
std::string name_of(const EnumName<E> (&names)[N], E value) {
  for (const EnumName<E>& n : names)
    if (n.value == value) return std::string(n.name);
  return "unknown";
}

/// The value called `name`.
/// @throws std::invalid_argument "<what> must be a, b or c, not '<name>'".
template <class E, std::size_t N>
E value_of(const EnumName<E> (&names)[N], std::string_view name, std::string_view what) {
  for (const EnumName<E>& n : names)
    if (n.name == name) return n.value;
  std::string accepted;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) accepted += i + 1 == N ? " or " : ", ";
    accepted += names[i].name;
  }
  throw std::invalid_argument(std::string(what) + " must be " + accepted + ", not '" + std::string(name) + "'");
}

}  // namespace centrist::core

/// Defines `std::string to_string(Enum)` and `Enum from_string(std::string_view)`
/// (under the name given) from the entries {Enum::value, "name"}, ...; `what`
/// names the setting in the error message of value_of. A macro because the
/// two functions must be ordinary functions of the enum's namespace (found
/// by argument-dependent lookup, declared in its header) around one table.
#define CENTRIST_ENUM_NAMES(Enum, from_string, what, ...)                              \
  namespace {                                                                         \
  constexpr ::centrist::core::EnumName<Enum> kNamesOf##from_string[] = {__VA_ARGS__}; \
  }                                                                                   \
  std::string to_string(Enum value) { return ::centrist::core::name_of(kNamesOf##from_string, value); } \
  Enum from_string(std::string_view name) {                                           \
    return ::centrist::core::value_of(kNamesOf##from_string, name, what);             \
  }
