// The site's benchmark, in headless Chromium on WebGPU and on WebGL2. Prints
// machine-readable lines:
//   site ...    wasm bytes raw, gzipped and brotli; the bytes a first visit to a lesson
//               page transfers (brotli, as `cargo site serve` serves it); the median time
//               from navigation to the first frame;
//   peer ...    our shadow-maps embed page against the three.js page of the same scene
//               (../shared/peers/three-shadows/, laid out by .ci/bench in $PEER_DIR), in
//               the same browser, 1280×720, map 2048: (a) each page's own back-to-back
//               frame median (`?bench=N`): for both pages the scene's frame alone,
//               finished on the GPU (ours: the lesson's passes and the copy to the
//               screen, with the controls folded away so that the view has three.js's
//               1280×720 pixels; see src/bench.rs); (b) end-to-end frames driven by key
//               presses, measured from outside the page, ours with its controls shown;
//   lesson ...  per lesson, the page as a student sees it (controls shown): its
//               key-press frame (the whole page) against its bench frame (the lesson
//               alone): what the page's shell adds.
// Needs a built dist/ (`cargo site build`).
import fs from 'node:fs';
import path from 'node:path';
import { chromium } from 'playwright-core';
import { serve, BASE_FLAGS, BACKEND_FLAGS, CHROMIUM } from './tests/server.mjs';

const root = path.resolve(import.meta.dirname, '..');
const dist = path.join(root, 'dist');
const loads = Number(process.env.LOADS || 5);
const frames = Number(process.env.FRAMES || 30);
const presses = Number(process.env.PRESSES || 15);
const rounds = Number(process.env.ROUNDS || 3);
const lessons = (process.env.LESSONS || 'vertex-shadows,projected-shadows,shadow-volumes,shadow-maps,light-maps,overview').split(',');
const peerDir = process.env.PEER_DIR;
const median = (xs) => { const s = [...xs].sort((a, b) => a - b); const n = s.length; return n % 2 ? s[(n - 1) / 2] : (s[n / 2 - 1] + s[n / 2]) / 2; };
const fmt = (x) => x.toFixed(1);
const VIEWPORT = { width: 1280, height: 720 };

for (const [build, dir] of [['webgpu', 'pkg'], ['webgl2', 'pkg-webgl2']]) {
  const wasm = path.join(dist, dir, 'shadowlab_bg.wasm');
  console.log(`site build=${build} wasm_bytes=${fs.statSync(wasm).size} wasm_gzip_bytes=${fs.statSync(wasm + '.gz').size} wasm_brotli_bytes=${fs.statSync(wasm + '.br').size}`);
}

const ours = await serve(dist);
const peer = peerDir && fs.existsSync(path.join(peerDir, 'three.webgpu.js')) ? await serve(peerDir) : null;
if (!peer) console.log(`peer skipped: no three.js peer page in PEER_DIR=${peerDir || '(unset)'} (.ci/bench lays it out from ../shared/peers/three-shadows/)`);

// The two pages, described the same way: where the frame counter is and how to open it.
const OURS = {
  name: 'ours',
  counter: '#lesson-canvas',
  bench: (lesson, q) => `${ours.base}/embed.html?lesson=${lesson}&${q}&bench=${frames}`,
  live: (lesson, q) => `${ours.base}/embed.html?lesson=${lesson}&${q}`,
};
const THREE = {
  name: 'three',
  counter: 'body',
  bench: (backend) => `${peer.base}/index.html?renderer=${backend === 'webgpu' ? 'webgpu' : 'webgl'}&res=2048&bench=${frames}`,
  live: (backend) => `${peer.base}/index.html?renderer=${backend === 'webgpu' ? 'webgpu' : 'webgl'}&res=2048&interactive=1`,
};

async function pageBench(context, url, counter) {
  const page = await context.newPage();
  await page.goto(url);
  await page.waitForFunction((sel) => document.querySelector(sel)?.dataset.benchMs, counter, { timeout: 300_000 });
  const ms = Number(await page.evaluate((sel) => document.querySelector(sel).dataset.benchMs, counter));
  await page.close();
  return ms;
}

