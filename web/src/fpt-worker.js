// Decodes fpt tiles off the main thread (web/src/fpt.js) into the typed arrays a tile mesh
// needs: positions relative to the tile's centre in f32 (deep tiles keep their precision),
// heights relative to the tile's minimum, the morph offsets and border flags. Buffers are
// transferred, not copied.
import { decodeFpt } from './fpt.js';
import { tileExtras } from './tile-attributes.js';

self.onmessage = (event) => {
  const { id, bytes } = event.data;
  try {
    const tile = decodeFpt(new Uint8Array(bytes));
    const f = tile.facts;
    const count = tile.heights.length;
    const origin = f.center;
    const position = new Float32Array(3 * count);
    for (let i = 0; i < count; i++) {
      for (let k = 0; k < 3; k++) position[3 * i + k] = tile.positions[3 * i + k] - origin[k];
    }
    const heightOffset = f.minHeight;
    const height = new Float32Array(count);
    for (let i = 0; i < count; i++) height[i] = tile.heights[i] - heightOffset;
    const { morphDelta, border } = tileExtras({
      isRoot: f.path.length === 0, depth: f.depth, count, height: tile.heights, morphHeight: tile.morphHeights,
    });
    const index = count <= 65535 ? Uint16Array.from(tile.indices) : tile.indices;
    const facts = {
      center: f.center, radius: f.radius, minHeight: f.minHeight, maxHeight: f.maxHeight,
      geometricError: f.geometricError, depth: f.depth, skirts: f.skirts,
    };
    const result = { id, facts, origin, heightOffset, position, normal: tile.normals, height, morphDelta, border, index };
    self.postMessage(result, [position.buffer, tile.normals.buffer, height.buffer, morphDelta.buffer, border.buffer, index.buffer]);
  } catch (error) {
    self.postMessage({ id, error: String(error?.message ?? error) });
  }
};
