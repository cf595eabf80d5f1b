// Camera controls for a planet seen from orbit down to a few metres: the camera looks at a
// target point on the ground sphere from `distance` away, tilted towards the horizon by `tilt`.
// Speeds scale with the distance, so a drag moves the ground under the pointer alike at every
// zoom. The orientation is a quaternion (local east, north, up → planet frame): no poles.
//
//   mouse: left drag pans, right drag (or shift + drag) tilts and turns, wheel zooms
//   touch: one finger pans, two fingers pinch to zoom, twist to turn, move up/down to tilt
//   keys:  arrows / WASD pan, + / − (or PageUp / PageDown) zoom, Q / E turn, R / F tilt
import { Quaternion, Vector3 } from 'three';

export const MIN_DISTANCE = 2e-8;
// The least height of the eye above the ground under it, planet radii (~6 cm on Earth's scale).
export const MIN_CLEARANCE = 1e-8;
export const MAX_DISTANCE = 8;
const MAX_TILT = 1.45;
const X = new Vector3(1, 0, 0);
const Y = new Vector3(0, 1, 0);
const Z = new Vector3(0, 0, 1);

export class GlobeControls {
  constructor(element, camera) {
    this.element = element;
    this.camera = camera;
    this.orientation = new Quaternion().setFromAxisAngle(X, -0.35);
    this.distance = 2.4;
    this.tilt = 0;
    this.groundRadius = 1;
    this.altitude = Infinity;  // of the eye above the ground under it, after the last update
    this.placePending = false;
    this.keys = new Set();
    this.pointers = new Map();
    this.changed = true;
    this.onChange = () => {};
    this.listen();
  }

  // The view as plain numbers, for the URL.
  getState() {
    const q = this.orientation;
    return { q: [q.x, q.y, q.z, q.w], distance: this.distance, tilt: this.tilt };
  }

  setState({ q, distance, tilt }) {
    if (q?.length === 4 && q.every(Number.isFinite)) this.orientation.set(...q).normalize();
    if (Number.isFinite(distance)) this.distance = Math.min(MAX_DISTANCE, Math.max(MIN_DISTANCE, distance));
    if (Number.isFinite(tilt)) this.tilt = Math.min(MAX_TILT, Math.max(0, tilt));
    this.markChanged();
  }

  // The ground may have changed (new tiles): place the camera again at the next update; that
  // counts as a change of the view only if the eye has to move.
  placeAgain() {
    this.placePending = true;
  }

  markChanged() {
    this.changed = true;
    this.onChange();
  }

  // Ground angle per screen pixel at the target.
  radiansPerPixel() {
    const fov = (this.camera.fov * Math.PI) / 180;
    return (2 * Math.tan(fov / 2) * this.distance) / (this.element.clientHeight || 1) / this.groundRadius;
  }

  // Drags the ground by (dx, dy) screen pixels: right moves the target west, down north.
  pan(dxPixels, dyPixels) {
    const a = this.radiansPerPixel();
    const east = new Quaternion().setFromAxisAngle(Y, -dxPixels * a);
    const north = new Quaternion().setFromAxisAngle(X, -dyPixels * a);
    this.orientation.multiply(east).multiply(north).normalize();
    this.markChanged();
  }

  turn(radians) {
    this.orientation.multiply(new Quaternion().setFromAxisAngle(Z, radians)).normalize();
    this.markChanged();
  }

  tiltBy(radians) {
    this.tilt = Math.min(MAX_TILT, Math.max(0, this.tilt + radians));
    this.markChanged();
  }

  // Zooms by `factor` of the distance to the target (on the ground), so the speed falls with the
  // distance; zooming in also slows as the eye nears the ground under it (it may come at most
  // halfway down per step).
  zoom(factor) {
    let next = this.distance * factor;
    if (factor < 1 && Number.isFinite(this.altitude) && this.altitude < this.distance) {
      next = Math.max(next, this.distance - 0.5 * this.altitude);
    }
    this.distance = Math.min(MAX_DISTANCE, Math.max(MIN_DISTANCE, next));
    this.markChanged();
  }

  // The direction from the planet's centre to the target.
  targetDirection(out = new Vector3()) {
    return out.copy(Z).applyQuaternion(this.orientation);
  }

