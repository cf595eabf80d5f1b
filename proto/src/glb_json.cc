// The glb JSON chunk: a one-node, one-primitive glTF 2.0 document whose primitive is compressed
// with KHR_draco_mesh_compression, the tile facts in asset.extras (proto/spec/glb.md).
#include "glb_json.h"

#include <charconv>
#include <cmath>
#include <exception>
#include <limits>
#include <nlohmann/json.hpp>
#include <system_error>

#include "planet/proto/formats.h"

namespace planet::proto::glb {
namespace {

using Json = nlohmann::ordered_json;

constexpr int kFloat = 5126, kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125;
constexpr const char* kDraco = "KHR_draco_mesh_compression";

// The accessors of the attributes, in accessor order: name, unique id, componentType, type.
struct AttributeSpec {
  const char* name;
  uint32_t unique_id;
  int component_type;
  const char* type;
  bool normalized;
};
constexpr AttributeSpec kAttributes[] = {
    {"POSITION", draco_mesh::kPositionId, kFloat, "VEC3", false},
    {"NORMAL", draco_mesh::kNormalId, kFloat, "VEC3", false},
    {"COLOR_0", draco_mesh::kColorId, kUnsignedByte, "VEC3", true},
    {"_HEIGHT", draco_mesh::kHeightId, kFloat, "SCALAR", false},
    {"_MORPH_HEIGHT", draco_mesh::kMorphHeightId, kFloat, "SCALAR", false},
    {"_INDEX", draco_mesh::kIndexId, kFloat, "SCALAR", false},  // the canonical vertex index
};

Json FactsJson(const TileFacts& f) {
  const PlanetInfo& p = f.planet;
  Json facts{{"format_version", kGlbFormatVersion},
             {"generation_version", f.generation_version},
             {"seed", std::to_string(p.params.seed)},  // a string: JavaScript numbers are doubles
             {"roughness", p.params.roughness},
             {"variance", p.params.variance},
             {"water_fraction", p.water_fraction},
             {"sea_level", p.sea_level},
             {"planet_min_height", p.min_height},
             {"planet_max_height", p.max_height},
             {"path", f.path.ToString()},
             {"depth", f.depth},
             {"level", f.path.level() + f.depth},
             {"skirts", f.skirts},
             {"center", f.center},
             {"radius", f.radius},
             {"min_height", f.min_height},
             {"max_height", f.max_height},
             {"geometric_error", f.geometric_error},
             {"position_step", f.position_step},
             {"height_offset", draco_mesh::HeightOffset(f)}};
  // The fine-scale schedule, only where it is on: tiles of other planets keep their bytes.
  if (p.params.detail_level > 0) {
    facts["detail_level"] = p.params.detail_level;
    facts["detail_roughness"] = p.params.detail_roughness;
  }
  return facts;
}

// --- Reading untrusted JSON: every access checks the type first. ---

Status Bad(const std::string& what) { return Status::InvalidArgument("invalid glb tile: " + what); }

const Json* Member(const Json& object, const char* key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

bool GetUint(const Json* value, uint64_t max, uint64_t* out) {
  if (value == nullptr || !value->is_number_unsigned()) return false;
  *out = value->get<uint64_t>();
  return *out <= max;
}

bool GetDouble(const Json* value, double* out) {
  if (value == nullptr || !value->is_number()) return false;
  *out = value->get<double>();
  return std::isfinite(*out);
}

bool GetVec3(const Json* value, std::array<double, 3>* out) {
  if (value == nullptr || !value->is_array() || value->size() != 3) return false;
  for (size_t i = 0; i < 3; ++i) {
    if (!GetDouble(&(*value)[i], &(*out)[i])) return false;
  }
  return true;
}

// The element `index` of the top-level array `key`, which must be an object.
const Json* Element(const Json& root, const char* key, uint64_t index) {
  const Json* array = Member(root, key);
  if (array == nullptr || !array->is_array() || index >= array->size()) return nullptr;
  const Json* element = &(*array)[static_cast<size_t>(index)];
  return element->is_object() ? element : nullptr;
}

StatusOr<TileFacts> ReadFacts(const Json* extras, double* height_offset) {
  if (extras == nullptr || !extras->is_object()) return Bad("asset.extras missing");
  const auto missing = [](const char* key) {
    return Bad(std::string("asset.extras.") + key + " missing or of the wrong type");
  };
  TileFacts f;
  PlanetInfo& p = f.planet;
  uint64_t format = 0, generation = 0, depth = 0;
  if (!GetUint(Member(*extras, "format_version"), UINT32_MAX, &format)) {
    return missing("format_version");
  }
  if (format < 1 || format > kGlbFormatVersion) {
    return Bad("unsupported format version (this decoder reads 1)");
  }
  f.format_version = static_cast<uint32_t>(format);
  if (!GetUint(Member(*extras, "generation_version"), UINT32_MAX, &generation)) {
    return missing("generation_version");
  }
  f.generation_version = static_cast<uint32_t>(generation);
  // The seed: a decimal string (as written) or, from other writers, an unsigned number.
  const Json* seed = Member(*extras, "seed");
  if (seed != nullptr && seed->is_string()) {
    const std::string& s = seed->get_ref<const std::string&>();
    const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), p.params.seed);
    if (s.empty() || error != std::errc() || end != s.data() + s.size()) return missing("seed");
  } else if (!GetUint(seed, UINT64_MAX, &p.params.seed)) {
    return missing("seed");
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
                 {"radius", &f.radius},
                 {"min_height", &f.min_height},
                 {"max_height", &f.max_height},
                 {"geometric_error", &f.geometric_error},
                 {"position_step", &f.position_step},
                 {"height_offset", height_offset}};
  for (const auto& d : doubles) {
    if (!GetDouble(Member(*extras, d.key), d.value)) return missing(d.key);
  }
  // Optional: absent means the schedule is off.
  if (const Json* level = Member(*extras, "detail_level"); level != nullptr) {
    uint64_t detail_level = 0;
    if (!GetUint(level, 64, &detail_level)) return missing("detail_level");
    p.params.detail_level = static_cast<int>(detail_level);
    if (!GetDouble(Member(*extras, "detail_roughness"), &p.params.detail_roughness)) {
      return missing("detail_roughness");
    }
  }
  const Json* path = Member(*extras, "path");
  if (path == nullptr || !path->is_string()) return missing("path");
  auto parsed = Path::FromString(path->get_ref<const std::string&>());
  if (!parsed.ok()) return Bad("bad path in asset.extras");
  f.path = *parsed;
  if (!GetUint(Member(*extras, "depth"), 64, &depth)) return missing("depth");
  f.depth = static_cast<int>(depth);
  const Json* skirts = Member(*extras, "skirts");
  if (skirts == nullptr || !skirts->is_boolean()) return missing("skirts");
  f.skirts = skirts->get<bool>();
  if (!GetVec3(Member(*extras, "center"), &f.center)) return missing("center");
  const Status valid = draco_mesh::CheckFacts(f);
  if (!valid.ok()) return valid;
  return f;
}

// An accessor of a Draco-compressed attribute or index list: count and the expected types.
Status CheckAccessor(const Json& root, const Json* index, int component_type,
                     int alt_component_type, const char* type, uint64_t* count) {
  uint64_t i = 0;
  if (!GetUint(index, UINT32_MAX, &i)) return Bad("bad accessor index");
  const Json* accessor = Element(root, "accessors", i);
  uint64_t component = 0;
  if (accessor == nullptr || !GetUint(Member(*accessor, "count"), UINT32_MAX, count) ||
      !GetUint(Member(*accessor, "componentType"), UINT32_MAX, &component)) {
    return Bad("missing accessor");
  }
  const Json* t = Member(*accessor, "type");
  if ((component != static_cast<uint64_t>(component_type) &&
       component != static_cast<uint64_t>(alt_component_type)) ||
      t == nullptr || !t->is_string() || *t != type) {
    return Bad("accessor of an unexpected type");
  }
  return Status::Ok();
}

StatusOr<Document> Parse(const Json& root, uint64_t bin_length) {
  Document doc;
  const Json* asset = Member(root, "asset");
  const Json* version = asset == nullptr ? nullptr : Member(*asset, "version");
  if (version == nullptr || !version->is_string() || *version != "2.0") {
    return Bad("not glTF 2.0 (asset.version)");
  }
  if (const Json* required = Member(root, "extensionsRequired")) {
    if (!required->is_array()) return Bad("bad extensionsRequired");
    for (const Json& e : *required) {
      if (!e.is_string() || e != kDraco) return Bad("requires an unsupported extension");
    }
  }
  // One node holding the one mesh, translated to the tile centre.
  const Json* nodes = Member(root, "nodes");
  const Json* meshes = Member(root, "meshes");
  if (nodes == nullptr || !nodes->is_array() || nodes->size() != 1 || meshes == nullptr ||
      !meshes->is_array() || meshes->size() != 1) {
    return Bad("a tile has exactly one node and one mesh");
  }
  const Json& node = (*nodes)[0];
  uint64_t mesh_index = 0;
  if (!GetUint(Member(node, "mesh"), 0, &mesh_index)) return Bad("the node has no mesh");
  if (Member(node, "matrix") || Member(node, "rotation") || Member(node, "scale")) {
    return Bad("the node may only translate");
  }
  if (const Json* t = Member(node, "translation"); t != nullptr && !GetVec3(t, &doc.translation)) {
    return Bad("bad node translation");
  }
  const Json* primitives = Member((*meshes)[0], "primitives");
  if (primitives == nullptr || !primitives->is_array() || primitives->size() != 1) {
    return Bad("a tile's mesh has exactly one primitive");
  }
  const Json& primitive = (*primitives)[0];
  uint64_t mode = 4;
  if (const Json* m = Member(primitive, "mode");
      m != nullptr && (!GetUint(m, 4, &mode) || mode != 4)) {
    return Bad("the primitive is not a triangle list");
  }
  const Json* extensions = Member(primitive, "extensions");
  const Json* draco = extensions == nullptr ? nullptr : Member(*extensions, kDraco);
  const Json* draco_attributes = draco == nullptr ? nullptr : Member(*draco, "attributes");
  const Json* attributes = Member(primitive, "attributes");
  if (draco_attributes == nullptr || !draco_attributes->is_object() || attributes == nullptr) {
    return Bad("the primitive is not Draco-compressed");
  }

  // The attributes: Draco unique ids from the extension, accessor counts and types.
  for (const AttributeSpec& spec : kAttributes) {
    const Json* id = Member(*draco_attributes, spec.name);
    const Json* accessor = Member(*attributes, spec.name);
    uint64_t unique_id = 0, count = 0;
    if (!GetUint(id, UINT32_MAX, &unique_id)) {
      return Bad(std::string("no Draco attribute id for ") + spec.name);
    }
    const int alt = spec.unique_id == draco_mesh::kColorId ? kUnsignedByte : spec.component_type;
    const char* type = spec.type;
    // COLOR_0 may be VEC3 or VEC4 in glTF; this format writes VEC3 but reads both.
    if (spec.unique_id == draco_mesh::kColorId && accessor != nullptr) {
      uint64_t i = 0;
      const Json* a = GetUint(accessor, UINT32_MAX, &i) ? Element(root, "accessors", i) : nullptr;
      const Json* t = a == nullptr ? nullptr : Member(*a, "type");
      if (t != nullptr && *t == "VEC4") type = "VEC4";
    }
    const Status status = CheckAccessor(root, accessor, spec.component_type, alt, type, &count);
    if (!status.ok()) return status;
    if (spec.unique_id == draco_mesh::kPositionId) doc.vertex_count = count;
    if (count != doc.vertex_count) return Bad("attribute accessors of different counts");
    int64_t* target[] = {&doc.ids.position, &doc.ids.normal,       &doc.ids.color,
                         &doc.ids.height,   &doc.ids.morph_height, &doc.ids.index};
    *target[spec.unique_id] = static_cast<int64_t>(unique_id);
  }
  const Status indices = CheckAccessor(root, Member(primitive, "indices"), kUnsignedInt,
                                       kUnsignedShort, "SCALAR", &doc.index_count);
  if (!indices.ok()) return indices;

  // The Draco bytes: a bufferView of buffer 0, the BIN chunk.
  uint64_t view_index = 0, buffer_index = 0, buffer_length = 0, offset = 0, length = 0;
  if (!GetUint(Member(*draco, "bufferView"), UINT32_MAX, &view_index)) {
    return Bad("no Draco bufferView");
  }
  const Json* view = Element(root, "bufferViews", view_index);
  if (view == nullptr || !GetUint(Member(*view, "buffer"), 0, &buffer_index) ||
      !GetUint(Member(*view, "byteLength"), UINT32_MAX, &length) ||
      (Member(*view, "byteOffset") && !GetUint(Member(*view, "byteOffset"), UINT32_MAX, &offset))) {
    return Bad("bad Draco bufferView");
  }
  const Json* buffer = Element(root, "buffers", 0);
  if (buffer == nullptr || Member(*buffer, "uri") != nullptr ||
      !GetUint(Member(*buffer, "byteLength"), UINT32_MAX, &buffer_length) ||
      buffer_length > bin_length || offset + length > buffer_length || length == 0) {
    return Bad("the Draco bufferView lies outside the BIN chunk");
  }
  doc.draco_offset = offset;
  doc.draco_length = length;

  auto facts = ReadFacts(Member(*asset, "extras"), &doc.height_offset);
  if (!facts.ok()) return facts.status();
  doc.facts = *facts;
  if (doc.translation != draco_mesh::PositionOrigin(doc.facts) ||
      doc.height_offset != draco_mesh::HeightOffset(doc.facts)) {
    return Bad("node translation or height offset off the tile's grid");
  }
  return doc;
}

}  // namespace

