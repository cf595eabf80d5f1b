// Strict parsing of numbers in text (command-line options, URLs), and exact formatting of
// doubles for JSON and canonical URLs.
//
// CLI11's own conversions accept "010" as octal and "-1" as 2^64 - 1 for unsigned options; the
// tool parses option text itself so that only plain decimal numbers are accepted, and its error
// messages never repeat the (possibly huge) input.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "planet/generator/status.h"

namespace planet::proto {

// A decimal integer in [0, 2^64 - 1], digits only.
generator::StatusOr<uint64_t> ParseUint64(std::string_view text, std::string_view name);
// A decimal integer (optional leading '-') that fits in an int.
generator::StatusOr<int> ParseInt(std::string_view text, std::string_view name);
// A decimal floating-point number ("0.65", "1e-3", "-2"); no hex, no leading '+'. NaN and
// infinities parse and are left to the range checks.
generator::StatusOr<double> ParseDouble(std::string_view text, std::string_view name);

// Three decimal numbers separated by commas, "x,y,z" (a direction or a point), each as
// ParseDouble takes it.
generator::StatusOr<std::array<double, 3>> ParseTriple(std::string_view text,
                                                       std::string_view name);

// Appends the shortest decimal text that reads back as exactly `value` (std::to_chars), always
// with a '.' or an exponent so that JSON readers keep it a floating-point number (and -0.0 keeps
// its sign). Non-finite values become null, as JSON has no spelling for them.
void AppendJsonDouble(std::string& out, double value);
void AppendJsonUint(std::string& out, uint64_t value);

// At most `max_chars` of `text` on one line: newlines become spaces and a long text is cut with
// "...". For error messages that quote user input.
std::string OneLine(std::string_view text, size_t max_chars = 200);

}  // namespace planet::proto
