#include "planet/generator/planet.h"

#include <cmath>
#include <string>

#include "displacement_inl.h"

namespace planet::generator {
namespace {

bool InHalfOpenUnit(double x) { return std::isfinite(x) && x > 0.0 && x <= 1.0; }

}  // namespace

StatusOr<Planet> Planet::Create(const PlanetParams& params) {
  if (!InHalfOpenUnit(params.roughness)) {
    return Status::InvalidArgument("roughness must be in (0, 1]");
  }
  if (!InHalfOpenUnit(params.variance)) {
    return Status::InvalidArgument("variance must be in (0, 1]");
  }
  if (params.detail_level < 0 || params.detail_level > Path::kMaxLevel) {
    return Status::OutOfRange("detail_level must be between 0 (off) and 30");
  }
  if (!InHalfOpenUnit(params.detail_roughness)) {
    return Status::InvalidArgument("detail_roughness must be in (0, 1]");
  }
  if (params.detail_level == 0 && params.detail_roughness != kDefaultDetailRoughness) {
    return Status::InvalidArgument("detail_roughness needs detail_level > 0");
  }
  Planet planet;
  planet.params_ = params;
  planet.seed_key_ = internal::Mix64(params.seed + 0x9e3779b97f4a7c15ULL);
  planet.delta_height_[0] = params.variance;
  // The fine-scale schedule: R up to detail_level, R_f beyond it (R at every level when off).
  for (int level = 1; level <= Path::kMaxLevel; ++level) {
    const bool fine = params.detail_level > 0 && level > params.detail_level;
    const double factor = fine ? params.detail_roughness : params.roughness;
    planet.delta_height_[level] = planet.delta_height_[level - 1] * factor;
  }
  return planet;
}

}  // namespace planet::generator
