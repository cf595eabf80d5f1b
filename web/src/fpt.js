// Reference decoder of the fpt tile format, versions 1 and 2 (proto/spec/fpt.md; version 2 adds
// the fine-scale schedule's detail level and roughness to the header). It depends only on the
// generator's lattice layout (generator/subtree.js).
//
// It reproduces the C++ decoder (proto/src/fpt.cc) bit for bit: JavaScript numbers are binary64,
// Math.sqrt and the basic operations are correctly rounded, and every floating-point expression
// below is written in the order the spec gives. Integers (quantised heights, range coder state)
// stay below 2^53 and are therefore exact.
//
//   import { decodeFpt } from './fpt.js';
//   const tile = decodeFpt(bytes);  // ArrayBuffer, Uint8Array (or Node Buffer), or a DataView
//
// Bad bytes throw an FptError with a message that never repeats the input.

import { latticeIndex, latticeTriangles as generatorLatticeTriangles } from './generator/subtree.js';

export const FPT_FORMAT_VERSION = 1;
export const FPT_DETAIL_FORMAT_VERSION = 2;
export const GENERATION_VERSION = 1;

export class FptError extends Error {
  constructor(message) {
    super(message);
    this.name = 'FptError';
  }
}

const HEADER_SIZE = 144;
const CORNER_SIZE = 40;
const MAX_LEVEL = 30;
const MAX_SUBTREE_DEPTH = 12;
const MAX_STEP_EXPONENT = 40;
const MAX_CORNER_HEIGHT = 16;
const MAX_CORNER_COORDINATE = 32;
const MAX_SYMBOL_TOTAL = 65536;
const TOP = 16777216; // 2^24
const FACE_CORNERS = [[2, 1, 0], [0, 3, 2], [1, 2, 3], [3, 0, 1]]; // L, T, C, R

function fail(message) {
  throw new FptError(message);
}

let crcTable = null;
function crc32(bytes, end) {
  if (crcTable === null) {
    crcTable = new Uint32Array(256);
    for (let i = 0; i < 256; i++) {
      let c = i;
      for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
      crcTable[i] = c >>> 0;
    }
  }
  let crc = 0xffffffff;
  for (let i = 0; i < end; i++) crc = crcTable[(crc ^ bytes[i]) & 0xff] ^ (crc >>> 8);
  return (crc ^ 0xffffffff) >>> 0;
}

function bitLength(x) {
  let n = 0;
  while (x >= 4294967296) {
    x = Math.floor(x / 4294967296);
    n += 32;
  }
  return n + 32 - Math.clz32(x);
}

// LZMA's range decoder with uniform symbols (spec §6). code < range < 2^32 throughout.
class RangeDecoder {
  constructor(bytes, start, size) {
    if (size < 5 || bytes[start] !== 0) fail('fpt height stream is corrupt (bad start)');
    this.bytes = bytes;
    this.next = start + 5;
    this.end = start + size;
    this.range = 0xffffffff;
    this.code = ((bytes[start + 1] * 256 + bytes[start + 2]) * 256 + bytes[start + 3]) * 256 +
      bytes[start + 4];
    if (this.code >= this.range) fail('fpt height stream is corrupt (bad start)');
  }

  symbol(total) {
    const r = Math.floor(this.range / total);
    const v = Math.floor(this.code / r);
    if (v >= total) fail('fpt height stream is corrupt');
    this.code -= v * r;
    this.range = r;
    while (this.range < TOP) {
      if (this.next >= this.end) fail('fpt height stream is corrupt');
      this.range *= 256;
      this.code = this.code * 256 + this.bytes[this.next++];
    }
    return v;
  }

  // A value of model.count values: one symbol, then the low bits in chunks (spec §6).
  value(model) {
    let v = this.symbol(model.highTotal);
    for (let b = model.lowBits; b > 0;) {
      const c = Math.min(b, 16);
      b -= c;
      v = v * 2 ** c + this.symbol(2 ** c);
    }
    if (v >= model.count) fail('fpt height stream is corrupt');
    return v;
  }

  atEnd() {
    return this.next === this.end;
  }
}

// round(x), half away from zero, as C++ std::round; +0 for zero.
function roundHalfAway(x) {
  const a = Math.abs(x);
  let t = Math.floor(a);
  if (a - t >= 0.5) t += 1;
  return t === 0 ? 0 : x < 0 ? -t : t;
}

const sign = (x) => (x < 0 ? -1 : 1);

