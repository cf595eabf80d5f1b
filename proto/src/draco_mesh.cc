// Tile <-> draco::Mesh, shared by glb.cc and drc.cc. proto/spec/drc.md is the normative text.
#include "draco_mesh.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <initializer_list>
#include <limits>

#include "draco/compression/config/compression_shared.h"
#include "draco/compression/decode.h"
#include "draco/compression/expert_encode.h"
#include "draco/core/decoder_buffer.h"
#include "draco/core/encoder_buffer.h"
#include "planet/generator/subtree.h"
#include "planet/proto/palette.h"
#include "planet/proto/quantization.h"

namespace planet::proto::draco_mesh {

static_assert(Settings().normal_prediction == draco::MESH_PREDICTION_GEOMETRIC_NORMAL);

namespace {

using draco::AttributeValueIndex;
using draco::GeometryAttribute;
using draco::PointAttribute;
using draco::PointIndex;

// The largest tile: the root at kMaxSubtreeDepth (8.4 M vertices, 16.8 M triangles). A decoded
// mesh beyond this is not one of ours.
constexpr uint32_t kMaxPoints = (1u << 23) + 1024;
constexpr uint32_t kMaxFaces = (1u << 24) + 4096;

// Adds an attribute of `n` values with a fixed unique id; returns its attribute id.
int AddAttribute(draco::Mesh& mesh, GeometryAttribute::Type type, int components,
                 draco::DataType data_type, bool normalized, uint32_t unique_id, size_t n) {
  auto attribute = std::make_unique<PointAttribute>();
  attribute->Init(type, static_cast<int8_t>(components), data_type, normalized, n);
  const int id = mesh.AddAttribute(std::move(attribute));
  mesh.attribute(id)->set_unique_id(unique_id);  // AddAttribute numbers them by position
  return id;
}

// Grid values stay below kMaxGridSteps (quantization.h). The largest tile, the root at depth 12,
// reaches ~2^20 steps.
constexpr int64_t kMaxSteps = kMaxGridSteps;

// The per-component range of grid values (in steps, relative to the origin).
struct Span {
  std::array<int64_t, 3> lo{INT64_MAX, INT64_MAX, INT64_MAX}, hi{INT64_MIN, INT64_MIN, INT64_MIN};
  void Add(int k, int64_t v) {
    lo[k] = std::min(lo[k], v);
    hi[k] = std::max(hi[k], v);
  }
};

Quantisation Explicit(const Span& span, int components, double step) {
  Quantisation q;
  int64_t widest = -1;
  for (int k = 0; k < components; ++k) {
    if (span.hi[k] - span.lo[k] > widest) widest = span.hi[k] - span.lo[k], q.widest_axis = k;
    q.min[k] = static_cast<float>(static_cast<double>(span.lo[k]) * step);
    q.max[k] = static_cast<float>(static_cast<double>(span.hi[k]) * step);
  }
  q.bits = QuantizationBits(static_cast<double>(widest), 1.0);
  q.range = static_cast<float>(std::ldexp(step, q.bits) - step);
  return q;
}

// Draco takes its quantisation box from all of an attribute's values, referenced or not, and
// its explicit-quantisation options lose precision (they pass through std::to_string). So each
// quantised attribute gets one value no point references, at min + range on the widest axis:
// Draco's range is then exactly (2^bits - 1) steps and its quantisation step exactly the
// position step, which makes it lossless on the grid values.
void SetPadding(PointAttribute& attribute, size_t n, const Quantisation& q) {
  std::array<float, 3> pad = q.min;
  pad[q.widest_axis] = q.min[q.widest_axis] + q.range;  // exact: a grid value below 2^24 steps
  attribute.SetAttributeValue(AttributeValueIndex(static_cast<uint32_t>(n)), pad.data());
}

// glTF's COLOR_0 is linear; palette.h's colours are sRGB-encoded.
double SrgbToLinear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

Status Invalid(const std::string& message) {
  return Status::InvalidArgument("invalid Draco tile: " + message);
}

// An attribute the decoder may read `num_points` values of without going out of bounds.
StatusOr<const PointAttribute*> FindAttribute(const draco::Mesh& mesh, int64_t unique_id,
                                              GeometryAttribute::Type type,
                                              draco::DataType data_type, int min_components,
                                              int max_components, const char* name) {
  if (unique_id < 0 || unique_id > std::numeric_limits<uint32_t>::max()) {
    return Invalid(std::string("no ") + name + " attribute id");
  }
  const PointAttribute* a = mesh.GetAttributeByUniqueId(static_cast<uint32_t>(unique_id));
  if (a == nullptr) return Invalid(std::string("missing ") + name + " attribute");
  if (a->attribute_type() != type || a->data_type() != data_type ||
      a->num_components() < min_components || a->num_components() > max_components) {
    return Invalid(std::string("unexpected type of the ") + name + " attribute");
  }
  const size_t value_bytes = draco::DataTypeLength(data_type) * a->num_components();
  const size_t num_points = mesh.num_points();
  // Value i is read at byte_offset + i * stride: the last one must end inside the buffer.
  const size_t data_size = a->buffer() == nullptr ? 0 : a->buffer()->data_size();
  if (a->size() == 0 || a->byte_offset() < 0 ||
      a->byte_stride() != static_cast<int64_t>(value_bytes) ||  // GetValue copies a stride
      data_size < value_bytes + static_cast<size_t>(a->byte_offset()) ||
      a->size() - 1 >
          (data_size - value_bytes - static_cast<size_t>(a->byte_offset())) / value_bytes) {
    return Invalid(std::string("truncated ") + name + " attribute");
  }
  if (a->is_mapping_identity() ? a->size() < num_points : a->indices_map_size() < num_points) {
    return Invalid(std::string("short ") + name + " attribute");
  }
  if (!a->is_mapping_identity()) {
    for (uint32_t p = 0; p < num_points; ++p) {
      if (a->mapped_index(PointIndex(p)).value() >= a->size()) {
        return Invalid(std::string("bad ") + name + " attribute mapping");
      }
    }
  }
  return a;
}

template <typename T, int N>
std::array<T, N> Value(const PointAttribute& a, uint32_t point) {
  std::array<T, N> v{};
  a.GetValue(a.mapped_index(PointIndex(point)), v.data());  // N values: FindAttribute checked
  return v;
}

}  // namespace

StatusOr<TileMesh> BuildMesh(const Tile& tile) {
  const size_t n = tile.vertices.size();
  if (n == 0 || n > kMaxPoints || tile.normals.size() != n || tile.triangles.empty() ||
      tile.triangles.size() > kMaxFaces || tile.skirt_vertex_begin > n ||
      tile.skirt_triangle_begin > tile.triangles.size()) {
    return Status::InvalidArgument("malformed tile: inconsistent vertex or triangle counts");
  }
  for (const Triangle& t : tile.triangles) {
    if (t[0] >= n || t[1] >= n || t[2] >= n) {
      return Status::InvalidArgument("malformed tile: triangle index out of range");
    }
  }
  const TileFacts& facts = tile.facts;
  const double step = facts.position_step;
  if (!(step > 0) || !std::isfinite(step) || std::ldexp(1.0, std::ilogb(step)) != step) {
    return Status::InvalidArgument("malformed tile: the position step is not a power of two");
  }
  // Grid coordinates of the origins; llround rounds as Snap's std::round does.
  const std::array<double, 3> origin = PositionOrigin(facts);
  const int64_t origin_steps[3] = {std::llround(origin[0] / step), std::llround(origin[1] / step),
                                   std::llround(origin[2] / step)};
  const int64_t offset_steps = std::llround(HeightOffset(facts) / step);
  bool exact = true;
  const auto relative = [&](double value, int64_t origin_step, Span& span, int k) {
    const int64_t q = std::llround(value / step) - origin_step;
    exact = exact && q > -kMaxSteps && q < kMaxSteps;
    span.Add(k, q);
    return static_cast<float>(static_cast<double>(q) * step);
  };
  Span position_span, height_span, morph_span;
  const Elevation elevation{facts.planet.min_height, facts.planet.sea_level,
                            facts.planet.max_height};

  TileMesh out;
  out.mesh = std::make_unique<draco::Mesh>();
  draco::Mesh& mesh = *out.mesh;
  mesh.set_num_points(static_cast<uint32_t>(n));
  const int pos = AddAttribute(mesh, GeometryAttribute::POSITION, 3, draco::DT_FLOAT32, false,
                               kPositionId, n + 1);
  const int nor =
      AddAttribute(mesh, GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32, false, kNormalId, n);
  const int col =
      AddAttribute(mesh, GeometryAttribute::COLOR, 3, draco::DT_UINT8, true, kColorId, n);
  const int hei =
      AddAttribute(mesh, GeometryAttribute::GENERIC, 1, draco::DT_FLOAT32, false, kHeightId, n + 1);
  const int mor = AddAttribute(mesh, GeometryAttribute::GENERIC, 1, draco::DT_FLOAT32, false,
                               kMorphHeightId, n + 1);
  // The canonical index restores the tile's vertex order after Draco's re-ordering; it costs
  // ~1.4 % of the bytes (lattice indices are smooth along Draco's traversal).
  const int ind =
      AddAttribute(mesh, GeometryAttribute::GENERIC, 1, draco::DT_FLOAT32, false, kIndexId, n + 1);
  for (size_t i = 0; i < n; ++i) {
    const generator::Vertex& v = tile.vertices[i];
    const AttributeValueIndex index(static_cast<uint32_t>(i));
    const bool skirt = i >= tile.skirt_vertex_begin;
    const std::array<float, 3> p{relative(v.x, origin_steps[0], position_span, 0),
                                 relative(v.y, origin_steps[1], position_span, 1),
                                 relative(v.z, origin_steps[2], position_span, 2)};
    const std::array<float, 3> normal{static_cast<float>(tile.normals[i][0]),
                                      static_cast<float>(tile.normals[i][1]),
                                      static_cast<float>(tile.normals[i][2])};
    // A skirt vertex takes its border vertex's colour: it hangs geometric_error below it.
    const Rgb rgb = ElevationColour(skirt ? v.height + facts.geometric_error : v.height, elevation);
    const std::array<uint8_t, 3> colour{ToByte(SrgbToLinear(rgb.r)), ToByte(SrgbToLinear(rgb.g)),
                                        ToByte(SrgbToLinear(rgb.b))};
    const float height = relative(v.height, offset_steps, height_span, 0);
    const float morph = relative(v.morph_height, offset_steps, morph_span, 0);
    mesh.attribute(pos)->SetAttributeValue(index, p.data());
    mesh.attribute(nor)->SetAttributeValue(index, normal.data());
    mesh.attribute(col)->SetAttributeValue(index, colour.data());
    mesh.attribute(hei)->SetAttributeValue(index, &height);
    mesh.attribute(mor)->SetAttributeValue(index, &morph);
    const float canonical = static_cast<float>(i);  // exact: n < 2^24
    mesh.attribute(ind)->SetAttributeValue(index, &canonical);
  }
  for (const Triangle& t : tile.triangles) {
    mesh.AddFace({PointIndex(t[0]), PointIndex(t[1]), PointIndex(t[2])});
  }
  if (!exact) return Status::OutOfRange("tile too large for exact float32 grid values");
  out.position = Explicit(position_span, 3, step);
  out.height = Explicit(height_span, 1, step);
  out.morph_height = Explicit(morph_span, 1, step);
  SetPadding(*mesh.attribute(pos), n, out.position);
  SetPadding(*mesh.attribute(hei), n, out.height);
  SetPadding(*mesh.attribute(mor), n, out.morph_height);
  Span index_span;  // 0..n-1 on a grid of step 1
  index_span.Add(0, 0);
  index_span.Add(0, static_cast<int64_t>(n) - 1);
  out.index = Explicit(index_span, 1, 1.0);
  SetPadding(*mesh.attribute(ind), n, out.index);
  return out;
}

StatusOr<Encoded> EncodeMesh(const TileMesh& tile_mesh, const Settings& settings) try {
  const draco::Mesh& mesh = *tile_mesh.mesh;
  const int pos = mesh.GetNamedAttributeId(GeometryAttribute::POSITION);
  const int nor = mesh.GetNamedAttributeId(GeometryAttribute::NORMAL);
  draco::ExpertEncoder encoder(mesh);
  encoder.SetSpeedOptions(settings.encoding_speed, settings.decoding_speed);
  if (pos < 0) return Status(generator::StatusCode::kInternal, "mesh without positions");
  // Quantisation on the position grid, lossless on the grid values (SetPadding).
  encoder.SetAttributeQuantization(pos, tile_mesh.position.bits);
  if (nor >= 0) {
    encoder.SetAttributeQuantization(nor, settings.normal_bits);
    if (settings.normal_prediction >= 0 &&
        !encoder.SetAttributePredictionScheme(nor, settings.normal_prediction).ok()) {
      return Status(generator::StatusCode::kInternal, "bad Draco normal prediction");
    }
  }
  for (int i = 0; i < mesh.num_attributes(); ++i) {
    const uint32_t id = mesh.attribute(i)->unique_id();
    if (id == kHeightId) encoder.SetAttributeQuantization(i, tile_mesh.height.bits);
    if (id == kMorphHeightId) encoder.SetAttributeQuantization(i, tile_mesh.morph_height.bits);
    if (id == kIndexId) encoder.SetAttributeQuantization(i, tile_mesh.index.bits);
  }
  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodeToBuffer(&buffer);
  if (!status.ok()) return Status(generator::StatusCode::kInternal, "Draco encoding failed");

  Encoded out;
  out.bytes.assign(buffer.data(), buffer.size());
  out.num_points = mesh.num_points();
  out.num_faces = mesh.num_faces();
  out.position_min = tile_mesh.position.min;  // grid values decode exactly
  out.position_max = tile_mesh.position.max;
  return out;
} catch (const std::exception&) {
  return Status(generator::StatusCode::kInternal, "Draco encoding failed (out of memory?)");
}

StatusOr<std::unique_ptr<draco::Mesh>> DecodeMesh(std::string_view bytes) try {
  draco::DecoderBuffer buffer;
  buffer.Init(bytes.data(), bytes.size());
  auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!type.ok() || type.value() != draco::TRIANGULAR_MESH) {
    return Invalid("not a Draco triangle mesh");
  }
  draco::Decoder decoder;
  auto mesh = decoder.DecodeMeshFromBuffer(&buffer);
  // Draco's messages are fixed strings, never the input.
  if (!mesh.ok()) return Invalid("Draco decoding failed: " + mesh.status().error_msg_string());
  if (mesh.value() == nullptr) return Invalid("Draco decoding failed");
  return std::move(mesh).value();
} catch (const std::exception&) {
  return Invalid("Draco decoding failed (out of memory)");
}

