// The site's benchmark: wasm size raw, gzipped and brotli, the bytes a first visit to a
// lesson page transfers, the median time from navigation to the first rendered
// frame on WebGPU and on WebGL2, and the page's own ?bench=N median frame time.
// Prints machine-readable lines. Needs a built dist/ (`cargo site build`).
import fs from 'node:fs';
import path from 'node:path';
import { chromium } from 'playwright-core';
import { serve, BASE_FLAGS, BACKEND_FLAGS, CHROMIUM } from './tests/server.mjs';

const root = path.resolve(import.meta.dirname, '..');
const dist = path.join(root, 'dist');
const lesson = process.argv[2] || 'shadow-maps';
const loads = Number(process.env.LOADS || 5);
const median = (xs) => { const s = [...xs].sort((a, b) => a - b); const n = s.length; return n % 2 ? s[(n - 1) / 2] : (s[n / 2 - 1] + s[n / 2]) / 2; };

const wasm = path.join(dist, 'pkg/shadowlab_bg.wasm');
console.log(`site wasm_bytes=${fs.statSync(wasm).size} wasm_gzip_bytes=${fs.statSync(wasm + '.gz').size} wasm_brotli_bytes=${fs.statSync(wasm + '.br').size}`);

const { server, base } = await serve(dist);
for (const backend of ['webgpu', 'webgl2']) {
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: [...BASE_FLAGS, ...BACKEND_FLAGS[backend]] });
  const firstFrames = [];
  let transferred = 0;
  for (let i = 0; i < loads; i++) {
    // A new context each time: an empty cache, as on a first visit.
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
    await page.goto(`${base}/en/${lesson}.html`);
    await page.waitForFunction(() => window.__firstFrame, null, { timeout: 120_000 });
    firstFrames.push(await page.evaluate(() => window.__firstFrame));
    if (i === 0) transferred = bytes;
    await context.close();
  }
  const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  const page = await context.newPage();
  await page.goto(`${base}/en/${lesson}.html?bench=60`);
  await page.waitForFunction(() => document.getElementById('lesson-canvas')?.dataset.benchMs, null, { timeout: 300_000 });
  const benchMs = await page.evaluate(() => document.getElementById('lesson-canvas').dataset.benchMs);
  const size = await page.evaluate(() => { const c = document.getElementById('lesson-canvas'); return `${c.width}x${c.height}`; });
  await context.close();
  await browser.close();
  console.log(`site backend=${backend} lesson=${lesson} first_visit_bytes=${transferred} first_frame_median_ms=${median(firstFrames).toFixed(0)} loads=${loads}`);
  console.log(`site backend=${backend} lesson=${lesson} bench_median_ms=${benchMs} frames=60 canvas=${size}`);
}
server.close();
