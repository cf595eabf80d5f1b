// fpt golden vectors (tests/data/fpt, proto/spec/fpt.md §10) and hostile bytes derived from them.
//
// The files are frozen: these tests check them and never rewrite them, except when run with
//   PLANET_REGENERATE_FPT_GOLDEN=1 build/bin/proto_tests --gtest_filter='FptGolden.*'
// which rewrites every <name>.fpt from BuildTile + EncodeFpt and <name>.expected.json from
// DecodeFpt of it. Do that only for a new format version (and then in new files).
#include <gtest/gtest.h>

#include <bit>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fpt_codec.h"
#include "planet/proto/formats.h"

namespace planet::proto {
namespace {

struct GoldenCase {
  const char* name;
  PlanetParams params;
  double water;
  const char* path;
  int depth;
  bool skirts;
};

const std::vector<GoldenCase>& Cases() {
  static const std::vector<GoldenCase> cases = {
      {"cclll_d3", {0, 0.65, 0.1}, kDefaultWaterFraction, "CCLLL", 3, false},
      {"deep28_d2_skirts",
       {0, 0.65, 0.1},
       kDefaultWaterFraction,
       "TRCLTRCLTRCLTRCLTRCLTRCLTRCL",
       2,
       true},
      {"seed_lrt_d3_skirts", {12345678901234567890ull, 0.8, 0.3}, 0.5, "LRT", 3, true},
      {"root_d2", {0, 0.65, 0.1}, kDefaultWaterFraction, "", 2, false},
      {"t_d0_skirts", {0, 0.65, 0.1}, kDefaultWaterFraction, "T", 0, true},
      // Format version 2: the ground preset's fine-scale schedule (docs/generation.md §5).
      {"ground_deep20_d3_skirts",
       {0, 0.65, 0.1, 9, 0.4},
       kDefaultWaterFraction,
       "CCLLLTRCLTRCLTRCLTRC",
       3,
       true},
  };
  return cases;
}

std::string DataPath(const std::string& file) {
  return std::string(PLANET_TEST_DATA_DIR) + "/fpt/" + file;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  ASSERT_TRUE(out.good()) << path;
}

std::string Hex64(double v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "\"%016llx\"",
                static_cast<unsigned long long>(std::bit_cast<uint64_t>(v)));
  return buf;
}

std::string Hex32(float v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "\"%08x\"", static_cast<unsigned>(std::bit_cast<uint32_t>(v)));
  return buf;
}

