// The query resources' URL grammar (request.h, QueryTarget): which parameters each takes and
// their values. Planet parameters are parsed by request.cc's own rules.
#include <string>

#include "planet/generator/lattice.h"
#include "planet/proto/numbers.h"
#include "query_routes.h"
#include "request.h"

namespace planet::server {
namespace {

using Kind = QueryTarget::Kind;

struct Resource {
  std::string_view name;
  Kind kind;
};
constexpr Resource kResources[] = {{"height", Kind::kHeight},
                                   {"heights", Kind::kHeights},
                                   {"raycast", Kind::kRaycast},
                                   {"lattice.json", Kind::kLatticeJson},
                                   {"lattice.bin", Kind::kLatticeBinary}};

// "x,y,z" (commas may be escaped as %2C, as URLSearchParams writes them).
StatusOr<std::array<double, 3>> ParseVector(std::string_view text, const char* name) {
  std::string plain;
  for (size_t i = 0; i < text.size(); ++i) {
    const std::string_view escape = text.substr(i, 3);
    if (escape == "%2C" || escape == "%2c") {
      plain += ',';
      i += 2;
    } else {
      plain += text[i];
    }
  }
  return proto::ParseTriple(plain, name);
}

StatusOr<int> ParseLevel(const QueryParameters& params, int max_level) {
  const auto it = params.find("level");
  if (it == params.end()) return Status::InvalidArgument("level is required");
  auto level = proto::ParseInt(it->second, "level");
  if (!level.ok()) return level.status();
  if (*level < 1 || *level > max_level) {
    return Status::OutOfRange("level must be between 1 and " + std::to_string(max_level));
  }
  return level;
}

StatusOr<std::array<double, 3>> RequiredVector(const QueryParameters& params, const char* name) {
  const auto it = params.find(name);
  if (it == params.end()) return Status::InvalidArgument(std::string(name) + " is required");
  return ParseVector(it->second, name);
}

}  // namespace

bool IsQueryResource(std::string_view resource) {
  for (const Resource& r : kResources) {
    if (r.name == resource) return true;
  }
  return false;
}

StatusOr<ParsedTarget> ParseQueryTarget(uint64_t seed, std::string_view resource,
                                        std::string_view query) {
  ParsedTarget out;
  out.route = Route::kQuery;
  out.planet.params.seed = seed;
  QueryTarget& q = out.query;
  bool found = false;
  for (const Resource& r : kResources) {
    if (r.name == resource) q.kind = r.kind, found = true;
  }
  if (!found) return Status::NotFound("no such resource; see docs/api.md");
  bool canonical = true;  // queries are not redirected: any spelling is answered as it is
  StatusOr<QueryParameters> params = Status::Internal("unparsed");
  switch (q.kind) {
    case Kind::kHeight:
      params = ParseQueryParameters(
          query,
          {"dir", "level", "detail_level", "detail_roughness", "roughness", "variance", "water"},
          canonical);
      break;
    case Kind::kHeights:
      params = ParseQueryParameters(
          query, {"detail_level", "detail_roughness", "roughness", "variance", "water"}, canonical);
      break;
    case Kind::kRaycast:
      params = ParseQueryParameters(query,
                                    {"dir", "level", "max_distance", "origin", "detail_level",
                                     "detail_roughness", "roughness", "variance", "water"},
                                    canonical);
      break;
    case Kind::kLatticeJson:
    case Kind::kLatticeBinary:
      params = ParseQueryParameters(
          query, {"level", "detail_level", "detail_roughness", "roughness", "variance", "water"},
          canonical);
      break;
  }
  if (!params.ok()) return params.status();
  if (Status s = ParsePlanetQueryParameters(*params, out.planet, canonical); !s.ok()) return s;

  if (q.kind == Kind::kLatticeJson || q.kind == Kind::kLatticeBinary) {
    auto level = ParseLevel(*params, kMaxServedLatticeLevel);
    if (!level.ok()) return level.status();
    q.level = *level;
  } else if (q.kind != Kind::kHeights) {
    auto level = ParseLevel(*params, Path::kMaxLevel);
    if (!level.ok()) return level.status();
    q.level = *level;
    auto dir = RequiredVector(*params, "dir");
    if (!dir.ok()) return dir.status();
    q.dir = *dir;
  }
  if (q.kind == Kind::kRaycast) {
    auto origin = RequiredVector(*params, "origin");
    if (!origin.ok()) return origin.status();
    q.origin = *origin;
    if (const auto it = params->find("max_distance"); it != params->end()) {
      auto max_distance = proto::ParseDouble(it->second, "max_distance");
      if (!max_distance.ok()) return max_distance.status();
      q.max_distance = *max_distance;
    }
  }
  out.canonical = "";  // not redirected (see QueryTarget)
  out.is_canonical = true;
  return out;
}

}  // namespace planet::server
