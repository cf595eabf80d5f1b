// The quantized-mesh-1.0 layout (Cesium's terrain format), used only as the industry reference in
// the format benchmarks: the same vertices and triangles, u/v in the tile's longitude/latitude
// rectangle and heights each quantised to 15 bits, zig-zag delta coded, indices high-water-mark
// coded, the four edge lists, then gzip. It is written here to count its bytes, not to be served.
#pragma once

#include <string>

#include "planet/proto/tile.h"

namespace planet::bench {

// The uncompressed quantized-mesh bytes of the tile (skirts excluded).
std::string EncodeQuantizedMesh(const proto::Tile& tile);

// gzip (zlib, level 6 as web servers default to).
std::string Gzip(const std::string& bytes);

}  // namespace planet::bench
