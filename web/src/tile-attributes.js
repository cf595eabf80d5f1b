// Per-vertex attributes the viewer adds to a tile: which vertices geomorph and which lie on the
// tile's border, from a vertex's canonical index (SPEC.md "Vertices and triangles": lattice
// vertex (r, k) at r(r + 1)/2 + k, then 3·2^d skirt vertices in border order).
//
// Geomorphing: a tile replaces its parent, whose leaves are one level coarser. The vertices the
// parent does not have are those of the finest lattice spacing (r or k odd); only they morph,
// from their morph height (the mean of their edge, i.e. where the parent's surface has them) to
// their height. Coarser vertices are where the parent has them already and stay put.

// The lattice point (r, k) of skirt vertex j (border order: right edge a→b, bottom b→c, left c→a).
function skirtLatticePoint(n, j) {
  if (j < n) return [j, j];
  if (j < 2 * n) return [n, n - (j - n)];
  return [n - (j - 2 * n), 0];
}

function latticePoint(n, index) {
  const count = ((n + 1) * (n + 2)) / 2;
  if (index >= count) return skirtLatticePoint(n, index - count);
  const r = Math.floor((Math.sqrt(8 * index + 1) - 1) / 2);
  return [r, index - (r * (r + 1)) / 2];
}

// For a non-root tile at depth d: { morphs(index) -> bool, onBorder(index) -> bool }.
export function latticeClassifier(depth) {
  const n = 2 ** depth;
  return {
    morphs(index) {
      if (depth === 0) return false;
      const [r, k] = latticePoint(n, index);
      return r % 2 === 1 || k % 2 === 1;
    },
    onBorder(index) {
      const [r, k] = latticePoint(n, index);
      return k === 0 || k === r || r === n;
    },
  };
}

// The morph offset (morph − height where the vertex morphs, else 0) and the border flag of
// every vertex. canonical(i) maps a decoded vertex to its canonical index (Draco reorders).
// The root tile (the whole planet) is the first tile: nothing to morph from, no border.
export function tileExtras({ isRoot, depth, count, height, morphHeight, canonical = (i) => i }) {
  const morphDelta = new Float32Array(count);
  const border = new Float32Array(count);
  if (isRoot) return { morphDelta, border };
  const lattice = latticeClassifier(depth);
  for (let i = 0; i < count; i++) {
    const c = canonical(i);
    if (lattice.morphs(c)) morphDelta[i] = morphHeight[i] - height[i];
    if (lattice.onBorder(c)) border[i] = 1;
  }
  return { morphDelta, border };
}
