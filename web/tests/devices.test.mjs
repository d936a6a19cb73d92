// Phones and tablets: every page (each lesson in both languages, and the embed page)
// in Chromium's emulation of a Pixel 7 and an iPad Mini held upright, on WebGPU and
// on WebGL2 (each pair of backend and device in one language, crossed: `LANG`): a frame is drawn, the scene covers at least half of the canvas, the
// view is not rendered past 2 device pixels per CSS pixel, nothing overflows the
// screen. Then, by touch on both: one-finger drag orbits, a pinch zooms, the
// controls fold and open and their first slider moves, the light's dot drags the
// light, the canvas keeps its touches (no page scroll) and the text leaves them to
// the browser. And the keyboard alone reaches a control. Screenshots land in tests/out/web/devices/.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { chromium, devices } from 'playwright-core';
import { serve, BASE_FLAGS, BACKEND_FLAGS, CHROMIUM } from './server.mjs';
import { firstFrame, stateOf } from './lesson.mjs';

const root = path.resolve(import.meta.dirname, '../..');
const dist = path.join(root, 'dist');
const out = path.join(root, 'tests/out/web/devices');
const bin = process.env.SHADOWLAB_BIN || path.join(root, 'target/debug/shadowlab');
fs.mkdirSync(out, { recursive: true });
assert.ok(fs.existsSync(path.join(dist, 'index.html')), 'dist/ is missing: run `cargo site build` first');
const lessons = execFileSync(bin, ['lessons'], { encoding: 'utf8' }).trim().split('\n').map((l) => l.split(' ')[0]);

const DEVICES = { phone: devices['Pixel 7'], tablet: devices['iPad Mini'] };
const BACKENDS = ['webgpu', 'webgl2'];
let base, server;
const browsers = {};

before(async () => {
  ({ server, base } = await serve(dist));
  for (const backend of BACKENDS) {
    browsers[backend] = await chromium.launch({ executablePath: CHROMIUM, args: [...BASE_FLAGS, ...BACKEND_FLAGS[backend]] });
  }
});

after(async () => {
  for (const b of Object.values(browsers)) await b.close();
  server.close();
});

// The iPad Mini's profile is WebKit's; its screen is what matters here.
function contextOptions(device) {
  const { defaultBrowserType, ...options } = DEVICES[device];
  return options;
}

// A new page of `context` at `url`, once it has drawn its first frame; console
// errors and uncaught exceptions collect in `problems`.
async function load(context, url) {
  const page = await context.newPage();
  const problems = [];
  page.on('pageerror', (e) => problems.push(`uncaught: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console.error: ${m.text()}`); });
  await page.goto(base + url);
  await firstFrame(page);
  return { page, problems };
}

async function open(backend, device, url, extra = {}) {
  const context = await browsers[backend].newContext({ ...contextOptions(device), ...extra });
  return { context, ...(await load(context, url)) };
}

const data = (page) => page.evaluate(() => ({ ...document.getElementById('lesson-canvas').dataset }));
const rect = (text) => { const [x, y, w, h] = text.split(',').map(Number); return { x, y, w, h }; };
const vec = (text) => text.split(',').map(Number);
const distance = (eye) => Math.hypot(eye[0], eye[1] - 0.7, eye[2]); // the camera's target is (0, 0.7, 0)

// Wait until the canvas's dataset satisfies `check` (a function of it, run in the page).
async function until(page, check, what, arg = null, timeout = 20_000) {
  try {
    await page.waitForFunction(check, arg, { timeout });
  } catch {
    assert.fail(`${what}: ${JSON.stringify(await data(page))}`);
  }
}

// The canvas's top left on the screen, after scrolling it to near the top.
async function canvasOrigin(page) {
  await page.evaluate(() => window.scrollTo(0, document.getElementById('lesson-canvas').getBoundingClientRect().top + scrollY - 60));
  await page.waitForTimeout(100);
  return page.evaluate(() => {
    const r = document.getElementById('lesson-canvas').getBoundingClientRect();
    return { x: r.left, y: r.top, w: r.width, h: r.height };
  });
}

