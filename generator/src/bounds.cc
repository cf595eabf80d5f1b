// Analytic subtree bounds from a node's corners. The derivations are in the comments next to each
// quantity; every one is an upper bound of an exact quantity, then padded for rounding.
#include "planet/generator/bounds.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "planet/generator/vertex.h"

namespace planet::generator {
namespace {

using Vec3 = std::array<double, 3>;

Vec3 Sub(const Vec3& p, const Vec3& q) { return {p[0] - q[0], p[1] - q[1], p[2] - q[2]}; }
double Dot(const Vec3& p, const Vec3& q) { return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]; }
double Norm(const Vec3& p) { return std::sqrt(Dot(p, p)); }
Vec3 Cross(const Vec3& p, const Vec3& q) {
  return {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]};
}
Vec3 Scaled(const Vec3& p, double s) { return {p[0] * s, p[1] * s, p[2] * s}; }
Vec3 Position(const Vertex& v) { return {v.x, v.y, v.z}; }
Vec3 Along(const Vec3& p, const Vec3& d, double s) {
  return {p[0] + d[0] * s, p[1] + d[1] * s, p[2] + d[2] * s};
}

// The distance from p to triangle abc, by the Voronoi regions of the closest point (Ericson,
// Real-Time Collision Detection, §5.1.5).
double DistanceToTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = Sub(b, a), ac = Sub(c, a), ap = Sub(p, a);
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return Norm(ap);
  const Vec3 bp = Sub(p, b);
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return Norm(bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return Norm(Sub(p, Along(a, ab, d1 / (d1 - d3))));
  const Vec3 cp = Sub(p, c);
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return Norm(cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return Norm(Sub(p, Along(a, ac, d2 / (d2 - d6))));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    return Norm(Sub(p, Along(b, Sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)))));
  }
  const double denom = 1 / (va + vb + vc);
  return Norm(Sub(ap, Along(Scaled(ab, vb * denom), ac, vc * denom)));
}

// Rounding allowance. The generator errs by a few ulps per level (heights and radii of order one,
// at most 30 levels, directions drifting off their exact rays by as much), about 1e-14 in all;
// 1e-12 relative covers it with a wide margin and is still negligible next to the bounds.
constexpr double kRelativePad = 1e-12;

// Σ_{k=first}^{kMaxLevel-1} Δh(k)/2: the most the subdivisions below a node can move a height.
// Added largest term first; the rounding error is far below kRelativePad.
double RemainingDisplacement(const Planet& planet, int first) {
  double sum = 0;
  for (int k = first; k < Path::kMaxLevel; ++k) sum += planet.delta_height(k) * 0.5;
  return sum;
}

// The farthest point from centre t·n̂ of {r·û : r ∈ {r_lo, r_hi}, n̂·û = cos θ}, with
// eps = 1 - cos θ: |r·û - t·n̂|² = (r - t)² + 2 r t (1 - cos θ), written so that nothing cancels.
double FarthestCapDistance(double t, double r_lo, double r_hi, double eps) {
  auto distance = [&](double r) { return std::sqrt((r - t) * (r - t) + 2 * r * t * eps); };
  return std::max(distance(r_lo), distance(r_hi));
}

}  // namespace

double SubtreeHeightSpread(const Planet& planet, int level) {
  return RemainingDisplacement(planet, std::max(level, 1));
}

