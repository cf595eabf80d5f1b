// End-to-end test of the viewer: a real planet-server on a free port serving web/dist, Debian's
// headless Chromium (WebGL through SwiftShader) driven by playwright-core.
//
//   node e2e/viewer.e2e.mjs [path/to/planet-server]     (default: ../build/bin/planet-server)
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

const { REPO_DIR, WEB_DIR, launchBrowser, openPage, startServer, stats, waitForStats } = await import('./harness.mjs');
const { RequestRounds } = await import('./rounds.mjs');

const serverPath = resolve(process.argv[2] ?? join(REPO_DIR, 'build', 'bin', 'planet-server'));
const artifacts = resolve(process.env.PLANET_ARTIFACTS ?? join(WEB_DIR, 'test-results'));
mkdirSync(artifacts, { recursive: true });
const TIMEOUT = 240000;  // SwiftShader on two cores is slow

let server;
let browser;
let page;
let errors;
const tileRequests = [];

before(async () => {
  server = await startServer(serverPath);
  browser = await launchBrowser();
  ({ page, errors } = await openPage(browser, { width: 640, height: 480 }));
  page.on('request', (request) => {
    if (request.url().includes('/tiles/')) tileRequests.push(request.url());
  });
});

after(async () => {
  await browser?.close();
  await server?.stop();
});

const complete = (s) => s.planetLoaded && s.complete;

async function colours(name) {
  await page.screenshot({ path: join(artifacts, `${name}.png`) });
  return page.evaluate(() => window.__planetViewer.sampleColors());
}

test('the page loads and the Fig. 9 planet appears (ocean and land, not blank)', { timeout: TIMEOUT }, async () => {
  await page.goto(server.url);
  const s = await waitForStats(page, complete, { timeoutMs: TIMEOUT, what: 'the first complete view' });
  assert.equal(s.seed, '0');
  assert.ok(s.tilesDrawn > 1 && s.trianglesDrawn > 10000, JSON.stringify(s));
  const c = await colours('orbit');
  assert.ok(c.ocean > 0.05, `ocean pixels: ${c.ocean}`);
  assert.ok(c.land > 0.01, `land pixels: ${c.land}`);
  assert.ok(c.background > 0.1 && c.background < 0.95, `background pixels: ${c.background}`);
  assert.match(await page.locator('#stats').textContent(), /triangles/);
});

test('zooming in requests deeper tiles and draws more triangles', { timeout: TIMEOUT }, async () => {
  const orbit = await stats(page);
  const requestsBefore = tileRequests.length;
  await page.mouse.move(320, 240);
  for (let i = 0; i < 7; i++) {
    await page.mouse.wheel(0, -500);
    await page.waitForTimeout(150);
  }
  // Tilt towards the horizon (keyboard R) to see ridges in perspective.
  await page.keyboard.down('r');
  await page.waitForTimeout(600);
  await page.keyboard.up('r');
  const near = await waitForStats(page, (s) => complete(s) && s.maxLevelDrawn > orbit.maxLevelDrawn + 3,
    { timeoutMs: TIMEOUT, what: 'the zoomed-in view' });
  assert.ok(tileRequests.length > requestsBefore);
  assert.ok(near.trianglesDrawn > orbit.trianglesDrawn, `${near.trianglesDrawn} > ${orbit.trianglesDrawn}`);
  const view = await page.evaluate(() => window.__planetViewer.getView());
  assert.ok(view.distance < 0.01 && view.tilt > 0.1, JSON.stringify(view));
  const c = await colours('zoomed');
  assert.ok(c.background < 0.9, `background pixels: ${c.background}`);
});

