// Level-of-detail selection (lod.h): screen-space error, horizon and view-cone culling, the
// budgeted refinement and the restriction of the cut by the paper's neighbour paths.
#include "planet/proto/lod.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <queue>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "planet/generator/bounds.h"
#include "planet/proto/tile.h"

namespace planet::proto {
namespace {

using generator::Child;
using generator::Edge;
using generator::NodeBounds;
using generator::Path;
using Vec3 = std::array<double, 3>;

constexpr Child kChildren[4] = {Child::kLeft, Child::kTop, Child::kCentre, Child::kRight};
constexpr Edge kEdges[3] = {Edge::kBottom, Edge::kLeft, Edge::kRight};
constexpr double kTinyDistance = 1e-12;

double Dot(const Vec3& p, const Vec3& q) { return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]; }
double Norm(const Vec3& p) { return std::sqrt(Dot(p, p)); }
Vec3 Sub(const Vec3& p, const Vec3& q) { return {p[0] - q[0], p[1] - q[1], p[2] - q[2]}; }
double Angle(const Vec3& p, const Vec3& q, double norms) {
  return std::acos(std::clamp(Dot(p, q) / norms, -1.0, 1.0));
}

double OccluderRadius(const generator::Planet& planet, const LodOptions& options) {
  if (options.occluder_radius > 0) return options.occluder_radius;
  return generator::ComputeNodeBounds(planet, Path()).min_radius;
}

// Every point of the bounding sphere lies beyond the horizon of the occluding sphere r0, as seen
// from the camera: a point at radius rho <= top is visible only within acos(r0/|cam|) +
// acos(r0/rho) of the camera's direction, seen from the planet's centre.
bool BehindHorizon(const Vec3& camera, const NodeBounds& bounds, double r0) {
  const double dc = Norm(camera);
  const double cd = Norm(bounds.center);
  if (r0 <= 0 || dc <= r0 || cd <= bounds.radius) return false;
  const double top = std::max(bounds.max_radius, r0);
  const double angle = Angle(camera, bounds.center, dc * cd);
  const double spread = std::asin(std::min(1.0, bounds.radius / cd));
  const double reach = std::acos(r0 / dc) + std::acos(std::min(1.0, r0 / top));
  return angle - spread > reach;
}

// The bounding sphere lies wholly outside the cone around `forward` that holds the viewport
// (half-angle to the viewport's corner), which also culls what is behind the camera.
bool OutsideViewCone(const Camera& camera, const NodeBounds& bounds) {
  const double fn = Norm(camera.forward);
  if (fn == 0) return false;
  const Vec3 v = Sub(bounds.center, camera.position);
  const double dv = Norm(v);
  if (dv <= bounds.radius) return false;
  const double t = std::tan(camera.fov_y_radians / 2);
  const double half = std::atan(t * std::sqrt(1 + camera.aspect * camera.aspect));
  const double angle = Angle(v, camera.forward, dv * fn);
  return angle - std::asin(bounds.radius / dv) > half;
}

struct ByPath {
  bool operator()(const SelectedNode& a, const SelectedNode& b) const { return a.path < b.path; }
};

// The node of `cut` that contains `path` (the node or an ancestor at level >= 1), or the root
// path if `path` is covered by finer nodes.
template <typename Set>
Path Covering(const Set& cut, Path path) {
  for (int level = path.level(); level >= 1; --level) {
    const Path ancestor = path.ancestor(level);
    if (cut.count(ancestor) != 0) return ancestor;
  }
  return Path();
}

}  // namespace

SelectedNode EvaluateNode(const generator::Planet& planet, const Camera& camera,
                          const LodOptions& options, Path path) {
  const NodeBounds bounds = generator::ComputeNodeBounds(planet, path);
  const double error = LeafGeometricError(planet, path.level() + options.tile_depth);
  const double distance =
      std::max(Norm(Sub(camera.position, bounds.center)) - bounds.radius, kTinyDistance);
  const double scale =
      camera.viewport_height_px / (2 * std::tan(camera.fov_y_radians / 2) * distance);
  SelectedNode node;
  node.path = path;
  node.sse = error * scale;
  const double r0 = OccluderRadius(planet, options);
  node.visible = !BehindHorizon(camera.position, bounds, r0) && !OutsideViewCone(camera, bounds);
  return node;
}

