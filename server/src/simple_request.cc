// The recogniser of simple_request.h: one pass over the request line and the header lines,
// refusing (kOther) at the first thing outside the plain shape.
#include "simple_request.h"

#include <array>

namespace planet::server {
namespace {

// RFC 9110 §5.6.2 tchar.
constexpr std::array<bool, 256> kTokenChars = [] {
  std::array<bool, 256> table{};
  for (int c = '0'; c <= '9'; ++c) table[c] = true;
  for (int c = 'a'; c <= 'z'; ++c) table[c] = true;
  for (int c = 'A'; c <= 'Z'; ++c) table[c] = true;
  for (char c : std::string_view("!#$%&'*+-.^_`|~")) table[static_cast<unsigned char>(c)] = true;
  return table;
}();

bool IsToken(char c) { return kTokenChars[static_cast<unsigned char>(c)]; }
bool IsVisible(char c) { return c > 0x20 && c < 0x7F; }
bool IsSpace(char c) { return c == ' ' || c == '\t'; }

// `text` equals `lower` (lower-case) ignoring ASCII case.
bool EqualsNoCase(std::string_view text, std::string_view lower) {
  if (text.size() != lower.size()) return false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if ((c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c) != lower[i]) return false;
  }
  return true;
}

std::string_view TrimSpaces(std::string_view text) {
  while (!text.empty() && IsSpace(text.front())) text.remove_prefix(1);
  while (!text.empty() && IsSpace(text.back())) text.remove_suffix(1);
  return text;
}

// A Connection value of the strict form token *( OWS "," OWS token ): which of close,
// keep-alive and upgrade it names; false when it is not of that form.
struct ConnectionTokens {
  bool close = false, keep_alive = false, upgrade = false;
};
bool ParseConnection(std::string_view value, ConnectionTokens& out) {
  size_t i = 0;
  for (;;) {
    const size_t start = i;
    while (i < value.size() && IsToken(value[i])) ++i;
    if (i == start) return false;
    const std::string_view token = value.substr(start, i - start);
    out.close |= EqualsNoCase(token, "close");
    out.keep_alive |= EqualsNoCase(token, "keep-alive");
    out.upgrade |= EqualsNoCase(token, "upgrade");
    while (i < value.size() && IsSpace(value[i])) ++i;
    if (i == value.size()) return true;
    if (value[i] != ',') return false;
    ++i;
    while (i < value.size() && IsSpace(value[i])) ++i;
  }
}

// A line's end: the index of its CR, npos when the bytes end first (incomplete), or `bad` when
// a byte of the line is outside what `allowed` takes or the CR is not followed by LF.
constexpr size_t kBad = std::string_view::npos - 1;
template <class Allowed>
size_t LineEnd(std::string_view bytes, size_t from, Allowed allowed) {
  for (size_t i = from; i < bytes.size(); ++i) {
    const char c = bytes[i];
    if (c == '\r') {
      if (i + 1 == bytes.size()) return std::string_view::npos;
      return bytes[i + 1] == '\n' ? i : kBad;
    }
    if (!allowed(c)) return kBad;
  }
  return std::string_view::npos;
}

}  // namespace

SimpleParse ParseSimpleRequest(std::string_view bytes, size_t max_head_bytes,
                               size_t max_target_bytes, SimpleRequest& out) {
  // Only the first max_head_bytes can hold the head: a simple request still unfinished there is
  // too large.
  const bool truncated = bytes.size() >= max_head_bytes;
  if (truncated) bytes = bytes.substr(0, max_head_bytes);
  const SimpleParse more = truncated ? SimpleParse::kTooLarge : SimpleParse::kIncomplete;

  // The request line.
  size_t i;
  constexpr std::string_view kGet = "GET /", kHead = "HEAD /";
  if (bytes.substr(0, kGet.size()) == kGet.substr(0, bytes.size()) && bytes.size() < kGet.size()) {
    return more;
  }
  if (bytes.substr(0, kHead.size()) == kHead.substr(0, bytes.size()) &&
      bytes.size() < kHead.size()) {
    return more;
  }
  if (bytes.substr(0, kGet.size()) == kGet) {
    out.head = false;
    i = kGet.size() - 1;
  } else if (bytes.substr(0, kHead.size()) == kHead) {
    out.head = true;
    i = kHead.size() - 1;
  } else {
    return SimpleParse::kOther;
  }
  const size_t target_start = i;
  while (i < bytes.size() && IsVisible(bytes[i])) ++i;
  if (i == bytes.size()) return more;
  if (bytes[i] != ' ') return SimpleParse::kOther;
  out.target = bytes.substr(target_start, i - target_start);
  if (out.target.size() > max_target_bytes) return SimpleParse::kOther;
  ++i;
  constexpr std::string_view kVersion11 = "HTTP/1.1\r\n", kVersion10 = "HTTP/1.0\r\n";
  const std::string_view version = bytes.substr(i, kVersion11.size());
  if (version.size() < kVersion11.size()) {
    if (version == kVersion11.substr(0, version.size()) ||
        version == kVersion10.substr(0, version.size())) {
      return more;
    }
    return SimpleParse::kOther;
  }
  if (version == kVersion11) {
    out.version = 11;
  } else if (version == kVersion10) {
    out.version = 10;
  } else {
    return SimpleParse::kOther;
  }
  i += kVersion11.size();

  // The header lines, up to the blank line.
  int hosts = 0, connections = 0, encodings = 0;
  ConnectionTokens connection;
  out.accept_encoding = {};
  for (;;) {
    if (i == bytes.size()) return more;
    if (bytes[i] == '\r') {
      if (i + 1 == bytes.size()) return more;
      if (bytes[i + 1] != '\n') return SimpleParse::kOther;
      i += 2;
      break;
    }
    const size_t name_start = i;
    while (i < bytes.size() && IsToken(bytes[i])) ++i;
    if (i == bytes.size()) return more;
    if (i == name_start || bytes[i] != ':') return SimpleParse::kOther;  // folds, spaces, junk
    const std::string_view name = bytes.substr(name_start, i - name_start);
    const size_t value_start = i + 1;
    const size_t end =
        LineEnd(bytes, value_start, [](char c) { return IsVisible(c) || IsSpace(c); });
    if (end == kBad) return SimpleParse::kOther;
    if (end == std::string_view::npos) return more;
    const std::string_view value = TrimSpaces(bytes.substr(value_start, end - value_start));
    i = end + 2;
    if (EqualsNoCase(name, "host")) {
      ++hosts;
    } else if (EqualsNoCase(name, "connection")) {
      if (++connections > 1 || !ParseConnection(value, connection)) return SimpleParse::kOther;
    } else if (EqualsNoCase(name, "accept-encoding")) {
      if (++encodings > 1) return SimpleParse::kOther;
      out.accept_encoding = value;
    } else if (EqualsNoCase(name, "content-length") || EqualsNoCase(name, "transfer-encoding") ||
               EqualsNoCase(name, "upgrade") || EqualsNoCase(name, "expect") ||
               EqualsNoCase(name, "if-none-match")) {
      return SimpleParse::kOther;
    }
  }
  if (hosts > 1 || (hosts == 0 && out.version == 11) || connection.upgrade) {
    return SimpleParse::kOther;
  }
  out.keep_alive = out.version == 11 ? !connection.close : connection.keep_alive;
  out.size = i;
  return SimpleParse::kComplete;
}

}  // namespace planet::server
