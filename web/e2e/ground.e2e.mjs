// End-to-end test of the viewer at ground level: with the ground preset (detail level 9,
// detail roughness 0.4) the camera flies from orbit down to leaves at level >= 26 over the
// planet's highest mountain. At every step the eye is above the surface the viewer holds under
// it, and in the final view no pixel whose view ray meets the sphere 1 + sea level (below the
// horizon: the rendered surface never dips beneath it) shows the background.
//
//   node e2e/ground.e2e.mjs [path/to/planet-server]     (default: ../build/bin/planet-server)
//   PLANET_GROUND_PLANETS=ground,fig9 node e2e/ground.e2e.mjs   (also the Fig. 9 planet)
//
// Screenshots go to web/test-results/ (or $PLANET_ARTIFACTS): ground-<planet>-<leaf level>.png
// when the leaves first reach levels 14, 20 and 26 (the README's ground views), and the final
// view. Exit status 77 (ctest: skipped) when Node.js is older than 20.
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

const serverPath = resolve(process.argv[2] ?? join(REPO_DIR, 'build', 'bin', 'planet-server'));
const artifacts = resolve(process.env.PLANET_ARTIFACTS ?? join(WEB_DIR, 'test-results'));
mkdirSync(artifacts, { recursive: true });
const TIMEOUT = 1100000;  // SwiftShader on two shared cores is slow
const STEP_TIMEOUT = 90000;

const PLANETS = {
  ground: '#seed=0&detail_level=9&detail_roughness=0.4&format=fpt',
  // Fig. 9's spikes make every tile near the view need refining: a fixed budget of 400 tiles
  // (not the adaptive one, which SwiftShader's slow frames shrink to 64) reaches level 26.
  fig9: '#seed=0&format=fpt&tiles=400&adaptive=0',
};
const planets = (process.env.PLANET_GROUND_PLANETS ?? 'ground').split(',');
const SNAPSHOT_LEVELS = [14, 20, 26];

// The flight: distance to the target (on the ground) shrinking geometrically from orbit, the
// view tilting towards the horizon below 0.2 planet radii. It ends 3e-7 radii (~2 m on Earth's
// scale) from the target: with the ground preset's R_f = 0.4 the leaves of level 24 are within
// a pixel of the surface from 5e-6 on, and level 26 is needed only below ~1e-6.
const STEPS = 23;
const START = 2.4;
const END = 3e-7;
const flight = Array.from({ length: STEPS + 1 }, (_, i) => {
  const distance = START * (END / START) ** (i / STEPS);
  const tilt = distance > 0.2 ? 0 : Math.min(1.05, 0.4 + 0.65 * Math.log(0.2 / distance) / Math.log(0.2 / 1e-3));
  return { distance, tilt };
});

let server;
let browser;

before(async () => {
  server = await startServer(serverPath);
  browser = await launchBrowser();
});

after(async () => {
  await browser?.close();
  await server?.stop();
});

const complete = (s) => s.planetLoaded && s.complete;
const hook = (page, name, ...args) => page.evaluate(([n, a]) => window.__planetViewer[n](...a), [name, args]);

for (const name of planets) {
  test(`${name}: from orbit to leaf level >= 26 over the highest mountain, always above the surface`, { timeout: TIMEOUT }, async () => {
    const { context, page, errors } = await openPage(browser, { width: 640, height: 480 });
    try {
      await page.goto(`${server.url}${PLANETS[name]}`);
      // The pictures show the terrain and the statistics, not the planet form.
      await page.addStyleTag({ content: '#planet-form { display: none !important; }' });
      await waitForStats(page, complete, { timeoutMs: STEP_TIMEOUT * 2, what: 'the orbit view' });
      let peak = await hook(page, 'highestPoint');
      await hook(page, 'lookAtDirection', peak.direction);
      const snapshots = [...SNAPSHOT_LEVELS];
      const log = [];
      for (const [i, view] of flight.entries()) {
        await page.evaluate((v) => window.__planetViewer.setView(v), view);
        // Let a few frames select and request the new view's tiles before waiting for them.
        await page.waitForTimeout(1500);
        let s;
        try {
          s = await waitForStats(page, complete, { timeoutMs: STEP_TIMEOUT, what: `step ${i}` });
        } catch {
          s = await stats(page);  // not complete in time: still checked, and the flight goes on
        }
        const c = await hook(page, 'clearance');
        log.push({ step: i, ...view, leaves: s.maxLeafLevelDrawn, clearance: c.clearance, near: c.near, complete: s.complete });
        assert.ok(c.clearance > 0, `step ${i}: the eye is not above the surface: ${JSON.stringify(c)}`);
        assert.ok(c.near < c.clearance, `step ${i}: the near plane reaches the ground: ${JSON.stringify(c)}`);
        while (snapshots.length && s.maxLeafLevelDrawn >= snapshots[0]) {
          await page.screenshot({ path: join(artifacts, `ground-${name}-${snapshots.shift()}.png`) });
        }
        // Re-aim at the peak as finer tiles show it better (the target stays on the mountain).
        if (i === 6 || i === 11) {
          peak = await hook(page, 'highestPoint');
          await hook(page, 'lookAtDirection', peak.direction);
        }
      }
      console.log(JSON.stringify(log));
      const final = await waitForStats(page, complete, { timeoutMs: STEP_TIMEOUT * 3, what: 'the final view' }).catch(() => stats(page));
      await page.screenshot({ path: join(artifacts, `ground-${name}-final.png`) });
      assert.ok(final.maxLeafLevelDrawn >= 26, `leaves reached level ${final.maxLeafLevelDrawn}`);
      const c = await hook(page, 'clearance');
      assert.ok(c.clearance > 0, JSON.stringify(c));
      const horizon = await hook(page, 'backgroundBelowHorizon');
      assert.ok(horizon.below > 1000, `the view should look at the ground: ${JSON.stringify(horizon)}`);
      assert.equal(horizon.background, 0, `background pixels below the horizon: ${JSON.stringify(horizon)}`);
      assert.deepEqual(errors, []);
    } finally {
      await context.close();
    }
  });
}
