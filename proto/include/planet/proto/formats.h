// Encoders and decoders of the three wire formats (proto/SPEC.md). Decoders take untrusted bytes:
// truncated, corrupted or hostile input returns an error status, never a crash or an exception.
#pragma once

#include <string>
#include <string_view>

#include "planet/proto/tile.h"

namespace planet::proto {

// glTF 2.0 binary, mesh compressed with KHR_draco_mesh_compression (glb.cc).
inline constexpr uint32_t kGlbFormatVersion = 1;
StatusOr<std::string> EncodeGlb(const Tile& tile);
StatusOr<DecodedTile> DecodeGlb(std::string_view bytes);

// A bare Draco bitstream with the same mesh; the facts travel as Draco metadata too (drc.cc).
inline constexpr uint32_t kDrcFormatVersion = 1;
StatusOr<std::string> EncodeDrc(const Tile& tile);
StatusOr<DecodedTile> DecodeDrc(std::string_view bytes);

// The compact native format: corners plus predicted, quantised heights (fpt.cc). Version 2 is
// version 1 plus the fine-scale schedule's parameters in the header (proto/spec/fpt.md); tiles of
// planets without the schedule are written as version 1, so their bytes have not changed.
inline constexpr uint32_t kFptFormatVersion = 1;
inline constexpr uint32_t kFptDetailFormatVersion = 2;
// The fpt version a tile of this planet is written in: 2 with detail_level > 0, else 1.
inline uint32_t FptFormatVersion(const PlanetParams& params) {
  return params.detail_level > 0 ? kFptDetailFormatVersion : kFptFormatVersion;
}
StatusOr<std::string> EncodeFpt(const Tile& tile);
StatusOr<DecodedTile> DecodeFpt(std::string_view bytes);

// By format; Decode recognises the format from its first bytes ("glTF", "DRACO", "FPT1").
StatusOr<std::string> Encode(const Tile& tile, Format format);
StatusOr<Format> DetectFormat(std::string_view bytes);
StatusOr<DecodedTile> Decode(std::string_view bytes);

}  // namespace planet::proto
