// The page: the viewer, the planet form, the information overlay and the URL state.
import { ROOT } from './geometry.js';
import { parseState, formatState } from './url-state.js';
import { PRESETS, presetOf, validatePlanet } from './tile-url.js';
import { PlanetViewer } from './viewer.js';

const $ = (id) => document.getElementById(id);
const form = $('planet-form');
const banner = $('banner');

function showError(message) {
  banner.hidden = !message;
  banner.textContent = message ?? '';
}

const viewer = new PlanetViewer($('viewer'), { onError: showError });
const explicit = new Set();  // options given in the URL, written back to it

function applyState(state) {
  for (const key of Object.keys(state.options)) explicit.add(key);
  if (state.view) viewer.controls.setState(state.view);
  fillForm(state.planet, { ...viewer.options, ...state.options });
  return viewer.setOptions(state.options);
}

function fillForm(planet, options) {
  form.seed.value = planet.seed;
  form.roughness.value = planet.roughness;
  form.variance.value = planet.variance;
  form.water.value = planet.water;
  form.detailLevel.value = planet.detailLevel;
  form.detailRoughness.value = planet.detailRoughness;
  form.preset.value = presetOf(planet) ?? 'custom';
  form.format.value = options.format;
  form.wireframe.checked = options.wireframe;
  form.levels.checked = options.levels;
}

function formPlanet() {
  return {
    seed: form.seed.value.trim() === '' ? '' : form.seed.value.trim().replace(/^0+(?=\d)/, ''),
    roughness: Number(form.roughness.value),
    variance: Number(form.variance.value),
    water: Number(form.water.value),
    detailLevel: Number(form.detailLevel.value),
    detailRoughness: Number(form.detailRoughness.value),
  };
}

// detail_roughness matters only with the schedule on (detail level > 0).
const samePlanet = (a, b) => a && b && a.seed === b.seed && a.roughness === b.roughness &&
  a.variance === b.variance && a.water === b.water && a.detailLevel === b.detailLevel &&
  (a.detailLevel === 0 || a.detailRoughness === b.detailRoughness);

function loadPlanet(planet) {
  const errors = validatePlanet(planet);
  if (errors.length) {
    showError(errors.join('; '));
    return Promise.resolve();
  }
  showError(null);
  return viewer.loadPlanet(planet);
}

// The URL follows the view, at most a few times a second (replaceState: no history spam).
let urlTimer = null;
function scheduleUrlUpdate() {
  if (urlTimer !== null) return;
  urlTimer = setTimeout(() => {
    urlTimer = null;
    if (!viewer.planetParams) return;
    const hash = formatState({
      planet: viewer.planetParams, options: { ...viewer.options, explicit }, view: viewer.controls.getState(),
    });
    if (hash !== location.hash) history.replaceState(null, '', hash);
  }, 300);
}
viewer.controls.onChange = scheduleUrlUpdate;

form.addEventListener('submit', (event) => {
  event.preventDefault();
  const planet = formPlanet();
  const format = form.format.value;
  const reloadPlanet = !samePlanet(planet, viewer.planetParams) || format !== viewer.options.format;
  viewer.options.format = format;
  if (reloadPlanet) loadPlanet(planet).then(scheduleUrlUpdate);
});
form.format.addEventListener('change', () => form.requestSubmit());
// A preset fills in the planet parameters (not the seed) and loads the planet.
form.preset.addEventListener('change', () => {
  const preset = PRESETS[form.preset.value];
  if (!preset) return;
  for (const key of ['roughness', 'variance', 'water', 'detailLevel', 'detailRoughness']) form[key].value = preset[key];
  form.requestSubmit();
});
for (const key of ['roughness', 'variance', 'water', 'detailLevel', 'detailRoughness']) {
  form[key].addEventListener('input', () => { form.preset.value = presetOf(formPlanet()) ?? 'custom'; });
}
form.wireframe.addEventListener('change', () => {
  viewer.setOptions({ wireframe: form.wireframe.checked });
  scheduleUrlUpdate();
});
form.levels.addEventListener('change', () => {
  viewer.setOptions({ levels: form.levels.checked });
  scheduleUrlUpdate();
});

// A hash edited by hand (or a shared link pasted into this tab) applies without a reload.
window.addEventListener('hashchange', () => {
  const state = parseState(location.hash);
  applyState(state);
  if (!samePlanet(state.planet, viewer.planetParams)) loadPlanet(state.planet);
});

// The information overlay.
const MiB = 2 ** 20;
function updateOverlay() {
  const s = viewer.stats;
  $('stats').textContent = [
    `planet      ${s.seed ?? '…'} (${s.format})`,
    `tiles       ${s.tilesDrawn} drawn, ${s.tilesLoaded} loaded`,
    `triangles   ${s.trianglesDrawn.toLocaleString('en')}`,
    `level       ${s.maxLevelDrawn} (leaves ${s.maxLeafLevelDrawn})`,
    `received    ${(s.bytesReceived / MiB).toFixed(2)} MiB in ${s.requests} requests`,
    `in flight   ${s.requestsInFlight} (${s.requestsAborted} aborted)`,
    `cache       ${(s.cacheBytes / MiB).toFixed(1)} / ${(viewer.options.cacheBytes / MiB).toFixed(0)} MiB`,
    `frame       ${s.frameMs.toFixed(1)} ms`,
    `first view  ${s.firstViewMs === null ? '…' : `${(s.firstViewMs / 1000).toFixed(2)} s`}`,
  ].join('\n');
  const loading = s.planetLoaded && s.viewMs === null;
  $('progress').hidden = !loading;
  if (loading) {
    $('progress-bar').style.width = `${Math.round(s.progress * 100)}%`;
    $('progress-text').textContent = `loading ${Math.round(s.progress * 100)} %`;
  }
}
setInterval(updateOverlay, 250);

viewer.renderer.domElement.addEventListener('pointermove', (event) => {
  const hit = viewer.pathAt(event.clientX, event.clientY);
  $('cursor').textContent = hit
    ? `tile ${hit.path === ROOT ? 'root' : hit.path} · level ${hit.level} · leaves at level ${hit.leafLevel}`
    : '';
});

// For tests and benchmarks: live statistics and a few hooks.
window.__planetViewer = {
  get stats() {
    return { ...viewer.stats };
  },
  get options() {
    return { ...viewer.options };
  },
  viewer,
  sampleColors: () => viewer.sampleColors(),
  setView: (view) => viewer.controls.setState({ ...viewer.controls.getState(), ...view }),
  getView: () => viewer.controls.getState(),
  // Turns the view to look down on direction u (planet frame), keeping distance and tilt.
  lookAtDirection: (u) => viewer.lookAtDirection(u),
  highestPoint: () => viewer.highestPoint(),
  clearance: () => viewer.clearance(),
  backgroundBelowHorizon: () => viewer.backgroundBelowHorizon(),
};

const initial = parseState(location.hash);
applyState(initial).then(() => loadPlanet(initial.planet)).then(scheduleUrlUpdate);
