// Fuzzes every tile decoder (formats.h: glb, drc and fpt, recognised by their first bytes) and
// the stream's binary frame header (stream.h): hostile bytes decode or fail with a status, never
// crash, read out of bounds or allocate without bound. Seeded from tests/data/{glb,drc,fpt}.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "planet/proto/formats.h"
#include "planet/proto/stream.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  (void)planet::proto::Decode(bytes);
  (void)planet::proto::DecodeStreamTileHeader(bytes);
  return 0;
}
