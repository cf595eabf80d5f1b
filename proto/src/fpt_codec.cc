// fpt building blocks; the operations and their order are normative (proto/spec/fpt.md).
#include "fpt_codec.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

namespace planet::proto::fpt {

uint32_t Crc32(std::string_view bytes) {
  // Slicing by 8 (eight bytes per step through eight tables): 5x the byte-wise loop's speed.
  static const auto tables = [] {
    std::array<std::array<uint32_t, 256>, 8> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[0][i] = c;
    }
    for (uint32_t i = 0; i < 256; ++i) {
      for (int j = 1; j < 8; ++j) t[j][i] = (t[j - 1][i] >> 8) ^ t[0][t[j - 1][i] & 0xFF];
    }
    return t;
  }();
  const auto* p = reinterpret_cast<const uint8_t*>(bytes.data());
  size_t n = bytes.size();
  uint32_t crc = 0xFFFFFFFFu;
  for (; n >= 8; n -= 8, p += 8) {
    const uint32_t lo =
        crc ^ (uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24);
    crc = tables[7][lo & 0xFF] ^ tables[6][(lo >> 8) & 0xFF] ^ tables[5][(lo >> 16) & 0xFF] ^
          tables[4][lo >> 24] ^ tables[3][p[4]] ^ tables[2][p[5]] ^ tables[1][p[6]] ^
          tables[0][p[7]];
  }
  for (; n > 0; --n, ++p) crc = tables[0][(crc ^ *p) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

namespace {
void PutLittleEndian(std::string& out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
}  // namespace

void PutU16(std::string& out, uint16_t v) { PutLittleEndian(out, v, 2); }
void PutU32(std::string& out, uint32_t v) { PutLittleEndian(out, v, 4); }
void PutU64(std::string& out, uint64_t v) { PutLittleEndian(out, v, 8); }
void PutF64(std::string& out, double v) { PutU64(out, std::bit_cast<uint64_t>(v)); }

uint64_t ByteReader::Bytes(int count) {
  if (!ok_ || remaining() < static_cast<size_t>(count)) {
    ok_ = false;
    return 0;
  }
  uint64_t v = 0;
  for (int i = 0; i < count; ++i) {
    v |= uint64_t{static_cast<uint8_t>(bytes_[offset_ + i])} << (8 * i);
  }
  offset_ += count;
  return v;
}

uint8_t ByteReader::U8() { return static_cast<uint8_t>(Bytes(1)); }
uint16_t ByteReader::U16() { return static_cast<uint16_t>(Bytes(2)); }
uint32_t ByteReader::U32() { return static_cast<uint32_t>(Bytes(4)); }
uint64_t ByteReader::U64() { return Bytes(8); }
double ByteReader::F64() { return std::bit_cast<double>(Bytes(8)); }

std::string_view ByteReader::Take(size_t size) {
  if (!ok_ || remaining() < size) {
    ok_ = false;
    return {};
  }
  std::string_view out = bytes_.substr(offset_, size);
  offset_ += size;
  return out;
}

// Values of more than 16 bits are split so that every symbol's total stays far below the
// normalised range (>= 2^24): the truncation of range / total then costs under 0.006 bit.
constexpr uint64_t kMaxSymbolTotal = uint64_t{1} << 16;
constexpr uint32_t kTop = uint32_t{1} << 24;

__extension__ typedef unsigned __int128 Uint128;

// floor(n / d) == (n * m) >> 64 for m = floor((2^64 - 1) / d) + 1, every n < 2^32 and
// 2 <= d <= 2^16: n m / 2^64 exceeds n / d by at most n / 2^64 < 1 / d, too little to reach the
// next integer.
uint64_t Reciprocal(uint32_t d) { return UINT64_MAX / d + 1; }
uint32_t Divide(uint32_t n, uint64_t magic) {
  return static_cast<uint32_t>((Uint128{n} * magic) >> 64);
}

ValueModel MakeValueModel(uint64_t count) {
  ValueModel m;
  m.count = count;
  if (count > kMaxSymbolTotal) m.low_bits = static_cast<int>(std::bit_width(count - 1)) - 16;
  m.high_total = static_cast<uint32_t>(((count - 1) >> m.low_bits) + 1);
  m.high_magic = Reciprocal(m.high_total);
  return m;
}

// Inlined into Narrow: it runs once per output byte (a third of the encoder's time as a call).
[[gnu::always_inline]] inline void RangeEncoder::ShiftLow() {
  if (low_ < 0xFF000000u || low_ >= (uint64_t{1} << 32)) {
    // Emit the cached byte plus the carry, then the 0xFF bytes the carry ran through.
    const uint8_t carry = static_cast<uint8_t>(low_ >> 32);
    out_.push_back(static_cast<char>(static_cast<uint8_t>(cache_ + carry)));
    for (; cache_size_ > 1; --cache_size_) {
      out_.push_back(static_cast<char>(static_cast<uint8_t>(0xFF + carry)));
    }
    cache_size_ = 0;
    cache_ = static_cast<uint8_t>((low_ >> 24) & 0xFF);
  }
  ++cache_size_;
  low_ = (low_ & 0x00FFFFFFu) << 8;
}

void RangeEncoder::Narrow(uint32_t value, uint32_t r) {
  low_ += uint64_t{value} * r;
  range_ = r;
  while (range_ < kTop) {
    range_ <<= 8;
    ShiftLow();
  }
}

void RangeEncoder::EncodeValue(uint64_t value, const ValueModel& model) {
  int b = model.low_bits;
  Narrow(static_cast<uint32_t>(value >> b), Divide(range_, model.high_magic));
  while (b > 0) {
    const int c = std::min(b, 16);
    b -= c;
    Narrow(static_cast<uint32_t>((value >> b) & ((uint64_t{1} << c) - 1)), range_ >> c);
  }
}

std::string RangeEncoder::Finish() {
  for (int i = 0; i < 5; ++i) ShiftLow();
  return std::move(out_);
}

RangeDecoder::RangeDecoder(std::string_view stream) : stream_(stream) {
  if (stream_.size() < 5 || stream_[0] != 0) {
    ok_ = false;
    return;
  }
  for (next_ = 1; next_ < 5; ++next_) code_ = (code_ << 8) | static_cast<uint8_t>(stream_[next_]);
  if (code_ >= range_) ok_ = false;
}

bool RangeDecoder::DecodeSymbol(uint32_t total, uint32_t& value) {
  const uint32_t r = range_ / total;
  const uint32_t v = code_ / r;
  if (v >= total) return ok_ = false;
  code_ -= v * r;
  range_ = r;
  while (range_ < kTop) {
    if (next_ >= stream_.size()) return ok_ = false;
    range_ <<= 8;
    code_ = (code_ << 8) | static_cast<uint8_t>(stream_[next_++]);
  }
  value = v;
  return true;
}

bool RangeDecoder::DecodeValue(const ValueModel& model, uint64_t& value) {
  if (!ok_) return false;
  uint32_t symbol = 0;
  if (!DecodeSymbol(model.high_total, symbol)) return false;
  uint64_t v = symbol;
  for (int b = model.low_bits; b > 0;) {
    const int c = std::min(b, 16);
    b -= c;
    if (!DecodeSymbol(uint32_t{1} << c, symbol)) return false;
    v = (v << c) | symbol;
  }
  if (v >= model.count) return ok_ = false;
  value = v;
  return true;
}

ResidualRange LevelResidualRange(const generator::Planet& planet, int level, double step) {
  const double c = std::ceil(planet.delta_height(level) * 0.5 / step);
  const int64_t ci = static_cast<int64_t>(c);  // <= 2^39 for a valid planet and step
  return {-ci - 2, MakeValueModel(static_cast<uint64_t>(2 * ci + 5))};
}

int64_t QuantizeHeight(double height, double step) {
  // std::round without the library call: x - trunc(x) is exact.
  const double x = height / step;
  const int64_t t = static_cast<int64_t>(x);
  const double fraction = x - static_cast<double>(t);
  // Branch-free: the comparisons are coin flips that a branch would mispredict half the time.
  return t + static_cast<int64_t>(fraction >= 0.5) - static_cast<int64_t>(fraction <= -0.5);
}

bool IsValidStep(double step) {
  if (!(step > 0) || !(step <= 1)) return false;
  int exponent = 0;
  const double mantissa = std::frexp(step, &exponent);  // step = mantissa * 2^exponent
  return mantissa == 0.5 && exponent - 1 >= -kMaxStepExponent;
}

namespace {

double Sign(double x) { return x < 0 ? -1.0 : 1.0; }

// The decoded normal before its rounding to float.
std::array<double, 3> UnitFromOctahedral(OctahedralCode code) {
  double px = (2.0 * code.u - 65535.0) / 65535.0;
  double py = (2.0 * code.v - 65535.0) / 65535.0;
  const double pz = (1.0 - std::abs(px)) - std::abs(py);
  if (pz < 0) {
    const double fx = (1.0 - std::abs(py)) * Sign(px), fy = (1.0 - std::abs(px)) * Sign(py);
    px = fx, py = fy;
  }
  const double len = std::sqrt((px * px + py * py) + pz * pz);
  return {px / len, py / len, pz / len};
}

}  // namespace

OctahedralCode EncodeOctahedral(const generator::Normal& n) {
  const double s = std::abs(n[0]) + std::abs(n[1]) + std::abs(n[2]);
  double px = n[0] / s, py = n[1] / s;
  if (n[2] < 0) {
    const double fx = (1 - std::abs(py)) * Sign(px), fy = (1 - std::abs(px)) * Sign(py);
    px = fx, py = fy;
  }
  // Of the four grid points around (px, py), the one that decodes closest to the normal: about
  // half the error of rounding each coordinate on its own.
  auto grid = [](double p) { return std::clamp(std::floor((p + 1) * 32767.5), 0.0, 65534.0); };
  const double u0 = grid(px), v0 = grid(py);
  OctahedralCode best;
  double best_dot = -2;
  for (int i = 0; i < 4; ++i) {
    const OctahedralCode code{static_cast<uint16_t>(u0 + (i & 1)),
                              static_cast<uint16_t>(v0 + (i >> 1))};
    const std::array<double, 3> d = UnitFromOctahedral(code);
    const double dot = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
    if (dot > best_dot) best = code, best_dot = dot;
  }
  return best;
}

std::array<float, 3> DecodeOctahedral(OctahedralCode code) {
  const std::array<double, 3> n = UnitFromOctahedral(code);
  return {static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2])};
}

std::vector<uint32_t> BorderLoop(int depth) {
  using generator::LatticeIndex;
  const uint32_t n = uint32_t{1} << depth;
  std::vector<uint32_t> loop;
  loop.reserve(3 * n);
  for (uint32_t i = 0; i < n; ++i) loop.push_back(static_cast<uint32_t>(LatticeIndex(i, i)));
  for (uint32_t i = 0; i < n; ++i) loop.push_back(static_cast<uint32_t>(LatticeIndex(n, n - i)));
  for (uint32_t i = 0; i < n; ++i) loop.push_back(static_cast<uint32_t>(LatticeIndex(n - i, 0)));
  return loop;
}

RootLayout BuildRootLayout(int face_depth) {
  const uint32_t n = uint32_t{1} << face_depth;
  const size_t per_face = generator::LatticeIndex(n, n) + 1;
  // Slots of the points on the tetrahedron's six edges (0 < t < n), then its four corners.
  constexpr int kEdge[4][4] = {{-1, 0, 1, 2}, {0, -1, 3, 4}, {1, 3, -1, 5}, {2, 4, 5, -1}};
  constexpr uint32_t kUnset = 0xFFFFFFFFu;
  std::vector<uint32_t> edge_slot(6 * size_t{n + 1}, kUnset);
  std::array<uint32_t, 4> corner_slot;
  corner_slot.fill(kUnset);
  RootLayout layout;
  uint32_t next = 0;
  for (int f = 0; f < 4; ++f) {
    const int* corner = kFaceCorners[f];  // tetrahedron vertices at face corners a, b, c
    layout.global[f].resize(per_face);
    layout.first[f].resize(per_face);
    for (uint32_t r = 0; r <= n; ++r) {
      for (uint32_t k = 0; k <= r; ++k) {
        const size_t local = generator::LatticeIndex(r, k);
        uint32_t* slot = nullptr;
        int u = -1, v = -1;
        uint32_t t = 0;
        if (k == r) {
          u = corner[0], v = corner[1], t = r;  // edge a-b
        } else if (r == n) {
          u = corner[2], v = corner[1], t = k;  // edge c-b
        } else if (k == 0) {
          u = corner[0], v = corner[2], t = r;  // edge a-c
        }
        if (u >= 0) {
          if (u > v) std::swap(u, v), t = n - t;
          if (t == 0) {
            slot = &corner_slot[u];
          } else if (t == n) {
            slot = &corner_slot[v];
          } else {
            slot = &edge_slot[size_t(kEdge[u][v]) * (n + 1) + t];
          }
        }
        const bool is_new = slot == nullptr || *slot == kUnset;
        const uint32_t index = is_new ? next++ : *slot;
        if (slot != nullptr && is_new) *slot = index;
        layout.global[f][local] = index;
        layout.first[f][local] = is_new ? 1 : 0;
      }
    }
  }
  layout.corner = corner_slot;
  layout.vertex_count = next;
  return layout;
}

namespace {

std::array<float, 3> ToFloat(const std::array<double, 3>& n) {
  const double len = std::sqrt((n[0] * n[0] + n[1] * n[1]) + n[2] * n[2]);
  if (!(len > 0)) return {0, 0, 0};
  return {static_cast<float>(n[0] / len), static_cast<float>(n[1] / len),
          static_cast<float>(n[2] / len)};
}

}  // namespace

std::vector<std::array<float, 3>> MeshNormals(const std::vector<std::array<double, 3>>& pos,
                                              const std::vector<generator::Triangle>& triangles,
                                              size_t extra) {
  std::vector<std::array<double, 3>> sum(pos.size(), {0, 0, 0});
  for (const generator::Triangle& t : triangles) {
    const auto &a = pos[t[0]], &b = pos[t[1]], &c = pos[t[2]];
    const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    const double n[3] = {uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx};
    for (uint32_t i : t) {
      for (int k = 0; k < 3; ++k) sum[i][k] += n[k];
    }
  }
  std::vector<std::array<float, 3>> out;
  out.reserve(pos.size() + extra);  // room for the skirts' copies
  for (size_t i = 0; i < pos.size(); ++i) out.push_back(ToFloat(sum[i]));
  return out;
}

}  // namespace planet::proto::fpt
