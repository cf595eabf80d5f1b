// drc: round trip within the documented quantisation, precision at levels 1-30, normals shared
// across tile borders, skirts, the metadata and attribute ids a Draco client sees, the golden
// vectors, hostile bytes, and (on request) the measurements behind the encoder settings
// (proto/spec/drc.md).
#include <gtest/gtest.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "draco/compression/config/compression_shared.h"
#include "draco/compression/decode.h"
#include "draco/core/decoder_buffer.h"
#include "draco_mesh.h"
#include "golden_tile_utils.h"
#include "mesh_test_utils.h"
#include "planet/proto/formats.h"
#include "planet/proto/palette.h"

namespace planet::proto {
namespace {

using Json = nlohmann::ordered_json;

using namespace mesh_test;

DecodedTile RoundTrip(const Tile& tile) { return RoundTripWith(tile, EncodeDrc, DecodeDrc); }

// --- drc specifics. ---

std::unique_ptr<draco::Mesh> DracoDecode(const std::string& bytes) {
  draco::DecoderBuffer buffer;
  buffer.Init(bytes.data(), bytes.size());
  auto mesh = draco::Decoder().DecodeMeshFromBuffer(&buffer);
  EXPECT_TRUE(mesh.ok());
  return mesh.ok() ? std::move(mesh).value() : nullptr;
}

TEST(DrcRoundTrip, MatchesTheTileWithinQuantisation) {
  for (bool skirts : {false, true}) {
    const Tile tile = Build(DefaultPlanet(), P("CCLLL"), 4, skirts);
    ExpectRoundTrip(tile, RoundTrip(tile));
  }
  const Tile root = Build(DefaultPlanet(), Path(), 3, false);
  ExpectRoundTrip(root, RoundTrip(root));
  const Tile single = Build(Info(7, 0.8, 0.2), P("TRL"), 0, true);
  ExpectRoundTrip(single, RoundTrip(single));
}

TEST(DrcRoundTrip, FactsComeBackExactly) {
  for (const char* path : {"RTCL", ""}) {  // the root has no "path" entry
    const Tile tile = Build(Info(12345678901234567890ull, 0.6, 0.12), P(path), 3, *path != 0);
    const DecodedTile d = RoundTrip(tile);
    const TileFacts &a = tile.facts, &b = d.facts;
    EXPECT_EQ(b.format_version, kDrcFormatVersion);
    ExpectFactsEqual(a, b);
  }
}

// Level 1 (the root's faces), 15 and 30 (the deepest leaves): under 1 % of the smallest edge.
TEST(DrcPrecision, VertexErrorBelowOnePercentOfTheSmallestEdge) {
  ExpectVertexErrorBelowOnePercentOfTheSmallestEdge(RoundTrip);
}

// A node and its three edge neighbours: every vertex two of them share decodes to one normal
// (and one position and height).
TEST(DrcNormals, SharedBorderVerticesDecodeToIdenticalNormals) {
  ExpectSharedBorderVerticesDecodeToIdenticalNormals(RoundTrip);
}

TEST(DrcSkirts, PresentOnlyWhenAsked) {
  const DecodedTile a = RoundTrip(Build(DefaultPlanet(), P("CCLLL"), 3, false));
  const DecodedTile b = RoundTrip(Build(DefaultPlanet(), P("CCLLL"), 3, true));
  EXPECT_FALSE(a.facts.skirts);
  EXPECT_EQ(a.skirt_vertex_begin, a.positions.size());
  EXPECT_EQ(a.skirt_triangle_begin, a.triangles.size());
  EXPECT_TRUE(b.facts.skirts);
  EXPECT_EQ(b.positions.size() - b.skirt_vertex_begin, 3u * 8);
  EXPECT_EQ(b.triangles.size() - b.skirt_triangle_begin, 6u * 8);
}

// What a client decoding the Draco bytes itself sees: the documented unique ids, types and
// names, and the facts as metadata.
TEST(DrcBitstream, AttributeIdsAndMetadataAsDocumented) {
  const Tile tile = Build(DefaultPlanet(), P("CCLLL"), 3, true);
  const std::string drc = *EncodeDrc(tile);
  EXPECT_EQ(drc.substr(0, 5), "DRACO");
  const auto mesh = DracoDecode(drc);
  ASSERT_NE(mesh, nullptr);
  const struct {
    uint32_t id;
    draco::GeometryAttribute::Type type;
    draco::DataType data_type;
    int components;
    const char* name;
  } expected[] = {
      {0, draco::GeometryAttribute::POSITION, draco::DT_FLOAT32, 3, "POSITION"},
      {1, draco::GeometryAttribute::NORMAL, draco::DT_FLOAT32, 3, "NORMAL"},
      {2, draco::GeometryAttribute::COLOR, draco::DT_UINT8, 3, "COLOR_0"},
      {3, draco::GeometryAttribute::GENERIC, draco::DT_FLOAT32, 1, "_HEIGHT"},
      {4, draco::GeometryAttribute::GENERIC, draco::DT_FLOAT32, 1, "_MORPH_HEIGHT"},
      {5, draco::GeometryAttribute::GENERIC, draco::DT_FLOAT32, 1, "_INDEX"},
  };
  EXPECT_EQ(mesh->num_attributes(), 6);
  for (const auto& e : expected) {
    const draco::PointAttribute* a = mesh->GetAttributeByUniqueId(e.id);
    ASSERT_NE(a, nullptr) << e.name;
    EXPECT_EQ(a->attribute_type(), e.type) << e.name;
    EXPECT_EQ(a->data_type(), e.data_type) << e.name;
    EXPECT_EQ(a->num_components(), e.components) << e.name;
    const draco::AttributeMetadata* m = mesh->GetMetadata()->GetAttributeMetadataByUniqueId(e.id);
    std::string name;
    ASSERT_TRUE(m != nullptr && m->GetEntryString("name", &name)) << e.name;
    EXPECT_EQ(name, e.name);
  }
  const draco::GeometryMetadata& m = *mesh->GetMetadata();
  std::string path, seed;
  int32_t depth = 0;
  double offset = 0, x = 0, y = 0, z = 0;
  EXPECT_TRUE(m.GetEntryString("path", &path) && path == "CCLLL");
  EXPECT_TRUE(m.GetEntryString("seed", &seed) && seed == "0");
  EXPECT_TRUE(m.GetEntryInt("depth", &depth) && depth == 3);
  EXPECT_TRUE(m.GetEntryDouble("height_offset", &offset) &&
              offset == draco_mesh::HeightOffset(tile.facts));
  EXPECT_TRUE(m.GetEntryDouble("center_x", &x) && m.GetEntryDouble("center_y", &y) &&
              m.GetEntryDouble("center_z", &z));
  EXPECT_EQ((Vec3{x, y, z}), tile.facts.center);
  // The Decode dispatcher recognises the format.
  auto d = Decode(drc);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->facts.format_version, kDrcFormatVersion);
}

// A bitstream whose metadata was stripped still decodes: relative positions and heights.
TEST(DrcBitstream, WithoutMetadataTheValuesStayRelative) {
  const Tile tile = Build(DefaultPlanet(), P("CCLLL"), 3, true);
  auto mesh = draco_mesh::BuildMesh(tile);
  ASSERT_TRUE(mesh.ok());
  auto bare = draco_mesh::EncodeMesh(*mesh);
  ASSERT_TRUE(bare.ok());
  const DecodedTile with = RoundTrip(tile);
  auto without = DecodeDrc(bare->bytes);
  ASSERT_TRUE(without.ok()) << without.status().ToString();
  EXPECT_EQ(without->facts.format_version, 0u);
  ASSERT_EQ(without->positions.size(), with.positions.size());
  EXPECT_EQ(without->skirt_vertex_begin, with.positions.size());  // skirts unknown
  for (size_t i = 0; i < with.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(without->positions[i][k] + draco_mesh::PositionOrigin(tile.facts)[k],
                with.positions[i][k]);
    }
    EXPECT_EQ(without->heights[i] + draco_mesh::HeightOffset(tile.facts), with.heights[i]);
  }
}

