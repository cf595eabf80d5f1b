#include "http_util.h"

#include <cctype>
#include <vector>

namespace planet::server {

namespace {

// The items of a comma-separated header list, without the spaces around them.
std::vector<std::string_view> ListItems(std::string_view header) {
  std::vector<std::string_view> items;
  size_t start = 0;
  while (start < header.size()) {
    size_t end = header.find(',', start);
    if (end == std::string_view::npos) end = header.size();
    std::string_view item = header.substr(start, end - start);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    items.push_back(item);
    start = end + 1;
  }
  return items;
}

bool StartsWithNoCase(std::string_view text, std::string_view prefix) {
  if (text.size() < prefix.size()) return false;
  for (size_t i = 0; i < prefix.size(); ++i) {
    const char c = text[i];
    if ((c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c) != prefix[i]) return false;
  }
  return true;
}

}  // namespace

bool AcceptsGzip(std::string_view header) {
  for (std::string_view item : ListItems(header)) {
    const size_t semicolon = item.find(';');
    std::string_view coding = item.substr(0, semicolon);
    while (!coding.empty() && coding.back() == ' ') coding.remove_suffix(1);
    if (coding == "gzip" || coding == "*") {
      if (semicolon == std::string_view::npos) return true;
      std::string_view params = item.substr(semicolon + 1);
      std::string compact;
      for (char c : params)
        if (c != ' ') compact += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      return compact != "q=0" && compact != "q=0.0" && compact != "q=0.00" && compact != "q=0.000";
    }
  }
  return false;
}

void AppendVary(http::response<http::span_body<const char>>& message, std::string_view token) {
  const std::string current(message[http::field::vary]);
  if (current.empty()) {
    message.set(http::field::vary, std::string(token));
  } else if (current.find(token) == std::string::npos) {
    message.set(http::field::vary, current + ", " + std::string(token));
  }
}

void SetBody(const RequestInfo& request, Reply& reply, std::string_view body) {
  auto& m = reply.message;
  if (m.result() == http::status::no_content || m.result() == http::status::not_modified) {
    // No content, so neither its length nor its type: a 304's headers update the cached
    // response's, and a 204 must not have a Content-Length (RFC 9110 §8.6, §15.4.5).
    m.erase(http::field::content_type);
    m.erase(http::field::content_length);
    m.body() = http::span_body<const char>::value_type();
    return;
  }
  if (request.method == http::verb::head) {
    m.body() = http::span_body<const char>::value_type();
    m.content_length(body.size());
  } else {
    m.body() = http::span_body<const char>::value_type(body.data(), body.size());
    m.content_length(body.size());
  }
}

// "a, b, c" comparison of an If-None-Match list against one strong ETag.
bool EtagMatches(std::string_view header, std::string_view etag) {
  for (std::string_view item : ListItems(header)) {
    if (item.substr(0, 2) == "W/") item.remove_prefix(2);  // weak comparison for If-None-Match
    if (item == "*" || item == etag) return true;
  }
  return false;
}

const char* RequestFramingError(http::request<http::empty_body>& request) {
  // §6.1: a coding other than a final chunked leaves the body's length unknown, and whatever
  // follows could be read as another request (request smuggling).
  if (request.count(http::field::transfer_encoding) > 0 && !request.chunked()) {
    return "unsupported Transfer-Encoding";
  }
  // §3.2: exactly one Host in HTTP/1.1, at most one in HTTP/1.0.
  const size_t hosts = request.count(http::field::host);
  if (hosts > 1 || (hosts == 0 && request.version() >= 11)) {
    return "an HTTP/1.1 request needs exactly one Host header";
  }
  const std::string_view target(request.target().data(), request.target().size());
  for (std::string_view scheme : {std::string_view("http://"), std::string_view("https://")}) {
    if (!StartsWithNoCase(target, scheme)) continue;
    const std::string_view rest = target.substr(scheme.size());
    const size_t path = rest.find_first_of("/?#");
    if (path == 0) return "an absolute-form target needs a host";
    if (path == std::string_view::npos) {
      request.target("/");
    } else if (rest[path] == '/') {
      request.target(std::string(rest.substr(path)));
    } else {
      std::string origin = "/";
      origin.append(rest.substr(path));
      request.target(origin);
    }
    break;
  }
  return nullptr;
}

}  // namespace planet::server
