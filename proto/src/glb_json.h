// The JSON chunk of a glb tile (proto/spec/glb.md): building it, and reading untrusted JSON back
// to what DecodeGlb needs. Internal to planet_proto; nlohmann/json stays inside glb_json.cc.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "draco_mesh.h"
#include "planet/proto/tile.h"

namespace planet::proto::glb {

// The JSON text (unpadded) of a tile whose Draco bitstream is `encoded`.
StatusOr<std::string> BuildJson(const TileFacts& facts, const draco_mesh::Encoded& encoded);

// What a glb's JSON says about its one primitive.
struct Document {
  TileFacts facts;
  double height_offset = 0;
  std::array<double, 3> translation{};  // the node's; equal to facts.center
  draco_mesh::AttributeIds ids;         // from the extension's attribute map
  uint64_t draco_offset = 0;            // the Draco bytes within the BIN chunk
  uint64_t draco_length = 0;
  uint64_t vertex_count = 0;  // accessor counts
  uint64_t index_count = 0;
};

// Parses and validates the JSON chunk; `bin_length` is the BIN chunk's length (0 if none).
StatusOr<Document> ParseJson(std::string_view json, uint64_t bin_length);

}  // namespace planet::proto::glb
