#include "tile_reply.h"

#include "planet/proto/formats.h"
#include "planet/proto/numbers.h"

namespace planet::server {
namespace {

void AppendLine(std::string& out, std::string_view name, std::string_view value) {
  out.append(name).append(": ").append(value).append("\r\n");
}

void AppendNumbers(std::string& out, std::string_view name, std::initializer_list<double> values) {
  out.append(name).append(": ");
  bool first = true;
  for (double v : values) {
    if (!first) out += ',';
    first = false;
    proto::AppendJsonDouble(out, v);
  }
  out.append("\r\n");
}

}  // namespace

uint32_t FormatVersion(proto::Format format) {
  switch (format) {
    case proto::Format::kGlb:
      return proto::kGlbFormatVersion;
    case proto::Format::kDrc:
      return proto::kDrcFormatVersion;
    case proto::Format::kFpt:
      return proto::kFptFormatVersion;
  }
  return 0;
}

std::string RenderTileHeaderLines(const TileKey& key, const proto::TileFacts& facts,
                                  size_t content_length, bool gzip) {
  std::string out;
  out.reserve(512);
  AppendLine(out, "Content-Type", proto::FormatMediaType(key.format));
  AppendLine(out, "Content-Length", std::to_string(content_length));
  AppendLine(out, "ETag", gzip ? TileGzipEtag(key) : TileEtag(key));
  AppendLine(out, "Cache-Control", "public, max-age=31536000, immutable");
  if (gzip) AppendLine(out, "Content-Encoding", "gzip");
  AppendLine(out, "X-Planet-Path", key.path.is_root() ? "root" : key.path.ToString());
  AppendLine(out, "X-Planet-Depth", std::to_string(key.depth));
  AppendNumbers(out, "X-Planet-Bounding-Sphere",
                {facts.center[0], facts.center[1], facts.center[2], facts.radius});
  AppendNumbers(out, "X-Planet-Height-Range", {facts.min_height, facts.max_height});
  AppendNumbers(out, "X-Planet-Geometric-Error", {facts.geometric_error});
  AppendNumbers(out, "X-Planet-Position-Step", {facts.position_step});
  AppendLine(out, "X-Planet-Format-Version", std::to_string(FormatVersion(key.format)));
  return out;
}

}  // namespace planet::server