function decodeOctahedral(cu, cv, out, o) {
  let px = (2 * cu - 65535) / 65535;
  let py = (2 * cv - 65535) / 65535;
  const pz = (1 - Math.abs(px)) - Math.abs(py);
  if (pz < 0) {
    const fx = (1 - Math.abs(py)) * sign(px);
    const fy = (1 - Math.abs(px)) * sign(py);
    px = fx;
    py = fy;
  }
  const len = Math.sqrt((px * px + py * py) + pz * pz);
  out[o] = px / len; // Float32Array stores round to nearest even, as static_cast<float>
  out[o + 1] = py / len;
  out[o + 2] = pz / len;
}

function isValidStep(step) {
  if (!(step > 0) || !(step <= 1)) return false;
  let x = step;
  for (let e = 0; e < MAX_STEP_EXPONENT && x < 1; e++) x *= 2; // exact
  return x === 1;
}

function pathFromId(id) {
  if (id === 0n) return null;
  let zeros = 0;
  while (((id >> BigInt(zeros)) & 1n) === 0n) zeros++;
  if ((zeros & 1) !== 1 || zeros < 63 - 2 * MAX_LEVEL) return null;
  const level = (63 - zeros) >> 1;
  let text = '';
  for (let i = 0; i < level; i++) text += 'LTCR'[Number((id >> BigInt(62 - 2 * i)) & 3n)];
  return text;
}

// The triangles of a lattice of `depth` (spec §4), as LatticeTriangles: the generator's, copied
// into out at offset; returns the offset after them.
function latticeTriangles(depth, out, offset) {
  const triangles = generatorLatticeTriangles(depth);
  out.set(triangles, offset);
  return offset + triangles.length;
}

// The border loop of a node lattice (spec §4).
function borderLoop(depth) {
  const n = 2 ** depth;
  const loop = new Uint32Array(3 * n);
  for (let i = 0; i < n; i++) {
    loop[i] = latticeIndex(i, i);
    loop[n + i] = latticeIndex(n, n - i);
    loop[2 * n + i] = latticeIndex(n - i, 0);
  }
  return loop;
}

// Root face lattices → root vertex indices, and which face lists each point first (spec §4).
function rootLayout(faceDepth) {
  const n = 2 ** faceDepth;
  const perFace = latticeIndex(n, n) + 1;
  const EDGE = [[-1, 0, 1, 2], [0, -1, 3, 4], [1, 3, -1, 5], [2, 4, 5, -1]];
  const edgeSlot = new Int32Array(6 * (n + 1)).fill(-1);
  const cornerSlot = new Int32Array(4).fill(-1);
  const global = [];
  const first = [];
  let next = 0;
  for (let f = 0; f < 4; f++) {
    const corner = FACE_CORNERS[f];
    const g = new Uint32Array(perFace);
    const fst = new Uint8Array(perFace);
    for (let r = 0; r <= n; r++) {
      for (let k = 0; k <= r; k++) {
        let u = -1, v = -1, t = 0;
        if (k === r) [u, v, t] = [corner[0], corner[1], r];
        else if (r === n) [u, v, t] = [corner[2], corner[1], k];
        else if (k === 0) [u, v, t] = [corner[0], corner[2], r];
        let array = null, slot = 0;
        if (u >= 0) {
          if (u > v) [u, v, t] = [v, u, n - t];
          if (t === 0) [array, slot] = [cornerSlot, u];
          else if (t === n) [array, slot] = [cornerSlot, v];
          else [array, slot] = [edgeSlot, EDGE[u][v] * (n + 1) + t];
        }
        const isNew = array === null || array[slot] < 0;
        const index = isNew ? next++ : array[slot];
        if (array !== null && isNew) array[slot] = index;
        g[latticeIndex(r, k)] = index;
        fst[latticeIndex(r, k)] = isNew ? 1 : 0;
      }
    }
    global.push(g);
    first.push(fst);
  }
  return { global, first, corner: Array.from(cornerSlot), vertexCount: next };
}

