// The request log: one line per request, in text or JSON, with method, target, status, bytes,
// microseconds, route and cache outcome, and the generation's time for a tile made for the
// request; untrusted targets never break a line.
#include <gtest/gtest.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <mutex>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "test_client.h"

namespace planet::server {
namespace {

using namespace testing;

// A log sink into a string that can be read while the server writes to it: both under the sink's
// mutex (reading an ostream_sink's stream would race with the writers).
class StringSink : public spdlog::sinks::base_sink<std::mutex> {
 public:
  std::string Text() {
    std::lock_guard lock(mutex_);
    return text_;
  }

 protected:
  void sink_it_(const spdlog::details::log_msg& message) override {
    spdlog::memory_buf_t formatted;
    formatter_->format(message, formatted);
    text_.append(formatted.data(), formatted.size());
  }
  void flush_() override {}

 private:
  std::string text_;
};

// A server whose request log goes to a string.
class LogTest : public ::testing::Test {
 protected:
  void Start(LogFormat format) {
    sink_->set_pattern("%v");
    auto logger = std::make_shared<spdlog::logger>("log-test", sink_);
    logger->set_level(spdlog::level::info);
    ServerConfig config = TestConfig();
    config.address = "127.0.0.1";
    config.port = 0;
    auto server = Server::Start(config, logger, format);
    ASSERT_TRUE(server.ok()) << server.status().ToString();
    server_ = std::move(*server);
  }

  // The log's lines once it has at least `n` that contain `needle`. The line is written after the
  // reply, so it may trail the client's read by a moment: waited for, up to 10 s.
  std::vector<std::string> LinesOnceThere(size_t n, const std::string& needle) {
    for (int i = 0; i < 1000; ++i) {
      std::vector<std::string> lines;
      {
        std::istringstream text(sink_->Text());
        for (std::string line; std::getline(text, line);) {
          if (line.find(needle) != std::string::npos) lines.push_back(line);
        }
      }
      if (lines.size() >= n) return lines;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "fewer than " << n << " lines with " << needle << " in:\n" << sink_->Text();
    return {};
  }

  uint16_t port() const { return server_->port(); }

  const std::shared_ptr<StringSink> sink_ = std::make_shared<StringSink>();
  std::unique_ptr<Server> server_;
};

TEST_F(LogTest, TextLinesTellMethodTargetStatusBytesTimeRouteAndCache) {
  Start(LogFormat::kText);
  const std::string tile = "/v1/planets/0/tiles/CT.fpt?depth=2";
  const Response cold = Fetch(port(), tile);
  ASSERT_EQ(cold.result_int(), 200u);
  ASSERT_EQ(Fetch(port(), tile).result_int(), 200u);
  ASSERT_EQ(Fetch(port(), "/nowhere").result_int(), 404u);
  const auto lines = LinesOnceThere(2, tile);
  ASSERT_EQ(lines.size(), 2u);
  const std::regex miss(
      "GET /v1/planets/0/tiles/CT\\.fpt\\?depth=2 200 ([0-9]+)B [0-9]+us tile "
      "cache=miss gen=[0-9]+us");
  const std::regex hit(
      "GET /v1/planets/0/tiles/CT\\.fpt\\?depth=2 200 ([0-9]+)B [0-9]+us tile "
      "cache=hit");
  std::smatch m;
  ASSERT_TRUE(std::regex_match(lines[0], m, miss)) << lines[0];
  // The bytes written: headers and body.
  EXPECT_GT(std::stoul(m[1]), cold.body().size());
  EXPECT_TRUE(std::regex_match(lines[1], hit)) << lines[1];  // a hit took no generation
  const auto not_found = LinesOnceThere(1, "/nowhere");
  ASSERT_EQ(not_found.size(), 1u);
  EXPECT_TRUE(std::regex_match(not_found[0], std::regex("GET /nowhere 404 [0-9]+B [0-9]+us [a-z]+ "
                                                        "cache=-")))
      << not_found[0];
}

TEST_F(LogTest, JsonLinesParseAndCarryTheSameFields) {
  Start(LogFormat::kJson);
  const std::string tile = "/v1/planets/0/tiles/CR.glb?depth=2";
  ASSERT_EQ(Fetch(port(), tile).result_int(), 200u);
  ASSERT_EQ(Fetch(port(), tile, {}, "HEAD").result_int(), 200u);
  const auto lines = LinesOnceThere(2, "CR.glb");
  ASSERT_EQ(lines.size(), 2u);
  const auto first = nlohmann::json::parse(lines[0], nullptr, false);
  const auto second = nlohmann::json::parse(lines[1], nullptr, false);
  ASSERT_FALSE(first.is_discarded()) << lines[0];
  ASSERT_FALSE(second.is_discarded()) << lines[1];
  EXPECT_EQ(first["method"], "GET");
  EXPECT_EQ(first["target"], tile);
  EXPECT_EQ(first["status"], 200);
  EXPECT_GT(first["bytes"].get<int>(), 0);
  EXPECT_GE(first["us"].get<int>(), first["gen_us"].get<int>());  // the request includes it
  EXPECT_EQ(first["route"], "tile");
  EXPECT_EQ(first["cache"], "miss");
  EXPECT_EQ(second["method"], "HEAD");
  EXPECT_EQ(second["cache"], "hit");
  EXPECT_FALSE(second.contains("gen_us"));
}

TEST_F(LogTest, HostileTargetsStayOneWellFormedLine) {
  Start(LogFormat::kJson);
  // Quotes, backslashes and a very long target: escaped and cut, the line still parses.
  const std::string target = "/v1/\"x\\\"}" + std::string(600, 'a');
  ASSERT_EQ(Fetch(port(), target).result_int(), 404u);
  const auto lines = LinesOnceThere(1, "\"status\":404");
  ASSERT_EQ(lines.size(), 1u);
  const auto line = nlohmann::json::parse(lines[0], nullptr, false);
  ASSERT_FALSE(line.is_discarded()) << lines[0];
  const std::string logged = line["target"];
  EXPECT_EQ(logged.rfind("/v1/\"x\\\"}", 0), 0u) << logged;
  EXPECT_LT(logged.size(), 300u);
}

}  // namespace
}  // namespace planet::server
