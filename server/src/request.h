// The API's URL grammar, as a pure function from a request target to what it asks for, with the
// one canonical spelling of every resource (docs/api.md).
//
//   /v1/planets/{seed}[?detail_level=L[&detail_roughness=F]][&roughness=R][&variance=V][&water=W]
//   /v1/planets/{seed}/tiles/{path}.{glb|drc|fpt}?depth=D[&detail_level=L[&detail_roughness=F]]
//                                                [&roughness=R][&skirts=1][&variance=V][&water=W]
//   /v1/planets/{seed}/neighbors/{path}
//   /v1/planets/{seed}/stream[?planet parameters as above]   (WebSocket, STREAM.md)
//   /v1/planets/{seed}/{height|heights|raycast|lattice.json|lattice.bin}?...   (queries: see
//                                                  QueryTarget; not redirected, any spelling)
//   /healthz   /metrics   anything else: a static file of the viewer (or 404)
//
// {seed} is a decimal integer without leading zeros; {path} is the letters L, T, C, R, or `root`
// for the whole planet. Canonical: parameters in alphabetical order, defaults left out — except a
// tile's depth, always spelled, so that one URL template (the planet's `urls.tile`) fills in to
// the canonical target for every depth — numbers in their shortest exact decimal form. A request
// spelled otherwise but meaning the same resource is valid, and answered with a redirect to its
// canonical target, so each resource is cached once.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "planet/generator/path.h"
#include "planet/generator/planet.h"
#include "planet/generator/status.h"
#include "planet/proto/tile.h"
#include "planet/proto/tile_id.h"

