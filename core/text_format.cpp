#include "core/text_format.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace centrist::core {

std::string format_percent(double fraction, int decimals) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f%%", decimals, 100.0 * fraction);
  return text;
}

std::optional<double> parse_number(std::string_view text) {
  const std::string whole(text);
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(whole, &used);
  } catch (const std::exception&) {  // invalid_argument, out_of_range
    return std::nullopt;
  }
  if (used == 0 || used != whole.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace centrist::core