// Time from a key press until the frame it causes is on screen: the page's frame
// counter has moved and the browser has started the animation frame after it (that
// frame waits for the previous one to be composited, GPU work included). The light
// moves right, then left, so the state stays in range.
async function keyFrames(context, url, counter) {
  const page = await context.newPage();
  await page.goto(url);
  await page.waitForFunction((sel) => Number(document.querySelector(sel)?.dataset.frame) > 0, counter, { timeout: 120_000 });
  await page.waitForTimeout(1000);
  await page.mouse.click(VIEWPORT.width * 0.75, VIEWPORT.height * 0.5); // focus, away from the controls
  await page.waitForTimeout(1000);
  const times = [];
  for (let i = 0; i < presses; i++) {
    const before = await page.evaluate((sel) => Number(document.querySelector(sel).dataset.frame), counter);
    const start = performance.now();
    await page.keyboard.press(i % 2 ? 'ArrowLeft' : 'ArrowRight');
    await page.evaluate(([sel, before]) => new Promise((resolve) => {
      const check = () => Number(document.querySelector(sel).dataset.frame) > before
        ? requestAnimationFrame(() => resolve()) : requestAnimationFrame(check);
      check();
    }), [counter, before]);
    times.push(performance.now() - start);
  }
  await page.close();
  return median(times);
}

for (const backend of ['webgpu', 'webgl2']) {
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: [...BASE_FLAGS, ...BACKEND_FLAGS[backend]] });

  // First visits: a new context each time, an empty cache.
  const firstFrames = [];
  let transferred = 0;
  for (let i = 0; i < loads; i++) {
    const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
    const page = await context.newPage();
    const cdp = await context.newCDPSession(page);
    await cdp.send('Network.enable');
    let bytes = 0;
    cdp.on('Network.loadingFinished', (e) => { bytes += e.encodedDataLength; });
    await page.addInitScript(() => {
      new MutationObserver((_, obs) => {
        const c = document.getElementById('lesson-canvas');
        if (c && c.dataset.frame) { window.__firstFrame = performance.now(); obs.disconnect(); }
      }).observe(document, { subtree: true, attributes: true, attributeFilter: ['data-frame'] });
    });
    await page.goto(`${ours.base}/en/shadow-maps.html`);
    await page.waitForFunction(() => window.__firstFrame, null, { timeout: 120_000 });
    firstFrames.push(await page.evaluate(() => window.__firstFrame));
    if (i === 0) transferred = bytes;
    await context.close();
  }
  console.log(`site backend=${backend} lesson=shadow-maps first_visit_bytes=${transferred} first_frame_median_ms=${median(firstFrames).toFixed(0)} loads=${loads}`);

  const context = await browser.newContext({ viewport: VIEWPORT });
  if (peer) {
    // Ours and theirs taken in turns, `rounds` times, so that the machine's load
    // drifts over both alike; the medians of the rounds are compared.
    const q = 'res=2048';
    const a = [[], []], b = [[], []];
    for (let r = 0; r < rounds; r++) {
      a[0].push(await pageBench(context, OURS.bench('shadow-maps', `${q}&controls=0`), OURS.counter));
      a[1].push(await pageBench(context, THREE.bench(backend), THREE.counter));
      b[0].push(await keyFrames(context, OURS.live('shadow-maps', q), OURS.counter));
      b[1].push(await keyFrames(context, THREE.live(backend), THREE.counter));
    }
    for (const [measure, [ours, three], n] of [['bench', a.map(median), `frames=${frames}`], ['keys', b.map(median), `presses=${presses}`]]) {
      console.log(`peer backend=${backend} measure=${measure} ours_ms=${fmt(ours)} three_ms=${fmt(three)} ratio=${(ours / three).toFixed(2)} ${n} rounds=${rounds} size=1280x720 map=2048`);
    }
  }
  for (const lesson of lessons) {
    const bench = await pageBench(context, OURS.bench(lesson, ''), OURS.counter);
    const keys = await keyFrames(context, OURS.live(lesson, ''), OURS.counter);
    console.log(`lesson backend=${backend} lesson=${lesson} bench_ms=${fmt(bench)} key_ms=${fmt(keys)} key_to_bench=${(keys / bench).toFixed(2)} size=1280x720`);
  }
  await context.close();
  await browser.close();
}
ours.server.close();
peer?.server.close();