  // Where the ground is (1 + the highest surface known under the target, from the viewer); it
  // follows new values smoothly so that finer tiles arriving do not make the camera jump.
  // groundAt(direction) is the same for any direction: the camera stays above it too.
  update(seconds, groundRadius, groundAt = () => groundRadius) {
    const k = Math.min(1, seconds * 6);
    if (Math.abs(groundRadius - this.groundRadius) > 1e-15) {
      this.groundRadius += (groundRadius - this.groundRadius) * (this.changed ? 1 : k);
      this.changed = true;
    }
    this.applyKeys(seconds);
    if (!this.changed && !this.placePending) return false;
    // Placed again only because the ground may have risen: that is a move only if the eye moved
    // (a still view keeps the cut it is loading).
    const placedOnly = !this.changed;
    const before = this.camera.position.clone();
    this.changed = false;
    this.placePending = false;
    const north = Y.clone().applyQuaternion(this.orientation);
    const up = Z.clone().applyQuaternion(this.orientation);
    const target = up.clone().multiplyScalar(this.groundRadius);
    const back = up.clone().multiplyScalar(Math.cos(this.tilt)).addScaledVector(north, -Math.sin(this.tilt));
    const camera = this.camera;
    camera.position.copy(target).addScaledVector(back, this.distance);
    // Tilted low over mountains, the camera could end up inside one: keep it a clearance above
    // the ground under it (the surface the viewer holds there, groundAt).
    const ground = groundAt(camera.position.clone().normalize().toArray());
    const lowest = ground + Math.max(MIN_CLEARANCE, this.distance * 0.02);
    if (camera.position.length() < lowest) camera.position.setLength(lowest);
    this.altitude = camera.position.length() - ground;
    camera.up.copy(north).multiplyScalar(Math.cos(this.tilt)).addScaledVector(up, Math.sin(this.tilt));
    camera.lookAt(target);
    // Depth range: the near plane follows the altitude above the ground (nothing is nearer than
    // a fraction of it, so nothing is clipped even at the finest level), the far plane beyond
    // the horizon (log depth buffer).
    const r = camera.position.length();
    camera.near = Math.max(1e-11, Math.min(this.distance * 1e-3, this.altitude * 0.1));
    camera.far = Math.sqrt(Math.max(r * r - 1, 0)) + 1.2 + this.distance;
    camera.updateProjectionMatrix();
    camera.updateMatrixWorld(true);
    return !placedOnly || camera.position.distanceTo(before) > 1e-3 * this.altitude;
  }

  applyKeys(seconds) {
    if (this.keys.size === 0) return;
    const step = 0.6 * seconds * (this.element.clientHeight || 500);
    const has = (...names) => names.some((n) => this.keys.has(n));
    if (has('ArrowLeft', 'a')) this.pan(step, 0);
    if (has('ArrowRight', 'd')) this.pan(-step, 0);
    if (has('ArrowUp', 'w')) this.pan(0, step);
    if (has('ArrowDown', 's')) this.pan(0, -step);
    if (has('+', '=', 'PageUp')) this.zoom(Math.exp(-1.5 * seconds));
    if (has('-', '_', 'PageDown')) this.zoom(Math.exp(1.5 * seconds));
    if (has('q')) this.turn(-1.2 * seconds);
    if (has('e')) this.turn(1.2 * seconds);
    if (has('r')) this.tiltBy(0.8 * seconds);
    if (has('f')) this.tiltBy(-0.8 * seconds);
  }

  listen() {
    const el = this.element;
    el.style.touchAction = 'none';
    el.addEventListener('contextmenu', (e) => e.preventDefault());
    el.addEventListener('wheel', (e) => {
      e.preventDefault();
      const lines = e.deltaMode === 1 ? 33 : e.deltaMode === 2 ? 400 : 1;
      this.zoom(Math.exp(Math.max(-2, Math.min(2, e.deltaY * lines * 0.002))));
    }, { passive: false });
    el.addEventListener('pointerdown', (e) => {
      el.setPointerCapture(e.pointerId);
      this.pointers.set(e.pointerId, { x: e.clientX, y: e.clientY, button: e.button, shift: e.shiftKey });
    });
    el.addEventListener('pointermove', (e) => this.pointerMove(e));
    const up = (e) => this.pointers.delete(e.pointerId);
    el.addEventListener('pointerup', up);
    el.addEventListener('pointercancel', up);
    const typing = () => ['INPUT', 'SELECT', 'TEXTAREA'].includes(document.activeElement?.tagName);
    window.addEventListener('keydown', (e) => {
      if (typing() || e.ctrlKey || e.metaKey || e.altKey) return;
      const key = e.key.length === 1 ? e.key.toLowerCase() : e.key;
      this.keys.add(key);
      if (key.startsWith('Arrow') || key.startsWith('Page')) e.preventDefault();
      this.markChanged();
    });
    window.addEventListener('keyup', (e) => this.keys.delete(e.key.length === 1 ? e.key.toLowerCase() : e.key));
    window.addEventListener('blur', () => this.keys.clear());
  }

  pointerMove(e) {
    const p = this.pointers.get(e.pointerId);
    if (!p) return;
    if (this.pointers.size === 1) {
      const dx = e.clientX - p.x;
      const dy = e.clientY - p.y;
      if (p.button === 2 || p.shift) {
        this.turn(dx * 0.005);
        this.tiltBy(dy * 0.005);
      } else {
        this.pan(dx, dy);
      }
    } else if (this.pointers.size === 2) {
      const [a, b] = [...this.pointers.values()];
      const other = a === p ? b : a;
      const before = Math.hypot(p.x - other.x, p.y - other.y);
      const after = Math.hypot(e.clientX - other.x, e.clientY - other.y);
      if (before > 0 && after > 0) this.zoom(before / after);
      const angleBefore = Math.atan2(p.y - other.y, p.x - other.x);
      const angleAfter = Math.atan2(e.clientY - other.y, e.clientX - other.x);
      this.turn(angleAfter - angleBefore);
      this.tiltBy(((e.clientY - p.y) / 2) * 0.005);
    }
    p.x = e.clientX;
    p.y = e.clientY;
  }
}
