// The site in a real browser (headless Chromium, Debian's), against the built dist/:
// every lesson page in both languages on WebGPU and on WebGL2, the canvas compared
// with the native lavapipe render of the same state, state in the URL, garbage in
// the URL, the embed page in an iframe, the benchmark parameter, and a browser with
// neither backend. Screenshots land in tests/out/web/.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { chromium } from 'playwright-core';
import { serve, BASE_FLAGS, BACKEND_FLAGS, CHROMIUM } from './server.mjs';
import { decodePng } from './png.mjs';
import { firstFrame, stateOf } from './lesson.mjs';

const root = path.resolve(import.meta.dirname, '../..');
const dist = path.join(root, 'dist');
const out = path.join(root, 'tests/out/web');
const bin = process.env.SHADOWLAB_BIN || path.join(root, 'target/debug/shadowlab');
fs.mkdirSync(out, { recursive: true });
assert.ok(fs.existsSync(path.join(dist, 'index.html')), 'dist/ is missing: run `cargo site build` first');

// The registry, from the CLI: every lesson it lists must have working pages.
// The registry (`shadowlab lessons --json`): the lessons, and the techniques the
// overview shows as tiles.
const registry = JSON.parse(execFileSync(bin, ['lessons', '--json'], { encoding: 'utf8' }));
const lessons = registry.map((l) => l.id);
const techniques = registry.filter((l) => l.technique).map((l) => l.id);
// The trade-off plot's curves, `technique knob` or `technique variant` as the page
// names its points.
const curves = registry
  .filter((l) => l.technique)
  .flatMap((l) => (l.variants.length ? l.variants.map((v) => `${l.id} ${v}`) : [`${l.id} ${l.resolution.key}`]));
const IFRAME = '<!doctype html><link rel="icon" href="data:,"><title>slides</title><h1>A slide</h1><iframe id="embed" src="/embed.html?lesson=shadow-maps&light=1,6,1&scale=1.25" width="720" height="405"></iframe>';

let base, server;
const browsers = {};

before(async () => {
  ({ server, base } = await serve(dist, { '/iframe-test.html': IFRAME }));
  for (const [name, flags] of Object.entries(BACKEND_FLAGS)) {
    browsers[name] = await chromium.launch({ executablePath: CHROMIUM, args: [...BASE_FLAGS, ...flags] });
  }
});

after(async () => {
  for (const b of Object.values(browsers)) await b.close();
  server.close();
});

/// Open a page, collecting console errors and uncaught exceptions.
async function open(backend, url, viewport = { width: 1280, height: 900 }) {
  const page = await browsers[backend].newPage({ viewport, deviceScaleFactor: 1 });
  const problems = [];
  const warnings = [];
  page.on('pageerror', (e) => problems.push(`uncaught: ${e.message}`));
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console.error: ${m.text()}`);
    if (m.type() === 'warning') warnings.push(m.text());
  });
  await page.goto(base + url);
  return { page, problems, warnings };
}

const attr = (frame, name) => frame.evaluate((n) => document.getElementById('lesson-canvas').getAttribute(n), name);

/// The canvas's picture `shot` against the native render of `state` at its size: the
/// same picture, and the shadowed receiver darker than the lit one.
function compareWithNative(backend, id, shot, state, name = id) {
  const native = path.join(out, `native-${name}.png`), mask = path.join(out, `native-${name}-mask.png`);
  const sets = Object.entries(state).filter(([k]) => !['light', 'normal', 'res', 'camera'].includes(k)).flatMap(([k, v]) => ['--set', `${k}=${v}`]);
  execFileSync(bin, ['render', '--lesson', id, '--out', native, '--mask', mask, '--size', `${shot.width}x${shot.height}`, '--light', state.light, '--plane-normal', state.normal, '--camera', state.camera, ...sets], { stdio: 'pipe' });
  const img = decodePng(fs.readFileSync(native)), m = decodePng(fs.readFileSync(mask));
  assert.equal(img.width, shot.width);
  let diff = 0, n = 0, lit = [0, 0], dark = [0, 0];
  for (let y = 0; y < shot.height; y++) {
    for (let x = 0; x < shot.width; x++) {
      if (x < 200 && y < 60) continue; // the "show controls" button
      const i = (y * shot.width + x) * 4;
      const lum = (shot.rgba[i] + shot.rgba[i + 1] + shot.rgba[i + 2]) / 765;
      diff += Math.abs(lum - (img.rgba[i] + img.rgba[i + 1] + img.rgba[i + 2]) / 765);
      n++;
      if (m.rgba[i + 3] === 255 && m.rgba[i] > 230) { lit[0] += lum; lit[1]++; }
      if (m.rgba[i + 3] === 255 && m.rgba[i] < 20) { dark[0] += lum; dark[1]++; }
    }
  }
  const meanDiff = diff / n, litMean = lit[0] / lit[1], darkMean = dark[0] / dark[1];
  console.log(`${backend} ${id}: mean |browser − native| ${meanDiff.toFixed(4)}, lit ${litMean.toFixed(3)}, shadow ${darkMean.toFixed(3)}`);
  assert.ok(dark[1] > 1000 && lit[1] > 10000, 'the native mask has shadow and light');
  assert.ok(darkMean < litMean - 0.15, `shadow ${darkMean} must be darker than light ${litMean}`);
  assert.ok(meanDiff < 0.03, `the browser's picture differs from the native one by ${meanDiff}`);
}

