// Viewer benchmark: in headless Chromium (SwiftShader), the time from navigation to the first
// complete view (every wanted tile loaded and drawn, morphs finished), the bytes transferred and
// the triangles drawn, for glb and fpt, from orbit and low over mountain ridges.
//
//   cd web && npm run build && node bench/viewer-bench.mjs [path/to/planet-server] [--screenshots DIR]
//
// Each case runs on a fresh server started with --no-prewarm (cold: every tile generated on
// request) and then again in a new browser context on the same server (warm: tiles in the
// server's cache; the browser's cache is empty either way). Prints a Markdown table.
import { mkdirSync } from 'node:fs';
import { join, resolve } from 'node:path';

import { REPO_DIR, launchBrowser, openPage, startServer, waitForStats } from '../e2e/harness.mjs';

const args = process.argv.slice(2);
const shotsAt = args.indexOf('--screenshots');
const screenshots = shotsAt >= 0 ? resolve(args.splice(shotsAt, 2)[1]) : null;
const serverPath = resolve(args[0] ?? join(REPO_DIR, 'build', 'bin', 'planet-server'));
const WIDTH = 640;
const HEIGHT = 480;

const VIEWS = {
  orbit: '',
  // Over the Fig. 9 planet's mountains (a vertex at 75 % of the highest), 0.003 radii away.
  ridges: 'view=0.0155829,0.8058229,0.0000000,0.5919516,0.003,1.15',
};

async function measure(browser, server, format, view) {
  const { context, page, errors } = await openPage(browser, { width: WIDTH, height: HEIGHT });
  // Resource timing keeps 250 entries by default: room for every tile.
  await page.addInitScript(() => performance.setResourceTimingBufferSize(100000));
  try {
    const hash = [`format=${format}`, VIEWS[view]].filter(Boolean).join('&');
    await page.goto(`${server.url}#${hash}`);
    const s = await waitForStats(page, (x) => x.planetLoaded && x.complete, { timeoutMs: 600000, what: `${format} ${view}` });
    const transfer = await page.evaluate(() => performance.getEntriesByType('resource')
      .concat(performance.getEntriesByType('navigation'))
      .reduce((sum, e) => sum + (e.transferSize || 0), 0));
    if (screenshots) await page.screenshot({ path: join(screenshots, `viewer-${format}-${view}.png`) });
    if (errors.length) throw new Error(`console errors: ${errors.join('; ')}`);
    return { ms: s.firstViewMs, tileBytes: s.bytesReceived, transfer, triangles: s.trianglesDrawn, tiles: s.tilesDrawn, requests: s.requests, level: s.maxLeafLevelDrawn };
  } finally {
    await context.close();
  }
}

if (screenshots) mkdirSync(screenshots, { recursive: true });
const browser = await launchBrowser();
const rows = [];
try {
  for (const view of Object.keys(VIEWS)) {
    for (const format of ['glb', 'fpt']) {
      const server = await startServer(serverPath, { extraArgs: ['--no-prewarm'] });
      try {
        for (const cache of ['cold', 'warm']) {
          const r = await measure(browser, server, format, view);
          rows.push({ view, format, cache, ...r });
          console.error(`${view} ${format} ${cache}: ${JSON.stringify(r)}`);
        }
      } finally {
        await server.stop();
      }
    }
  }
} finally {
  await browser.close();
}

const kB = (b) => (b / 1024).toFixed(0);
console.log(`| view | format | server cache | first complete view | tile + planet bytes | all bytes transferred | requests | tiles drawn | triangles drawn | deepest leaves |`);
console.log(`|---|---|---|---|---|---|---|---|---|---|`);
for (const r of rows) {
  console.log(`| ${r.view} | ${r.format} | ${r.cache} | ${(r.ms / 1000).toFixed(2)} s | ${kB(r.tileBytes)} kB | ${kB(r.transfer)} kB | ${r.requests} | ${r.tiles} | ${r.triangles.toLocaleString('en')} | ${r.level} |`);
}