std::vector<SelectedNode> SelectCut(const generator::Planet& planet, const Camera& camera,
                                    const LodOptions& options) {
  LodOptions resolved = options;
  resolved.occluder_radius = OccluderRadius(planet, options);
  const int max_level =
      std::min(options.max_level, Path::kMaxLevel - std::max(0, options.tile_depth));
  auto less = [](const SelectedNode& a, const SelectedNode& b) {
    return a.sse < b.sse || (a.sse == b.sse && b.path < a.path);
  };
  std::priority_queue<SelectedNode, std::vector<SelectedNode>, decltype(less)> open(less);
  for (Child face : kChildren)
    open.push(EvaluateNode(planet, camera, resolved, Path().child(face)));
  size_t count = 4;
  std::vector<SelectedNode> cut;
  while (!open.empty()) {
    const SelectedNode node = open.top();
    open.pop();
    const bool refine = node.visible && node.sse > options.max_screen_error_px &&
                        node.path.level() < max_level && count + 3 <= options.max_nodes;
    if (!refine) {
      cut.push_back(node);
      continue;
    }
    for (Child child : kChildren) {
      open.push(EvaluateNode(planet, camera, resolved, node.path.child(child)));
    }
    count += 3;
  }
  return RestrictBySplitting(planet, camera, resolved, std::move(cut));
}

std::vector<SelectedNode> RestrictBySplitting(const generator::Planet& planet, const Camera& camera,
                                              const LodOptions& options,
                                              std::vector<SelectedNode> nodes) {
  LodOptions resolved = options;
  resolved.occluder_radius = OccluderRadius(planet, options);
  std::unordered_map<Path, SelectedNode> cut;
  cut.reserve(nodes.size() * 2);
  std::deque<Path> work;
  for (const SelectedNode& node : nodes) {
    cut.emplace(node.path, node);
    work.push_back(node.path);
  }
  while (!work.empty()) {
    const Path path = work.front();
    work.pop_front();
    if (cut.count(path) == 0) continue;  // split meanwhile; its children are queued
    for (Edge edge : kEdges) {
      const Path across = path.neighbour(edge);
      const Path cover = Covering(cut, across);
      if (cover.is_root() || cover.level() >= path.level() - 1) continue;
      // Too coarse: split it, recheck its children and this node (it may need further splits).
      cut.erase(cover);
      for (Child child : kChildren) {
        const Path sub = cover.child(child);
        cut.emplace(sub, EvaluateNode(planet, camera, resolved, sub));
        work.push_back(sub);
      }
      work.push_back(path);
      break;
    }
  }
  std::vector<SelectedNode> out;
  out.reserve(cut.size());
  for (const auto& [path, node] : cut) out.push_back(node);
  std::sort(out.begin(), out.end(), ByPath());
  return out;
}

CutCheck CheckCut(const std::vector<Path>& cut) {
  CutCheck check;
  std::unordered_set<Path> set(cut.begin(), cut.end());
  // Areas in units of a level-30 node: 4^(30 - level) each, 4^30 = 2^60 for the whole sphere.
  constexpr uint64_t kWhole = uint64_t{1} << 60;
  uint64_t area = 0;
  bool overlap = set.size() != cut.size();
  if (overlap) check.problem = "a node appears twice";
  for (const Path& path : cut) {
    if (path.is_root()) {
      area = kWhole + 1;  // the root is not a tile of a cut
      if (check.problem.empty()) check.problem = "the root is in the cut";
      continue;
    }
    const uint64_t own = uint64_t{1} << (2 * (Path::kMaxLevel - path.level()));
    area = area > kWhole ? area : area + own;
    for (int level = 1; level < path.level() && !overlap; ++level) {
      if (set.count(path.ancestor(level)) != 0) {
        overlap = true;
        check.problem = path.ToString() + " lies inside " + path.ancestor(level).ToString();
      }
    }
  }
  check.non_overlapping = !overlap;
  check.complete = area == kWhole;
  if (!check.complete && check.problem.empty()) check.problem = "the nodes do not cover the sphere";
  check.restricted = true;
  for (const Path& path : cut) {
    if (path.is_root()) continue;
    for (Edge edge : kEdges) {
      const Path cover = Covering(set, path.neighbour(edge));
      // Finer neighbours (cover is the root) are checked from their side.
      if (!cover.is_root() && cover.level() < path.level() - 1) {
        check.restricted = false;
        if (check.problem.empty()) {
          check.problem = path.ToString() + " meets " + cover.ToString() + " across its " +
                          generator::EdgeName(edge) + " edge";
        }
        break;
      }
    }
  }
  return check;
}

CutCheck CheckCut(const std::vector<SelectedNode>& cut) {
  std::vector<Path> paths;
  paths.reserve(cut.size());
  for (const SelectedNode& node : cut) paths.push_back(node.path);
  return CheckCut(paths);
}

}  // namespace planet::proto
