// SurfaceAt and Raycast: point location and ray casting in the mesh of one leaf level by walking
// the quad-tree from the faces, computing only the corners of the nodes visited (as ChildCorners),
// so every vertex is the tiles' own, bit for bit. surface.h states what "exact" means here.
#include "planet/generator/surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>
#include <vector>

#include "planet/generator/bounds.h"
#include "planet/generator/vertex.h"
#include "surface_internal.h"

namespace planet::generator {
namespace {

using internal::Add;
using internal::Cross;
using internal::Dot;
using internal::Sub;

double Norm(const Vec3d& p) { return std::sqrt(Dot(p, p)); }
Vec3d Scaled(const Vec3d& p, double s) { return {p[0] * s, p[1] * s, p[2] * s}; }
Vec3d Position(const Vertex& v) { return {v.x, v.y, v.z}; }

bool IsFinite(const Vec3d& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

Vec3d FaceNormal(const NodeCorners& corners) {
  const Vec3d a = Position(corners.vertex[0]);
  const Vec3d n = Cross(Sub(Position(corners.vertex[1]), a), Sub(Position(corners.vertex[2]), a));
  const double length = Norm(n);
  return length > 0 ? Scaled(n, 1 / length) : Vec3d{0, 0, 0};
}

// The smallest edge function of the leaf for the ray from the centre, scaled by nothing: the
// leaf accepts the ray when it is >= 0.
double LeastWeight(const TriangleIntersection& x) { return std::min({x.w[0], x.w[1], x.w[2]}); }

TriangleIntersection IntersectCorners(const Vec3d& origin, const Vec3d& d,
                                      const NodeCorners& corners) {
  return IntersectTriangle(origin, d, Position(corners.vertex[0]), Position(corners.vertex[1]),
                           Position(corners.vertex[2]));
}

// The edge opposite corner i (0 = a, 1 = b, 2 = c): b-c is the bottom, c-a the left, a-b the right.
Edge EdgeOpposite(int corner) {
  return corner == 0 ? Edge::kBottom : (corner == 1 ? Edge::kLeft : Edge::kRight);
}

}  // namespace

namespace {

bool LexicographicallyLess(const Vec3d& p, const Vec3d& q) {
  if (p[0] != q[0]) return p[0] < q[0];
  if (p[1] != q[1]) return p[1] < q[1];
  return p[2] < q[2];
}

// d · (p × q), computed as d · (p × (q - p)) from the lexicographically smaller endpoint and
// negated if that is q. The difference keeps it accurate for short edges far from the origin
// (p × q of nearly parallel vectors cancels); the canonical order makes the function of the edge
// (q, p), as the neighbouring triangle lists it, the exact negation.
double EdgeFunction(const Vec3d& d, const Vec3d& p, const Vec3d& q) {
  if (LexicographicallyLess(q, p)) return -Dot(d, Cross(q, Sub(p, q)));
  return Dot(d, Cross(p, Sub(q, p)));
}

}  // namespace

TriangleIntersection IntersectTriangle(const Vec3d& origin, const Vec3d& d, const Vec3d& a,
                                       const Vec3d& b, const Vec3d& c) {
  TriangleIntersection out;
  const Vec3d pa = Sub(a, origin), pb = Sub(b, origin), pc = Sub(c, origin);
  out.w = {EdgeFunction(d, pb, pc), EdgeFunction(d, pc, pa), EdgeFunction(d, pa, pb)};
  const bool front = out.w[0] >= 0 && out.w[1] >= 0 && out.w[2] >= 0;
  const bool back = out.w[0] <= 0 && out.w[1] <= 0 && out.w[2] <= 0;
  // The plane through the corners, N = (b - a) × (c - a): t = N · (a - o) / N · d.
  const Vec3d n = Cross(Sub(b, a), Sub(c, a));
  const double slope = Dot(n, d);
  if (slope == 0 || !std::isfinite(slope)) return out;  // parallel (or degenerate): no hit
  // From the corner the ray passes nearest (the largest weight): exact when it passes through it.
  int nearest = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(out.w[i]) > std::abs(out.w[nearest])) nearest = i;
  }
  out.t = Dot(n, nearest == 0 ? pa : (nearest == 1 ? pb : pc)) / slope;
  out.point = {origin[0] + d[0] * out.t, origin[1] + d[1] * out.t, origin[2] + d[2] * out.t};
  out.hit = (front || back) && std::isfinite(out.t);
  return out;
}

