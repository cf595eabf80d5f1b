// KeepAboveGround: the camera's ground from SurfaceAt, and a radial lift when it is too low.
#include "planet/client/queries.h"

#include <cassert>
#include <cmath>

namespace planet::client {

GroundClearance KeepAboveGround(const LocalQueries& queries, int leaf_level, double clearance,
                                proto::Camera& camera) {
  GroundClearance out;
  auto& p = camera.position;
  const double radius = std::hypot(p[0], p[1], p[2]);
  auto surface = queries.SurfaceAt(p, leaf_level);
  assert(surface.ok());
  if (!surface.ok() || !(radius > 0)) return out;  // misuse: leave the camera where it is
  // The ground point is on the camera's ray from the centre, so radii compare directly.
  const double ground_radius = 1 + surface->height;
  out.ground_height = surface->height;
  out.altitude = radius - ground_radius;
  if (out.altitude < clearance) {
    const double scale = (ground_radius + clearance) / radius;
    p = {p[0] * scale, p[1] * scale, p[2] * scale};
    out.altitude = clearance;
    out.lifted = true;
  }
  return out;
}

}  // namespace planet::client
