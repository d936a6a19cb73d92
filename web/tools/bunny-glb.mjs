// Converts the Stanford bunny of the `bunny` npm package (Mikola Lysenko's mesh of
// the Stanford 3D Scanning Repository's scan, public domain) into the course's
// bundled sample, lessons/models/bunny.glb: one indexed triangle primitive, its
// positions as the package has them (glTF is Y-up, as they are). Run once from web/:
//   node tools/bunny-glb.mjs
// The GLB is committed, so neither a build nor a test needs this script.
import { createRequire } from 'node:module';
import { writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const bunny = createRequire(import.meta.url)('bunny');
const positions = new Float32Array(bunny.positions.flat());
const indices = new Uint16Array(bunny.cells.flat());
if (bunny.positions.length > 65535) throw new Error('too many vertices for 16-bit indices');

const min = [0, 1, 2].map((k) => Math.min(...bunny.positions.map((p) => Math.fround(p[k]))));
const max = [0, 1, 2].map((k) => Math.max(...bunny.positions.map((p) => Math.fround(p[k]))));
const pad4 = (n) => (n + 3) & ~3;
const posBytes = positions.byteLength;
const idxOffset = pad4(posBytes);
const binLength = pad4(idxOffset + indices.byteLength);

const json = {
  asset: { version: '2.0', generator: 'shadowlab web/tools/bunny-glb.mjs' },
  extras: { source: 'npm bunny 1.0.1 (Stanford 3D Scanning Repository), public domain' },
  scene: 0,
  scenes: [{ nodes: [0] }],
  nodes: [{ mesh: 0, name: 'bunny' }],
  meshes: [{ name: 'bunny', primitives: [{ attributes: { POSITION: 0 }, indices: 1, mode: 4 }] }],
  accessors: [
    { bufferView: 0, componentType: 5126, count: bunny.positions.length, type: 'VEC3', min, max },
    { bufferView: 1, componentType: 5123, count: indices.length, type: 'SCALAR' },
  ],
  bufferViews: [
    { buffer: 0, byteOffset: 0, byteLength: posBytes, target: 34962 },
    { buffer: 0, byteOffset: idxOffset, byteLength: indices.byteLength, target: 34963 },
  ],
  buffers: [{ byteLength: binLength }],
};

let text = JSON.stringify(json);
while (text.length % 4) text += ' ';
const jsonBytes = Buffer.from(text, 'utf8');
const bin = Buffer.alloc(binLength);
Buffer.from(positions.buffer).copy(bin, 0);
Buffer.from(indices.buffer).copy(bin, idxOffset);

const total = 12 + 8 + jsonBytes.length + 8 + bin.length;
const header = Buffer.alloc(12);
header.writeUInt32LE(0x46546c67, 0); // "glTF"
header.writeUInt32LE(2, 4);
header.writeUInt32LE(total, 8);
const chunk = (type, data) => {
  const h = Buffer.alloc(8);
  h.writeUInt32LE(data.length, 0);
  h.writeUInt32LE(type, 4);
  return Buffer.concat([h, data]);
};
const glb = Buffer.concat([header, chunk(0x4e4f534a, jsonBytes), chunk(0x004e4942, bin)]);
const out = fileURLToPath(new URL('../../lessons/models/bunny.glb', import.meta.url));
writeFileSync(out, glb);
console.log(`${out}: ${bunny.positions.length} vertices, ${bunny.cells.length} triangles, ${glb.length} bytes`);
