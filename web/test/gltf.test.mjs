// The golden glb tiles (tests/data/glb) pass the Khronos glTF validator with no errors and load
// in three.js's GLTFLoader; the golden drc tiles decode with draco3d by their documented
// attribute ids and metadata. Both reproduce the C++ decoder's frozen digests bit for bit.
import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';

import validator from 'gltf-validator';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

import { createNodeDracoLoader, decodeDraco, Fnv } from './draco_node.mjs';

const DATA = join(dirname(fileURLToPath(import.meta.url)), '..', '..', 'tests', 'data');
const SEVERITY = ['error', 'warning', 'info', 'hint'];

function golden(format) {
  const dir = join(DATA, format);
  return readdirSync(dir)
    .filter((f) => f.endsWith(`.${format}`))
    .sort()
    .map((f) => ({
      name: f,
      bytes: readFileSync(join(dir, f)),
      expected: JSON.parse(readFileSync(join(dir, f.replace(/\.\w+$/, '.json')), 'utf8')),
    }));
}

// C++'s std::round: halves away from zero.
const snap = (value, step) => Math.sign(value) * Math.round(Math.abs(value) / step) * step;

function arrayBufferOf(buffer) {
  return buffer.buffer.slice(buffer.byteOffset, buffer.byteOffset + buffer.byteLength);
}

// The decoded tile's digests (tests/data/glb/README.md): vertices in their canonical order
// (_INDEX), triangles in Draco's order with those touching a skirt vertex last; positions and
// heights back in the planet frame, in float64.
function digests({ position, normal, color, height, morphHeight, vertexIndex, index }, origin,
  offset, skirtBegin) {
  const n = position.length / 3;
  const order = new Uint32Array(n);  // canonical index -> decoded point
  for (let p = 0; p < n; ++p) order[vertexIndex[p]] = p;
  const f = {
    positions: new Fnv(), normals: new Fnv(), heights: new Fnv(), morph_heights: new Fnv(),
    colors: new Fnv(), triangles: new Fnv(),
  };
  for (const p of order) {
    for (let k = 0; k < 3; ++k) {
      f.positions.float64(position[3 * p + k] + origin[k]);
      f.normals.float32(normal[3 * p + k]);
    }
    f.heights.float64(height[p] + offset);
    f.morph_heights.float64(morphHeight[p] + offset);
    f.colors.bytes([color[3 * p], color[3 * p + 1], color[3 * p + 2], 255]);
  }
  const corner = (t, k) => vertexIndex[index[3 * t + k]];
  const faces = index.length / 3;
  for (const skirts of [false, true]) {
    for (let t = 0; t < faces; ++t) {
      const touches = [0, 1, 2].some((k) => corner(t, k) >= skirtBegin);
      if (touches !== skirts) continue;
      for (let k = 0; k < 3; ++k) f.triangles.uint32(corner(t, k));
    }
  }
  return Object.fromEntries(Object.entries(f).map(([k, v]) => [k, v.hex()]));
}

const dracoLoader = await createNodeDracoLoader();

