// The JSON answers of the height and ray queries (docs/api.md, "Queries"), shared by the server
// and the planet tool so that both print the same bytes. Numbers are exact (shortest round-trip).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "planet/generator/surface.h"

namespace planet::proto {

// {"height":h,"point":[x,y,z],"normal":[x,y,z],"path":"CCL..."}
std::string SurfacePointJson(const generator::SurfacePoint& surface);
// {"hit":{"point":[…],"distance":d,"height":h,"normal":[…],"path":"…"}} or {"hit":null}
std::string RayHitJson(const std::optional<generator::RayHit>& hit);
// {"heights":[h0,h1,…]}
std::string HeightsJson(const std::vector<double>& heights);

}  // namespace planet::proto
