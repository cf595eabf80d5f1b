// The planet-client binary end to end: a short flight's summary line, and its errors.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "server_fixture.h"

namespace planet::client {
namespace {

using namespace testing;  // NOLINT

struct ClientRun {
  int exit_code = -1;
  std::string out;  // stdout and stderr
};

ClientRun RunClient(const std::string& args) {
  ClientRun run;
  const std::string command = std::string(PLANET_CLIENT_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  for (size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) run.out.append(buffer, n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

nlohmann::json LastLine(const std::string& text) {
  std::istringstream lines(text);
  std::string line, last;
  while (std::getline(lines, line)) {
    if (!line.empty()) last = line;
  }
  return nlohmann::json::parse(last, nullptr, false);
}

TEST(PlanetClient, FliesAndSummarisesInJson) {
  auto server = StartServer();
  ASSERT_NE(server, nullptr);
  for (const char* transport : {"stream", "http"}) {
    const ClientRun run = RunClient("fly --server " + UrlOf(*server) + " --seconds 2 --depth 4 " +
                                    "--max-tiles 200 --transport " + transport);
    ASSERT_EQ(run.exit_code, 0) << run.out;
    const nlohmann::json summary = LastLine(run.out);
    ASSERT_TRUE(summary.is_object()) << run.out;
    EXPECT_EQ(summary["transport"], transport);
    EXPECT_EQ(summary["crack_free"], true) << run.out;
    for (const char* field : {"tiles_requested", "tiles_received", "tiles_cancelled", "bytes",
                              "latency_ms_p50", "latency_ms_p99", "max_level", "triangles"}) {
      EXPECT_TRUE(summary.contains(field)) << field;
    }
    EXPECT_GT(summary["tiles_received"].get<int>(), 4);
    EXPECT_GT(summary["triangles"].get<int>(), 0);
    EXPECT_NE(run.out.find("\"tiles_drawn\""), std::string::npos);  // the per-second lines
  }
}

TEST(PlanetClient, FlyKeepsTheCameraAboveTheGround) {
  auto server = StartServer();
  ASSERT_NE(server, nullptr);
  // Both keys are outside the planet, but the straight line between them passes 0.85 from the
  // centre: every frame inside must be lifted out.
  const std::string path_file = ::testing::TempDir() + "/through_the_ground.txt";
  std::ofstream(path_file) << "0 1.2 0 0\n1 0 1.2 0\n";
  const ClientRun run = RunClient("fly --server " + UrlOf(*server) + " --seconds 1 --depth 3 " +
                                  "--max-tiles 50 --transport http --clearance 0.001 " +
                                  "--camera-path " + path_file);
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json summary = LastLine(run.out);
  ASSERT_TRUE(summary.is_object()) << run.out;
  EXPECT_GE(summary["min_above_ground"].get<double>(), 0.001 * (1 - 1e-9));
  EXPECT_GT(summary["lifted_frames"].get<int>(), 0);
}

TEST(PlanetClient, AnUnreachableServerExitsWithOne) {
  uint16_t port = 0;
  {
    auto server = StartServer();
    ASSERT_NE(server, nullptr);
    port = server->port();
  }
  const ClientRun run =
      RunClient("fly --server http://127.0.0.1:" + std::to_string(port) + " --seconds 1");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.out.find("planet-client: unavailable"), std::string::npos) << run.out;
}

TEST(PlanetClient, HelpAndBadFlags) {
  const ClientRun help = RunClient("fly --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--camera-path"), std::string::npos);
  EXPECT_NE(RunClient("fly --transport carrier-pigeon").exit_code, 0);
  const ClientRun missing = RunClient("fly --camera-path /nonexistent/path.txt");
  EXPECT_NE(missing.exit_code, 0);
}

}  // namespace
}  // namespace planet::client
