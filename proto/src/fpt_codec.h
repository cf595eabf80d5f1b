// Building blocks of the fpt format (proto/spec/fpt.md): little-endian bytes, CRC-32, the range
// coder with uniform models, octahedral normals, and the lattice orders (refinement, border loop,
// the root's four faces). Internal to planet_proto; fpt.cc puts them together.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "planet/generator/normals.h"
#include "planet/generator/planet.h"
#include "planet/generator/subtree.h"

namespace planet::proto::fpt {

inline constexpr char kMagic[4] = {'F', 'P', 'T', '1'};
inline constexpr size_t kHeaderSize = 144;
inline constexpr size_t kCornerSize = 40;  // x, y, z, height, morph height
inline constexpr size_t kNormalSize = 4;   // two u16
inline constexpr int kMaxStepExponent = 40;
// No planet's heights reach 15 (the displacement series is at most 29 * 1/2); corner values
// beyond these are hostile and would break the decoder's integer bounds.
inline constexpr double kMaxCornerHeight = 16;
inline constexpr double kMaxCornerCoordinate = 32;

// zlib's CRC-32.
uint32_t Crc32(std::string_view bytes);

void PutU16(std::string& out, uint16_t v);
void PutU32(std::string& out, uint32_t v);
void PutU64(std::string& out, uint64_t v);
void PutF64(std::string& out, double v);

// Reads little-endian values from a byte range; every read checks the bounds and a failed read
// leaves ok() false (and returns 0) so that callers can check once after a group of reads.
class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}
  uint8_t U8();
  uint16_t U16();
  uint32_t U32();
  uint64_t U64();
  double F64();
  std::string_view Take(size_t size);
  bool ok() const { return ok_; }
  size_t offset() const { return offset_; }
  size_t remaining() const { return bytes_.size() - offset_; }

 private:
  uint64_t Bytes(int count);
  std::string_view bytes_;
  size_t offset_ = 0;
  bool ok_ = true;
};

// Ranges of 2 c + 5 values with c <= 2^39 (step >= 2^-40, Δh <= 1).
inline constexpr uint64_t kMaxValueCount = (uint64_t{1} << 41);

// How a value of `count` equally likely values is coded (spec §6): one symbol of `high_total`
// (the value itself when count <= 2^16), then low_bits raw bits in chunks of at most 16. The
// magic number makes the encoder's range / high_total a multiplication (exact: see fpt_codec.cc).
struct ValueModel {
  uint64_t count = 0;
  uint32_t high_total = 0;
  uint64_t high_magic = 0;
  int low_bits = 0;
};
// Precondition: 2 <= count <= kMaxValueCount.
ValueModel MakeValueModel(uint64_t count);

// LZMA's range encoder with uniform symbols (spec §6).
class RangeEncoder {
 public:
  // Precondition: value < model.count.
  void EncodeValue(uint64_t value, const ValueModel& model);
  // Flushes and returns the stream; the encoder is spent.
  std::string Finish();

 private:
  // Narrows the range to [value * r, value * r + r) with r = range / total.
  void Narrow(uint32_t value, uint32_t r);
  void ShiftLow();
  std::string out_;
  uint64_t low_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint8_t cache_ = 0;
  uint64_t cache_size_ = 1;
};

class RangeDecoder {
 public:
  explicit RangeDecoder(std::string_view stream);
  // False if the stream is invalid (a value out of range, or bytes missing).
  bool DecodeValue(const ValueModel& model, uint64_t& value);
  bool ok() const { return ok_; }
  // True if every byte of the stream has been read: a valid stream ends exactly there.
  bool AtEnd() const { return ok_ && next_ == stream_.size(); }

 private:
  bool DecodeSymbol(uint32_t total, uint32_t& value);
  std::string_view stream_;
  size_t next_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint32_t code_ = 0;
  bool ok_ = true;
};

// The residual range of a vertex created by subdividing a node at `level` (spec §5).
struct ResidualRange {
  int64_t low = 0;
  ValueModel model;  // model.count values from low
};
ResidualRange LevelResidualRange(const generator::Planet& planet, int level, double step);

// round(h / step), half away from zero. Precondition: |h / step| < 2^53.
int64_t QuantizeHeight(double height, double step);

// True if step == 2^-e with 0 <= e <= kMaxStepExponent.
bool IsValidStep(double step);

struct OctahedralCode {
  uint16_t u = 0, v = 0;
};
OctahedralCode EncodeOctahedral(const generator::Normal& normal);
std::array<float, 3> DecodeOctahedral(OctahedralCode code);

// The border loop of a node lattice of `depth`: 3 * 2^depth lattice indices (spec §4).
std::vector<uint32_t> BorderLoop(int depth);

// Calls visit(level, m, p, q) for every non-corner point m of a lattice of `depth` in refinement
// order, with its parents p and q (lattice indices) and the level of the node it subdivides;
// `first_level` is the level of the lattice's own node (spec §5).
template <typename Visit>
void ForEachRefinement(int first_level, int depth, Visit&& visit) {
  const uint32_t n = uint32_t{1} << depth;
  int level = first_level;
  for (uint32_t s = n / 2; s >= 1; s /= 2, ++level) {
    const uint32_t t = 2 * s;
    for (uint32_t r = 0; r <= n; r += s) {
      const size_t row = generator::LatticeIndex(r, 0);
      if (r % t == 0) {
        for (uint32_t k = s; k < r; k += t) visit(level, row + k, row + k - s, row + k + s);
      } else {
        const size_t up = generator::LatticeIndex(r - s, 0);
        const size_t down = generator::LatticeIndex(r + s, 0);
        for (uint32_t k = 0; k <= r; k += t) visit(level, row + k, up + k, down + k);
        for (uint32_t k = s; k <= r; k += t) visit(level, row + k, up + k - s, down + k + s);
      }
    }
  }
}

// Where the root's four face lattices (depth face_depth) put their points in the root's vertex
// list (spec §4): global[f][i] is the root index of lattice point i of face f, and first[f][i]
// says that face f is the first to list it (so it carries its height code).
struct RootLayout {
  std::array<std::vector<uint32_t>, 4> global;
  std::array<std::vector<uint8_t>, 4> first;
  // The root index of tetrahedron vertex 0..3 (a, b, c, d).
  std::array<uint32_t, 4> corner{};
  uint32_t vertex_count = 0;
};
RootLayout BuildRootLayout(int face_depth);

// Normals of the decoded mesh (spec §7): per vertex, the normalised sum of the face normals of
// `triangles` in order, (0, 0, 0) where that sum vanishes; `extra` reserves room for skirts.
std::vector<std::array<float, 3>> MeshNormals(const std::vector<std::array<double, 3>>& positions,
                                              const std::vector<generator::Triangle>& triangles,
                                              size_t extra);

// The tetrahedron vertices (indices 0..3) at the corners (a, b, c) of face 0..3 (L, T, C, R).
inline constexpr int kFaceCorners[4][3] = {{2, 1, 0}, {0, 3, 2}, {1, 2, 3}, {3, 0, 1}};

}  // namespace planet::proto::fpt
