// The lattice's wire formats: the binary pinned by a golden vector and by hand-read header
// fields, round trips, hostile input, and the JSON's exact numbers.
#include "planet/proto/lattice_format.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

namespace planet::proto {
namespace {

using generator::BuildLattice;
using generator::Lattice;
using generator::Planet;
using generator::PlanetParams;

const std::string kGolden = std::string(PLANET_TEST_DATA_DIR) + "/lattice/seed0_level2.bin";

std::string ReadFile(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <typename T>
T Read(const std::string& bytes, size_t offset) {
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof value);  // the tests run little-endian
  return value;
}

TEST(LatticeFormat, BinaryMatchesTheGoldenVector) {
  const PlanetParams params;  // seed 0, the Fig. 9 parameters
  const Lattice lattice = *BuildLattice(*Planet::Create(params), 2);
  const std::string bytes = EncodeLatticeBinary(lattice, params);
  if (std::getenv("PLANET_UPDATE_GOLDEN")) std::ofstream(kGolden, std::ios::binary) << bytes;
  const std::string golden = ReadFile(kGolden);
  ASSERT_FALSE(golden.empty()) << kGolden;
  EXPECT_EQ(bytes, golden) << "the lattice binary changed: bump kLatticeFormatVersion";
}

TEST(LatticeFormat, GoldenHeaderReadsAsTheSpecSays) {
  const std::string golden = ReadFile(kGolden);
  ASSERT_EQ(golden.size(), 40u + 56u * 10u);  // level 2: 4^2 / 2 + 2 vertices
  EXPECT_EQ(golden.substr(0, 4), "FPLT");
  EXPECT_EQ(Read<uint32_t>(golden, 4), 1u);
  EXPECT_EQ(Read<uint32_t>(golden, 8), 2u);
  EXPECT_EQ(Read<uint32_t>(golden, 12), 10u);
  EXPECT_EQ(Read<uint64_t>(golden, 16), 0u);
  EXPECT_EQ(Read<double>(golden, 24), 0.65);
  EXPECT_EQ(Read<double>(golden, 32), 0.1);
  // Vertex 0 is face L's corner a, the tetrahedron's vertex c, undisplaced.
  const generator::Vertex& c = generator::TetrahedronVertex(2);
  EXPECT_EQ(Read<double>(golden, 40), c.x);
  EXPECT_EQ(Read<double>(golden, 48), c.y);
  EXPECT_EQ(Read<double>(golden, 56), c.z);
  EXPECT_EQ(Read<double>(golden, 40 + 24 * 10), 0.0) << "its height";
  // Its ring: three neighbours, then three empty slots.
  const size_t ring = 40 + 32 * 10;
  EXPECT_NE(Read<uint32_t>(golden, ring + 8), 0xffffffffu);
  for (int k = 3; k < 6; ++k) EXPECT_EQ(Read<uint32_t>(golden, ring + 4 * k), 0xffffffffu);
}

TEST(LatticeFormat, BinaryRoundTripsExactly) {
  const PlanetParams params{99, 0.5, 0.25};
  const Lattice lattice = *BuildLattice(*Planet::Create(params), 5);
  auto decoded = DecodeLatticeBinary(EncodeLatticeBinary(lattice, params));
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  EXPECT_EQ(decoded->params.seed, 99u);
  EXPECT_EQ(decoded->params.roughness, 0.5);
  EXPECT_EQ(decoded->params.variance, 0.25);
  EXPECT_EQ(decoded->lattice.level, 5);
  EXPECT_EQ(decoded->lattice.neighbours, lattice.neighbours);
  ASSERT_EQ(decoded->lattice.vertices.size(), lattice.vertices.size());
  for (size_t i = 0; i < lattice.vertices.size(); ++i) {
    const auto& x = decoded->lattice.vertices[i];
    const auto& y = lattice.vertices[i];
    EXPECT_EQ(x.x, y.x);
    EXPECT_EQ(x.y, y.y);
    EXPECT_EQ(x.z, y.z);
    EXPECT_EQ(x.height, y.height);
  }
}

TEST(LatticeFormat, MalformedBinaryIsAStatusNeverACrash) {
  const std::string good = ReadFile(kGolden);
  ASSERT_FALSE(good.empty());
  for (size_t size = 0; size < good.size(); size += 7) {
    EXPECT_FALSE(DecodeLatticeBinary(good.substr(0, size)).ok()) << "truncated to " << size;
  }
  EXPECT_FALSE(DecodeLatticeBinary(good + "x").ok()) << "trailing bytes";
  auto patched = [&](size_t offset, uint32_t value) {
    std::string bytes = good;
    std::memcpy(bytes.data() + offset, &value, 4);
    return DecodeLatticeBinary(bytes);
  };
  EXPECT_FALSE(patched(0, 0x54504c46).ok()) << "magic";
  EXPECT_FALSE(patched(4, 2).ok()) << "a future version";
  EXPECT_FALSE(patched(8, 0).ok()) << "level 0";
  EXPECT_FALSE(patched(8, 3).ok()) << "level not matching the count";
  EXPECT_FALSE(patched(12, 0xfffffff0u).ok()) << "a huge count";
  const size_t rings = 40 + 32 * 10;
  EXPECT_FALSE(patched(rings, 10).ok()) << "neighbour index out of range";
  EXPECT_FALSE(patched(rings + 4, 0xffffffffu).ok()) << "a gap in the ring";
  EXPECT_FALSE(patched(rings + 16, 1).ok()) << "a corner's empty slot filled";
  EXPECT_TRUE(DecodeLatticeBinary(good).ok());
}

TEST(LatticeFormat, JsonCarriesTheSameGraphWithExactNumbers) {
  const PlanetParams params{7, 0.65, 0.1};
  const Lattice lattice = *BuildLattice(*Planet::Create(params), 3);
  const auto json = nlohmann::json::parse(EncodeLatticeJson(lattice, params));
  EXPECT_EQ(json["format"], "planet-lattice");
  EXPECT_EQ(json["version"], 1);
  EXPECT_EQ(json["seed"], 7);
  EXPECT_EQ(json["level"], 3);
  const size_t n = lattice.vertices.size();
  ASSERT_EQ(json["vertex_count"].get<size_t>(), n);
  ASSERT_EQ(json["positions"].size(), n);
  ASSERT_EQ(json["heights"].size(), n);
  ASSERT_EQ(json["neighbors"].size(), n);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_EQ(json["positions"][i][0].get<double>(), lattice.vertices[i].x);
    EXPECT_EQ(json["positions"][i][2].get<double>(), lattice.vertices[i].z);
    EXPECT_EQ(json["heights"][i].get<double>(), lattice.vertices[i].height);
    const auto& ring = json["neighbors"][i];
    ASSERT_EQ(ring.size(), static_cast<size_t>(lattice.degree(i)));
    for (size_t k = 0; k < ring.size(); ++k)
      EXPECT_EQ(ring[k].get<uint32_t>(), lattice.neighbours[i][k]);
  }
}

}  // namespace
}  // namespace planet::proto
