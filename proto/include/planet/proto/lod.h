// Level-of-detail selection: which tiles (nodes drawn as subtrees of a fixed depth) a camera
// needs, as a restricted quad-tree cut of the planet. Shared by the C++ client (client/) and the
// server's `camera` stream mode (proto/STREAM.md §1); standard library, generator and proto only.
//
// The cut
// -------
// A cut is a set of nodes that covers the sphere exactly once: every point of the planet lies in
// exactly one node of the cut. It always starts from the four faces (level 1; the root, a single
// node without neighbours, is never part of a cut). A cut is *restricted* when any two nodes that
// share an edge (or part of one) differ by at most one level, so that a tile's border meets at
// most a two-to-one T-junction, which the tiles' skirts (proto/SPEC.md "Skirts") hide.
//
// Screen-space error
// ------------------
// Drawing node P as a tile of depth D draws its leaves at level(P) + D; they differ from the
// limit surface by at most proto::LeafGeometricError(planet, level(P) + D) — the tile's own
// `geometric_error` fact, which is what the tile actually shows. (ComputeNodeBounds' error is the
// error of drawing P as its single flat triangle, i.e. depth 0; it would over-refine by D levels.)
// Projected at the distance from the camera to P's analytic bounding sphere (ComputeNodeBounds):
//
//     sse = error * viewport_height_px / (2 tan(fov_y / 2) * max(distance, 1e-12))
//
// Refinement and its budget
// -------------------------
// Nodes are refined largest screen-space error first while it exceeds max_screen_error_px. With
// the paper's roughness 0.65 the displacement shrinks more slowly than the triangles halve
// (README "findings"), so near the ground the error alone asks for tens of thousands of tiles; a
// node budget (max_nodes) stops the refinement where it would exceed it, spending the budget where
// the error is largest. Nodes behind the horizon or outside the view cone are not refined at all.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "planet/generator/path.h"
#include "planet/generator/planet.h"

namespace planet::proto {

struct Camera {
  std::array<double, 3> position{0, 0, 3};  // planet frame, planet radius 1
  // View direction (any length). All zero: no view-cone culling (every direction is in view).
  std::array<double, 3> forward{0, 0, 0};
  double fov_y_radians = 1.0471975511965976;  // 60°
  double viewport_height_px = 720;
  double aspect = 16.0 / 9.0;  // width / height: widens the view cone to the viewport's diagonal
};

struct LodOptions {
  int tile_depth = 5;              // D: each node is drawn as its subtree of depth D
  double max_screen_error_px = 2;  // refine while the screen-space error exceeds this
  int max_level = 22;              // deepest node level selected (level + tile_depth <= 30)
  size_t max_nodes = 1024;         // refinement budget; restriction may add a few more
  // Radius of the sphere that hides what lies behind the horizon. 0: the planet's analytic
  // minimum radius (the root's ComputeNodeBounds min_radius), always safe; a client that knows
  // the measured height range may pass 1 + min_height minus the displacement below level 9.
  double occluder_radius = 0;
};

struct SelectedNode {
  generator::Path path;
  double sse = 0;       // screen-space error in pixels: the node's priority (higher first)
  bool visible = true;  // false: behind the horizon or out of the view cone (kept coarse)
};

// The screen-space error of drawing `path` as a tile of depth options.tile_depth, and whether its
// bounding sphere can be seen at all. Precondition: !path.is_root().
SelectedNode EvaluateNode(const generator::Planet& planet, const Camera& camera,
                          const LodOptions& options, generator::Path path);

// The restricted cut for a camera: a complete, non-overlapping cover of the sphere, refined from
// the four faces by screen-space error (within the budget), then split where needed so that
// neighbours differ by at most one level (the paper's neighbour paths, Path::neighbour). Nodes
// are listed in path order. Preconditions: 0 <= tile_depth <= 8, 1 <= max_level,
// max_level + tile_depth <= 30, fov and viewport positive.
std::vector<SelectedNode> SelectCut(const generator::Planet& planet, const Camera& camera,
                                    const LodOptions& options);

// Splits the coarser side of every edge whose two sides differ by two levels or more until none
// do (restriction by refinement). `nodes` must be a complete non-overlapping cover without the
// root; new nodes are evaluated with EvaluateNode. Returns the restricted cut in path order.
std::vector<SelectedNode> RestrictBySplitting(const generator::Planet& planet, const Camera& camera,
                                              const LodOptions& options,
                                              std::vector<SelectedNode> nodes);

struct CutCheck {
  bool complete = false;         // the nodes' areas add up to the whole sphere
  bool non_overlapping = false;  // no node twice, none inside another
  bool restricted = false;       // every shared edge joins levels equal or one apart
  std::string problem;           // the first problem found, for messages; empty when all hold
  bool crack_free() const { return complete && non_overlapping && restricted; }
};

// Checks a cut: complete cover, no overlaps, and every edge shared by two nodes of the same level
// or of levels one apart (crack-free with skirts). O(n level) with a hash set.
CutCheck CheckCut(const std::vector<generator::Path>& cut);
CutCheck CheckCut(const std::vector<SelectedNode>& cut);

}  // namespace planet::proto
