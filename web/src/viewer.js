// The planet viewer: one three.js scene of streamed tiles. Each frame it moves the camera,
// selects tiles (lod.js) from the analytic bounds of the JavaScript generator (tile-bounds.js),
// lets the loader fetch the missing ones (tile-loader.js), shows the selected tiles (morphing in
// the ones that just appeared) and keeps the decoded tiles in a byte-bounded LRU cache
// (lru-cache.js).
import { Frustum, Matrix4, PerspectiveCamera, Ray, Scene, Sphere, Vector2, Vector3, WebGLRenderer, Color, Raycaster } from 'three';

import { GlbDecoder } from './decode-glb.js';
import { FptDecoder } from './decode-fpt.js';
import { locate, pathLevel, ROOT } from './geometry.js';
import { GlobeControls } from './globe-controls.js';
import { selectTiles } from './lod.js';
import { LruCache } from './lru-cache.js';
import { createSharedUniforms, setPlanetUniforms } from './planet-material.js';
import { TileBounds } from './tile-bounds.js';
import { httpErrorOf, TileLoader } from './tile-loader.js';
import { synthesizeTile } from './local-tile.js';
import { createTileMesh, disposeTileMesh } from './tile-mesh.js';
import { planetUrl, tileUrl } from './tile-url.js';

export const DEFAULT_OPTIONS = Object.freeze({
  format: 'glb',
  depth: 0,               // tile depth; 0: the server's default (planet.tile_depth.default)
  maxScreenError: 1,      // pixels
  minLeafPixels: 2,       // pixels: do not refine tiles whose leaves are already this small
  maxTiles: 160,
  coverLevel: 0,          // tiles of the desired tree up to this level are requested before the cut
  localCover: true,       // make the root tile (the cover) with the JavaScript generator
  adaptiveTiles: true,    // adapt the tile budget (maxTiles at most) to the measured frame time
  targetFrameMs: 50,
  minTiles: 64,
  cacheBytes: 192 * 2 ** 20,
  morphMs: 600,
  wireframe: false,
  levels: false,
});

// Whether WebGL renders on the CPU (SwiftShader, llvmpipe): there multisampling costs several
// times the whole frame (docs/benchmarks.md, "Viewer": frame cost), so it is left off.
export function softwareRenderer() {
  try {
    const gl = document.createElement('canvas').getContext('webgl2') ?? document.createElement('canvas').getContext('webgl');
    if (!gl) return false;
    const info = gl.getExtension('WEBGL_debug_renderer_info');
    const name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
    gl.getExtension('WEBGL_lose_context')?.loseContext();
    return /swiftshader|llvmpipe|softpipe|software/i.test(name);
  } catch {
    return false;
  }
}

