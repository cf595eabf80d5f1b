// A decoded tile (decode-glb.js, fpt-worker.js) as a three.js mesh with the terrain material.
import { BufferAttribute, BufferGeometry, Mesh } from 'three';

import { pathLevel } from './geometry.js';
import { createTileMaterial } from './planet-material.js';

export function createTileMesh(path, tile, shared, { seaLevel, wireframe }) {
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(tile.position, 3));
  geometry.setAttribute('normal', new BufferAttribute(tile.normal, 3));
  geometry.setAttribute('aHeight', new BufferAttribute(tile.height, 1));
  geometry.setAttribute('aMorphDelta', new BufferAttribute(tile.morphDelta, 1));
  geometry.setAttribute('aBorder', new BufferAttribute(tile.border, 1));
  geometry.setIndex(new BufferAttribute(tile.index, 1));
  const material = createTileMaterial(shared, {
    origin: tile.origin, heightOffset: tile.heightOffset, seaLevel, level: pathLevel(path), wireframe,
  });
  const mesh = new Mesh(geometry, material);
  mesh.position.fromArray(tile.origin);
  mesh.frustumCulled = false;  // the LOD selection culls tiles itself
  mesh.matrixAutoUpdate = false;
  mesh.updateMatrix();
  mesh.visible = false;
  mesh.name = path;
  const bytes = [tile.position, tile.normal, tile.height, tile.morphDelta, tile.border, tile.index]
    .reduce((sum, array) => sum + array.byteLength, 0);
  return { mesh, bytes, triangles: tile.index.length / 3 };
}

export function disposeTileMesh(mesh) {
  mesh.geometry.dispose();
  mesh.material.dispose();
}
