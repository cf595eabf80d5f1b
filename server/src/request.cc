// The URL grammar of docs/api.md: parsing, validation and canonical spelling.
#include "request.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "planet/proto/formats.h"
#include "planet/proto/numbers.h"
#include "planet/proto/tileset.h"

namespace planet::server {
namespace {

const generator::PlanetParams kDefaultParams{};
constexpr std::string_view kTilesetVersionName = "v";
// The planet parameters of the planet and stream routes (a tile takes depth and skirts too).
const std::vector<std::string_view> kPlanetQueryNames = {"detail_level", "detail_roughness",
                                                         "roughness", "variance", "water"};

std::vector<std::string_view> Split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  size_t start = 0;
  while (true) {
    const size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) return parts;
    start = end + 1;
  }
}

std::string Number(double value) {
  std::string text;
  proto::AppendJsonDouble(text, value);
  return text;
}

// The query's parameters; each name at most once, and only the names the route takes.
StatusOr<std::map<std::string_view, std::string_view>> ParseQuery(
    std::string_view query, const std::vector<std::string_view>& allowed, bool& canonical) {
  std::map<std::string_view, std::string_view> params;
  if (query.empty()) return params;
  std::string_view previous;
  bool saw_version = false;
  for (std::string_view pair : Split(query, '&')) {
    const size_t eq = pair.find('=');
    if (pair.empty() || eq == std::string_view::npos || eq == 0) {
      return Status::InvalidArgument("query parameters must be name=value pairs joined by &");
    }
    const std::string_view name = pair.substr(0, eq), value = pair.substr(eq + 1);
    bool known = false;
    for (std::string_view a : allowed) known |= a == name;
    if (!known) {
      std::string names;
      for (std::string_view a : allowed) names += (names.empty() ? "" : ", ") + std::string(a);
      return Status::InvalidArgument("unknown query parameter; this resource takes " +
                                     (names.empty() ? std::string("none") : names));
    }
    if (!params.emplace(name, value).second) {
      return Status::InvalidArgument("a query parameter is given twice");
    }
    // Canonical order is alphabetical, but the tileset version `v` comes last, where CesiumJS
    // puts it (TakeTilesetVersion).
    if (saw_version || (name != kTilesetVersionName && name <= previous)) canonical = false;
    if (name == kTilesetVersionName) {
      saw_version = true;
    } else {
      previous = name;
    }
  }
  return params;
}

// A parameter value; `canonical` becomes false unless the text is the canonical spelling.
StatusOr<double> ParseParameter(std::string_view text, const char* name, bool& canonical) {
  auto parsed = proto::ParseDouble(text, name);
  if (!parsed.ok()) return parsed.status();
  // -0 and 0 are the same planet: one key, one canonical spelling ("0.0").
  const double value = *parsed == 0 ? 0.0 : *parsed;
  if (Number(value) != text) canonical = false;
  return value;
}

// detail_level (an integer, 0 = off) and detail_roughness (only with detail_level > 0): the
// fine-scale schedule of docs/generation.md §5.
Status ParseDetailParameters(const std::map<std::string_view, std::string_view>& params,
                             generator::PlanetParams& out, bool& canonical) {
  if (const auto it = params.find("detail_level"); it != params.end()) {
    auto level = proto::ParseInt(it->second, "detail_level");
    if (!level.ok()) return level.status();
    if (std::to_string(*level) != it->second) canonical = false;
    if (*level == kDefaultParams.detail_level) canonical = false;  // defaults are left out
    out.detail_level = *level;
  }
  if (const auto it = params.find("detail_roughness"); it != params.end()) {
    if (out.detail_level == 0) {
      return Status::InvalidArgument("detail_roughness needs detail_level > 0");
    }
    auto value = ParseParameter(it->second, "detail_roughness", canonical);
    if (!value.ok()) return value.status();
    if (*value == kDefaultParams.detail_roughness) canonical = false;
    out.detail_roughness = *value;
  }
  return Status::Ok();
}

