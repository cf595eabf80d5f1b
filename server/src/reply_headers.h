// The HTTP reply headers (internal): one table of the headers every reply carries and of a tile
// reply's own, which feeds both ways a reply is written — set on a Beast message, or rendered
// once as text. A tile's headers depend only on the tile and its representation, so they are
// rendered when the tile enters the cache; a hit then writes a fixed status line, the common
// block, the tile's lines and the shared bytes as one buffer sequence, the way a static file
// server writes a header template (http_session.cc).
#pragma once

#include <array>
#include <boost/asio/buffer.hpp>
#include <boost/beast/http.hpp>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "planet/proto/tile.h"
#include "planet/server/config.h"
#include "request.h"
#include "tile_cache.h"

namespace planet::server {

namespace http = boost::beast::http;

// Cache-Control of what never changes: tiles, neighbours, planets, their redirects.
inline constexpr const char* kImmutable = "public, max-age=31536000, immutable";

// Header fields in the order they are written: (name, value).
using HeaderList = std::vector<std::pair<std::string_view, std::string>>;

// "Name: value\r\n" for each header.
std::string RenderHeaderLines(const HeaderList& headers);
// Sets each header on `message`, replacing any of the same name.
void SetHeaders(const HeaderList& headers, http::fields& message);

// The headers every reply carries under `config`: Server, the CORS headers and Vary: Origin
// (for a configured origin other than *). `vary_accept_encoding`: for a reply that has a gzip
// representation, whose Vary names Accept-Encoding first.
HeaderList CommonHeaders(const ServerConfig& config, bool vary_accept_encoding);

// The tile's own headers of a 200 reply: Content-Type, Content-Length (of `content_length`
// bytes), ETag (TileEtag, or TileGzipEtag when `gzip`), Cache-Control, Content-Encoding when
// `gzip`, and the tile facts (X-Planet-*). Not: the status line, the common headers and
// Connection, which depend on the server or the request.
HeaderList TileHeaders(const TileKey& key, const proto::TileFacts& facts, size_t content_length,
                       bool gzip);

// The pre-rendered TileHeaders of a cached representation of the tile `key` (its header_lines,
// as TileService::Options::render_headers), each line ending in CRLF.
std::string RenderTileHeaderLines(const TileKey& key, const CachedTile& tile);

// The status line of a 200 reply to an HTTP/1.1 request.
inline constexpr std::string_view kOkStatusLine = "HTTP/1.1 200 OK\r\n";

// The head of a pre-rendered 200 reply: status line, the common and the tile's header lines, the
// Connection header (HTTP/1.1 keeps alive unless told, HTTP/1.0 closes unless told) and the
// blank line. Views of static text and of the arguments.
std::array<boost::asio::const_buffer, 4> PrerenderedHead(bool http10, bool keep_alive,
                                                         std::string_view common_headers,
                                                         std::string_view headers);

// The head a keep-alive HTTP/1.1 GET of a tile gets (PrerenderedHead's bytes), given that
// request's common header lines.
std::string KeepAliveHead(std::string_view common_headers, std::string_view headers);

// TileService::Options::reply_head for a server of `config`: for a body of `min_body_bytes` or
// more, the KeepAliveHead the hit path sends before it, kept with the body so that such a reply
// goes out whole by reference (CachedTile::reply); nothing for a smaller body, which is copied
// into the socket with its head.
std::function<std::string(const TileKey&, const CachedTile&)> ReplyHead(const ServerConfig& config,
                                                                        size_t min_body_bytes);

}  // namespace planet::server