// Truncations at every length and random corruptions: an error or a sound decode, no crash.
void ExpectSoundOrError(const std::string& bytes) {
  auto d = DecodeDrc(bytes);
  if (!d.ok()) return;
  ASSERT_EQ(d->normals.size(), d->positions.size());
  ASSERT_EQ(d->heights.size(), d->positions.size());
  for (const Triangle& t : d->triangles) {
    for (uint32_t i : t) ASSERT_LT(i, d->positions.size());
  }
}

TEST(DrcHostile, TruncatedAndCorruptedBytes) {
  for (bool skirts : {false, true}) {
    const std::string drc = *EncodeDrc(Build(DefaultPlanet(), P("CCLLL"), 3, skirts));
    for (size_t n = 0; n < drc.size(); ++n) {
      EXPECT_FALSE(DecodeDrc(drc.substr(0, n)).ok()) << "prefix " << n;
    }
    std::mt19937_64 rng(skirts ? 4 : 3);
    for (int trial = 0; trial < 3000; ++trial) {
      std::string bad = drc;
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int f = 0; f < flips; ++f) bad[rng() % bad.size()] = static_cast<char>(rng());
      ExpectSoundOrError(bad);
    }
  }
}

// --- Golden vectors (tests/data/drc/README.md; the same tiles as tests/data/glb). ---

