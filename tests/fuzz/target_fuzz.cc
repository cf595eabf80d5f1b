// Fuzzes the HTTP target parser (ParseTarget, request.h): any bytes parse or fail with a status,
// never crash; and a parsed API target's canonical spelling parses again as itself, canonical and
// to the same route, so that a redirect never loops.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "request.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using planet::server::ParseTarget;
  const std::string_view target(reinterpret_cast<const char*>(data), size);
  const auto parsed = ParseTarget(target);
  if (!parsed.ok() || parsed->canonical.empty()) return 0;  // an error, or a static file
  const auto again = ParseTarget(parsed->canonical);
  if (!again.ok() || !again->is_canonical || again->canonical != parsed->canonical ||
      again->route != parsed->route) {
    std::abort();  // the canonical target is not canonical
  }
  if (parsed->is_canonical && parsed->canonical != target) std::abort();
  return 0;
}