// A touch gesture through the DevTools protocol: `tracks` is one list of points per
// finger (canvas CSS px), all of the same length; each step is its own frame or two.
async function gesture(page, origin, tracks) {
  const cdp = await page.context().newCDPSession(page);
  const at = (step) => tracks.map((t, id) => ({ x: origin.x + t[step][0], y: origin.y + t[step][1], id }));
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(0) });
  await page.waitForTimeout(60);
  for (let step = 1; step < tracks[0].length; step++) {
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: at(step) });
    await page.waitForTimeout(60);
  }
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await page.waitForTimeout(100);
  await cdp.detach();
}

const line = (from, to, steps = 8) => Array.from({ length: steps + 1 }, (_, i) => [from[0] + (to[0] - from[0]) * i / steps, from[1] + (to[1] - from[1]) * i / steps]);

// Each backend and device draws every lesson in one language, the languages crossed
// (WebGPU: the phone in English and the tablet in Russian; WebGL2 the other way), so
// each device sees each page in both languages and each backend both devices. A page's
// layout depends on its language and the screen, not on the backend; a page's drawing
// on the backend and the screen, not on the language. All 68 pairs took 290 s of CI.
const LANG = { webgpu: { phone: 'en', tablet: 'ru' }, webgl2: { phone: 'ru', tablet: 'en' } };

