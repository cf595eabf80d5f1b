// A planet: the seed and parameters that key it, and the per-level displacement ranges derived
// from them. Everything generated from a Planet is a pure function of (seed, roughness, variance,
// detail_level, detail_roughness) and the node path; see docs/generation.md.
#pragma once

#include <array>
#include <cstdint>

#include "planet/generator/path.h"
#include "planet/generator/status.h"

namespace planet::generator {

// The paper's Fig. 9 planet: roughness 0.65, elevation variance 0.1 (seed 0 is ours).
struct PlanetParams {
  uint64_t seed = 0;
  double roughness = 0.65;  // R: the displacement range shrinks by R per level, 0 < R <= 1
  double variance = 0.1;    // V: the displacement range of the root, 0 < V <= 1
  // The fine-scale schedule (docs/generation.md §5): from level detail_level on the range shrinks
  // by detail_roughness R_f per level instead of R. 0 = off (the paper's planet), 1..30.
  int detail_level = 0;
  // R_f, 0 < R_f <= 1. Only meaningful when detail_level > 0; then it is part of the planet's
  // identity. With detail_level = 0 it must be left at its default (kDefaultDetailRoughness).
  double detail_roughness = 0.4;
};

// The default R_f, used when a planet names detail_level but no detail_roughness.
inline constexpr double kDefaultDetailRoughness = 0.4;

class Planet {
 public:
  // Validates the parameters (paper Algorithm 1, "Ensure: 0 < R <= 1 and 0 < V <= 1"; NaN and
  // infinities are rejected; 0 <= detail_level <= 30, 0 < detail_roughness <= 1, and
  // detail_roughness at its default when detail_level is 0, so that one planet has one key) and
  // precomputes the displacement ranges.
  static StatusOr<Planet> Create(const PlanetParams& params);

  const PlanetParams& params() const { return params_; }

  // Δh of a node at `level`: V at the root, times R per level up to detail_level (all levels when
  // it is 0) and times R_f per level after it, rounded after every product as in the paper's
  // per-node assignment (Algorithm 1). A vertex created by subdividing a node of level
  // k is displaced uniformly within [-Δh(k)/2, Δh(k)/2]. Precondition: 0 <= level <= kMaxLevel.
  double delta_height(int level) const { return delta_height_[level]; }

  // The seed after its own mixing round; the first input of every vertex hash.
  uint64_t seed_key() const { return seed_key_; }

 private:
  Planet() = default;

  PlanetParams params_;
  uint64_t seed_key_ = 0;
  std::array<double, Path::kMaxLevel + 1> delta_height_{};
};

}  // namespace planet::generator
