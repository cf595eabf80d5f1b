// End-to-end tests of the `planet` binary: each test runs it as a child process (posix_spawn)
// with stdout and stderr sent to files in a fresh mkdtemp directory, and checks the exit status,
// the JSON it prints against planet::generator, and the PNGs it writes.
#include <fcntl.h>
#include <png.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "gtest/gtest.h"
#include "planet/generator/path.h"
#include "planet/generator/planet.h"
#include "planet/generator/stats.h"
#include "planet/generator/subtree.h"

namespace planet::tools {
namespace {

using generator::GenerateSubtree;
using generator::Path;
using generator::Planet;
using generator::PlanetParams;
using generator::Subtree;

Planet MakePlanet(uint64_t seed, double roughness, double variance) {
  auto planet = Planet::Create(PlanetParams{seed, roughness, variance});
  EXPECT_TRUE(planet.ok());
  return *planet;
}

// ---------------------------------------------------------------------------------------------
// General

TEST_F(PlanetCliTest, VersionPrintsNameAndExitsZero) {
  const RunResult r = Run({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("planet ", 0), 0u) << r.out;
}

TEST_F(PlanetCliTest, HelpOfEveryCommandExitsZeroAndListsItsOptions) {
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"stats", "--water"}, {"neighbors", "path"}, {"subtree", "--depth"}, {"render", "--view"}};
  for (const auto& [command, option] : commands) {
    const RunResult r = Run({command, "--help"});
    EXPECT_EQ(r.exit_code, 0) << command;
    EXPECT_NE(r.out.find(option), std::string::npos) << command << ": " << r.out;
  }
  const RunResult top = Run({"--help"});
  EXPECT_EQ(top.exit_code, 0);
  for (const char* command : {"stats", "neighbors", "subtree", "render"}) {
    EXPECT_NE(top.out.find(command), std::string::npos) << top.out;
  }
}

TEST_F(PlanetCliTest, MissingOrUnknownCommandIsAnError) {
  ExpectError({});
  ExpectError({"bogus"}, "unknown command");
  ExpectError({"bogus"}, "lattice and tileset");  // the message names every command
  ExpectError({"stats", "--no-such-option"});
}

// ---------------------------------------------------------------------------------------------
// neighbors

TEST_F(PlanetCliTest, NeighborsOfCCLLLMatchThePaperExample) {
  const json j = RunJson({"neighbors", "CCLLL"});
  EXPECT_EQ(j["path"], "CCLLL");
  // The paper's §4.1 example: across the left edge "C, C->R, L->T, L->T, L->T".
  EXPECT_EQ(j["left"], "CRTTT");
  EXPECT_EQ(j["bottom"], Path::FromString("CCLLL")->bottom().ToString());
  EXPECT_EQ(j["right"], Path::FromString("CCLLL")->right().ToString());
}

TEST_F(PlanetCliTest, NeighborsAgreeWithThePathApiAndAreSymmetric) {
  for (const char* text :
       {"L", "T", "C", "R", "LTRRL", "CCTTT", "RRRRRRRRRRRRRRRRRRRRRRRRRRRRRR"}) {
    const Path path = *Path::FromString(text);
    const json j = RunJson({"neighbors", text});
    EXPECT_EQ(j["bottom"], path.bottom().ToString()) << text;
    EXPECT_EQ(j["left"], path.left().ToString()) << text;
    EXPECT_EQ(j["right"], path.right().ToString()) << text;
    const json back = RunJson({"neighbors", j["left"].get<std::string>()});
    EXPECT_EQ(back["left"], text);
  }
}

TEST_F(PlanetCliTest, NeighborsOfTheRootIsAnError) { ExpectError({"neighbors", ""}, "root"); }

TEST_F(PlanetCliTest, MalformedPathsAreErrorsWithAMessage) {
  for (const std::string& bad : {std::string("CCX"), std::string("ccl"), std::string("C C"),
                                 std::string(31, 'C'), std::string("CC\n")}) {
    ExpectError({"neighbors", bad}, "path");
    ExpectError({"subtree", bad, "--depth", "1"}, "path");
  }
}

TEST_F(PlanetCliTest, HugeMalformedInputIsNotEchoed) {
  const std::string huge(100000, 'X');
  ExpectError({"neighbors", huge});
  ExpectError({"stats", "--level", huge});
  ExpectError({"render", "--view", huge});
  const RunResult r = Run({"render", "--view", huge});
  EXPECT_EQ(r.err.find(std::string(300, 'X')), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// subtree

void ExpectSameBits(double got, double want, const std::string& what) {
  EXPECT_EQ(std::bit_cast<uint64_t>(got), std::bit_cast<uint64_t>(want))
      << what << ": " << got << " vs " << want;
}

// Compares the JSON subtree with the library's, bit for bit.
void ExpectSubtreeEquals(const json& j, const Subtree& want) {
  EXPECT_EQ(j["path"], want.path.ToString());
  EXPECT_EQ(j["depth"], want.depth);
  ASSERT_EQ(j["vertices"].size(), want.vertices.size());
  ASSERT_EQ(j["triangles"].size(), want.triangles.size());
  ASSERT_EQ(j["morph_heights"].size(), want.vertices.size());
  for (size_t i = 0; i < want.vertices.size(); ++i) {
    const json& v = j["vertices"][i];
    ASSERT_EQ(v.size(), 4u);
    const generator::Vertex& w = want.vertices[i];
    const std::string at = "vertex " + std::to_string(i);
    ExpectSameBits(v[0].get<double>(), w.x, at + " x");
    ExpectSameBits(v[1].get<double>(), w.y, at + " y");
    ExpectSameBits(v[2].get<double>(), w.z, at + " z");
    ExpectSameBits(v[3].get<double>(), w.height, at + " height");
    ExpectSameBits(j["morph_heights"][i].get<double>(), w.morph_height, at + " morph height");
    if (::testing::Test::HasFailure()) return;  // one bad vertex is enough to report
  }
  for (size_t i = 0; i < want.triangles.size(); ++i) {
    const auto& t = want.triangles[i];
    ASSERT_EQ(j["triangles"][i], json({t[0], t[1], t[2]})) << "triangle " << i;
  }
}

TEST_F(PlanetCliTest, SubtreeJsonEqualsGenerateSubtreeBitForBit) {
  const json j = RunJson({"subtree", "CCLLL", "--depth", "4", "--seed", "7", "--roughness", "0.5",
                          "--variance", "0.2"});
  const auto want = GenerateSubtree(MakePlanet(7, 0.5, 0.2), *Path::FromString("CCLLL"), 4);
  ASSERT_TRUE(want.ok());
  EXPECT_EQ(j["vertices"].size(), generator::SubtreeVertexCount(want->path, 4));
  EXPECT_EQ(j["triangles"].size(), generator::SubtreeTriangleCount(4));
  EXPECT_EQ(j["seed"], 7);
  EXPECT_EQ(j["roughness"], 0.5);
  EXPECT_EQ(j["variance"], 0.2);
  ExpectSubtreeEquals(j, *want);
}

TEST_F(PlanetCliTest, SubtreeOfTheWholePlanetEqualsGenerateSubtree) {
  const json j = RunJson({"subtree", "", "--depth", "3", "--seed", "18446744073709551615"});
  const auto want = GenerateSubtree(MakePlanet(UINT64_MAX, 0.65, 0.1), Path(), 3);
  ASSERT_TRUE(want.ok());
  EXPECT_EQ(j["seed"].get<uint64_t>(), UINT64_MAX);
  EXPECT_EQ(j["vertices"].size(), 34u);  // 4^3 / 2 + 2
  ExpectSubtreeEquals(j, *want);
}

TEST_F(PlanetCliTest, SubtreeAtDepth8HasTheLatticeCountsAndExactValues) {
  const json j = RunJson({"subtree", "TRC", "--depth", "8", "--seed", "3"});
  EXPECT_EQ(j["vertices"].size(), 257u * 258u / 2u);
  EXPECT_EQ(j["triangles"].size(), 65536u);
  ExpectSubtreeEquals(j, *GenerateSubtree(MakePlanet(3, 0.65, 0.1), *Path::FromString("TRC"), 8));
}

TEST_F(PlanetCliTest, SubtreeRejectsInvalidDepths) {
  ExpectError({"subtree", "CC", "--depth", "13"}, "depth");
  ExpectError({"subtree", "CC", "--depth", "-1"}, "depth");
  ExpectError({"subtree", "CC", "--depth", "two"}, "depth");
  ExpectError({"subtree", "", "--depth", "0"}, "depth");
  ExpectError({"subtree", std::string(25, 'T'), "--depth", "6"}, "level");
  ExpectError({"subtree", "CC"});  // --depth is required
}

// ---------------------------------------------------------------------------------------------
// stats

TEST_F(PlanetCliTest, StatsReportsConsistentFieldsMatchingComputePlanetStats) {
  const json j = RunJson({"stats", "--seed", "5", "--level", "5", "--water", "0.6"});
  for (const char* field : {"seed", "roughness", "variance", "level", "leaf_level", "vertices",
                            "triangles", "min_height", "max_height", "sea_level", "water_fraction",
                            "area_ratio", "geodesic_area_ratio"}) {
    EXPECT_TRUE(j.contains(field)) << field;
  }
  EXPECT_EQ(j["seed"], 5);
  // --level counts the paper's levels of subdivision: 5 passes after the faces, leaves at 6.
  EXPECT_EQ(j["level"], 5);
  EXPECT_EQ(j["leaf_level"], 6);
  EXPECT_EQ(j["vertices"], generator::SubtreeVertexCount(Path(), 6));
  EXPECT_EQ(j["triangles"], generator::SubtreeTriangleCount(6));
  const double min = j["min_height"], max = j["max_height"], sea = j["sea_level"];
  EXPECT_LE(min, sea);
  EXPECT_LE(sea, max);
  EXPECT_LT(min, 0.0);
  EXPECT_GT(max, 0.0);
  EXPECT_EQ(j["water_fraction"], 0.6);
  EXPECT_GE(j["area_ratio"].get<double>(), 1.0);
  EXPECT_GE(j["geodesic_area_ratio"].get<double>(), 1.0);

  const auto want = generator::ComputePlanetStats(MakePlanet(5, 0.65, 0.1), 6, 0.6);
  ASSERT_TRUE(want.ok());
  ExpectSameBits(j["min_height"], want->min_height, "min_height");
  ExpectSameBits(j["max_height"], want->max_height, "max_height");
  ExpectSameBits(j["sea_level"], want->sea_level, "sea_level");
  ExpectSameBits(j["area_ratio"], want->area_ratio, "area_ratio");
  ExpectSameBits(j["geodesic_area_ratio"], want->geodesic_area_ratio, "geodesic_area_ratio");
}

TEST_F(PlanetCliTest, StatsOfTheBareTetrahedronHasFourFlatFaces) {
  const json j = RunJson({"stats", "--level", "0"});
  EXPECT_EQ(j["leaf_level"], 1);
  EXPECT_EQ(j["vertices"], 4);
  EXPECT_EQ(j["triangles"], 4);
  EXPECT_EQ(j["min_height"], 0.0);
  EXPECT_EQ(j["max_height"], 0.0);
  EXPECT_EQ(j["geodesic_area_ratio"], 1.0);
}

TEST_F(PlanetCliTest, StatsDefaultsAreThePaperFig9Parameters) {
  const json j = RunJson({"stats", "--level", "4"});
  EXPECT_EQ(j["seed"], 0);
  EXPECT_EQ(j["roughness"], 0.65);
  EXPECT_EQ(j["variance"], 0.1);
  EXPECT_EQ(j["water_fraction"], 0.71113);
}

TEST_F(PlanetCliTest, OutOfRangeParametersAreErrors) {
  // Render would write its PNG into the working directory should a bad value be accepted.
  const std::string file = (dir_ / "never.png").string();
  const std::vector<std::vector<std::string>> commands = {
      {"stats"}, {"render", "--size", "8", "-o", file, "-q"}};
  for (const auto& base : commands) {
    // A small level unless the level itself is under test (an option may be given only once).
    auto with = [&](const std::string& option, const std::string& value) {
      std::vector<std::string> args = base;
      if (option != "--level") args.insert(args.end(), {"--level", "2"});
      args.insert(args.end(), {option, value});
      return args;
    };
    for (const char* bad : {"0", "-0.1", "1.5", "nan", "inf", "abc", "0x1p-1", ""}) {
      ExpectError(with("--roughness", bad), "roughness");
      ExpectError(with("--variance", bad), "variance");
    }
    for (const char* bad : {"-0.01", "1.01", "nan", "x"}) {
      ExpectError(with("--water", bad), "water");
    }
    for (const char* bad : {"12", "-1", "1.5", "99999999999"}) {
      ExpectError(with("--level", bad), "level");
    }
    for (const char* bad : {"-1", "+1", "1e3", "0x10", "18446744073709551616"}) {
      ExpectError(with("--seed", bad), "seed");
    }
  }
  EXPECT_FALSE(std::filesystem::exists(file));
  ExpectError({"subtree", "C", "--depth", "1", "--roughness", "2"}, "roughness");
  ExpectError({"subtree", "C", "--depth", "1", "--variance", "0"}, "variance");
}

// ---------------------------------------------------------------------------------------------
// render

struct DecodedPng {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgb;
};

// Checks the signature and IHDR by hand, then decodes with libpng's simplified API.
DecodedPng DecodePng(const std::filesystem::path& file) {
  DecodedPng png;
  const std::string bytes = ReadFile(file);
  EXPECT_GE(bytes.size(), 33u);
  if (bytes.size() < 33) return png;
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  auto be32 = [&](size_t at) {
    return uint32_t{uint8_t(bytes[at])} << 24 | uint32_t{uint8_t(bytes[at + 1])} << 16 |
           uint32_t{uint8_t(bytes[at + 2])} << 8 | uint32_t{uint8_t(bytes[at + 3])};
  };
  png.width = be32(16);
  png.height = be32(20);

  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()))
      << image.message;
  image.format = PNG_FORMAT_RGB;
  EXPECT_EQ(image.width, png.width);
  EXPECT_EQ(image.height, png.height);
  png.rgb.resize(PNG_IMAGE_SIZE(image));
  EXPECT_TRUE(png_image_finish_read(&image, nullptr, png.rgb.data(), 0, nullptr)) << image.message;
  return png;
}

struct ColourCounts {
  size_t water = 0, land = 0, black = 0;
};

// Water is blue-dominated; land (green, sand, brown, grey rock, snow) is not.
ColourCounts CountColours(const DecodedPng& png) {
  ColourCounts c;
  for (size_t i = 0; i + 2 < png.rgb.size(); i += 3) {
    const int r = png.rgb[i], g = png.rgb[i + 1], b = png.rgb[i + 2];
    if (r + g + b == 0) {
      ++c.black;
    } else if (b > r + 40 && b > g + 20) {
      ++c.water;
    } else if (r + g > 2 * b) {
      ++c.land;
    }
  }
  return c;
}

TEST_F(PlanetCliTest, RenderGlobeWritesAPngWithWaterLandAndSpace) {
  const auto file = dir_ / "globe.png";
  const json j =
      RunJson({"render", "--level", "7", "--size", "96", "-o", file.string(), "--quiet"});
  EXPECT_EQ(j["width"], 96);
  EXPECT_EQ(j["height"], 96);
  const DecodedPng png = DecodePng(file);
  EXPECT_EQ(png.width, 96u);
  EXPECT_EQ(png.height, 96u);
  const ColourCounts c = CountColours(png);
  EXPECT_GT(c.water, 500u);
  EXPECT_GT(c.land, 100u);
  EXPECT_GT(c.black, 500u);  // the corners are space
  EXPECT_EQ(png.rgb[0] + png.rgb[1] + png.rgb[2], 0);
}

TEST_F(PlanetCliTest, RenderMapIsTwoToOneAndCoversTheWholeImage) {
  const auto file = dir_ / "map.png";
  RunJson({"render", "--view", "map", "--level", "6", "--size", "120", "--seed", "2", "-o",
           file.string(), "-q"});
  const DecodedPng png = DecodePng(file);
  EXPECT_EQ(png.width, 120u);
  EXPECT_EQ(png.height, 60u);
  const ColourCounts c = CountColours(png);
  EXPECT_GT(c.water, 0u);
  EXPECT_GT(c.land, 0u);
  EXPECT_EQ(c.black, 0u);
}

TEST_F(PlanetCliTest, RenderSeaLevelIsTheAreaWeightedSeaLevel) {
  const auto file = dir_ / "p.png";
  const json j = RunJson({"render", "--level", "5", "--size", "16", "--water", "0.5", "--seed", "9",
                          "-o", file.string(), "-q"});
  const auto mesh = GenerateSubtree(MakePlanet(9, 0.65, 0.1), Path(), 6);  // 5 subdivisions
  ASSERT_TRUE(mesh.ok());
  ExpectSameBits(j["sea_level"], generator::SeaLevel(*mesh, 0.5), "sea_level");
}

TEST_F(PlanetCliTest, RenderReportsProgressUnlessQuiet) {
  const auto file = dir_ / "p.png";
  const RunResult loud = Run({"render", "--level", "4", "--size", "32", "-o", file.string()});
  EXPECT_EQ(loud.exit_code, 0) << loud.err;
  EXPECT_NE(loud.err.find("rendering 100%"), std::string::npos) << loud.err;
  const RunResult quiet =
      Run({"render", "--level", "4", "--size", "32", "-o", file.string(), "-q"});
  EXPECT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
}

TEST_F(PlanetCliTest, RenderRejectsBadSettingsAndUnwritableFiles) {
  const std::string file = (dir_ / "p.png").string();
  ExpectError({"render", "--size", "0", "-o", file}, "size");
  ExpectError({"render", "--size", "100000", "-o", file}, "size");
  ExpectError({"render", "--samples", "0", "-o", file}, "samples");
  ExpectError({"render", "--lat", "91", "-o", file}, "lat");
  ExpectError({"render", "--relief", "0", "-o", file}, "relief");
  ExpectError({"render", "--view", "side", "-o", file}, "view");
  ExpectError({"render", "--level", "3", "--size", "8", "-o", (dir_ / "no" / "p.png").string()},
              "cannot open");
  EXPECT_FALSE(std::filesystem::exists(file));
}

}  // namespace
}  // namespace planet::tools
