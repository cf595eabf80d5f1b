// Elevation colours in the manner of the paper's Fig. 9: simple thresholds on the height
// relative to the sea level, scaled by the planet's own depth and height ranges so that any
// seed, roughness and variance gets all the bands.
#pragma once

#include <algorithm>
#include <cstdint>

namespace planet::proto {

struct Rgb {
  double r = 0, g = 0, b = 0;  // 0..1, sRGB, before shading
};

inline Rgb Mix(Rgb x, Rgb y, double t) {
  return {x.r + (y.r - x.r) * t, x.g + (y.g - x.g) * t, x.b + (y.b - x.b) * t};
}

struct Elevation {
  double min_height = 0;
  double sea_level = 0;
  double max_height = 0;
};

// The bands. Depth is a fraction of (sea level - min height), elevation a fraction of
// (max height - sea level).
inline constexpr double kShallowDepth = 0.06;  // shallow water: continental shelves
inline constexpr double kDeepDepth = 0.45;     // and the darkest blue from here down
inline constexpr double kBeachTop = 0.025;
inline constexpr double kLowlandTop = 0.28;
inline constexpr double kHighlandTop = 0.52;
inline constexpr double kRockTop = 0.74;  // above this: snow, the highest peaks only

inline constexpr Rgb kDeepWater{0.03, 0.10, 0.36};
inline constexpr Rgb kMidWater{0.07, 0.22, 0.55};
inline constexpr Rgb kShallowWater{0.20, 0.45, 0.72};
inline constexpr Rgb kBeach{0.86, 0.80, 0.58};
inline constexpr Rgb kLowland{0.25, 0.55, 0.20};
inline constexpr Rgb kLowlandHigh{0.33, 0.52, 0.20};
inline constexpr Rgb kHighland{0.45, 0.48, 0.24};
inline constexpr Rgb kHighlandHigh{0.50, 0.42, 0.25};
inline constexpr Rgb kRock{0.48, 0.40, 0.33};
inline constexpr Rgb kRockHigh{0.56, 0.52, 0.49};
inline constexpr Rgb kSnow{0.96, 0.97, 1.00};

inline bool IsWater(double height, const Elevation& e) { return height < e.sea_level; }

// The surface colour at `height`. Within a band the colour shades gently from its low to its
// high end so that the bands read as terrain rather than flat posterised steps.
inline Rgb ElevationColour(double height, const Elevation& e) {
  if (IsWater(height, e)) {
    const double range = std::max(e.sea_level - e.min_height, 1e-12);
    const double depth = (e.sea_level - height) / range;
    if (depth < kShallowDepth) return Mix(kShallowWater, kMidWater, depth / kShallowDepth);
    return Mix(kMidWater, kDeepWater,
               std::min(1.0, (depth - kShallowDepth) / (kDeepDepth - kShallowDepth)));
  }
  const double range = std::max(e.max_height - e.sea_level, 1e-12);
  const double t = (height - e.sea_level) / range;
  if (t < kBeachTop) return kBeach;
  if (t < kLowlandTop)
    return Mix(kLowland, kLowlandHigh, (t - kBeachTop) / (kLowlandTop - kBeachTop));
  if (t < kHighlandTop) {
    return Mix(kHighland, kHighlandHigh, (t - kLowlandTop) / (kHighlandTop - kLowlandTop));
  }
  if (t < kRockTop) return Mix(kRock, kRockHigh, (t - kHighlandTop) / (kRockTop - kHighlandTop));
  return kSnow;
}

inline uint8_t ToByte(double v) {
  return static_cast<uint8_t>(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5);
}

}  // namespace planet::proto