namespace internal {

Status ValidateLevel(int leaf_level) {
  if (leaf_level < 1 || leaf_level > Path::kMaxLevel) {
    return Status::OutOfRange("level must be between 1 and " + std::to_string(Path::kMaxLevel));
  }
  return Status::Ok();
}

// `direction` scaled by a power of two (exactly) so that its largest component lies in
// [0.5, 1): the ray is the very same, no rounding moves it, and nothing overflows or underflows
// in the products below. Errors for a zero or non-finite direction.
StatusOr<Vec3d> ScaledDirection(const Vec3d& direction, const char* name) {
  if (!IsFinite(direction)) {
    return Status::InvalidArgument(std::string(name) + " must be finite");
  }
  const double largest =
      std::max({std::abs(direction[0]), std::abs(direction[1]), std::abs(direction[2])});
  if (largest == 0) return Status::InvalidArgument(std::string(name) + " must not be zero");
  int exponent = 0;
  std::frexp(largest, &exponent);
  return Vec3d{std::ldexp(direction[0], -exponent), std::ldexp(direction[1], -exponent),
               std::ldexp(direction[2], -exponent)};
}

namespace {

// The four faces' corners (the tetrahedron's, whatever the planet) and their edge functions for
// rays from the centre: EdgeFunction(u, p, q) is ±u · N, N the cross product of the edge's
// lexicographically smaller end and the edge, which depends on the face only. So each weight is
// one dot product with a constant vector: the very operations IntersectTriangle performs.
struct TetrahedronFaces {
  NodeCorners corners[4];
  Vec3d normal[4][3];  // for the weights of corners a, b, c: edges b-c, c-a, a-b
  bool negated[4][3];
};

TetrahedronFaces MakeTetrahedronFaces(const Planet& planet) {
  TetrahedronFaces out;
  for (int face = 0; face < 4; ++face) {
    const NodeCorners& corners = out.corners[face] =
        ComputeNodeCorners(planet, Path().child(static_cast<Child>(face)));
    for (int k = 0; k < 3; ++k) {
      const Vec3d p = Position(corners.vertex[(k + 1) % 3]);
      const Vec3d q = Position(corners.vertex[(k + 2) % 3]);
      out.negated[face][k] = LexicographicallyLess(q, p);
      out.normal[face][k] = out.negated[face][k] ? Cross(q, Sub(p, q)) : Cross(p, Sub(q, p));
    }
  }
  return out;
}

}  // namespace

Path ChooseFace(const Planet& planet, const Vec3d& u, NodeCorners& corners) {
  static const TetrahedronFaces faces = MakeTetrahedronFaces(planet);
  int best = 0;
  double best_weight = -std::numeric_limits<double>::infinity();
  for (int face = 0; face < 4; ++face) {
    double w[3];
    for (int k = 0; k < 3; ++k) {
      const double dot = Dot(u, faces.normal[face][k]);
      w[k] = faces.negated[face][k] ? -dot : dot;
    }
    const double weight = std::min({w[0], w[1], w[2]});
    if (weight > best_weight) best_weight = weight, best = face;
  }
  corners = faces.corners[best];
  return Path().child(static_cast<Child>(best));
}

// The descent decided by the edge sums' planes; the leaf's own edges decide. Within ulps of an
// edge they may disagree: then the neighbour across the rejecting edge is the leaf (a few steps
// at most, around a vertex); failing that, the least rejecting leaf seen.
SurfacePoint SurfacePointFromLeaf(const Planet& planet, const Vec3d& u, Path path,
                                  NodeCorners corners) {
  TriangleIntersection hit = IntersectCorners({0, 0, 0}, u, corners);
  Path best_path = path;
  NodeCorners best_corners = corners;
  TriangleIntersection best_hit = hit;
  for (int step = 0; step < 6 && LeastWeight(hit) < 0; ++step) {
    const int worst =
        static_cast<int>(std::min_element(hit.w.begin(), hit.w.end()) - hit.w.begin());
    path = path.neighbour(EdgeOpposite(worst));
    corners = ComputeNodeCorners(planet, path);
    hit = IntersectCorners({0, 0, 0}, u, corners);
    if (LeastWeight(hit) > LeastWeight(best_hit)) {
      best_path = path;
      best_corners = corners;
      best_hit = hit;
    }
  }

  SurfacePoint out;
  out.point = best_hit.point;
  out.height = Norm(out.point) - 1;
  out.normal = FaceNormal(best_corners);
  out.leaf = best_path;
  return out;
}

}  // namespace internal

