// Starts the live lesson on the page's <canvas id="lesson-canvas">: WebGPU when the
// browser has it (the WebGPU build of the wasm, pkg/), otherwise WebGL2 (the WebGL2
// build, pkg-webgl2/), otherwise a readable explanation in place
// of the canvas and data-backend="none". Never an uncaught error.

const canvas = document.getElementById('lesson-canvas');
const fallback = document.getElementById('lesson-canvas-fallback');
const status = document.getElementById('lesson-canvas-status');
const params = new URLSearchParams(location.search);
const lang = canvas.dataset.lang || (params.get('lang') === 'ru' ? 'ru' : 'en');
const lesson = canvas.dataset.lesson || params.get('lesson') || 'shadow-maps';
const mode = canvas.dataset.mode || 'page';
const RUNNING = {
  en: { webgpu: 'Running on WebGPU.', webgl2: 'Running on WebGL2 (this browser has no WebGPU).' },
  ru: { webgpu: 'Работает на WebGPU.', webgl2: 'Работает на WebGL2 (в этом браузере нет WebGPU).' },
};

async function fail(why) {
  const text = fallback.querySelector('.text');
  if (text) {
    try {
      text.textContent = (await (await fetch('messages.json')).json())[lang];
    } catch {
      text.textContent = 'This live lesson needs WebGPU or WebGL2.';
    }
  }
  fallback.querySelector('.why').textContent = why;
  canvas.hidden = true;
  fallback.hidden = false;
  if (status) status.hidden = true;
  // Last: whoever waits for it (the tests) finds the explanation complete.
  canvas.dataset.backend = 'none';
}

function hasWebGL2() {
  try {
    return !!document.createElement('canvas').getContext('webgl2');
  } catch {
    return false;
  }
}

async function webgpuAdapter() {
  if (!navigator.gpu) return null;
  try {
    return await navigator.gpu.requestAdapter();
  } catch {
    return null;
  }
}

// The canvas is sized in device pixels (CSS size × devicePixelRatio); keep that
// within the largest texture the device can render to.
function clampToTextureLimit(adapter) {
  let limit = 4096;
  if (adapter) limit = adapter.limits.maxTextureDimension2D;
  else {
    try {
      const gl = document.createElement('canvas').getContext('webgl2');
      if (gl) limit = gl.getParameter(gl.MAX_TEXTURE_SIZE);
    } catch {}
  }
  const apply = () => {
    const css = `${Math.floor(limit / (window.devicePixelRatio || 1))}px`;
    canvas.style.maxWidth = css;
    canvas.style.maxHeight = css;
  };
  apply();
  window.addEventListener('resize', apply);
}

// Chromium's device emulation (DevTools' device mode, the tests' phones) reports
// devicePixelContentBoxSize in CSS pixels while devicePixelRatio says 2.6: eframe
// then sizes the canvas at a third of its pixels and draws egui 2.6× too big.
// Where the two disagree, eframe is made to fall back on CSS size × devicePixelRatio.
async function fixEmulatedPixelRatio() {
  const dpr = window.devicePixelRatio || 1;
  if (dpr === 1 || typeof ResizeObserver === 'undefined' || !('devicePixelContentBoxSize' in ResizeObserverEntry.prototype)) return;
  const entry = await new Promise((resolve) => {
    const observer = new ResizeObserver((entries) => { observer.disconnect(); resolve(entries[0]); });
    observer.observe(canvas);
  });
  const css = entry.contentBoxSize[0].inlineSize, device = entry.devicePixelContentBoxSize?.[0]?.inlineSize;
  if (css > 0 && device !== undefined && Math.abs(device - css * dpr) > dpr + 1) {
    delete ResizeObserverEntry.prototype.devicePixelContentBoxSize;
  }
}

let handle = null;
let WebHandle = null;
// The UI's font (a subset the site builder writes), fetched beside the wasm.
let font = null;

