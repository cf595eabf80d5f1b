// The HTTP API (docs/api.md) as a function from a request to its reply, apart from the sockets:
// the session (http_session.cc) reads requests and writes replies; this decides what they say.
#pragma once

#include <boost/beast/http.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "metrics.h"
#include "planet/server/config.h"
#include "reply_headers.h"
#include "tile_service.h"

namespace planet::server {

namespace http = boost::beast::http;

// A response whose body is bytes owned elsewhere — a cached tile, shared, never copied — or by
// the reply itself. `owner` keeps them alive until the reply is written.
struct Reply {
  http::response<http::span_body<const char>> message;
  std::shared_ptr<const void> owner;
  // A pre-rendered 200 reply (a cached tile, reply_headers.h): the session writes the status line,
  // these header blocks, its Connection header, the blank line and `body` as one buffer sequence
  // instead of serialising `message` (whose status, version and keep-alive still apply). The
  // views point into the Api and into `owner`.
  struct Prerendered {
    std::string_view common_headers;  // Server, CORS, Vary: from the Api
    std::string_view headers;         // the tile's own, ending in CRLF
    std::string_view body;            // empty for HEAD
    // Where `body` is in send memory's file: the session may send it with sendfile(2).
    std::optional<SendMemory::FileRange> body_file;
  };
  std::optional<Prerendered> prerendered;
  const char* route = "invalid";   // for metrics and the log line
  const char* cache = "-";         // "hit" or "miss" for tiles
  int64_t generation_micros = -1;  // a tile generated for this request: how long that took
};

// What a handler needs of a request (copied, so the session may read the next one meanwhile).
struct RequestInfo {
  http::verb method = http::verb::unknown;
  std::string method_text;
  std::string target;
  unsigned version = 11;
  bool keep_alive = true;
  std::string if_none_match;
  std::string accept_encoding;
  std::string origin;
  std::string preflight_method;   // Access-Control-Request-Method
  std::string preflight_headers;  // Access-Control-Request-Headers
  std::string body;               // POST heights only (query_routes.h); empty otherwise
};
RequestInfo DescribeRequest(const http::request<http::empty_body>& request);

// The planet metadata document of GET /v1/planets/{seed} (docs/api.md §4).
std::string PlanetJsonText(const proto::PlanetInfo& info, const PlanetKey& key);

class Api {
 public:
  Api(const ServerConfig& config, TileService& tiles, Metrics& metrics);

  // Calls `send` exactly once: at once for most requests, from a worker thread for a cold tile
  // or planet. Never throws.
  void Handle(const RequestInfo& request, std::function<void(Reply)> send) const;

  // A tile in the cache asked for by its canonical target, as Handle answers a GET or HEAD of it
  // without If-None-Match: the cached representation for `accept_encoding` (a counted hit) and
  // the common header lines of its reply (Reply::Prerendered). A null tile when only Handle can
  // answer: not a tile's target, not canonical, not cached. Thread-safe; for the session's hit
  // path (http_session.h), which writes the reply itself.
  struct CachedTileHit {
    CachedTilePtr tile;
    std::string_view common_headers;
    proto::Format format = proto::Format::kGlb;
  };
  CachedTileHit FindCachedTile(std::string_view target, std::string_view accept_encoding) const;

  // The error reply {"error": {"code", "message"}} for a status; HTTP status from its code.
  Reply ErrorReply(const RequestInfo& request, const Status& status) const;
  Reply ErrorReply(const RequestInfo& request, http::status code, const char* error_code,
                   const std::string& message) const;

 private:
  friend class QueryRoutes;  // the query routes (server/src/query_routes.h) answer alike
  Reply TextReply(const RequestInfo& request, http::status code, const char* content_type,
                  std::string body, bool compressible) const;
  Reply JsonReply(const RequestInfo& request, const std::string& json, bool immutable) const;
  void HandleTile(const RequestInfo& request, const TileKey& key,
                  std::function<void(Reply)> send) const;
  Reply TileReply(const RequestInfo& request, proto::Format format, CachedTilePtr tile,
                  bool cache_hit) const;
  Reply InternalError(const RequestInfo& request) const;
  Reply Redirect(const RequestInfo& request, const std::string& canonical) const;
  // The tileset routes (tileset_routes.cc): answers and returns true when the target is one of
  // theirs, else returns false and sends nothing.
  bool HandleTileset(const RequestInfo& request, const std::function<void(Reply)>& send) const;
  void HandlePlanet(const RequestInfo& request, const PlanetKey& key,
                    std::function<void(Reply)> send) const;
  Reply StaticFile(const RequestInfo& request, const std::string& target_path) const;
  void AddCommonHeaders(const RequestInfo& request, Reply& reply) const;

  const ServerConfig& config_;
  const HeaderList common_headers_;                 // what AddCommonHeaders sets
  const std::string common_header_lines_;           // the same, for pre-rendered replies
  const std::string common_header_lines_encoding_;  // and with Vary: Accept-Encoding
  TileService& tiles_;
  Metrics& metrics_;
};

}  // namespace planet::server
