// glb: the binary glTF 2.0 container around a KHR_draco_mesh_compression primitive
// (proto/spec/glb.md). The JSON chunk is built and read in glb_json.cc.
#include <cstdint>
#include <string>

#include "draco_mesh.h"
#include "glb_json.h"
#include "planet/proto/formats.h"

namespace planet::proto {
namespace {

constexpr uint32_t kMagic = 0x46546C67;      // "glTF"
constexpr uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
constexpr uint32_t kBinChunk = 0x004E4942;   // "BIN\0"
constexpr size_t kHeaderBytes = 12, kChunkHeaderBytes = 8;
// Our JSON is ~3 kB; a much larger chunk is not a tile (and would only cost parse time).
constexpr uint32_t kMaxJsonBytes = 1u << 20;

void PutU32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

uint32_t GetU32(std::string_view bytes, size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= uint32_t{static_cast<uint8_t>(bytes[at + i])} << (8 * i);
  return v;
}

size_t Padded(size_t n) { return (n + 3) & ~size_t{3}; }

Status Bad(const char* what) {
  return Status::InvalidArgument(std::string("invalid glb tile: ") + what);
}

}  // namespace

StatusOr<std::string> EncodeGlb(const Tile& tile) {
  auto mesh = draco_mesh::BuildMesh(tile);
  if (!mesh.ok()) return mesh.status();
  auto encoded = draco_mesh::EncodeMesh(*mesh);
  if (!encoded.ok()) return encoded.status();
  auto json = glb::BuildJson(tile.facts, *encoded);
  if (!json.ok()) return json.status();
  // Chunks are 4-byte aligned: the JSON padded with spaces, the binary with zeros.
  json->resize(Padded(json->size()), ' ');
  const std::string& draco = encoded->bytes;
  const size_t bin = Padded(draco.size());
  const size_t total = kHeaderBytes + 2 * kChunkHeaderBytes + json->size() + bin;
  if (total > UINT32_MAX) return Status::OutOfRange("tile too large for a glb");
  std::string out;
  out.reserve(total);
  PutU32(out, kMagic);
  PutU32(out, 2);
  PutU32(out, static_cast<uint32_t>(total));
  PutU32(out, static_cast<uint32_t>(json->size()));
  PutU32(out, kJsonChunk);
  out += *json;
  PutU32(out, static_cast<uint32_t>(bin));
  PutU32(out, kBinChunk);
  out += draco;
  out.resize(total, '\0');
  return out;
}

StatusOr<DecodedTile> DecodeGlb(std::string_view bytes) {
  if (bytes.size() < kHeaderBytes + kChunkHeaderBytes) return Bad("shorter than its header");
  if (GetU32(bytes, 0) != kMagic) return Bad("no glTF magic");
  if (GetU32(bytes, 4) != 2) return Bad("not glTF binary version 2");
  if (GetU32(bytes, 8) != bytes.size()) return Bad("length field differs from the data size");
  // Chunks: JSON first, then BIN (if any) and ignored unknown chunks, each within the data.
  std::string_view json, bin;
  bool has_bin = false;
  for (size_t at = kHeaderBytes, index = 0; at < bytes.size(); ++index) {
    if (bytes.size() - at < kChunkHeaderBytes) return Bad("truncated chunk header");
    const uint32_t length = GetU32(bytes, at), type = GetU32(bytes, at + 4);
    at += kChunkHeaderBytes;
    if (length > bytes.size() - at || length % 4 != 0) return Bad("chunk outside the data");
    const std::string_view data = bytes.substr(at, length);
    at += length;
    if (index == 0) {
      if (type != kJsonChunk) return Bad("the first chunk is not JSON");
      if (length > kMaxJsonBytes) return Bad("JSON chunk too large for a tile");
      json = data;
    } else if (type == kBinChunk) {
      if (has_bin || index != 1) return Bad("misplaced BIN chunk");
      bin = data;
      has_bin = true;
    } else if (type == kJsonChunk) {
      return Bad("a second JSON chunk");
    }
  }
  auto doc = glb::ParseJson(json, bin.size());
  if (!doc.ok()) return doc.status();
  auto mesh = draco_mesh::DecodeMesh(bin.substr(doc->draco_offset, doc->draco_length));
  if (!mesh.ok()) return mesh.status();
  const TileFacts& facts = doc->facts;
  auto tile =
      draco_mesh::ToDecodedTile(**mesh, doc->ids, doc->translation, doc->height_offset,
                                facts.skirts ? draco_mesh::SkirtVertexBegin(facts) : UINT32_MAX);
  if (!tile.ok()) return tile.status();
  tile->facts = doc->facts;
  if ((*mesh)->num_points() != doc->vertex_count ||
      uint64_t{(*mesh)->num_faces()} * 3 != doc->index_count) {
    return Bad("accessor counts differ from the Draco mesh");
  }
  const Status counts = draco_mesh::CheckCounts(*tile);
  if (!counts.ok()) return counts;
  return tile;
}

}  // namespace planet::proto
