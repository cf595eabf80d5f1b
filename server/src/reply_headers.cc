// The reply header table: the common headers, a tile's own, and their two renderings.
#include "reply_headers.h"

#include "gzip.h"
#include "planet/proto/formats.h"
#include "planet/proto/numbers.h"

namespace planet::server {
namespace {

// The headers a cross-origin script may read. With `Access-Control-Allow-Origin: *` no request
// carries credentials, and for those `*` exposes every header (the Fetch standard): 195 bytes
// less on every reply. A named origin allows credentials, for which `*` is only a name: the list.
constexpr const char* kExposedHeaders =
    "ETag, X-Planet-Path, X-Planet-Depth, X-Planet-Bounding-Sphere, X-Planet-Height-Range, "
    "X-Planet-Geometric-Error, X-Planet-Position-Step, X-Planet-Format-Version";

std::string Numbers(std::initializer_list<double> values) {
  std::string out;
  bool first = true;
  for (double v : values) {
    if (!first) out += ',';
    first = false;
    proto::AppendJsonDouble(out, v);
  }
  return out;
}

}  // namespace

std::string RenderHeaderLines(const HeaderList& headers) {
  std::string out;
  out.reserve(512);
  for (const auto& [name, value] : headers)
    out.append(name).append(": ").append(value).append("\r\n");
  return out;
}

void SetHeaders(const HeaderList& headers, http::fields& message) {
  for (const auto& [name, value] : headers) {
    message.set(boost::beast::string_view(name.data(), name.size()), value);
  }
}

HeaderList CommonHeaders(const ServerConfig& config, bool vary_accept_encoding) {
  HeaderList out = {{"Server", "planet-server"}};
  const bool cors = !config.cors_origin.empty();
  const bool vary_origin = cors && config.cors_origin != "*";
  if (cors) {
    out.emplace_back("Access-Control-Allow-Origin", config.cors_origin);
    out.emplace_back("Access-Control-Expose-Headers", vary_origin ? kExposedHeaders : "*");
  }
  if (vary_accept_encoding) {
    out.emplace_back("Vary", vary_origin ? "Accept-Encoding, Origin" : "Accept-Encoding");
  } else if (vary_origin) {
    out.emplace_back("Vary", "Origin");
  }
  return out;
}

HeaderList TileHeaders(const TileKey& key, const proto::TileFacts& facts, size_t content_length,
                       bool gzip) {
  HeaderList out = {
      {"Content-Type", std::string(proto::FormatMediaType(key.format))},
      {"Content-Length", std::to_string(content_length)},
      {"ETag", gzip ? TileGzipEtag(key) : TileEtag(key)},
      {"Cache-Control", kImmutable},
  };
  if (gzip) out.emplace_back("Content-Encoding", "gzip");
  out.emplace_back("X-Planet-Path", proto::PathToken(key.path));
  out.emplace_back("X-Planet-Depth", std::to_string(key.depth));
  out.emplace_back("X-Planet-Bounding-Sphere",
                   Numbers({facts.center[0], facts.center[1], facts.center[2], facts.radius}));
  out.emplace_back("X-Planet-Height-Range", Numbers({facts.min_height, facts.max_height}));
  out.emplace_back("X-Planet-Geometric-Error", Numbers({facts.geometric_error}));
  out.emplace_back("X-Planet-Position-Step", Numbers({facts.position_step}));
  out.emplace_back("X-Planet-Format-Version", std::to_string(FormatVersion(key)));
  return out;
}

std::string RenderTileHeaderLines(const TileKey& key, const CachedTile& tile) {
  return RenderHeaderLines(TileHeaders(key, tile.facts, tile.bytes.size(), tile.gzip));
}

std::array<boost::asio::const_buffer, 4> PrerenderedHead(bool http10, bool keep_alive,
                                                         std::string_view common_headers,
                                                         std::string_view headers) {
  const std::string_view connection = keep_alive
                                          ? (http10 ? "Connection: keep-alive\r\n\r\n" : "\r\n")
                                          : (http10 ? "\r\n" : "Connection: close\r\n\r\n");
  const std::string_view status_line = http10 ? "HTTP/1.0 200 OK\r\n" : kOkStatusLine;
  return {boost::asio::buffer(status_line.data(), status_line.size()),
          boost::asio::buffer(common_headers.data(), common_headers.size()),
          boost::asio::buffer(headers.data(), headers.size()),
          boost::asio::buffer(connection.data(), connection.size())};
}

std::string KeepAliveHead(std::string_view common_headers, std::string_view headers) {
  std::string out;
  for (const auto& piece :
       PrerenderedHead(/*http10=*/false, /*keep_alive=*/true, common_headers, headers)) {
    out.append(static_cast<const char*>(piece.data()), piece.size());
  }
  return out;
}

std::function<std::string(const TileKey&, const CachedTile&)> ReplyHead(const ServerConfig& config,
                                                                        size_t min_body_bytes) {
  // The common header lines as the session gets them from the Api (Api::FindCachedTile).
  std::array<std::string, 2> common = {RenderHeaderLines(CommonHeaders(config, false)),
                                       RenderHeaderLines(CommonHeaders(config, true))};
  return [common = std::move(common), min_body_bytes](const TileKey& key,
                                                      const CachedTile& tile) -> std::string {
    if (tile.bytes.size() < min_body_bytes) return {};
    return KeepAliveHead(common[HasGzipRepresentation(key.format)], tile.header_lines);
  };
}

}  // namespace planet::server