for (const { name, bytes, expected } of golden('glb')) {
  test(`glTF validator: ${name} has no errors`, async (t) => {
    const report = await validator.validateBytes(new Uint8Array(bytes), { uri: name });
    for (const m of report.issues.messages) {
      t.diagnostic(`${SEVERITY[m.severity]} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
    }
    t.diagnostic(
      `${report.issues.numErrors} errors, ${report.issues.numWarnings} warnings, ` +
        `${report.issues.numInfos} infos, ${report.issues.numHints} hints`);
    assert.equal(report.issues.numErrors, 0);
  });

  test(`three.js GLTFLoader: ${name} loads`, async () => {
    const loader = new GLTFLoader();
    loader.setDRACOLoader(dracoLoader);
    const gltf = await loader.parseAsync(arrayBufferOf(bytes), '');
    const extras = gltf.parser.json.asset.extras;
    assert.equal(extras.path, expected.facts.path);
    assert.equal(extras.seed, expected.facts.seed);
    const meshes = [];
    gltf.scene.traverse((o) => o.isMesh && meshes.push(o));
    assert.equal(meshes.length, 1);
    const mesh = meshes[0];
    // The node's translation is the tile centre on the position grid, in float64.
    const step = expected.facts.position_step;
    assert.deepEqual(mesh.position.toArray(), expected.facts.center.map((c) => snap(c, step)));
    assert.equal(extras.height_offset, snap(expected.facts.min_height, step));
    const g = mesh.geometry;
    assert.equal(g.attributes.position.count, expected.vertex_count);
    assert.equal(g.index.count, 3 * expected.triangle_count);
    const names = ['position', 'normal', 'color', '_height', '_morph_height', '_index'];
    assert.deepEqual(Object.keys(g.attributes).sort(), names.sort());
    assert.equal(g.attributes.color.itemSize, 3);
    assert.equal(g.attributes.color.normalized, true);
    assert.ok(g.attributes.color.array instanceof Uint8Array);
    assert.equal(g.attributes._height.itemSize, 1);
    assert.equal(mesh.material.vertexColors, true);
    // Positions decode exactly onto the grid of the position step.
    for (const v of g.attributes.position.array) assert.ok(Number.isInteger(v / step));
    const got = digests(
      {
        position: g.attributes.position.array, normal: g.attributes.normal.array,
        color: g.attributes.color.array, height: g.attributes._height.array,
        morphHeight: g.attributes._morph_height.array, vertexIndex: g.attributes._index.array,
        index: g.index.array,
      },
      mesh.position.toArray(), extras.height_offset, expected.skirt_vertex_begin);
    assert.deepEqual(got, expected.fnv1a64);
  });
}

for (const { name, bytes, expected } of golden('drc')) {
  test(`draco3d: ${name} decodes by its documented attribute ids and metadata`, () => {
    const draco = dracoLoader.draco;
    const types = { 2: 'Uint8Array' };
    const ids = { 0: 0, 1: 1, 2: 2, 3: 3, 4: 4, 5: 5 };
    const decoded = decodeDraco(draco, bytes, ids, types);
    // The facts, from the geometry metadata.
    const decoder = new draco.Decoder();
    const mesh = new draco.Mesh();
    const array = new Int8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    assert.ok(decoder.DecodeArrayToMesh(array, array.byteLength, mesh).ok());
    const querier = new draco.MetadataQuerier();
    const metadata = decoder.GetMetadata(mesh);
    const entry = (k) => querier.GetDoubleEntry(metadata, k);
    const step = expected.facts.position_step;
    const center = ['center_x', 'center_y', 'center_z'].map(entry);
    const origin = ['origin_x', 'origin_y', 'origin_z'].map(entry);
    const offset = entry('height_offset');
    assert.deepEqual(center, expected.facts.center);
    assert.deepEqual(origin, center.map((c) => snap(c, step)));
    assert.equal(querier.GetIntEntry(metadata, 'depth'), expected.facts.depth);
    assert.equal(querier.GetIntEntry(metadata, 'format_version'), 1);
    assert.equal(querier.GetStringEntry(metadata, 'seed'), expected.facts.seed);
    assert.equal(
      querier.HasEntry(metadata, 'path') ? querier.GetStringEntry(metadata, 'path') : '',
      expected.facts.path);
    const names = [];
    for (let id = 0; id < mesh.num_attributes(); ++id) {
      const attribute = decoder.GetAttributeByUniqueId(mesh, id);
      names.push(querier.GetStringEntry(decoder.GetAttributeMetadata(mesh, id), 'name'));
      assert.equal(attribute.unique_id(), id);
    }
    assert.deepEqual(names, ['POSITION', 'NORMAL', 'COLOR_0', '_HEIGHT', '_MORPH_HEIGHT', '_INDEX']);
    for (const o of [querier, mesh, decoder]) draco.destroy(o);
    assert.equal(decoded.numPoints, expected.vertex_count);
    const a = decoded.attributes;
    const got = digests(
      {
        position: a[0].array, normal: a[1].array, color: a[2].array, height: a[3].array,
        morphHeight: a[4].array, vertexIndex: a[5].array, index: decoded.index,
      },
      origin, offset, expected.skirt_vertex_begin);
    assert.deepEqual(got, expected.fnv1a64);
  });
}
