// Small HTTP helpers shared by the routes.
#pragma once

#include <boost/beast/http.hpp>
#include <string>
#include <string_view>

#include "api.h"

namespace planet::server {

// Whether an Accept-Encoding header admits gzip (and does not refuse it with q=0).
bool AcceptsGzip(std::string_view accept_encoding);

// Whether an If-None-Match header ("a, b, c", weak or strong, or "*") names a strong ETag.
bool EtagMatches(std::string_view header, std::string_view etag);

// Adds a token to the Vary header.
void AppendVary(http::response<http::span_body<const char>>& message, std::string_view token);

// What RFC 9112 asks of a request and Beast's parser leaves to the server: the message of the
// 400 to answer (and close), or null. An absolute-form target ("http://host/healthz", §3.2.2)
// is rewritten to its origin form ("/healthz"); the authority is not checked against the Host.
const char* RequestFramingError(http::request<http::empty_body>& request);

// Sets the body (none for HEAD, with the GET's Content-Length; none, and no Content-Length or
// Content-Type, for 204 and 304).
void SetBody(const RequestInfo& request, Reply& reply, std::string_view body);

}  // namespace planet::server