StatusOr<DecodedTile> ToDecodedTile(const draco::Mesh& mesh, const AttributeIds& ids,
                                    const std::array<double, 3>& origin, double height_offset,
                                    uint32_t skirt_vertex_begin) try {
  const uint32_t n = mesh.num_points();
  const uint32_t f = mesh.num_faces();
  if (n == 0 || f == 0) return Invalid("empty mesh");
  if (n > kMaxPoints || f > kMaxFaces) return Invalid("mesh larger than any tile");
  auto pos = FindAttribute(mesh, ids.position, GeometryAttribute::POSITION, draco::DT_FLOAT32, 3, 3,
                           "position");
  if (!pos.ok()) return pos.status();
  auto nor =
      FindAttribute(mesh, ids.normal, GeometryAttribute::NORMAL, draco::DT_FLOAT32, 3, 3, "normal");
  if (!nor.ok()) return nor.status();
  auto col =
      FindAttribute(mesh, ids.color, GeometryAttribute::COLOR, draco::DT_UINT8, 3, 4, "colour");
  if (!col.ok()) return col.status();
  auto hei = FindAttribute(mesh, ids.height, GeometryAttribute::GENERIC, draco::DT_FLOAT32, 1, 1,
                           "height");
  if (!hei.ok()) return hei.status();
  auto mor = FindAttribute(mesh, ids.morph_height, GeometryAttribute::GENERIC, draco::DT_FLOAT32, 1,
                           1, "morph height");
  if (!mor.ok()) return mor.status();
  auto ind =
      FindAttribute(mesh, ids.index, GeometryAttribute::GENERIC, draco::DT_FLOAT32, 1, 1, "index");
  if (!ind.ok()) return ind.status();

  // Draco point p is canonical vertex slot[p]: the indices must be a permutation of 0..n-1.
  std::vector<uint32_t> slot(n);
  std::vector<bool> seen(n, false);
  for (uint32_t p = 0; p < n; ++p) {
    const float index = Value<float, 1>(**ind, p)[0];
    if (!(index >= 0 && index < static_cast<float>(n)) || index != std::floor(index) ||
        seen[static_cast<uint32_t>(index)]) {
      return Invalid("vertex indices are not a permutation");
    }
    slot[p] = static_cast<uint32_t>(index);
    seen[slot[p]] = true;
  }

  DecodedTile tile;
  tile.skirt_vertex_begin = std::min(skirt_vertex_begin, n);
  tile.positions.resize(n);
  tile.normals.resize(n);
  tile.colors.resize(n);
  tile.heights.resize(n);
  tile.morph_heights.resize(n);
  for (uint32_t p = 0; p < n; ++p) {
    const uint32_t i = slot[p];
    const auto position = Value<float, 3>(**pos, p);
    const auto normal = Value<float, 3>(**nor, p);
    std::array<uint8_t, 4> rgba{0, 0, 0, 255};
    (*col)->GetValue((*col)->mapped_index(PointIndex(p)), rgba.data());  // 3 or 4 bytes
    const float height = Value<float, 1>(**hei, p)[0];
    const float morph = Value<float, 1>(**mor, p)[0];
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(position[k]) || !std::isfinite(normal[k])) {
        return Invalid("non-finite position or normal");
      }
      tile.positions[i][k] = static_cast<double>(position[k]) + origin[k];
      tile.normals[i][k] = normal[k];
    }
    if (!std::isfinite(height) || !std::isfinite(morph)) return Invalid("non-finite height");
    tile.colors[i] = rgba;
    tile.heights[i] = static_cast<double>(height) + height_offset;
    tile.morph_heights[i] = static_cast<double>(morph) + height_offset;
  }

  tile.triangles.reserve(f);
  std::vector<Triangle> skirt_triangles;
  for (uint32_t t = 0; t < f; ++t) {
    const draco::Mesh::Face& face = mesh.face(draco::FaceIndex(t));
    Triangle triangle{};
    bool skirt = false;
    for (int k = 0; k < 3; ++k) {
      const uint32_t p = face[k].value();
      if (p >= n) return Invalid("triangle index out of range");
      triangle[k] = slot[p];
      skirt = skirt || triangle[k] >= tile.skirt_vertex_begin;
    }
    (skirt ? skirt_triangles : tile.triangles).push_back(triangle);
  }
  tile.skirt_triangle_begin = static_cast<uint32_t>(tile.triangles.size());
  tile.triangles.insert(tile.triangles.end(), skirt_triangles.begin(), skirt_triangles.end());
  return tile;
} catch (const std::exception&) {
  return Invalid("out of memory");
}

