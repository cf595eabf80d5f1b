// The plain GET or HEAD request of a tile client, recognised without Beast's parser (internal).
//
// Nearly every request a tile server sees is the same shape: a request line, a handful of
// headers, no body. The session answers those whose target is a cached tile straight from the
// bytes it has read (http_session.cc's hit path), as a static file server does, and gives every
// other request — anything unusual, whatever it is — to Beast's parser, which decides and
// answers it as before. So this recogniser may refuse freely; what it must never do is accept a
// request that Beast would read differently (tested byte for byte against Beast's parser,
// tests/server/simple_request_test.cc).
//
// Accepted, and nothing else:
//   "GET" or "HEAD", one space, an origin-form target ('/' then visible ASCII), one space,
//   "HTTP/1.1" or "HTTP/1.0", CRLF; then header lines "name:" OWS value OWS CRLF, the name a
//   token, the value visible ASCII, spaces and tabs; then CRLF. Exactly one Host for HTTP/1.1, at
//   most one for HTTP/1.0; at most one Connection (tokens only) and one Accept-Encoding; no
//   Content-Length, Transfer-Encoding, Upgrade, Expect or If-None-Match (those take Beast's way:
//   a body, a stream, a conditional reply); no bytes above 0x7E, no folded lines.
#pragma once

#include <cstddef>
#include <string_view>

namespace planet::server {

struct SimpleRequest {
  bool head = false;      // HEAD, else GET
  unsigned version = 11;  // 11 or 10
  // As Beast's keep_alive(): HTTP/1.1 unless "Connection: close", HTTP/1.0 only with
  // "Connection: keep-alive".
  bool keep_alive = true;
  std::string_view target;           // views into the parsed bytes
  std::string_view accept_encoding;  // empty when absent
  size_t size = 0;                   // bytes of the request, the blank line included
};

enum class SimpleParse {
  kComplete,    // `out` is the request at the start of the bytes
  kIncomplete,  // a simple request so far: more bytes are needed to tell
  kTooLarge,    // a simple request so far, but its head does not end within max_head_bytes
  kOther,       // not a simple request (or too large): Beast's parser decides
};

// Recognises the request at the start of `bytes`. A request line and headers longer than
// `max_head_bytes` are kTooLarge (the session answers 431 itself: Beast's parser applies its
// header limit to what it has not consumed yet, so a head that arrives in pieces could pass it);
// a target longer than `max_target_bytes` is kOther (answered 414).
SimpleParse ParseSimpleRequest(std::string_view bytes, size_t max_head_bytes,
                               size_t max_target_bytes, SimpleRequest& out);

}  // namespace planet::server
