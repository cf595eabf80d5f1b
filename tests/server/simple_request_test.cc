// The hit path's request recogniser against Beast's parser: whatever it accepts, Beast reads the
// same way (method, target, version, keep-alive, Accept-Encoding, size, no body, one Host); what
// it calls incomplete, Beast needs more of; and it refuses the unusual.
#include "simple_request.h"

#include <gtest/gtest.h>

#include <boost/beast/http.hpp>
#include <random>
#include <string>
#include <vector>

namespace planet::server {
namespace {

namespace http = boost::beast::http;

constexpr size_t kMaxHead = 16384;
constexpr size_t kMaxTarget = 2048;

SimpleParse Parse(std::string_view bytes, SimpleRequest& out) {
  return ParseSimpleRequest(bytes, kMaxHead, kMaxTarget, out);
}

// What Beast makes of `bytes`: whether the header is complete and error-free, and its message.
struct BeastResult {
  bool need_more = false;
  bool error = false;
  size_t consumed = 0;
  http::request<http::empty_body> message;
  bool done = false;  // the whole message (no body follows)
};
BeastResult BeastParse(std::string_view bytes) {
  BeastResult result;
  http::request_parser<http::empty_body> parser;
  parser.header_limit(kMaxHead);
  parser.eager(true);
  boost::beast::error_code ec;
  result.consumed = parser.put(boost::asio::buffer(bytes.data(), bytes.size()), ec);
  if (ec == http::error::need_more) {
    result.need_more = true;
  } else if (ec) {
    result.error = true;
  } else if (parser.is_header_done()) {
    result.done = parser.is_done();
    result.message = parser.release();
  } else {
    result.need_more = true;
  }
  return result;
}

// Checks the recogniser's verdict on `bytes` against Beast's; a failure names the bytes.
void ExpectAgreesWithBeast(const std::string& bytes) {
  SCOPED_TRACE(testing::Message() << "request: " << testing::PrintToString(bytes));
  SimpleRequest simple;
  const SimpleParse verdict = Parse(bytes, simple);
  const BeastResult beast = BeastParse(bytes);
  if (verdict == SimpleParse::kIncomplete) {
    EXPECT_TRUE(beast.need_more) << "Beast has a complete header or an error";
    return;
  }
  if (verdict != SimpleParse::kComplete) return;
  ASSERT_FALSE(beast.error);
  ASSERT_FALSE(beast.need_more);
  const auto& m = beast.message;
  EXPECT_TRUE(beast.done) << "Beast expects a body";
  EXPECT_EQ(beast.consumed, simple.size);
  EXPECT_EQ(m.method(), simple.head ? http::verb::head : http::verb::get);
  EXPECT_EQ(std::string_view(m.target().data(), m.target().size()), simple.target);
  EXPECT_EQ(m.version(), simple.version);
  EXPECT_EQ(m.keep_alive(), simple.keep_alive);
  const auto encoding = m[http::field::accept_encoding];
  EXPECT_EQ(std::string_view(encoding.data(), encoding.size()), simple.accept_encoding);
  EXPECT_EQ(m.count(http::field::host), simple.version == 10 ? m.count(http::field::host) : 1u);
  EXPECT_LE(m.count(http::field::host), 1u);
  EXPECT_EQ(m.count(http::field::content_length), 0u);
  EXPECT_FALSE(m.chunked());
  EXPECT_EQ(m.count(http::field::if_none_match), 0u);
  EXPECT_EQ(m.count(http::field::upgrade), 0u);
}

TEST(SimpleRequest, ReadsATileClientsRequest) {
  const std::string bytes =
      "GET /v1/planets/0/tiles/CTRLCTRLCT.fpt?depth=6 HTTP/1.1\r\nHost: 127.0.0.1:8080\r\n"
      "User-Agent: wrk\r\nAccept-Encoding: gzip, deflate\r\n\r\nGET /next";
  SimpleRequest r;
  ASSERT_EQ(Parse(bytes, r), SimpleParse::kComplete);
  EXPECT_FALSE(r.head);
  EXPECT_EQ(r.version, 11u);
  EXPECT_TRUE(r.keep_alive);
  EXPECT_EQ(r.target, "/v1/planets/0/tiles/CTRLCTRLCT.fpt?depth=6");
  EXPECT_EQ(r.accept_encoding, "gzip, deflate");
  EXPECT_EQ(r.size, bytes.size() - std::string_view("GET /next").size());
  ExpectAgreesWithBeast(bytes);
}

TEST(SimpleRequest, KeepAliveIsBeastsForBothVersions) {
  const struct {
    const char* request;
    bool keep_alive;
  } cases[] = {
      {"GET / HTTP/1.1\r\nHost: a\r\n\r\n", true},
      {"GET / HTTP/1.1\r\nHost: a\r\nConnection: close\r\n\r\n", false},
      {"GET / HTTP/1.1\r\nHost: a\r\nConnection: Keep-Alive, CLOSE\r\n\r\n", false},
      {"HEAD / HTTP/1.0\r\n\r\n", false},
      {"HEAD / HTTP/1.0\r\nconnection:keep-alive\r\n\r\n", true},
      {"GET / HTTP/1.0\r\nHost: a\r\nConnection: foo ,\tkeep-alive \r\n\r\n", true},
  };
  for (const auto& c : cases) {
    SimpleRequest r;
    ASSERT_EQ(Parse(c.request, r), SimpleParse::kComplete) << c.request;
    EXPECT_EQ(r.keep_alive, c.keep_alive) << c.request;
    ExpectAgreesWithBeast(c.request);
  }
}

TEST(SimpleRequest, LeavesEveryUnusualRequestToBeast) {
  const char* cases[] = {
      "POST / HTTP/1.1\r\nHost: a\r\n\r\n",
      "get / HTTP/1.1\r\nHost: a\r\n\r\n",
      "GET http://a/ HTTP/1.1\r\nHost: a\r\n\r\n",
      "GET * HTTP/1.1\r\nHost: a\r\n\r\n",
      "GET  / HTTP/1.1\r\nHost: a\r\n\r\n",
      "GET / HTTP/1.2\r\nHost: a\r\n\r\n",
      "GET / HTTP/2.0\r\nHost: a\r\n\r\n",
      "GET / HTTP/1.1\nHost: a\r\n\r\n",
      "GET / HTTP/1.1\r\nHost: a\n\r\n",
      "GET / HTTP/1.1\r\nHost: a\r\n\n",
      "GET / HTTP/1.1\r\n\r\n",                          // no Host
      "GET / HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n",    // two
      "GET / HTTP/1.1\r\nHost: a\r\n folded\r\n\r\n",    // obs-fold
      "GET / HTTP/1.1\r\nHost : a\r\n\r\n",              // space before the colon
      "GET / HTTP/1.1\r\nHost: a\r\nX-A: \xff\r\n\r\n",  // obs-text
      "GET / HTTP/1.1\r\nHost: a\r\nX-A: \x01\r\n\r\n",  // a control byte
      "GET /\x7f HTTP/1.1\r\nHost: a\r\n\r\n",
      "GET / HTTP/1.1\r\nHost: a\r\nContent-Length: 0\r\n\r\n",
      "GET / HTTP/1.1\r\nHost: a\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n",
      "GET / HTTP/1.1\r\nHost: a\r\nUpgrade: websocket\r\nConnection: upgrade\r\n\r\n",
      "GET / HTTP/1.1\r\nHost: a\r\nConnection: upgrade\r\n\r\n",
      "GET / HTTP/1.1\r\nHost: a\r\nExpect: 100-continue\r\n\r\n",
      "GET / HTTP/1.1\r\nHost: a\r\nIf-None-Match: \"x\"\r\n\r\n",
      "GET / HTTP/1.1\r\nHost: a\r\nConnection: close keep-alive\r\n\r\n",
      "GET / HTTP/1.1\r\nHost: a\r\nConnection: close,,x\r\n\r\n",
      "GET / HTTP/1.1\r\nHost: a\r\nConnection: close\r\nConnection: x\r\n\r\n",
      "GET / HTTP/1.1\r\nHost: a\r\nAccept-Encoding: gzip\r\nAccept-Encoding: br\r\n\r\n",
      "\r\nGET / HTTP/1.1\r\nHost: a\r\n\r\n",
  };
  for (const char* request : cases) {
    SimpleRequest r;
    EXPECT_EQ(Parse(request, r), SimpleParse::kOther) << testing::PrintToString(request);
  }
}

TEST(SimpleRequest, EveryPrefixOfASimpleRequestIsIncomplete) {
  const std::string bytes =
      "HEAD /v1/planets/7/tiles/C.glb?depth=6 HTTP/1.0\r\nAccept-Encoding:\t gzip \r\n"
      "Connection: keep-alive\r\nHost: h\r\n\r\n";
  for (size_t n = 0; n < bytes.size(); ++n) {
    SimpleRequest r;
    EXPECT_EQ(Parse(bytes.substr(0, n), r), SimpleParse::kIncomplete) << n;
    ExpectAgreesWithBeast(bytes.substr(0, n));
  }
  SimpleRequest r;
  EXPECT_EQ(Parse(bytes, r), SimpleParse::kComplete);
  ExpectAgreesWithBeast(bytes);
}

TEST(SimpleRequest, AHeadPastTheLimitIsTooLargeAndALongTargetIsOther) {
  const std::string long_target =
      "GET /" + std::string(kMaxTarget, 'a') + " HTTP/1.1\r\nHost: a\r\n\r\n";
  SimpleRequest r;
  EXPECT_EQ(Parse(long_target, r), SimpleParse::kOther);
  std::string at_limit = "GET / HTTP/1.1\r\nHost: a\r\nX: ";
  at_limit += std::string(kMaxHead - at_limit.size() - 4, 'x') + "\r\n\r\n";
  ASSERT_EQ(at_limit.size(), kMaxHead);
  EXPECT_EQ(Parse(at_limit, r), SimpleParse::kComplete);
  ExpectAgreesWithBeast(at_limit);
  std::string past_limit = at_limit;
  past_limit.insert(20, "x");
  EXPECT_EQ(Parse(past_limit, r), SimpleParse::kTooLarge);
  EXPECT_EQ(Parse(past_limit.substr(0, kMaxHead), r), SimpleParse::kTooLarge);
  EXPECT_EQ(Parse(past_limit.substr(0, kMaxHead - 1), r), SimpleParse::kIncomplete);
  // Past the limit, an unusual request is still Beast's (its 400 or 431).
  EXPECT_EQ(Parse("POST" + past_limit.substr(3), r), SimpleParse::kOther);
}

// Requests assembled from pieces, usual and unusual, then some bytes flipped: the recogniser's
// every kComplete and kIncomplete must agree with Beast.
TEST(SimpleRequest, AgreesWithBeastOnRandomRequests) {
  // Each piece is usual (first list) five times in six, else unusual.
  const std::vector<std::string> starts = {"GET ", "HEAD "};
  const std::vector<std::string> odd_starts = {"GET  ", "POST ", "get ", "GET\t", "HEAD", ""};
  const std::vector<std::string> targets = {"/v1/planets/0/tiles/CTRLCTRLCT.fpt?depth=6", "/",
                                            "/a%20b", "/~!$&'()*+,;=:@", "/?"};
  const std::vector<std::string> odd_targets = {"/a b",      "http://h/x", "/\x7f",
                                                "/\xc3\xa9", "",           "*"};
  const std::vector<std::string> versions = {" HTTP/1.1\r\n", " HTTP/1.0\r\n"};
  const std::vector<std::string> odd_versions = {" HTTP/1.1\n", " HTTP/1.2\r\n", " http/1.1\r\n",
                                                 " HTTP/1.1 \r\n"};
  const std::vector<std::string> headers = {"Host: a:8080\r\n",
                                            "host:a\r\n",
                                            "HOST:\r\n",
                                            "Connection: close\r\n",
                                            "Connection: keep-alive\r\n",
                                            "connection: Keep-Alive , close\r\n",
                                            "Accept-Encoding: gzip\r\n",
                                            "accept-encoding:  br, gzip;q=0.5 \t\r\n",
                                            "Accept-Encoding:\r\n",
                                            "Origin: https://example.com\r\n",
                                            "X-Empty:\r\n",
                                            "X-Tab:\tv\tw\t\r\n",
                                            "User-Agent: wrk\r\n",
                                            "X-Y: \"q,uo\"\r\n"};
  const std::vector<std::string> odd_headers = {"Connection: upgrade\r\n",
                                                "Connection:\r\n",
                                                "Connection: a b\r\n",
                                                "Content-Length: 0\r\n",
                                                "Content-Length: 5\r\n",
                                                "Transfer-Encoding: chunked\r\n",
                                                "Upgrade: websocket\r\n",
                                                "If-None-Match: \"a\"\r\n",
                                                "Expect: 100-continue\r\n",
                                                " folded\r\n",
                                                "Bad Name: v\r\n",
                                                "X-Colon : v\r\n",
                                                "X-Obs: \xe9\r\n",
                                                "X-Bare: a\rb\r\n",
                                                "X-Lf: a\n",
                                                ":\r\n"};
  std::mt19937_64 random(20261217);
  auto pick = [&](const std::vector<std::string>& usual, const std::vector<std::string>& odd) {
    const auto& from = std::uniform_int_distribution<int>(0, 5)(random) == 0 ? odd : usual;
    return from[std::uniform_int_distribution<size_t>(0, from.size() - 1)(random)];
  };
  int complete = 0, incomplete = 0;
  for (int round = 0; round < 20000; ++round) {
    std::string bytes =
        pick(starts, odd_starts) + pick(targets, odd_targets) + pick(versions, odd_versions);
    if (round % 4 != 0) bytes += "Host: h\r\n";
    const int count = std::uniform_int_distribution<int>(0, 4)(random);
    for (int h = 0; h < count; ++h) bytes += pick(headers, odd_headers);
    bytes += round % 7 == 0 ? "\n" : "\r\n";
    if (round % 4 == 1) {  // a flipped byte
      const size_t at = std::uniform_int_distribution<size_t>(0, bytes.size() - 1)(random);
      bytes[at] = static_cast<char>(std::uniform_int_distribution<int>(0, 255)(random));
    }
    if (round % 6 == 2) {  // cut short
      bytes.resize(std::uniform_int_distribution<size_t>(0, bytes.size())(random));
    }
    SimpleRequest r;
    const SimpleParse verdict = Parse(bytes, r);
    complete += verdict == SimpleParse::kComplete;
    incomplete += verdict == SimpleParse::kIncomplete;
    ExpectAgreesWithBeast(bytes);
    if (testing::Test::HasFailure()) return;
  }
  // The generator reaches both verdicts often (else this test could not fail).
  EXPECT_GT(complete, 1000);
  EXPECT_GT(incomplete, 500);
}

}  // namespace
}  // namespace planet::server
