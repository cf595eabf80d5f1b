// The planet's metadata (docs/api.md §4, `GET /v1/planets/{seed}`): its parameters and measured
// heights, and the URL templates the transports use.
#pragma once

#include <chrono>
#include <string>
#include <string_view>

#include "planet/client/transport.h"
#include "planet/proto/tile.h"

namespace planet::client {

struct PlanetMetadata {
  proto::PlanetInfo info;  // params, water fraction, sea level, min and max height
  std::string planet_target;
  std::string tile_template;              // urls.tile
  std::string tile_with_skirts_template;  // urls.tile_with_skirts
  std::string stream_target;              // the planet target with "/stream" before its query
};

// Parses the planet JSON. Errors: invalid_argument naming the missing or mistyped member.
StatusOr<PlanetMetadata> ParsePlanetMetadata(std::string_view json);

// "/v1/planets/{seed}[?query]": `query` is passed as is ("roughness=0.5&water=0.3").
std::string PlanetTarget(uint64_t seed, const std::string& query);

// GETs `target` (following up to three redirects to its canonical URL) and parses it. Errors:
// unavailable when the server cannot be reached or times out, the API's error otherwise.
StatusOr<PlanetMetadata> FetchPlanet(const ServerAddress& address, const std::string& target,
                                     std::chrono::milliseconds timeout);

}  // namespace planet::client