// Decodes one lattice in refinement order (spec §5) into the arrays x, y, z, h, m, q (indexed by
// lattice point); points with coded[i] === 0 are already filled in and carry no code.
function decodeLattice(firstLevel, depth, step, ranges, stream, coded, v) {
  const { x, y, z, h, m, q } = v;
  const visit = (level, t, a, b) => {
    if (coded !== null && coded[t] === 0) return;
    const model = ranges[level];
    const qt = (Math.floor((q[a] + q[b]) / 2) + model.low) + stream.value(model);
    q[t] = qt;
    const sx = x[a] + x[b], sy = y[a] + y[b], sz = z[a] + z[b];
    const length = Math.sqrt((sx * sx + sy * sy) + sz * sz);
    const height = qt * step;
    const scale = (1.0 + height) / length;
    x[t] = sx * scale;
    y[t] = sy * scale;
    z[t] = sz * scale;
    h[t] = height;
    m[t] = (h[a] + h[b]) * 0.5;
  };
  const n = 2 ** depth;
  let level = firstLevel;
  for (let s = n / 2; s >= 1; s /= 2, level++) {
    const t2 = 2 * s;
    for (let r = 0; r <= n; r += s) {
      const row = latticeIndex(r, 0);
      if (r % t2 === 0) {
        for (let k = s; k < r; k += t2) visit(level, row + k, row + k - s, row + k + s);
      } else {
        const up = latticeIndex(r - s, 0), down = latticeIndex(r + s, 0);
        for (let k = 0; k <= r; k += t2) visit(level, row + k, up + k, down + k);
        for (let k = s; k <= r; k += t2) visit(level, row + k, up + k - s, down + k + s);
      }
    }
  }
}

function vertexArrays(count) {
  return {
    x: new Float64Array(count), y: new Float64Array(count), z: new Float64Array(count),
    h: new Float64Array(count), m: new Float64Array(count), q: new Float64Array(count),
  };
}

function asBytes(input) {
  if (input instanceof Uint8Array) return input;
  if (input instanceof ArrayBuffer) return new Uint8Array(input);
  if (ArrayBuffer.isView(input)) return new Uint8Array(input.buffer, input.byteOffset, input.byteLength);
  throw new TypeError('decodeFpt expects an ArrayBuffer or a Uint8Array');
}

function readFacts(view, formatVersion) {
  const f64 = (o) => view.getFloat64(o, true);
  const generationVersion = view.getUint32(8, true);
  if (generationVersion !== GENERATION_VERSION) {
    fail('unsupported generation version (this decoder knows version 1)');
  }
  const depth = view.getUint8(12);
  const flags = view.getUint8(13);
  const detail = formatVersion === FPT_DETAIL_FORMAT_VERSION;
  const detailLevel = view.getUint8(14);
  if ((flags & ~1) !== 0 || view.getUint8(15) !== 0 || (!detail && detailLevel !== 0)) {
    fail('fpt header has unknown flags or non-zero reserved bytes');
  }
  if (detail && !(detailLevel >= 1 && detailLevel <= MAX_LEVEL)) {
    fail('fpt version 2 needs a detail level between 1 and 30');
  }
  const pathId = view.getBigUint64(16, true);
  const path = pathFromId(pathId);
  if (path === null) fail('not a valid packed path');
  const facts = {
    formatVersion, generationVersion, path, pathId, depth, skirts: (flags & 1) !== 0,
    planet: {
      seed: view.getBigUint64(24, true), roughness: f64(32), variance: f64(40),
      waterFraction: f64(48), seaLevel: f64(56), minHeight: f64(64), maxHeight: f64(72),
      detailLevel: detail ? detailLevel : 0, detailRoughness: detail ? f64(HEADER_SIZE) : 0.4,
    },
    headerSize: detail ? HEADER_SIZE + 8 : HEADER_SIZE,
    center: [f64(80), f64(88), f64(96)], radius: f64(104), minHeight: f64(112),
    maxHeight: f64(120), geometricError: f64(128), positionStep: f64(136),
  };
  if (depth > MAX_SUBTREE_DEPTH) fail('depth must be between 0 and 12');
  if (path.length + depth > MAX_LEVEL) fail('level + depth exceeds the maximum level 30');
  if (path.length === 0 && depth === 0) fail('the root tile needs depth >= 1');
  if (facts.skirts && path.length === 0) fail('the root tile (the whole planet) has no skirts');
  const p = facts.planet;
  const unit = (v) => Number.isFinite(v) && v > 0 && v <= 1;
  if (!unit(p.roughness)) fail('roughness must be in (0, 1]');
  if (!unit(p.variance)) fail('variance must be in (0, 1]');
  if (!unit(p.detailRoughness)) fail('detail roughness must be in (0, 1]');
  if (!(p.waterFraction >= 0 && p.waterFraction <= 1)) fail('water fraction must be in [0, 1]');
  const others = [p.seaLevel, p.minHeight, p.maxHeight, ...facts.center, facts.radius,
    facts.minHeight, facts.maxHeight, facts.geometricError];
  if (!others.every(Number.isFinite)) fail('tile facts must be finite numbers');
  if (facts.radius < 0 || facts.geometricError < 0) {
    fail('radius and geometric error must not be negative');
  }
  if (!isValidStep(facts.positionStep)) {
    fail('position step must be a power of two 2^-e, 0 <= e <= 40');
  }
  return facts;
}