// The expectation file: the decoded tile, every f64 as its bits (web/test/fpt.test.mjs reads it).
std::string DumpExpectation(const DecodedTile& d, size_t file_size) {
  const TileFacts& f = d.facts;
  const PlanetInfo& p = f.planet;
  std::ostringstream o;
  o << "{\n"
    << "  \"about\": \"fpt golden vector (proto/spec/fpt.md): the decoded tile of the .fpt file "
       "beside it. f64 values are the 16 hex digits of their IEEE-754 bits, f32 values 8.\",\n"
    << "  \"bytes\": " << file_size << ",\n"
    << "  \"facts\": {\n"
    << "    \"formatVersion\": " << f.format_version << ",\n"
    << "    \"generationVersion\": " << f.generation_version << ",\n"
    << "    \"path\": \"" << f.path.ToString() << "\",\n"
    << "    \"depth\": " << f.depth << ",\n"
    << "    \"skirts\": " << (f.skirts ? "true" : "false") << ",\n"
    << "    \"seed\": \"" << p.params.seed << "\",\n"
    << "    \"roughness\": " << Hex64(p.params.roughness) << ",\n"
    << "    \"variance\": " << Hex64(p.params.variance) << ",\n";
  if (p.params.detail_level > 0) {  // format version 2 only: version 1 files stay as they were
    o << "    \"detailLevel\": " << p.params.detail_level << ",\n"
      << "    \"detailRoughness\": " << Hex64(p.params.detail_roughness) << ",\n";
  }
  o << "    \"waterFraction\": " << Hex64(p.water_fraction) << ",\n"
    << "    \"seaLevel\": " << Hex64(p.sea_level) << ",\n"
    << "    \"planetMinHeight\": " << Hex64(p.min_height) << ",\n"
    << "    \"planetMaxHeight\": " << Hex64(p.max_height) << ",\n"
    << "    \"center\": [" << Hex64(f.center[0]) << ", " << Hex64(f.center[1]) << ", "
    << Hex64(f.center[2]) << "],\n"
    << "    \"radius\": " << Hex64(f.radius) << ",\n"
    << "    \"minHeight\": " << Hex64(f.min_height) << ",\n"
    << "    \"maxHeight\": " << Hex64(f.max_height) << ",\n"
    << "    \"geometricError\": " << Hex64(f.geometric_error) << ",\n"
    << "    \"positionStep\": " << Hex64(f.position_step) << "\n"
    << "  },\n"
    << "  \"skirtVertexBegin\": " << d.skirt_vertex_begin << ",\n"
    << "  \"skirtTriangleBegin\": " << d.skirt_triangle_begin << ",\n"
    << "  \"vertexFields\": [\"x\", \"y\", \"z\", \"height\", \"morphHeight\", \"nx\", \"ny\", "
       "\"nz\"],\n"
    << "  \"vertices\": [\n";
  for (size_t i = 0; i < d.positions.size(); ++i) {
    o << "    [" << Hex64(d.positions[i][0]) << ", " << Hex64(d.positions[i][1]) << ", "
      << Hex64(d.positions[i][2]) << ", " << Hex64(d.heights[i]) << ", "
      << Hex64(d.morph_heights[i]) << ", " << Hex32(d.normals[i][0]) << ", "
      << Hex32(d.normals[i][1]) << ", " << Hex32(d.normals[i][2]) << "]"
      << (i + 1 < d.positions.size() ? ",\n" : "\n");
  }
  o << "  ],\n  \"triangles\": [\n";
  for (size_t i = 0; i < d.triangles.size(); ++i) {
    const Triangle& t = d.triangles[i];
    o << "    [" << t[0] << ", " << t[1] << ", " << t[2] << "]"
      << (i + 1 < d.triangles.size() ? ",\n" : "\n");
  }
  o << "  ]\n}\n";
  return o.str();
}

StatusOr<std::string> EncodeCase(const GoldenCase& c) {
  auto info = MakePlanetInfo(c.params, c.water);
  if (!info.ok()) return info.status();
  auto tile = BuildTile(*info, *Path::FromString(c.path), c.depth, c.skirts);
  if (!tile.ok()) return tile.status();
  return EncodeFpt(*tile);
}

TEST(FptGolden, Regenerate) {
  if (std::getenv("PLANET_REGENERATE_FPT_GOLDEN") == nullptr) {
    GTEST_SKIP() << "set PLANET_REGENERATE_FPT_GOLDEN=1 to rewrite tests/data/fpt";
  }
  for (const GoldenCase& c : Cases()) {
    auto bytes = EncodeCase(c);
    ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
    auto decoded = DecodeFpt(*bytes);
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    WriteFile(DataPath(std::string(c.name) + ".fpt"), *bytes);
    WriteFile(DataPath(std::string(c.name) + ".expected.json"),
              DumpExpectation(*decoded, bytes->size()));
  }
}

TEST(FptGolden, FrozenFilesDecodeToTheirExpectations) {
  for (const GoldenCase& c : Cases()) {
    SCOPED_TRACE(c.name);
    const std::string bytes = ReadFile(DataPath(std::string(c.name) + ".fpt"));
    ASSERT_FALSE(bytes.empty()) << "missing golden file";
    auto decoded = Decode(bytes);  // through the dispatch on "FPT1"
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    const std::string got = DumpExpectation(*decoded, bytes.size());
    const std::string want = ReadFile(DataPath(std::string(c.name) + ".expected.json"));
    if (got == want) continue;
    std::istringstream g(got), w(want);
    std::string gl, wl;
    for (int line = 1; std::getline(w, wl); ++line) {
      std::getline(g, gl);
      ASSERT_EQ(gl, wl) << "first difference at line " << line;
    }
    FAIL() << "the decoded tile has more lines than the expectation";
  }
}