export class PlanetViewer {
  constructor(container, { onError = () => {}, onPlanet = () => {} } = {}) {
    this.container = container;
    this.onError = onError;
    this.onPlanet = onPlanet;
    this.options = { ...DEFAULT_OPTIONS };
    this.antialias = !softwareRenderer();
    this.renderer = new WebGLRenderer({ antialias: this.antialias, logarithmicDepthBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    container.appendChild(this.renderer.domElement);
    this.scene = new Scene();
    this.scene.background = new Color(0x03050b);
    this.camera = new PerspectiveCamera(45, 1, 1e-3, 10);
    this.controls = new GlobeControls(this.renderer.domElement, this.camera);
    this.shared = createSharedUniforms();
    this.frustum = new Frustum();
    this.raycaster = new Raycaster();
    this.groundRay = new Ray();
    this.hits = [];
    this.tileVersion = 0;  // counts changes of the tiles held and drawn
    this.placedAtVersion = -1;
    this.sphere = new Sphere();
    this.matrix = new Matrix4();
    this.cache = new LruCache({
      maxBytes: this.options.cacheBytes,
      isPinned: (path) => path === ROOT || this.drawn.has(path),
      onEvict: (path, entry) => {
        this.tileVersion++;
        this.scene.remove(entry.mesh);
        disposeTileMesh(entry.mesh);
      },
    });
    this.drawn = new Set();
    this.planet = null;
    this.loadId = 0;
    this.decoders = {};
    this.stats = this.emptyStats();
    this.last = performance.now();
    this.renderedLast = false;  // whether the previous animation frame rendered
    this.renderMs = null;       // frame time while rendering every frame (moving average)
    this.tileBudget = null;     // the adapted budget; null: options.maxTiles
    this.activeBudget = null;   // the budget the current view was planned with
    this.budgetChangedAt = 0;
    this.dirty = true;
    this.resize();
    window.addEventListener('resize', () => this.resize());
    this.renderer.setAnimationLoop((now) => this.frame(now));
  }

  emptyStats() {
    return {
      seed: null, format: this.options.format, planetLoaded: false, tilesLoaded: 0, tilesDrawn: 0,
      trianglesDrawn: 0, bytesReceived: 0, requests: 0, requestsInFlight: 0, requestsAborted: 0,
      requestsFailed: 0, frameMs: 0, maxLevelDrawn: 0, maxLeafLevelDrawn: 0, cacheBytes: 0,
      evictions: 0, complete: false, firstViewComplete: false, firstViewMs: null, viewMs: null,
      firstFrameMs: null, rounds: 0, progress: 0, lastError: null, antialias: this.antialias,
    };
  }

  resize() {
    const width = this.container.clientWidth || 1;
    const height = this.container.clientHeight || 1;
    this.renderer.setSize(width, height);
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
    this.controls.markChanged();
  }

  decoder(format) {
    if (!this.decoders[format]) this.decoders[format] = format === 'fpt' ? new FptDecoder(2) : new GlbDecoder(2);
    return this.decoders[format];
  }

  setOptions(changes) {
    const reload = ('format' in changes && changes.format !== this.options.format) ||
      ('depth' in changes && changes.depth !== this.options.depth);
    Object.assign(this.options, changes);
    this.cache.maxBytes = this.options.cacheBytes;
    this.shared.uLevelMix.value = this.options.levels ? 0.45 : 0;
    for (const path of this.cache.keys()) this.cache.peek(path).mesh.material.wireframe = this.options.wireframe;
    this.dirty = true;
    if (reload && this.planetParams) return this.loadPlanet(this.planetParams);
    return Promise.resolve();
  }

  // Loads a planet ({ seed, roughness, variance, water }) in place of the current one.
  async loadPlanet(params) {
    const id = ++this.loadId;
    this.planetParams = params;
    this.loader?.abortAll();
    this.loader = null;
    this.cache.clear();
    this.tileVersion++;
    this.drawn = new Set();
    this.planet = null;
    this.bounds = null;
    const previousFirst = this.stats;
    this.stats = this.emptyStats();
    this.stats.firstViewMs = previousFirst.firstViewMs;
    this.stats.firstViewComplete = previousFirst.firstViewComplete;
    this.stats.firstFrameMs = previousFirst.firstFrameMs;
    this.loadStart = performance.now();
    this.dirty = true;
    let planet;
    try {
      const response = await fetch(planetUrl(params));
      if (!response.ok) throw await httpErrorOf(response);
      const text = await response.text();
      this.stats.bytesReceived += text.length;
      planet = JSON.parse(text);
    } catch (error) {
      if (id === this.loadId) this.fail(`Could not load planet ${params.seed}: ${error.message}`);
      return;
    }
    if (id !== this.loadId) return;
    const format = this.options.format;
    if (!planet.formats?.includes(format)) {
      this.fail(`The server does not serve the ${format} format`);
      return;
    }
    this.planet = planet;
    this.depth = this.options.depth || planet.tile_depth?.default || 6;
    this.bounds = new TileBounds(planet, this.depth);
    // The ground under the camera is known now: go there at once rather than smoothly, so that
    // the camera, and with it the view's cut, is settled before the first tiles are requested.
    this.controls.markChanged();
    setPlanetUniforms(this.shared, planet);
    this.stats.seed = String(planet.seed);
    this.stats.format = format;
    this.stats.planetLoaded = true;
    const decoder = this.decoder(format);
    this.loader = new TileLoader({
      urlFor: (path) => tileUrl(planet.urls, { path, format, depth: this.depth, skirts: true }),
      decode: (bytes) => decoder.decode(bytes),
      onLoaded: (path, tile) => id === this.loadId && this.addTile(path, tile),
      onError: (path, error) => id === this.loadId && this.fail(`Tile ${path} failed: ${error.message}`),
      baseRound: 1,  // the planet resource
    });
    // The cover, made here: a complete (coarse) planet in the first frame, before any tile.
    if (this.options.localCover) this.addTile(ROOT, synthesizeTile(this.bounds.planet, ROOT, this.depth));
    this.onPlanet(planet);
  }

  fail(message) {
    this.stats.lastError = message;
    this.onError(message);
  }

  addTile(path, tile) {
    const { mesh, bytes, triangles } = createTileMesh(path, tile, this.shared, {
      seaLevel: this.planet.sea_level, wireframe: this.options.wireframe,
    });
    this.scene.add(mesh);
    this.cache.set(path, { mesh, triangles, shownAt: null }, bytes);
    mesh.updateMatrixWorld(true);  // for the ground ray cast before the next render
    this.tileVersion++;
    this.dirty = true;
  }

  isReady = (path) => this.cache.has(path);

  // 1 + the highest the surface can be under direction u (or the sea level), from the analytic
  // bounds: known before any tile arrives, so the camera does not move as tiles come in (which
  // would change the view's cut while it loads).
  groundRadius(u) {
    if (!this.bounds || !this.planet) return this.controls.groundRadius;
    return Math.max(this.bounds.groundRadius(u), 1 + this.planet.sea_level);
  }

  // 1 + the height of the surface held under direction u: the highest of the surface drawn
  // there and that of the deepest tile held there (a ray cast down against their meshes), never
  // below the sea (flattened in the shader); the planet's bound where no tile covers u.
  castGround(u) {
    const sea = 1 + this.planet.sea_level;
    const top = 1 + this.planet.max_height + 0.05;
    this.groundRay.origin.fromArray(u).multiplyScalar(top);
    this.groundRay.direction.fromArray(u).negate();
    this.raycaster.ray.copy(this.groundRay);
    this.raycaster.far = top;
    let drawn = -Infinity;
    let deepest = -Infinity;
    let deepestLevel = -1;
    for (const path of this.cache.keys()) {
      const entry = this.cache.peek(path);
      this.hits.length = 0;
      entry.mesh.raycast(this.raycaster, this.hits);
      if (this.hits.length === 0) continue;
      const radius = top - Math.min(...this.hits.map((h) => h.distance));
      if (this.drawn.has(path)) drawn = Math.max(drawn, radius);
      const level = pathLevel(path);
      if (level > deepestLevel || (level === deepestLevel && radius > deepest)) {
        deepestLevel = level;
        deepest = radius;
      }
    }
    if (deepestLevel >= 0) return Math.max(sea, drawn, deepest);
    return this.groundRadius(u);
  }

  // 1 + the ground the eye must stay above under direction u: the analytic surface there (known
  // before any tile) or the surface held there (castGround), whichever is higher, so that the eye
  // is above both the planet and what is drawn of it.
  eyeGround(u) {
    if (!this.bounds || !this.planet) return this.controls.groundRadius;
    return Math.max(this.groundRadius(u), this.castGround(u));
  }

  lodView() {
    const camera = this.camera;
    this.matrix.multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse);
    this.frustum.setFromProjectionMatrix(this.matrix);
    const fov = (camera.fov * Math.PI) / 180;
    return {
      position: camera.position.toArray(),
      screenFactor: (this.container.clientHeight || 1) / (2 * Math.tan(fov / 2)),
      occluderRadius: 1 + this.planet.sea_level,
      inFrustum: (center, radius) => {
        this.sphere.center.fromArray(center);
        this.sphere.radius = radius;
        return this.frustum.intersectsSphere(this.sphere);
      },
    };
  }

  frame(now) {
    const interval = now - this.last;
    const seconds = Math.min(0.25, interval / 1000);
    this.stats.frameMs = this.stats.frameMs * 0.9 + interval * 0.1;
    if (this.renderedLast) this.renderMs = this.renderMs === null ? interval : this.renderMs * 0.7 + interval * 0.3;
    this.last = now;
    const ground = this.groundRadius(this.controls.targetDirection().toArray());
    // Tiles arrived or went: the ground under the eye may have risen, so place the camera again.
    if (this.tileVersion !== this.placedAtVersion) {
      this.placedAtVersion = this.tileVersion;
      this.controls.placeAgain();
    }
    const moved = this.controls.update(seconds, ground, (u) => this.eyeGround(u));
    // A new budget applies when the camera moves: a still view keeps the cut it is loading.
    if (moved || this.activeBudget === null) this.activeBudget = this.tileBudget ?? this.options.maxTiles;
    let changed = moved || this.dirty;
    this.dirty = false;
    if (this.planet && this.loader) changed = this.updateTiles(now) || changed;
    this.renderedLast = changed;
    if (!changed) return;
    this.renderer.render(this.scene, this.camera);
    if (this.stats.firstFrameMs === null && this.drawn.size > 0) this.stats.firstFrameMs = performance.now();
    this.adaptBudget(now);
  }

  // Frames slower than targetFrameMs (while rendering continuously) shrink the tile budget, by
  // the ratio, down to minTiles; frames much faster let it grow back to maxTiles. At most one
  // change a second, so that a slow frame or two (tiles uploading) do not make it swing.
  adaptBudget(now) {
    const { adaptiveTiles, targetFrameMs: target, minTiles, maxTiles } = this.options;
    const current = this.tileBudget ?? maxTiles;
    let next = current;
    if (!adaptiveTiles) next = maxTiles;
    else if (this.renderMs === null || now - this.budgetChangedAt < 1000) return;
    else if (this.renderMs > 1.3 * target) next = Math.max(Math.min(minTiles, maxTiles), Math.floor(current * Math.max(0.5, target / this.renderMs)));
    else if (this.renderMs < 0.6 * target) next = Math.min(maxTiles, Math.ceil(current * 1.25));
    if (next !== current) {
      this.tileBudget = next;
      this.budgetChangedAt = now;
    }
    this.stats.tileBudget = next;
  }

  updateTiles(now) {
    const selection = selectTiles(this.lodView(), {
      bounds: this.bounds, isReady: this.isReady, maxScreenError: this.options.maxScreenError,
      minLeafPixels: this.options.minLeafPixels, maxTiles: Math.min(this.activeBudget ?? Infinity, this.options.maxTiles),
      coverLevel: this.options.coverLevel,
    });
    this.loader.update(selection.wanted, this.isReady);
    const drawn = new Set(selection.draw);
    let changed = false;
    for (const path of this.drawn) {
      if (drawn.has(path)) continue;
      const entry = this.cache.peek(path);
      if (entry) {
        entry.mesh.visible = false;
        entry.shownAt = null;
      }
      changed = true;
    }
    let morphing = false;
    let triangles = 0;
    let maxLevel = 0;
    for (const path of drawn) {
      const entry = this.cache.get(path);
      if (entry.shownAt === null) {
        // Geomorphing eases a tile in from its parent's surface; a tile that replaces a coarser
        // ancestor (or the cover) has no such surface under it, so it is shown as it is.
        const parent = path === ROOT ? null : path.length === 1 ? ROOT : path.slice(0, -1);
        entry.shownAt = parent !== null && this.drawn.has(parent) ? now : now - this.options.morphMs;
        entry.mesh.visible = true;
        changed = true;
      }
      const t = Math.min(1, (now - entry.shownAt) / this.options.morphMs);
      entry.mesh.material.uniforms.uMorph.value = t;
      if (t < 1) morphing = true;
      triangles += entry.triangles;
      maxLevel = Math.max(maxLevel, pathLevel(path));
    }
    if (changed) this.tileVersion++;
    this.drawn = drawn;
    this.cache.trim();

    const s = this.stats;
    const l = this.loader.stats;
    const complete = this.isReady(ROOT) && selection.wanted.length === 0 && this.loader.pending === 0 && !morphing;
    Object.assign(s, {
      tilesLoaded: this.cache.size, tilesDrawn: drawn.size, trianglesDrawn: triangles,
      bytesReceived: l.bytes, requests: l.requests, requestsInFlight: this.loader.pending,
      requestsAborted: l.aborted, requestsFailed: l.failed, maxLevelDrawn: maxLevel,
      maxLeafLevelDrawn: maxLevel + this.depth, cacheBytes: this.cache.bytes, evictions: this.cache.evictions,
      complete, desiredTiles: selection.desired.size, wantedTiles: selection.wanted.length, rounds: l.rounds,
    });
    let ready = 0;
    for (const path of selection.desired.keys()) if (this.isReady(path)) ready++;
    s.progress = complete ? 1 : ready / Math.max(1, selection.desired.size);
    if (complete && s.viewMs === null) {
      s.viewMs = now - this.loadStart;
      if (!s.firstViewComplete) {
        s.firstViewComplete = true;
        s.firstViewMs = now;  // performance.now() counts from the navigation's start
      }
      if (s.lastError?.startsWith('Tile')) {
        s.lastError = null;
        this.onError(null);
      }
    }
    return changed || morphing;
  }

  // The path of the drawn tile under the pointer (client coordinates), or null.
  pathAt(clientX, clientY) {
    if (!this.planet) return null;
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new Vector2(((clientX - rect.left) / rect.width) * 2 - 1, -((clientY - rect.top) / rect.height) * 2 + 1);
    const raycaster = new Raycaster();
    raycaster.setFromCamera(ndc, this.camera);
    const ray = new Ray().copy(raycaster.ray);
    const hit = ray.intersectSphere(new Sphere(new Vector3(), this.controls.groundRadius), new Vector3());
    if (!hit) return null;
    const u = hit.normalize().toArray();
    const path = locate(u, (p) => !this.drawn.has(p) && pathLevel(p) < 30 && this.hasDrawnBelow(p), 30);
    return this.drawn.has(path) ? { path, level: pathLevel(path), leafLevel: pathLevel(path) + this.depth } : null;
  }

  hasDrawnBelow(path) {
    if (path === ROOT) return this.drawn.size > 0;
    for (const drawn of this.drawn) if (drawn !== ROOT && drawn.startsWith(path)) return true;
    return false;
  }

  // For tests: turns the view to look down on direction u, distance and tilt kept.
  lookAtDirection(u) {
    const dir = new Vector3().fromArray(u).normalize();
    this.controls.orientation.setFromUnitVectors(new Vector3(0, 0, 1), dir);
    this.controls.markChanged();
  }

  // For tests: the direction and height of the highest vertex of the tiles held (the deepest
  // tiles know the peaks best).
  highestPoint() {
    let best = { height: -Infinity, direction: null, path: null };
    const p = new Vector3();
    for (const path of this.cache.keys()) {
      const mesh = this.cache.peek(path).mesh;
      const positions = mesh.geometry.getAttribute('position');
      const heights = mesh.geometry.getAttribute('aHeight');
      const offset = mesh.material.uniforms.uHeightOffset.value;
      for (let i = 0; i < heights.count; i++) {
        const h = heights.getX(i) + offset;
        if (h <= best.height) continue;
        p.fromBufferAttribute(positions, i).add(mesh.position);
        best = { height: h, direction: p.clone().normalize().toArray(), path };
      }
    }
    return best;
  }

  // For tests: the eye's height above the surface held under it (castGround), and the eye's.
  clearance() {
    const eye = this.camera.position;
    const ground = this.castGround(eye.clone().normalize().toArray());
    return { eyeRadius: eye.length(), groundRadius: ground, clearance: eye.length() - ground, near: this.camera.near };
  }

  // For tests: renders the view and reads the frame back (RGBA rows, bottom row first).
  renderedPixels() {
    this.renderer.render(this.scene, this.camera);
    const gl = this.renderer.getContext();
    const width = gl.drawingBufferWidth;
    const height = gl.drawingBufferHeight;
    const pixels = new Uint8Array(width * height * 4);
    gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    return { width, height, pixels };
  }

  // For tests: how many of the canvas's pixels whose view ray meets the sphere 1 + sea level
  // (the rendered surface never dips below it: the sea is flattened there) show the background
  // colour instead of terrain or sea; sampled every 2nd pixel.
  backgroundBelowHorizon() {
    const { width, height, pixels } = this.renderedPixels();
    const sphere = new Sphere(new Vector3(), 1 + (this.planet?.sea_level ?? 0));
    const raycaster = new Raycaster();
    const ndc = new Vector2();
    let below = 0;
    let background = 0;
    for (let y = 0; y < height; y += 2) {
      for (let x = 0; x < width; x += 2) {
        ndc.set(((x + 0.5) / width) * 2 - 1, ((y + 0.5) / height) * 2 - 1);  // readPixels: y up
        raycaster.setFromCamera(ndc, this.camera);
        if (!raycaster.ray.intersectsSphere(sphere)) continue;
        below++;
        const i = 4 * (y * width + x);
        if (Math.abs(pixels[i] - 3) <= 4 && Math.abs(pixels[i + 1] - 5) <= 4 && Math.abs(pixels[i + 2] - 11) <= 4) background++;
      }
    }
    return { below, background };
  }

  // Fractions of the canvas's pixels that look like ocean, land and background, read right
  // after a render (for tests: a blank or black canvas has no ocean or land).
  sampleColors() {
    const { width, height, pixels } = this.renderedPixels();
    let ocean = 0;
    let land = 0;
    let background = 0;
    for (let i = 0; i < pixels.length; i += 4) {
      const r = pixels[i];
      const g = pixels[i + 1];
      const b = pixels[i + 2];
      if (Math.max(r, g, b) < 24) background++;
      else if (b > r + 20 && b > g) ocean++;
      else land++;
    }
    const n = width * height;
    return { width, height, ocean: ocean / n, land: land / n, background: background / n };
  }
}
