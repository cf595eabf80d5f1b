// The planet's quad-tree geometry on the unit sphere (docs/generation.md §2, §3): the tetrahedron,
// its net as the root, node corners by midpoint subdivision, and point location. The viewer uses
// it to estimate the bounds of tiles it has not fetched yet and to name the tile under the cursor;
// the displaced surface is within the planet's height range of these undisplaced directions.

export const ROOT = 'root';

const S = Math.sqrt;
// Vertices a, b, c, d (generation.md §2).
export const TETRAHEDRON = [
  [0, 0, 1],
  [0, (2 * S(2)) / 3, -1 / 3],
  [S(6) / 3, -S(2) / 3, -1 / 3],
  [-S(6) / 3, -S(2) / 3, -1 / 3],
];
const [A, B, C, D] = TETRAHEDRON;
// The root's children, the faces, with corners (a, b, c) counter-clockwise seen from outside.
const FACES = { L: [C, B, A], T: [A, D, C], C: [B, C, D], R: [D, A, B] };
export const LETTERS = ['L', 'T', 'C', 'R'];

export const pathLevel = (path) => (path === ROOT ? 0 : path.length);

export function childPaths(path) {
  return path === ROOT ? LETTERS.slice() : LETTERS.map((letter) => path + letter);
}

export function parentPath(path) {
  if (path === ROOT) return null;
  return path.length === 1 ? ROOT : path.slice(0, -1);
}

function midpoint(p, q) {
  const x = p[0] + q[0];
  const y = p[1] + q[1];
  const z = p[2] + q[2];
  const n = Math.hypot(x, y, z);
  return [x / n, y / n, z / n];
}

// Children of a node with corners (a, b, c) (paper Algorithm 3).
function childCorners([a, b, c], letter) {
  const ab = midpoint(a, b);
  const bc = midpoint(b, c);
  const ca = midpoint(c, a);
  switch (letter) {
    case 'L': return [ca, bc, c];
    case 'T': return [a, ab, ca];
    case 'C': return [bc, ca, ab];
    default: return [ab, b, bc];
  }
}

// Corners are memoised: the LOD traversal asks for the same few hundred nodes every frame. The
// memo is dropped when it grows large (a long flight visits many nodes once).
const cornerMemo = new Map();
const MEMO_LIMIT = 200000;

// The unit-sphere corners (a, b, c) of a node at level >= 1. The root has no triangle of its own.
export function nodeCorners(path) {
  if (path === ROOT) throw new Error('the root has no corners of its own');
  let corners = cornerMemo.get(path);
  if (corners) return corners;
  corners = path.length === 1 ? FACES[path] : childCorners(nodeCorners(path.slice(0, -1)), path.at(-1));
  if (cornerMemo.size > MEMO_LIMIT) cornerMemo.clear();
  cornerMemo.set(path, corners);
  return corners;
}

const cross = (p, q) => [p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]];
const dot = (p, q) => p[0] * q[0] + p[1] * q[1] + p[2] * q[2];

// How far inside the spherical triangle (a, b, c) the direction u is: the smallest signed
// distance to its three great-circle edges (positive inside; corners wind counter-clockwise).
function insideness(u, [a, b, c]) {
  let m = Infinity;
  for (const [p, q] of [[a, b], [b, c], [c, a]]) {
    const n = cross(p, q);
    m = Math.min(m, dot(u, n) / Math.hypot(n[0], n[1], n[2]));
  }
  return m;
}

// The child of `path` that contains direction u (the most inside one, so that points on an
// edge still get an answer).
export function childContaining(path, u) {
  let best = null;
  let bestValue = -Infinity;
  for (const child of childPaths(path)) {
    const value = insideness(u, nodeCorners(child));
    if (value > bestValue) {
      bestValue = value;
      best = child;
    }
  }
  return best;
}

// Descends from the root towards direction u while `descend(path)` says so; returns the last
// path reached (at most maxLevel letters).
export function locate(u, descend, maxLevel = 30) {
  let path = ROOT;
  while (pathLevel(path) < maxLevel && descend(path)) path = childContaining(path, u);
  return path;
}

// The displacement range Δh(k) = V·R^k of generation.md §5.
export const deltaHeight = (planet, k) => planet.variance * planet.roughness ** k;

// The server's geometric error of a leaf level (proto/src/tile.cc LeafGeometricError), the same
// formula, so that estimates of unfetched tiles equal the facts they will arrive with.
export function leafGeometricError(planet, leafLevel) {
  let series = 0;
  let total = 0;
  for (let k = 1; k < 30; k++) {
    total += deltaHeight(planet, k) * 0.5;
    if (k >= leafLevel) series += deltaHeight(planet, k) * 0.5;
  }
  const theta = 2 * 1.9106332362490186 * 2 ** -(leafLevel - 1);
  const bulge = (1 + total) * Math.min(1, (theta * theta) / 8);
  return (series + bulge) * (1 + 1e-9);
}

// A bounding sphere of the part of the shell 1 + minHeight <= r <= 1 + maxHeight above a node's
// spherical triangle: the corners at both radii, plus a margin for the bulge of the sphere
// between them and for displaced directions (within a few per cent of the node's size).
export function estimateSphere(path, minHeight, maxHeight) {
  const r0 = 1 + minHeight;
  const r1 = 1 + maxHeight;
  if (path === ROOT) return { center: [0, 0, 0], radius: r1 };
  const corners = nodeCorners(path);
  const dir = midpoint(midpoint(corners[0], corners[1]), corners[2]);
  const mid = (r0 + r1) / 2;
  const center = [dir[0] * mid, dir[1] * mid, dir[2] * mid];
  let radius = 0;
  for (const p of corners) {
    for (const r of [r0, r1]) {
      radius = Math.max(radius, Math.hypot(p[0] * r - center[0], p[1] * r - center[1], p[2] * r - center[2]));
    }
  }
  // The cap between the corners bulges out by at most r1 (1 - cos θ) over the centre direction.
  const cosTheta = Math.min(...corners.map((p) => dot(p, dir)));
  radius = Math.max(radius, r1 - mid + r1 * (1 - cosTheta));
  return { center, radius: radius * 1.1 };
}
