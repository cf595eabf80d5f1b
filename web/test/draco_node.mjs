// Helpers for the glTF tests in node: a synchronous stand-in for three.js's DRACOLoader (whose
// worker pool needs a browser) built on the draco3d decoder module, and the FNV-1a digest of
// tests/data/*/README.md. Not a test file itself: it only exports.
import draco3d from 'draco3d';
import { BufferAttribute, BufferGeometry } from 'three';

const DRACO_TYPES = {
  Float32Array: 'DT_FLOAT32',
  Int8Array: 'DT_INT8',
  Int16Array: 'DT_INT16',
  Int32Array: 'DT_INT32',
  Uint8Array: 'DT_UINT8',
  Uint16Array: 'DT_UINT16',
  Uint32Array: 'DT_UINT32',
};

// Decodes Draco bytes to { numPoints, attributes: { name: { array, itemSize } }, index } taking
// the attributes by unique id, as glTF's KHR_draco_mesh_compression does.
export function decodeDraco(draco, bytes, attributeIds, attributeTypes) {
  const array = new Int8Array(bytes.buffer ?? bytes, bytes.byteOffset ?? 0, bytes.byteLength);
  const decoder = new draco.Decoder();
  const mesh = new draco.Mesh();
  try {
    if (decoder.GetEncodedGeometryType(array) !== draco.TRIANGULAR_MESH) {
      throw new Error('not a Draco triangle mesh');
    }
    const status = decoder.DecodeArrayToMesh(array, array.byteLength, mesh);
    if (!status.ok() || mesh.ptr === 0) throw new Error(`Draco: ${status.error_msg()}`);
    const numPoints = mesh.num_points();
    const attributes = {};
    for (const [name, id] of Object.entries(attributeIds)) {
      const attribute = decoder.GetAttributeByUniqueId(mesh, id);
      if (!attribute || attribute.ptr === 0) throw new Error(`no Draco attribute ${id}`);
      const TypedArray = globalThis[attributeTypes[name] ?? 'Float32Array'];
      const itemSize = attribute.num_components();
      const byteLength = numPoints * itemSize * TypedArray.BYTES_PER_ELEMENT;
      const ptr = draco._malloc(byteLength);
      decoder.GetAttributeDataArrayForAllPoints(
        mesh, attribute, draco[DRACO_TYPES[TypedArray.name]], byteLength, ptr);
      const values = new TypedArray(draco.HEAPU8.buffer, ptr, numPoints * itemSize).slice();
      draco._free(ptr);
      attributes[name] = { array: values, itemSize };
    }
    const numIndices = mesh.num_faces() * 3;
    const ptr = draco._malloc(numIndices * 4);
    decoder.GetTrianglesUInt32Array(mesh, numIndices * 4, ptr);
    const index = new Uint32Array(draco.HEAPU8.buffer, ptr, numIndices).slice();
    draco._free(ptr);
    return { numPoints, attributes, index };
  } finally {
    draco.destroy(mesh);
    draco.destroy(decoder);
  }
}

// What GLTFLoader's KHR_draco_mesh_compression extension calls (three r187): preload() and
// decodeDracoFile(buffer, onLoad, attributeIDs, attributeTypes, colorSpace, onError).
export async function createNodeDracoLoader() {
  const draco = await draco3d.createDecoderModule({});
  return {
    draco,
    preload() {
      return this;
    },
    decodeDracoFile(buffer, onLoad, attributeIds, attributeTypes, _colorSpace, onError) {
      let geometry;
      try {
        const decoded = decodeDraco(draco, new Uint8Array(buffer), attributeIds, attributeTypes);
        geometry = new BufferGeometry();
        for (const [name, { array, itemSize }] of Object.entries(decoded.attributes)) {
          geometry.setAttribute(name, new BufferAttribute(array, itemSize));
        }
        geometry.setIndex(new BufferAttribute(decoded.index, 1));
      } catch (error) {
        onError(error);
        return Promise.resolve();
      }
      onLoad(geometry);
      return Promise.resolve();
    },
    dispose() {},
  };
}

// FNV-1a 64 over little-endian bytes, as the golden expectations use.
export class Fnv {
  constructor() {
    this.h = 0xcbf29ce484222325n;
  }
  bytes(u8) {
    for (const b of u8) this.h = ((this.h ^ BigInt(b)) * 0x100000001b3n) & 0xffffffffffffffffn;
  }
  float64(v) {
    this.bytes(new Uint8Array(new Float64Array([v]).buffer));
  }
  float32(v) {
    this.bytes(new Uint8Array(new Float32Array([v]).buffer));
  }
  uint32(v) {
    this.bytes(new Uint8Array(new Uint32Array([v]).buffer));
  }
  hex() {
    return this.h.toString(16).padStart(16, '0');
  }
}
