// Camera flights for the demo and the benchmark: timed camera positions (and optional view
// directions), interpolated linearly.
//
// Text format (`planet-client fly --camera-path FILE`): one key per line,
//
//     # t  x  y  z  [fx fy fz]
//     0    0  0  3
//     10   0  0.5  1.2   0 -0.4 -1
//
// t in seconds (increasing), the position in the planet frame (planet radius 1, outside the
// planet), the optional view direction; without it the camera looks at the planet's centre.
// Blank lines and `#` comments are ignored.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "planet/generator/planet.h"
#include "planet/generator/status.h"
#include "planet/proto/lod.h"

namespace planet::client {

struct CameraKey {
  double t = 0;
  std::array<double, 3> position{0, 0, 3};
  std::array<double, 3> forward{0, 0, 0};  // zero: towards the planet's centre
};

class FlightPath {
 public:
  // The built-in flight: a quarter orbit on a tilted great circle while descending from 3 planet
  // radii to 1.001 (altitude shrinking exponentially, ground speed in proportion to it, as an
  // aircraft coming in to land), looking straight down at first and tilting towards the
  // direction of flight, 70° from the nadir at the end. Precondition: seconds > 0.
  static FlightPath DefaultOrbit(double seconds = 30);
  // Parses the text format above. Errors: invalid_argument naming the line.
  static generator::StatusOr<FlightPath> Parse(std::string_view text);
  // Parse of a file's contents; not_found if it cannot be read.
  static generator::StatusOr<FlightPath> Load(const std::string& file);

  // The camera at time t (clamped to the flight), with `lens`'s fov, viewport and aspect.
  proto::Camera At(double t, const proto::Camera& lens = proto::Camera()) const;
  double duration() const { return keys_.back().t; }
  const std::vector<CameraKey>& keys() const { return keys_; }

 private:
  explicit FlightPath(std::vector<CameraKey> keys) : keys_(std::move(keys)) {}
  std::vector<CameraKey> keys_;  // at least one, increasing t
};

}  // namespace planet::client
