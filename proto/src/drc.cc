// drc: the tile's mesh as a bare Draco bitstream, its facts as Draco geometry metadata
// (proto/spec/drc.md).
#include <array>
#include <charconv>
#include <cstdint>
#include <memory>
#include <string>
#include <system_error>

#include "draco/metadata/geometry_metadata.h"
#include "draco_mesh.h"
#include "planet/proto/formats.h"

namespace planet::proto {
namespace {

using draco::GeometryMetadata;

std::unique_ptr<GeometryMetadata> FactsMetadata(const TileFacts& f) {
  auto m = std::make_unique<GeometryMetadata>();
  const PlanetInfo& p = f.planet;
  m->AddEntryInt("format_version", static_cast<int32_t>(kDrcFormatVersion));
  m->AddEntryInt("generation_version", static_cast<int32_t>(f.generation_version));
  m->AddEntryString("seed", std::to_string(p.params.seed));  // uint64: no Draco integer holds it
  m->AddEntryDouble("roughness", p.params.roughness);
  m->AddEntryDouble("variance", p.params.variance);
  m->AddEntryDouble("water_fraction", p.water_fraction);
  m->AddEntryDouble("sea_level", p.sea_level);
  m->AddEntryDouble("planet_min_height", p.min_height);
  m->AddEntryDouble("planet_max_height", p.max_height);
  // Draco's decoder rejects empty entries, so the root (path "") has no "path" entry.
  if (!f.path.is_root()) m->AddEntryString("path", f.path.ToString());
  m->AddEntryInt("depth", f.depth);
  m->AddEntryInt("skirts", f.skirts ? 1 : 0);
  // Three doubles, not an array: draco3d's JavaScript MetadataQuerier reads no double arrays.
  m->AddEntryDouble("center_x", f.center[0]);
  m->AddEntryDouble("center_y", f.center[1]);
  m->AddEntryDouble("center_z", f.center[2]);
  m->AddEntryDouble("radius", f.radius);
  m->AddEntryDouble("min_height", f.min_height);
  m->AddEntryDouble("max_height", f.max_height);
  m->AddEntryDouble("geometric_error", f.geometric_error);
  m->AddEntryDouble("position_step", f.position_step);
  // The origins of the relative positions and heights (draco_mesh.h): grid points near the centre
  // and the lowest height.
  const std::array<double, 3> origin = draco_mesh::PositionOrigin(f);
  m->AddEntryDouble("origin_x", origin[0]);
  m->AddEntryDouble("origin_y", origin[1]);
  m->AddEntryDouble("origin_z", origin[2]);
  m->AddEntryDouble("height_offset", draco_mesh::HeightOffset(f));
  // The fine-scale schedule, only where it is on: tiles of other planets keep their bytes.
  if (p.params.detail_level > 0) {
    m->AddEntryInt("detail_level", p.params.detail_level);
    m->AddEntryDouble("detail_roughness", p.params.detail_roughness);
  }
  return m;
}

Status Missing(const char* key) {
  return Status::InvalidArgument(std::string("invalid drc tile: metadata entry '") + key +
                                 "' missing or of the wrong type");
}

struct MetadataFacts {
  TileFacts facts;
  std::array<double, 3> origin{};
  double height_offset = 0;
};

// The facts, from metadata written by FactsMetadata. Every entry is required but the detail
// schedule's pair.
StatusOr<MetadataFacts> ReadFacts(const GeometryMetadata& m) {
  MetadataFacts out;
  TileFacts& f = out.facts;
  PlanetInfo& p = f.planet;
  int32_t format = 0, generation = 0, depth = 0, skirts = 0;
  if (!m.GetEntryInt("format_version", &format)) return Missing("format_version");
  if (format < 1 || static_cast<uint32_t>(format) > kDrcFormatVersion) {
    return Status::InvalidArgument("unsupported drc format version (this decoder reads 1)");
  }
  f.format_version = static_cast<uint32_t>(format);
  if (!m.GetEntryInt("generation_version", &generation) || generation < 0) {
    return Missing("generation_version");
  }
  f.generation_version = static_cast<uint32_t>(generation);
  std::string seed, path;
  if (!m.GetEntryString("seed", &seed)) return Missing("seed");
  const auto [end, error] = std::from_chars(seed.data(), seed.data() + seed.size(), p.params.seed);
  if (seed.empty() || error != std::errc() || end != seed.data() + seed.size()) {
    return Missing("seed");
  }
  const struct {
    const char* key;
    double* value;
  } doubles[] = {{"roughness", &p.params.roughness},
                 {"variance", &p.params.variance},
                 {"water_fraction", &p.water_fraction},
                 {"sea_level", &p.sea_level},
                 {"planet_min_height", &p.min_height},
                 {"planet_max_height", &p.max_height},
                 {"center_x", &f.center[0]},
                 {"center_y", &f.center[1]},
                 {"center_z", &f.center[2]},
                 {"radius", &f.radius},
                 {"min_height", &f.min_height},
                 {"max_height", &f.max_height},
                 {"geometric_error", &f.geometric_error},
                 {"position_step", &f.position_step},
                 {"origin_x", &out.origin[0]},
                 {"origin_y", &out.origin[1]},
                 {"origin_z", &out.origin[2]},
                 {"height_offset", &out.height_offset}};
  for (const auto& d : doubles) {
    if (!m.GetEntryDouble(d.key, d.value)) return Missing(d.key);
  }
  if (m.entries().count("detail_level") != 0) {  // optional: absent means the schedule is off
    int32_t detail_level = 0;
    if (!m.GetEntryInt("detail_level", &detail_level)) return Missing("detail_level");
    p.params.detail_level = detail_level;
    if (!m.GetEntryDouble("detail_roughness", &p.params.detail_roughness)) {
      return Missing("detail_roughness");
    }
  }
  if (m.entries().count("path") != 0 && !m.GetEntryString("path", &path)) return Missing("path");
  if (m.entries().count("path") != 0 && path.empty()) return Missing("path");
  auto parsed = Path::FromString(path);
  if (!parsed.ok()) return Status::InvalidArgument("invalid drc tile: bad path in the metadata");
  f.path = *parsed;
  if (!m.GetEntryInt("depth", &depth)) return Missing("depth");
  f.depth = depth;
  if (!m.GetEntryInt("skirts", &skirts) || (skirts != 0 && skirts != 1)) return Missing("skirts");
  f.skirts = skirts == 1;
  const Status valid = draco_mesh::CheckFacts(f);
  if (!valid.ok()) return valid;
  if (out.origin != draco_mesh::PositionOrigin(f) ||
      out.height_offset != draco_mesh::HeightOffset(f)) {
    return Status::InvalidArgument("invalid drc tile: origin or height offset off the tile's grid");
  }
  return out;
}

}  // namespace

StatusOr<std::string> EncodeDrc(const Tile& tile) {
  auto mesh = draco_mesh::BuildMesh(tile);
  if (!mesh.ok()) return mesh.status();
  draco::Mesh& m = *mesh->mesh;
  m.AddMetadata(FactsMetadata(tile.facts));
  // Names let a client that decodes Draco itself find the attributes without this spec.
  for (int i = 0; i < m.num_attributes(); ++i) {
    auto metadata = std::make_unique<draco::AttributeMetadata>();
    metadata->AddEntryString("name", draco_mesh::AttributeName(m.attribute(i)->unique_id()));
    m.AddAttributeMetadata(i, std::move(metadata));
  }
  auto encoded = draco_mesh::EncodeMesh(*mesh);
  if (!encoded.ok()) return encoded.status();
  return std::move(encoded->bytes);
}

StatusOr<DecodedTile> DecodeDrc(std::string_view bytes) {
  auto mesh = draco_mesh::DecodeMesh(bytes);
  if (!mesh.ok()) return mesh.status();
  const draco::Mesh& m = **mesh;
  // Facts are optional (a client may strip the metadata): without them the positions and
  // heights stay relative (origin and offset 0) and the facts default, format_version 0.
  MetadataFacts facts;
  const GeometryMetadata* metadata = m.GetMetadata();
  const bool has_facts = metadata != nullptr && metadata->entries().count("format_version") > 0;
  if (has_facts) {
    auto read = ReadFacts(*metadata);
    if (!read.ok()) return read.status();
    facts = std::move(read).value();
  } else {
    facts.facts = TileFacts();
    facts.facts.format_version = 0;
  }
  // Without facts the skirt vertices cannot be told apart: they count as the tile's own.
  const uint32_t skirt_vertex_begin =
      has_facts && facts.facts.skirts ? draco_mesh::SkirtVertexBegin(facts.facts) : UINT32_MAX;
  auto tile = draco_mesh::ToDecodedTile(m, draco_mesh::AttributeIds(), facts.origin,
                                        facts.height_offset, skirt_vertex_begin);
  if (!tile.ok()) return tile.status();
  tile->facts = facts.facts;
  if (has_facts) {
    const Status counts = draco_mesh::CheckCounts(*tile);
    if (!counts.ok()) return counts;
  }
  return tile;
}

}  // namespace planet::proto