// The encoder still writes the frozen bytes. Only the border normals may differ: they are the
// generator's (normals.h), which fpt carries but does not define.
TEST(FptGolden, EncoderReproducesTheFrozenBytesApartFromBorderNormals) {
  for (const GoldenCase& c : Cases()) {
    SCOPED_TRACE(c.name);
    const std::string frozen = ReadFile(DataPath(std::string(c.name) + ".fpt"));
    auto fresh = EncodeCase(c);
    ASSERT_TRUE(fresh.ok()) << fresh.status().ToString();
    ASSERT_EQ(fresh->size(), frozen.size());
    const bool root = std::string(c.path).empty();
    const size_t normals = fpt::kHeaderSize + (root ? 4 : 3) * fpt::kCornerSize;
    const size_t normals_end = normals + (root ? 0 : 3 * (size_t{1} << c.depth)) * 4;
    EXPECT_EQ(fresh->substr(0, normals), frozen.substr(0, normals));
    EXPECT_EQ(fresh->substr(normals_end, frozen.size() - 4 - normals_end),
              frozen.substr(normals_end, frozen.size() - 4 - normals_end));
    if (fresh->substr(normals, normals_end - normals) !=
        frozen.substr(normals, normals_end - normals)) {
      std::printf("[fpt] %s: the generator's border normals changed since the golden file\n",
                  c.name);
    }
  }
}

void FixCrc(std::string& bytes) {
  std::string crc;
  fpt::PutU32(crc, fpt::Crc32(std::string_view(bytes).substr(0, bytes.size() - 4)));
  bytes.replace(bytes.size() - 4, 4, crc);
}

std::vector<std::string> Goldens() {
  std::vector<std::string> out;
  for (const GoldenCase& c : Cases())
    out.push_back(ReadFile(DataPath(std::string(c.name) + ".fpt")));
  return out;
}

TEST(FptHostile, EveryTruncationIsAnError) {
  for (const std::string& bytes : Goldens()) {
    ASSERT_GT(bytes.size(), 200u);
    for (size_t n = 0; n < bytes.size(); ++n) {
      EXPECT_FALSE(DecodeFpt(std::string_view(bytes).substr(0, n)).ok()) << n;
    }
    EXPECT_FALSE(DecodeFpt(bytes + '\0').ok());
  }
}

TEST(FptHostile, CorruptedBytesAreErrors) {
  std::mt19937_64 rng(1);
  for (const std::string& golden : Goldens()) {
    for (size_t i = 0; i < golden.size(); ++i) {
      for (uint8_t flip : {uint8_t{0x01}, uint8_t{0x80}, static_cast<uint8_t>(rng() | 1)}) {
        std::string bytes = golden;
        bytes[i] = static_cast<char>(bytes[i] ^ flip);
        EXPECT_FALSE(DecodeFpt(bytes).ok()) << i;
      }
    }
    for (int trial = 0; trial < 500; ++trial) {
      std::string bytes = golden;
      for (int k = 0; k < 1 + trial % 8; ++k)
        bytes[rng() % bytes.size()] ^= static_cast<char>(1 + rng() % 255);
      if (bytes != golden) {
        EXPECT_FALSE(DecodeFpt(bytes).ok());
      }
    }
  }
}

// Past the checksum (recomputed after corrupting): the parser itself sees hostile bytes. Either
// an error or a self-consistent tile; never a crash (run this under ASan too).
TEST(FptHostile, CorruptionBehindAValidChecksumNeverCrashes) {
  std::mt19937_64 rng(2);
  int decoded = 0, rejected = 0;
  auto check = [&](std::string bytes) {
    FixCrc(bytes);
    auto tile = DecodeFpt(bytes);
    if (!tile.ok()) {
      ++rejected;
      return;
    }
    ++decoded;
    const size_t n = tile->positions.size();
    ASSERT_EQ(tile->heights.size(), n);
    ASSERT_EQ(tile->morph_heights.size(), n);
    ASSERT_EQ(tile->normals.size(), n);
    for (const Triangle& t : tile->triangles) {
      for (uint32_t i : t) ASSERT_LT(i, n);
    }
  };
  for (const std::string& golden : Goldens()) {
    for (size_t i = 0; i + 4 < golden.size(); ++i) {
      for (int flip : {0x01, 0x10, 0x80, 0xFF}) {
        std::string bytes = golden;
        bytes[i] = static_cast<char>(bytes[i] ^ flip);
        check(bytes);
      }
    }
    for (int trial = 0; trial < 2000; ++trial) {
      std::string bytes = golden;
      const size_t start = fpt::kHeaderSize + rng() % (bytes.size() - fpt::kHeaderSize - 4);
      for (size_t k = start; k < bytes.size() - 4 && k < start + 1 + trial % 16; ++k) {
        bytes[k] = static_cast<char>(rng());
      }
      check(bytes);
    }
  }
  std::printf("[fpt] corrupted behind a valid checksum: %d rejected, %d decoded\n", rejected,
              decoded);
  EXPECT_GT(rejected, 0);
}

