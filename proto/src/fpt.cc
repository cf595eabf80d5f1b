// The fpt format (proto/spec/fpt.md): facts, exact corners, border normals and range-coded
// height residuals; the decoder rebuilds positions with the generator's midpoint operations.
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "fpt_codec.h"
#include "planet/proto/formats.h"

namespace planet::proto {
namespace {

using generator::LatticeIndex;
using generator::Planet;
using generator::Vertex;

constexpr int kMaxLevels = Path::kMaxLevel + 1;
using LevelRanges = std::array<fpt::ResidualRange, kMaxLevels>;

LevelRanges MakeRanges(const Planet& planet, double step) {
  LevelRanges ranges{};
  for (int level = 0; level < kMaxLevels; ++level) {
    ranges[level] = fpt::LevelResidualRange(planet, level, step);
  }
  return ranges;
}

// The counts every reader and writer derives from (path, depth) alone.
struct Shape {
  bool root = false;
  int depth = 0;
  int face_depth = 0;  // the lattice depth: depth, or depth - 1 for each of the root's faces
  size_t corners = 0;
  size_t border = 0;
  size_t vertices = 0;  // lattice vertices, skirts excluded
  size_t coded = 0;     // vertices with a height code
};

Shape MakeShape(Path path, int depth) {
  Shape s;
  s.root = path.is_root();
  s.depth = depth;
  s.face_depth = s.root ? depth - 1 : depth;
  s.corners = s.root ? 4 : 3;
  s.border = s.root ? 0 : 3 * (size_t{1} << depth);
  s.vertices = generator::SubtreeVertexCount(path, depth);
  s.coded = s.vertices - s.corners;
  return s;
}

bool AllFinite(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

bool ValidCorner(const Vertex& v) {
  return AllFinite({v.x, v.y, v.z, v.height, v.morph_height}) &&
         std::abs(v.x) <= fpt::kMaxCornerCoordinate && std::abs(v.y) <= fpt::kMaxCornerCoordinate &&
         std::abs(v.z) <= fpt::kMaxCornerCoordinate &&
         std::abs(v.height) <= fpt::kMaxCornerHeight &&
         std::abs(v.morph_height) <= fpt::kMaxCornerHeight;
}

// Everything in the facts that decoding relies on (spec §3), shared by encoder and decoder.
Status ValidateFacts(const TileFacts& f) {
  if (Status s = generator::ValidateSubtree(f.path, f.depth); !s.ok()) return s;
  if (f.skirts && f.path.is_root()) {
    return Status::InvalidArgument("the root tile (the whole planet) has no skirts");
  }
  if (auto planet = Planet::Create(f.planet.params); !planet.ok()) return planet.status();
  const PlanetInfo& p = f.planet;
  if (!(p.water_fraction >= 0 && p.water_fraction <= 1)) {
    return Status::InvalidArgument("water fraction must be in [0, 1]");
  }
  if (!AllFinite({p.sea_level, p.min_height, p.max_height, f.center[0], f.center[1], f.center[2],
                  f.radius, f.min_height, f.max_height, f.geometric_error})) {
    return Status::InvalidArgument("tile facts must be finite numbers");
  }
  if (f.radius < 0 || f.geometric_error < 0) {
    return Status::InvalidArgument("radius and geometric error must not be negative");
  }
  if (!fpt::IsValidStep(f.position_step)) {
    return Status::InvalidArgument("position step must be a power of two 2^-e, 0 <= e <= 40");
  }
  return Status::Ok();
}

void WriteVertex(std::string& out, const Vertex& v) {
  for (double x : {v.x, v.y, v.z, v.height, v.morph_height}) fpt::PutF64(out, x);
}

Vertex ReadVertex(fpt::ByteReader& in) {
  Vertex v;
  v.x = in.F64(), v.y = in.F64(), v.z = in.F64();
  v.height = in.F64(), v.morph_height = in.F64();
  return v;
}

// The lattice indices of a node's corners a, b, c.
std::array<uint32_t, 3> NodeCornerIndices(int depth) {
  const uint32_t n = uint32_t{1} << depth;
  return {0, static_cast<uint32_t>(LatticeIndex(n, n)), static_cast<uint32_t>(LatticeIndex(n, 0))};
}

template <size_t N>
Status WriteCorners(std::string& out, const Tile& tile, const std::array<uint32_t, N>& indices) {
  for (uint32_t i : indices) {
    if (!ValidCorner(tile.vertices[i])) {
      return Status::InvalidArgument("tile corners must be finite and within range");
    }
    WriteVertex(out, tile.vertices[i]);
  }
  return Status::Ok();
}

void WriteFacts(std::string& out, const TileFacts& f) {
  const PlanetInfo& p = f.planet;
  const bool detail = FptFormatVersion(p.params) == kFptDetailFormatVersion;
  out.append(fpt::kMagic, 4);
  fpt::PutU32(out, FptFormatVersion(p.params));
  fpt::PutU32(out, f.generation_version);
  out.push_back(static_cast<char>(f.depth));
  out.push_back(static_cast<char>(f.skirts ? 1 : 0));
  // Version 1: two reserved zero bytes. Version 2: the detail level, then one reserved zero byte.
  out.push_back(static_cast<char>(detail ? p.params.detail_level : 0));
  out.push_back(0);
  fpt::PutU64(out, f.path.id());
  fpt::PutU64(out, p.params.seed);
  for (double x : {p.params.roughness, p.params.variance, p.water_fraction, p.sea_level,
                   p.min_height, p.max_height, f.center[0], f.center[1], f.center[2], f.radius,
                   f.min_height, f.max_height, f.geometric_error, f.position_step}) {
    fpt::PutF64(out, x);
  }
  if (detail) fpt::PutF64(out, p.params.detail_roughness);
}

// Reads the fixed header after magic and version (f.format_version, 1 or 2); the caller checks
// in.ok().
Status ReadFacts(fpt::ByteReader& in, TileFacts& f) {
  const bool detail = f.format_version == kFptDetailFormatVersion;
  f.generation_version = in.U32();
  f.depth = in.U8();
  const uint8_t flags = in.U8();
  const uint8_t detail_level = in.U8();
  const uint8_t reserved = in.U8();
  const uint64_t path_id = in.U64();
  PlanetInfo& p = f.planet;
  p.params.seed = in.U64();
  p.params.roughness = in.F64(), p.params.variance = in.F64();
  p.water_fraction = in.F64(), p.sea_level = in.F64();
  p.min_height = in.F64(), p.max_height = in.F64();
  for (double& c : f.center) c = in.F64();
  f.radius = in.F64(), f.min_height = in.F64(), f.max_height = in.F64();
  f.geometric_error = in.F64(), f.position_step = in.F64();
  if (detail) {
    p.params.detail_level = detail_level;
    p.params.detail_roughness = in.F64();
    if (detail_level == 0) {
      return Status::InvalidArgument("fpt version 2 needs a detail level between 1 and 30");
    }
  }
  if (!in.ok()) return Status::InvalidArgument("fpt tile is truncated (header)");
  if (f.generation_version != kGenerationVersion) {
    return Status::OutOfRange("unsupported generation version (this decoder knows version 1)");
  }
  if ((flags & ~1u) != 0 || reserved != 0 || (!detail && detail_level != 0)) {
    return Status::InvalidArgument("fpt header has unknown flags or non-zero reserved bytes");
  }
  f.skirts = (flags & 1) != 0;
  auto path = Path::FromId(path_id);
  if (!path.ok()) return path.status();
  f.path = *path;
  return ValidateFacts(f);
}

// Decodes one lattice (a node, or one root face) into v and q; where `coded` is given, points
// with coded[i] == 0 are already filled in and carry no code.
bool DecodeLattice(int first_level, int depth, double step, const LevelRanges& ranges,
                   fpt::RangeDecoder& stream, const uint8_t* coded, Vertex* v, int64_t* q) {
  bool ok = true;
  fpt::ForEachRefinement(first_level, depth, [&](int level, size_t m, size_t a, size_t b) {
    if (!ok || (coded != nullptr && coded[m] == 0)) return;
    uint64_t value = 0;
    if (!stream.DecodeValue(ranges[level].model, value)) {
      ok = false;
      return;
    }
    // (q_a + q_b) >> 1 is floor((q_a + q_b) / 2): C++20 shifts are arithmetic.
    q[m] = ((q[a] + q[b]) >> 1) + ranges[level].low + static_cast<int64_t>(value);
    const Vertex &p = v[a], &r = v[b];
    const double sx = p.x + r.x, sy = p.y + r.y, sz = p.z + r.z;
    const double length = std::sqrt((sx * sx + sy * sy) + sz * sz);
    const double height = static_cast<double>(q[m]) * step;
    const double scale = (1.0 + height) / length;
    v[m] = {sx * scale, sy * scale, sz * scale, height, (p.height + r.height) * 0.5};
  });
  return ok;
}

// Encodes one lattice's residuals; false if one falls outside its range.
bool EncodeLattice(int first_level, int depth, const LevelRanges& ranges, const uint8_t* coded,
                   const int64_t* q, fpt::RangeEncoder& stream) {
  bool ok = true;
  fpt::ForEachRefinement(first_level, depth, [&](int level, size_t m, size_t a, size_t b) {
    if (!ok || (coded != nullptr && coded[m] == 0)) return;
    const int64_t value = q[m] - ((q[a] + q[b]) >> 1) - ranges[level].low;
    if (value < 0 || static_cast<uint64_t>(value) >= ranges[level].model.count) {
      ok = false;
      return;
    }
    stream.EncodeValue(static_cast<uint64_t>(value), ranges[level].model);
  });
  return ok;
}

}  // namespace

StatusOr<std::string> EncodeFpt(const Tile& tile) {
  const TileFacts& f = tile.facts;
  if (Status s = ValidateFacts(f); !s.ok()) return s;
  if (f.generation_version != kGenerationVersion) {
    return Status::InvalidArgument("fpt carries generation version 1 only");
  }
  const Shape shape = MakeShape(f.path, f.depth);
  if (tile.vertices.size() < shape.vertices || tile.normals.size() < shape.vertices ||
      tile.skirt_vertex_begin != shape.vertices) {
    return Status::InvalidArgument("tile vertex or normal count does not match its path and depth");
  }
  const double step = f.position_step;
  std::vector<int64_t> q(shape.vertices);
  for (size_t i = 0; i < shape.vertices; ++i) {
    const double h = tile.vertices[i].height;
    if (!(std::abs(h) <= fpt::kMaxCornerHeight)) {
      return Status::InvalidArgument("tile heights must be finite and within +-16");
    }
    q[i] = fpt::QuantizeHeight(h, step);
  }
  const Planet planet = *Planet::Create(f.planet.params);
  const LevelRanges ranges = MakeRanges(planet, step);

  std::string out;
  out.reserve(fpt::kHeaderSize + shape.corners * fpt::kCornerSize + shape.border * 4 +
              shape.coded * 2 + 64);
  WriteFacts(out, f);
  fpt::RangeEncoder stream;
  bool ok = true;
  const generator::Normal* normals = tile.normals.data();
  if (shape.root) {
    const fpt::RootLayout layout = fpt::BuildRootLayout(shape.face_depth);
    if (Status s = WriteCorners(out, tile, layout.corner); !s.ok()) return s;
    std::vector<int64_t> local;
    for (int face = 0; face < 4 && ok; ++face) {
      local.resize(layout.global[face].size());
      for (size_t i = 0; i < local.size(); ++i) local[i] = q[layout.global[face][i]];
      ok = EncodeLattice(1, shape.face_depth, ranges, layout.first[face].data(), local.data(),
                         stream);
    }
  } else {
    if (Status s = WriteCorners(out, tile, NodeCornerIndices(f.depth)); !s.ok()) return s;
    for (uint32_t i : fpt::BorderLoop(f.depth)) {
      const generator::Normal& nv = normals[i];
      const double s = std::abs(nv[0]) + std::abs(nv[1]) + std::abs(nv[2]);
      if (!(s > 0) || !std::isfinite(s)) {
        return Status::InvalidArgument("tile normals must be finite and non-zero");
      }
      const fpt::OctahedralCode code = fpt::EncodeOctahedral(nv);
      fpt::PutU16(out, code.u);
      fpt::PutU16(out, code.v);
    }
    ok = EncodeLattice(f.path.level(), f.depth, ranges, nullptr, q.data(), stream);
  }
  if (!ok) {
    return Status::InvalidArgument(
        "tile heights do not follow the planet's displacement ranges (not this planet's tile?)");
  }
  const std::string heights = stream.Finish();
  fpt::PutU32(out, static_cast<uint32_t>(heights.size()));
  out += heights;
  fpt::PutU32(out, fpt::Crc32(out));
  return out;
}

StatusOr<DecodedTile> DecodeFpt(std::string_view bytes) {
  if (bytes.size() < 4 || std::memcmp(bytes.data(), fpt::kMagic, 4) != 0) {
    return Status::InvalidArgument("not an fpt tile (no FPT1 magic)");
  }
  fpt::ByteReader in(bytes);
  in.Take(4);
  const uint32_t version = in.U32();
  if (!in.ok()) return Status::InvalidArgument("fpt tile is truncated (header)");
  if (version != kFptFormatVersion && version != kFptDetailFormatVersion) {
    return Status::OutOfRange("unsupported fpt format version (this decoder reads versions 1, 2)");
  }
  const size_t header_size = fpt::kHeaderSize + (version == kFptDetailFormatVersion ? 8 : 0);
  if (bytes.size() < header_size + 4) {
    return Status::InvalidArgument("fpt tile is truncated (header)");
  }
  fpt::ByteReader crc_in(bytes.substr(bytes.size() - 4));
  if (crc_in.U32() != fpt::Crc32(bytes.substr(0, bytes.size() - 4))) {
    return Status::InvalidArgument("fpt checksum mismatch: the tile is corrupted or truncated");
  }
  DecodedTile tile;
  TileFacts& f = tile.facts;
  f.format_version = version;
  if (Status s = ReadFacts(in, f); !s.ok()) return s;
  const Shape shape = MakeShape(f.path, f.depth);

  // Sizes first, so that a hostile header cannot make us allocate for data it lacks.
  const size_t fixed = shape.corners * fpt::kCornerSize + shape.border * fpt::kNormalSize + 4;
  if (in.remaining() < fixed + 4) return Status::InvalidArgument("fpt tile is truncated");
  std::array<Vertex, 4> corners;
  for (size_t i = 0; i < shape.corners; ++i) {
    corners[i] = ReadVertex(in);
    if (!ValidCorner(corners[i])) {
      return Status::InvalidArgument("fpt corner values must be finite and within range");
    }
  }
  const std::string_view normal_bytes = in.Take(shape.border * fpt::kNormalSize);
  const uint32_t stream_size = in.U32();
  if (!in.ok() || in.remaining() != size_t{stream_size} + 4) {
    return Status::InvalidArgument("fpt height stream length does not match the file length");
  }
  if (size_t{stream_size} * 4 < shape.coded) {
    return Status::InvalidArgument("fpt height stream is too short for the tile's depth");
  }
  fpt::RangeDecoder stream(in.Take(stream_size));
  if (!stream.ok()) return Status::InvalidArgument("fpt height stream is corrupt (bad start)");

  const Planet planet = *Planet::Create(f.planet.params);
  const double step = f.position_step;
  const LevelRanges ranges = MakeRanges(planet, step);
  std::vector<Vertex> v;
  std::vector<int64_t> q;
  bool ok = true;
  if (shape.root) {
    const fpt::RootLayout layout = fpt::BuildRootLayout(shape.face_depth);
    v.resize(layout.vertex_count);
    q.resize(layout.vertex_count);
    for (int i = 0; i < 4; ++i) {
      v[layout.corner[i]] = corners[i];
      q[layout.corner[i]] = fpt::QuantizeHeight(corners[i].height, step);
    }
    std::vector<Vertex> local_v;
    std::vector<int64_t> local_q;
    const std::vector<Triangle> face_triangles = generator::LatticeTriangles(shape.face_depth);
    tile.triangles.reserve(4 * face_triangles.size());
    for (int face = 0; face < 4 && ok; ++face) {
      const std::vector<uint32_t>& global = layout.global[face];
      local_v.resize(global.size());
      local_q.resize(global.size());
      for (size_t i = 0; i < global.size(); ++i) {
        local_v[i] = v[global[i]], local_q[i] = q[global[i]];
      }
      ok = DecodeLattice(1, shape.face_depth, step, ranges, stream, layout.first[face].data(),
                         local_v.data(), local_q.data());
      for (size_t i = 0; i < global.size(); ++i) {
        v[global[i]] = local_v[i], q[global[i]] = local_q[i];
      }
      for (const Triangle& t : face_triangles) {
        tile.triangles.push_back({global[t[0]], global[t[1]], global[t[2]]});
      }
    }
  } else {
    v.resize(shape.vertices);
    q.resize(shape.vertices);
    const std::array<uint32_t, 3> corner_index = NodeCornerIndices(f.depth);
    for (int i = 0; i < 3; ++i) {
      v[corner_index[i]] = corners[i];
      q[corner_index[i]] = fpt::QuantizeHeight(corners[i].height, step);
    }
    ok = DecodeLattice(f.path.level(), f.depth, step, ranges, stream, nullptr, v.data(), q.data());
    tile.triangles = generator::LatticeTriangles(f.depth);
  }
  if (!ok) return Status::InvalidArgument("fpt height stream is corrupt");
  if (!stream.AtEnd()) return Status::InvalidArgument("fpt height stream has trailing bytes");

  const size_t total = v.size() + (f.skirts ? shape.border : 0);
  tile.positions.reserve(total);
  tile.heights.reserve(total);
  tile.morph_heights.reserve(total);
  for (const Vertex& x : v) {
    tile.positions.push_back({x.x, x.y, x.z});
    tile.heights.push_back(x.height);
    tile.morph_heights.push_back(x.morph_height);
  }
  tile.normals = fpt::MeshNormals(tile.positions, tile.triangles, total - v.size());
  tile.skirt_vertex_begin = static_cast<uint32_t>(v.size());
  tile.skirt_triangle_begin = static_cast<uint32_t>(tile.triangles.size());
  if (shape.root) return tile;

  const std::vector<uint32_t> loop = fpt::BorderLoop(f.depth);
  fpt::ByteReader normal_in(normal_bytes);
  for (uint32_t i : loop) {
    const uint16_t cu = normal_in.U16();
    tile.normals[i] = fpt::DecodeOctahedral({cu, normal_in.U16()});
  }
  if (f.skirts) {
    // proto/src/tile.cc AddSkirts, on the decoded vertices.
    const double drop = f.geometric_error;
    const uint32_t first = tile.skirt_vertex_begin;
    const uint32_t count = static_cast<uint32_t>(loop.size());
    tile.triangles.reserve(tile.triangles.size() + 2 * size_t{count});
    for (uint32_t i : loop) {
      const Vertex& x = v[i];
      const double scale = (1.0 + (x.height - drop)) / (1.0 + x.height);
      tile.positions.push_back({x.x * scale, x.y * scale, x.z * scale});
      tile.heights.push_back(x.height - drop);
      tile.morph_heights.push_back(x.morph_height - drop);
      const std::array<float, 3> normal = tile.normals[i];  // copied: push_back may reallocate
      tile.normals.push_back(normal);
    }
    for (uint32_t j = 0; j < count; ++j) {
      const uint32_t u = loop[j], w = loop[(j + 1) % count];
      const uint32_t u_low = first + j, w_low = first + (j + 1) % count;
      tile.triangles.push_back({u, u_low, w});
      tile.triangles.push_back({w, u_low, w_low});
    }
  }
  return tile;
}

}  // namespace planet::proto
