// Viewer benchmark: in headless Chromium (SwiftShader), the time from navigation to the first
// frame with the planet drawn and to the first complete view (every wanted tile loaded and drawn,
// morphs finished), the request rounds, the bytes transferred and the triangles drawn, for glb and
// fpt, from orbit, low over mountain ridges and at leaf level 29.
//
//   cd web && npm run build && node bench/viewer-bench.mjs [path/to/planet-server]
//       [--views orbit,ridges,level29] [--formats glb,fpt] [--web-root DIR (default web/dist)]
//       [--screenshots DIR] [--json FILE] [--size WIDTHxHEIGHT (default 640x480)]
//
// Each case runs on a fresh server started with --no-prewarm (cold: every tile generated on
// request) and then again in a new browser context on the same server (warm: tiles in the
// server's cache; the browser's cache is empty either way). Prints a Markdown table.
//
// Rounds: the longest chain of the viewer's API requests (/v1/...: the planet, its tiles, the
// stream) in which each request was issued only after the one before it had arrived (its body
// received). A viewer that knows every tile it needs from the planet alone needs 2: the planet,
// then the tiles. Requests the viewer aborted never arrived, so nothing chains after them.
import { mkdirSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';

import { REPO_DIR, launchBrowser, openPage, startServer, waitForStats } from '../e2e/harness.mjs';
import { installFirstFrameProbe, RequestRounds } from '../e2e/rounds.mjs';

const args = process.argv.slice(2);
function option(name) {
  const at = args.indexOf(name);
  return at >= 0 ? args.splice(at, 2)[1] : null;
}
const screenshots = option('--screenshots');
const jsonOut = option('--json');
const viewsArg = option('--views');
const formatsArg = option('--formats');
const webRoot = option('--web-root');
const serverPath = resolve(args[0] ?? join(REPO_DIR, 'build', 'bin', 'planet-server'));
const sizeArg = option('--size') ?? '640x480';
const sizeMatch = /^(\d+)x(\d+)$/.exec(sizeArg);
if (!sizeMatch) {
  console.error(`--size must be WIDTHxHEIGHT (e.g. 800x600), not ${sizeArg}`);
  process.exit(2);
}
const WIDTH = Number(sizeMatch[1]);
const HEIGHT = Number(sizeMatch[2]);

const VIEWS = {
  orbit: '',
  // Over the Fig. 9 planet's mountains (a vertex at 75 % of the highest), 0.003 radii away.
  ridges: 'view=0.0155829,0.8058229,0.0000000,0.5919516,0.003,1.15',
  // The same place ten times closer: leaves at level 29.
  level29: 'view=0.0155829,0.8058229,0.0000000,0.5919516,0.0003,1.3',
};
const views = viewsArg ? viewsArg.split(',') : Object.keys(VIEWS);
const formats = formatsArg ? formatsArg.split(',') : ['glb', 'fpt'];

async function measure(browser, server, format, view) {
  const { context, page, errors } = await openPage(browser, { width: WIDTH, height: HEIGHT });
  // Resource timing keeps 250 entries by default: room for every tile.
  await page.addInitScript(() => performance.setResourceTimingBufferSize(100000));
  await installFirstFrameProbe(page);
  const rounds = new RequestRounds(page, (url) => new URL(url).pathname.startsWith('/v1/'));
  try {
    const hash = [`format=${format}`, VIEWS[view]].filter(Boolean).join('&');
    await page.goto(`${server.url}#${hash}`);
    const s = await waitForStats(page, (x) => x.planetLoaded && x.complete, { timeoutMs: 600000, what: `${format} ${view}` });
    const firstFrameMs = await page.evaluate(() => window.__firstFrameMs ?? null);
    const transfer = await page.evaluate(() => performance.getEntriesByType('resource')
      .concat(performance.getEntriesByType('navigation'))
      .reduce((sum, e) => sum + (e.transferSize || 0), 0));
    // When the planet resource and the last tile had arrived (navigation clock).
    const arrivals = await page.evaluate(() => {
      const api = performance.getEntriesByType('resource').filter((e) => e.name.includes('/v1/planets/'));
      const planet = api.find((e) => !e.name.includes('/tiles/'));
      const tiles = api.filter((e) => e.name.includes('/tiles/'));
      return { planetMs: planet?.responseEnd ?? null, lastTileMs: tiles.length ? Math.max(...tiles.map((e) => e.responseEnd)) : null };
    });
    if (screenshots) await page.screenshot({ path: join(screenshots, `viewer-${format}-${view}.png`) });
    if (errors.length) throw new Error(`console errors: ${errors.join('; ')}`);
    return {
      ms: s.firstViewMs, firstFrameMs, rounds: rounds.rounds(), tileBytes: s.bytesReceived, transfer,
      triangles: s.trianglesDrawn, tiles: s.tilesDrawn, requests: s.requests, level: s.maxLeafLevelDrawn,
      frameMs: s.frameMs, ...arrivals,
    };
  } finally {
    await context.close();
  }
}

if (screenshots) mkdirSync(resolve(screenshots), { recursive: true });
const browser = await launchBrowser();
const rows = [];
try {
  for (const view of views) {
    for (const format of formats) {
      const server = await startServer(serverPath, { extraArgs: ['--no-prewarm'], ...(webRoot ? { webRoot: resolve(webRoot) } : {}) });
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

if (jsonOut) writeFileSync(jsonOut, JSON.stringify(rows, null, 1));
const kB = (b) => (b / 1024).toFixed(0);
const s = (ms) => (ms === null || ms === undefined ? '–' : `${(ms / 1000).toFixed(2)} s`);
console.log(`| view | format | server cache | planet arrived | first frame | last tile arrived | first complete view | rounds | tile + planet bytes | all bytes transferred | requests | tiles drawn | triangles drawn | deepest leaves |`);
console.log(`|---|---|---|---|---|---|---|---|---|---|---|---|---|---|`);
for (const r of rows) {
  console.log(`| ${r.view} | ${r.format} | ${r.cache} | ${s(r.planetMs)} | ${s(r.firstFrameMs)} | ${s(r.lastTileMs)} | ${s(r.ms)} | ${r.rounds} | ${kB(r.tileBytes)} kB | ${kB(r.transfer)} kB | ${r.requests} | ${r.tiles} | ${r.triangles.toLocaleString('en')} | ${r.level} |`);
}