namespace planet::server {

using generator::Path;
using generator::Status;
using generator::StatusOr;

// The tile a tile URL names where its query leaves depth and skirts out: depth 6, no skirts (the
// path and format are always spelled).
inline constexpr proto::TileId kDefaultTile{Path(), 6, proto::Format::kGlb, false};
inline constexpr int kDefaultTileDepth = kDefaultTile.depth;
// The largest depth a client may ask for (4^8 = 65,536 triangles).
using proto::kMaxTileDepth;

enum class Route { kPlanet, kTile, kNeighbors, kStream, kHealth, kMetrics, kStatic, kQuery };

// "planet", "tile", ...: the label of the route in metrics and logs.
const char* RouteName(Route route);

struct PlanetKey {
  generator::PlanetParams params;
  double water_fraction = proto::kDefaultWaterFraction;
  // Spelled out: PlanetParams has no operator==, so a defaulted one would be deleted.
  friend bool operator==(const PlanetKey& a, const PlanetKey& b) {
    return a.params.seed == b.params.seed && a.params.roughness == b.params.roughness &&
           a.params.variance == b.params.variance &&
           a.params.detail_level == b.params.detail_level &&
           a.params.detail_roughness == b.params.detail_roughness &&
           a.water_fraction == b.water_fraction;
  }
};

// A tile of a planet: the tile's identity (path, depth, format, skirts) and the planet's key.
struct TileKey : proto::TileId {
  TileKey() : proto::TileId(kDefaultTile) {}
  PlanetKey planet;
  friend bool operator==(const TileKey&, const TileKey&) = default;
};

// A height, ray or lattice query (docs/api.md, "Queries"), parsed by query_request.cc:
//   height?dir=x,y,z&level=L   heights (POST, the directions in the body)
//   raycast?dir=x,y,z&level=L&origin=x,y,z[&max_distance=D]   lattice.{json|bin}?level=L
// each with the planet parameters. Answers are pure functions of the target, so any spelling is
// served as it is (a redirect would cost a game a round trip per query).
struct QueryTarget {
  enum class Kind { kHeight, kHeights, kRaycast, kLatticeJson, kLatticeBinary };
  Kind kind = Kind::kHeight;
  int level = 0;  // the leaf (path) level; absent (0) only for heights, whose body has it
  std::array<double, 3> dir{};
  std::array<double, 3> origin{};
  double max_distance = std::numeric_limits<double>::infinity();
};

struct ParsedTarget {
  Route route = Route::kStatic;
  PlanetKey planet;       // kPlanet, kTile, kStream
  TileKey tile;           // kTile
  Path path;              // kNeighbors
  QueryTarget query;      // kQuery
  std::string file;       // kStatic: the target's path, still to be resolved under the web root
  std::string canonical;  // the canonical target (with `v` if given: kTile); empty for kStatic
  bool is_canonical = true;
};

// Parses a request target ("/v1/planets/7/tiles/CC.glb?depth=4"). Bad syntax, letters, numbers
// or parameters are an invalid_argument status, out-of-range values out_of_range; messages never
// repeat the input. Unknown /v1/ resources are a not_found status.
StatusOr<ParsedTarget> ParseTarget(std::string_view target);

// For the query routes (query_request.cc): the parameters of a query string, each name at most
// once and only from `allowed` (invalid_argument otherwise); and the planet parameters among
// them (detail_level, detail_roughness, roughness, variance, water) validated into `key`, whose
// seed is left as it is. `canonical` becomes false if the spelling is not the canonical one.
using QueryParameters = std::map<std::string_view, std::string_view>;
StatusOr<QueryParameters> ParseQueryParameters(std::string_view query,
                                               std::initializer_list<std::string_view> allowed,
                                               bool& canonical);
Status ParsePlanetQueryParameters(const QueryParameters& params, PlanetKey& key, bool& canonical);
// The query resource `resource` ("height", "lattice.json", ...) of planet `seed`; not_found for
// any other name.
StatusOr<ParsedTarget> ParseQueryTarget(uint64_t seed, std::string_view resource,
                                        std::string_view query);
bool IsQueryResource(std::string_view resource);

// The canonical targets.
std::string CanonicalPlanetTarget(const PlanetKey& key);
std::string CanonicalTileTarget(const TileKey& key);

// The planet's tile URL template, "/v1/planets/7/tiles/{path}.{format}?depth={depth}&...": with
// `{path}` (letters or root), `{format}` and `{depth}` replaced it is a canonical tile target.
// `skirts`: the template of tiles with skirts (not for root, which has no border).
std::string TileUrlTemplate(const PlanetKey& key, bool skirts);

// The format version the tile is encoded in (its versioned name, X-Planet-Format-Version): fpt
// tiles of planets with the fine-scale schedule are version 2.
uint32_t FormatVersion(const TileKey& key);

// The tile cache's key: the canonical target. Within one process it names one encoding (the
// format and generation versions are the build's, and fpt's version follows from the planet
// parameters in the target), so a request whose target is canonical finds its tile without
// being parsed (TileService::LookupCanonical).
std::string TileCacheKey(const TileKey& key);
// A stable name across builds: the canonical target plus the format and generation versions, so
// that a new version never validates an old copy.
std::string TileVersionedName(const TileKey& key);

// Strong ETag of a tile, computable without generating it: a hash of TileVersionedName.
std::string TileEtag(const TileKey& key);
// The ETag of the tile's gzip representation (fpt): TileEtag with "-gzip" before its closing
// quote. A strong ETag names one representation, and the two have different bytes.
std::string TileGzipEtag(const TileKey& key);

// --- Parts of the grammar for resources parsed outside ParseTarget (the tileset routes). ---

// The planet of a resource /v1/planets/{seed}/...: the seed segment and the query, which may hold
// the planet parameters (detail_level, detail_roughness, roughness, variance, water), the tileset
// version `v` (TakeTilesetVersion) and the names in `extra_names`, whose values are returned as
// they are for the caller to check. `canonical` becomes false for a spelling other than the
// canonical one (leading zeros, order, defaults spelled, numbers).
struct PlanetQuery {
  PlanetKey planet;
  bool versioned = false;                              // `v` was given (and is the current one)
  std::map<std::string_view, std::string_view> extra;  // views into `query`
};
StatusOr<PlanetQuery> ParsePlanetQuery(std::string_view seed, std::string_view query,
                                       std::initializer_list<std::string_view> extra_names,
                                       bool& canonical);

// A number parameter in the planet parameters' syntax (docs/api.md §2); `canonical` becomes false
// unless `text` is its canonical spelling (CanonicalNumber).
StatusOr<double> ParseNumberParameter(std::string_view text, const char* name, bool& canonical);
// The canonical spelling of a number parameter: shortest exact, with a '.' or an exponent.
std::string CanonicalNumber(double value);

// "/v1/planets/{seed}" + suffix + the query of the planet's non-default parameters and `params`
// ("name=value"), in alphabetical order: the canonical target of a resource of the planet.
std::string CanonicalPlanetResource(const PlanetKey& key, std::string_view suffix,
                                    std::vector<std::string> params);

// `v`, the tileset version (docs/api.md §21): CesiumJS appends a tileset's asset.tilesetVersion to
// every URI it derives from the file, after the URI's own parameters, so the tile and tileset
// routes take `v=` + proto::TilesetVersion() as the query's last parameter (anywhere else it is
// not canonical). It does not change the resource. Whether `params` holds it (`versioned`); any
// other value is not_found (a version this server does not serve).
StatusOr<bool> TakeTilesetVersion(const QueryParameters& params);
// `target` (canonical, without `v`) with `v=` + proto::TilesetVersion() appended when `versioned`.
std::string WithTilesetVersion(std::string target, bool versioned);

// A strong ETag naming `key`'s bytes: `"` + 16 hex digits of its 64-bit FNV-1a hash + `"`.
std::string StrongEtag(std::string_view key);

}  // namespace planet::server