template <typename T>
void Put(std::string& bytes, size_t offset, T value) {
  std::memcpy(bytes.data() + offset, &value, sizeof value);  // little-endian host
}

TEST(FptHostile, CraftedHeadersAreRejectedWithClearErrors) {
  const std::string golden = Goldens()[0];  // CCLLL, depth 3
  auto code = [](std::string bytes, bool fix_crc = true) {
    if (fix_crc) FixCrc(bytes);
    auto tile = DecodeFpt(bytes);
    EXPECT_FALSE(tile.ok());
    return tile.ok() ? std::string("ok") : tile.status().ToString();
  };
  auto modified = [&](auto edit) {
    std::string bytes = golden;
    edit(bytes);
    return bytes;
  };
  EXPECT_EQ(code("GIF89a", false).rfind("invalid_argument", 0), 0u);
  EXPECT_EQ(code(modified([](std::string& b) { Put<uint32_t>(b, 4, 3); })).rfind("out_of_range", 0),
            0u);
  // Version 2 (the fine-scale schedule) is known, but a version-1 layout labelled 2 has a zero
  // detail level and is refused.
  EXPECT_EQ(
      code(modified([](std::string& b) { Put<uint32_t>(b, 4, 2); })).rfind("invalid_argument", 0),
      0u);
  EXPECT_EQ(code(modified([](std::string& b) { Put<uint32_t>(b, 8, 2); })).rfind("out_of_range", 0),
            0u);
  code(modified([](std::string& b) { b[13] = 2; }));                                // unknown flag
  code(modified([](std::string& b) { b[14] = 1; }));                                // reserved
  code(modified([](std::string& b) { Put<uint64_t>(b, 16, 0); }));                  // not a path
  code(modified([](std::string& b) { Put<uint64_t>(b, 16, uint64_t{1} << 63); }));  // root
  code(modified([](std::string& b) { b[12] = 13; }));                               // depth > 12
  code(modified([](std::string& b) { Put<double>(b, 32, 1.5); }));                  // roughness
  code(modified([](std::string& b) { Put<double>(b, 40, NAN); }));                  // variance
  code(modified([](std::string& b) { Put<double>(b, 48, -0.1); }));                 // water
  code(modified([](std::string& b) { Put<double>(b, 104, INFINITY); }));            // radius
  code(modified([](std::string& b) { Put<double>(b, 136, 0.3); }));                 // step
  code(modified([](std::string& b) { Put<double>(b, 136, 0x1p-41); }));             // step too fine
  code(modified([](std::string& b) { Put<double>(b, 144 + 24, 1e300); }));          // corner height
  code(modified([](std::string& b) { Put<double>(b, 144 + 8, NAN); }));             // corner y
  const size_t stream = fpt::kHeaderSize + 3 * fpt::kCornerSize + 24 * 4;
  code(modified([&](std::string& b) { Put<uint32_t>(b, stream, 0xFFFFFFFFu); }));  // length
  code(modified([&](std::string& b) { b[stream + 4] = 1; }));  // the stream's first byte

  // A header that claims depth 12 with a 5-byte stream: refused before allocating 8.4 M vertices.
  std::string big = golden.substr(0, fpt::kHeaderSize + 3 * fpt::kCornerSize);
  big[12] = 12;
  big += std::string(3 * 4096 * 4, '\0');
  fpt::PutU32(big, 5);
  big += std::string(5, '\0');
  fpt::PutU32(big, 0);
  EXPECT_NE(code(big).find("too short"), std::string::npos);
}

}  // namespace
}  // namespace planet::proto
