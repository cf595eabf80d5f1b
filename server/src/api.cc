// The API's routes: planet metadata, tiles, neighbours, health, metrics, static files.
#include "api.h"

#include <atomic>
#include <nlohmann/json.hpp>

#include "gzip.h"
#include "http_util.h"
#include "planet/proto/formats.h"
#include "planet/proto/numbers.h"
#include "planet/proto/quantization.h"
#include "query_routes.h"

namespace planet::server {
namespace {

// The format of a target shaped as a tile's (/v1/planets/.../tiles/....{fpt,glb,drc}), or
// nullopt; nothing else of it is checked (TileService::LookupCanonical only finds canonical ones).
std::optional<proto::Format> TileTargetFormat(std::string_view target) {
  if (target.rfind("/v1/planets/", 0) != 0) return std::nullopt;
  const std::string_view path = target.substr(0, target.find('?'));
  const size_t dot = path.rfind('.');
  if (dot == std::string_view::npos || path.find("/tiles/") == std::string_view::npos) {
    return std::nullopt;
  }
  auto format = proto::ParseFormat(path.substr(dot + 1));
  if (!format.ok()) return std::nullopt;
  return *format;
}

using Json = nlohmann::ordered_json;

// The reply callback of one request, run at most once: a route that throws after answering, or
// a callback run twice, cannot answer twice (a second reply would replace the one being written).
class Responder {
 public:
  explicit Responder(std::function<void(Reply)> send) : send_(std::move(send)) {}
  void operator()(Reply reply) {
    if (!answered_.exchange(true)) send_(std::move(reply));
  }
  bool answered() const { return answered_.load(); }

