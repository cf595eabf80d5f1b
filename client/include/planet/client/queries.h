// Height, ray and lattice queries answered on the client: planet::client links the generator, so
// a game places objects, walks and collides against exactly the surface it draws without a
// network round trip, and gets the bits GET .../height, .../raycast and .../lattice.* serve.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "planet/generator/lattice.h"
#include "planet/generator/planet.h"
#include "planet/generator/status.h"
#include "planet/generator/surface.h"
#include "planet/proto/lod.h"

namespace planet::client {

class LocalQueries {
 public:
  explicit LocalQueries(const generator::Planet& planet) : planet_(planet) {}

  // generator::SurfaceAt: where the ray from the centre along `direction` meets the mesh of
  // `leaf_level` (1..30). Errors for a zero or non-finite direction or the level.
  generator::StatusOr<generator::SurfacePoint> SurfaceAt(const generator::Vec3d& direction,
                                                         int leaf_level) const {
    return generator::SurfaceAt(planet_, direction, leaf_level);
  }
  // generator::SurfaceAtBatch: SurfaceAt for every direction (entry by entry, the same bits and
  // statuses), faster per direction: for placing many objects or sampling a grid.
  std::vector<generator::StatusOr<generator::SurfacePoint>> SurfaceAtBatch(
      std::span<const generator::Vec3d> directions, int leaf_level) const {
    return generator::SurfaceAtBatch(planet_, directions, leaf_level);
  }
  // generator::Raycast: the first hit of origin + t·direction, t <= max_distance, or nullopt.
  generator::StatusOr<std::optional<generator::RayHit>> Raycast(const generator::Vec3d& origin,
                                                                const generator::Vec3d& direction,
                                                                int leaf_level,
                                                                double max_distance) const {
    return generator::Raycast(planet_, origin, direction, leaf_level, max_distance);
  }
  // generator::BuildLattice: the cells of `level` (1..10) and their neighbours.
  generator::StatusOr<generator::Lattice> Lattice(int level) const {
    return generator::BuildLattice(planet_, level);
  }
  const generator::Planet& planet() const { return planet_; }

 private:
  generator::Planet planet_;
};

struct GroundClearance {
  double ground_height = 0;  // the surface's height below the camera
  double altitude = 0;       // the camera's height above it, after lifting
  bool lifted = false;       // the camera was closer than `clearance` and was moved out
};

// Keeps `camera` at least `clearance` (planet radii) above the mesh of `leaf_level` straight
// below it: if it is lower, it is moved out along its radius (its view direction unchanged).
// Precondition: the camera is not at the planet's centre; 1 <= leaf_level <= 30.
GroundClearance KeepAboveGround(const LocalQueries& queries, int leaf_level, double clearance,
                                proto::Camera& camera);

}  // namespace planet::client