Status ParsePlanetParameters(const std::map<std::string_view, std::string_view>& params,
                             PlanetKey& key, bool& canonical) {
  struct Field {
    const char* name;
    double* out;
    double default_value;
  };
  const Field fields[] = {{"roughness", &key.params.roughness, kDefaultParams.roughness},
                          {"variance", &key.params.variance, kDefaultParams.variance},
                          {"water", &key.water_fraction, proto::kDefaultWaterFraction}};
  for (const Field& f : fields) {
    const auto it = params.find(f.name);
    if (it == params.end()) continue;
    auto value = ParseParameter(it->second, f.name, canonical);
    if (!value.ok()) return value.status();
    *f.out = *value;
    if (*value == f.default_value) canonical = false;  // defaults are left out
  }
  if (Status s = ParseDetailParameters(params, key.params, canonical); !s.ok()) return s;
  if (auto planet = generator::Planet::Create(key.params); !planet.ok()) return planet.status();
  if (!(key.water_fraction >= 0 && key.water_fraction <= 1)) {
    return Status::OutOfRange("water must be in [0, 1]");
  }
  return Status::Ok();
}

StatusOr<uint64_t> ParseSeed(std::string_view text, bool& canonical) {
  auto seed = proto::ParseUint64(text, "seed");
  if (!seed.ok()) return seed.status();
  if (std::to_string(*seed) != text) canonical = false;  // leading zeros
  return seed;
}

// A tile's file segment, "{path}.{format}": the identity with the default depth and skirts.
StatusOr<proto::TileId> ParseTileFile(std::string_view file) {
  const size_t dot = file.rfind('.');
  if (dot == std::string_view::npos) {
    return Status::InvalidArgument("a tile is {path}.glb, {path}.drc or {path}.fpt");
  }
  proto::TileId id = kDefaultTile;
  auto format = proto::ParseFormat(file.substr(dot + 1));
  if (!format.ok()) return format.status();
  id.format = *format;
  auto path = proto::PathFromToken(file.substr(0, dot));
  if (!path.ok()) return path.status();
  id.path = *path;
  return id;
}

// The rest of the tile's identity from the query (depth, skirts), then TileId::Validate. The
// planet's parameters in the same query are ParsePlanetParameters'.
Status ParseTileQuery(const std::map<std::string_view, std::string_view>& params, proto::TileId& id,
                      bool& canonical) {
  if (const auto it = params.find("depth"); it == params.end()) {
    canonical = false;  // the default depth, spelled out in the canonical target
  } else {
    auto depth = proto::ParseInt(it->second, "depth");
    if (!depth.ok()) return depth.status();
    if (std::to_string(*depth) != it->second) canonical = false;
    id.depth = *depth;
  }
  if (const auto it = params.find("skirts"); it != params.end()) {
    if (it->second != "0" && it->second != "1") {
      return Status::InvalidArgument("skirts must be 0 or 1");
    }
    id.skirts = it->second == "1";
    if (!id.skirts) canonical = false;
  }
  return id.Validate();
}

void AppendPlanetQuery(const PlanetKey& key, std::vector<std::string>& params) {
  if (key.params.detail_level != kDefaultParams.detail_level) {
    params.push_back("detail_level=" + std::to_string(key.params.detail_level));
    if (key.params.detail_roughness != kDefaultParams.detail_roughness) {
      params.push_back("detail_roughness=" + Number(key.params.detail_roughness));
    }
  }
  if (key.params.roughness != kDefaultParams.roughness) {
    params.push_back("roughness=" + Number(key.params.roughness));
  }
  if (key.params.variance != kDefaultParams.variance) {
    params.push_back("variance=" + Number(key.params.variance));
  }
  if (key.water_fraction != proto::kDefaultWaterFraction) {
    params.push_back("water=" + Number(key.water_fraction));
  }
}

std::string WithQuery(std::string target, std::vector<std::string> params) {
  std::sort(params.begin(), params.end());
  for (size_t i = 0; i < params.size(); ++i) target += (i == 0 ? "?" : "&") + params[i];
  return target;
}

}  // namespace

const char* RouteName(Route route) {
  switch (route) {
    case Route::kPlanet:
      return "planet";
    case Route::kTile:
      return "tile";
    case Route::kNeighbors:
      return "neighbors";
    case Route::kStream:
      return "stream";
    case Route::kHealth:
      return "healthz";
    case Route::kMetrics:
      return "metrics";
    case Route::kStatic:
      return "static";
    case Route::kQuery:
      return "query";
  }
  return "?";
}

std::string CanonicalPlanetTarget(const PlanetKey& key) {
  std::vector<std::string> params;
  AppendPlanetQuery(key, params);
  return WithQuery("/v1/planets/" + std::to_string(key.params.seed), std::move(params));
}