for (const backend of ['webgpu', 'webgl2']) {
  for (const lang of ['en', 'ru']) {
    for (const id of lessons) {
      test(`${backend}: /${lang}/${id}.html loads and renders`, async () => {
        const { page, problems } = await open(backend, `/${lang}/${id}.html`);
        await firstFrame(page);
        assert.equal(await attr(page, 'data-backend'), backend);
        const status = await page.textContent('#lesson-canvas-status');
        assert.match(status, backend === 'webgpu' ? /WebGPU/ : /WebGL2/);
        // Formulas are typeset (MathML, at build time): no raw TeX is left on the page.
        const text = await page.textContent('article');
        assert.doesNotMatch(text, /\$|\\(frac|cdot|vec|mathbf)/, 'raw TeX on the page');
        if (id !== 'overview') assert.ok(await page.$('article math'), 'formulas are MathML');
        if (id !== 'overview') assert.ok(await page.$('article pre.wgsl-edit .del + .ins'), 'suggested shader edits as diffs');
        assert.equal(await page.getAttribute('a.lang', 'href'), `../${lang === 'en' ? 'ru' : 'en'}/${id}.html`);
        await page.locator('#lesson-canvas').screenshot({ path: path.join(out, `${backend}-${lang}-${id}.png`) });
        await page.close();
        assert.deepEqual(problems, []);
      });
    }
  }

  // The viewport alone (controls hidden) against the native render of the same
  // state: the same picture, and the shadowed receiver darker than the lit one.
  // (Not the overview: egui paints captions over its tiles and its reference fills
  // in over many frames; its figures are tested natively in tests/overview.rs.)
  for (const id of lessons.filter((id) => id !== 'overview')) {
    test(`${backend}: ${id} canvas matches the native render`, async () => {
      const { page, problems } = await open(backend, `/en/${id}.html?controls=0&inset=0&light=2.5,7,3`, { width: 1000, height: 900 });
      await firstFrame(page);
      await page.waitForTimeout(500);
      const shot = decodePng(await page.locator('#lesson-canvas').screenshot({ path: path.join(out, `${backend}-${id}-viewport.png`) }));
      const state = stateOf(await attr(page, 'data-state'));
      await page.close();
      assert.deepEqual(problems, []);
      compareWithNative(backend, id, shot, state);
    });
  }

  // Shadow volumes extruded in compute shaders, which the app leaves to hardware
  // GPUs (this SwiftShader is the browser's software fallback): `compute=yes` makes
  // the page use them all the same. The picture is the native render's (the CPU's
  // extrusion there), and so is the Shader tab's figure against the ray tracer.
  if (backend === 'webgpu') {
    test('webgpu: shadow volumes from compute shaders match the native render and the ray tracer', async () => {
      const { page, problems } = await open(backend, '/en/shadow-volumes.html?controls=0&inset=0&light=2.5,7,3&compute=yes', { width: 1000, height: 900 });
      await firstFrame(page);
      assert.equal(await attr(page, 'data-compute'), 'yes');
      await page.waitForTimeout(500);
      const shot = decodePng(await page.locator('#lesson-canvas').screenshot({ path: path.join(out, 'webgpu-shadow-volumes-compute.png') }));
      const state = stateOf(await attr(page, 'data-state'));
      await page.close();
      assert.deepEqual(problems, []);
      compareWithNative(backend, 'shadow-volumes', shot, state);
      // The Shader tab's figure (the view measured small against the ray tracer)
      // is the CPU path's within 0.1 point, and at least 99%.
      const figure = async (compute) => {
        const tab = await open(backend, `/en/shadow-volumes.html?tab=shader&show-volumes=1&compute=${compute}`);
        await firstFrame(tab.page);
        await tab.page.waitForFunction(() => document.getElementById('lesson-canvas').dataset.agreement, null, { timeout: 60_000 });
        const agreement = Number(await attr(tab.page, 'data-agreement'));
        await tab.page.screenshot({ path: path.join(out, `webgpu-shadow-volumes-compute-${compute}.png`) });
        await tab.page.close();
        assert.deepEqual(tab.problems, []);
        return agreement;
      };
      const [gpu, cpu] = [await figure('yes'), await figure('no')];
      assert.ok(Math.abs(gpu - cpu) <= 0.001 && gpu >= 0.99, `agreement with the ray tracer: compute ${gpu}, CPU ${cpu}`);
    });
  }

  // The pixel inspector as a student meets it: I, then a click in the view, pins a
  // pixel and explains it; at bias 0 some lit receiver pixel is acne and says so;
  // with the default bias the same pixel agrees with the ray tracer.
  test(`${backend}: the inspector names acne at bias 0 and agrees once the bias is back`, async () => {
    const { page, problems } = await open(backend, '/en/shadow-maps.html?bias=0&slope=0&controls=0&inset=0', { width: 900, height: 700 });
    await firstFrame(page);
    const canvas = page.locator('#lesson-canvas');
    const box = await canvas.boundingBox();
    await canvas.click({ position: { x: 5, y: 5 } }); // focus, as a user clicks first
    await page.keyboard.press('i');
    await canvas.click({ position: { x: box.width * 0.5, y: box.height * 0.8 } });
    await page.waitForFunction(() => !!document.getElementById('lesson-canvas').dataset.inspection, null, { timeout: 30_000 });
    const inspection = () => page.evaluate(() => document.getElementById('lesson-canvas').dataset.inspection);
    const read = (text) => Object.fromEntries(text.split('\n').map((l) => [l.slice(0, l.indexOf('=')), l.slice(l.indexOf('=') + 1)]));
    assert.match(await inspection(), /^verdict=/m, 'a click pinned a pixel');
    // Scan the receiver's near half for an acne pixel.
    let acne = null;
    for (let k = 0; k < 60 && !acne; k++) {
      const [x, y] = [0.2 + 0.6 * ((k * 0.618) % 1), 0.6 + 0.35 * ((k * 0.382) % 1)];
      const before = await inspection();
      assert.ok(await page.evaluate(([x, y]) => window.shadowlabInspect(x, y), [x, y]));
      await page.waitForFunction((b) => document.getElementById('lesson-canvas').dataset.inspection !== b, before, { timeout: 20_000 }).catch(() => {});
      const got = read(await inspection());
      if (got.verdict === 'false_shadow' && /^Acne/.test(got.cause || '')) acne = { x, y, got };
    }
    assert.ok(acne, 'no acne pixel found at bias 0');
    assert.equal(acne.got.truth, 'lit');
    assert.ok(Number(acne.got.visibility) < 0.5, JSON.stringify(acne.got));
    assert.deepEqual(await page.evaluate(() => window.shadowlabSet('bias=0.02&slope=1.5')), []);
    await page.waitForFunction(() => /^verdict=agree$/m.test(document.getElementById('lesson-canvas').dataset.inspection || ''), null, { timeout: 30_000 });
    assert.equal(read(await inspection()).pixel, acne.got.pixel, 'the same pixel, pinned through the change');
    await canvas.screenshot({ path: path.join(out, `${backend}-inspector.png`) });
    await page.close();
    assert.deepEqual(problems, []);
  });

  // The soft-shadows panel's live figures against the ray-traced area light: the
  // page's probe (160×90, traced in the page) ranks PCSS under the fixed kernel in
  // the penumbra, as tests/soft_shadows.rs does natively; and the heatmap toggle
  // paints the signed error over the view (red too dark, blue too light) without
  // measuring again.
  test(`${backend}: soft shadows are measured live, and the heatmap paints the error`, async () => {
    // Read in the same evaluation that sees it set: the page clears `data-soft`
    // whenever it measures again (a view that changed size after the first frame,
    // on a slow machine, did so between a wait and a separate read).
    const figures = async (page) => {
      const soft = await page.waitForFunction(() => document.getElementById('lesson-canvas').dataset.soft || false, null, { timeout: 180_000 });
      return Object.fromEntries((await soft.jsonValue()).split(';').map((kv) => kv.split('=')).map(([k, v]) => [k, Number(v)]));
    };
    const { page, problems } = await open(backend, '/en/soft-shadows.html?method=pcss');
    await firstFrame(page);
    const pcss = await figures(page);
    assert.deepEqual(await page.evaluate(() => window.shadowlabSet('method=pcf&pcf-radius=3')), []);
    await page.waitForFunction(() => !document.getElementById('lesson-canvas').dataset.soft, null, { timeout: 30_000 });
    const pcf = await figures(page);
    console.log(`${backend} soft-shadows live: PCSS ${pcss.penumbra}, PCF ${pcf.penumbra} in the penumbra`);
    assert.ok(pcf.penumbra > 0.02, JSON.stringify(pcf));
    assert.ok(pcss.penumbra <= 0.7 * pcf.penumbra, `PCSS ${pcss.penumbra} vs PCF ${pcf.penumbra}`);
    // The heatmap's colours over the view (CSS px = screenshot px here): its red
    // keeps green equal to blue (the scene's orange box does not), its blue is
    // bluer than the scene's sphere at that red.
    const [vx, vy, vw, vh] = (await attr(page, 'data-view')).split(',').map(Number);
    const tinted = async (name) => {
      const shot = decodePng(await page.locator('#lesson-canvas').screenshot({ path: path.join(out, `${backend}-${name}.png`) }));
      let red = 0, blue = 0;
      for (let y = vy; y < vy + vh; y++) {
        for (let x = vx; x < vx + vw; x++) {
          const i = (y * shot.width + x) * 4;
          const [r, g, b] = [shot.rgba[i], shot.rgba[i + 1], shot.rgba[i + 2]];
          if (r > g + 20 && Math.abs(g - b) <= 3) red++;
          if (b > r + 20 && b - g > 1.4 * (g - r)) blue++;
        }
      }
      return { red, blue };
    };
    const plain = await tinted('soft-pcf');
    assert.deepEqual(await page.evaluate(() => window.shadowlabSet('heatmap=1')), []);
    await page.waitForTimeout(500);
    assert.ok(await attr(page, 'data-soft'), 'the heatmap shows the figure already measured');
    const painted = await tinted('soft-heatmap');
    console.log(`${backend} heatmap: red ${painted.red}, blue ${painted.blue} (without it ${plain.red}, ${plain.blue})`);
    assert.ok(painted.red > plain.red + 300 && painted.blue > plain.blue + 300, JSON.stringify({ plain, painted }));
    await page.close();
    assert.deepEqual(problems, []);
  });

  // The cascades lesson's walk and its live figures: Walk on moves the walker along
  // the path frame by frame, and nothing is measured meanwhile; paused, the panel
  // measures each map's share of wrong pixels and the shimmer figure between frames
  // (`data-figures`, in percent; tests/cascades.rs holds them to the GPU's mask).
  // Then the orbit view, lines and all, against the native render.
  test(`${backend}: cascades walks on, measures each map and the shimmer when paused, and orbits`, async () => {
    const walk = async (page) => Number(new URLSearchParams(await attr(page, 'data-state')).get('walk'));
    const { page, problems } = await open(backend, '/en/cascades.html?play=1&inset=0');
    await firstFrame(page);
    const start = await walk(page);
    await page.waitForFunction((w) => Number(new URLSearchParams(document.getElementById('lesson-canvas').dataset.state).get('walk')) !== w, start, { timeout: 60_000 });
    assert.ok(!/shimmer/.test((await attr(page, 'data-figures')) || ''), 'no figures while the walker walks');
    assert.deepEqual(await page.evaluate(() => window.shadowlabSet('play=0')), []);
    const text = await (await page.waitForFunction(() => {
      const f = document.getElementById('lesson-canvas').dataset.figures || '';
      return /shimmer_stable_pct/.test(f) && f;
    }, null, { timeout: 180_000 })).jsonValue();
    const f = Object.fromEntries(text.split(';').map((kv) => kv.split('=')).map(([k, v]) => [k, Number(v)]));
    console.log(`${backend} cascades live at walk ${await walk(page)}: ${text}`);
    const wrong = Object.keys(f).filter((k) => k.startsWith('wrong_pct_'));
    assert.equal(wrong.length, 4, text);
    assert.ok(wrong.every((k) => f[k] >= 0 && f[k] < 5), text);
    assert.ok(f.shimmer_stable_pct <= f.shimmer_tight_pct, text);
    await page.close();
    assert.deepEqual(problems, []);

    const orbit = await open(backend, '/en/cascades.html?controls=0&inset=0&view=orbit', { width: 1000, height: 900 });
    await firstFrame(orbit.page);
    await orbit.page.waitForTimeout(500);
    const shot = decodePng(await orbit.page.locator('#lesson-canvas').screenshot({ path: path.join(out, `${backend}-cascades-orbit.png`) }));
    const state = stateOf(await attr(orbit.page, 'data-state'));
    await orbit.page.close();
    assert.deepEqual(orbit.problems, []);
    compareWithNative(backend, 'cascades', shot, state, 'cascades-orbit');
  });

  // Each lesson's "ask a pixel why" link, opened as a page URL: the pixel is pinned
  // and explained in the panel (screenshots for a person to look at); the
  // overview's explains the same spot in every tile.
  for (const id of lessons) {
    test(`${backend}: ${id}'s inspect link pins and explains its pixel`, async () => {
      const text = fs.readFileSync(path.join(root, 'lessons', id, 'en.md'), 'utf8');
      const query = text.match(/\]\(\?([^)\s"]*inspect=[^)\s"]*)/)[1];
      const { page, problems } = await open(backend, `/en/${id}.html?${query}`, { width: 1300, height: 800 });
      await page.waitForFunction(() => /^verdict=/m.test(document.getElementById('lesson-canvas').dataset.inspection || ''), null, { timeout: 60_000 });
      const inspection = await attr(page, 'data-inspection');
      assert.match(inspection, /^visibility=/m);
      assert.match(inspection, /^truth=(lit|shadow)$/m);
      if (id === 'overview') {
        for (const tile of techniques) {
          assert.match(inspection, new RegExp(`^${tile}=(\\d\\.\\d{4}|none):(agree|false_shadow|missed_shadow|no_surface)$`, 'm'));
        }
      }
      await page.waitForTimeout(300);
      await page.locator('#lesson-canvas').screenshot({ path: path.join(out, `${backend}-inspector-${id}.png`) });
      await page.close();
      assert.deepEqual(problems, []);
    });
  }

  // A student's own model: the bunny's file dropped on the page (a synthetic drop
  // with its bytes) is parsed by the loader's worker, stands in the lesson, gets the
  // Shader tab's agreement figure, and its link says model=bunny; that link then
  // draws what the native renderer draws. A file that is not glTF is refused with
  // its sentence and changes nothing.
  test(`${backend}: a dropped model stands in the lesson, with its figure and its link`, async () => {
    const { page, problems } = await open(backend, '/en/shadow-maps.html?tab=shader&inset=0');
    await firstFrame(page);
    const drop = (name, bytes) => page.evaluate(([name, b64]) => {
      const data = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
      const dt = new DataTransfer();
      dt.items.add(new File([data], name));
      const canvas = document.getElementById('lesson-canvas');
      canvas.dispatchEvent(new DragEvent('dragover', { dataTransfer: dt, bubbles: true, cancelable: true }));
      canvas.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    }, [name, Buffer.from(bytes).toString('base64')]);
    const modelIs = (re) => page.waitForFunction((src) => new RegExp(src).test(document.getElementById('lesson-canvas').dataset.model || ''), re.source, { timeout: 60_000 });
    await page.waitForFunction(() => document.getElementById('lesson-canvas').dataset.agreement, null, { timeout: 60_000 });
    const before = await attr(page, 'data-state');

    await drop('notes.glb', Buffer.from('these are not the triangles you are looking for'));
    await modelIs(/^refused notes\.glb: the file is not glTF/);
    assert.equal(await attr(page, 'data-state'), before, 'a refused file changes nothing');

    await page.evaluate(() => { delete document.getElementById('lesson-canvas').dataset.agreement; });
    await drop('bunny.glb', fs.readFileSync(path.join(root, 'lessons/models/bunny.glb')));
    await modelIs(/^loaded bunny\.glb$/);
    await page.waitForFunction(() => /(^|&)model=bunny(&|$)/.test(document.getElementById('lesson-canvas').dataset.state || ''), null, { timeout: 30_000 });
    await page.waitForFunction(() => document.getElementById('lesson-canvas').dataset.agreement, null, { timeout: 120_000 });
    const agreement = Number(await attr(page, 'data-agreement'));
    assert.ok(agreement > 0.99, `the bunny's agreement figure: ${agreement}`);
    const state = await attr(page, 'data-state');
    await page.screenshot({ path: path.join(out, `${backend}-model-dropped.png`) });
    await page.close();
    assert.deepEqual(problems, []);

    // The link: the page fetches models/bunny.glb itself.
    const linked = await open(backend, `/en/shadow-maps.html?controls=0&${state}`, { width: 1000, height: 900 });
    await firstFrame(linked.page);
    await linked.page.waitForFunction(() => /^loaded bunny\.glb$/.test(document.getElementById('lesson-canvas').dataset.model || ''), null, { timeout: 60_000 });
    await linked.page.waitForFunction(() => /(^|&)model=bunny(&|$)/.test(document.getElementById('lesson-canvas').dataset.state || ''), null, { timeout: 30_000 });
    await linked.page.waitForTimeout(500);
    const shot = decodePng(await linked.page.locator('#lesson-canvas').screenshot({ path: path.join(out, `${backend}-model-linked.png`) }));
    const linkedState = stateOf(await attr(linked.page, 'data-state'));
    await linked.page.close();
    assert.deepEqual(linked.problems, []);
    compareWithNative(backend, 'shadow-maps', shot, linkedState, 'shadow-maps-bunny');
  });

  test(`${backend}: state in the URL is reproduced`, async () => {
    const { page, problems } = await open(backend, '/en/shadow-maps.html?light=2,4,1&normal=0,1,0&res=512&pcf=3&filter=pcf');
    await firstFrame(page);
    const s = stateOf(await attr(page, 'data-state'));
    await page.close();
    assert.deepEqual(problems, []);
    assert.equal(s.light, '2,4,1');
    assert.equal(s.normal, '0,1,0');
    assert.equal(s['map-size'], '512', 'res sets the map size');
    assert.equal(s.pcf, '3');
    assert.equal(s.filter, 'pcf');
  });

  test(`${backend}: the trade-off plot measures every technique, and a click on a point sets its state`, async () => {
    const { page, problems } = await open(backend, '/en/overview.html?plot=1');
    await firstFrame(page);
    const started = Date.now();
    // The sweep: every planned state measured (SwiftShader: see .ci/bench's `tradeoff` line).
    await page.waitForFunction(() => document.getElementById('lesson-canvas').dataset.plotProgress === 'done', null, { timeout: 400_000 });
    console.log(`${backend}: the trade-off sweep took ${((Date.now() - started) / 1000).toFixed(1)} s`);
    const points = (await attr(page, 'data-plot')).split(';');
    // Every curve the registry declares, each with the seven or more values of its
    // knob the plan gives it (src/course/lessons/overview/tradeoff.rs's unit test), and
    // no point of another.
    assert.ok(curves.length >= 8, `the registry's curves: ${curves}`);
    for (const curve of curves) {
      assert.ok(points.filter((p) => p.startsWith(`${curve} `) || p.startsWith(`${curve}=`)).length >= 7, `${curve} is plotted`);
    }
    assert.ok(points.every((p) => curves.some((c) => p.startsWith(c))), points.join('\n'));
    const canvas = await page.$('#lesson-canvas');
    await canvas.scrollIntoViewIfNeeded();
    await canvas.screenshot({ path: path.join(out, `tradeoff-${backend}.png`) });
    const point = points.find((p) => p.startsWith('shadow-maps 2x2 map-size=64@'));
    const [x, y] = point.split('@')[1].split(',').map(Number);
    const [left, top] = await page.$eval('#lesson-canvas', (c) => { const r = c.getBoundingClientRect(); return [r.left, r.top]; });
    await page.mouse.move(left + x, top + y);
    // egui shows a tooltip once the pointer has rested (its tooltip delay).
    await page.waitForTimeout(1200);
    await canvas.screenshot({ path: path.join(out, `tradeoff-${backend}-hover.png`) });
    await page.mouse.click(left + x, top + y);
    await page.waitForFunction(() => /(^|&)sm-map-size=64(&|$)/.test(document.getElementById('lesson-canvas').dataset.state || ''), null, { timeout: 30_000 }).catch(() => {});
    const s = stateOf(await attr(page, 'data-state'));
    assert.equal(s['sm-map-size'], '64', 'the click set the overview\'s res (its shadow-map size) to 64');
    assert.equal(s.plot, '1', 'the plot stays open');
    // A variant the overview has no control for (PCF) opens its lesson's page in that state.
    const pcf = (await attr(page, 'data-plot')).split(';').find((p) => p.startsWith('shadow-maps pcf map-size=256@'));
    const [px, py] = pcf.split('@')[1].split(',').map(Number);
    await page.mouse.move(left + px, top + py);
    await page.waitForTimeout(300);
    await page.mouse.click(left + px, top + py);
    await page.waitForURL('**/en/shadow-maps.html?**', { timeout: 30_000 });
    await firstFrame(page);
    const lesson = stateOf(await attr(page, 'data-state'));
    await page.close();
    assert.deepEqual(problems, []);
    assert.equal(lesson.filter, 'pcf');
    assert.equal(lesson['map-size'], '256');
  });

  test(`${backend}: garbage in the URL is ignored with warnings, and it still renders`, async () => {
    const { page, problems, warnings } = await open(backend, '/en/shadow-maps.html?light=abc&res=-99999&normal=0,0,0&filter=zzz&pcf=1e9&bench=x&scale=NaN&camera=0,0.7,0&%zz=1');
    await firstFrame(page);
    const s = stateOf(await attr(page, 'data-state'));
    await page.close();
    assert.deepEqual(problems, []);
    assert.equal(s.light, '2.5,7,3', 'a bad light is ignored');
    assert.equal(s.normal, '0,1,0', 'a zero normal is ignored');
    assert.equal(s['map-size'], '16', 'a negative size is clamped');
    assert.equal(s.pcf, '9', 'a huge kernel is clamped');
    assert.ok(warnings.some((w) => /light=abc ignored/.test(w)), warnings.join('\n'));
    assert.ok(warnings.some((w) => /normal must not be zero/.test(w)), warnings.join('\n'));
    assert.ok(warnings.some((w) => /bench=x ignored/.test(w)), warnings.join('\n'));
    assert.ok(warnings.some((w) => /scale=NaN ignored/.test(w)), warnings.join('\n'));
  });

  test(`${backend}: the embed page works inside an iframe`, async () => {
    const { page, problems } = await open(backend, '/iframe-test.html');
    const frame = page.frame({ url: /embed\.html/ });
    await firstFrame(frame);
    assert.equal(await attr(frame, 'data-backend'), backend);
    assert.equal(stateOf(await attr(frame, 'data-state')).light, '1,6,1');
    await page.screenshot({ path: path.join(out, `${backend}-iframe.png`) });
    await page.close();
    assert.deepEqual(problems, []);
  });

  test(`${backend}: ?bench=N reports a median frame time`, async () => {
    const { page, problems } = await open(backend, '/en/shadow-maps.html?bench=8');
    await page.waitForFunction(() => document.getElementById('lesson-canvas')?.dataset.benchMs, null, { timeout: 120_000 });
    const ms = Number(await attr(page, 'data-bench-ms'));
    // The bench draws with a stage of its own: the page drew its own frame or two
    // (not the bench's 5 + 8), and still shows it.
    const frames = Number(await attr(page, 'data-frame'));
    assert.ok(frames >= 1 && frames < 5, `bench frames are not the page's frames (data-frame=${frames})`);
    const shot = decodePng(await page.locator('#lesson-canvas').screenshot());
    const shades = new Set();
    for (let i = 0; i < shot.rgba.length; i += 4 * 97) shades.add(shot.rgba[i] >> 3);
    await page.close();
    assert.deepEqual(problems, []);
    assert.ok(ms > 0 && ms < 10_000, `bench ${ms}`);
    assert.ok(shades.size > 8, `the page's picture after the bench, not a blank canvas (${shades.size} shades)`);
  });

  // The moving bench steps the light in its own stage: the page's light stays put.
  test(`${backend}: ?bench-moving=N reports a median and leaves the page's light`, async () => {
    const { page, problems } = await open(backend, '/en/vertex-shadows.html?bench-moving=6');
    await page.waitForFunction(() => document.getElementById('lesson-canvas')?.dataset.benchMs, null, { timeout: 120_000 });
    const ms = Number(await attr(page, 'data-bench-ms'));
    const s = stateOf(await attr(page, 'data-state'));
    await page.close();
    assert.deepEqual(problems, []);
    assert.ok(ms > 0 && ms < 10_000, `bench ${ms}`);
    assert.equal(s.light, '2.5,7,3', "the page's light is where the URL left it");
  });

  // The panel's timings, mirrored in the DOM: GPU time per pass where the browser has
  // timestamp queries (WebGPU here), a labelled CPU time where it has not (WebGL2).
  test(`${backend}: the timings panel has non-zero figures`, async () => {
    const { page, problems } = await open(backend, '/en/shadow-maps.html?frustum=1');
    await firstFrame(page);
    if (backend === 'webgpu') {
      await page.waitForFunction(() => document.getElementById('lesson-canvas').dataset.gpuMs, null, { timeout: 30_000 });
      const passes = Object.fromEntries((await attr(page, 'data-gpu-ms')).split(';').map((p) => p.split('=')).map(([k, v]) => [k, Number(v)]));
      assert.deepEqual(Object.keys(passes), ['shadow map', 'inset picture', 'camera, map lookup', 'overlays']);
      for (const [pass, ms] of Object.entries(passes)) assert.ok(ms > 0 && ms < 10_000, `${pass}: ${ms} ms`);
    } else {
      assert.equal(await attr(page, 'data-gpu-ms'), null, 'WebGL2 has no timestamp queries');
    }
    const cpu = Number(await attr(page, 'data-cpu-ms'));
    assert.ok(cpu > 0 && cpu < 10_000, `cpu ${cpu} ms`);
    await page.close();
    assert.deepEqual(problems, []);
  });

  // The Shader tab, as a student uses it: paste an edit (no bias), see the acne and
  // the agreement drop; reload, the edit is still there; paste a syntax error, see
  // it at its line while the last good shader keeps drawing; Reset.
  test(`${backend}: the shader tab compiles edits, keeps them and shows errors at their lines`, async () => {
    const { page, problems } = await open(backend, '/en/shadow-maps.html?tab=shader&inset=0');
    const canvasData = () => page.evaluate(() => ({ ...document.getElementById('lesson-canvas').dataset }));
    const waitFor = async (check, arg, what) => {
      try {
        await page.waitForFunction(check, arg, { timeout: 60_000 });
      } catch {
        const { state, ...rest } = await canvasData();
        assert.fail(`${what}: ${JSON.stringify(rest)}`);
      }
    };
    await waitFor(() => document.getElementById('lesson-canvas').dataset.agreement, null, 'a first figure');
    const before = await canvasData();
    assert.equal(before.shader, 'built-in');
    assert.ok(Number(before.agreement) > 0.99, `the lesson's own shader: ${before.agreement}`);
    const source = execFileSync(bin, ['shader', '--lesson', 'shadow-maps'], { encoding: 'utf8' });
    const biasLine = 'let biased = world + to_light * (u.constant_bias + u.slope_bias * texel_footprint * slope);';
    assert.ok(source.includes(biasLine), 'the lesson text names this line');
    // Select all in the editor and paste (as a student pastes code).
    const replaceText = async (text) => {
      const d = await canvasData();
      const [x, y] = d.editor.split(',').map(Number);
      const r = await page.evaluate(() => document.getElementById('lesson-canvas').getBoundingClientRect().toJSON());
      await page.mouse.click(r.left + Math.max(x, 0) + 60, r.top + Math.max(y, 0) + 20);
      await page.keyboard.press('Control+A');
      await page.evaluate((t) => {
        const data = new DataTransfer();
        data.setData('text/plain', t);
        (document.activeElement || document).dispatchEvent(new ClipboardEvent('paste', { clipboardData: data, bubbles: true }));
      }, text);
    };
    await replaceText(source.replace(biasLine, 'let biased = world;'));
    await waitFor((a) => { const d = document.getElementById('lesson-canvas').dataset; return d.shader === 'edited' && d.agreement !== a; }, before.agreement, 'the edit draws');
    const edited = await canvasData();
    assert.ok(Number(edited.agreement) < 0.8, `no bias: acne, agreement ${edited.agreement}`);
    assert.ok(Number(edited.frame) > Number(before.frame), 'the canvas was redrawn');
    await page.locator('#lesson-canvas').screenshot({ path: path.join(out, `${backend}-shader-no-bias.png`) });

    await page.reload();
    await waitFor(() => document.getElementById('lesson-canvas').dataset.shader === 'edited' && document.getElementById('lesson-canvas').dataset.agreement, null, 'the edit after a reload');
    assert.ok(Number((await canvasData()).agreement) < 0.8, 'the edit survives a reload');

    const lines = source.split('\n');
    lines[11] = 'fn broken( {';
    await replaceText(lines.join('\n'));
    await waitFor(() => document.getElementById('lesson-canvas').dataset.shader === 'error', null, 'the error');
    const broken = await canvasData();
    assert.match(broken.shaderErrors, /^12:\d+: /, broken.shaderErrors);
    await page.locator('#lesson-canvas').screenshot({ path: path.join(out, `${backend}-shader-error.png`) });
    // The last good shader keeps drawing: a key moves the light and a frame comes.
    const r = await page.evaluate(() => document.getElementById('lesson-canvas').getBoundingClientRect().toJSON());
    await page.mouse.click(r.right - 20, r.bottom - 20);
    await page.keyboard.press('Escape');
    await page.keyboard.press('ArrowRight');
    await waitFor((f) => Number(document.getElementById('lesson-canvas').dataset.frame) > f, Number(broken.frame), 'a frame after the error');

    const [x, y, w, h] = (await canvasData()).reset.split(',').map(Number);
    await page.mouse.click(r.left + x + w / 2, r.top + y + h / 2);
    await waitFor(() => { const d = document.getElementById('lesson-canvas').dataset; return d.shader === 'built-in' && Number(d.agreement) > 0.99; }, null, 'Reset');
    assert.equal(await page.evaluate(() => localStorage.getItem('shadowlab-shader:shadow-maps')), null, 'Reset forgets the edit');
    await page.close();
    assert.deepEqual(problems, []);
  });

  // A lost GPU device (a driver reset, a GPU process crash): the page starts the
  // lesson again within 3 s, in the state the student left, and says so.
  test(`${backend}: a lost device restarts the lesson in the same state`, async () => {
    const { page, problems, warnings } = await open(backend, '/en/shadow-maps.html?light=1,6,1&res=512&controls=0');
    await firstFrame(page);
    await page.mouse.click(640, 300);
    await page.keyboard.press('ArrowRight');
    await page.waitForFunction(() => document.getElementById('lesson-canvas').dataset.state.includes('light=1.25,6,1&'), null, { timeout: 20_000 });
    const before = await attr(page, 'data-state');
    const t0 = Date.now();
    await page.evaluate(() => window.shadowlabLoseDevice());
    await page.waitForFunction(() => {
      const c = document.getElementById('lesson-canvas');
      return c.dataset.restarts === '1' && Number(c.dataset.frame) >= 1;
    }, null, { timeout: 30_000 });
    const seconds = (Date.now() - t0) / 1000;
    console.log(`${backend}: drawing again ${seconds.toFixed(2)} s after the device was lost`);
    assert.equal(await attr(page, 'data-state'), before, 'the same state after the restart');
    await page.waitForTimeout(1500);
    assert.equal(await attr(page, 'data-restarts'), '1', 'one restart, not a loop');
    const shot = decodePng(await page.locator('#lesson-canvas').screenshot({ path: path.join(out, `${backend}-after-device-loss.png`) }));
    const shades = new Set();
    for (let i = 0; i < shot.rgba.length; i += 4 * 97) shades.add(shot.rgba[i] >> 3);
    assert.ok(shades.size > 8, `a picture after the restart, not a blank canvas (${shades.size} shades)`);
    assert.match(await page.textContent('#lesson-canvas-status'), /device was lost/);
    assert.ok(warnings.some((w) => /device lost|context lost/i.test(w)), warnings.join('\n'));
    assert.ok(seconds < 3, `${seconds} s to draw again`);
    await page.close();
    assert.deepEqual(problems, []);
  });

  // Where passes are not timed (WebGL2), a changed frame of a lesson that can is
  // drawn straight into egui's pass on the canvas (src/gpu/screen.rs), not copied
  // there from a texture; on WebGPU the passes are timed, so it stays in its target.
  // (Light maps can too; a moved light re-bakes over many frames, so its picture is
  // compared natively, in tests/screen.rs.)
  for (const id of ['shadow-maps', 'vertex-shadows']) {
    test(`${backend}: a changed ${id} frame is drawn on the screen where passes are not timed`, async () => {
      const { page, problems } = await open(backend, `/embed.html?lesson=${id}&controls=0&inset=0&light=2.5,7,3`, { width: 1000, height: 900 });
      await firstFrame(page);
      await page.waitForTimeout(300);
      await page.focus('#lesson-canvas'); // keys without a click: no pointer over the view
      await page.keyboard.press('ArrowRight');
      await page.waitForFunction(() => document.getElementById('lesson-canvas').dataset.state.includes('light=2.75,7,3&'), null, { timeout: 20_000 });
      const want = backend === 'webgl2' ? 'screen' : 'target';
      assert.equal(await attr(page, 'data-drawn'), want);
      const shot = decodePng(await page.locator('#lesson-canvas').screenshot({ path: path.join(out, `${backend}-${id}-on-screen.png`) }));
      // No repaint came between: the picture is the frame drawn on the screen.
      assert.equal(await attr(page, 'data-drawn'), want);
      const state = stateOf(await attr(page, 'data-state'));
      await page.close();
      assert.deepEqual(problems, []);
      compareWithNative(backend, id, shot, state, `${id}-on-screen`);
    });
  }

  // A frame drawn on the screen is cleared to the view's background, and the panel
  // beside the view is filled with its own colour (App::fill_panels); a repaint of the
  // same state (the pointer over the panel) copies the view from its target onto a
  // screen cleared to the panel's colour. Both must look the same.
  if (backend === 'webgl2') {
    test(`${backend}: the panel keeps its colour on a frame drawn on the screen`, async () => {
      const { page, problems } = await open(backend, '/embed.html?lesson=shadow-maps&inset=0');
      await firstFrame(page);
      await page.waitForTimeout(300);
      await page.focus('#lesson-canvas');
      await page.keyboard.press('ArrowRight');
      await page.waitForFunction(() => document.getElementById('lesson-canvas').dataset.state.includes('light=2.75,'), null, { timeout: 20_000 });
      assert.equal(await attr(page, 'data-drawn'), 'screen');
      const canvas = page.locator('#lesson-canvas');
      const screen = decodePng(await canvas.screenshot({ path: path.join(out, `${backend}-panel-screen.png`) }));
      const [vx] = (await attr(page, 'data-view')).split(',').map(Number);
      // The pointer over the panel's empty foot: a repaint, copied from the target.
      await page.mouse.move(vx / 2, screen.height - 6);
      await page.waitForFunction(() => document.getElementById('lesson-canvas').dataset.drawn === 'target', null, { timeout: 20_000 });
      await page.waitForTimeout(300);
      const target = decodePng(await canvas.screenshot({ path: path.join(out, `${backend}-panel-target.png`) }));
      await page.close();
      assert.deepEqual(problems, []);
      const at = (img, x, y) => { const i = (y * img.width + x) * 4; return [...img.rgba.slice(i, i + 3)].join(','); };
      // The panel's foot (below its last line of text) and the view's top left (sky).
      const regions = { panel: [[4, screen.height - 10], [vx - 8, screen.height - 2]], view: [[vx + 10, 4], [vx + 200, 120]] };
      const colours = {};
      for (const [name, [[x0, y0], [x1, y1]]] of Object.entries(regions)) {
        for (let y = y0; y < y1; y++) {
          for (let x = x0; x < x1; x++) {
            assert.equal(at(screen, x, y), at(target, x, y), `${name} pixel ${x},${y}: drawn on the screen vs copied`);
            (colours[name] ||= new Set()).add(at(screen, x, y));
          }
        }
      }
      assert.equal(colours.panel.size, 1, `one panel colour: ${[...colours.panel]}`);
      assert.equal(colours.view.size, 1, `one background colour: ${[...colours.view]}`);
      assert.notDeepEqual([...colours.panel], [...colours.view], 'the panel is not the view background');
    });
  }

  test(`${backend}: the shortcut keys move the light, one press one step`, async () => {
    const { page, problems } = await open(backend, '/embed.html?lesson=shadow-maps&light=1,6,1&controls=0');
    await firstFrame(page);
    await page.mouse.click(640, 450); // focus the canvas
    for (const [key, light] of [['ArrowRight', '1.25,6,1'], ['ArrowRight', '1.5,6,1'], ['PageDown', '1.5,5.75,1'], ['ArrowUp', '1.5,5.75,0.75']]) {
      await page.keyboard.press(key);
      await page.waitForFunction((l) => document.getElementById('lesson-canvas').dataset.state.includes(`light=${l}&`), light, { timeout: 20_000 });
    }
    await page.keyboard.press('r');
    await page.waitForFunction(() => document.getElementById('lesson-canvas').dataset.state.includes('light=2.5,7,3&'), null, { timeout: 20_000 });
    await page.close();
    assert.deepEqual(problems, []);
  });
}

