// Tile URLs from the server's template, URL state, lattice attributes and point location.
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { childContaining, locate, nodeCorners, ROOT } from '../src/geometry.js';
import { latticeClassifier, tileExtras } from '../src/tile-attributes.js';
import { planetUrl, PRESETS, presetOf, tileUrl, validatePlanet } from '../src/tile-url.js';
import { formatState, parseState } from '../src/url-state.js';

test('tile URLs fill a single template; skirts=1 is appended unless the template has it', () => {
  const old = '/v1/planets/0/tiles/{path}.{format}?depth={depth}';
  assert.equal(tileUrl(old, { path: 'CCL', format: 'glb', depth: 6, skirts: true }),
    '/v1/planets/0/tiles/CCL.glb?depth=6&skirts=1');
  assert.equal(tileUrl(old, { path: 'root', format: 'fpt', depth: 6, skirts: true }),
    '/v1/planets/0/tiles/root.fpt?depth=6');
  const skirted = '/v1/planets/42/tiles/{path}.{format}?depth={depth}&roughness=0.5&skirts=1';
  assert.equal(tileUrl(skirted, { path: 'T', format: 'fpt', depth: 5, skirts: true }),
    '/v1/planets/42/tiles/T.fpt?depth=5&roughness=0.5&skirts=1');
});

test("tile URLs use the planet's tile_with_skirts template: canonical for any planet", () => {
  // As the server writes them (docs/api.md §4) for a planet with variance and water set.
  const urls = {
    tile: '/v1/planets/5/tiles/{path}.{format}?depth={depth}&variance=0.2&water=0.25',
    tile_with_skirts: '/v1/planets/5/tiles/{path}.{format}?depth={depth}&skirts=1&variance=0.2&water=0.25',
  };
  assert.equal(tileUrl(urls, { path: 'CL', format: 'fpt', depth: 6, skirts: true }),
    '/v1/planets/5/tiles/CL.fpt?depth=6&skirts=1&variance=0.2&water=0.25');
  assert.equal(tileUrl(urls, { path: 'root', format: 'glb', depth: 4, skirts: true }),
    '/v1/planets/5/tiles/root.glb?depth=4&variance=0.2&water=0.25');
  assert.equal(tileUrl(urls, { path: 'CL', format: 'glb', depth: 6, skirts: false }),
    '/v1/planets/5/tiles/CL.glb?depth=6&variance=0.2&water=0.25');
});

test('planet URLs leave defaults out; bad parameters are reported', () => {
  assert.equal(planetUrl({ seed: '0', roughness: 0.65, variance: 0.1, water: 0.71113 }), '/v1/planets/0');
  assert.equal(planetUrl({ seed: '7', roughness: 0.5, variance: 0.1, water: 0.3 }), '/v1/planets/7?roughness=0.5&water=0.3');
  assert.deepEqual(validatePlanet({ seed: '1', roughness: 0.5, variance: 0.1, water: 0.5 }), []);
  assert.equal(validatePlanet({ seed: 'x', roughness: 0, variance: 2, water: -1 }).length, 4);
  assert.equal(planetUrl({ seed: '7', roughness: 0.5, variance: 0.1, water: 0.3, detailLevel: 0, detailRoughness: 0.4 }),
    '/v1/planets/7?roughness=0.5&water=0.3');
  assert.equal(validatePlanet({ seed: '18446744073709551616', roughness: 0.5, variance: 0.1, water: 0.5 }).length, 1);
});