std::string CanonicalTileTarget(const TileKey& key) {
  std::vector<std::string> params;
  AppendPlanetQuery(key.planet, params);
  params.push_back("depth=" + std::to_string(key.depth));  // always spelled: see request.h
  if (key.skirts) params.push_back("skirts=1");
  return WithQuery("/v1/planets/" + std::to_string(key.planet.params.seed) + "/tiles/" +
                       proto::PathToken(key.path) + "." +
                       std::string(proto::FormatName(key.format)),
                   std::move(params));
}

std::string TileUrlTemplate(const PlanetKey& key, bool skirts) {
  std::vector<std::string> params = {"depth={depth}"};
  AppendPlanetQuery(key, params);
  if (skirts) params.push_back("skirts=1");
  return WithQuery("/v1/planets/" + std::to_string(key.params.seed) + "/tiles/{path}.{format}",
                   std::move(params));
}

// proto::FormatVersion, but fpt tiles of planets with the fine-scale schedule are version 2.
uint32_t FormatVersion(const TileKey& key) {
  if (key.format == proto::Format::kFpt) return proto::FptFormatVersion(key.planet.params);
  return proto::FormatVersion(key.format);
}

std::string TileCacheKey(const TileKey& key) { return CanonicalTileTarget(key); }

std::string TileVersionedName(const TileKey& key) {
  return CanonicalTileTarget(key) + "#f" + std::to_string(FormatVersion(key)) + "g" +
         std::to_string(proto::kGenerationVersion);
}

std::string TileEtag(const TileKey& key) { return StrongEtag(TileVersionedName(key)); }

std::string TileGzipEtag(const TileKey& key) {
  std::string etag = TileEtag(key);
  etag.insert(etag.size() - 1, "-gzip");
  return etag;
}

StatusOr<ParsedTarget> ParseTarget(std::string_view target) {
  for (unsigned char c : target) {
    if (c <= 0x20 || c >= 0x7f) return Status::InvalidArgument("the target has invalid characters");
  }
  if (target.empty() || target[0] != '/') {
    return Status::InvalidArgument("the target must be an absolute path");
  }
  const size_t question = target.find('?');
  const std::string_view path = target.substr(0, question);
  const std::string_view query =
      question == std::string_view::npos ? std::string_view() : target.substr(question + 1);
  ParsedTarget out;
  bool canonical = question == std::string_view::npos || !query.empty();

  if (path == "/healthz" || path == "/metrics") {
    out.route = path == "/healthz" ? Route::kHealth : Route::kMetrics;
    auto params = ParseQuery(query, {}, canonical);
    if (!params.ok()) return params.status();
    out.canonical = std::string(path);
    out.is_canonical = canonical;
    return out;
  }
  if (path.substr(0, 4) != "/v1/" && path != "/v1") {
    out.route = Route::kStatic;
    out.file = std::string(path);
    return out;
  }
  if (path.find('%') != std::string_view::npos) {
    return Status::InvalidArgument("percent-escapes are not allowed in API paths");
  }
  const std::vector<std::string_view> segments = Split(path.substr(1), '/');
  if (segments.size() < 3 || segments[1] != "planets" ||
      (segments.size() != 3 && segments.size() != 5 &&
       !(segments.size() == 4 && (segments[3] == "stream" || IsQueryResource(segments[3]))))) {
    return Status::NotFound("no such resource; see /v1/planets/{seed}");
  }
  auto seed = ParseSeed(segments[2], canonical);
  if (!seed.ok()) return seed.status();

  if (segments.size() == 3) {
    out.route = Route::kPlanet;
    auto params = ParseQuery(query, kPlanetQueryNames, canonical);
    if (!params.ok()) return params.status();
    out.planet.params.seed = *seed;
    if (Status s = ParsePlanetParameters(*params, out.planet, canonical); !s.ok()) return s;
    out.canonical = CanonicalPlanetTarget(out.planet);
    out.is_canonical = canonical;
    return out;
  }
  if (segments.size() == 4 && IsQueryResource(segments[3])) {
    return ParseQueryTarget(*seed, segments[3], query);
  }
  if (segments[3] == "stream" && segments.size() == 4) {
    // Not cached, so any valid spelling is accepted as it is (an upgrade cannot be redirected).
    out.route = Route::kStream;
    auto params = ParseQuery(query, kPlanetQueryNames, canonical);
    if (!params.ok()) return params.status();
    out.planet.params.seed = *seed;
    if (Status s = ParsePlanetParameters(*params, out.planet, canonical); !s.ok()) return s;
    out.canonical = std::string(target);
    return out;
  }
  if (segments[3] == "neighbors") {
    out.route = Route::kNeighbors;
    auto params = ParseQuery(query, {}, canonical);
    if (!params.ok()) return params.status();
    auto node = proto::PathFromToken(segments[4]);
    if (!node.ok()) return node.status();
    if (node->is_root()) return Status::InvalidArgument("the whole planet has no neighbours");
    out.path = *node;
    out.canonical = "/v1/planets/" + std::to_string(*seed) + "/neighbors/" + node->ToString();
    out.is_canonical = canonical;
    return out;
  }
  if (segments[3] != "tiles") return Status::NotFound("no such resource; see docs/api.md");

  out.route = Route::kTile;
  auto id = ParseTileFile(segments[4]);
  if (!id.ok()) return id.status();
  auto params = ParseQuery(query,
                           {"depth", "detail_level", "detail_roughness", "roughness", "skirts", "v",
                            "variance", "water"},
                           canonical);
  if (!params.ok()) return params.status();
  auto versioned = TakeTilesetVersion(*params);
  if (!versioned.ok()) return versioned.status();
  TileKey& key = out.tile;
  key.planet.params.seed = *seed;
  if (Status s = ParsePlanetParameters(*params, key.planet, canonical); !s.ok()) return s;
  if (Status s = ParseTileQuery(*params, *id, canonical); !s.ok()) return s;
  static_cast<proto::TileId&>(key) = *id;
  out.planet = key.planet;
  out.canonical = WithTilesetVersion(CanonicalTileTarget(key), *versioned);
  out.is_canonical = canonical;
  return out;
}

