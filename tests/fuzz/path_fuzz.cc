// Fuzzes Path's text and packed-id forms (generator/path.h): text parses or fails, and a parsed
// path prints as the same text; eight bytes as an id are valid exactly when FromId accepts them,
// and a valid id survives the round trip through text.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "planet/generator/path.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using planet::generator::Path;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto path = Path::FromString(text);
  if (path.ok() && path->ToString() != text) std::abort();
  if (size >= sizeof(uint64_t)) {
    uint64_t id;
    std::memcpy(&id, data, sizeof id);
    const auto from_id = Path::FromId(id);
    if (from_id.ok() != Path::IsValidId(id)) std::abort();
    if (from_id.ok()) {
      const auto back = Path::FromString(from_id->ToString());
      if (!back.ok() || back->id() != id) std::abort();
    }
  }
  return 0;
}
