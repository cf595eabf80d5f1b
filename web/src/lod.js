// Level-of-detail selection: which tiles to draw and which to fetch, for one view.
//
// 1. The desired tree: starting from the root, repeatedly refine the fetched visible tile with the
//    largest need while it is above 1 and the number of drawn tiles stays within maxTiles.
//    Need = min(screen-space error / maxScreenError, projected leaf edge / minLeafPixels), both
//    projected at the bounding sphere's nearest distance: the geometric error is an upper
//    bound on what finer levels add, and with roughness > 0.5 it shrinks more slowly than the
//    leaves (README), so it alone would refine to leaves far below a pixel; the leaf-edge term
//    stops refining once the leaves are already only a few pixels across.
//    Children outside the frustum or behind the horizon are dropped.
// 2. The drawn set: descend the desired tree through tiles that are ready; a refined tile is
//    replaced by its visible children only when all of them are ready, otherwise it is drawn
//    itself (it covers them exactly: no holes while finer tiles load, and no overlap).
// 3. The wanted set: the missing children of drawn tiles that the desired tree refines (the
//    frontier, one level at a time: a tile is only useful once its parent is drawn), and the
//    root while it is missing, with their screen-space error as priority.
import { childPaths, pathLevel, ROOT } from './geometry.js';

// view: { position: [x, y, z] (camera, planet frame), screenFactor (viewport height in pixels
// / (2 tan(fov/2))), inFrustum(center, radius) -> bool, occluderRadius (radius of the sphere
// the surface never dips below: 1 + sea level, as the viewer flattens the sea) }.
export function screenSpaceError(bounds, view) {
  const [x, y, z] = view.position;
  const d = Math.hypot(x - bounds.center[0], y - bounds.center[1], z - bounds.center[2]);
  const distance = Math.max(d - bounds.radius, 1e-12);
  return (bounds.geometricError * view.screenFactor) / distance;
}

// Conservative horizon test: the tile is hidden when every point of its bounding sphere lies
// beyond the horizon of the occluding sphere, in angle seen from the planet's centre.
export function behindHorizon(bounds, view, topRadius) {
  const r0 = view.occluderRadius;
  const [x, y, z] = view.position;
  const camDistance = Math.hypot(x, y, z);
  const c = bounds.center;
  const cDistance = Math.hypot(c[0], c[1], c[2]);
  if (camDistance <= r0 || cDistance <= bounds.radius || topRadius <= r0) return false;
  const cosAngle = (x * c[0] + y * c[1] + z * c[2]) / (camDistance * cDistance);
  const angle = Math.acos(Math.max(-1, Math.min(1, cosAngle)));
  const spread = Math.asin(Math.min(1, bounds.radius / cDistance));
  const reach = Math.acos(r0 / camDistance) + Math.acos(Math.min(1, r0 / topRadius));
  return angle - spread > reach;
}

export function isVisible(bounds, view) {
  if (!view.inFrustum(bounds.center, bounds.radius)) return false;
  const top = 1 + Math.max(bounds.maxHeight, view.occluderRadius - 1);
  return !behindHorizon(bounds, view, top);
}

// How much a tile needs refining (> 1: refine), see above.
export function refinementNeed(bounds, view, { maxScreenError, minLeafPixels }) {
  const [x, y, z] = view.position;
  const d = Math.hypot(x - bounds.center[0], y - bounds.center[1], z - bounds.center[2]);
  const pixelsPerUnit = view.screenFactor / Math.max(d - bounds.radius, 1e-12);
  return pixelsPerUnit * Math.min(bounds.geometricError / maxScreenError, bounds.leafEdge / minLeafPixels);
}

// A binary max-heap of [priority, item].
class MaxHeap {
  constructor() {
    this.items = [];
  }
  get size() {
    return this.items.length;
  }
  push(priority, item) {
    const a = this.items;
    a.push([priority, item]);
    for (let i = a.length - 1; i > 0;) {
      const p = (i - 1) >> 1;
      if (a[p][0] >= a[i][0]) break;
      [a[p], a[i]] = [a[i], a[p]];
      i = p;
    }
  }
  pop() {
    const a = this.items;
    const top = a[0];
    const last = a.pop();
    if (a.length > 0) {
      a[0] = last;
      for (let i = 0; ;) {
        const l = 2 * i + 1;
        const r = l + 1;
        let m = i;
        if (l < a.length && a[l][0] > a[m][0]) m = l;
        if (r < a.length && a[r][0] > a[m][0]) m = r;
        if (m === i) break;
        [a[m], a[i]] = [a[i], a[m]];
        i = m;
      }
    }
    return top;
  }
}

// options: { bounds: { get(path) -> { center, radius, maxHeight, geometricError, leafEdge },
// leafLevel(path) }, isReady(path), maxScreenError and minLeafPixels (pixels), maxTiles,
// maxLevel (leaf level limit, 30) }.
// Returns { desired: Map(path -> { sse: need, children: [paths] | null }), draw: [paths],
// wanted: [{ path, priority }], maxDesiredLevel }.
export function selectTiles(view, options) {
  const { bounds, isReady, maxTiles, maxLevel = 30 } = options;
  const desired = new Map();
  const heap = new MaxHeap();
  const need = (path) => refinementNeed(bounds.get(path), view, options);
  const rootNeed = need(ROOT);
  desired.set(ROOT, { sse: rootNeed, children: null });
  heap.push(rootNeed, ROOT);
  let tiles = 1;
  let maxDesiredLevel = 0;
  while (heap.size > 0) {
    const [sse, path] = heap.pop();
    if (sse <= 1) break;  // every remaining tile is fine as it is
    // Only fetched tiles are refined: their children's bounds come from their vertices, and
    // tiles arrive one level at a time anyway.
    if (bounds.leafLevel(path) + 1 > maxLevel || !isReady(path)) continue;
    const children = childPaths(path).filter((child) => isVisible(bounds.get(child), view));
    if (children.length === 0 || tiles - 1 + children.length > maxTiles) continue;
    tiles += children.length - 1;
    desired.get(path).children = children;
    for (const child of children) {
      const childSse = need(child);
      desired.set(child, { sse: childSse, children: null });
      heap.push(childSse, child);
      maxDesiredLevel = Math.max(maxDesiredLevel, pathLevel(child));
    }
  }

  const draw = [];
  const wanted = [];
  if (!isReady(ROOT)) {
    wanted.push({ path: ROOT, priority: Infinity });
  } else {
    const stack = [ROOT];
    while (stack.length > 0) {
      const path = stack.pop();
      const node = desired.get(path);
      if (node.children === null) {
        draw.push(path);
        continue;
      }
      const missing = node.children.filter((child) => !isReady(child));
      if (missing.length === 0) {
        stack.push(...node.children);
      } else {
        draw.push(path);
        for (const child of missing) wanted.push({ path: child, priority: node.sse });
      }
    }
  }
  wanted.sort((a, b) => b.priority - a.priority);
  return { desired, draw, wanted, maxDesiredLevel };
}
