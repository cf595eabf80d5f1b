// Fuzzes the stream's client-message parser (ParseClientMessage, stream_protocol.h): any text
// frame is a message or an error status, never a crash, and a want never holds more tiles than
// its limit.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <variant>

#include "stream_protocol.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace planet::server;
  constexpr size_t kMaxTiles = 64;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto message = ParseClientMessage(text, PlanetKey{}, kMaxTiles);
  if (message.ok()) {
    if (const auto* want = std::get_if<WantMessage>(&*message)) {
      if (want->tiles.size() > kMaxTiles) std::abort();
    }
  }
  return 0;
}
