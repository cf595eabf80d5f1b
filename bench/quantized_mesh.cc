#include "quantized_mesh.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace planet::bench {
namespace {

template <typename T>
void Put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

uint16_t ZigZag(int v) { return static_cast<uint16_t>((v << 1) ^ (v >> 31)); }

}  // namespace

std::string EncodeQuantizedMesh(const proto::Tile& tile) {
  const size_t count = tile.skirt_vertex_begin;
  std::vector<double> lon(count), lat(count);
  for (size_t i = 0; i < count; ++i) {
    const auto& v = tile.vertices[i];
    lon[i] = std::atan2(v.y, v.x);
    lat[i] = std::asin(std::clamp(v.z / std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z), -1.0, 1.0));
  }
  const auto [lon_lo, lon_hi] = std::minmax_element(lon.begin(), lon.end());
  const auto [lat_lo, lat_hi] = std::minmax_element(lat.begin(), lat.end());
  const double h_lo = tile.facts.min_height, h_hi = tile.facts.max_height;
  auto quantise = [](double x, double lo, double hi) {
    return hi > lo ? static_cast<int>(std::lround((x - lo) / (hi - lo) * 32767.0)) : 0;
  };

  std::string out;
  for (double c : tile.facts.center) Put(out, c);  // header: centre
  Put(out, static_cast<float>(h_lo));
  Put(out, static_cast<float>(h_hi));
  for (double c : tile.facts.center) Put(out, c);  // bounding sphere
  Put(out, tile.facts.radius);
  for (double c : tile.facts.center) Put(out, c);  // horizon occlusion point (not computed)
  Put(out, static_cast<uint32_t>(count));
  int prev_u = 0, prev_v = 0, prev_h = 0;
  std::vector<uint16_t> us, vs, hs;
  for (size_t i = 0; i < count; ++i) {
    const int u = quantise(lon[i], *lon_lo, *lon_hi), v = quantise(lat[i], *lat_lo, *lat_hi);
    const int h = quantise(tile.vertices[i].height, h_lo, h_hi);
    us.push_back(ZigZag(u - prev_u));
    vs.push_back(ZigZag(v - prev_v));
    hs.push_back(ZigZag(h - prev_h));
    prev_u = u, prev_v = v, prev_h = h;
  }
  for (auto* list : {&us, &vs, &hs})
    for (uint16_t x : *list) Put(out, x);
  const bool wide = count > 65536;
  if (wide && out.size() % 4) out.append(4 - out.size() % 4, '\0');
  Put(out, static_cast<uint32_t>(tile.skirt_triangle_begin));
  uint32_t highest = 0;
  for (uint32_t t = 0; t < tile.skirt_triangle_begin; ++t) {
    for (uint32_t index : tile.triangles[t]) {
      const uint32_t code = highest - index;
      if (index == highest) ++highest;
      wide ? Put(out, code) : Put(out, static_cast<uint16_t>(code));
    }
  }
  // Edge vertex lists: the three borders of the triangle, as west, south and east; north empty.
  const uint32_t n = uint32_t{1} << tile.facts.depth;
  for (int edge = 0; edge < 4; ++edge) {
    const uint32_t edge_count = edge < 3 ? n + 1 : 0;
    Put(out, edge_count);
    for (uint32_t i = 0; i < edge_count; ++i) {
      const size_t index = edge == 0   ? generator::LatticeIndex(i, 0)
                           : edge == 1 ? generator::LatticeIndex(n, i)
                                       : generator::LatticeIndex(i, i);
      wide ? Put(out, static_cast<uint32_t>(index)) : Put(out, static_cast<uint16_t>(index));
    }
  }
  return out;
}

std::string Gzip(const std::string& bytes) {
  z_stream stream{};
  deflateInit2(&stream, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&stream, bytes.size()), '\0');
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  stream.avail_in = static_cast<uInt>(bytes.size());
  stream.next_out = reinterpret_cast<Bytef*>(out.data());
  stream.avail_out = static_cast<uInt>(out.size());
  deflate(&stream, Z_FINISH);
  out.resize(stream.total_out);
  deflateEnd(&stream);
  return out;
}

}  // namespace planet::bench
