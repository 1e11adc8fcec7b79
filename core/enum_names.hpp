// The names of an enum's values, for flags, model-file summaries and JSON
// reports: one table per enum and the two lookups every enum shares, so
// that printing and parsing cannot disagree and every bad name gets the
// same message.
//
//   constexpr EnumName<Format> kFormatNames[] = {{Format::binary, "binary"}, {Format::csv, "csv"}};
//   name_of(kFormatNames, Format::csv);              // "csv"
//   value_of(kFormatNames, "xml", "feature format");
//   // throws std::invalid_argument("feature format must be binary or csv, not 'xml'")
//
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