async function fetchFont() {
  const response = await fetch(new URL('./fonts/text.ttf', import.meta.url));
  if (!response.ok) throw new Error(`fonts/text.ttf: HTTP ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
}

// Load one build of the wasm: its JS glue, then the module.
async function load(dir) {
  const glue = await import(new URL(`./${dir}/shadowlab.js`, import.meta.url));
  await glue.default({ module_or_path: new URL(`./${dir}/shadowlab_bg.wasm`, import.meta.url) });
  WebHandle = glue.WebHandle;
}

// Start the lesson; false (with the error kept for the caller) when it cannot.
let lastError = null;
// The URL to start from: the page's own, with the live state (the canvas's
// data-state, once a frame was drawn) over it, so that a restart keeps the light,
// the sliders and the camera where the student left them.
function startQuery() {
  const query = new URLSearchParams(location.search);
  for (const [k, v] of new URLSearchParams(canvas.dataset.state || '')) query.set(k, v);
  const text = query.toString().replace(/%2C/g, ',');
  return text ? `?${text}` : '';
}

async function tryStart() {
  if (handle) handle.destroy();
  handle = new WebHandle();
  try {
    await handle.start(canvas, lesson, lang, mode, startQuery(), font);
    const backend = canvas.dataset.backend;
    if (status) status.textContent = (RUNNING[lang] || RUNNING.en)[backend] || backend;
    return true;
  } catch (e) {
    lastError = String(e && e.message ? e.message : e);
    return false;
  }
}

async function start() {
  if (!(await tryStart())) await fail(lastError);
}

// The wasm is built with WebAssembly SIMD (.cargo/config.toml): a module with one
// SIMD instruction (i8x16.popcnt) tells whether this browser can run it.
function hasWasmSimd() {
  try {
    return WebAssembly.validate(new Uint8Array([0, 97, 115, 109, 1, 0, 0, 0, 1, 5, 1, 96, 0, 1, 123, 3, 2, 1, 0, 10, 10, 1, 8, 0, 65, 0, 253, 15, 253, 98, 11]));
  } catch {
    return false;
  }
}

async function main() {
  if (!hasWasmSimd()) {
    await fail(lang === 'ru'
      ? 'Этот браузер не поддерживает WebAssembly SIMD (нужны Chrome 91+, Firefox 89+ или Safari 16.4+).'
      : 'This browser lacks WebAssembly SIMD (Chrome 91+, Firefox 89+ or Safari 16.4+ have it).');
    return;
  }
  const adapter = await webgpuAdapter();
  if (!adapter && !hasWebGL2()) {
    await fail(lang === 'ru' ? 'Нет ни WebGPU, ни WebGL2.' : 'Neither WebGPU nor WebGL2 is available.');
    return;
  }
  try {
    [font] = await Promise.all([fetchFont(), load(adapter ? 'pkg' : 'pkg-webgl2')]);
  } catch (e) {
    await fail(String(e));
    return;
  }
  clampToTextureLimit(adapter);
  await fixEmulatedPixelRatio();
  if (!canvas.getAttribute('aria-label')) {
    canvas.setAttribute('aria-label', lang === 'ru' ? `Живой урок: ${lesson}` : `Live lesson: ${lesson}`);
  }
  // The wasm calls this when the GPU device is lost: start over with a new one,
  // in the same state, and say so.
  window.shadowlabRestart = () => setTimeout(async () => {
    canvas.dataset.restarts = String(Number(canvas.dataset.restarts || 0) + 1);
    delete canvas.dataset.frame;
    await start();
    if (status && canvas.dataset.backend !== 'none') {
      status.textContent += lang === 'ru' ? ' Устройство GPU было потеряно; урок перезапущен.' : ' The GPU device was lost; the lesson restarted.';
    }
  }, 0);
  // WebGL2 reports a lost context on the canvas, not to wgpu: ask for it back, and
  // restart once it is.
  canvas.addEventListener('webglcontextlost', (e) => {
    e.preventDefault();
    console.warn('shadowlab: WebGL context lost; restarting when the browser restores it');
  });
  canvas.addEventListener('webglcontextrestored', () => window.shadowlabRestart());
  // For tests: lose the device as a driver reset would (WebGPU: destroy the device;
  // WebGL2: WEBGL_lose_context, restored 100 ms later).
  window.shadowlabLoseDevice = () => {
    if (canvas.dataset.backend === 'webgl2') {
      const lose = canvas.getContext('webgl2')?.getExtension('WEBGL_lose_context');
      if (lose) {
        lose.loseContext();
        setTimeout(() => lose.restoreContext(), 100);
      }
    } else if (handle) {
      handle.lose_device();
    }
  };
  if (await tryStart()) return;
  // An adapter that then refuses a device (or a lesson that cannot start on it) is
  // given a second chance on WebGL2, as wgpu alone would do.
  // (Not for an unknown lesson: that is the same in any build.)
  if (adapter && hasWebGL2() && !/unknown lesson/.test(lastError)) {
    try {
      await load('pkg-webgl2');
      if (await tryStart()) return;
    } catch (e) {
      lastError = String(e);
    }
  }
  await fail(lastError);
}

main().catch((e) => fail(String(e)));
