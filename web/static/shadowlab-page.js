// Starts the live lesson on the page's <canvas id="lesson-canvas">: WebGPU when the
// browser has it (the WebGPU build of the wasm, pkg/), otherwise WebGL2 (the WebGL2
// build, pkg-webgl2/), otherwise a readable explanation in place
// of the canvas and data-backend="none". Never an uncaught error.
//
// In parts: the embed API (shadowlab-embed.js, loaded by the embed page alone), the
// text's preset links (shadowlab-links.js), the model loader (shadowlab-models.js,
// fetched when a model comes) and the tests' hooks (shadowlab-hooks.js).

import { installPresetLinks } from './shadowlab-links.js';
import { installTestHooks } from './shadowlab-hooks.js';

const canvas = document.getElementById('lesson-canvas');
const fallback = document.getElementById('lesson-canvas-fallback');
const status = document.getElementById('lesson-canvas-status');
const params = new URLSearchParams(location.search);
const lang = canvas.dataset.lang || (params.get('lang') === 'ru' ? 'ru' : 'en');
const mode = canvas.dataset.mode || 'page';
// What the page's parts share: the canvas, its language, the running lesson.
const page = {
  canvas,
  lang,
  lesson: canvas.dataset.lesson || params.get('lesson') || 'shadow-maps',
  // The running wasm's WebHandle (null while none runs) and its memory.
  handle: null,
  wasmMemory: null,
  liveLabel() {
    return lang === 'ru' ? `Живой урок: ${this.lesson}` : `Live lesson: ${this.lesson}`;
  },
};
const inFrame = window.parent !== window;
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

// One WebGL2 context to ask whether the browser has it, and its texture limit, then
// given back at once: a browser keeps only about 16 contexts alive, and a deck
// that loads a lesson per slide would otherwise lose its oldest ones.
let probe;

function webgl2Probe() {
  if (probe === undefined) {
    try {
      probe = document.createElement('canvas').getContext('webgl2');
    } catch {
      probe = null;
    }
  }
  return probe;
}

function hasWebGL2() {
  return !!webgl2Probe();
}

function releaseProbe() {
  if (probe) probe.getExtension('WEBGL_lose_context')?.loseContext();
  probe = null;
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
    const gl = webgl2Probe();
    if (gl) limit = gl.getParameter(gl.MAX_TEXTURE_SIZE);
  }
  releaseProbe();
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
  const exports = await glue.default({ module_or_path: new URL(`./${dir}/shadowlab_bg.wasm`, import.meta.url) });
  page.wasmMemory = exports.memory || null;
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
  if (page.handle) page.handle.destroy();
  page.handle = new WebHandle();
  // eframe focuses the canvas's text input as it starts. In a frame that would take
  // the keys from the page around it (a deck's arrow keys), so a frame that does not
  // have the focus yet starts without taking it; a click gives it the keys.
  const quiet = inFrame && !document.hasFocus();
  const focus = HTMLElement.prototype.focus;
  if (quiet) HTMLElement.prototype.focus = function () {};
  try {
    await page.handle.start(canvas, page.lesson, lang, mode, startQuery(), font);
    const backend = canvas.dataset.backend;
    if (status) status.textContent = (RUNNING[lang] || RUNNING.en)[backend] || backend;
    return true;
  } catch (e) {
    lastError = String(e && e.message ? e.message : e);
    return false;
  } finally {
    if (quiet) HTMLElement.prototype.focus = focus;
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
  // Asked once: the probe's context is given back before the lesson starts.
  const webgl2 = hasWebGL2();
  if (!adapter && !webgl2) {
    await fail(lang === 'ru' ? 'Нет ни WebGPU, ни WebGL2.' : 'Neither WebGPU nor WebGL2 is available.');
    return;
  }
  let embed = null;
  try {
    [font, , embed] = await Promise.all([
      fetchFont(),
      load(adapter ? 'pkg' : 'pkg-webgl2'),
      mode === 'embed' ? import('./shadowlab-embed.js') : null,
    ]);
  } catch (e) {
    await fail(String(e));
    return;
  }
  clampToTextureLimit(adapter);
  await fixEmulatedPixelRatio();
  if (!canvas.getAttribute('aria-label')) canvas.setAttribute('aria-label', page.liveLabel());
  // The wasm calls this when the GPU device is lost: start over with a new one,
  // in the same state, and say so.
  window.shadowlabRestart = () => setTimeout(async () => {
    canvas.dataset.restarts = String(Number(canvas.dataset.restarts || 0) + 1);
    delete canvas.dataset.frame;
    if (window.shadowlabRestarted) window.shadowlabRestarted();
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
  if (embed) embed.startEmbedApi(page);
  // A page that goes (a deck's next slide removes its frame) gives its GPU context
  // back now rather than whenever it is collected.
  let lostOnHide = null;
  window.addEventListener('pagehide', () => {
    if (canvas.dataset.backend === 'webgl2') {
      lostOnHide = canvas.getContext('webgl2')?.getExtension('WEBGL_lose_context') || null;
      lostOnHide?.loseContext();
    }
    if (page.handle) page.handle.destroy();
    page.handle = null;
  });
  // Back from the browser's page cache: the lesson was given up on the way out, so it
  // starts again (on WebGL2 once its context is back: webglcontextrestored above).
  window.addEventListener('pageshow', (event) => {
    if (!event.persisted || page.handle) return;
    if (lostOnHide) lostOnHide.restoreContext();
    else window.shadowlabRestart();
    lostOnHide = null;
  });
  if (await tryStart()) return;
  // An adapter that then refuses a device (or a lesson that cannot start on it) is
  // given a second chance on WebGL2, as wgpu alone would do.
  // (Not for an unknown lesson: that is the same in any build.)
  if (adapter && webgl2 && !/unknown lesson/.test(lastError)) {
    try {
      await load('pkg-webgl2');
      if (await tryStart()) return;
    } catch (e) {
      lastError = String(e);
    }
  }
  await fail(lastError);
}

// Models: the drop, the picker and a link's bundled model are caught here; the
// loader (shadowlab-models.js, its worker and wasm) is fetched when one comes.
function installModels() {
  let loader = null;
  const models = () => (loader ??= import('./shadowlab-models.js').then((m) => m.modelLoader(page)));
  // Called by the lesson's wasm while it applies a link: later, not inside that call.
  window.shadowlabLoadModel = (name) => {
    setTimeout(() => models().then((m) => m.loadSample(name)), 0);
    return true;
  };
  // The input is clicked at once, while the click that asked for it still counts.
  window.shadowlabOpenModel = () => {
    const input = document.createElement('input');
    input.type = 'file';
    input.accept = '.glb,.gltf,model/gltf-binary,model/gltf+json';
    input.addEventListener('change', () => {
      const file = input.files && input.files[0];
      if (file) models().then((m) => m.loadFile(file));
    });
    input.click();
  };
  // A file dropped anywhere on the page, caught before the canvas's own handler.
  window.addEventListener('dragover', (e) => {
    if (e.dataTransfer && [...e.dataTransfer.types].includes('Files')) e.preventDefault();
  }, true);
  window.addEventListener('drop', (e) => {
    const file = e.dataTransfer && e.dataTransfer.files && e.dataTransfer.files[0];
    if (!file) return;
    // Not opened by the browser in place of the page, lesson or not.
    e.preventDefault();
    e.stopPropagation();
    if (page.handle) models().then((m) => m.loadFile(file));
  }, true);
}

installPresetLinks(page);
installModels();
installTestHooks(page);
main().catch((e) => fail(String(e)));
