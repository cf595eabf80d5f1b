// `planet slopes`: slope statistics of leaf triangles by leaf level, sampled area-uniformly over
// the whole planet, to see whether deep levels still look like terrain (docs/generation.md §5).
#pragma once

#include <cstdint>
#include <vector>

#include "planet/generator/planet.h"
#include "planet/generator/status.h"

namespace planet::tools {

struct SlopeOptions {
  generator::PlanetParams planet;
  int first_level = 8;  // leaf levels first..last, 1 <= first <= last <= 30
  int last_level = 30;
  int samples = 200;  // sample nodes per level, 1..100000
};

// The leaf levels of a "--levels" argument: "A-B" or a single "A". Errors for anything else.
generator::Status ParseLevelRange(const std::string& text, int& first, int& last);

struct LevelSlopes {
  int level = 0;
  double median_deg = 0, p90_deg = 0, p99_deg = 0;
  double mean_edge = 0;             // mean edge length of the sampled leaves (planet radii)
  double displacement_to_edge = 0;  // Δh(level) / mean_edge
};

// For each leaf level L: `samples` directions uniform on the sphere; for each, the node of level
// max(1, L - 4) under it and its subtree's leaves at level L (up to 256). A leaf's slope is the
// angle between its normal (a, b, c counter-clockwise from outside) and the local vertical (the
// direction of its centroid), 0..180°. Each leaf weighs its area projected on the local horizontal
// over the sample's total, so the statistics are area-uniform over the planet, land and sea alike.
// Deterministic: the directions come from a fixed counter-based sequence.
// Precondition: the options are valid (RunSlopes checks them).
std::vector<LevelSlopes> MeasureSlopes(const generator::Planet& planet,
                                       const SlopeOptions& options);

// Validates the options, measures and prints {"levels":[...]} as JSON; returns the exit code.
int RunSlopes(const SlopeOptions& options);

}  // namespace planet::tools
