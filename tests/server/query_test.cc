// The query routes over a real socket: height, heights (POST), raycast and the lattice answer
// exactly what the generator computes locally, with the documented cache headers, limits and
// JSON errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "planet/generator/lattice.h"
#include "planet/generator/surface.h"
#include "planet/proto/lattice_format.h"
#include "planet/proto/numbers.h"
#include "planet/proto/query_json.h"
#include "test_client.h"

namespace planet::server::testing {
namespace {

using Json = nlohmann::json;
constexpr const char* kImmutable = "public, max-age=31536000, immutable";

class QueryTest : public SharedServerTest<QueryTest> {};

generator::Planet LocalPlanet(uint64_t seed, double roughness = 0.65) {
  return *generator::Planet::Create({seed, roughness, 0.1});
}

std::string ErrorCode(const Response& r) {
  const Json j = Json::parse(r.body(), nullptr, false);
  if (j.is_discarded() || !j.contains("error")) return "(not a JSON error)";
  EXPECT_TRUE(j["error"]["message"].is_string());
  return j["error"]["code"].get<std::string>();
}

std::string PostText(std::string_view target, const std::string& body, const Headers& extra = {}) {
  Headers headers = extra;
  headers.push_back({"Content-Type", "application/json"});
  headers.push_back({"Content-Length", std::to_string(body.size())});
  return RequestText("POST", target, headers) + body;
}

Response Post(Client& client, std::string_view target, const std::string& body) {
  EXPECT_FALSE(client.SendRaw(PostText(target, body)));
  Response r;
  EXPECT_FALSE(client.Read(r));
  return r;
}

TEST_F(QueryTest, HeightIsSurfaceAtExactlyAndImmutable) {
  const Response r = Fetch(port(), "/v1/planets/3/height?dir=0.3,-0.5,0.8&level=20");
  ASSERT_EQ(r.result_int(), 200u) << r.body();
  EXPECT_EQ(HeaderOf(r, "Content-Type"), "application/json");
  EXPECT_EQ(HeaderOf(r, "Cache-Control"), kImmutable);
  auto local = generator::SurfaceAt(LocalPlanet(3), {0.3, -0.5, 0.8}, 20);
  EXPECT_EQ(r.body(), proto::SurfacePointJson(*local));
  const Json j = Json::parse(r.body());
  EXPECT_EQ(j["height"].get<double>(), local->height);
  EXPECT_EQ(j["path"].get<std::string>().size(), 20u);
}

TEST_F(QueryTest, HeightTakesPlanetParametersAndEscapedCommas) {
  const Response r =
      Fetch(port(), "/v1/planets/3/height?dir=0.3%2C-0.5%2c0.8&level=12&roughness=0.5");
  ASSERT_EQ(r.result_int(), 200u) << r.body();
  auto local = generator::SurfaceAt(LocalPlanet(3, 0.5), {0.3, -0.5, 0.8}, 12);
  EXPECT_EQ(r.body(), proto::SurfacePointJson(*local));
}

TEST_F(QueryTest, HeightsPostAnswersEveryDirectionInOrderOnAKeptAliveConnection) {
  Client client(port());
  const std::vector<generator::Vec3d> dirs = {
      {1, 0, 0}, {0, 0, 1}, {-0.2, 0.7, 0.1}, {0.5, 0.5, -0.5}, {0, 1e-9, -1}};
  std::string body = R"({"level":18,"dirs":[)";
  for (size_t i = 0; i < dirs.size(); ++i) {
    body += i ? "," : "";
    body += "[";
    for (int k = 0; k < 3; ++k) {
      if (k) body += ",";
      proto::AppendJsonDouble(body, dirs[i][k]);
    }
    body += "]";
  }
  body += "]}";
  for (int round = 0; round < 2; ++round) {
    const Response r = Post(client, "/v1/planets/9/heights", body);
    ASSERT_EQ(r.result_int(), 200u) << r.body();
    EXPECT_EQ(HeaderOf(r, "Cache-Control"), "no-store");
    EXPECT_TRUE(r.keep_alive());
    const Json j = Json::parse(r.body());
    ASSERT_EQ(j["heights"].size(), dirs.size());
    for (size_t i = 0; i < dirs.size(); ++i) {
      EXPECT_EQ(j["heights"][i].get<double>(),
                generator::SurfaceAt(LocalPlanet(9), dirs[i], 18)->height);
    }
  }
  // The connection still serves GETs after the bodies.
  EXPECT_EQ(client.Get("/healthz").result_int(), 200u);
}

TEST_F(QueryTest, HeightsHonoursExpectContinue) {
  Client client(port());
  const std::string body = R"({"level":5,"dirs":[[0,0,1]]})";
  ASSERT_FALSE(
      client.Send("POST", "/v1/planets/0/heights",
                  {{"Content-Length", std::to_string(body.size())}, {"Expect", "100-continue"}}));
  Response interim;
  ASSERT_FALSE(client.Read(interim));
  EXPECT_EQ(interim.result_int(), 100u);
  ASSERT_FALSE(client.SendRaw(body));
  Response r;
  ASSERT_FALSE(client.Read(r));
  EXPECT_EQ(r.result_int(), 200u) << r.body();
}

TEST_F(QueryTest, HeightsLimitsAre413) {
  std::string many = R"({"level":5,"dirs":[)";
  for (size_t i = 0; i <= 10000; ++i) many += i ? ",[1,2,3]" : "[1,2,3]";
  many += "]}";
  Client client(port());
  const Response r = Post(client, "/v1/planets/0/heights", many);
  EXPECT_EQ(r.result_int(), 413u);
  EXPECT_EQ(ErrorCode(r), "payload_too_large");

  Client big(port());
  ASSERT_FALSE(big.SendRaw(
      RequestText("POST", "/v1/planets/0/heights", {{"Content-Length", std::to_string(2 << 20)}}) +
      std::string(4096, ' ')));
  Response r2;
  ASSERT_FALSE(big.Read(r2));
  EXPECT_EQ(r2.result_int(), 413u);
  EXPECT_EQ(ErrorCode(r2), "payload_too_large");
  EXPECT_FALSE(r2.keep_alive());
}

TEST_F(QueryTest, HeightsMalformedBodiesAreJsonErrors) {
  struct Case {
    std::string body;
    unsigned status;
    const char* code;
  };
  for (const Case& c : std::vector<Case>{
           {"not json", 400, "invalid_argument"},
           {"[]", 400, "invalid_argument"},
           {R"({"dirs":[[0,0,1]]})", 400, "invalid_argument"},
           {R"({"level":"5","dirs":[[0,0,1]]})", 400, "invalid_argument"},
           {R"({"level":31,"dirs":[[0,0,1]]})", 400, "out_of_range"},
           {R"({"level":0,"dirs":[]})", 400, "out_of_range"},
           {R"({"level":5,"dirs":{}})", 400, "invalid_argument"},
           {R"({"level":5,"dirs":[[0,0]]})", 400, "invalid_argument"},
           {R"({"level":5,"dirs":[[0,0,"1"]]})", 400, "invalid_argument"},
           {R"({"level":5,"dirs":[[0,0,1],[0,0,0]]})", 400, "invalid_argument"},
           {R"({"level":5,"dirs":[[0,0,1e999]]})", 400, "invalid_argument"},
       }) {
    SCOPED_TRACE(c.body);
    Client client(port());
    const Response r = Post(client, "/v1/planets/0/heights", c.body);
    EXPECT_EQ(r.result_int(), c.status) << r.body();
    EXPECT_EQ(ErrorCode(r), c.code);
    EXPECT_EQ(r.body().find("ZZQQ"), std::string::npos);
  }
  Client client(port());
  const Response empty = Post(client, "/v1/planets/0/heights", R"({"level":5,"dirs":[]})");
  EXPECT_EQ(empty.result_int(), 200u);
  EXPECT_EQ(empty.body(), R"({"heights":[]})");
}

// The first bad entry answers, whether it is malformed or a direction SurfaceAt refuses, and the
// entries after it are not looked at.
TEST_F(QueryTest, HeightsFirstBadEntryAnswersWhateverItsKind) {
  auto message = [](const Response& r) {
    const Json j = Json::parse(r.body(), nullptr, false);
    return j.is_discarded() ? std::string("(not JSON)") : j["error"]["message"].get<std::string>();
  };
  Client client(port());
  const std::string zero_first = R"({"level":9,"dirs":[[1,2,3],[0,0,0],[1,2],[0,0,0]]})";
  Response r = Post(client, "/v1/planets/0/heights", zero_first);
  EXPECT_EQ(r.result_int(), 400u);
  EXPECT_EQ(message(r), "dirs[1]: direction must not be zero");
  const std::string malformed_first = R"({"level":9,"dirs":[[1,2,3],[1,2],[0,0,0]]})";
  r = Post(client, "/v1/planets/0/heights", malformed_first);
  EXPECT_EQ(r.result_int(), 400u);
  EXPECT_EQ(message(r), "dirs[1] must be [x,y,z]");
  // A bad entry in a later group of directions than the first.
  std::string late = R"({"level":9,"dirs":[)";
  for (int i = 0; i < 20; ++i) late += i == 13 ? "[0,0,0]," : "[1,2,3],";
  late += "[4,5,6]]}";
  r = Post(client, "/v1/planets/0/heights", late);
  EXPECT_EQ(message(r), "dirs[13]: direction must not be zero");
}

TEST_F(QueryTest, MethodsAreChecked) {
  const Response get = Fetch(port(), "/v1/planets/0/heights");
  EXPECT_EQ(get.result_int(), 405u);
  EXPECT_EQ(HeaderOf(get, "Allow"), "POST, OPTIONS");
  Client client(port());
  const Response post = Post(client, "/v1/planets/0/height?dir=0,0,1&level=3", "");
  EXPECT_EQ(post.result_int(), 405u);
  EXPECT_EQ(ErrorCode(post), "method_not_allowed");
}

TEST_F(QueryTest, RaycastAnswersTheHitOrNull) {
  const Response r = Fetch(port(), "/v1/planets/4/raycast?origin=0,0,3&dir=0.01,0,-1&level=16");
  ASSERT_EQ(r.result_int(), 200u) << r.body();
  EXPECT_EQ(HeaderOf(r, "Cache-Control"), kImmutable);
  auto local = generator::Raycast(LocalPlanet(4), {0, 0, 3}, {0.01, 0, -1}, 16,
                                  std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.body(), proto::RayHitJson(*local));
  EXPECT_TRUE(Json::parse(r.body())["hit"].is_object());
  const Response miss = Fetch(port(), "/v1/planets/4/raycast?origin=0,0,3&dir=0,0,1&level=16");
  EXPECT_EQ(miss.body(), R"({"hit":null})");
  const Response short_ray =
      Fetch(port(), "/v1/planets/4/raycast?dir=0.01,0,-1&level=16&max_distance=0.5&origin=0,0,3");
  EXPECT_EQ(short_ray.body(), R"({"hit":null})");
}

TEST_F(QueryTest, LatticeIsTheGeneratorsInBothFormats) {
  const Response bin = Fetch(port(), "/v1/planets/2/lattice.bin?level=4");
  ASSERT_EQ(bin.result_int(), 200u);
  EXPECT_EQ(HeaderOf(bin, "Content-Type"), "application/octet-stream");
  EXPECT_EQ(HeaderOf(bin, "Cache-Control"), kImmutable);
  const generator::PlanetParams params{2, 0.65, 0.1};
  const auto lattice = *generator::BuildLattice(LocalPlanet(2), 4);
  EXPECT_EQ(bin.body(), proto::EncodeLatticeBinary(lattice, params));
  const Response json = Fetch(port(), "/v1/planets/2/lattice.json?level=4");
  ASSERT_EQ(json.result_int(), 200u);
  EXPECT_EQ(json.body(), proto::EncodeLatticeJson(lattice, params));
  const Response deep = Fetch(port(), "/v1/planets/2/lattice.bin?level=9");
  EXPECT_EQ(deep.result_int(), 400u);
  EXPECT_EQ(ErrorCode(deep), "out_of_range");
}

TEST_F(QueryTest, BadQueriesAreJsonErrorsThatDoNotEchoInput) {
  struct Case {
    const char* target;
    const char* code;
  };
  for (const Case& c : std::vector<Case>{
           {"/v1/planets/0/height?level=5", "invalid_argument"},
           {"/v1/planets/0/height?dir=0,0,1", "invalid_argument"},
           {"/v1/planets/0/height?dir=0,0,0&level=5", "invalid_argument"},
           {"/v1/planets/0/height?dir=0,0&level=5", "invalid_argument"},
           {"/v1/planets/0/height?dir=0,0,1,2&level=5", "invalid_argument"},
           {"/v1/planets/0/height?dir=ZZQQ,0,1&level=5", "invalid_argument"},
           {"/v1/planets/0/height?dir=nan,0,1&level=5", "invalid_argument"},
           {"/v1/planets/0/height?dir=0,0,1&level=31", "out_of_range"},
           {"/v1/planets/0/height?dir=0,0,1&level=0", "out_of_range"},
           {"/v1/planets/0/height?dir=0,0,1&level=5&ZZQQ=1", "invalid_argument"},
           {"/v1/planets/0/height?dir=0,0,1&level=5&roughness=2", "invalid_argument"},
           {"/v1/planets/0/raycast?dir=0,0,-1&level=5", "invalid_argument"},
           {"/v1/planets/0/raycast?origin=0,0,inf&dir=0,0,-1&level=5", "invalid_argument"},
           {"/v1/planets/0/raycast?origin=0,0,2&dir=0,0,-1&level=5&max_distance=-1",
            "invalid_argument"},
           {"/v1/planets/0/lattice.json", "invalid_argument"},
           {"/v1/planets/0/lattice.xml?level=3", "not_found"},
       }) {
    SCOPED_TRACE(c.target);
    const Response r = Fetch(port(), c.target);
    EXPECT_GE(r.result_int(), 400u);
    EXPECT_EQ(ErrorCode(r), c.code) << r.body();
    EXPECT_EQ(r.body().find("ZZQQ"), std::string::npos);
    EXPECT_EQ(HeaderOf(r, "Cache-Control"), "no-store");
  }
}

TEST_F(QueryTest, PreflightAllowsPost) {
  const Response r = Fetch(port(), "/v1/planets/0/heights",
                           {{"Origin", "http://example.com"},
                            {"Access-Control-Request-Method", "POST"},
                            {"Access-Control-Request-Headers", "content-type"}},
                           "OPTIONS");
  EXPECT_EQ(r.result_int(), 204u);
  EXPECT_NE(HeaderOf(r, "Access-Control-Allow-Methods").find("POST"), std::string::npos);
}

}  // namespace
}  // namespace planet::server::testing
