// Numbers as the messages and reports of every command print them.
//
//   format_percent(0.8287)      // "82.9%"
//   format_percent(0.8287, 2)   // "82.87%"
//   parse_number("1e-3")        // 0.001; parse_number("2x"): nullopt
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace centrist::core {

/// 100 * fraction with `decimals` digits after the point and a "%" sign.
std::string format_percent(double fraction, int decimals = 1);

/// The finite number that is the whole of `text` ("0.5", "1e-3"), or
/// nullopt (empty, trailing characters, out of range, inf or nan).
std::optional<double> parse_number(std::string_view text);

}  // namespace centrist::core