for (const backend of BACKENDS) {
  for (const device of Object.keys(DEVICES)) {
    const lang = LANG[backend][device];
    const pages = [...lessons.map((id) => `/${lang}/${id}.html`), '/embed.html?lesson=shadow-volumes'];
    test(`${backend} on a ${device}: every page in ${lang === 'en' ? 'English' : 'Russian'} draws its scene first`, async () => {
      const context = await browsers[backend].newContext(contextOptions(device));
      for (const url of pages) {
        const { page, problems } = await load(context, url);
        await page.waitForFunction(() => document.getElementById('lesson-canvas').dataset.view, null, { timeout: 20_000 });
        const d = await data(page);
        assert.equal(d.backend, backend, url);
        const screen = await page.evaluate(() => {
          const r = document.getElementById('lesson-canvas').getBoundingClientRect();
          return { w: r.width, h: r.height, dpr: devicePixelRatio, overflow: document.documentElement.scrollWidth - innerWidth, canvas: document.getElementById('lesson-canvas').width };
        });
        const view = rect(d.view);
        const share = (view.w * view.h) / (screen.w * screen.h);
        assert.ok(share >= 0.5, `${url}: the scene covers ${(share * 100).toFixed(0)}% of the canvas (${d.view} of ${screen.w}×${screen.h})`);
        assert.ok(screen.overflow <= 1, `${url}: the page is ${screen.overflow}px wider than the screen`);
        // egui at the screen's own pixel ratio (a canvas at CSS size would blur and
        // blow the controls up), the view capped at 2 device px per CSS px.
        assert.ok(Math.abs(screen.canvas - screen.w * screen.dpr) <= screen.dpr + 1, `${url}: canvas ${screen.canvas} px for ${screen.w} CSS px at ${screen.dpr}`);
        const [rw, rh] = d.renderSize.split('x').map(Number);
        assert.ok(rw <= Math.ceil(view.w * 2) + 1 && rh <= Math.ceil(view.h * 2) + 1 && rw > view.w, `${url}: view rendered at ${d.renderSize} for ${view.w}×${view.h}`);
        if (!url.includes('embed')) assert.equal(d.layout, device === 'phone' ? 'drawer' : 'side', url);
        const name = `${backend}-${device}-${url.replace(/^\//, '').replace(/[^a-z-]+/g, '-')}.png`;
        await page.screenshot({ path: path.join(out, name) });
        await page.close();
        assert.deepEqual(problems, [], url);
      }
      await context.close();
    });
  }

  for (const device of Object.keys(DEVICES)) test(`${backend} on a ${device}: touch orbits, pinches, folds the controls, moves a slider and the light`, async () => {
    const { page, context, problems } = await open(backend, device, '/en/shadow-maps.html?light=1,3,1');
    let d = await data(page);
    const phone = device === 'phone';
    assert.equal(d.controls, phone ? 'closed' : 'open', 'a phone starts with the drawer folded, a tablet with the panel beside the view');
    const origin = await canvasOrigin(page);
    const view = rect(d.view);
    const scrollY = await page.evaluate(() => scrollY);

    // One finger, away from the light's dot: the camera orbits.
    const before = stateOf(d.state);
    const c = [view.x + view.w * 0.3, view.y + view.h * 0.7];
    await gesture(page, origin, [line(c, [c[0] + 120, c[1] + 30])]);
    await until(page, (cam) => !document.getElementById('lesson-canvas').dataset.state.includes(`camera=5.5,6,9&`), 'a drag orbits the camera');
    d = await data(page);
    const orbited = stateOf(d.state);
    assert.equal(orbited.light, before.light, 'orbiting leaves the light');
    assert.equal(await page.evaluate(() => scrollY), scrollY, 'a drag on the canvas does not scroll the page');
    await page.screenshot({ path: path.join(out, `${backend}-${device}-orbited.png`) });

    // Two fingers spreading: closer.
    const m = [view.x + view.w / 2, view.y + view.h / 2];
    await gesture(page, origin, [line([m[0] - 40, m[1]], [m[0] - 80, m[1] - 10]), line([m[0] + 40, m[1]], [m[0] + 80, m[1] + 10])]);
    await until(page, () => true, 'pinch');
    await page.waitForTimeout(300);
    d = await data(page);
    const pinched = stateOf(d.state);
    assert.ok(distance(vec(pinched.camera)) < distance(vec(orbited.camera)) - 0.5, `a pinch zooms in: ${orbited.camera} → ${pinched.camera}`);
    await page.screenshot({ path: path.join(out, `${backend}-${device}-pinched.png`) });

    // The light's dot, dragged sideways: the light moves at its height.
    assert.ok(d.light, `the light's dot is in view: ${JSON.stringify(d)}`);
    const dot = vec(d.light);
    await gesture(page, origin, [line(dot, [dot[0] + 90, dot[1] + 40])]);
    await page.waitForTimeout(300);
    d = await data(page);
    const moved = stateOf(d.state);
    assert.notEqual(moved.light, pinched.light, 'dragging the dot moves the light');
    assert.equal(vec(moved.light)[1], vec(pinched.light)[1], 'at its height');
    assert.equal(moved.camera, pinched.camera, 'and leaves the camera');
    await page.screenshot({ path: path.join(out, `${backend}-${device}-light-dragged.png`) });

    // The controls' button: a tap folds or opens them (a tablet's twice: folded, back).
    const tap = async (r) => gesture(page, origin, [[[r.x + r.w / 2, r.y + r.h / 2]]]);
    for (const want of phone ? ['open'] : ['closed', 'open']) {
      // A button that has just appeared (egui lays a new area out unseen for a
      // frame, and a frame here takes a few hundred ms) is tapped once it is drawn,
      // as a thumb would.
      await page.waitForTimeout(800);
      const toggle = rect((await data(page)).toggle);
      assert.ok(toggle.h >= 44, `the controls' button is ${toggle.h} px tall`);
      await tap(toggle);
      await until(page, (w) => document.getElementById('lesson-canvas').dataset.controls === w, `a tap makes the controls ${want}`, want);
    }
    await until(page, () => document.getElementById('lesson-canvas').dataset.slider, 'the drawer shows its sliders');
    d = await data(page);
    assert.ok(rect(d.view).h * rect(d.view).w > 0, 'the scene stays in view above the drawer');
    const slider = rect(d.slider);
    assert.ok(slider.h >= 44, `the slider row is ${slider.h} px tall`);
    const y = slider.y + slider.h / 2;
    const beforeSlide = stateOf(d.state).light;
    await gesture(page, origin, [line([slider.x + 30, y], [slider.x + 140, y])]);
    await page.waitForTimeout(300);
    d = await data(page);
    const slid = stateOf(d.state).light;
    assert.ok(vec(slid)[0] > vec(beforeSlide)[0], `the slider moves the light's x: ${beforeSlide} → ${slid}`);
    await page.screenshot({ path: path.join(out, `${backend}-${device}-controls.png`) });

    // Scrolling. Headless Chromium scrolls no page for synthetic touches, so this
    // checks what decides it: the canvas takes its touches (touch-action: none, and
    // egui cancels them), the text leaves them to the browser.
    const touchActions = await page.evaluate(() => [document.getElementById('lesson-canvas'), document.querySelector('article p')].map((e) => getComputedStyle(e).touchAction));
    assert.deepEqual(touchActions, ['none', 'auto']);
    await page.evaluate(() => {
      // Captured on the way down (egui stops them at the canvas), read after.
      window.__touches = [];
      window.addEventListener('touchstart', (e) => window.__touches.push(e), { capture: true });
    });
    const o = await canvasOrigin(page);
    await gesture(page, { x: 0, y: 0 }, [[[o.x + o.w / 2, o.y + 40]]]);
    await page.evaluate(() => document.querySelector('article h2').scrollIntoView());
    const text = await page.evaluate(() => { const r = document.querySelector('article h2').getBoundingClientRect(); return { x: r.left + 40, y: r.bottom + 60 }; });
    await gesture(page, { x: 0, y: 0 }, [[[text.x, text.y]]]);
    const touches = await page.evaluate(() => window.__touches.map((e) => [e.target.id || e.target.tagName, e.defaultPrevented]));
    assert.deepEqual(touches.map(([, prevented]) => prevented), [true, false], JSON.stringify(touches));
    await context.close();
    assert.deepEqual(problems, []);
  });
}

