// The lattice (generator/lattice.h) on the wire: JSON and the compact little-endian binary of
// proto/spec/lattice.md, which pins every byte (golden vector: tests/data/lattice/).
#pragma once

#include <string>
#include <string_view>

#include "planet/generator/lattice.h"
#include "planet/generator/planet.h"
#include "planet/generator/status.h"

namespace planet::proto {

inline constexpr uint32_t kLatticeFormatVersion = 1;
inline constexpr size_t kLatticeHeaderBytes = 40;
// Bytes per vertex in the binary: position (3 f64), height (f64), six u32 neighbour slots.
inline constexpr size_t kLatticeVertexBytes = 56;

// {"format":"planet-lattice","version":1,"seed":…,"roughness":…,"variance":…,"level":L,
//  "vertex_count":N,"positions":[[x,y,z],…],"heights":[…],"neighbors":[[…],…]}: numbers exact
// (shortest round-trip form), each vertex's neighbours 6 or 3 of them in the lattice's order.
std::string EncodeLatticeJson(const generator::Lattice& lattice,
                              const generator::PlanetParams& params);
// The binary of proto/spec/lattice.md: 40 + 56 N bytes.
std::string EncodeLatticeBinary(const generator::Lattice& lattice,
                                const generator::PlanetParams& params);

struct DecodedLattice {
  generator::PlanetParams params;
  generator::Lattice lattice;  // heights and positions; morph heights are not carried (0)
};
// Decodes and validates the binary: magic, version, sizes, neighbour indices in range and the
// unused slots last. invalid_argument otherwise; never reads out of bounds.
generator::StatusOr<DecodedLattice> DecodeLatticeBinary(std::string_view bytes);

}  // namespace planet::proto