test('changing the seed loads another planet without a page reload', { timeout: TIMEOUT }, async () => {
  await page.evaluate(() => window.__planetViewer.setView({ distance: 2.4, tilt: 0 }));
  const marker = await page.evaluate(() => (window.__marker = 'same page'));
  await page.fill('input[name=seed]', '42');
  await page.press('input[name=seed]', 'Enter');
  const s = await waitForStats(page, (x) => x.seed === '42' && complete(x), { timeoutMs: TIMEOUT, what: 'planet 42' });
  assert.equal(await page.evaluate(() => window.__marker), marker);
  assert.ok(s.tilesDrawn > 1);
  assert.ok(tileRequests.some((url) => url.includes('/v1/planets/42/tiles/')));
  const c = await colours('seed-42');
  assert.ok(c.ocean > 0.05 && c.land > 0.01, JSON.stringify(c));
  await page.waitForFunction(() => location.hash.includes('seed=42'), null, { timeout: 10000 });
});

test('the fpt format draws the planet too', { timeout: TIMEOUT }, async () => {
  await page.selectOption('select[name=format]', 'fpt');
  const s = await waitForStats(page, (x) => x.format === 'fpt' && complete(x), { timeoutMs: TIMEOUT, what: 'the fpt view' });
  assert.ok(s.tilesDrawn > 1);
  assert.ok(tileRequests.some((url) => /\.fpt\b/.test(url)));
  const c = await colours('fpt');
  assert.ok(c.ocean > 0.05 && c.land > 0.01, JSON.stringify(c));
});

test('a shared URL restores the view', { timeout: TIMEOUT }, async () => {
  const hash = await page.evaluate(() => location.hash);
  const second = await openPage(browser, { width: 480, height: 360 });
  try {
    await second.page.goto(`${server.url}${hash}`);
    const s = await waitForStats(second.page, (x) => complete(x), { timeoutMs: TIMEOUT, what: 'the shared view' });
    assert.equal(s.seed, '42');
    assert.equal(s.format, 'fpt');
    assert.deepEqual(second.errors, []);
  } finally {
    await second.context.close();
  }
});

test('a deep link (leaves at level 20) completes in at most 3 rounds of requests', { timeout: TIMEOUT }, async () => {
  // The planet resource, then every tile of the view at once: the viewer plans the whole cut from
  // the analytic bounds, so no tile waits for another to arrive.
  const deep = await openPage(browser, { width: 480, height: 360 });
  const rounds = new RequestRounds(deep.page, (url) => new URL(url).pathname.startsWith('/v1/'));
  try {
    await deep.page.goto(`${server.url}#format=fpt&view=0.0155829,0.8058229,0.0000000,0.5919516,0.003,1.15`);
    const s = await waitForStats(deep.page, (x) => complete(x), { timeoutMs: TIMEOUT, what: 'the deep link' });
    assert.ok(s.maxLeafLevelDrawn >= 18, JSON.stringify(s));
    assert.ok(rounds.count > 20, `${rounds.count} requests`);
    assert.ok(rounds.rounds() <= 3, `${rounds.rounds()} rounds of requests`);
    assert.ok(s.rounds <= 3, `the viewer counted ${s.rounds} rounds`);
    assert.deepEqual(deep.errors, []);
  } finally {
    await deep.context.close();
  }
});

test('a page of another origin reads the tiles\' fact headers (CORS)', { timeout: TIMEOUT }, async () => {
  // The page is on 127.0.0.1; to the browser, localhost on the same port is another origin.
  const other = new URL(server.url);
  other.hostname = 'localhost';
  const target = new URL('/v1/planets/0/tiles/C.fpt?depth=2', other).href;
  const seen = await page.evaluate(async (url) => {
    const r = await fetch(url);
    await r.arrayBuffer();
    const h = (name) => r.headers.get(name);
    return { origin: location.origin, type: r.type, path: h('X-Planet-Path'), etag: h('ETag'),
      sphere: h('X-Planet-Bounding-Sphere'), version: h('X-Planet-Format-Version') };
  }, target);
  assert.notEqual(new URL(seen.origin).host, other.host);
  assert.equal(seen.type, 'cors');
  assert.equal(seen.path, 'C');
  assert.match(seen.etag ?? '', /^"[0-9a-f]{16}"$/);
  assert.equal(seen.sphere?.split(',').length, 4);
  assert.match(seen.version ?? '', /^[0-9]+$/);
});

test('no console errors', () => {
  assert.deepEqual(errors, []);
});