test('the URL state round-trips', () => {
  const state = {
    planet: { seed: '12345678901234567890', roughness: 0.7, variance: 0.2, water: 0.5, detailLevel: 11, detailRoughness: 0.35 },
    options: { format: 'fpt', wireframe: true, levels: false, explicit: new Set() },
    view: { q: [0.1, 0.2, 0.3, 0.9273618], distance: 0.00123, tilt: 0.5 },
  };
  const parsed = parseState(formatState(state));
  assert.deepEqual(parsed.planet, state.planet);
  assert.equal(parsed.options.format, 'fpt');
  assert.equal(parsed.options.wireframe, true);
  assert.deepEqual(parsed.view, state.view);
  assert.deepEqual(parseState('').planet,
    { seed: '0', roughness: 0.65, variance: 0.1, water: 0.71113, detailLevel: 0, detailRoughness: 0.4 });
  // Without the schedule the hash has no detail keys.
  const off = formatState({ ...state, planet: { ...state.planet, detailLevel: 0 } });
  assert.doesNotMatch(off, /detail/);
  // A fixed tile budget: the adaptive one off, and back.
  const fixed = parseState('#tiles=400&adaptive=0').options;
  assert.equal(fixed.maxTiles, 400);
  assert.equal(fixed.adaptiveTiles, false);
  assert.equal(parseState('#adaptive=1').options.adaptiveTiles, true);
  assert.equal(parseState('').options.adaptiveTiles, undefined);  // the viewer's default
  const written = formatState({ ...state, options: { ...state.options, adaptiveTiles: false, explicit: new Set(['adaptiveTiles']) } });
  assert.match(written, /adaptive=0/);
});

test('the fine-scale schedule: canonical planet URLs, validation, presets, Δh', () => {
  const ground = { seed: '0', ...PRESETS.ground };
  assert.equal(planetUrl(ground), '/v1/planets/0?detail_level=9');
  assert.equal(planetUrl({ ...ground, detailRoughness: 0.3, water: 0.5 }),
    '/v1/planets/0?detail_level=9&detail_roughness=0.3&water=0.5');
  // R_f means nothing with the schedule off: never sent then (the server would refuse it).
  assert.equal(planetUrl({ ...ground, detailLevel: 0, detailRoughness: 0.3 }), '/v1/planets/0');
  assert.deepEqual(validatePlanet(ground), []);
  assert.equal(validatePlanet({ ...ground, detailLevel: 31 }).length, 1);
  assert.equal(validatePlanet({ ...ground, detailLevel: 2.5 }).length, 1);
  assert.equal(validatePlanet({ ...ground, detailRoughness: 0 }).length, 1);
  assert.equal(presetOf(ground), 'ground');
  assert.equal(presetOf({ seed: '3', ...PRESETS.fig9, detailRoughness: 0.2 }), 'fig9');
  assert.equal(presetOf({ ...ground, detailRoughness: 0.5 }), null);
});

test('lattice classification: finest vertices morph, border vertices and skirts are flagged', () => {
  const lattice = latticeClassifier(1);  // n = 2: 6 lattice vertices, 6 skirt vertices
  // (0,0) (1,0) (1,1) (2,0) (2,1) (2,2)
  assert.deepEqual([0, 1, 2, 3, 4, 5].map((i) => lattice.morphs(i)), [false, true, true, false, true, false]);
  assert.deepEqual([0, 1, 2, 3, 4, 5].map((i) => lattice.onBorder(i)), [true, true, true, true, true, true]);
  const inner = latticeClassifier(2);  // n = 4: (2, 1) at index 4 is interior
  assert.equal(inner.onBorder(4), false);
  assert.equal(inner.morphs(4), true);
  assert.equal(inner.onBorder(15 + 0), true);  // first skirt vertex
  const { morphDelta, border } = tileExtras({
    isRoot: false, depth: 1, count: 6, height: [0, 1, 1, 0, 1, 0], morphHeight: [0, 0.5, 0.25, 0, 2, 0],
  });
  assert.deepEqual([...morphDelta], [0, -0.5, -0.75, 0, 1, 0]);
  assert.deepEqual([...border], [1, 1, 1, 1, 1, 1]);
  assert.deepEqual([...tileExtras({ isRoot: true, depth: 1, count: 2, height: [1, 2], morphHeight: [0, 0] }).morphDelta], [0, 0]);
});

test('point location descends into the child that contains the direction', () => {
  const [a, b, c] = nodeCorners('CCLT');
  const centre = [a[0] + b[0] + c[0], a[1] + b[1] + c[1], a[2] + b[2] + c[2]];
  const len = Math.hypot(...centre);
  const u = centre.map((x) => x / len);
  assert.equal(locate(u, (p) => p === ROOT || p.length < 4, 4), 'CCLT');
  assert.equal(childContaining(ROOT, [0, 0, 1]).length, 1);
});
