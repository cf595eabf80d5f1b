// The mesh that glb and drc share (proto/spec/drc.md): a Tile as a draco::Mesh with fixed
// attribute unique ids and per-tile quantisation, its encoding, and the validated decoding of
// untrusted Draco bytes back to a DecodedTile. Internal to planet_proto.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "draco/mesh/mesh.h"
#include "planet/proto/tile.h"

namespace planet::proto::draco_mesh {

// Attribute unique ids in the Draco bitstream (frozen by the format version).
inline constexpr uint32_t kPositionId = 0;     // POSITION float32 x3, relative to facts.center
inline constexpr uint32_t kNormalId = 1;       // NORMAL float32 x3, unit
inline constexpr uint32_t kColorId = 2;        // COLOR uint8 x3 (normalised), linear RGB
inline constexpr uint32_t kHeightId = 3;       // GENERIC float32 x1, height - height offset
inline constexpr uint32_t kMorphHeightId = 4;  // GENERIC float32 x1, morph height - height offset
inline constexpr uint32_t kIndexId = 5;        // GENERIC float32 x1, the canonical vertex index

// Octahedral normal quantisation: the same for every tile, so that a vertex shared by two tiles
// (same float32 normal in) decodes to the same normal from either.
inline constexpr int kNormalBits = 12;

// Positions and heights are snapped to the global grid of facts.position_step (a power of two)
// and stored in float32 relative to grid points near the tile: the tile centre snapped to the
// grid, and the tile's lowest height snapped to the grid. Relative grid values are exact in
// float32, and Draco's explicit quantisation on the same grid is then lossless, so a decoder gets
// every coordinate and height as an exact multiple of the step: bit-identical for a vertex that
// two tiles share (no cracks), and within sqrt(3)/2 steps of the generated position.
inline double Snap(double value, double step) { return std::round(value / step) * step; }
inline std::array<double, 3> PositionOrigin(const TileFacts& facts) {
  return {Snap(facts.center[0], facts.position_step), Snap(facts.center[1], facts.position_step),
          Snap(facts.center[2], facts.position_step)};
}
inline double HeightOffset(const TileFacts& facts) {
  return Snap(facts.min_height, facts.position_step);
}

// Encoder settings, chosen by measurement (drc.md, "Encoder settings"): Draco speed 6 with the
// geometric normal prediction that Draco itself enables only below speed 4. That prediction is
// worth 18 % of the bytes; speeds 0-4 save another 5 % for 1.6x the encoding time.
struct Settings {
  int encoding_speed = 6;  // Draco's 0 (best compression) .. 10 (fastest)
  int decoding_speed = 6;  // Draco uses the faster of the two
  int normal_bits = kNormalBits;
  int normal_prediction = 6;  // draco::MESH_PREDICTION_GEOMETRIC_NORMAL; -1: Draco's choice
};

// The draco::Mesh of a tile, in the tile's vertex and triangle order, and the quantisation of
// its grid-snapped attributes: the lowest and highest grid values per component and the bits
// that cover the largest span in steps.
struct Quantisation {
  int bits = 1;
  std::array<float, 3> min{}, max{};
  float range = 0;  // (2^bits - 1) steps: Draco's step is then exactly the position step
  int widest_axis = 0;
};
struct TileMesh {
  std::unique_ptr<draco::Mesh> mesh;
  Quantisation position, height, morph_height, index;
};
StatusOr<TileMesh> BuildMesh(const Tile& tile);

struct Encoded {
  std::string bytes;
  uint32_t num_points = 0;
  uint32_t num_faces = 0;
  // The bounds of the relative positions, exactly as a decoder sees them (glTF accessor min/max).
  std::array<float, 3> position_min{}, position_max{};
};
// Encodes the mesh (with whatever metadata has been attached to it).
StatusOr<Encoded> EncodeMesh(const TileMesh& tile_mesh, const Settings& settings = Settings());

// Decodes untrusted bytes to a Draco triangle mesh. Only Draco's own checks have run: the
// result must go through ToDecodedTile before any attribute value is read.
StatusOr<std::unique_ptr<draco::Mesh>> DecodeMesh(std::string_view bytes);

// Which unique id holds which attribute.
struct AttributeIds {
  int64_t position = kPositionId;
  int64_t normal = kNormalId;
  int64_t color = kColorId;
  int64_t height = kHeightId;
  int64_t morph_height = kMorphHeightId;
  int64_t index = kIndexId;
};

// Validates a decoded mesh (attribute presence, types, counts, index ranges, finite values, the
// canonical indices a permutation) and converts it: vertices back in the canonical order of
// SPEC.md, positions plus `origin`, heights plus `height_offset`. Triangles keep Draco's order,
// except that those touching a vertex at or after `skirt_vertex_begin` go last. facts are left
// default.
StatusOr<DecodedTile> ToDecodedTile(const draco::Mesh& mesh, const AttributeIds& ids,
                                    const std::array<double, 3>& origin, double height_offset,
                                    uint32_t skirt_vertex_begin);

// The first skirt vertex of the tile the facts describe (its vertex count without skirts).
uint32_t SkirtVertexBegin(const TileFacts& facts);

// Checks decoded facts (from glb extras or drc metadata) for sense: a valid planet and subtree,
// finite numbers, a positive position step.
Status CheckFacts(const TileFacts& facts);

// Checks that a decoded tile has the vertex and triangle counts its facts promise.
Status CheckCounts(const DecodedTile& tile);

// The glTF / metadata names of the attributes, by unique id ("" for an unknown id).
const char* AttributeName(uint32_t unique_id);

}  // namespace planet::proto::draco_mesh