 private:
  std::function<void(Reply)> send_;
  std::atomic<bool> answered_{false};
};

Json PlanetJson(const proto::PlanetInfo& info, const PlanetKey& key) {
  const std::string base = CanonicalPlanetTarget(key);
  const std::string prefix = "/v1/planets/" + std::to_string(key.params.seed);
  Json planet{{"seed", key.params.seed},
              {"roughness", key.params.roughness},
              {"variance", key.params.variance},
              {"detail_level", key.params.detail_level},
              {"water_fraction", key.water_fraction},
              {"sea_level", info.sea_level},
              {"min_height", info.min_height},
              {"max_height", info.max_height},
              {"heights_measured_at_level", proto::kPlanetInfoLeafLevel},
              {"max_level", Path::kMaxLevel},
              {"tile_depth", {{"default", kDefaultTileDepth}, {"max", kMaxTileDepth}}},
              {"formats", {"glb", "drc", "fpt"}},
              {"format_versions",
               {{"glb", proto::kGlbFormatVersion},
                {"drc", proto::kDrcFormatVersion},
                {"fpt", proto::FptFormatVersion(key.params)}}},
              {"generation_version", proto::kGenerationVersion},
              {"root_path", proto::kRootToken},
              // Which glb and drc tiles exist (docs/api.md §5): values within max_steps steps.
              {"grid_limit", {{"formats", {"glb", "drc"}}, {"max_steps", proto::kMaxGridSteps}}},
              {"urls",
               {{"planet", base},
                {"tile", TileUrlTemplate(key, false)},
                {"tile_with_skirts", TileUrlTemplate(key, true)},
                {"neighbors", prefix + "/neighbors/{path}"},
                {"tileset", CanonicalPlanetResource(key, "/tileset.json", {})}}}};
  // R_f only where it means something (docs/api.md).
  if (key.params.detail_level > 0) {
    planet["detail_roughness"] = key.params.detail_roughness;
  }
  return planet;
}

}  // namespace

std::string PlanetJsonText(const proto::PlanetInfo& info, const PlanetKey& key) {
  return PlanetJson(info, key).dump();
}

RequestInfo DescribeRequest(const http::request<http::empty_body>& request) {
  RequestInfo info;
  info.method = request.method();
  info.method_text = std::string(request.method_string());
  info.target = std::string(request.target());
  info.version = request.version();
  info.keep_alive = request.keep_alive();
  info.if_none_match = std::string(request[http::field::if_none_match]);
  info.accept_encoding = std::string(request[http::field::accept_encoding]);
  info.origin = std::string(request[http::field::origin]);
  info.preflight_method = std::string(request[http::field::access_control_request_method]);
  info.preflight_headers = std::string(request[http::field::access_control_request_headers]);
  return info;
}

Api::Api(const ServerConfig& config, TileService& tiles, Metrics& metrics)
    : config_(config),
      common_headers_(CommonHeaders(config, /*vary_accept_encoding=*/false)),
      common_header_lines_(RenderHeaderLines(common_headers_)),
      common_header_lines_encoding_(
          RenderHeaderLines(CommonHeaders(config, /*vary_accept_encoding=*/true))),
      tiles_(tiles),
      metrics_(metrics) {}

void Api::AddCommonHeaders(const RequestInfo& request, Reply& reply) const {
  auto& m = reply.message;
  m.version(request.version);
  m.keep_alive(request.keep_alive);
  SetHeaders(common_headers_, m);
}

Reply Api::TextReply(const RequestInfo& request, http::status code, const char* content_type,
                     std::string body, bool compressible) const {
  Reply reply;
  auto& m = reply.message;
  m.result(code);
  AddCommonHeaders(request, reply);
  m.set(http::field::content_type, content_type);
  if (compressible) {
    AppendVary(m, "Accept-Encoding");
    if (AcceptsGzip(request.accept_encoding) && body.size() > 256) {
      std::string gz = Gzip(body);
      if (!gz.empty() && gz.size() < body.size()) {
        body = std::move(gz);
        m.set(http::field::content_encoding, "gzip");
      }
    }
  }
  auto owned = std::make_shared<const std::string>(std::move(body));
  SetBody(request, reply, std::string_view(*owned));
  reply.owner = std::move(owned);
  return reply;
}

Reply Api::JsonReply(const RequestInfo& request, const std::string& json, bool immutable) const {
  Reply reply = TextReply(request, http::status::ok, "application/json", json, true);
  reply.message.set(http::field::cache_control, immutable ? kImmutable : "no-store");
  return reply;
}

Reply Api::ErrorReply(const RequestInfo& request, http::status code, const char* error_code,
                      const std::string& message) const {
  const Json body{{"error", {{"code", error_code}, {"message", message}}}};
  Reply reply = TextReply(request, code, "application/json",
                          body.dump(-1, ' ', false, Json::error_handler_t::replace), false);
  reply.message.set(http::field::cache_control, "no-store");
  if (code == http::status::service_unavailable) reply.message.set(http::field::retry_after, "1");
  return reply;
}

Reply Api::ErrorReply(const RequestInfo& request, const Status& status) const {
  http::status code = http::status::internal_server_error;
  switch (status.code()) {
    case generator::StatusCode::kInvalidArgument:
    case generator::StatusCode::kOutOfRange:
      code = http::status::bad_request;
      break;
    case generator::StatusCode::kNotFound:
      code = http::status::not_found;
      break;
    case generator::StatusCode::kUnavailable:
      code = http::status::service_unavailable;
      break;
    case generator::StatusCode::kOk:
    case generator::StatusCode::kInternal:
      break;
  }
  return ErrorReply(request, code, generator::StatusCodeName(status.code()), status.message());
}

void Api::Handle(const RequestInfo& request, std::function<void(Reply)> reply_once) const {
  const auto responder = std::make_shared<Responder>(std::move(reply_once));
  const std::function<void(Reply)> send = [responder](Reply reply) {
    (*responder)(std::move(reply));
  };
  try {
    if (request.method == http::verb::options) {
      Reply reply = TextReply(request, http::status::no_content, "text/plain", "", false);
      reply.message.set(http::field::access_control_allow_methods, "GET, HEAD, POST, OPTIONS");
      if (!request.preflight_headers.empty() && request.preflight_headers.size() < 512) {
        reply.message.set(http::field::access_control_allow_headers, request.preflight_headers);
      }
      reply.message.set(http::field::access_control_max_age, "86400");
      reply.message.set(http::field::allow, "GET, HEAD, OPTIONS");
      reply.route = "preflight";
      send(std::move(reply));
      return;
    }
    if (request.method != http::verb::get && request.method != http::verb::head &&
        !TakesQueryBody(request.method, request.target)) {
      Reply reply = ErrorReply(request, http::status::method_not_allowed, "method_not_allowed",
                               "only GET, HEAD and OPTIONS are served");
      reply.message.set(http::field::allow, "GET, HEAD, OPTIONS");
      send(std::move(reply));
      return;
    }
    // A cached tile by its canonical target, as the API's own links spell it: from the cache
    // before any parsing (the same reply as HandleTile's). A miss, or a conditional request,
    // takes the full path below.
    const bool get_or_head =
        request.method == http::verb::get || request.method == http::verb::head;
    if (get_or_head && request.if_none_match.empty()) {
      if (CachedTileHit hit = FindCachedTile(request.target, request.accept_encoding); hit.tile) {
        Reply reply = TileReply(request, hit.format, std::move(hit.tile), true);
        reply.route = RouteName(Route::kTile);
        send(std::move(reply));
        return;
      }
    }
    if (HandleTileset(request, send)) return;  // tileset_routes.cc
    auto parsed = ParseTarget(request.target);
    if (!parsed.ok()) {
      send(ErrorReply(request, parsed.status()));
      return;
    }
    const char* route = RouteName(parsed->route);
    auto routed = [send, route](Reply reply) {
      reply.route = route;
      send(std::move(reply));
    };
    if (!parsed->is_canonical) {
      routed(Redirect(request, parsed->canonical));
      return;
    }
    switch (parsed->route) {
      case Route::kHealth: {
        Reply reply = JsonReply(request, R"({"status":"ok"})", false);
        routed(std::move(reply));
        return;
      }
      case Route::kMetrics: {
        Reply reply = TextReply(request, http::status::ok, "text/plain; version=0.0.4",
                                metrics_.Render(tiles_), true);
        reply.message.set(http::field::cache_control, "no-store");
        routed(std::move(reply));
        return;
      }
      case Route::kNeighbors: {
        const Path p = parsed->path;
        const Json body{{"path", p.ToString()},
                        {"bottom", p.bottom().ToString()},
                        {"left", p.left().ToString()},
                        {"right", p.right().ToString()}};
        routed(JsonReply(request, body.dump(), true));
        return;
      }
      case Route::kPlanet:
        HandlePlanet(request, parsed->planet, std::move(routed));
        return;
      case Route::kStream:
        // The session hands WebSocket upgrades to a StreamSession before they get here.
        routed(ErrorReply(request, http::status::bad_request, "invalid_argument",
                          "the stream is a WebSocket: send an upgrade request (proto/STREAM.md)"));
        return;
      case Route::kTile:
        HandleTile(request, parsed->tile, std::move(routed));
        return;
      case Route::kStatic:
        routed(StaticFile(request, parsed->file));
        return;
      case Route::kQuery:
        QueryRoutes::Handle(*this, tiles_, request, *parsed, send);
        return;
    }
  } catch (...) {
    // Nothing above should throw; if it does, the client still gets an answer (unless it has one).
    if (!responder->answered()) send(InternalError(request));
  }
}

void Api::HandlePlanet(const RequestInfo& request, const PlanetKey& key,
                       std::function<void(Reply)> send) const {
  tiles_.GetPlanet(key, [this, request, key, send = std::move(send)](auto info) {
    // On a worker thread: nothing may escape, and the client gets an answer whatever happens.
    try {
      if (!info.ok()) {
        send(ErrorReply(request, info.status()));
        return;
      }
      send(JsonReply(request, PlanetJson(*info, key).dump(), true));
    } catch (...) {
      send(InternalError(request));
    }
  });
}

void Api::HandleTile(const RequestInfo& request, const TileKey& key,
                     std::function<void(Reply)> send) const {
  const bool has_gzip = HasGzipRepresentation(key.format);
  // Either representation's ETag validates: a cache holding the identity bytes may revalidate
  // them although it accepts gzip (the 304 names the representation it holds).
  std::string etag = TileEtag(key);
  bool matched = EtagMatches(request.if_none_match, etag);
  if (!matched && has_gzip && !request.if_none_match.empty()) {
    etag = TileGzipEtag(key);
    matched = EtagMatches(request.if_none_match, etag);
  }
  if (matched) {
    Reply reply = TextReply(request, http::status::not_modified, "text/plain", "", false);
    reply.message.set(http::field::etag, etag);
    reply.message.set(http::field::cache_control, kImmutable);
    if (has_gzip) AppendVary(reply.message, "Accept-Encoding");
    send(std::move(reply));
    return;
  }
  const bool accepts_gzip = has_gzip && AcceptsGzip(request.accept_encoding);
  // A hit is answered here, on the I/O thread, without the callback's captures.
  if (CachedTilePtr hit = tiles_.Lookup(key, accepts_gzip)) {
    send(TileReply(request, key.format, std::move(hit), true));
    return;
  }
  tiles_.GetTileAfterMiss(
      key, accepts_gzip,
      [this, request, format = key.format, send = std::move(send)](TileResult result) {
        try {
          if (!result.status.ok()) {
            Reply reply = ErrorReply(request, result.status);
            reply.cache = "miss";
            send(std::move(reply));
            return;
          }
          send(TileReply(request, format, std::move(result.tile), result.cache_hit));
        } catch (...) {
          // On a worker thread: nothing may escape, and the client gets an answer whatever happens.
          send(InternalError(request));
        }
      });
}

Api::CachedTileHit Api::FindCachedTile(std::string_view target,
                                       std::string_view accept_encoding) const {
  CachedTileHit hit;
  const auto format = TileTargetFormat(target);
  if (!format) return hit;
  const bool gzip = HasGzipRepresentation(*format) && AcceptsGzip(accept_encoding);
  hit.tile = tiles_.LookupCanonical(target, *format, gzip);
  hit.format = *format;
  hit.common_headers =
      HasGzipRepresentation(*format) ? common_header_lines_encoding_ : common_header_lines_;
  return hit;
}

Reply Api::TileReply(const RequestInfo& request, proto::Format format, CachedTilePtr tile,
                     bool cache_hit) const {
  Reply reply;
  reply.message.result(http::status::ok);
  reply.message.version(request.version);
  reply.message.keep_alive(request.keep_alive);
  const std::string_view body =
      request.method == http::verb::head ? std::string_view() : std::string_view(tile->bytes);
  reply.prerendered = Reply::Prerendered{
      HasGzipRepresentation(format) ? common_header_lines_encoding_ : common_header_lines_,
      tile->header_lines, body, body.empty() ? std::nullopt : tile->file};
  if (!cache_hit) reply.generation_micros = tile->generation_micros;
  reply.owner = std::move(tile);
  reply.cache = cache_hit ? "hit" : "miss";
  return reply;
}

Reply Api::Redirect(const RequestInfo& request, const std::string& canonical) const {
  Reply reply = TextReply(request, http::status::moved_permanently, "application/json",
                          Json{{"location", canonical}}.dump(), false);
  reply.message.set(http::field::location, canonical);
  reply.message.set(http::field::cache_control, kImmutable);
  return reply;
}

Reply Api::InternalError(const RequestInfo& request) const {
  return ErrorReply(request, http::status::internal_server_error, "internal",
                    "the request could not be answered");
}

}  // namespace planet::server
