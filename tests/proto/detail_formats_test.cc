// The fine-scale schedule in the wire formats: glb extras and drc metadata carry detail_level and
// detail_roughness only when the schedule is on, fpt writes such tiles as format version 2; every
// format decodes them back, and tiles without the schedule keep their version-1 bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "fpt_codec.h"
#include "planet/proto/formats.h"
#include "planet/proto/tile.h"

namespace planet::proto {
namespace {

Tile MakeTile(const PlanetParams& params, const char* path, int depth, bool skirts) {
  auto info = MakePlanetInfo(params, kDefaultWaterFraction);
  EXPECT_TRUE(info.ok()) << info.status().ToString();
  auto tile = BuildTile(*info, *Path::FromString(path), depth, skirts);
  EXPECT_TRUE(tile.ok()) << tile.status().ToString();
  return *tile;
}

const PlanetParams kGround{0, 0.65, 0.1, 9, 0.4};

TEST(DetailFormats, EveryFormatCarriesTheScheduleBack) {
  // A deep tile, where the schedule's ranges are what the fpt coder needs.
  const Tile tile = MakeTile({5, 0.65, 0.1, 3, 0.3}, "CLTRCLTRCLTRCLTRCLTR", 6, true);
  for (Format format : {Format::kGlb, Format::kDrc, Format::kFpt}) {
    SCOPED_TRACE(std::string(FormatName(format)));
    auto bytes = Encode(tile, format);
    ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
    auto decoded = Decode(*bytes);
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EXPECT_EQ(decoded->facts.planet.params.detail_level, 3);
    EXPECT_EQ(decoded->facts.planet.params.detail_roughness, 0.3);
    ASSERT_EQ(decoded->heights.size(), tile.vertices.size());
    // fpt quantises heights to step / 2; glb and drc carry floats.
    for (size_t i = 0; i < tile.vertices.size(); ++i) {
      ASSERT_LE(std::abs(decoded->heights[i] - tile.vertices[i].height),
                format == Format::kFpt ? tile.facts.position_step : 1e-6)
          << i;
    }
  }
}

TEST(DetailFormats, FptIsVersionTwoWithTheScheduleAndVersionOneWithout) {
  const Tile ground = MakeTile(kGround, "CCLLLT", 4, true);
  const Tile plain = MakeTile({0, 0.65, 0.1}, "CCLLLT", 4, true);
  auto g = EncodeFpt(ground), p = EncodeFpt(plain);
  ASSERT_TRUE(g.ok() && p.ok());
  uint32_t gv = 0, pv = 0;
  std::memcpy(&gv, g->data() + 4, 4);
  std::memcpy(&pv, p->data() + 4, 4);
  EXPECT_EQ(gv, kFptDetailFormatVersion);
  EXPECT_EQ(pv, kFptFormatVersion);
  EXPECT_EQ(static_cast<uint8_t>((*g)[14]), 9);
  double rf = 0;
  std::memcpy(&rf, g->data() + 144, 8);
  EXPECT_EQ(rf, 0.4);
  auto decoded = DecodeFpt(*g);
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  EXPECT_EQ(decoded->facts.format_version, kFptDetailFormatVersion);
}

TEST(DetailFormats, GlbAndDrcWithoutTheScheduleHaveNoDetailEntries) {
  const Tile plain = MakeTile({0, 0.65, 0.1}, "CCLLLT", 3, false);
  for (Format format : {Format::kGlb, Format::kDrc}) {
    auto bytes = Encode(plain, format);
    ASSERT_TRUE(bytes.ok());
    EXPECT_EQ(bytes->find("detail_level"), std::string::npos);
    auto decoded = Decode(*bytes);
    ASSERT_TRUE(decoded.ok());
    EXPECT_EQ(decoded->facts.planet.params.detail_level, 0);
  }
  auto glb = Encode(MakeTile(kGround, "CCLLLT", 3, false), Format::kGlb);
  ASSERT_TRUE(glb.ok());
  EXPECT_NE(glb->find("\"detail_level\":9"), std::string::npos);
}

TEST(DetailFormats, MalformedVersionTwoHeadersAreRefused) {
  auto good = EncodeFpt(MakeTile(kGround, "CCLLLT", 3, false));
  ASSERT_TRUE(good.ok());
  // Each edit with the CRC recomputed, so that the field checks, not the checksum, refuse it.
  auto modified = [&](auto change) {
    std::string b = *good;
    change(b);
    b.resize(b.size() - 4);
    fpt::PutU32(b, fpt::Crc32(b));
    return DecodeFpt(b);
  };
  ASSERT_TRUE(modified([](std::string&) {}).ok());
  auto put_rf = [](double rf) {
    return [rf](std::string& b) { std::memcpy(b.data() + 144, &rf, 8); };
  };
  EXPECT_FALSE(modified([](std::string& b) { b[14] = 0; }).ok());
  EXPECT_FALSE(modified([](std::string& b) { b[14] = 31; }).ok());
  EXPECT_FALSE(modified([](std::string& b) { b[15] = 1; }).ok());
  EXPECT_FALSE(modified(put_rf(0.0)).ok());
  EXPECT_FALSE(modified(put_rf(1.5)).ok());
  EXPECT_FALSE(modified(put_rf(std::nan(""))).ok());
  EXPECT_FALSE(modified([](std::string& b) { b.resize(150); }).ok());
  uint32_t one = 1, three = 3;  // as version 1 the layout is off by the 8 bytes of R_f
  EXPECT_FALSE(modified([&](std::string& b) { std::memcpy(b.data() + 4, &one, 4); }).ok());
  EXPECT_FALSE(modified([&](std::string& b) { std::memcpy(b.data() + 4, &three, 4); }).ok());
}

}  // namespace
}  // namespace planet::proto