test('the canvas has a name and its state in words, kept in sync', async () => {
  const { page, context, problems } = await open('webgl2', 'tablet', '/en/shadow-maps.html?light=1,6,1');
  const name = await page.getAttribute('#lesson-canvas', 'aria-label');
  assert.match(name, /Live lesson: Shadow maps/);
  const described = await page.getAttribute('#lesson-canvas', 'aria-describedby');
  await until(page, () => /Light position: 1,6,1/.test(document.getElementById('lesson-canvas-description').textContent), 'the description has the light');
  const text = await page.textContent(`#${described}`);
  assert.match(text, /Shadow maps\. .*Light position: 1,6,1\. .*Shadow map size: 1024/, text);
  await context.close();
  assert.deepEqual(problems, []);
});

test('the keyboard alone reaches a slider: Tab, then arrows change it', async () => {
  const { page, context, problems } = await open('webgl2', 'tablet', '/en/shadow-maps.html?light=1,6,1', { hasTouch: false, isMobile: false });
  // Into the canvas from the link after it, as a keyboard user would.
  await page.evaluate(() => document.querySelector('.embed-link a').focus());
  await page.keyboard.press('Shift+Tab');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'lesson-canvas');
  // The panel's focusables: its Hide button, the Controls, Shader and Exercises
  // tabs, then the light's x slider.
  for (let i = 0; i < 5; i++) await page.keyboard.press('Tab');
  await page.waitForTimeout(200);
  await page.keyboard.press('ArrowRight');
  await until(page, () => !document.getElementById('lesson-canvas').dataset.state.startsWith('light=1,6,1&'), 'an arrow moves the focused slider');
  const light = vec(stateOf((await data(page)).state).light);
  assert.ok(light[0] > 1 && light[1] === 6 && light[2] === 1, `light ${light}`);
  // Escape gives the arrows back to the light.
  await page.keyboard.press('Escape');
  await page.keyboard.press('PageUp');
  await until(page, () => /light=[^,]+,6\.25,1&/.test(document.getElementById('lesson-canvas').dataset.state), 'PgUp moves the light after Esc');
  await context.close();
  assert.deepEqual(problems, []);
});