test('a browser without WebAssembly SIMD gets the explanation', async () => {
  const page = await browsers.webgl2.newPage();
  const problems = [];
  page.on('pageerror', (e) => problems.push(e.message));
  await page.addInitScript(() => { WebAssembly.validate = () => false; });
  await page.goto(`${base}/en/shadow-maps.html`);
  await page.waitForFunction(() => document.getElementById('lesson-canvas').dataset.backend === 'none', null, { timeout: 60_000 });
  assert.match(await page.textContent('#lesson-canvas-fallback'), /WebAssembly SIMD/);
  await page.close();
  assert.deepEqual(problems, []);
});

test('an unknown lesson on the embed page is explained, not a blank box', async () => {
  const { page, problems } = await open('webgl2', '/embed.html?lesson=nope');
  await page.waitForFunction(() => document.getElementById('lesson-canvas').dataset.backend === 'none', null, { timeout: 60_000 });
  assert.match(await page.textContent('#lesson-canvas-fallback'), /unknown lesson `nope`/);
  await page.close();
  assert.deepEqual(problems, []);
});

test('a browser with neither WebGPU nor WebGL2 gets the explanation', async () => {
  for (const url of ['/en/shadow-maps.html', '/ru/shadow-maps.html', '/embed.html?lesson=shadow-maps']) {
    const { page, problems } = await open('none', url);
    await page.waitForFunction(() => document.getElementById('lesson-canvas').dataset.backend === 'none', null, { timeout: 60_000 });
    assert.ok(await page.isVisible('#lesson-canvas-fallback'), url);
    assert.ok(!(await page.isVisible('#lesson-canvas')), url);
    assert.match(await page.textContent('#lesson-canvas-fallback'), /WebGPU/);
    await page.screenshot({ path: path.join(out, `none-${url.replace(/[^a-z]+/g, '-')}.png`) });
    await page.close();
    assert.deepEqual(problems, []);
  }
});

