// The terrain shader: geomorphing, the sea flattened to the sphere 1 + sea level, elevation
// colours of the paper's Fig. 9 (the palette of proto/palette.h, by height relative to the sea
// level), lighting with the tiles' continuous normals, and the tile-level debug colouring.
//
// Close to the ground the palette turns into materials by slope and altitude: rock where the
// slope is steep (from ~30° to ~45°), snow high up on gentle slopes only, sand on gentle ground
// just above the sea; from orbit (fragments more than ~0.2 planet radii away) it is the plain
// Fig. 9 palette. Lighting fades from the orbit's fixed light to a low sun (35° above the local
// horizon, from the upper left of the view) plus sky light by slope, so relief reads at every
// scale, also looking along the ground towards the horizon.
//
// Precision: positions are relative to the tile's origin and heights to its minimum, so the
// per-vertex arithmetic is on small numbers and deep tiles stay exact in f32; the model-view
// matrix is composed in f64 by three.js, which keeps the camera-relative translation small.
import { Color, ShaderMaterial, Vector3 } from 'three';

const vertexShader = /* glsl */ `
#include <common>
#include <logdepthbuf_pars_vertex>
attribute float aHeight;      // height - uHeightOffset
attribute float aMorphDelta;  // morph height - height for the vertices that morph, else 0
attribute float aBorder;      // 1 on the tile's border (and its skirt)
uniform vec3 uOrigin;         // the tile's origin (f32: used for directions only)
uniform float uHeightOffset;
uniform float uSeaRelative;   // sea level - uHeightOffset
uniform float uMorph;         // 0: where the parent tile has the surface, 1: this tile's own
varying float vHeight;
varying float vWater;
varying float vBorder;
varying vec3 vNormal;
varying vec3 vUp;
varying vec3 vViewPosition;
void main() {
  float shown = aHeight + (1.0 - uMorph) * aMorphDelta;
  float target = max(shown, uSeaRelative);
  vec3 world = uOrigin + position;
  float radius = 1.0 + uHeightOffset + aHeight;
  // Move the vertex radially from its height to the target height.
  vec3 p = position + world * ((target - aHeight) / radius);
  vWater = shown < uSeaRelative ? 1.0 : 0.0;
  vHeight = uHeightOffset + shown;
  vBorder = aBorder;
  vec3 n = vWater > 0.5 ? normalize(world) : normal;
  vNormal = normalize(normalMatrix * n);
  vUp = normalize(normalMatrix * normalize(world));
  vec4 mv = modelViewMatrix * vec4(p, 1.0);
  vViewPosition = -mv.xyz;
  gl_Position = projectionMatrix * mv;
  #include <logdepthbuf_vertex>
}
`;