StatusOr<SurfacePoint> SurfaceAt(const Planet& planet, const Vec3d& direction, int leaf_level) {
  if (Status s = internal::ValidateLevel(leaf_level); !s.ok()) return s;
  auto scaled = internal::ScaledDirection(direction, "direction");
  if (!scaled.ok()) return scaled.status();
  const Vec3d& u = *scaled;
  NodeCorners corners;
  Path path = internal::ChooseFace(planet, u, corners);
  internal::DescendLanes<1>(planet, leaf_level, &u, &path, &corners);
  return internal::SurfacePointFromLeaf(planet, u, path, corners);
}

namespace {

// Ray casting's per-node test. The region {r·û : r in [lo, hi], û in the spherical triangle of
// the node's corners} (bounds.h) holds every vertex below the node; its flat leaves stay in the
// cone and the ball of radius hi (both convex) and, being convex combinations of vertices within
// the cone's cap of half-angle θ about the centroid direction m̂, have |p| >= m̂·p >= lo·cos θ.
class RayRegionTest {
 public:
  // The ray o + t·d for t in [0, max_t]; d need not be unit.
  RayRegionTest(const Vec3d& origin, const Vec3d& d, double max_t)
      : o_(origin), d_(d), max_t_(max_t) {
    length_squared_ = Dot(d_, d_);
    along_ = -Dot(o_, d_) / length_squared_;
    const Vec3d closest = {o_[0] + d_[0] * along_, o_[1] + d_[1] * along_, o_[2] + d_[2] * along_};
    closest_squared_ = Dot(closest, closest);
    // Interval ends are padded by this much: rounding in `along_` grows with the distance.
    slack_ = 1e-9 * (1 + std::abs(along_)) / std::sqrt(length_squared_);
  }

  // The smallest t at which the ray may meet a leaf below the node, or +infinity if it cannot.
  double Entry(const NodeCorners& corners, double spread) const {
    double h_lo = corners.vertex[0].height, h_hi = h_lo;
    for (const Vertex& v : corners.vertex) {
      h_lo = std::min(h_lo, v.height);
      h_hi = std::max(h_hi, v.height);
    }
    const double lo = 1 + h_lo - spread, hi = 1 + h_hi + spread;
    const double pad = 1e-12 * std::max({1.0, std::abs(lo), std::abs(hi)});
    double t0 = 0, t1 = max_t_;
    const double outer = std::max(std::abs(lo), std::abs(hi)) + pad;
    if (!ClipToBall(outer, t0, t1)) return kNever;
    if (!(lo > pad)) return t0 - slack_;  // radii may reach zero: only the ball is safe

    const Vec3d a = Position(corners.vertex[0]);
    const Vec3d b = Position(corners.vertex[1]);
    const Vec3d c = Position(corners.vertex[2]);
    const Vec3d planes[3] = {Cross(b, c), Cross(c, a), Cross(a, b)};
    for (const Vec3d& n : planes) {
      // n·(o + t d) >= -pad·|n|·outer: vertices below stray from the planes by rounding only.
      const double slope = Dot(n, d_);
      const double offset = Dot(n, o_) + 1e-12 * Norm(n) * outer;
      if (slope > 0) {
        t0 = std::max(t0, -offset / slope);
      } else if (slope < 0) {
        t1 = std::min(t1, offset / -slope);
      } else if (offset < 0) {
        return kNever;
      }
    }
    t0 -= slack_;
    t1 += slack_;
    if (t0 > t1) return kNever;

    const Vec3d ua = Scaled(a, 1 / Norm(a)), ub = Scaled(b, 1 / Norm(b)),
                uc = Scaled(c, 1 / Norm(c));
    const Vec3d sum = Add(Add(ua, ub), uc);
    const Vec3d m = Scaled(sum, 1 / Norm(sum));
    const double cos_theta = std::min({Dot(m, ua), Dot(m, ub), Dot(m, uc)});
    const double inner = (lo - pad) * cos_theta * (1 - 1e-12);
    if (cos_theta > 0 && inner > 0) {
      // Remove (s0, s1), where the ray is inside the inner ball, shrunk by the slack.
      double s0 = 0, s1 = 0;
      if (BallInterval(inner, s0, s1)) {
        s0 += slack_;
        s1 -= slack_;
        if (s0 <= t0 && s1 >= t1) return kNever;
        if (s0 <= t0 && s1 > t0) t0 = s1;
      }
    }
    return t0;
  }

