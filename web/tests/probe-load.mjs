import { chromium } from 'playwright-core';
import path from 'node:path';
import fs from 'node:fs';
import { serve, BASE_FLAGS, BACKEND_FLAGS, CHROMIUM } from './server.mjs';
const root = path.resolve(import.meta.dirname, '../..');
const { server, base } = await serve(path.join(root, 'dist'));
const cpu = () => { const f = fs.readFileSync('/proc/stat', 'utf8').split('\n')[0].split(/\s+/).slice(1).map(Number); return { busy: f[0] + f[1] + f[2] + f[5] + f[6], all: f.reduce((a, b) => a + b, 0) }; };
for (const backend of (process.env.BACKENDS || 'webgl2,webgpu').split(',')) {
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: [...BASE_FLAGS, ...BACKEND_FLAGS[backend]] });
  const context = await browser.newContext({ viewport: { width: 400, height: 300 } });
  for (const lesson of (process.env.LESSONS || 'shadow-maps,shadow-maps,cascades').split(',')) {
    const page = await context.newPage();
    const t0 = Date.now(); const c0 = cpu();
    await page.goto(`${base}/en/${lesson}.html`);
    const tl = Date.now();
    await page.waitForFunction(() => Number(document.getElementById('lesson-canvas')?.dataset.frame) >= 1, null, { timeout: 120000, polling: 50 });
    const t1 = Date.now();
    const f1 = await page.evaluate(() => document.getElementById('lesson-canvas').dataset.frame);
    const c1 = cpu();
    await page.waitForTimeout(3000);
    const c2 = cpu();
    const f2 = await page.evaluate(() => document.getElementById('lesson-canvas').dataset.frame);
    console.log(backend, lesson, `load ${tl - t0} ms, first frame ${t1 - t0} ms, cpu ${(100 * (c1.busy - c0.busy) / (c1.all - c0.all)).toFixed(0)}%; idle 3 s: frames ${f1}->${f2}, cpu ${(100 * (c2.busy - c1.busy) / (c2.all - c1.all)).toFixed(0)}%`);
    await page.close();
  }
  await browser.close();
}
server.close();
