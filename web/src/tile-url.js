// URLs of the server's resources. Tile URLs are only ever built by filling in the planet's
// `urls.tile` / `urls.tile_with_skirts` templates (docs/api.md §4), which carry the planet's
// canonical parameters, so that every request is the canonical URL (no 301 round trip) for as
// long as the server's templates are. A server without `tile_with_skirts` (or a caller with a
// single template) gets skirts=1 appended; the server redirects that to its canonical
// spelling, which fetch follows.
import { ROOT } from './geometry.js';

// The paper's Fig. 9 planet. detail_level 0: the fine-scale schedule is off (docs/generation.md
// §5); detail_roughness is used, and sent, only when detail_level > 0.
export const DEFAULT_PLANET = Object.freeze({
  seed: '0', roughness: 0.65, variance: 0.1, water: 0.71113, detailLevel: 0, detailRoughness: 0.4,
});

// The panel's presets: planet parameters without the seed (docs/generation.md §5.1).
export const PRESETS = Object.freeze({
  fig9: Object.freeze({ label: 'Fig. 9 (paper)', roughness: 0.65, variance: 0.1, water: 0.71113, detailLevel: 0, detailRoughness: 0.4 }),
  ground: Object.freeze({ label: 'Ground (detail level 9, 0.4)', roughness: 0.65, variance: 0.1, water: 0.71113, detailLevel: 9, detailRoughness: 0.4 }),
});

// The preset a planet's parameters match, or null.
export function presetOf(planet) {
  for (const [name, p] of Object.entries(PRESETS)) {
    if (p.roughness === planet.roughness && p.variance === planet.variance && p.water === planet.water &&
      p.detailLevel === (planet.detailLevel ?? 0) &&
      (p.detailLevel === 0 || p.detailRoughness === planet.detailRoughness)) return name;
  }
  return null;
}

export function planetUrl({ seed, roughness, variance, water, detailLevel = 0, detailRoughness = DEFAULT_PLANET.detailRoughness }) {
  const params = [];
  // Alphabetical and without defaults: canonical in most cases (numbers may still be spelled
  // differently from the server's shortest form; a redirect then costs one round trip, once).
  if (detailLevel !== 0) {
    params.push(`detail_level=${detailLevel}`);
    if (detailRoughness !== DEFAULT_PLANET.detailRoughness) params.push(`detail_roughness=${detailRoughness}`);
  }
  if (roughness !== DEFAULT_PLANET.roughness) params.push(`roughness=${roughness}`);
  if (variance !== DEFAULT_PLANET.variance) params.push(`variance=${variance}`);
  if (water !== DEFAULT_PLANET.water) params.push(`water=${water}`);
  return `/v1/planets/${seed}${params.length ? `?${params.join('&')}` : ''}`;
}

// Fills in {path}, {format} and {depth}. `urls` is the planet's `urls` object — its
// `tile_with_skirts` template is used for tiles with skirts, so the result is canonical for any
// planet — or a single tile template (then skirts=1 is appended unless it has it already).
// The root (the whole planet) has no skirts.
export function tileUrl(urls, { path, format, depth, skirts }) {
  const useSkirts = skirts && path !== ROOT ? 1 : 0;
  const single = typeof urls === 'string';
  const template = !single && useSkirts && urls.tile_with_skirts ? urls.tile_with_skirts : single ? urls : urls.tile;
  const values = { path, format, depth: String(depth) };
  let url = template.replace(/\{(\w+)\}/g, (whole, name) => (name in values ? values[name] : whole));
  const hasSkirts = /[?&]skirts=1(&|$)/.test(template);
  if (!hasSkirts && useSkirts) url += `${url.includes('?') ? '&' : '?'}skirts=1`;
  return url;
}

// Accepts only what the server accepts: a decimal uint64 seed and numbers in range.
export function validatePlanet({ seed, roughness, variance, water, detailLevel = 0, detailRoughness = DEFAULT_PLANET.detailRoughness }) {
  const errors = [];
  if (!/^\d{1,20}$/.test(seed) || BigInt(seed) > 0xffffffffffffffffn) errors.push('seed must be an integer 0 … 2^64 − 1');
  if (!(roughness > 0 && roughness <= 1)) errors.push('roughness must be in (0, 1]');
  if (!(variance > 0 && variance <= 1)) errors.push('variance must be in (0, 1]');
  if (!(water >= 0 && water <= 1)) errors.push('water fraction must be in [0, 1]');
  if (!(Number.isInteger(detailLevel) && detailLevel >= 0 && detailLevel <= 30)) errors.push('detail level must be an integer 0 … 30 (0: off)');
  if (!(detailRoughness > 0 && detailRoughness <= 1)) errors.push('detail roughness must be in (0, 1]');
  return errors;
}
