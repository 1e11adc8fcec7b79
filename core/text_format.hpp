// Numbers as the messages and reports of every command print them.
//
//   format_percent(0.8287)      // "82.9%"
//   format_percent(0.8287, 2)   // "82.87%"
#pragma once

#include <string>

namespace centrist::core {

/// 100 * fraction with `decimals` digits after the point and a "%" sign.
std::string format_percent(double fraction, int decimals = 1);

}  // namespace centrist::core
