// The queries' JSON answers, written directly: they are small and on the hot path of POST heights.
#include "planet/proto/query_json.h"

#include "planet/proto/numbers.h"

namespace planet::proto {
namespace {

void AppendVector(std::string& out, const generator::Vec3d& v) {
  out += '[';
  for (int k = 0; k < 3; ++k) {
    if (k) out += ',';
    AppendJsonDouble(out, v[k]);
  }
  out += ']';
}

}  // namespace

std::string SurfacePointJson(const generator::SurfacePoint& surface) {
  std::string out = R"({"height":)";
  AppendJsonDouble(out, surface.height);
  out += R"(,"point":)";
  AppendVector(out, surface.point);
  out += R"(,"normal":)";
  AppendVector(out, surface.normal);
  out += R"(,"path":")" + surface.leaf.ToString() + "\"}";
  return out;
}

std::string RayHitJson(const std::optional<generator::RayHit>& hit) {
  if (!hit) return R"({"hit":null})";
  std::string out = R"({"hit":{"point":)";
  AppendVector(out, hit->point);
  out += R"(,"distance":)";
  AppendJsonDouble(out, hit->distance);
  out += R"(,"height":)";
  AppendJsonDouble(out, hit->height);
  out += R"(,"normal":)";
  AppendVector(out, hit->normal);
  out += R"(,"path":")" + hit->leaf.ToString() + "\"}}";
  return out;
}

std::string HeightsJson(const std::vector<double>& heights) {
  std::string out;
  out.reserve(heights.size() * 24 + 16);
  out += R"({"heights":[)";
  for (size_t i = 0; i < heights.size(); ++i) {
    if (i) out += ',';
    AppendJsonDouble(out, heights[i]);
  }
  out += "]}";
  return out;
}

}  // namespace planet::proto