uint32_t SkirtVertexBegin(const TileFacts& facts) {
  if (!generator::ValidateSubtree(facts.path, facts.depth).ok()) return 0;
  return static_cast<uint32_t>(generator::SubtreeVertexCount(facts.path, facts.depth));
}

Status CheckFacts(const TileFacts& f) {
  const PlanetInfo& p = f.planet;
  if (!generator::Planet::Create(p.params).ok()) return Invalid("facts name no valid planet");
  const auto finite = [](std::initializer_list<double> values) {
    return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
  };
  if (!(p.water_fraction >= 0 && p.water_fraction <= 1) ||
      !finite({p.sea_level, p.min_height, p.max_height}) || !(p.min_height <= p.max_height)) {
    return Invalid("facts hold a bad planet height range");
  }
  if (!generator::ValidateSubtree(f.path, f.depth).ok()) return Invalid("facts name no subtree");
  if (f.skirts && f.path.is_root()) return Invalid("the root has no skirts");
  if (!finite({f.center[0], f.center[1], f.center[2], f.radius, f.min_height, f.max_height,
               f.geometric_error, f.position_step}) ||
      !(f.radius >= 0) || !(f.min_height <= f.max_height) || !(f.geometric_error >= 0) ||
      !(f.position_step > 0)) {
    return Invalid("facts hold a bad bounding sphere, height range or step");
  }
  return Status::Ok();
}

