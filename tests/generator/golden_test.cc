// Golden vectors: generation is a format. These values were produced by the first release of the
// algorithm in docs/generation.md and must never change; tests/generator/reference_generation.py
// reproduces the same file from the spec alone, in another language.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "planet/generator/subtree.h"
#include "planet/generator/vertex.h"

namespace planet::generator {
namespace {

// Checks every line "seed R V [L_d R_f] path corner x y z height morph" of a golden file (the
// bracketed fields when `with_detail`); returns the number of corners checked.
int CheckCornerFile(const std::string& name, bool with_detail) {
  std::ifstream in(std::string(PLANET_TEST_DATA_DIR) + "/" + name);
  EXPECT_TRUE(in) << "missing tests/data/" << name;
  std::string line;
  int checked = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string seed, roughness, variance, detail_roughness = "0x1.999999999999ap-2", path_text,
                                           corner, x, y, z, height, morph;
    int detail_level = 0;
    fields >> seed >> roughness >> variance;
    if (with_detail) fields >> detail_level >> detail_roughness;
    fields >> path_text >> corner >> x >> y >> z >> height >> morph;
    EXPECT_FALSE(fields.fail()) << line;
    if (fields.fail()) return checked;
    const PlanetParams params{std::stoull(seed), std::strtod(roughness.c_str(), nullptr),
                              std::strtod(variance.c_str(), nullptr), detail_level,
                              std::strtod(detail_roughness.c_str(), nullptr)};
    const Planet planet = *Planet::Create(params);
    const NodeCorners corners = ComputeNodeCorners(planet, *Path::FromString(path_text));
    const Vertex& v = corners.vertex[corner[0] - 'a'];
    const Vertex expected{std::strtod(x.c_str(), nullptr), std::strtod(y.c_str(), nullptr),
                          std::strtod(z.c_str(), nullptr), std::strtod(height.c_str(), nullptr),
                          std::strtod(morph.c_str(), nullptr)};
    EXPECT_EQ(v, expected) << line;
    ++checked;
  }
  return checked;
}

TEST(Golden, NodeCornersMatchTheFrozenFile) {
  EXPECT_EQ(CheckCornerFile("golden_corners.txt", false), 135);
}

// The fine-scale schedule (docs/generation.md §5): planets with detail_level and detail_roughness.
TEST(Golden, DetailScheduleNodeCornersMatchTheFrozenFile) {
  EXPECT_EQ(CheckCornerFile("golden_detail_corners.txt", true), 150);
}

// FNV-1a over the bit patterns of every vertex field and triangle index, in order.
uint64_t Digest(const Subtree& s) {
  uint64_t h = 0xcbf29ce484222325ULL;
  auto mix = [&](uint64_t word) {
    for (int i = 0; i < 8; ++i) {
      h ^= (word >> (8 * i)) & 0xff;
      h *= 0x100000001b3ULL;
    }
  };
  for (const Vertex& v : s.vertices) {
    for (double d : {v.x, v.y, v.z, v.height, v.morph_height}) {
      uint64_t bits;
      std::memcpy(&bits, &d, sizeof bits);
      mix(bits);
    }
  }
  for (const Triangle& t : s.triangles)
    mix(uint64_t{t[0]} | uint64_t{t[1]} << 21 | uint64_t{t[2]} << 42);
  return h;
}

TEST(Golden, SubtreeDigestsAreFrozen) {
  const Planet fig9 = *Planet::Create(PlanetParams{});
  const Planet other = *Planet::Create(PlanetParams{2013, 0.5, 0.3});
  EXPECT_EQ(Digest(*GenerateSubtree(fig9, Path(), 6)), 0xfc6b6adcce42a0f4ULL);
  EXPECT_EQ(Digest(*GenerateSubtree(fig9, *Path::FromString("CT"), 8)), 0x116723a64d4620c7ULL);
  EXPECT_EQ(Digest(*GenerateSubtree(other, *Path::FromString("RRCLTTCRLCTR"), 5)),
            0x674948ba2774299cULL);
}

TEST(Golden, DetailScheduleSubtreeDigestsAreFrozen) {
  const Planet ground = *Planet::Create(PlanetParams{0, 0.65, 0.1, 9, 0.4});
  EXPECT_EQ(Digest(*GenerateSubtree(ground, *Path::FromString("CTLRCTLRCTLRCTLRCTLR"), 6)),
            0xab549d603f664ecULL);
  // Levels up to detail_level + 1 = 10 are the Fig. 9 planet's, bit for bit.
  EXPECT_EQ(Digest(*GenerateSubtree(ground, *Path::FromString("CT"), 8)), 0x116723a64d4620c7ULL);
}

TEST(Golden, VertexHashesAreFrozen) {
  const Planet planet = *Planet::Create(PlanetParams{});
  EXPECT_EQ(planet.seed_key(), 0xe220a8397b1dcdafULL);
  LatticePoint half_ab;
  half_ab.w = {kLatticeOne / 2, kLatticeOne / 2, 0, 0};
  EXPECT_EQ(VertexHash(planet.seed_key(), half_ab), 0x3b40bf7d5494ee55ULL);
  EXPECT_EQ(UnitInterval(VertexHash(planet.seed_key(), half_ab)), 0x1.da05fbeaa4a74p-3);
}

}  // namespace
}  // namespace planet::generator