const fragmentShader = /* glsl */ `
#include <common>
#include <logdepthbuf_pars_fragment>
uniform float uSeaLevel;
uniform float uMinHeight;
uniform float uMaxHeight;
uniform vec3 uLightDirection;  // view space, towards the light
uniform float uLevelMix;
uniform vec3 uLevelColor;
varying float vHeight;
varying float vWater;
varying float vBorder;
varying vec3 vNormal;
varying vec3 vUp;
varying vec3 vViewPosition;

// proto/palette.h ElevationColour, in sRGB.
vec3 palette(float h) {
  if (h < uSeaLevel) {
    float depth = (uSeaLevel - h) / max(uSeaLevel - uMinHeight, 1e-12);
    if (depth < 0.06) return mix(vec3(0.20, 0.45, 0.72), vec3(0.07, 0.22, 0.55), depth / 0.06);
    return mix(vec3(0.07, 0.22, 0.55), vec3(0.03, 0.10, 0.36), min(1.0, (depth - 0.06) / (0.45 - 0.06)));
  }
  float t = (h - uSeaLevel) / max(uMaxHeight - uSeaLevel, 1e-12);
  if (t < 0.025) return vec3(0.86, 0.80, 0.58);
  if (t < 0.28) return mix(vec3(0.25, 0.55, 0.20), vec3(0.33, 0.52, 0.20), (t - 0.025) / (0.28 - 0.025));
  if (t < 0.52) return mix(vec3(0.45, 0.48, 0.24), vec3(0.50, 0.42, 0.25), (t - 0.28) / (0.52 - 0.28));
  if (t < 0.74) return mix(vec3(0.48, 0.40, 0.33), vec3(0.56, 0.52, 0.49), (t - 0.52) / (0.74 - 0.52));
  return vec3(0.96, 0.97, 1.00);
}

vec3 toLinear(vec3 c) {
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(0.04045, c));
}

const vec3 ROCK = vec3(0.42, 0.38, 0.34);
const vec3 DARK_ROCK = vec3(0.27, 0.25, 0.23);
const vec3 SNOW = vec3(0.95, 0.96, 0.98);
const vec3 SAND = vec3(0.84, 0.78, 0.58);

// Materials by slope (c: cosine of the slope angle) and altitude t (0 at the sea, 1 at the
// planet's highest point), over the Fig. 9 colour base.
vec3 ground(vec3 base, float c, float t) {
  float rock = 1.0 - smoothstep(0.71, 0.87, c);            // 45° .. 30°
  vec3 rockColor = mix(ROCK, DARK_ROCK, 1.0 - smoothstep(0.3, 0.71, c));
  vec3 color = mix(base, rockColor, rock);
  float snow = smoothstep(0.56, 0.70, t + 0.12 * (c - 0.9)) * smoothstep(0.75, 0.9, c);
  color = mix(color, SNOW, snow);
  float sand = (1.0 - smoothstep(0.012, 0.03, t)) * smoothstep(0.9, 0.97, c);
  return mix(color, SAND, sand);
}

void main() {
  #include <logdepthbuf_fragment>
  vec3 n = normalize(vNormal);
  vec3 up = normalize(vUp);
  float c = dot(n, up);
  // 1 up close, 0 from orbit: the palette and light of Fig. 9 there.
  float near = 1.0 - smoothstep(0.02, 0.2, length(vViewPosition));
  vec3 paletteColor = palette(vHeight);
  if (vWater < 0.5 && near > 0.0) {
    float t = (vHeight - uSeaLevel) / max(uMaxHeight - uSeaLevel, 1e-12);
    paletteColor = mix(paletteColor, ground(paletteColor, c, t), near);
  }
  vec3 base = toLinear(paletteColor);
  // A low sun over the local horizon, from the view's upper left.
  vec3 side = vec3(-0.6, 0.8, 0.0);
  side = side - up * dot(side, up);
  side = dot(side, side) > 1e-8 ? normalize(side) : vec3(1.0, 0.0, 0.0);
  vec3 sun = normalize(up * 0.57 + side * 0.82);
  vec3 light = normalize(mix(uLightDirection, sun, near));
  float diffuse = max(dot(n, light), 0.0);
  float sky = 0.5 + 0.5 * c;  // sky light: gentle slopes see more of it
  vec3 color = base * (mix(0.12, 0.06 + 0.16 * sky, near) + 0.95 * diffuse);
  if (vWater > 0.5) {
    vec3 halfway = normalize(uLightDirection + normalize(vViewPosition));
    color += vec3(0.06) * pow(max(dot(n, halfway), 0.0), 200.0);
  }
  if (uLevelMix > 0.0) {
    color = mix(color, uLevelColor * (0.25 + 0.75 * diffuse), uLevelMix);
    color *= 1.0 - 0.7 * smoothstep(0.55, 0.95, vBorder);
  }
  gl_FragColor = vec4(color, 1.0);
  #include <colorspace_fragment>
}
`;

// Uniforms every tile shares (the same objects, so one update reaches all tiles).
export function createSharedUniforms() {
  return {
    uSeaLevel: { value: 0 },
    uMinHeight: { value: -0.05 },
    uMaxHeight: { value: 0.05 },
    uLightDirection: { value: new Vector3(-0.45, 0.55, 0.7).normalize() },
    uLevelMix: { value: 0 },
  };
}

export function setPlanetUniforms(shared, planet) {
  shared.uSeaLevel.value = planet.sea_level;
  shared.uMinHeight.value = planet.min_height;
  shared.uMaxHeight.value = planet.max_height;
}

const levelColor = (level) => new Color().setHSL((level * 0.137) % 1, 0.75, 0.5);

export function createTileMaterial(shared, { origin, heightOffset, seaLevel, level, wireframe }) {
  return new ShaderMaterial({
    vertexShader,
    fragmentShader,
    wireframe,
    uniforms: {
      ...shared,
      uOrigin: { value: new Vector3().fromArray(origin) },
      uHeightOffset: { value: heightOffset },
      uSeaRelative: { value: seaLevel - heightOffset },
      uMorph: { value: 1 },
      uLevelColor: { value: levelColor(level) },
    },
  });
}
