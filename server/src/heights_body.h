// The body of POST heights, {"level":L,"dirs":[[x,y,z],...]}, read by a SAX handler straight
// into a vector of directions (no JSON document is built: for 10,000 directions the document
// cost as much as the queries). The answers are those of parsing the document and checking it.
#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

#include "planet/generator/status.h"
#include "planet/generator/surface.h"

namespace planet::server {

struct HeightsBody {
  // invalid_argument or out_of_range for the body as a whole, in this order of checks: not
  // JSON; not an object with "level" and "dirs"; level not an integer; level not in
  // 1..Path::kMaxLevel; dirs not an array. (Of repeated keys the last counts, as in a document.)
  generator::Status status;
  bool too_many = false;  // status is ok but dirs has more than `max_directions` entries (413)
  int level = 0;
  std::vector<generator::Vec3d> dirs;  // the entries before the first malformed one
  size_t malformed = kNone;            // the index of the first entry that is not [x,y,z]
  static constexpr size_t kNone = static_cast<size_t>(-1);
};

// Parses and checks a POST heights body. Numbers may be integers or floats; a number too large
// for a double is a syntax error (as for the document parser). Never throws.
HeightsBody ParseHeightsBody(std::string_view body, size_t max_directions);

}  // namespace planet::server
