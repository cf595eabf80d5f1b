// End-to-end test of the CesiumJS page (web/cesium/): a real planet-server on a free port serving
// web/dist, Debian's headless Chromium (WebGL through SwiftShader) driven by playwright-core.
// CesiumJS streams the planet's 3D Tiles tileset from orbit until it reports all tiles loaded,
// then the camera goes down to the mountains: deeper tiles must be requested and drawn, with no
// error in the console.
//
//   node e2e/cesium.e2e.mjs [path/to/planet-server]     (default: ../build/bin/planet-server)
//
// Screenshots go to web/test-results/ (or $PLANET_ARTIFACTS). Exit status 77 (ctest: skipped)
// when Node.js is older than 20, which playwright-core needs.
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { after, before, test } from 'node:test';

const major = Number(process.versions.node.split('.')[0]);
if (major < 20) {
  console.log(`skipped: playwright-core needs Node.js 20 or newer (this is ${process.version})`);
  process.exit(77);
}

const { REPO_DIR, WEB_DIR, launchBrowser, openPage, startServer } = await import('./harness.mjs');

const serverPath = resolve(process.argv[2] ?? join(REPO_DIR, 'build', 'bin', 'planet-server'));
const artifacts = resolve(process.env.PLANET_ARTIFACTS ?? join(WEB_DIR, 'test-results'));
mkdirSync(artifacts, { recursive: true });
const TIMEOUT = 1000000;  // SwiftShader on two shared cores is slow

let server;
let browser;
let page;
let errors;
const glbLevels = [];  // the node level of every glb requested
const failedRequests = [];
const redirects = [];  // every link of the tileset is canonical: none expected
let versionedRequests = 0;  // requests carrying asset.tilesetVersion as v= (CesiumJS adds it)

before(async () => {
  server = await startServer(serverPath);
  browser = await launchBrowser();
  ({ page, errors } = await openPage(browser, { width: 720, height: 450 }));
  page.on('request', (request) => {
    const match = /\/tiles\/([A-Za-z]+)\.glb/.exec(request.url());
    if (match) glbLevels.push(match[1] === 'root' ? 0 : match[1].length);
    if (/[?&]v=tileset\d/.test(request.url())) ++versionedRequests;
  });
  page.on('requestfailed', (request) => failedRequests.push(`${request.url()}: ${request.failure()?.errorText}`));
  page.on('response', (response) => {
    if (response.status() >= 400) failedRequests.push(`${response.url()}: HTTP ${response.status()}`);
    if (response.status() >= 300 && response.status() < 400) redirects.push(response.url());
  });
});

after(async () => {
  await browser?.close();
  await server?.stop();
});

const pageStats = () => page.evaluate(() => window.__cesiumPage?.stats ?? null);

async function waitFor(predicate, what) {
  const start = Date.now();
  let last = null;
  while (Date.now() - start < TIMEOUT / 2) {
    last = await pageStats();
    if (last && predicate(last)) return last;
    if (last?.errors?.length || errors.length) break;
    await page.waitForTimeout(500);
  }
  throw new Error(`timed out waiting for ${what}; last stats: ${JSON.stringify(last)}; errors: ${errors.join('\n')}`);
}

test('CesiumJS loads the tileset from orbit, then refines it over the mountains', { timeout: TIMEOUT }, async (t) => {
  await page.goto(new URL('cesium/#fly=0', server.url).href);
  const orbit = await waitFor((s) => s.loaded && s.allTilesLoadedEvents >= 1 && s.maxLevelDrawn >= 0,
    'all tiles loaded in orbit');
  await page.screenshot({ path: join(artifacts, 'cesium-orbit.png') });
  const orbitRequested = Math.max(...glbLevels);
  t.diagnostic(`orbit: ${JSON.stringify(orbit)}; deepest glb requested ${orbitRequested}`);
  assert.ok(orbit.tilesLoaded >= 1 && orbit.drawnTiles >= 1, JSON.stringify(orbit));

  // Down to the mountains at once, then wait for Cesium to load what it wants there.
  const before = orbit.allTilesLoadedEvents;
  // Close above the highest peak, looking down: the view that asks for the deepest tiles.
  await page.evaluate(() => window.__cesiumPage.flyToMountains(0, { range: 0.02, pitch: -0.75 }));
  const low = await waitFor((s) => s.loaded && s.allTilesLoadedEvents > before && !s.flying,
    'all tiles loaded over the mountains');
  await page.screenshot({ path: join(artifacts, 'cesium-mountains.png') });
  const lowRequested = Math.max(...glbLevels);
  t.diagnostic(`mountains: ${JSON.stringify(low)}; deepest glb requested ${lowRequested}; ${glbLevels.length} glb requests`);

  assert.ok(lowRequested >= orbitRequested + 3, `deepest glb requested: ${orbitRequested} in orbit, ${lowRequested} low`);
  assert.ok(low.maxLevelDrawn >= orbit.maxLevelDrawn + 3, `deepest drawn: ${orbit.maxLevelDrawn}, then ${low.maxLevelDrawn}`);
  assert.ok(low.maxLevelDrawn >= 6, `deepest drawn ${low.maxLevelDrawn}`);
  assert.equal(low.tilesFailed, 0);
  assert.deepEqual(low.errors, []);
  assert.deepEqual(failedRequests, []);
  assert.deepEqual(redirects, [], 'redirected requests');
  assert.ok(versionedRequests > glbLevels.length / 2, `${versionedRequests} requests with v=`);
  assert.deepEqual(errors, [], 'console errors');
});
