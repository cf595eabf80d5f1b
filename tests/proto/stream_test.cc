// The stream's binary frame header (proto/STREAM.md §2): a golden vector, round trips and
// malformed headers.
#include "planet/proto/stream.h"

#include <gtest/gtest.h>

#include <string>

namespace planet::proto {
namespace {

StreamTileHeader Header(const char* path, uint32_t id, uint32_t length) {
  StreamTileHeader h;
  h.id = id;
  h.byte_length = length;
  h.format = Format::kFpt;
  h.depth = 6;
  h.skirts = true;
  h.path = *generator::Path::FromString(path);
  return h;
}

std::string Frame(const StreamTileHeader& h) {
  const auto bytes = EncodeStreamTileHeader(h);
  return std::string(bytes.data(), bytes.size()) + std::string(h.byte_length, 'x');
}

TEST(StreamHeader, GoldenBytes) {
  // "CLT": C=2 in bits 0-1, L=0 in bits 2-3, T=1 in bits 4-5: 0b01'00'10 = 0x12.
  const auto bytes = EncodeStreamTileHeader(Header("CLT", 0x01020304, 5));
  const unsigned char expected[24] = {'F', 'P', 'S', '1', 4,    3, 2, 1, 5, 0, 0, 0,
                                      2,   6,   3,   1,   0x12, 0, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 24; ++i) {
    EXPECT_EQ(static_cast<unsigned char>(bytes[static_cast<size_t>(i)]), expected[i]) << i;
  }
}

TEST(StreamHeader, DecodeInvertsEncodeAtEveryLevel) {
  std::string path;
  for (int level = 0; level <= generator::Path::kMaxLevel; ++level) {
    const auto h = Header(path.c_str(), static_cast<uint32_t>(level) * 7919u, 3);
    auto decoded = DecodeStreamTileHeader(Frame(h));
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EXPECT_EQ(decoded->path, h.path);
    EXPECT_EQ(decoded->id, h.id);
    EXPECT_EQ(decoded->depth, 6);
    EXPECT_TRUE(decoded->skirts);
    EXPECT_EQ(decoded->format, Format::kFpt);
    path += "LTCR"[level % 4];
  }
}

TEST(StreamHeader, MalformedHeadersAreErrors) {
  const std::string good = Frame(Header("RC", 1, 4));
  ASSERT_TRUE(DecodeStreamTileHeader(good).ok());
  auto with = [&](size_t offset, char value) {
    std::string f = good;
    f[offset] = value;
    return f;
  };
  const std::string bad[] = {
      good.substr(0, 23),               // short
      good.substr(0, good.size() - 1),  // length mismatch
      good + "y",                       // length mismatch
      with(0, 'X'),                     // magic
      with(3, '2'),                     // version
      with(12, 3),                      // format
      with(14, 31),                     // level
      with(15, 2),                      // flags
      with(16 + 1, 1),                  // path bits beyond the level
  };
  for (const std::string& frame : bad) {
    EXPECT_FALSE(DecodeStreamTileHeader(frame).ok());
  }
}

}  // namespace
}  // namespace planet::proto
