// The page's model loader, fetched on the first model only (the page's stubs in
// shadowlab-page.js catch the drop, the picker and a link's model, then load this).
// A student's .glb or .gltf (dropped on the page, or picked with the controls' "Open
// model…") or a bundled sample a link names (model=bunny: models/bunny.glb) is
// parsed in a worker by the loader's own wasm (pkg-model/), then handed to the
// lesson's wasm (WebHandle.set_model), which checks the triangles again. The page
// keeps drawing meanwhile. The canvas's data-model says how the last load went
// ("loading NAME", "loaded NAME", "refused NAME: why"), for the tests.

const MAX_BYTES = 64 << 20;
let worker = null;
let serial = 0;
const waiting = new Map();

function loaderWorker() {
  if (!worker) {
    worker = new Worker(new URL('./shadowlab-model-worker.js', import.meta.url), { type: 'module' });
    worker.onmessage = (e) => {
      const done = waiting.get(e.data.id);
      waiting.delete(e.data.id);
      if (done) done(e.data);
    };
    worker.onerror = (e) => {
      for (const done of waiting.values()) done({ error: `the model loader did not start: ${e.message || e}` });
      waiting.clear();
      worker = null;
    };
  }
  return worker;
}

function parse(bytes) {
  return new Promise((resolve) => {
    const id = ++serial;
    waiting.set(id, resolve);
    loaderWorker().postMessage({ id, bytes }, [bytes]);
  });
}

// Give the running lesson its result; while it is still starting (a link's model
// can be parsed before the lesson is up), try again shortly.
function deliver(page, name, result, tries = 50) {
  const handle = page.handle;
  const taken = handle && (result.error
    ? handle.model_failed(name, result.error)
    : handle.set_model(name, result.positions, result.indices, result.hash, result.note ?? undefined));
  if (taken) {
    page.canvas.dataset.model = result.error ? `refused ${name}: ${result.error}` : `loaded ${name}`;
  } else if (tries > 0) {
    setTimeout(() => deliver(page, name, result, tries - 1), 100);
  }
}

async function load(page, name, bytes, announce) {
  page.canvas.dataset.model = `loading ${name}`;
  if (announce) page.handle?.model_loading(name);
  let result;
  try {
    const buffer = await bytes;
    result = buffer.byteLength > MAX_BYTES
      ? { error: `the file is ${buffer.byteLength} bytes, more than the 64 MB a model may have` }
      : await parse(buffer);
  } catch (e) {
    result = { error: String(e && e.message ? e.message : e) };
  }
  deliver(page, name, result);
}

// What the page's stubs (`shadowlab-page.js`) call once this module is loaded.
export function modelLoader(page) {
  return {
    // A bundled sample a link names: models/NAME.glb (the lesson's wasm already
    // shows it loading).
    loadSample(name) {
      const url = new URL(`./models/${encodeURIComponent(name)}.glb`, import.meta.url);
      load(page, `${name}.glb`, fetch(url).then((r) => {
        if (!r.ok) throw new Error(`models/${name}.glb: HTTP ${r.status}`);
        return r.arrayBuffer();
      }), false);
    },
    // A file dropped on the page or picked with "Open model…".
    loadFile(file) {
      load(page, file.name, file.arrayBuffer(), true);
    },
  };
}