StatusOr<QueryParameters> ParseQueryParameters(std::string_view query,
                                               std::initializer_list<std::string_view> allowed,
                                               bool& canonical) {
  return ParseQuery(query, allowed, canonical);
}

Status ParsePlanetQueryParameters(const QueryParameters& params, PlanetKey& key, bool& canonical) {
  return ParsePlanetParameters(params, key, canonical);
}

StatusOr<PlanetQuery> ParsePlanetQuery(std::string_view seed, std::string_view query,
                                       std::initializer_list<std::string_view> extra_names,
                                       bool& canonical) {
  std::vector<std::string_view> names = kPlanetQueryNames;
  names.push_back(kTilesetVersionName);
  names.insert(names.end(), extra_names.begin(), extra_names.end());
  std::sort(names.begin(), names.end());
  auto params = ParseQuery(query, names, canonical);
  if (!params.ok()) return params.status();
  PlanetQuery out;
  auto parsed_seed = ParseSeed(seed, canonical);
  if (!parsed_seed.ok()) return parsed_seed.status();
  out.planet.params.seed = *parsed_seed;
  if (Status s = ParsePlanetParameters(*params, out.planet, canonical); !s.ok()) return s;
  auto versioned = TakeTilesetVersion(*params);
  if (!versioned.ok()) return versioned.status();
  out.versioned = *versioned;
  for (const auto& [name, value] : *params) {
    if (name != kTilesetVersionName && std::find(kPlanetQueryNames.begin(), kPlanetQueryNames.end(),
                                                 name) == kPlanetQueryNames.end()) {
      out.extra[name] = value;
    }
  }
  return out;
}

StatusOr<double> ParseNumberParameter(std::string_view text, const char* name, bool& canonical) {
  return ParseParameter(text, name, canonical);
}

std::string CanonicalNumber(double value) { return Number(value); }

std::string CanonicalPlanetResource(const PlanetKey& key, std::string_view suffix,
                                    std::vector<std::string> params) {
  AppendPlanetQuery(key, params);
  return WithQuery("/v1/planets/" + std::to_string(key.params.seed) + std::string(suffix),
                   std::move(params));
}

StatusOr<bool> TakeTilesetVersion(const QueryParameters& params) {
  const auto it = params.find(kTilesetVersionName);
  if (it == params.end()) return false;
  if (it->second != proto::TilesetVersion()) {
    return Status::NotFound("this tileset version is not served; the current one is " +
                            proto::TilesetVersion() + " (reload tileset.json)");
  }
  return true;
}

std::string WithTilesetVersion(std::string target, bool versioned) {
  if (!versioned) return target;
  target += target.find('?') == std::string::npos ? "?" : "&";
  return target + std::string(kTilesetVersionName) + "=" + proto::TilesetVersion();
}

std::string StrongEtag(std::string_view key) {
  // FNV-1a, 64 bits: not for security, only a stable name for the bytes.
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : key) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char text[24];
  std::snprintf(text, sizeof text, "\"%016llx\"", static_cast<unsigned long long>(h));
  return text;
}

}  // namespace planet::server
