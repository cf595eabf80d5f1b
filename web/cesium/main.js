// The planet's 3D Tiles 1.1 tileset (docs/api.md §21) in a CesiumJS viewer: no imagery, no globe
// (the planet is the tileset; the scene's ellipsoid is the planet's sphere, so the camera
// controls orbit and zoom about it), no Cesium ion token. Flies from orbit to the highest
// mountain, which it finds in the whole planet's fpt tile. The hash sets the planet:
// #seed=0&roughness=0.65&variance=0.1&water=0.71113&radius=6371000&fly=1&sse=16.
//
// window.__cesiumPage is for tests: the viewer and tileset, stats() and flyToMountains().
import * as Cesium from 'cesium';

import { decodeFpt } from '../src/fpt.js';

const EARTH_RADIUS = 6371000;
const hash = new URLSearchParams(location.hash.slice(1));
const seed = /^\d{1,20}$/.test(hash.get('seed') ?? '') ? hash.get('seed') : '0';
const radius = Number(hash.get('radius')) > 0 ? Number(hash.get('radius')) : EARTH_RADIUS;
const autoFly = hash.get('fly') !== '0';
const maximumScreenSpaceError = Number(hash.get('sse')) > 0 ? Number(hash.get('sse')) : 16;

// The planet's parameters as the server's query (it redirects other spellings to its own).
const planetQuery = ['detail_level', 'detail_roughness', 'roughness', 'variance', 'water']
  .filter((name) => hash.has(name) && Number.isFinite(Number(hash.get(name))))
  .map((name) => `${name}=${encodeURIComponent(hash.get(name))}`);
const query = (params) => (params.length ? `?${params.sort().join('&')}` : '');
const planetBase = new URL(`../v1/planets/${seed}/`, location.href);
const tilesetUrl = new URL(
  `tileset.json${query([...planetQuery, ...(radius !== EARTH_RADIUS ? [`radius=${radius}`] : [])])}`, planetBase).href;

const overlay = document.getElementById('overlay');
const stats = { tilesetReady: false, loaded: false, allTilesLoadedEvents: 0, tilesLoaded: 0, tilesFailed: 0,
  maxLevelLoaded: -1, maxLevelDrawn: -1, drawnTiles: 0, errors: [], flights: 0, flying: false };

// The node level of a tile from its content URL (…/tiles/CCLL.glb?…); -1 for tileset files.
function levelOf(url) {
  const match = /\/tiles\/([A-Za-z]+)\.glb/.exec(url ?? '');
  if (!match) return -1;
  return match[1] === 'root' ? 0 : match[1].length;
}

function fail(message) {
  stats.errors.push(message);
  overlay.textContent = message;
  overlay.classList.add('error');
  console.error(message);
}

const sphere = new Cesium.Ellipsoid(radius, radius, radius);
Cesium.Ellipsoid.default = sphere;
const viewer = new Cesium.Viewer('cesium', {
  ellipsoid: sphere,
  globe: false,
  baseLayer: false,
  baseLayerPicker: false,
  geocoder: false,
  homeButton: false,
  sceneModePicker: false,
  navigationHelpButton: false,
  animation: false,
  timeline: false,
  fullscreenButton: false,
  infoBox: false,
  selectionIndicator: false,
  skyAtmosphere: false,
  skyBox: false,
  requestRenderMode: true,  // draw when something changed, not 60 times a second
  maximumRenderTimeChange: Infinity,
});
const { scene, camera } = viewer;
scene.backgroundColor = Cesium.Color.fromCssColorString('#05070c');
if (scene.sun) scene.sun.show = false;
if (scene.moon) scene.moon.show = false;
// A light from over the viewer's left shoulder, so relief shows wherever the camera is.
const light = new Cesium.DirectionalLight({ direction: new Cesium.Cartesian3(0, 0, -1), intensity: 2.2 });
scene.light = light;
scene.preRender.addEventListener(() => {
  const d = Cesium.Cartesian3.clone(camera.directionWC);
  Cesium.Cartesian3.add(d, Cesium.Cartesian3.multiplyByScalar(camera.rightWC, 0.6, new Cesium.Cartesian3()), d);
  Cesium.Cartesian3.add(d, Cesium.Cartesian3.multiplyByScalar(camera.upWC, -0.6, new Cesium.Cartesian3()), d);
  Cesium.Cartesian3.normalize(d, light.direction);
});
// From orbit: three planet radii from the centre.
camera.setView({ destination: Cesium.Cartesian3.fromDegrees(20, 20, 2 * radius, sphere) });

