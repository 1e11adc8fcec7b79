#include "core/text_format.hpp"

#include <cstdio>

namespace centrist::core {

std::string format_percent(double fraction, int decimals) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f%%", decimals, 100.0 * fraction);
  return text;
}

}  // namespace centrist::core
