// glb tiles through three.js: GLTFLoader parses the container and JSON on the main thread (a
// tile's JSON is ~2 kB) and DRACOLoader decodes the Draco mesh in its own web workers, with
// three's WebAssembly decoder for glTF (DRACO_GLTF_CONFIG), which the build copies from npm.
import { DRACO_GLTF_CONFIG, DRACOLoader } from 'three/examples/jsm/loaders/DRACOLoader.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

import { tileExtras } from './tile-attributes.js';

export class GlbDecoder {
  constructor(workers = 2) {
    this.draco = new DRACOLoader();
    this.draco.setDecoderPath(DRACO_GLTF_CONFIG);
    this.draco.setWorkerLimit(workers);
    this.draco.preload();
    this.loader = new GLTFLoader();
    this.loader.setDRACOLoader(this.draco);
  }

  // Resolves to the same shape as fpt-worker.js's result.
  async decode(bytes) {
    const gltf = await this.loader.parseAsync(bytes, '');
    const extras = gltf.parser.json.asset.extras;
    let mesh = null;
    gltf.scene.traverse((o) => {
      if (o.isMesh) mesh = o;
    });
    if (!mesh || !extras) throw new Error('glb: no tile mesh or facts in the file');
    const g = mesh.geometry;
    const a = g.attributes;
    for (const name of ['position', 'normal', '_height', '_morph_height', '_index']) {
      if (!a[name]) throw new Error(`glb: the tile has no ${name} attribute`);
    }
    mesh.material.dispose();
    const count = a.position.count;
    const canonicalIndex = a._index.array;
    const { morphDelta, border } = tileExtras({
      isRoot: extras.path === '', depth: extras.depth, count,
      height: a._height.array, morphHeight: a._morph_height.array, canonical: (i) => canonicalIndex[i],
    });
    return {
      facts: {
        center: extras.center, radius: extras.radius, minHeight: extras.min_height, maxHeight: extras.max_height,
        geometricError: extras.geometric_error, depth: extras.depth, skirts: extras.skirts,
      },
      origin: mesh.position.toArray(),
      heightOffset: extras.height_offset,
      position: a.position.array,
      normal: a.normal.array,
      height: a._height.array,
      morphDelta,
      border,
      index: g.index.array,
      canonicalIndex,
    };
  }

  dispose() {
    this.draco.dispose();
  }
}
