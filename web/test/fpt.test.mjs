// The JavaScript fpt decoder against the golden vectors (tests/data/fpt): every value bit for bit
// as the C++ decoder wrote it into <name>.expected.json, and hostile bytes throw FptError.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

import { decodeFpt, FptError } from '../src/fpt.js';

const dataDir = fileURLToPath(new URL('../../tests/data/fpt/', import.meta.url));
const names = readdirSync(dataDir)
  .filter((f) => f.endsWith('.fpt'))
  .map((f) => f.slice(0, -4))
  .sort();

const scratch = new DataView(new ArrayBuffer(8));
function hex64(x) {
  scratch.setFloat64(0, x, true);
  return scratch.getBigUint64(0, true).toString(16).padStart(16, '0');
}
function hex32(x) {
  scratch.setFloat32(0, x, true);
  return scratch.getUint32(0, true).toString(16).padStart(8, '0');
}

function load(name) {
  return {
    bytes: new Uint8Array(readFileSync(`${dataDir}/${name}.fpt`)),
    expected: JSON.parse(readFileSync(`${dataDir}/${name}.expected.json`, 'utf8')),
  };
}

// zlib CRC-32, to put a valid checksum behind corrupted bytes.
function crc32(bytes, end) {
  let crc = 0xffffffff;
  for (let i = 0; i < end; i++) {
    crc ^= bytes[i];
    for (let k = 0; k < 8; k++) crc = crc & 1 ? 0xedb88320 ^ (crc >>> 1) : crc >>> 1;
  }
  return (crc ^ 0xffffffff) >>> 0;
}
function fixCrc(bytes) {
  new DataView(bytes.buffer, bytes.byteOffset).setUint32(bytes.length - 4,
    crc32(bytes, bytes.length - 4), true);
  return bytes;
}

// A small deterministic generator (tests must not depend on Math.random).
function rng(seed) {
  let s = seed >>> 0;
  return () => {
    s = (Math.imul(s, 1664525) + 1013904223) >>> 0;
    return s;
  };
}

test('there are golden vectors', () => {
  assert.ok(names.length >= 4, `golden files in ${dataDir}`);
});

for (const name of names) {
  test(`${name}: decodes bit for bit as the C++ decoder`, () => {
    const { bytes, expected } = load(name);
    assert.equal(bytes.length, expected.bytes);
    const tile = decodeFpt(bytes);
    const f = tile.facts, e = expected.facts;
    assert.equal(f.formatVersion, e.formatVersion);
    assert.equal(f.generationVersion, e.generationVersion);
    assert.equal(f.path, e.path);
    assert.equal(f.depth, e.depth);
    assert.equal(f.skirts, e.skirts);
    assert.equal(f.planet.seed, BigInt(e.seed));
    const p = f.planet;
    assert.deepEqual(
      [p.roughness, p.variance, p.waterFraction, p.seaLevel, p.minHeight, p.maxHeight,
        ...f.center, f.radius, f.minHeight, f.maxHeight, f.geometricError, f.positionStep]
        .map(hex64),
      [e.roughness, e.variance, e.waterFraction, e.seaLevel, e.planetMinHeight,
        e.planetMaxHeight, ...e.center, e.radius, e.minHeight, e.maxHeight, e.geometricError,
        e.positionStep]);
    // Format version 2 (the fine-scale schedule) names it; version 1 has it off.
    assert.equal(p.detailLevel, e.detailLevel ?? 0);
    if (e.detailLevel) assert.equal(hex64(p.detailRoughness), e.detailRoughness);
    assert.equal(tile.skirtVertexBegin, expected.skirtVertexBegin);
    assert.equal(tile.skirtTriangleBegin, expected.skirtTriangleBegin);
    const count = expected.vertices.length;
    assert.equal(tile.positions.length, 3 * count);
    assert.equal(tile.heights.length, count);
    assert.equal(tile.morphHeights.length, count);
    assert.equal(tile.normals.length, 3 * count);
    for (let i = 0; i < count; i++) {
      const got = [
        hex64(tile.positions[3 * i]), hex64(tile.positions[3 * i + 1]),
        hex64(tile.positions[3 * i + 2]), hex64(tile.heights[i]), hex64(tile.morphHeights[i]),
        hex32(tile.normals[3 * i]), hex32(tile.normals[3 * i + 1]), hex32(tile.normals[3 * i + 2]),
      ];
      assert.deepEqual(got, expected.vertices[i], `vertex ${i}`);
    }
    assert.deepEqual(Array.from(tile.indices), expected.triangles.flat());
  });

  test(`${name}: accepts an ArrayBuffer and a view at an offset`, () => {
    const { bytes } = load(name);
    const reference = decodeFpt(bytes);
    const padded = new Uint8Array(bytes.length + 3);
    padded.set(bytes, 3);
    for (const input of [bytes.slice().buffer, padded.subarray(3)]) {
      const tile = decodeFpt(input);
      assert.deepEqual(tile.positions, reference.positions);
      assert.deepEqual(tile.normals, reference.normals);
    }
  });

  test(`${name}: every truncation and every corrupted byte throws FptError`, () => {
    const { bytes } = load(name);
    for (let n = 0; n < bytes.length; n++) {
      assert.throws(() => decodeFpt(bytes.subarray(0, n)), FptError, `prefix ${n}`);
    }
    const longer = new Uint8Array(bytes.length + 1);
    longer.set(bytes);
    assert.throws(() => decodeFpt(longer), FptError);
    for (let i = 0; i < bytes.length; i++) {
      for (const flip of [0x01, 0x80]) {
        const bad = bytes.slice();
        bad[i] ^= flip;
        assert.throws(() => decodeFpt(bad), FptError, `byte ${i}`);
      }
    }
  });

  test(`${name}: corruption behind a valid checksum throws FptError or decodes consistently`, () => {
    const { bytes } = load(name);
    const next = rng(name.length);
    const check = (bad) => {
      let tile;
      try {
        tile = decodeFpt(fixCrc(bad));
      } catch (error) {
        assert.ok(error instanceof FptError, `${error}`); // never a TypeError, RangeError, ...
        return;
      }
      const count = tile.heights.length;
      assert.equal(tile.positions.length, 3 * count);
      assert.equal(tile.normals.length, 3 * count);
      assert.ok(tile.indices.every((i) => i < count));
    };
    for (let i = 0; i + 4 < bytes.length; i++) {
      for (const flip of [0x01, 0x10, 0x80, 0xff]) {
        const bad = bytes.slice();
        bad[i] ^= flip;
        check(bad);
      }
    }
    for (let trial = 0; trial < 300; trial++) {
      const bad = bytes.slice();
      const start = 144 + (next() % (bytes.length - 148));
      for (let k = start; k < bytes.length - 4 && k < start + 1 + (trial % 16); k++) {
        bad[k] = next() & 0xff;
      }
      check(bad);
    }
  });
}

test('non-fpt input throws FptError; a non-buffer throws TypeError', () => {
  assert.throws(() => decodeFpt(new Uint8Array([0x47, 0x49, 0x46, 0x38])), FptError);
  assert.throws(() => decodeFpt(new ArrayBuffer(0)), FptError);
  assert.throws(() => decodeFpt('FPT1'), TypeError);
});
