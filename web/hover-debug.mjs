import { chromium } from 'playwright-core';
import { serve, BASE_FLAGS, BACKEND_FLAGS, CHROMIUM } from './tests/server.mjs';
const { server, base } = await serve('/work/dev/dist');
const backend = process.argv[2] || 'webgl2';
const browser = await chromium.launch({ executablePath: CHROMIUM, args: [...BASE_FLAGS, ...BACKEND_FLAGS[backend]] });
const page = await browser.newPage({ viewport: { width: 1280, height: 720 }, deviceScaleFactor: 1 });
await page.goto(base + '/embed.html?lesson=overview&plot=1&controls=0');
await page.waitForFunction(() => document.getElementById('lesson-canvas').dataset.plotProgress === 'done', null, { timeout: 400_000 });
const times = [];
for (let i = 0; i < 15; i++) {
  const t0 = await page.evaluate(() => performance.now());
  await page.mouse.move(500 + (i % 2) * 200, 300 + (i % 3) * 60);
  times.push(await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r(performance.now()))))) - t0);
}
times.sort((a, b) => a - b);
console.log(backend, 'hover after the sweep', times[7].toFixed(1));
await page.screenshot({ path: '/tmp/embed-plot.png' });
await browser.close(); server.close();
