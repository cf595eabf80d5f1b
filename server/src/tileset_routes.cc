// The 3D Tiles routes (docs/api.md §21): GET /v1/planets/{seed}/tileset.json[?...][&radius=M] and
// GET /v1/planets/{seed}/tilesets/{path}.json[?...][&v=V], the planet's tileset files
// (proto/tileset.h) with links to the canonical glb tiles relative to /v1/planets/{seed}/. They
// are computed from analytic bounds alone, without generating a tile, on the I/O thread.
#include <optional>

#include "api.h"
#include "http_util.h"
#include "planet/proto/tileset.h"
#include "reply_headers.h"

namespace planet::server {
namespace {

constexpr std::string_view kPlanets = "/v1/planets/";
constexpr double kMaxRadiusMetres = 1e12;

struct TilesetTarget {
  PlanetKey planet;
  generator::Path node;  // the file's top node: the root for tileset.json
  bool entry = true;     // tileset.json (else a file of tilesets/)
  double radius_metres = proto::kEarthMeanRadiusMetres;
  std::string canonical;   // without `v`: the resource's name (its ETag)
  bool versioned = false;  // `v` was given: the redirect keeps it
  bool is_canonical = true;
};

proto::TilesetOptions Options(const TilesetTarget& target) {
  proto::TilesetOptions options;
  options.tile_depth = kDefaultTileDepth;
  options.max_node_level = Path::kMaxLevel - kDefaultTileDepth;
  options.radius_metres = target.radius_metres;
  return options;
}

std::string Replaced(std::string text, std::string_view from, std::string_view to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// The links of a planet's tileset files, relative to /v1/planets/{seed}/.
proto::TilesetLinks Links(const PlanetKey& planet) {
  const size_t folder =
      std::string(kPlanets).size() + std::to_string(planet.params.seed).size() + 1;
  const std::string depth = std::to_string(kDefaultTileDepth);
  proto::TilesetLinks links;
  links.tile =
      Replaced(Replaced(TileUrlTemplate(planet, true), "{format}", "glb"), "{depth}", depth)
          .substr(folder);
  TileKey root;  // kDefaultTile: the whole planet as glb at the default depth
  root.planet = planet;
  links.root_tile = CanonicalTileTarget(root).substr(folder);
  links.tileset = CanonicalPlanetResource(planet, "/tilesets/{path}.json", {}).substr(folder);
  return links;
}

std::vector<std::string_view> Segments(std::string_view path) {
  std::vector<std::string_view> parts;
  while (true) {
    const size_t slash = path.find('/');
    parts.push_back(path.substr(0, slash));
    if (slash == std::string_view::npos) return parts;
    path.remove_prefix(slash + 1);
  }
}

// std::nullopt when the target is no tileset route (ParseTarget's then).
std::optional<StatusOr<TilesetTarget>> ParseTilesetTarget(std::string_view target) {
  const size_t question = target.find('?');
  const std::string_view path = target.substr(0, question);
  if (path.substr(0, kPlanets.size()) != kPlanets) return std::nullopt;
  const std::vector<std::string_view> segments = Segments(path.substr(kPlanets.size()));
  const bool entry = segments.size() == 2 && segments[1] == "tileset.json";
  if (!entry && !(segments.size() == 3 && segments[1] == "tilesets")) return std::nullopt;
  for (unsigned char c : target) {
    if (c <= 0x20 || c >= 0x7f) return Status::InvalidArgument("the target has invalid characters");
  }
  if (path.find('%') != std::string_view::npos) {
    return Status::InvalidArgument("percent-escapes are not allowed in API paths");
  }
  const std::string_view query =
      question == std::string_view::npos ? std::string_view() : target.substr(question + 1);
  TilesetTarget out;
  out.entry = entry;
  bool canonical = question == std::string_view::npos || !query.empty();
  auto planet = entry ? ParsePlanetQuery(segments[0], query, {"radius"}, canonical)
                      : ParsePlanetQuery(segments[0], query, {}, canonical);
  if (!planet.ok()) return planet.status();
  out.planet = planet->planet;
  out.versioned = planet->versioned;
  std::vector<std::string> params;
  if (entry) {
    if (const auto it = planet->extra.find("radius"); it != planet->extra.end()) {
      auto radius = ParseNumberParameter(it->second, "radius", canonical);
      if (!radius.ok()) return radius.status();
      if (!(*radius > 0 && *radius <= kMaxRadiusMetres)) {
        return Status::OutOfRange("radius must be in (0, 1e12] metres");
      }
      out.radius_metres = *radius;
      if (*radius == proto::kEarthMeanRadiusMetres) canonical = false;  // the default
    }
    if (out.radius_metres != proto::kEarthMeanRadiusMetres) {
      params.push_back("radius=" + CanonicalNumber(out.radius_metres));
    }
    out.canonical = CanonicalPlanetResource(out.planet, "/tileset.json", std::move(params));
  } else {
    const std::string_view file = segments[2];
    constexpr std::string_view kJson = ".json";
    if (file.size() <= kJson.size() || file.substr(file.size() - kJson.size()) != kJson) {
      return Status::InvalidArgument("a tileset file is tilesets/{path}.json");
    }
    auto node = proto::PathFromToken(file.substr(0, file.size() - kJson.size()));
    if (!node.ok()) return node.status();
    if (node->is_root()) {
      return Status::InvalidArgument(
          "the whole planet's tileset is /v1/planets/{seed}/tileset.json");
    }
    if (!proto::StartsTilesetFile(Path(), *node, Options(out))) {
      return Status::NotFound("tileset files start at node levels " +
                              std::to_string(proto::kTilesetLevelsPerFile) + ", " +
                              std::to_string(2 * proto::kTilesetLevelsPerFile) + ", ... up to " +
                              std::to_string(Path::kMaxLevel - kDefaultTileDepth));
    }
    out.node = *node;
    out.canonical =
        CanonicalPlanetResource(out.planet, "/tilesets/" + node->ToString() + ".json", {});
  }
  out.is_canonical = canonical;
  return out;
}

}  // namespace

bool Api::HandleTileset(const RequestInfo& request, const std::function<void(Reply)>& send) const {
  const auto parsed = ParseTilesetTarget(request.target);
  if (!parsed) return false;
  Reply reply = [&] {
    if (!parsed->ok()) return ErrorReply(request, parsed->status());
    const TilesetTarget& target = **parsed;
    if (!target.is_canonical) {
      return Redirect(request, WithTilesetVersion(target.canonical, target.versioned));
    }
    // As for fpt tiles: one strong ETag per representation, either validates.
    const std::string etag = StrongEtag(target.canonical + "#" + proto::TilesetVersion());
    std::string gzip_etag = etag;
    gzip_etag.insert(gzip_etag.size() - 1, "-gzip");
    for (const std::string& tag : {etag, gzip_etag}) {
      if (EtagMatches(request.if_none_match, tag)) {
        Reply not_modified =
            TextReply(request, http::status::not_modified, "text/plain", "", false);
        not_modified.message.set(http::field::etag, tag);
        not_modified.message.set(http::field::cache_control, kImmutable);
        AppendVary(not_modified.message, "Accept-Encoding");
        return not_modified;
      }
    }
    auto planet = generator::Planet::Create(target.planet.params);  // validated by the parse
    if (!planet.ok()) return ErrorReply(request, planet.status());
    auto json = proto::BuildTilesetJson(*planet, target.node, target.entry, Options(target),
                                        Links(target.planet));
    if (!json.ok()) return ErrorReply(request, json.status());
    Reply ok = TextReply(request, http::status::ok, "application/json", std::move(*json), true);
    const bool gzipped = ok.message[http::field::content_encoding] == "gzip";
    ok.message.set(http::field::etag, gzipped ? gzip_etag : etag);
    ok.message.set(http::field::cache_control, kImmutable);
    return ok;
  }();
  reply.route = "tileset";
  send(std::move(reply));
  return true;
}

}  // namespace planet::server