// The landing pages: every thumbnail loads; every entry of the lecture's table opens
// its lesson in the linked state (the English ones opened, the Russian ones the
// same links); the language switch goes there and back; /index.html picks by the
// browser's language; a first visit stays under 300 KB.
test('the landing pages show the course and link the lecture table to live states', async () => {
  const tableLinks = {};
  for (const lang of ['en', 'ru']) {
    const { page, problems } = await open('webgl2', `/${lang}/index.html`);
    const bytes = [];
    page.on('response', async (r) => { try { bytes.push((await r.body()).length); } catch {} });
    await page.reload({ waitUntil: 'load' });
    await page.waitForTimeout(300);
    const total = bytes.reduce((a, b) => a + b, 0);
    assert.ok(total > 0 && total <= 300_000, `${lang}: a first visit of the index moves ${total} bytes`);
    const thumbs = await page.$$eval('img.thumb', (imgs) => imgs.map((i) => [i.getAttribute('src'), i.complete && i.naturalWidth > 0]));
    assert.equal(thumbs.length, lessons.length, JSON.stringify(thumbs));
    for (const [src, ok] of thumbs) assert.ok(ok, `${lang}: ${src} did not load`);
    for (const id of lessons) assert.ok(await page.$(`a[href="${id}.html"]`), `${lang}/${id}`);
    tableLinks[lang] = await page.$$eval('table.lecture a[data-state]', (as) => as.map((a) => a.getAttribute('href')));
    assert.ok(tableLinks[lang].length >= 14, `${lang}: ${tableLinks[lang].length} table links`);
    assert.ok(await page.$('meta[name="description"]') && await page.$('link[rel="icon"][href$="favicon.svg"]'));
    assert.deepEqual(await page.$$eval('ul.decks a', (as) => as.map((a) => a.getAttribute('href'))), ['../slides/ru.html', '../slides/en.html'], 'the decks are linked');
    await page.screenshot({ path: path.join(out, `index-${lang}.png`), fullPage: true });
    // The language switch, there and back.
    const other = lang === 'en' ? 'ru' : 'en';
    await page.click('a.lang');
    await page.waitForURL(`**/${other}/index.html`);
    await page.click('a.lang');
    await page.waitForURL(`**/${lang}/index.html`);
    await page.close();
    assert.deepEqual(problems, []);
  }
  assert.deepEqual(tableLinks.ru, tableLinks.en, 'both languages link the same states');
  for (const href of tableLinks.en) {
    const { page, problems } = await open('webgl2', `/en/${href}`);
    await firstFrame(page);
    const state = stateOf(await attr(page, 'data-state'));
    await page.close();
    assert.deepEqual(problems, [], href);
    const query = href.split('?')[1] || '';
    for (const [k, v] of Object.entries(query ? stateOf(query) : {})) {
      // `view=inside` is a command: it moves the camera, then reads "free" again.
      if (k === 'view' && v === 'inside') assert.notEqual(state.camera, '5.5,6,9', href);
      else assert.equal(state[k], v, `${href}: ${k}`);
    }
  }
  for (const [locale, lang] of [['ru-RU', 'ru'], ['en-GB', 'en'], ['de-DE', 'en']]) {
    const context = await browsers.webgl2.newContext({ locale });
    const page = await context.newPage();
    await page.goto(`${base}/index.html`);
    await page.waitForURL(`**/${lang}/index.html`);
    await context.close();
  }
});
