// The lattice's JSON and binary encodings (proto/spec/lattice.md).
#include "planet/proto/lattice_format.h"

#include "fpt_codec.h"
#include "planet/proto/numbers.h"

namespace planet::proto {
namespace {

using fpt::ByteReader;
using fpt::PutF64;
using fpt::PutU32;
using fpt::PutU64;

constexpr std::string_view kMagic = "FPLT";

void AppendTriple(std::string& out, double x, double y, double z) {
  out += '[';
  AppendJsonDouble(out, x);
  out += ',';
  AppendJsonDouble(out, y);
  out += ',';
  AppendJsonDouble(out, z);
  out += ']';
}

}  // namespace

std::string EncodeLatticeJson(const generator::Lattice& lattice,
                              const generator::PlanetParams& params) {
  std::string out;
  out.reserve(lattice.vertices.size() * 140 + 256);
  out += R"({"format":"planet-lattice","version":)";
  AppendJsonUint(out, kLatticeFormatVersion);
  out += R"(,"seed":)";
  AppendJsonUint(out, params.seed);
  out += R"(,"roughness":)";
  AppendJsonDouble(out, params.roughness);
  out += R"(,"variance":)";
  AppendJsonDouble(out, params.variance);
  out += R"(,"level":)";
  AppendJsonUint(out, static_cast<uint64_t>(lattice.level));
  out += R"(,"vertex_count":)";
  AppendJsonUint(out, lattice.vertices.size());
  out += R"(,"positions":[)";
  for (size_t i = 0; i < lattice.vertices.size(); ++i) {
    if (i) out += ',';
    const generator::Vertex& v = lattice.vertices[i];
    AppendTriple(out, v.x, v.y, v.z);
  }
  out += R"(],"heights":[)";
  for (size_t i = 0; i < lattice.vertices.size(); ++i) {
    if (i) out += ',';
    AppendJsonDouble(out, lattice.vertices[i].height);
  }
  out += R"(],"neighbors":[)";
  for (size_t i = 0; i < lattice.neighbours.size(); ++i) {
    if (i) out += ',';
    out += '[';
    for (int k = 0; k < lattice.degree(i); ++k) {
      if (k) out += ',';
      AppendJsonUint(out, lattice.neighbours[i][k]);
    }
    out += ']';
  }
  out += "]}";
  return out;
}

std::string EncodeLatticeBinary(const generator::Lattice& lattice,
                                const generator::PlanetParams& params) {
  const size_t n = lattice.vertices.size();
  std::string out;
  out.reserve(kLatticeHeaderBytes + kLatticeVertexBytes * n);
  out += kMagic;
  PutU32(out, kLatticeFormatVersion);
  PutU32(out, static_cast<uint32_t>(lattice.level));
  PutU32(out, static_cast<uint32_t>(n));
  PutU64(out, params.seed);
  PutF64(out, params.roughness);
  PutF64(out, params.variance);
  for (const generator::Vertex& v : lattice.vertices) {
    PutF64(out, v.x);
    PutF64(out, v.y);
    PutF64(out, v.z);
  }
  for (const generator::Vertex& v : lattice.vertices) PutF64(out, v.height);
  for (const auto& ring : lattice.neighbours) {
    for (uint32_t neighbour : ring) PutU32(out, neighbour);
  }
  return out;
}

generator::StatusOr<DecodedLattice> DecodeLatticeBinary(std::string_view bytes) {
  using generator::Status;
  ByteReader in(bytes);
  if (in.Take(kMagic.size()) != kMagic) return Status::InvalidArgument("not a lattice (magic)");
  const uint32_t version = in.U32();
  if (!in.ok() || version != kLatticeFormatVersion) {
    return Status::InvalidArgument("unsupported lattice format version");
  }
  DecodedLattice out;
  const uint32_t level = in.U32();
  const uint32_t n = in.U32();
  out.params.seed = in.U64();
  out.params.roughness = in.F64();
  out.params.variance = in.F64();
  if (!in.ok()) return Status::InvalidArgument("truncated lattice header");
  if (level < 1 || level > generator::kMaxLatticeLevel) {
    return Status::InvalidArgument("lattice level out of range");
  }
  if (n != (size_t{1} << (2 * level)) / 2 + 2) {
    return Status::InvalidArgument("lattice vertex count does not match its level");
  }
  if (in.remaining() != kLatticeVertexBytes * n) {
    return Status::InvalidArgument("lattice size does not match its vertex count");
  }
  generator::Lattice& lattice = out.lattice;
  lattice.level = static_cast<int>(level);
  lattice.vertices.resize(n);
  lattice.neighbours.resize(n);
  for (generator::Vertex& v : lattice.vertices) {
    v.x = in.F64();
    v.y = in.F64();
    v.z = in.F64();
  }
  for (generator::Vertex& v : lattice.vertices) v.height = in.F64();
  for (auto& ring : lattice.neighbours) {
    for (uint32_t& neighbour : ring) neighbour = in.U32();
    int used = 0;
    while (used < 6 && ring[used] != generator::kNoNeighbour) {
      if (ring[used] >= n) return Status::InvalidArgument("lattice neighbour index out of range");
      ++used;
    }
    if (used != 6 && used != 3)
      return Status::InvalidArgument("a lattice vertex needs 3 or 6 neighbours");
    for (int k = used; k < 6; ++k) {
      if (ring[k] != generator::kNoNeighbour) {
        return Status::InvalidArgument("lattice neighbour slots must be filled from the first");
      }
    }
  }
  if (!in.ok()) return Status::InvalidArgument("truncated lattice");
  return out;
}

}  // namespace planet::proto