  static constexpr double kNever = std::numeric_limits<double>::infinity();

 private:
  // The t where |o + t d| <= radius; false if the ray misses the ball.
  bool BallInterval(double radius, double& s0, double& s1) const {
    const double gap = radius * radius - closest_squared_;
    if (gap < 0) return false;
    const double half = std::sqrt(gap / length_squared_);
    s0 = along_ - half;
    s1 = along_ + half;
    return true;
  }
  bool ClipToBall(double radius, double& t0, double& t1) const {
    double s0 = 0, s1 = 0;
    if (!BallInterval(radius, s0, s1)) return false;
    t0 = std::max(t0, s0 - slack_);
    t1 = std::min(t1, s1 + slack_);
    return t0 <= t1;
  }

  Vec3d o_, d_;
  double max_t_;
  double length_squared_ = 0, along_ = 0, closest_squared_ = 0, slack_ = 0;
};

struct Candidate {
  double entry = 0;
  int level = 0;
  Path path;
  NodeCorners corners;
};

// Min-heap by entry; equal entries in path order, so the search is deterministic.
struct LaterEntry {
  bool operator()(const Candidate& x, const Candidate& y) const {
    if (x.entry != y.entry) return x.entry > y.entry;
    return x.path > y.path;
  }
};

// Nodes expanded before Raycast gives up: a ray grazing a rough planet at a deep level can enter
// the bounds of very many nodes, and one query must stay bounded.
constexpr size_t kMaxExpansions = size_t{1} << 22;

}  // namespace

StatusOr<std::optional<RayHit>> Raycast(const Planet& planet, const Vec3d& origin,
                                        const Vec3d& direction, int leaf_level,
                                        double max_distance) {
  if (Status s = internal::ValidateLevel(leaf_level); !s.ok()) return s;
  if (!IsFinite(origin)) return Status::InvalidArgument("origin must be finite");
  auto scaled = internal::ScaledDirection(direction, "direction");
  if (!scaled.ok()) return scaled.status();
  if (std::isnan(max_distance) || max_distance < 0) {
    return Status::InvalidArgument("max_distance must be >= 0");
  }
  const Vec3d& d = *scaled;
  const double length = Norm(d);  // t is in units of |d|; distances are t·length
  const RayRegionTest region(origin, d, max_distance / length * (1 + 1e-12));
  std::array<double, Path::kMaxLevel + 1> spread{};
  for (int level = 0; level <= Path::kMaxLevel; ++level) {
    spread[level] = SubtreeHeightSpread(planet, level);
  }

  std::priority_queue<Candidate, std::vector<Candidate>, LaterEntry> queue;
  auto consider = [&](Candidate candidate) {
    candidate.entry = region.Entry(candidate.corners, spread[candidate.level]);
    if (candidate.entry != RayRegionTest::kNever) queue.push(std::move(candidate));
  };
  for (int face = 0; face < 4; ++face) {
    const Path path = Path().child(static_cast<Child>(face));
    consider({0, 1, path, ComputeNodeCorners(planet, path)});
  }

  std::optional<RayHit> best;
  double best_t = 0;
  NodeCorners best_corners;
  size_t expansions = 0;
  while (!queue.empty()) {
    const Candidate node = queue.top();
    queue.pop();
    if (best && node.entry > best_t) break;
    if (node.level == leaf_level) {
      const TriangleIntersection x = IntersectCorners(origin, d, node.corners);
      if (x.hit && x.t >= 0 && x.t * length <= max_distance && (!best || x.t < best_t)) {
        best = RayHit{x.point, x.t * length, Norm(x.point) - 1, {}, node.path};
        best_t = x.t;
        best_corners = node.corners;
      }
      continue;
    }
    if (++expansions > kMaxExpansions) {
      return Status::OutOfRange("the ray grazes too much terrain at this level; try a lower one");
    }
    const std::array<NodeCorners, 4> children = SubdivideCorners(planet, node.level, node.corners);
    for (int i = 0; i < 4; ++i) {
      consider({0, node.level + 1, node.path.child(static_cast<Child>(i)), children[i]});
    }
  }
  if (best) best->normal = FaceNormal(best_corners);
  return best;
}

}  // namespace planet::generator