NodeBounds ComputeNodeBounds(const Planet& planet, Path path) {
  const NodeCorners corners = ComputeNodeCorners(planet, path);
  // Heights. The root's own subdivision does not displace (b, c, d are the tetrahedron's), so its
  // series starts at level 1; for every other node at its own level.
  const double spread = SubtreeHeightSpread(planet, path.level());
  double h_lo = corners.vertex[0].height, h_hi = h_lo;
  for (const Vertex& v : corners.vertex) {
    h_lo = std::min(h_lo, v.height);
    h_hi = std::max(h_hi, v.height);
  }
  // The signed radius 1 + h of every vertex below lies in [lo, hi] (induction over the levels: a
  // new vertex is within Δh(k)/2 of the mean of two heights already in the widened range).
  const double lo = 1 + h_lo - spread;
  const double hi = 1 + h_hi + spread;
  const double pad = kRelativePad * std::max({1.0, std::abs(lo), std::abs(hi)});

  NodeBounds bounds;
  // The corners' largest distance from the origin, which bounds every point of the flat triangle.
  double corner_reach = 0;
  for (const Vertex& v : corners.vertex) corner_reach = std::max(corner_reach, Norm(Position(v)));

  if (lo <= pad || path.is_root()) {
    // A vertex's distance from the centre is |1 + h| whatever its direction. With R near 1 the
    // series can exceed 1, radii may turn negative and the direction argument below fails, so
    // only a sphere about the origin is safe. The root always lands here: its "triangle" is the
    // single point a, so a vertex is at most max_radius + |a| from it (the antipode of a, the
    // centre of face C, nearly attains this).
    bounds.min_radius = lo > pad ? lo - pad : (hi < -pad ? -hi - pad : 0.0);
    bounds.max_radius = std::max(std::abs(lo), std::abs(hi)) + pad;
    bounds.center = {0, 0, 0};
    bounds.radius = bounds.max_radius;
    bounds.geometric_error = bounds.max_radius + corner_reach + pad;
    return bounds;
  }
  bounds.min_radius = lo - pad;
  bounds.max_radius = hi + pad;
  const double r_lo = bounds.min_radius, r_hi = bounds.max_radius;

  // Directions. With every radius positive, each position is a positive multiple of its direction,
  // so a new vertex's direction (p + q)/|p + q| is a positive combination of the corners'
  // directions u_a, u_b, u_c: every vertex below is r·û with r ∈ [r_lo, r_hi] and û in their
  // spherical triangle.
  const Vec3 a = Position(corners.vertex[0]);
  const Vec3 b = Position(corners.vertex[1]);
  const Vec3 c = Position(corners.vertex[2]);
  const std::array<Vec3, 3> u = {Scaled(a, 1 / Norm(a)), Scaled(b, 1 / Norm(b)),
                                 Scaled(c, 1 / Norm(c))};

  // Sphere. A cap {û : n̂·û >= cos θ} that holds u_a, u_b, u_c holds their spherical triangle when
  // cos θ >= 0: for û = Σλ_i u_i/|Σλ_i u_i| (λ_i >= 0), n̂·û >= cos θ Σλ_i / |Σλ_i u_i| >= cos θ
  // as |Σλ_i u_i| <= Σλ_i. Seen from a centre t·n̂ (t >= 0) the farthest point of
  // {r·û : r ∈ [r_lo, r_hi], û in the cap} has n̂·û = cos θ (the distance grows as n̂·û falls) and
  // r at an end of the interval (the squared distance is convex in r). Minimising over t gives
  // t = (r_lo + r_hi) / (2 cos θ), where both ends are equally far, unless r_hi cos θ, the foot
  // of the rim at r_hi, comes first, i.e. if r_hi - r_lo <= 2 r_hi sin²θ. Any unit n̂ and t >= 0
  // give a valid sphere; the choices below only make it tight.
  //
  // The smallest such cap is centred on the circumcentre, the normal of the plane through u_a,
  // u_b, u_c; but for a tiny node that normal is ill-conditioned (ulp-sized radial errors tilt the
  // plane), so the centroid direction, always accurate, is the fallback: take the smaller cap.
  // 1 - cos θ comes from the chord |u_i - n̂| = 2 sin(θ_i / 2), with no cancellation.
  auto cap_chord = [&](const Vec3& axis) {
    double chord = 0;
    for (const Vec3& ui : u) chord = std::max(chord, Norm(Sub(ui, axis)));
    return chord;
  };
  Vec3 centroid = {u[0][0] + u[1][0] + u[2][0], u[0][1] + u[1][1] + u[2][1],
                   u[0][2] + u[1][2] + u[2][2]};
  Vec3 n = Scaled(centroid, 1 / Norm(centroid));
  double chord = cap_chord(n);
  Vec3 circumcentre = Cross(Sub(u[1], u[0]), Sub(u[2], u[0]));
  circumcentre = Scaled(circumcentre, 1 / Norm(circumcentre));
  if (Dot(circumcentre, n) < 0) circumcentre = Scaled(circumcentre, -1.0);
  if (const double c_chord = cap_chord(circumcentre); c_chord < chord) {
    n = circumcentre;
    chord = c_chord;
  }
  const double eps = chord * chord * 0.5;
  const double cos_theta = 1 - eps;
  const double sin2_theta = eps * (2 - eps);
  const double t =
      r_hi - r_lo <= 2 * r_hi * sin2_theta ? r_hi * cos_theta : (r_lo + r_hi) / (2 * cos_theta);
  double sphere_radius = FarthestCapDistance(t, r_lo, r_hi, eps) + pad;
  Vec3 center = Scaled(n, t);
  if (!(cos_theta > 0) || !(sphere_radius < r_hi)) {
    // The origin sphere if it is no larger, or if the cap reaches past 90° (which no face, with
    // cos θ = 1/3, or descendant does).
    center = {0, 0, 0};
    sphere_radius = r_hi;
  }
  bounds.center = center;
  bounds.radius = sphere_radius;

  // Geometric error, the better of two bounds. Both use that û is a positive combination of the
  // corners A = |A| u_a, ... too.
  //
  // Radial: the ray through û meets the flat triangle at a point P, so dist(r·û, triangle) <=
  // |r - |P||, with ρ_lo <= |P| <= corner_reach: at most max(r_hi - ρ_lo, corner_reach - r_lo).
  // |P| >= m·P >= min over the corners of m·A for any unit m; m = n̂ loses only the sagitta and m
  // = the plane's normal is exact for a face; take the larger.
  //
  // Frustum: r·û = s·x with x the ray's point in the flat triangle of u_a, u_b, u_c, where
  // cos θ <= n̂·x <= |x| <= 1, so s = r / |x| ∈ [r_lo, r_hi / cos θ]: every vertex lies in the
  // convex hull of r_lo·u_i and (r_hi / cos θ)·u_i. The distance to a triangle is convex, so its
  // maximum over that hull is at one of the six points. Much the tighter where the terrain is
  // steep (rough planets' deep triangles stand nearly on edge and radial offsets run along them).
  const Vec3 normal = Cross(Sub(b, a), Sub(c, a));
  const double normal_length = Norm(normal);
  double rho_lo = std::min({Dot(n, a), Dot(n, b), Dot(n, c)});
  if (normal_length > 0) {
    rho_lo = std::max(rho_lo,
                      std::min({Dot(normal, a), Dot(normal, b), Dot(normal, c)}) / normal_length);
  }
  double error = r_hi + corner_reach;  // from the origin: always true
  if (rho_lo > 0) error = std::min(error, std::max(r_hi - rho_lo, corner_reach - r_lo));
  if (cos_theta > 0) {
    double frustum = 0;
    for (const Vec3& ui : u) {
      frustum = std::max({frustum, DistanceToTriangle(Scaled(ui, r_lo), a, b, c),
                          DistanceToTriangle(Scaled(ui, r_hi / cos_theta), a, b, c)});
    }
    error = std::min(error, frustum);
  }
  bounds.geometric_error = error + pad;
  return bounds;
}

}  // namespace planet::generator
