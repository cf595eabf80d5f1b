// The JSON form of a subtree, written fast: depth 8 is 33k vertices, the whole planet at depth 12
// 8.4 M, so numbers are formatted with std::to_chars into a buffer that is flushed in chunks
// rather than built as a JSON document in memory.
//
//   {"path": "CC", "depth": 3, "level": 5, "seed": 0, "roughness": 0.65, "variance": 0.1,
//    "vertices": [[x, y, z, height], ...],      // subtree.h's lattice order
//    "triangles": [[i, j, k], ...],             // corners (a, b, c), the leaves in quad-tree order
//    "morph_heights": [m, ...]}                 // per vertex, see vertex.h
//
// Every double is printed in its shortest form that parses back to the same bits.
#pragma once

#include <cstdio>

#include "planet/generator/planet.h"
#include "planet/generator/subtree.h"

namespace planet::tools {

// False if writing to `out` failed (e.g. a closed pipe).
bool WriteSubtreeJson(const generator::Subtree& subtree, const generator::PlanetParams& params,
                      std::FILE* out);

}  // namespace planet::tools
