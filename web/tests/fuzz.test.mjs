// 48 random page URLs (24 per backend; SHADOWLAB_FUZZ_URLS=N for more) over every lesson page in both languages and
// the embed page, with random keys (each lesson's own, the page's, junk) and values
// (NaN, ±inf, 1e308, empty, unicode, huge numbers, wrong arity, broken escapes):
// every page draws a frame or explains why, with no page error and no Rust panic.
// The seed is printed; SHADOWLAB_FUZZ_SEED=N replays a run. Each CI run draws a new
// seed, so the runs together cover far more than one; 48 keep this file near two
// minutes of CI (80 took 3.5, 200 six).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { chromium } from 'playwright-core';
import { serve, BASE_FLAGS, BACKEND_FLAGS, CHROMIUM } from './server.mjs';

const root = path.resolve(import.meta.dirname, '../..');
const dist = path.join(root, 'dist');
const bin = process.env.SHADOWLAB_BIN || path.join(root, 'target/debug/shadowlab');
assert.ok(fs.existsSync(path.join(dist, 'index.html')), 'dist/ is missing: run `cargo site build` first');
// `shadowlab lessons`: each lesson's id and its keys with their defaults.
const registry = execFileSync(bin, ['lessons'], { encoding: 'utf8' }).trim().split('\n').map((line) => {
  const [id, ...pairs] = line.split(' ');
  return { id, keys: pairs.filter((p) => p.includes('=')).map((p) => p.split('=')) };
});
const VALUES = ['', '0', '1', '-1', '2', '7', '64', '1024', '8192', '4294967296', '1e308', '-1e308', 'NaN', 'inf', '-inf',
  '1,2', '1,2,3', '0,0,0', '0,1,0', '2.5,7,3', 'nan,1,2', ',,', 'pcf', 'zpass', 'inside', 'nearest', 'matrix', 'shader',
  '%C3%A9', '%D1%82%D0%B5%D0%BD%D1%8C', '%F0%9F%98%80', '%00', '%zz', '%', '..%2F..', '%2e%2e', 'a%3Db', '%26', '+', '1x1',
  'bunny', 'bowl', 'knot', 'none', '..%2Fbunny'];
// Sizes stay small for the knobs that size work (a map, a bake, a mesh): the largest
// ones take seconds a frame on a CPU rasteriser, and are tested on their own.
const SIZE_KEYS = new Set(['res', 'map-size', 'cells', 'segments', 'texels', 'samples', 'vs-cells', 'ps-samples', 'sv-segments', 'sm-map-size', 'lm-texels']);
const SIZE_VALUES = ['', '0', '1', '-1', '2', '7', '33', '64', 'NaN', 'inf', '-inf', '1,2', '%zz', 'x', '-4294967296'];
const PAGE_KEYS = ['lang', 'scale', 'controls', 'tab', 'lesson', 'embed'];
const JUNK_KEYS = ['junk', '', 'LIGHT', '%20', 'light%00', 'res[]'];

const seed = Number(process.env.SHADOWLAB_FUZZ_SEED) || Date.now() % 2 ** 31;
console.log(`# fuzz seed ${seed} (replay: SHADOWLAB_FUZZ_SEED=${seed})`);
let state = seed;
const random = () => { state = (state * 1103515245 + 12345) % 2 ** 31; return state / 2 ** 31; };
const pick = (items) => items[Math.floor(random() * items.length)];

function randomUrl() {
  const lesson = pick(registry);
  const embed = random() < 0.25;
  const pairs = [];
  if (embed) pairs.push(`lesson=${random() < 0.9 ? lesson.id : pick(['nope', '', '%zz', 'overview'])}`);
  for (let n = Math.floor(random() * 6); n > 0; n--) {
    const r = random();
    const [key, fallback] = r < 0.55 ? pick(lesson.keys) : [r < 0.8 ? pick(PAGE_KEYS) : pick(JUNK_KEYS), ''];
    pairs.push(`${key}=${random() < 0.3 ? fallback : pick(SIZE_KEYS.has(key) ? SIZE_VALUES : VALUES)}`);
  }
  const query = pairs.length ? `?${pairs.join('&')}` : '';
  return embed ? `/embed.html${query}` : `/${pick(['en', 'ru'])}/${lesson.id}.html${query}`;
}

let base, server;
const browsers = {};
before(async () => {
  ({ server, base } = await serve(dist));
  for (const b of ['webgpu', 'webgl2']) browsers[b] = await chromium.launch({ executablePath: CHROMIUM, args: [...BASE_FLAGS, ...BACKEND_FLAGS[b]] });
});
after(async () => {
  for (const b of Object.values(browsers)) await b.close();
  server.close();
});

// Half the URLs on each backend; the two browsers run side by side (each page is mostly
// waiting on its GPU process).
async function visit(backend, urls) {
  const context = await browsers[backend].newContext({ viewport: { width: 400, height: 300 } });
  let drawn = 0, explained = 0;
  for (const url of urls) {
    const page = await context.newPage();
    const problems = [];
    page.on('pageerror', (e) => problems.push(`uncaught: ${e.message}`));
    page.on('console', (m) => { if (/panicked|RuntimeError|unreachable/.test(m.text())) problems.push(`console: ${m.text().slice(0, 300)}`); });
    await page.goto(base + url);
    try {
      await page.waitForFunction(() => {
        const c = document.getElementById('lesson-canvas');
        return c && (Number(c.dataset.frame) >= 1 || c.dataset.backend === 'none');
      }, null, { timeout: 60_000 });
    } catch {
      assert.fail(`${backend} ${url}: neither a frame nor an explanation in 60 s (seed ${seed})`);
    }
    const outcome = await page.evaluate(() => {
      const c = document.getElementById('lesson-canvas');
      return { backend: c.dataset.backend, why: document.getElementById('lesson-canvas-fallback')?.textContent.trim() };
    });
    await page.close();
    assert.deepEqual(problems, [], `${backend} ${url} (seed ${seed})`);
    if (outcome.backend === 'none') {
      explained++;
      assert.ok(outcome.why.length > 20, `${backend} ${url}: an explanation, not a blank box`);
    } else {
      drawn++;
      assert.equal(outcome.backend, backend, url);
    }
  }
  await context.close();
  return `${backend}: ${drawn} drew a frame, ${explained} explained why`;
}

const COUNT = Math.max(2, Math.round(Number(process.env.SHADOWLAB_FUZZ_URLS) / 2) * 2 || 48);

test(`${COUNT} random URLs (${COUNT / 2} per backend) each draw a frame or explain why`, async () => {
  // The URLs are drawn up front, so that a seed names the same ones whatever the timing.
  const urls = Array.from({ length: COUNT }, randomUrl);
  const lines = await Promise.all([visit('webgpu', urls.slice(0, COUNT / 2)), visit('webgl2', urls.slice(COUNT / 2))]);
  console.log(`# ${lines.join('; ')} (seed ${seed})`);
});
