// `planet slopes` and the fine-scale schedule's options of the `planet` tool, end to end.
#include <cmath>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "gtest/gtest.h"
#include "planet/generator/planet.h"
#include "planet/generator/subtree.h"
#include "slopes.h"

namespace planet::tools {
namespace {

TEST_F(PlanetCliTest, SlopesPrintsOneRowPerLevelInRange) {
  const json j = RunJson({"slopes", "--levels", "8-10", "--samples", "20"});
  ASSERT_TRUE(j["levels"].is_array());
  ASSERT_EQ(j["levels"].size(), 3u);
  int expected = 8;
  for (const json& row : j["levels"]) {
    EXPECT_EQ(row["level"], expected++);
    const double median = row["median_deg"], p90 = row["p90_deg"], p99 = row["p99_deg"];
    EXPECT_GT(median, 0);
    EXPECT_LE(median, p90);
    EXPECT_LE(p90, p99);
    EXPECT_LE(p99, 180);
    EXPECT_GT(row["displacement_to_edge"].get<double>(), 0);
  }
  EXPECT_EQ(j["surface"], "all");
  EXPECT_EQ(RunJson({"slopes", "--levels", "12", "--samples", "5"})["levels"].size(), 1u);
}

TEST_F(PlanetCliTest, SlopesSeeTheScheduleFlattenDeepLevels) {
  // Identical above the detail level, far gentler below it (docs/benchmarks.md, "Slopes").
  const json plain = RunJson({"slopes", "--levels", "9-20", "--samples", "40"});
  const json ground =
      RunJson({"slopes", "--levels", "9-20", "--samples", "40", "--detail-level", "9"});
  EXPECT_EQ(ground["detail_level"], 9);
  EXPECT_EQ(ground["detail_roughness"], 0.4);
  EXPECT_EQ(plain["levels"][0], ground["levels"][0]);  // leaf level 9: the same leaves
  EXPECT_GT(plain["levels"][11]["median_deg"].get<double>(), 60);
  EXPECT_LT(ground["levels"][11]["median_deg"].get<double>(), 25);
  EXPECT_LT(ground["levels"][11]["displacement_to_edge"].get<double>(),
            plain["levels"][11]["displacement_to_edge"].get<double>() / 10);
}

TEST_F(PlanetCliTest, SlopesAndDetailOptionsRefuseBadInput) {
  for (const char* bad : {"0-3", "8-31", "9-8", "x", "8-", "-8", ""}) {
    ExpectError({"slopes", "--levels", bad}, "levels");
  }
  for (const char* bad : {"0", "100001", "-5", "x"})
    ExpectError({"slopes", "--samples", bad}, "samples");
  for (const char* bad : {"31", "-1", "1.5", "x"}) {
    ExpectError({"slopes", "--levels", "8", "--detail-level", bad}, "detail");
  }
  for (const char* bad : {"0", "1.5", "nan", "x"}) {
    ExpectError({"slopes", "--levels", "8", "--detail-level", "9", "--detail-roughness", bad},
                "detail");
  }
  // R_f without a detail level means nothing: refused rather than ignored.
  ExpectError({"stats", "--level", "2", "--detail-roughness", "0.3"}, "--detail-level");
}

TEST_F(PlanetCliTest, SubtreeAndStatsTakeTheSchedule) {
  const json j = RunJson({"subtree", "CCLLLTTTTTTT", "--depth", "2", "--detail-level", "4",
                          "--detail-roughness", "0.3"});
  EXPECT_EQ(j["detail_level"], 4);
  EXPECT_EQ(j["detail_roughness"], 0.3);
  const auto planet = generator::Planet::Create({0, 0.65, 0.1, 4, 0.3});
  ASSERT_TRUE(planet.ok());
  const auto mesh =
      generator::GenerateSubtree(*planet, *generator::Path::FromString("CCLLLTTTTTTT"), 2);
  ASSERT_TRUE(mesh.ok());
  ASSERT_EQ(j["vertices"].size(), mesh->vertices.size());
  for (size_t i = 0; i < mesh->vertices.size(); ++i) {
    EXPECT_EQ(j["vertices"][i][3].get<double>(), mesh->vertices[i].height) << i;
  }
  // Without the schedule the output has no detail fields (unchanged for existing readers).
  EXPECT_FALSE(RunJson({"stats", "--level", "2"}).contains("detail_level"));
  EXPECT_EQ(RunJson({"stats", "--level", "2", "--detail-level", "1"})["detail_level"], 1);
}

TEST(ParseLevelRange, TakesARangeOrOneLevel) {
  int first = 0, last = 0;
  ASSERT_TRUE(ParseLevelRange("8-30", first, last).ok());
  EXPECT_EQ(first, 8);
  EXPECT_EQ(last, 30);
  ASSERT_TRUE(ParseLevelRange("14", first, last).ok());
  EXPECT_EQ(first, 14);
  EXPECT_EQ(last, 14);
  EXPECT_FALSE(ParseLevelRange("30-8", first, last).ok());
}

}  // namespace
}  // namespace planet::tools
