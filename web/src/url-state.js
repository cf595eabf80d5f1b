// The viewer's state in the URL's hash, so that a view can be shared:
//   #seed=0&roughness=0.65&variance=0.1&water=0.71113[&detail_level=9&detail_roughness=0.4]
//    &format=glb&view=qx,qy,qz,qw,distance,tilt
//    &wireframe=1&levels=1&sse=2&edge=3&tiles=160&adaptive=0&depth=6
// Every key is optional; absent keys take the defaults (the paper's Fig. 9 planet).
import { DEFAULT_PLANET } from './tile-url.js';

const number = (value, fallback) => {
  const n = Number(value);
  return value !== null && value !== '' && Number.isFinite(n) ? n : fallback;
};

export function parseState(hash) {
  const p = new URLSearchParams(hash.replace(/^#/, ''));
  const view = (p.get('view') ?? '').split(',').map(Number);
  return {
    planet: {
      seed: /^\d+$/.test(p.get('seed') ?? '') ? BigInt(p.get('seed')).toString() : DEFAULT_PLANET.seed,
      roughness: number(p.get('roughness'), DEFAULT_PLANET.roughness),
      variance: number(p.get('variance'), DEFAULT_PLANET.variance),
      water: number(p.get('water'), DEFAULT_PLANET.water),
      detailLevel: number(p.get('detail_level'), DEFAULT_PLANET.detailLevel),
      detailRoughness: number(p.get('detail_roughness'), DEFAULT_PLANET.detailRoughness),
    },
    options: {
      ...(['glb', 'fpt'].includes(p.get('format')) ? { format: p.get('format') } : {}),
      ...(p.has('wireframe') ? { wireframe: p.get('wireframe') === '1' } : {}),
      ...(p.has('levels') ? { levels: p.get('levels') === '1' } : {}),
      ...(p.has('sse') ? { maxScreenError: number(p.get('sse'), 1) } : {}),
      ...(p.has('edge') ? { minLeafPixels: number(p.get('edge'), 2) } : {}),
      ...(p.has('tiles') ? { maxTiles: number(p.get('tiles'), 160) } : {}),
      ...(p.has('adaptive') ? { adaptiveTiles: p.get('adaptive') !== '0' } : {}),
      ...(p.has('depth') ? { depth: number(p.get('depth'), 0) } : {}),
    },
    view: view.length === 6 && view.every(Number.isFinite)
      ? { q: view.slice(0, 4), distance: view[4], tilt: view[5] }
      : null,
  };
}

export function formatState({ planet, options, view }) {
  const p = new URLSearchParams();
  p.set('seed', planet.seed);
  p.set('roughness', String(planet.roughness));
  p.set('variance', String(planet.variance));
  p.set('water', String(planet.water));
  if (planet.detailLevel) {
    p.set('detail_level', String(planet.detailLevel));
    p.set('detail_roughness', String(planet.detailRoughness));
  }
  p.set('format', options.format);
  if (options.wireframe) p.set('wireframe', '1');
  if (options.levels) p.set('levels', '1');
  for (const [key, name] of [['maxScreenError', 'sse'], ['minLeafPixels', 'edge'], ['maxTiles', 'tiles'], ['depth', 'depth']]) {
    if (options.explicit?.has(key)) p.set(name, String(options[key]));
  }
  if (options.explicit?.has('adaptiveTiles')) p.set('adaptive', options.adaptiveTiles ? '1' : '0');
  if (view) {
    const q = view.q.map((x) => x.toFixed(7));
    p.set('view', [...q, view.distance.toPrecision(6), view.tilt.toFixed(4)].join(','));
  }
  return `#${p.toString().replace(/%2C/g, ',')}`;
}
