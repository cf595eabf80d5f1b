#include "subtree_json.h"

#include <string>

#include "planet/proto/numbers.h"

namespace planet::tools {
using proto::AppendJsonDouble;
using proto::AppendJsonUint;
}  // namespace planet::tools

namespace planet::tools {
namespace {

// Buffers output and hands it to stdio in large blocks.
class ChunkWriter {
 public:
  explicit ChunkWriter(std::FILE* out) : out_(out) { buffer_.reserve(kChunk + 256); }
  std::string& buffer() { return buffer_; }
  // Call between records: flushes once the buffer holds a chunk.
  void MaybeFlush() {
    if (buffer_.size() >= kChunk) Flush();
  }
  bool Finish() {
    Flush();
    return ok_ && std::fflush(out_) == 0;
  }

 private:
  static constexpr size_t kChunk = size_t{1} << 20;
  void Flush() {
    if (ok_ && !buffer_.empty()) {
      ok_ = std::fwrite(buffer_.data(), 1, buffer_.size(), out_) == buffer_.size();
    }
    buffer_.clear();
  }
  std::FILE* out_;
  std::string buffer_;
  bool ok_ = true;
};

}  // namespace

bool WriteSubtreeJson(const generator::Subtree& subtree, const generator::PlanetParams& params,
                      std::FILE* out) {
  ChunkWriter writer(out);
  std::string& s = writer.buffer();
  s += "{\"path\": \"" + subtree.path.ToString() +
       "\", \"depth\": " + std::to_string(subtree.depth) +
       ", \"level\": " + std::to_string(subtree.path.level() + subtree.depth) + ", \"seed\": ";
  AppendJsonUint(s, params.seed);
  s += ", \"roughness\": ";
  AppendJsonDouble(s, params.roughness);
  s += ", \"variance\": ";
  AppendJsonDouble(s, params.variance);
  if (params.detail_level > 0) {
    s += ", \"detail_level\": " + std::to_string(params.detail_level) + ", \"detail_roughness\": ";
    AppendJsonDouble(s, params.detail_roughness);
  }

  s += ",\n\"vertices\": [";
  for (size_t i = 0; i < subtree.vertices.size(); ++i) {
    const generator::Vertex& v = subtree.vertices[i];
    s += i == 0 ? "\n[" : ",\n[";
    AppendJsonDouble(s, v.x);
    s += ", ";
    AppendJsonDouble(s, v.y);
    s += ", ";
    AppendJsonDouble(s, v.z);
    s += ", ";
    AppendJsonDouble(s, v.height);
    s += ']';
    writer.MaybeFlush();
  }
  s += "],\n\"triangles\": [";
  for (size_t i = 0; i < subtree.triangles.size(); ++i) {
    const generator::Triangle& t = subtree.triangles[i];
    s += i == 0 ? "\n[" : ",\n[";
    AppendJsonUint(s, t[0]);
    s += ", ";
    AppendJsonUint(s, t[1]);
    s += ", ";
    AppendJsonUint(s, t[2]);
    s += ']';
    writer.MaybeFlush();
  }
  // Eight to a line: a per-vertex list no one reads by eye.
  s += "],\n\"morph_heights\": [";
  for (size_t i = 0; i < subtree.vertices.size(); ++i) {
    if (i != 0) s += i % 8 == 0 ? ",\n" : ", ";
    AppendJsonDouble(s, subtree.vertices[i].morph_height);
    writer.MaybeFlush();
  }
  s += "]}\n";
  return writer.Finish();
}

}  // namespace planet::tools