function readCorner(view, o) {
  const c = [0, 1, 2, 3, 4].map((i) => view.getFloat64(o + 8 * i, true));
  const ok = c.every(Number.isFinite) && c.slice(0, 3).every((v) => Math.abs(v) <= MAX_CORNER_COORDINATE) &&
    Math.abs(c[3]) <= MAX_CORNER_HEIGHT && Math.abs(c[4]) <= MAX_CORNER_HEIGHT;
  if (!ok) fail('fpt corner values must be finite and within range');
  return c;
}

function setVertex(v, i, c, step) {
  [v.x[i], v.y[i], v.z[i], v.h[i], v.m[i]] = c;
  v.q[i] = roundHalfAway(c[3] / step);
}

// Decodes an fpt tile. Returns { facts, positions (Float64Array, planet frame), heights,
// morphHeights (Float64Array), normals (Float32Array), indices (Uint32Array), skirtVertexBegin,
// skirtTriangleBegin }; throws FptError on bad bytes.
export function decodeFpt(input) {
  const bytes = asBytes(input);
  const size = bytes.length;
  if (size < 4 || bytes[0] !== 0x46 || bytes[1] !== 0x50 || bytes[2] !== 0x54 || bytes[3] !== 0x31) {
    fail('not an fpt tile (no FPT1 magic)');
  }
  if (size < 8) fail('fpt tile is truncated (header)');
  const view = new DataView(bytes.buffer, bytes.byteOffset, size);
  const formatVersion = view.getUint32(4, true);
  if (formatVersion !== FPT_FORMAT_VERSION && formatVersion !== FPT_DETAIL_FORMAT_VERSION) {
    fail('unsupported fpt format version (this decoder reads versions 1, 2)');
  }
  const headerSize = formatVersion === FPT_DETAIL_FORMAT_VERSION ? HEADER_SIZE + 8 : HEADER_SIZE;
  if (size < headerSize + 4) fail('fpt tile is truncated (header)');
  if (view.getUint32(size - 4, true) !== crc32(bytes, size - 4)) {
    fail('fpt checksum mismatch: the tile is corrupted or truncated');
  }
  const facts = readFacts(view, formatVersion);
  const root = facts.path.length === 0;
  const depth = facts.depth;
  const faceDepth = root ? depth - 1 : depth;
  const n = 2 ** depth;
  const cornerCount = root ? 4 : 3;
  const borderCount = root ? 0 : 3 * n;
  const vertexCount = root ? 4 ** depth / 2 + 2 : ((n + 1) * (n + 2)) / 2;
  const coded = vertexCount - cornerCount;

  const fixed = cornerCount * CORNER_SIZE + borderCount * 4 + 4;
  if (size - headerSize < fixed + 4) fail('fpt tile is truncated');
  const corners = [];
  for (let i = 0; i < cornerCount; i++) corners.push(readCorner(view, headerSize + CORNER_SIZE * i));
  const normalOffset = headerSize + cornerCount * CORNER_SIZE;
  const streamOffset = normalOffset + borderCount * 4 + 4;
  const streamSize = view.getUint32(streamOffset - 4, true);
  if (size - streamOffset !== streamSize + 4) {
    fail('fpt height stream length does not match the file length');
  }
  if (streamSize * 4 < coded) fail('fpt height stream is too short for the tile\'s depth');
  const stream = new RangeDecoder(bytes, streamOffset, streamSize);

  const step = facts.positionStep;
  const ranges = [];
  // Δh(k), product by product (docs/generation.md §5): R up to the detail level, R_f above it.
  const { detailLevel, detailRoughness } = facts.planet;
  let dh = facts.planet.variance;
  for (let level = 0; level <= MAX_LEVEL; level++) {
    if (level > 0) dh = dh * (detailLevel > 0 && level > detailLevel ? detailRoughness : facts.planet.roughness);
    const c = Math.ceil(dh * 0.5 / step);
    const count = 2 * c + 5;
    const lowBits = count > MAX_SYMBOL_TOTAL ? bitLength(count - 1) - 16 : 0;
    ranges.push({ low: -c - 2, count, lowBits, highTotal: Math.floor((count - 1) / 2 ** lowBits) + 1 });
  }

  const skirtCount = facts.skirts ? borderCount : 0;
  const total = vertexCount + skirtCount;
  const triangleCount = 4 ** depth;
  const indices = new Uint32Array(3 * (triangleCount + 2 * skirtCount));
  const v = vertexArrays(vertexCount);
  if (root) {
    const layout = rootLayout(faceDepth);
    for (let i = 0; i < 4; i++) setVertex(v, layout.corner[i], corners[i], step);
    const perFace = layout.global[0].length;
    const local = vertexArrays(perFace);
    const faceTriangles = new Uint32Array(3 * 4 ** faceDepth);
    latticeTriangles(faceDepth, faceTriangles, 0);
    for (let f = 0; f < 4; f++) {
      const g = layout.global[f];
      for (const key of ['x', 'y', 'z', 'h', 'm', 'q']) {
        for (let i = 0; i < perFace; i++) local[key][i] = v[key][g[i]];
      }
      decodeLattice(1, faceDepth, step, ranges, stream, layout.first[f], local);
      for (const key of ['x', 'y', 'z', 'h', 'm', 'q']) {
        for (let i = 0; i < perFace; i++) v[key][g[i]] = local[key][i];
      }
      const base = f * faceTriangles.length;
      for (let i = 0; i < faceTriangles.length; i++) indices[base + i] = g[faceTriangles[i]];
    }
  } else {
    const cornerIndex = [0, latticeIndex(n, n), latticeIndex(n, 0)];
    for (let i = 0; i < 3; i++) setVertex(v, cornerIndex[i], corners[i], step);
    decodeLattice(facts.path.length, depth, step, ranges, stream, null, v);
    latticeTriangles(depth, indices, 0);
  }
  if (!stream.atEnd()) fail('fpt height stream has trailing bytes');

  const positions = new Float64Array(3 * total);
  const heights = new Float64Array(total);
  const morphHeights = new Float64Array(total);
  for (let i = 0; i < vertexCount; i++) {
    positions[3 * i] = v.x[i];
    positions[3 * i + 1] = v.y[i];
    positions[3 * i + 2] = v.z[i];
  }
  heights.set(v.h);
  morphHeights.set(v.m);

  // Normals of the decoded mesh (spec §7), then the border's from the file.
  const sum = new Float64Array(3 * vertexCount);
  for (let t = 0; t < 3 * triangleCount; t += 3) {
    const a = 3 * indices[t], b = 3 * indices[t + 1], c = 3 * indices[t + 2];
    const ux = positions[b] - positions[a], uy = positions[b + 1] - positions[a + 1],
      uz = positions[b + 2] - positions[a + 2];
    const vx = positions[c] - positions[a], vy = positions[c + 1] - positions[a + 1],
      vz = positions[c + 2] - positions[a + 2];
    const nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    sum[a] += nx;
    sum[a + 1] += ny;
    sum[a + 2] += nz;
    sum[b] += nx;
    sum[b + 1] += ny;
    sum[b + 2] += nz;
    sum[c] += nx;
    sum[c + 1] += ny;
    sum[c + 2] += nz;
  }
  const normals = new Float32Array(3 * total);
  for (let i = 0; i < 3 * vertexCount; i += 3) {
    const x = sum[i], y = sum[i + 1], z = sum[i + 2];
    const len = Math.sqrt((x * x + y * y) + z * z);
    if (len > 0) {
      normals[i] = x / len;
      normals[i + 1] = y / len;
      normals[i + 2] = z / len;
    }
  }
  if (!root) {
    const loop = borderLoop(depth);
    for (let j = 0; j < loop.length; j++) {
      const o = normalOffset + 4 * j;
      decodeOctahedral(view.getUint16(o, true), view.getUint16(o + 2, true), normals, 3 * loop[j]);
    }
    if (facts.skirts) {
      // proto/src/tile.cc AddSkirts, on the decoded vertices.
      const drop = facts.geometricError;
      for (let j = 0; j < loop.length; j++) {
        const i = loop[j], s = vertexCount + j;
        const height = v.h[i];
        const scale = (1.0 + (height - drop)) / (1.0 + height);
        positions[3 * s] = v.x[i] * scale;
        positions[3 * s + 1] = v.y[i] * scale;
        positions[3 * s + 2] = v.z[i] * scale;
        heights[s] = height - drop;
        morphHeights[s] = v.m[i] - drop;
        normals.copyWithin(3 * s, 3 * i, 3 * i + 3);
      }
      let o = 3 * triangleCount;
      const count = loop.length;
      for (let j = 0; j < count; j++) {
        const u = loop[j], w = loop[(j + 1) % count];
        const uLow = vertexCount + j, wLow = vertexCount + ((j + 1) % count);
        indices.set([u, uLow, w, w, uLow, wLow], o);
        o += 6;
      }
    }
  }
  return {
    facts, positions, heights, morphHeights, normals, indices,
    skirtVertexBegin: vertexCount, skirtTriangleBegin: triangleCount,
  };
}