const char* AttributeName(uint32_t unique_id) {
  switch (unique_id) {
    case kPositionId:
      return "POSITION";
    case kNormalId:
      return "NORMAL";
    case kColorId:
      return "COLOR_0";
    case kHeightId:
      return "_HEIGHT";
    case kMorphHeightId:
      return "_MORPH_HEIGHT";
    case kIndexId:
      return "_INDEX";
  }
  return "";
}

Status CheckCounts(const DecodedTile& tile) {
  const TileFacts& facts = tile.facts;
  if (!generator::ValidateSubtree(facts.path, facts.depth).ok()) {
    return Invalid("facts name no subtree");
  }
  const size_t vertices = generator::SubtreeVertexCount(facts.path, facts.depth);
  const size_t triangles = generator::SubtreeTriangleCount(facts.depth);
  const size_t border = facts.skirts ? 3 * (size_t{1} << facts.depth) : 0;
  if (facts.skirts && facts.path.is_root()) return Invalid("the root has no skirts");
  if (tile.skirt_vertex_begin != vertices || tile.positions.size() != vertices + border ||
      tile.skirt_triangle_begin != triangles || tile.triangles.size() != triangles + 2 * border) {
    return Invalid("vertex or triangle counts differ from the tile's facts");
  }
  return Status::Ok();
}

}  // namespace planet::proto::draco_mesh