StatusOr<std::string> BuildJson(const TileFacts& facts, const draco_mesh::Encoded& encoded) try {
  Json accessors = Json::array(), attributes = Json::object(), ids = Json::object();
  for (const AttributeSpec& spec : kAttributes) {
    Json accessor{
        {"componentType", spec.component_type}, {"count", encoded.num_points}, {"type", spec.type}};
    if (spec.normalized) accessor["normalized"] = true;
    if (spec.unique_id == draco_mesh::kPositionId) {  // required for POSITION
      accessor["min"] = encoded.position_min;
      accessor["max"] = encoded.position_max;
    }
    attributes[spec.name] = accessors.size();
    ids[spec.name] = spec.unique_id;
    accessors.push_back(std::move(accessor));
  }
  const size_t indices = accessors.size();
  Json index_accessor{{"componentType", encoded.num_points > 65535 ? kUnsignedInt : kUnsignedShort},
                      {"count", uint64_t{encoded.num_faces} * 3},
                      {"type", "SCALAR"}};
  accessors.push_back(std::move(index_accessor));
  const std::string name = PathToken(facts.path);
  Json draco = Json::object();
  draco["bufferView"] = 0;
  draco["attributes"] = ids;
  Json primitive = Json::object();
  primitive["attributes"] = attributes;
  primitive["indices"] = indices;
  primitive["mode"] = 4;
  primitive["extensions"][kDraco] = draco;
  Json node = Json::object();
  node["name"] = name;
  node["mesh"] = 0;
  // The origin of the relative positions: the tile centre on the position grid, in float64.
  node["translation"] = draco_mesh::PositionOrigin(facts);
  Json mesh = Json::object();
  mesh["name"] = name;
  mesh["primitives"] = Json::array({primitive});
  Json view = Json::object();
  view["buffer"] = 0;
  view["byteOffset"] = 0;
  view["byteLength"] = encoded.bytes.size();
  Json buffer = Json::object();
  buffer["byteLength"] = encoded.bytes.size();

  Json root = Json::object();
  root["asset"]["version"] = "2.0";
  root["asset"]["generator"] = "fractal-planet glb " + std::to_string(kGlbFormatVersion);
  root["asset"]["extras"] = FactsJson(facts);
  root["extensionsUsed"] = Json::array({kDraco});
  root["extensionsRequired"] = Json::array({kDraco});
  root["scene"] = 0;
  root["scenes"] = Json::array({Json::object({{"nodes", Json::array({0})}})});
  root["nodes"] = Json::array({node});
  root["meshes"] = Json::array({mesh});
  root["accessors"] = accessors;
  root["bufferViews"] = Json::array({view});
  root["buffers"] = Json::array({buffer});
  return root.dump();
} catch (const std::exception&) {
  return Status(generator::StatusCode::kInternal, "glb JSON building failed");
}

StatusOr<Document> ParseJson(std::string_view json, uint64_t bin_length) try {
  // nlohmann's parser and destructor are iterative: deep nesting costs memory, not stack.
  const Json root = Json::parse(json.begin(), json.end(), nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded() || !root.is_object()) return Bad("the JSON chunk is not a JSON object");
  return Parse(root, bin_length);
} catch (const std::exception&) {
  return Bad("unreadable JSON chunk");
}

}  // namespace planet::proto::glb
