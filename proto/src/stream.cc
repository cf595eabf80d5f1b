// proto/STREAM.md §2: the binary frame header.
#include "planet/proto/stream.h"

#include <cstring>

namespace planet::proto {
namespace {

constexpr char kMagic[4] = {'F', 'P', 'S', '0' + kStreamVersion};

void PutU32(char* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<char>((v >> (8 * i)) & 0xff);
}
void PutU64(char* out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out[i] = static_cast<char>((v >> (8 * i)) & 0xff);
}
uint32_t GetU32(const char* in) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<uint32_t>(static_cast<unsigned char>(in[i])) << (8 * i);
  return v;
}
uint64_t GetU64(const char* in) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i)
    v |= static_cast<uint64_t>(static_cast<unsigned char>(in[i])) << (8 * i);
  return v;
}

uint8_t FormatCode(Format format) {
  switch (format) {
    case Format::kGlb:
      return 0;
    case Format::kDrc:
      return 1;
    case Format::kFpt:
      return 2;
  }
  return 255;
}

}  // namespace

std::array<char, kStreamHeaderBytes> EncodeStreamTileHeader(const StreamTileHeader& header) {
  std::array<char, kStreamHeaderBytes> out{};
  std::memcpy(out.data(), kMagic, 4);
  PutU32(out.data() + 4, header.id);
  PutU32(out.data() + 8, header.byte_length);
  out[12] = static_cast<char>(FormatCode(header.format));
  out[13] = static_cast<char>(header.depth);
  const int level = header.path.level();
  out[14] = static_cast<char>(level);
  out[15] = header.skirts ? 1 : 0;
  uint64_t letters = 0;
  for (int i = 0; i < level; ++i) {
    letters |= static_cast<uint64_t>(header.path.child_at(i)) << (2 * i);
  }
  PutU64(out.data() + 16, letters);
  return out;
}

generator::StatusOr<StreamTileHeader> DecodeStreamTileHeader(std::string_view frame) {
  using generator::Status;
  if (frame.size() < kStreamHeaderBytes) {
    return Status::InvalidArgument("stream frame shorter than its 24-byte header");
  }
  if (std::memcmp(frame.data(), kMagic, 4) != 0) {
    return Status::InvalidArgument("stream frame without the FPS1 magic");
  }
  StreamTileHeader header;
  header.id = GetU32(frame.data() + 4);
  header.byte_length = GetU32(frame.data() + 8);
  if (header.byte_length != frame.size() - kStreamHeaderBytes) {
    return Status::InvalidArgument("stream frame length does not match its header");
  }
  switch (static_cast<unsigned char>(frame[12])) {
    case 0:
      header.format = Format::kGlb;
      break;
    case 1:
      header.format = Format::kDrc;
      break;
    case 2:
      header.format = Format::kFpt;
      break;
    default:
      return Status::InvalidArgument("stream frame with an unknown format");
  }
  header.depth = static_cast<unsigned char>(frame[13]);
  const int level = static_cast<unsigned char>(frame[14]);
  const auto flags = static_cast<unsigned char>(frame[15]);
  if (level > generator::Path::kMaxLevel || (flags & ~1u) != 0) {
    return Status::InvalidArgument("stream frame with a bad level or flags");
  }
  header.skirts = (flags & 1u) != 0;
  const uint64_t letters = GetU64(frame.data() + 16);
  if (level < 32 && (letters >> (2 * level)) != 0) {
    return Status::InvalidArgument("stream frame with path bits beyond its level");
  }
  generator::Path path;
  for (int i = 0; i < level; ++i) {
    path = path.child(static_cast<generator::Child>((letters >> (2 * i)) & 3u));
  }
  header.path = path;
  return header;
}

}  // namespace planet::proto
