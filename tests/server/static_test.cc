// Static files of the viewer from a configured web root, and no way out of it: no "..", no
// encoded slashes or NULs, no symbolic links, no hidden files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "test_client.h"

namespace planet::server::testing {
namespace {

namespace fs = std::filesystem;

void Write(const fs::path& file, const std::string& contents) {
  std::ofstream out(file, std::ios::binary);
  out << contents;
}

class StaticTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/planet-static-XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    base_ = pattern;
    const fs::path root = base_ / "root";
    fs::create_directories(root / "sub");
    Write(root / "index.html", index_);
    Write(root / "app.js", "console.log('planet');\n");
    Write(root / "big.css", std::string(5000, 'a') + "\n");
    Write(root / "data.bin", binary_);
    Write(root / "sub" / "index.html", "<p>sub</p>");
    Write(root / "sub" / "page.txt", "page");
    Write(root / ".hidden", "SECRET hidden");
    Write(root / "sub" / ".env", "SECRET env");
    Write(base_ / "secret.txt", "SECRET outside");
    fs::create_symlink("/etc/passwd", root / "passwd");
    fs::create_symlink("/etc", root / "etc");
    fs::create_symlink(base_ / "secret.txt", root / "secret.txt");
    fs::create_symlink(root / "index.html", root / "alias.html");
    fs::create_directory_symlink(base_, root / "up");
    ServerConfig config = TestConfig();
    config.web_root = root.string();
    server_ = StartServer(config);
    ASSERT_NE(server_, nullptr);
  }
  void TearDown() override {
    server_.reset();
    std::error_code ignored;
    fs::remove_all(base_, ignored);
  }
  uint16_t port() const { return server_->port(); }

  fs::path base_;
  const std::string index_ = "<!doctype html><title>viewer</title>";
  const std::string binary_ = std::string("\0\x01\x02\xff planet\0", 11);
  std::unique_ptr<Server> server_;
};

TEST_F(StaticTest, ServesFilesWithTheirTypes) {
  const struct {
    const char* target;
    const char* type;
    std::string body;
  } cases[] = {
      {"/", "text/html; charset=utf-8", index_},
      {"/index.html", "text/html; charset=utf-8", index_},
      {"/index.html?v=3", "text/html; charset=utf-8", index_},
      {"/app.js", "text/javascript; charset=utf-8", "console.log('planet');\n"},
      {"/data.bin", "application/octet-stream", binary_},
      {"/sub/", "text/html; charset=utf-8", "<p>sub</p>"},
      {"/sub/page.txt", "text/plain; charset=utf-8", "page"},
      {"/%61pp.js", "text/javascript; charset=utf-8", "console.log('planet');\n"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.target);
    const Response r = Fetch(port(), c.target);
    ASSERT_EQ(r.result_int(), 200u) << r.body();
    EXPECT_EQ(HeaderOf(r, "Content-Type"), c.type);
    EXPECT_TRUE(r.body() == c.body);
  }
  EXPECT_EQ(HeaderOf(Fetch(port(), "/index.html"), "Cache-Control"), "no-cache");
  EXPECT_EQ(HeaderOf(Fetch(port(), "/app.js"), "Cache-Control"), "public, max-age=3600");
  const Response head = Fetch(port(), "/app.js", {}, "HEAD");
  EXPECT_EQ(head.result_int(), 200u);
  EXPECT_EQ(HeaderOf(head, "Content-Length"), "23");
  EXPECT_TRUE(head.body().empty());
}

TEST_F(StaticTest, TextIsGzippedWhenAccepted) {
  const Response r = Fetch(port(), "/big.css", {{"Accept-Encoding", "gzip"}});
  ASSERT_EQ(r.result_int(), 200u);
  EXPECT_EQ(HeaderOf(r, "Content-Encoding"), "gzip");
  EXPECT_EQ(HeaderOf(r, "Vary"), "Accept-Encoding");
  EXPECT_EQ(Gunzip(r.body()), std::string(5000, 'a') + "\n");
  const Response bin = Fetch(port(), "/data.bin", {{"Accept-Encoding", "gzip"}});
  EXPECT_EQ(bin.count(http::field::content_encoding), 0u);
}

TEST_F(StaticTest, NothingOutsideTheRootIsReachable) {
  const struct {
    const char* target;
    unsigned status;
  } cases[] = {
      {"/../secret.txt", 400},
      {"/sub/../../secret.txt", 400},
      {"/sub/../index.html", 400},
      {"/%2e%2e/secret.txt", 400},
      {"/%2E%2E/secret.txt", 400},
      {"/.%2e/secret.txt", 400},
      {"/sub/%2e%2e/%2e%2e/secret.txt", 400},
      {"/..%2Fsecret.txt", 400},
      {"/..%2fsecret.txt", 400},
      {"/sub%2Fpage.txt", 400},
      {"/sub%2fpage.txt", 400},
      {"/%2e%2e%5csecret.txt", 400},  // encoded backslashes too
      {"/%5c..%5csecret.txt", 400},
      {"/index.html%00.js", 400},
      {"/%00", 400},
      {"/%zz", 400},
      {"/%4", 400},
      {"/index.html%", 400},
      {"//etc/passwd", 400},
      {"/sub//page.txt", 400},
      {"/passwd", 404},  // symbolic links, wherever they point
      {"/etc/passwd", 404},
      {"/secret.txt", 404},
      {"/alias.html", 404},
      {"/up/secret.txt", 404},
      {"/up/root/index.html", 404},
      {"/.hidden", 404},
      {"/%2ehidden", 404},
      {"/sub/.env", 404},
      {"/./index.html", 404},
      {"/sub/./page.txt", 404},
      {"/sub", 404},  // a directory is not a file
      {"/missing.html", 404},
      {"/sub/missing/", 404},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.target);
    const Response r = Fetch(port(), c.target);
    EXPECT_EQ(r.result_int(), c.status) << r.body();
    EXPECT_EQ(HeaderOf(r, "Content-Type"), "application/json");
    EXPECT_EQ(r.body().find("SECRET"), std::string::npos);
    EXPECT_EQ(r.body().find("root:"), std::string::npos);
    EXPECT_EQ(r.body().find("secret.txt"), std::string::npos);  // and no echo
  }
}

TEST_F(StaticTest, TheApiIsNotShadowedByFiles) {
  fs::create_directories(base_ / "root" / "v1" / "planets");
  Write(base_ / "root" / "v1" / "planets" / "0", "not the planet");
  Write(base_ / "root" / "healthz", "not health");
  EXPECT_EQ(HeaderOf(Fetch(port(), "/v1/planets/0"), "Content-Type"), "application/json");
  EXPECT_NE(Fetch(port(), "/healthz").body(), "not health");
}

TEST(StaticConfig, AWebRootThatIsNotADirectoryIsRefused) {
  ServerConfig config = TestConfig();
  config.web_root = "/etc/passwd";
  EXPECT_FALSE(Server::Start(config, QuietLogger()).ok());
  config.web_root = "/nonexistent/planet-web-root";
  EXPECT_FALSE(Server::Start(config, QuietLogger()).ok());
}

}  // namespace
}  // namespace planet::server::testing
