// Bounds and geometric error of any tile, fetched or not. A fetched tile's facts (its bounding
// sphere, height range and geometric error, from the server) are exact. A tile whose parent is
// fetched gets its bounds from the parent's vertices (derived() below). For other tiles (only
// the faces under the root, as the LOD refines fetched tiles only) the height range is its nearest fetched ancestor's, widened by the largest displacement
// the levels in between can add (each new vertex is the mean of two known ones plus at most
// Δh(k)/2), and the sphere is that shell over the node's undisplaced spherical triangle
// (geometry.js estimateSphere). The geometric error is a function of the leaf level only; we use
// the server's own formula (geometry.js leafGeometricError), so estimate and fact agree.
import { deltaHeight, estimateSphere, leafGeometricError, parentPath, pathLevel, ROOT } from './geometry.js';

// The planet's height range is measured at leaf level 9 (SPEC.md "Tile facts"); deeper vertices
// may exceed it by the displacement left below that level.
const MEASURED_LEVEL = 9;

// The angular edge of a leaf at a level: the tetrahedron's edge angle halved per level below
// the faces (the subdivision's edges vary about this by a factor of ~2).
export const leafEdge = (leafLevel) => 1.9106332362490186 * 2 ** -(leafLevel - 1);

export class TileBounds {
  // planet: { roughness, variance, min_height, max_height, sea_level }; depth: the tile depth.
  constructor(planet, depth) {
    this.planet = planet;
    this.depth = depth;
    this.facts = new Map();
    this.lattices = new Map();
    this.memo = new Map();
    let slack = 0;
    for (let k = MEASURED_LEVEL; k < 30; k++) slack += deltaHeight(planet, k) * 0.5;
    this.planetRange = [planet.min_height - slack, planet.max_height + slack];
  }

  leafLevel(path) {
    return pathLevel(path) + this.depth;
  }

  // facts: { center: [x, y, z], radius, minHeight, maxHeight, geometricError }; lattice (for
  // tiles other than the root): { origin, position (f32, relative to origin), height (f32,
  // relative to heightOffset), heightOffset }, the tile's lattice vertices in canonical order,
  // from which the bounds of its children follow before they are fetched.
  addFacts(path, facts, lattice = null) {
    this.facts.set(path, facts);
    if (lattice && path !== ROOT) this.lattices.set(path, lattice);
    this.memo.clear();
  }

  // Frees a tile's lattice (its facts stay: they are small and exact).
  forgetLattice(path) {
    if (this.lattices.delete(path)) this.memo.clear();
  }

  // The bounds of an unfetched child from its parent's vertices: the sphere around the parent's
  // lattice points inside the child, widened by the parent's geometric error (the surface lies
  // within it, radially, of the parent's leaves). Displaced directions drift from the plain
  // subdivision by about a node's size at depth, so the vertices are the only good estimate.
  derived(path) {
    const parent = parentPath(path);
    const lattice = this.lattices.get(parent);
    if (!lattice) return null;
    const n = 2 ** this.depth;
    const m = n / 2;
    // The child's corners in the parent's lattice coordinates (r, k): a = (0, 0), b = (n, n),
    // c = (n, 0); children as in generation.md §3.
    const mid = { ab: [m, m], bc: [n, m], ca: [m, 0], a: [0, 0], b: [n, n], c: [n, 0] };
    const corners = { L: ['ca', 'bc', 'c'], T: ['a', 'ab', 'ca'], C: ['bc', 'ca', 'ab'], R: ['ab', 'b', 'bc'] }[path.at(-1)]
      .map((name) => mid[name]);
    const [a, b, c] = corners;
    const { origin, position, height, heightOffset } = lattice;
    const points = [];
    let lo = Infinity;
    let hi = -Infinity;
    for (let rho = 0; rho <= m; rho++) {
      for (let kappa = 0; kappa <= rho; kappa++) {
        // ((m − ρ) a + (ρ − κ) c + κ b) / m, exact integers.
        const r = ((m - rho) * a[0] + (rho - kappa) * c[0] + kappa * b[0]) / m;
        const k = ((m - rho) * a[1] + (rho - kappa) * c[1] + kappa * b[1]) / m;
        const i = (r * (r + 1)) / 2 + k;
        points.push(position[3 * i], position[3 * i + 1], position[3 * i + 2]);
        lo = Math.min(lo, height[i]);
        hi = Math.max(hi, height[i]);
      }
    }
    let cx = 0;
    let cy = 0;
    let cz = 0;
    const count = points.length / 3;
    for (let i = 0; i < points.length; i += 3) {
      cx += points[i];
      cy += points[i + 1];
      cz += points[i + 2];
    }
    cx /= count;
    cy /= count;
    cz /= count;
    let radius = 0;
    for (let i = 0; i < points.length; i += 3) {
      radius = Math.max(radius, Math.hypot(points[i] - cx, points[i + 1] - cy, points[i + 2] - cz));
    }
    const e = this.facts.get(parent).geometricError;
    return {
      center: [origin[0] + cx, origin[1] + cy, origin[2] + cz],
      radius: radius + 2 * e,
      minHeight: heightOffset + lo - e,
      maxHeight: heightOffset + hi + e,
    };
  }

  hasFacts(path) {
    return this.facts.has(path);
  }

  heightRange(path) {
    const known = this.facts.get(path);
    if (known) return [known.minHeight, known.maxHeight];
    if (path === ROOT) return this.planetRange;
    const parent = parentPath(path);
    const [lo, hi] = this.heightRange(parent);
    const widen = deltaHeight(this.planet, this.leafLevel(parent)) * 0.5;
    return [Math.max(lo - widen, this.planetRange[0]), Math.min(hi + widen, this.planetRange[1])];
  }

  // { center, radius, minHeight, maxHeight, geometricError, exact }.
  get(path) {
    let bounds = this.memo.get(path);
    if (bounds) return bounds;
    const known = this.facts.get(path);
    if (known) {
      bounds = { ...known, exact: true };
    } else {
      const geometricError = leafGeometricError(this.planet, this.leafLevel(path));
      const derived = path === ROOT ? null : this.derived(path);
      if (derived) {
        bounds = { ...derived, geometricError, exact: false };
      } else {
        const [minHeight, maxHeight] = this.heightRange(path);
        const { center, radius } = estimateSphere(path, minHeight, maxHeight);
        bounds = { center, radius, minHeight, maxHeight, geometricError, exact: false };
      }
    }
    bounds.leafEdge = leafEdge(this.leafLevel(path));
    this.memo.set(path, bounds);
    return bounds;
  }
}
