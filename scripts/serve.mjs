#!/usr/bin/env node
// `npm start`: a zero-dependency static server for the demo (after `npm run assets && npm run build`).
// Serves the repository root on 127.0.0.1 so /examples/, /dist/, /assets/ and /node_modules/three/ are
// reachable. `/` redirects to /examples/index.html. PORT (default 8080) and HOST (default 127.0.0.1) from env.
// Optional: SERVE_ROOT=<dir> serves another directory (used by tests of this script).

import { createReadStream } from 'node:fs';
import { realpath, stat } from 'node:fs/promises';
import { createServer } from 'node:http';
import { dirname, extname, join, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

const REPO = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const ROOT = await realpath(resolve(process.env.SERVE_ROOT ?? REPO));
const HOST = process.env.HOST ?? '127.0.0.1';
const PORT = Number(process.env.PORT ?? 8080);

const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.htm': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.cjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.map': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.task': 'application/octet-stream',
  '.tflite': 'application/octet-stream',
  '.bin': 'application/octet-stream',
  '.glb': 'model/gltf-binary',
  '.gltf': 'model/gltf+json',
  '.obj': 'text/plain; charset=utf-8',
  '.png': 'image/png',
  '.jpg': 'image/jpeg',
  '.jpeg': 'image/jpeg',
  '.mjpeg': 'video/x-motion-jpeg',
  '.svg': 'image/svg+xml',
  '.ico': 'image/x-icon',
  '.txt': 'text/plain; charset=utf-8',
  '.md': 'text/markdown; charset=utf-8',
};

function send(res, status, body, headers = {}) {
  res.writeHead(status, { 'Content-Type': 'text/plain; charset=utf-8', 'Cache-Control': 'no-store', ...headers });
  res.end(body);
}

async function handle(req, res) {
  if (req.method !== 'GET' && req.method !== 'HEAD') return send(res, 405, 'Method Not Allowed\n', { Allow: 'GET, HEAD' });
  let pathname;
  try {
    pathname = decodeURIComponent(new URL(req.url ?? '/', 'http://localhost').pathname);
  } catch {
    return send(res, 400, 'Bad Request\n');
  }
  if (pathname === '/') return send(res, 302, 'Found\n', { Location: '/examples/index.html' });
  if (pathname.includes('\0')) return send(res, 400, 'Bad Request\n');

  // Resolve inside ROOT, following symlinks, and refuse anything that ends up outside it.
  let file = resolve(ROOT, '.' + pathname);
  if (file !== ROOT && !file.startsWith(ROOT + sep)) return send(res, 403, 'Forbidden\n');
  let st;
  try {
    file = await realpath(file);
    if (file !== ROOT && !file.startsWith(ROOT + sep)) return send(res, 403, 'Forbidden\n');
    st = await stat(file);
    if (st.isDirectory()) {
      if (!pathname.endsWith('/')) return send(res, 301, 'Moved\n', { Location: pathname + '/' });
      file = join(file, 'index.html');
      st = await stat(file);
    }
  } catch {
    return send(res, 404, `Not Found: ${pathname}\n`);
  }
  if (!st.isFile()) return send(res, 404, `Not Found: ${pathname}\n`);

  res.writeHead(200, {
    'Content-Type': MIME[extname(file).toLowerCase()] ?? 'application/octet-stream',
    'Content-Length': st.size,
    'Cache-Control': 'no-cache',
  });
  if (req.method === 'HEAD') return res.end();
  createReadStream(file)
    .on('error', () => res.destroy())
    .pipe(res);
}

const server = createServer((req, res) => {
  handle(req, res).catch((err) => {
    if (!res.headersSent) send(res, 500, `Internal Server Error: ${err?.message ?? err}\n`);
    else res.destroy();
  });
});

server.on('error', (err) => {
  console.error(`serve: cannot listen on ${HOST}:${PORT}: ${err.message}${err.code === 'EADDRINUSE' ? ' (set PORT=<other>)' : ''}`);
  process.exit(1);
});

server.listen(PORT, HOST, () => {
  const { port } = server.address();
  console.log(`TrueSize Try-On demo: http://${HOST}:${port}/  (serving ${ROOT}; Ctrl+C to stop)`);
});

function shutdown(signal) {
  console.log(`\nserve: ${signal}, shutting down`);
  server.close(() => process.exit(0));
  server.closeAllConnections?.();
  setTimeout(() => process.exit(0), 1000).unref();
}
process.on('SIGINT', () => shutdown('SIGINT'));
process.on('SIGTERM', () => shutdown('SIGTERM'));
