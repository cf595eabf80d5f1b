// The planet's tileset read by a second, independent 3D Tiles implementation: NASA-AMMOS's
// 3d-tiles-renderer (three.js), in node, against a real planet-server on a free port. Its own
// traversal (screen-space error, external tilesets, relative URIs) walks from tileset.json down
// to node level >= 8 for a camera low over the highest mountain; every glb it loads passes the
// Khronos glTF validator and loads in three.js's GLTFLoader (Draco by draco3d).
//
//   node e2e/tiles3d-walk.mjs [path/to/planet-server]   (default: ../build/bin/planet-server)
//
// The tileset is asked for with radius=1: 3d-tiles-renderer (0.5) does not scale geometric
// errors by the tile transform as 3D Tiles 1.1 says (its issue #1176), and with a unit scale the
// two readings agree (docs/api.md §21).
import assert from 'node:assert/strict';
import { join, resolve } from 'node:path';
import { after, before, test } from 'node:test';

// The renderer schedules its queues on animation frames and resolves the tileset's URL against
// window.location; node has neither.
globalThis.requestAnimationFrame ??= (callback) => setTimeout(callback, 1);
globalThis.cancelAnimationFrame ??= (handle) => clearTimeout(handle);
globalThis.window ??= { location: { href: 'http://127.0.0.1/' }, devicePixelRatio: 1 };
// It warns once per tileset file that 1.1 support is partial; what it needs here it supports.
const warn = console.warn;
console.warn = (...args) => {
  if (!/versions at 1\.1 or higher have limited support/.test(String(args[0]))) warn(...args);
};

const { TilesRenderer } = await import('3d-tiles-renderer');
const { PerspectiveCamera, Vector3 } = await import('three');
const { GLTFLoader } = await import('three/examples/jsm/loaders/GLTFLoader.js');
const validator = (await import('gltf-validator')).default;
const { createNodeDracoLoader } = await import('../test/draco_node.mjs');
const { decodeFpt } = await import('../src/fpt.js');
const { REPO_DIR, startServer } = await import('./harness.mjs');

const serverPath = resolve(process.argv[2] ?? join(REPO_DIR, 'build', 'bin', 'planet-server'));
const TIMEOUT = 600000;
const MIN_LEVEL = 8;
const SEVERITY = ['error', 'warning', 'info', 'hint'];

let server;
before(async () => { server = await startServer(serverPath); });
after(async () => { await server?.stop(); });

// The highest vertex of the whole planet's depth-7 tile, in the tileset's z-up frame.
async function highestPoint(base) {
  const response = await fetch(new URL('tiles/root.fpt?depth=7', base));
  assert.equal(response.status, 200);
  const tile = decodeFpt(new Uint8Array(await response.arrayBuffer()));
  let best = 0;
  for (let i = 1; i < tile.heights.length; i++) if (tile.heights[i] > tile.heights[best]) best = i;
  const [x, y, z] = tile.positions.subarray(3 * best, 3 * best + 3);
  return new Vector3(x, -z, y);  // glTF y-up -> 3D Tiles z-up
}

test('3d-tiles-renderer walks the tileset to level >= 8; every glb is valid glTF', { timeout: TIMEOUT }, async (t) => {
  const base = new URL('v1/planets/0/', server.url);
  const tiles = new TilesRenderer(new URL('tileset.json?radius=1.0', base).href);
  tiles.errorTarget = 16;  // pixels, as CesiumJS's default maximumScreenSpaceError

  // Every glb through the validator, then GLTFLoader with Draco; facts from asset.extras.
  const loader = new GLTFLoader(tiles.manager);
  loader.setDRACOLoader(await createNodeDracoLoader());
  const parse = loader.parseAsync.bind(loader);
  const glbs = [];
  const problems = [];
  loader.parseAsync = async (buffer, path) => {
    const report = await validator.validateBytes(new Uint8Array(buffer.slice(0)), { uri: 'tile.glb' });
    const gltf = await parse(buffer, path);
    const extras = gltf.parser.json.asset.extras;
    glbs.push({ path: extras.path, level: extras.path.length, errors: report.issues.numErrors });
    for (const m of report.issues.messages.filter((message) => message.severity === 0)) {
      problems.push(`${extras.path}: ${m.code} ${m.pointer ?? ''}: ${m.message}`);
    }
    return gltf;
  };
  tiles.manager.addHandler(/\.(glb|gltf)$/i, loader);
  const failures = [];
  tiles.addEventListener('load-error', ({ url, error }) => failures.push(`${url}: ${error?.message ?? error}`));

  // A camera 0.3 % of a radius above the highest mountain, looking down at it.
  const peak = await highestPoint(base);
  const up = peak.clone().normalize();
  const camera = new PerspectiveCamera(60, 16 / 9, 1e-6, 10);
  camera.up.set(0, 0, 1);
  camera.position.copy(peak).addScaledVector(up, 0.003).addScaledVector(new Vector3(0, 0, 1).cross(up).normalize(), 0.002);
  camera.lookAt(peak);
  camera.updateMatrixWorld();
  tiles.setCamera(camera);
  tiles.setResolution(camera, 1280, 720);

  // Update until nothing is queued, downloading or parsing for a while.
  const start = Date.now();
  let quiet = 0;
  while (quiet < 10 && failures.length === 0 && problems.length === 0) {
    assert.ok(Date.now() - start < TIMEOUT - 20000, `walk did not settle: ${JSON.stringify(tiles.stats)}`);
    tiles.update();
    await new Promise((done) => setTimeout(done, 50));
    const { queued, downloading, parsing } = tiles.stats;
    quiet = tiles.root && queued + downloading + parsing === 0 ? quiet + 1 : 0;
  }
  const visible = [...tiles.visibleTiles].map((tile) => /tiles\/([A-Za-z]+)\.glb/.exec(tile.content?.uri ?? '')?.[1] ?? '?');
  const deepestVisible = Math.max(...visible.map((path) => (path === 'root' ? 0 : path.length)));
  const deepestLoaded = Math.max(...glbs.map((g) => g.level));
  t.diagnostic(`${glbs.length} glb tiles loaded and validated, ${visible.length} visible, ` +
    `deepest loaded level ${deepestLoaded}, deepest visible ${deepestVisible}`);
  tiles.dispose();

  assert.deepEqual(failures, []);
  assert.deepEqual(problems, [], 'glTF validator errors');
  assert.ok(glbs.length >= 20, `only ${glbs.length} tiles loaded`);
  assert.ok(glbs.every((g) => g.errors === 0));
  assert.ok(deepestLoaded >= MIN_LEVEL, `deepest level loaded ${deepestLoaded}`);
  assert.ok(deepestVisible >= MIN_LEVEL, `deepest level visible ${deepestVisible}`);
  // REPLACE refinement from the root: coarse levels were loaded on the way down.
  for (let level = 0; level <= MIN_LEVEL; level++) {
    assert.ok(glbs.some((g) => g.level === level), `no tile of level ${level} loaded`);
  }
});
