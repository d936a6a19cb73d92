// The model loader's worker: the loader's own wasm (pkg-model/, web/model-loader)
// parses a file's bytes here, off the page's thread, and posts back its triangles
// (transferred, not copied) or the sentence that refuses it.
import init, { load } from './pkg-model/shadowlab_model.js';

const ready = init({ module_or_path: new URL('./pkg-model/shadowlab_model_bg.wasm', import.meta.url) });

self.onmessage = async (e) => {
  const { id, bytes } = e.data;
  try {
    await ready;
    const loaded = load(new Uint8Array(bytes));
    const positions = loaded.positions();
    const indices = loaded.indices();
    const reply = { id, positions, indices, hash: loaded.hash(), note: loaded.note() };
    loaded.free();
    self.postMessage(reply, [positions.buffer, indices.buffer]);
  } catch (err) {
    self.postMessage({ id, error: String(err && err.message ? err.message : err) });
  }
};
