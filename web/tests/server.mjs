// A static server over dist/ for the browser tests and the benchmark, on a free
// loopback port. Serves the pre-compressed .br or .gz copies to clients that accept
// them (brotli first), as `cargo site serve` does, plus a few test-only pages.
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';

const TYPES = { '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.css': 'text/css', '.wasm': 'application/wasm', '.json': 'application/json', '.svg': 'image/svg+xml', '.png': 'image/png', '.ttf': 'font/ttf' };

export function serve(dist, extra = {}) {
  const server = http.createServer((req, res) => {
    const url = new URL(req.url, 'http://x');
    if (extra[url.pathname]) {
      res.writeHead(200, { 'Content-Type': 'text/html; charset=utf-8' });
      res.end(extra[url.pathname]);
      return;
    }
    let file = path.normalize(path.join(dist, decodeURIComponent(url.pathname)));
    if (!file.startsWith(dist)) { res.writeHead(403); res.end(); return; }
    if (fs.existsSync(file) && fs.statSync(file).isDirectory()) file = path.join(file, 'index.html');
    if (!fs.existsSync(file)) { res.writeHead(404); res.end('404'); return; }
    // The wasm builds' folders are cached for an hour, the rest revalidated, as
    // `cargo site serve` does (web/site/src/serve.rs): a page loaded again reuses
    // the wasm and Chromium's compiled code for it.
    const cached = ['pkg', 'pkg-webgl2'].some((dir) => file.startsWith(path.join(dist, dir) + path.sep));
    const headers = { 'Content-Type': TYPES[path.extname(file)] || 'application/octet-stream', 'Cache-Control': cached ? 'public, max-age=3600' : 'no-cache', 'Vary': 'Accept-Encoding' };
    const accept = req.headers['accept-encoding'] || '';
    for (const [ext, coding] of [['.br', 'br'], ['.gz', 'gzip']]) {
      if (new RegExp(`\\b${coding}\\b(?!;q=0)`).test(accept) && fs.existsSync(file + ext)) {
        headers['Content-Encoding'] = coding;
        file += ext;
        break;
      }
    }
    res.writeHead(200, headers);
    fs.createReadStream(file).pipe(res);
  });
  return new Promise((resolve) => server.listen(0, '127.0.0.1', () => resolve({ server, base: `http://127.0.0.1:${server.address().port}` })));
}

// Chromium flags from ../shared/ENVIRONMENT.md: quiet on a closed network; WebGPU on
// SwiftShader (Vulkan) so that screenshots show the canvas.
export const BASE_FLAGS = ['--no-sandbox', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'];
export const BACKEND_FLAGS = {
  webgpu: ['--enable-unsafe-webgpu', '--enable-features=Vulkan', '--use-vulkan=swiftshader', '--use-angle=vulkan'],
  webgl2: [],
  none: ['--disable-3d-apis', '--disable-webgl'],
};
export const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
