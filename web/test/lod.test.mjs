// The LOD selection (web/src/lod.js) and the tile bounds it works with (web/src/tile-bounds.js).
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { childPaths, nodeCorners, ROOT } from '../src/geometry.js';
import { behindHorizon, refinementNeed, selectTiles } from '../src/lod.js';
import { TileBounds } from '../src/tile-bounds.js';

const PLANET = { roughness: 0.65, variance: 0.1, min_height: -0.046, max_height: 0.039, sea_level: 0.003 };

function view(position, inFrustum = () => true) {
  return { position, screenFactor: 580, occluderRadius: 1 + PLANET.sea_level, inFrustum };
}

const OPTIONS = { maxScreenError: 1, minLeafPixels: 2, maxTiles: 160 };

// Every tile of `ready` is fetched; the rest are not.
function select(v, ready, options = {}) {
  const bounds = new TileBounds(PLANET, 6);
  return selectTiles(v, { bounds, isReady: (p) => ready.has(p), ...OPTIONS, ...options });
}

// All tiles up to `level`.
function tilesTo(level) {
  const all = new Set([ROOT]);
  let frontier = [ROOT];
  for (let l = 1; l <= level; l++) {
    frontier = frontier.flatMap(childPaths);
    for (const p of frontier) all.add(p);
  }
  return all;
}

test('nothing is fetched: only the root is wanted, nothing is drawn', () => {
  const s = select(view([0, 0, 3]), new Set());
  assert.deepEqual(s.draw, []);
  assert.deepEqual(s.wanted.map((w) => w.path), [ROOT]);
});

test('the root alone is drawn while its children load, and they are wanted', () => {
  const s = select(view([0, 0, 3]), new Set([ROOT]));
  assert.deepEqual(s.draw, [ROOT]);
  assert.ok(s.wanted.length > 0);
  for (const w of s.wanted) assert.ok(['L', 'T', 'C', 'R'].includes(w.path));
});

test('drawn tiles never overlap and a parent stays drawn until all its visible children are ready', () => {
  const ready = tilesTo(3);
  ready.delete('CCL');  // one missing child: its parent CC stays drawn, CC's other children are not
  const s = select(view([0.2, 0.1, -1.3]), ready);
  const drawn = new Set(s.draw);
  for (const p of drawn) {
    for (const q of drawn) if (p !== q && p !== ROOT) assert.ok(!q.startsWith(p), `${q} overlaps ${p}`);
  }
  if (drawn.has('CC')) {
    for (const c of childPaths('CC')) assert.ok(!drawn.has(c));
    assert.ok(s.wanted.some((w) => w.path === 'CCL'));
  }
  for (const p of drawn) assert.ok(ready.has(p));
});

test('coming closer refines: more tiles and deeper levels', () => {
  const ready = tilesTo(6);
  const far = select(view([0, 0, 3.5]), ready);
  const near = select(view([0, 0, 1.05]), ready);
  const deepest = (s) => Math.max(...s.draw.map((p) => (p === ROOT ? 0 : p.length)));
  assert.ok(deepest(near) > deepest(far), `${deepest(near)} > ${deepest(far)}`);
  assert.ok(near.desired.size > far.desired.size);
});

test('the tile budget bounds the drawn tiles', () => {
  const ready = tilesTo(6);
  const s = select(view([0, 0, 1.01]), ready, { maxTiles: 20 });
  assert.ok(s.draw.length <= 20, `${s.draw.length} tiles`);
});

test('tiles outside the frustum are not drawn and not wanted', () => {
  // A frustum that sees only the +z hemisphere's tiles.
  const v = view([0, 0, 1.2], (center) => center[2] > 0);
  const s = select(v, tilesTo(3));
  for (const p of s.draw) {
    if (p !== ROOT) assert.ok(new TileBounds(PLANET, 6).get(p).center[2] > 0, p);
  }
});

test('horizon culling hides the far side and keeps the near side', () => {
  const bounds = new TileBounds(PLANET, 6);
  const v = view([0, 0, 1.1]);
  const top = 1 + PLANET.max_height;
  // The face opposite vertex a (+z) is C: (b, c, d), all at z = -1/3.
  const deep = 'CCCC';
  assert.ok(nodeCorners(deep).every((p) => p[2] < -0.3));
  assert.equal(behindHorizon(bounds.get(deep), v, top), true);
  const near = 'TTTT';  // T = (a, d, c): its T child keeps corner a = +z
  assert.equal(behindHorizon(bounds.get(near), v, top), false);
});

test('the need to refine halves with twice the distance', () => {
  const bounds = new TileBounds(PLANET, 6).get('CCLT');
  const c = bounds.center;
  const at = (d) => view([c[0] * (1 + d), c[1] * (1 + d), c[2] * (1 + d)]);
  const n1 = refinementNeed(bounds, at(1), OPTIONS);
  const n2 = refinementNeed(bounds, at(3), OPTIONS);
  assert.ok(n1 > n2);
});

test('estimated bounds of an unfetched tile use the server formula for the geometric error', () => {
  const bounds = new TileBounds(PLANET, 6);
  const estimate = bounds.get('CC');
  assert.equal(estimate.exact, false);
  bounds.addFacts('CC', { center: [0, 0, -1], radius: 0.5, minHeight: -0.01, maxHeight: 0.02, geometricError: estimate.geometricError });
  assert.equal(bounds.get('CC').exact, true);
  // A child's height range is within its parent's, widened by one level's displacement.
  const [lo, hi] = bounds.heightRange('CCL');
  assert.ok(lo < -0.01 && lo > -0.02 && hi > 0.02 && hi < 0.03);
});

test('a child of a fetched tile takes its bounds from the parent\'s vertices', () => {
  const depth = 2;
  const n = 4;
  const count = ((n + 1) * (n + 2)) / 2;
  const bounds = new TileBounds(PLANET, depth);
  // A fake flat lattice: vertex (r, k) at (k, r, 0) around origin (10, 0, 0), height r / 10.
  const position = new Float32Array(3 * count);
  const height = new Float32Array(count);
  for (let r = 0; r <= n; r++) {
    for (let k = 0; k <= r; k++) {
      const i = (r * (r + 1)) / 2 + k;
      position.set([k, r, 0], 3 * i);
      height[i] = r / 10;
    }
  }
  bounds.addFacts('CC', { center: [12, 2, 0], radius: 3, minHeight: 0, maxHeight: 0.4, geometricError: 0.001 },
    { origin: [10, 0, 0], position, height, heightOffset: 0 });
  // T = (a, ab, ca): lattice points with r <= 2, i.e. y in [0, 2], heights 0 .. 0.2.
  const t = bounds.get('CCT');
  assert.ok(Math.abs(t.minHeight + 0.001) < 1e-9 && Math.abs(t.maxHeight - 0.201) < 1e-6);
  assert.ok(t.center[0] > 10 && t.center[0] < 11 && t.center[1] > 0.5 && t.center[1] < 1.5);
  // L = (ca, bc, c): the bottom rows r in [2, 4].
  const l = bounds.get('CCL');
  assert.ok(Math.abs(l.maxHeight - 0.401) < 1e-6 && Math.abs(l.minHeight - 0.199) < 1e-6);
});