const std::string kGoldenDir = std::string(PLANET_TEST_DATA_DIR) + "/drc/";

TEST(DrcGolden, FrozenFilesDecodeAsFrozen) {
  ExpectGoldenFilesDecodeAsFrozen(kGoldenDir, "drc", EncodeDrc, DecodeDrc);
}

TEST(DrcGolden, TruncatedOrCorruptedGoldenFilesAreErrors) {
  for (const GoldenTile& g : kGolden) {
    SCOPED_TRACE(g.name);
    const std::string drc = ReadFile(kGoldenDir + g.name + ".drc");
    ASSERT_FALSE(drc.empty());
    for (size_t n = 0; n < drc.size(); ++n) {
      EXPECT_FALSE(DecodeDrc(drc.substr(0, n)).ok()) << "prefix " << n;
    }
    std::mt19937_64 rng(std::hash<std::string>()(g.name));
    for (int trial = 0; trial < 500; ++trial) {
      std::string bad = drc;
      bad[rng() % bad.size()] ^= static_cast<char>(1 + rng() % 255);
      ExpectSoundOrError(bad);
    }
  }
}

// --- The measurements behind draco_mesh::Settings (PLANET_DRACO_MEASURE=1; drc.md). ---

double CpuMs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

TEST(DrcMeasure, EncoderSettings) {
  if (std::getenv("PLANET_DRACO_MEASURE") == nullptr) GTEST_SKIP() << "PLANET_DRACO_MEASURE=1";
  // A depth-8 tile of the default planet at level 10: 65,536 triangles, leaf level 18.
  const Tile tile = Build(DefaultPlanet(), P("CCLLLTRCLT"), 8, false);
  const int geometric = draco::MESH_PREDICTION_GEOMETRIC_NORMAL;
  const draco_mesh::Settings settings[] = {
      {0, 0, 12, -1},        {3, 3, 12, -1},        {4, 4, 12, -1},        {5, 5, 12, -1},
      {7, 7, 12, -1},        {10, 10, 12, -1},      {4, 4, 12, geometric}, {5, 5, 12, geometric},
      {6, 6, 12, geometric}, {7, 7, 12, geometric}, {8, 8, 12, geometric}, {6, 6, 8, geometric},
      {6, 6, 10, geometric}, {6, 6, 14, geometric}, draco_mesh::Settings()};
  const double triangles = static_cast<double>(tile.triangles.size());
  for (const draco_mesh::Settings& s : settings) {
    double encode = INFINITY, decode = INFINITY;
    size_t bytes = 0;
    for (int run = 0; run < 11; ++run) {  // the fastest run: the least disturbed
      const double t0 = CpuMs();
      auto mesh = draco_mesh::BuildMesh(tile);
      auto encoded = draco_mesh::EncodeMesh(*mesh, s);
      const double t1 = CpuMs();
      auto decoded = draco_mesh::DecodeMesh(encoded->bytes);
      auto converted = draco_mesh::ToDecodedTile(**decoded, {}, tile.facts.center,
                                                 tile.facts.min_height, UINT32_MAX);
      const double t2 = CpuMs();
      ASSERT_TRUE(converted.ok());
      bytes = encoded->bytes.size();
      encode = std::min(encode, t1 - t0);
      decode = std::min(decode, t2 - t1);
    }
    std::printf(
        "speed %2d/%2d normal bits %2d prediction %2d: %7zu B %.3f B/triangle, "
        "encode %5.1f ms, decode %5.1f ms (CPU)\n",
        s.encoding_speed, s.decoding_speed, s.normal_bits, s.normal_prediction, bytes,
        static_cast<double>(bytes) / triangles, encode, decode);
  }
}

}  // namespace
}  // namespace planet::proto
