// The HTTP API (docs/api.md) as a function from a request to its reply, apart from the sockets:
// the session (http_session.cc) reads requests and writes replies; this decides what they say.
#pragma once

#include <boost/beast/http.hpp>
#include <functional>
#include <memory>
#include <string>

#include "planet/server/config.h"
#include "planet/server/metrics.h"
#include "planet/server/tile_service.h"

namespace planet::server {

namespace http = boost::beast::http;

// A response whose body is bytes owned elsewhere — a cached tile, shared, never copied — or by
// the reply itself. `owner` keeps them alive until the reply is written.
struct Reply {
  http::response<http::span_body<const char>> message;
  std::shared_ptr<const void> owner;
  const char* route = "invalid";  // for metrics and the log line
  const char* cache = "-";        // "hit" or "miss" for tiles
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
};
RequestInfo DescribeRequest(const http::request<http::empty_body>& request);

class Api {
 public:
  Api(const ServerConfig& config, TileService& tiles, Metrics& metrics);

  // Calls `send` exactly once: at once for most requests, from a worker thread for a cold tile
  // or planet. Never throws.
  void Handle(const RequestInfo& request, std::function<void(Reply)> send) const;

  // The error reply {"error": {"code", "message"}} for a status; HTTP status from its code.
  Reply ErrorReply(const RequestInfo& request, const Status& status) const;
  Reply ErrorReply(const RequestInfo& request, http::status code, const char* error_code,
                   const std::string& message) const;

 private:
  Reply TextReply(const RequestInfo& request, http::status code, const char* content_type,
                  std::string body, bool compressible) const;
  Reply JsonReply(const RequestInfo& request, const std::string& json, bool immutable) const;
  void HandleTile(const RequestInfo& request, const TileKey& key,
                  std::function<void(Reply)> send) const;
  void SendTile(const RequestInfo& request, const TileKey& key, const std::string& etag,
                bool gzip_variant, const TileResult& result,
                const std::function<void(Reply)>& send) const;
  Reply InternalError(const RequestInfo& request) const;
  void HandlePlanet(const RequestInfo& request, const PlanetKey& key,
                    std::function<void(Reply)> send) const;
  Reply StaticFile(const RequestInfo& request, const std::string& target_path) const;
  void AddCommonHeaders(const RequestInfo& request, Reply& reply) const;

  const ServerConfig& config_;
  TileService& tiles_;
  Metrics& metrics_;
};

}  // namespace planet::server