// The tiles carry their colours as COLOR_0 and no material (glTF's default is fully metallic):
// shade them as rough dielectric ground.
const groundShader = new Cesium.CustomShader({
  lightingModel: Cesium.LightingModel.PBR,
  fragmentShaderText: `
    void fragmentMain(FragmentInput fsInput, inout czm_modelMaterial material) {
      material.diffuse = fsInput.attributes.color_0.rgb;
      material.specular = vec3(0.02);
      material.roughness = 0.95;
    }`,
});

// The highest vertex of the whole planet at depth 7, in the tileset's z-up frame (metres).
async function findMountain() {
  const response = await fetch(new URL(`tiles/root.fpt${query([...planetQuery, 'depth=7'])}`, planetBase));
  if (!response.ok) throw new Error(`the planet's fpt tile: HTTP ${response.status}`);
  const tile = decodeFpt(new Uint8Array(await response.arrayBuffer()));
  let best = 0;
  for (let i = 1; i < tile.heights.length; i++) if (tile.heights[i] > tile.heights[best]) best = i;
  const [x, y, z] = tile.positions.subarray(3 * best, 3 * best + 3);
  return new Cesium.Cartesian3(x * radius, -z * radius, y * radius);  // glTF y-up -> z-up
}

let mountain = null;
// Flies to look at the highest mountain from `range` planet radii away, `pitch` radians down.
async function flyToMountains(seconds = 8, { range = 0.09, pitch = -0.32, heading = 2.2 } = {}) {
  mountain ??= await findMountain();
  stats.flights++;
  stats.flying = true;
  await new Promise((done) => {
    camera.flyToBoundingSphere(new Cesium.BoundingSphere(mountain, radius * 0.002), {
      offset: new Cesium.HeadingPitchRange(heading, pitch, radius * range),
      duration: seconds,
      complete: done,
      cancel: done,
    });
  });
  stats.flying = false;
  scene.requestRender();
}

function showStats() {
  overlay.classList.toggle('error', stats.errors.length > 0);
  if (stats.errors.length) return;
  const height = Cesium.Cartesian3.magnitude(camera.positionWC) - radius;
  overlay.textContent = `seed ${seed} · 3D Tiles 1.1 · maximumScreenSpaceError ${maximumScreenSpaceError}\n` +
    `tiles loaded ${stats.tilesLoaded} · drawn ${stats.drawnTiles} · deepest level drawn ${stats.maxLevelDrawn}\n` +
    `${stats.loaded ? 'all tiles loaded' : 'loading'} · camera ${(height / 1000).toFixed(0)} km above the sphere`;
}

async function start() {
  const tileset = await Cesium.Cesium3DTileset.fromUrl(tilesetUrl, { maximumScreenSpaceError, ellipsoid: sphere });
  tileset.customShader = groundShader;
  scene.primitives.add(tileset);
  stats.tilesetReady = true;
  let drawnThisFrame = 0;
  let deepestThisFrame = -1;
  tileset.tileLoad.addEventListener((tile) => {
    stats.tilesLoaded++;
    stats.maxLevelLoaded = Math.max(stats.maxLevelLoaded, levelOf(tile.content?.url));
  });
  tileset.tileFailed.addEventListener((error) => {
    stats.tilesFailed++;
    fail(`tile failed: ${error.url}: ${error.message}`);
  });
  tileset.tileVisible.addEventListener((tile) => {
    drawnThisFrame++;
    deepestThisFrame = Math.max(deepestThisFrame, levelOf(tile.content?.url));
  });
  scene.postRender.addEventListener(() => {
    stats.drawnTiles = drawnThisFrame;
    stats.maxLevelDrawn = Math.max(stats.maxLevelDrawn, deepestThisFrame);
    drawnThisFrame = 0;
    deepestThisFrame = -1;
  });
  tileset.loadProgress.addEventListener((pending, processing) => {
    if (pending + processing > 0) stats.loaded = false;
  });
  tileset.allTilesLoaded.addEventListener(() => {
    stats.loaded = true;
    stats.allTilesLoadedEvents++;
    scene.requestRender();
  });
  window.__cesiumPage.tileset = tileset;
  setInterval(showStats, 500);
  if (autoFly) {
    // Let the orbit view load first, then descend.
    const waitLoaded = () => new Promise((done) => {
      const check = () => (stats.loaded ? done() : setTimeout(check, 200));
      check();
    });
    await waitLoaded();
    await flyToMountains();
  }
}

window.__cesiumPage = { viewer, tileset: null, stats, flyToMountains, tilesetUrl };
start().catch((error) => fail(`could not load ${tilesetUrl}: ${error.message ?? error}`));
