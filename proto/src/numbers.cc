#include "planet/proto/numbers.h"

#include <charconv>
#include <cmath>
#include <system_error>

namespace planet::proto {
namespace {

using generator::Status;

Status BadNumber(std::string_view name, const char* what) {
  return Status::InvalidArgument(std::string(name) + " must be " + what);
}

}  // namespace

generator::StatusOr<uint64_t> ParseUint64(std::string_view text, std::string_view name) {
  uint64_t value = 0;
  const char* end = text.data() + text.size();
  if (text.empty() || text[0] < '0' || text[0] > '9') {
    return BadNumber(name, "a non-negative decimal integer");
  }
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec == std::errc::result_out_of_range) return BadNumber(name, "at most 18446744073709551615");
  if (ec != std::errc() || ptr != end) return BadNumber(name, "a non-negative decimal integer");
  return value;
}

generator::StatusOr<int> ParseInt(std::string_view text, std::string_view name) {
  int value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec == std::errc::result_out_of_range) return BadNumber(name, "a small integer");
  if (text.empty() || ec != std::errc() || ptr != end) return BadNumber(name, "a decimal integer");
  return value;
}

generator::StatusOr<double> ParseDouble(std::string_view text, std::string_view name) {
  double value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) return BadNumber(name, "a number of moderate size");
  if (text.empty() || ec != std::errc() || ptr != end) return BadNumber(name, "a decimal number");
  return value;
}

generator::StatusOr<std::array<double, 3>> ParseTriple(std::string_view text,
                                                       std::string_view name) {
  std::array<double, 3> out{};
  for (int k = 0; k < 3; ++k) {
    const size_t comma = text.find(',');
    if ((k < 2) != (comma != std::string_view::npos)) {
      return generator::Status::InvalidArgument(std::string(name) + " must be three numbers x,y,z");
    }
    auto value = ParseDouble(text.substr(0, comma), name);
    if (!value.ok()) return value.status();
    out[k] = *value;
    if (k < 2) text.remove_prefix(comma + 1);
  }
  return out;
}

void AppendJsonDouble(std::string& out, double value) {
  if (!std::isfinite(value)) {
    out += "null";
    return;
  }
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  // 32 characters hold any double's shortest form ("-2.2250738585072014e-308" is 24).
  std::string_view text(buffer, static_cast<size_t>(ptr - buffer));
  out += text;
  if (text.find_first_of(".e") == std::string_view::npos) out += ".0";
}

void AppendJsonUint(std::string& out, uint64_t value) {
  char buffer[24];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, ptr);
}

std::string OneLine(std::string_view text, size_t max_chars) {
  std::string out;
  const bool cut = text.size() > max_chars;
  for (char c : text.substr(0, max_chars)) out += (c == '\n' || c == '\r' || c == '\t') ? ' ' : c;
  while (!out.empty() && out.back() == ' ') out.pop_back();
  if (cut) out += "...";
  return out;
}

}  // namespace planet::proto
