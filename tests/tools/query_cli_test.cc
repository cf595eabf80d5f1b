// planet height, raycast and lattice end to end: the answers are the library's (and so the HTTP
// API's) bytes, bad input is a one-line error.
#include "cli_runner.h"
#include "gtest/gtest.h"
#include "planet/generator/lattice.h"
#include "planet/generator/surface.h"
#include "planet/proto/lattice_format.h"
#include "planet/proto/query_json.h"

namespace planet::tools {
namespace {

generator::Planet MakePlanet(uint64_t seed, double roughness = 0.65) {
  return *generator::Planet::Create({seed, roughness, 0.1});
}

TEST_F(PlanetCliTest, HeightPrintsSurfaceAtExactly) {
  const RunResult r = Run(
      {"height", "--dir", "0.3,-0.5,0.8", "--level", "20", "--seed", "3", "--roughness", "0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto local = generator::SurfaceAt(MakePlanet(3, 0.5), {0.3, -0.5, 0.8}, 20);
  EXPECT_EQ(r.out, proto::SurfacePointJson(*local) + "\n");
}

TEST_F(PlanetCliTest, RaycastPrintsTheHitOrNull) {
  const RunResult r = Run({"raycast", "--origin", "0,0,3", "--dir", "0,0.01,-1", "--level", "16"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto local = generator::Raycast(MakePlanet(0), {0, 0, 3}, {0, 0.01, -1}, 16,
                                  std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.out, proto::RayHitJson(*local) + "\n");
  EXPECT_TRUE(local->has_value());
  const RunResult miss = Run({"raycast", "--origin", "0,0,3", "--dir", "0,0,1", "--level", "16"});
  EXPECT_EQ(miss.out, "{\"hit\":null}\n");
  const RunResult short_ray = Run(
      {"raycast", "--origin", "0,0,3", "--dir", "0,0,-1", "--level", "16", "--max-distance", "1"});
  EXPECT_EQ(short_ray.out, "{\"hit\":null}\n");
}

TEST_F(PlanetCliTest, LatticeWritesTheWireFormats) {
  const std::string bin = (dir_ / "cells.bin").string();
  const json facts = RunJson({"lattice", "--level", "4", "--format", "bin", "-o", bin});
  EXPECT_EQ(facts["vertices"], 130);
  const generator::PlanetParams params{0, 0.65, 0.1};
  const auto lattice = *generator::BuildLattice(MakePlanet(0), 4);
  EXPECT_EQ(ReadFile(bin), proto::EncodeLatticeBinary(lattice, params));
  const std::string js = (dir_ / "cells.json").string();
  RunJson({"lattice", "--level", "4", "--format", "json", "-o", js});
  EXPECT_EQ(ReadFile(js), proto::EncodeLatticeJson(lattice, params));
}

TEST_F(PlanetCliTest, QueryCommandsRejectBadInputWithOneLine) {
  ExpectError({"height", "--dir", "0,0,0", "--level", "5"}, "zero");
  ExpectError({"height", "--dir", "0,0", "--level", "5"}, "x,y,z");
  ExpectError({"height", "--dir", "a,b,c", "--level", "5"});
  ExpectError({"height", "--dir", "0,0,1", "--level", "31"}, "level");
  ExpectError({"height", "--dir", "0,0,1", "--level", "0"}, "level");
  ExpectError({"height", "--dir", "0,0,1", "--level", "5", "--roughness", "2"}, "roughness");
  ExpectError({"raycast", "--origin", "0,0,inf", "--dir", "0,0,-1", "--level", "5"}, "origin");
  ExpectError(
      {"raycast", "--origin", "0,0,2", "--dir", "0,0,-1", "--level", "5", "--max-distance", "-1"});
  ExpectError({"lattice", "--level", "11", "--format", "bin", "-o", (dir_ / "x").string()},
              "level");
  ExpectError({"lattice", "--level", "3", "--format", "bin", "-o", "/nonexistent/dir/x"});
}

}  // namespace
}  // namespace planet::tools
