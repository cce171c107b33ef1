#!/usr/bin/env node
/**
 * Measures what light normalisation (src/tracking/light.ts) does for MediaPipe on dim frames.
 *
 * Headless Chromium (playwright-core, SwiftShader) runs the real FaceLandmarker and HandLandmarker
 * (tasks-vision 1.2.3, CPU delegate, IMAGE mode) on the photos in ../shared/media/faces and
 * ../shared/media/hands, darkened, with and without `normalizeLight` (bundled from the TypeScript source
 * with esbuild, so the bench runs the SDK's own code). References are the detections on the original
 * photo; a detection counts as found when one of its landmarks' centroid lies within half the reference's
 * size of the reference centroid.
 *
 * Darkening: "x g" multiplies the sRGB values by g and rounds. "sensor g" mimics a dim sensor: sRGB to
 * linear light, times g, back to sRGB, plus Gaussian noise (sigma 2 levels, seeded), quantised to 8 bits.
 *
 *   node scripts/bench-light.mjs [--media DIR] [--models DIR] [--json OUT.json]
 *
 * Prints a table: detection rate raw vs normalised, mean landmark error (px and % of the face's
 * inter-ocular distance / the hand's wrist-to-middle-MCP length) raw vs normalised, normalisation ms.
 */
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { build } from 'esbuild';
import { chromium } from 'playwright-core';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const opt = (name, dflt) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : dflt;
};
const sharedDir = path.resolve(root, '../shared');
const mediaDir = path.resolve(opt('--media', path.join(sharedDir, 'media')));
const modelsDir = path.resolve(opt('--models', path.join(sharedDir, 'models')));
const jsonOut = opt('--json', null);

const lightBundle = (
  await build({
    entryPoints: [path.join(root, 'src/tracking/light.ts')],
    bundle: true,
    format: 'esm',
    write: false,
    target: 'es2022',
  })
).outputFiles[0].text;

const TYPES = {
  '.js': 'text/javascript',
  '.mjs': 'text/javascript',
  '.wasm': 'application/wasm',
  '.html': 'text/html',
  '.jpg': 'image/jpeg',
  '.jpeg': 'image/jpeg',
  '.png': 'image/png',
  '.task': 'application/octet-stream',
  '.json': 'application/json',
};

const PAGE_JS = String.raw`
import * as light from '/__bench/light.js';
import { FilesetResolver, FaceLandmarker, HandLandmarker } from '/node_modules/@mediapipe/tasks-vision/vision_bundle.mjs';

async function loadImageData(url) {
  const blob = await (await fetch(url)).blob();
  const bmp = await createImageBitmap(blob);
  const c = new OffscreenCanvas(bmp.width, bmp.height);
  const g = c.getContext('2d', { willReadFrequently: true });
  g.drawImage(bmp, 0, 0);
  return g.getImageData(0, 0, bmp.width, bmp.height);
}

function rng(seed) {
  let s = seed >>> 0;
  return () => { s = (Math.imul(s, 1664525) + 1013904223) >>> 0; return (s + 0.5) / 4294967296; };
}
const toLin = new Float64Array(256);
for (let v = 0; v < 256; v++) { const c = v / 255; toLin[v] = c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4); }
function toSrgb(l) { const c = l <= 0.0031308 ? 12.92 * l : 1.055 * Math.pow(l, 1 / 2.4) - 0.055; return 255 * c; }

function darken(img, kind, g, seed) {
  const out = new ImageData(img.width, img.height);
  const s = img.data, d = out.data;
  if (kind === 'scale') {
    for (let i = 0; i < s.length; i += 4) { d[i] = Math.round(s[i] * g); d[i+1] = Math.round(s[i+1] * g); d[i+2] = Math.round(s[i+2] * g); d[i+3] = 255; }
    return out;
  }
  const lut = new Float64Array(256);
  for (let v = 0; v < 256; v++) lut[v] = toSrgb(toLin[v] * g);
  const r = rng(seed);
  const gauss = () => { const u = r(), v = r(); return Math.sqrt(-2 * Math.log(u)) * Math.cos(2 * Math.PI * v); };
  for (let i = 0; i < s.length; i += 4) {
    for (let k = 0; k < 3; k++) d[i+k] = Math.round(lut[s[i+k]] + 2 * gauss());
    d[i+3] = 255;
  }
  return out;
}

function toPx(list, w, h) { return list.map((lms) => lms.map((p) => [p.x * w, p.y * h])); }
function centroid(l) { let x = 0, y = 0; for (const p of l) { x += p[0]; y += p[1]; } return [x / l.length, y / l.length]; }
function sizeOf(kind, l) {
  const [a, b] = kind === 'face' ? [l[33], l[263]] : [l[0], l[9]];
  return Math.hypot(a[0] - b[0], a[1] - b[1]);
}
function match(kind, refs, dets) {
  return refs.map((ref) => {
    const c = centroid(ref), size = sizeOf(kind, ref);
    let best = null, bestD = Infinity;
    for (const det of dets) { const cd = centroid(det); const dd = Math.hypot(cd[0] - c[0], cd[1] - c[1]); if (dd < bestD) { bestD = dd; best = det; } }
    if (!best || bestD > 0.5 * size * (kind === 'face' ? 2 : 1.5)) return null;
    let e = 0; for (let i = 0; i < ref.length; i++) e += Math.hypot(best[i][0] - ref[i][0], best[i][1] - ref[i][1]);
    e /= ref.length;
    return { errPx: e, errRel: e / size };
  });
}

window.runBench = async (cfg) => {
  const fileset = await FilesetResolver.forVisionTasks('/node_modules/@mediapipe/tasks-vision/wasm');
  const face = await FaceLandmarker.createFromOptions(fileset, {
    baseOptions: { modelAssetPath: '/__models/face_landmarker.task', delegate: 'CPU' }, runningMode: 'IMAGE', numFaces: 5,
  });
  const hand = await HandLandmarker.createFromOptions(fileset, {
    baseOptions: { modelAssetPath: '/__models/hand_landmarker.task', delegate: 'CPU' }, runningMode: 'IMAGE', numHands: 2,
  });
  const detect = (kind, img) => kind === 'face'
    ? toPx(face.detect(img).faceLandmarks, img.width, img.height)
    : toPx(hand.detect(img).landmarks, img.width, img.height);

  const rows = [];
  const images = [];
  for (const it of cfg.images) {
    const img = await loadImageData(it.url);
    const refs = detect(it.kind, img);
    images.push({ name: it.name, kind: it.kind, width: img.width, height: img.height, refs: refs.length, meanLuma: light.meanLuma(img) });
    if (!refs.length) continue;
    let seed = 1;
    for (const cond of cfg.conditions) {
      const dark = cond.g === 1 ? img : darken(img, cond.kind, cond.g, seed++);
      const raw = match(it.kind, refs, detect(it.kind, dark));
      const copy = new ImageData(new Uint8ClampedArray(dark.data), dark.width, dark.height);
      const t0 = performance.now();
      const res = light.normalizeLight(copy);
      const ms = performance.now() - t0;
      const norm = res.applied ? match(it.kind, refs, detect(it.kind, copy)) : raw;
      rows.push({ image: it.name, kind: it.kind, cond: cond.label, meanBefore: res.meanBefore, gain: res.gain, applied: res.applied, ms, pixels: dark.width * dark.height, raw, norm });
    }
  }
  // Dedicated 640x480 timing (first frame of the first face photo, resized), forced so the LUT pass runs.
  const src = await loadImageData(cfg.images[0].url);
  const c = new OffscreenCanvas(640, 480); const g = c.getContext('2d');
  g.drawImage(await createImageBitmap(src), 0, 0, 640, 480);
  const vga = darken(g.getImageData(0, 0, 640, 480), 'scale', 0.2, 9);
  const times = [];
  for (let k = 0; k < 60; k++) {
    const f = new ImageData(new Uint8ClampedArray(vga.data), 640, 480);
    const t0 = performance.now(); light.normalizeLight(f); times.push(performance.now() - t0);
  }
  const times2 = [];
  for (let k = 0; k < 60; k++) {
    const t0 = performance.now(); light.normalizedLightCopy(vga); times2.push(performance.now() - t0);
  }
  face.close(); hand.close();
  const med = (a) => a.slice().sort((x, y) => x - y)[a.length >> 1];
  return { rows, images, vgaInPlaceMs: med(times.slice(10)), vgaCopyMs: med(times2.slice(10)) };
};
window.benchReady = true;
`;

const server = http.createServer((req, res) => {
  const url = decodeURIComponent(new URL(req.url, 'http://x').pathname);
  if (url === '/__bench/index.html') {
    res.writeHead(200, { 'content-type': 'text/html' });
    return res.end('<!doctype html><meta charset="utf-8"><script type="module" src="/__bench/page.js"></script>');
  }
  if (url === '/__bench/page.js' || url === '/__bench/light.js') {
    res.writeHead(200, { 'content-type': 'text/javascript' });
    return res.end(url.endsWith('page.js') ? PAGE_JS : lightBundle);
  }
  let file;
  if (url.startsWith('/__media/')) file = path.join(mediaDir, url.slice(9));
  else if (url.startsWith('/__models/')) file = path.join(modelsDir, url.slice(10));
  else file = path.join(root, url);
  const base = url.startsWith('/__media/') ? mediaDir : url.startsWith('/__models/') ? modelsDir : root;
  if (!path.resolve(file).startsWith(base)) { res.writeHead(403); return res.end(); }
  fs.readFile(file, (err, buf) => {
    if (err) { res.writeHead(404); return res.end(); }
    res.writeHead(200, { 'content-type': TYPES[path.extname(file).toLowerCase()] ?? 'application/octet-stream' });
    res.end(buf);
  });
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const port = server.address().port;

const images = [];
for (const [dir, kind] of [['faces', 'face'], ['hands', 'hand']]) {
  for (const f of fs.readdirSync(path.join(mediaDir, dir)).sort()) {
    if (/\.(jpe?g|png)$/i.test(f)) images.push({ name: f, kind, url: `/__media/${dir}/${f}` });
  }
}
const levels = [0.5, 0.3, 0.2, 0.12, 0.08];
const conditions = [{ label: 'original', kind: 'scale', g: 1 }];
for (const g of levels) conditions.push({ label: `x ${g}`, kind: 'scale', g });
for (const g of levels) conditions.push({ label: `sensor ${g}`, kind: 'sensor', g });

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
let out;
try {
  const page = await browser.newPage();
  page.on('pageerror', (e) => console.error('page error:', e.message));
  await page.goto(`http://127.0.0.1:${port}/__bench/index.html`);
  await page.waitForFunction(() => window.benchReady === true, null, { timeout: 60000 });
  const t0 = Date.now();
  out = await page.evaluate((cfg) => window.runBench(cfg), { images, conditions });
  console.error(`bench ran in ${((Date.now() - t0) / 1000).toFixed(1)} s`);
} finally {
  await browser.close();
  server.close();
}

const fmt = (v, d = 1) => (v === null || Number.isNaN(v) ? '  -  ' : v.toFixed(d));
const mean = (a) => (a.length ? a.reduce((s, v) => s + v, 0) / a.length : NaN);
console.log('\nReference detections on the original photos:');
for (const im of out.images) console.log(`  ${im.kind} ${im.name} ${im.width}x${im.height} mean luma ${im.meanLuma.toFixed(1)}: ${im.refs}`);

function table(kind) {
  const lines = [];
  lines.push(`\n${kind === 'face' ? 'FaceLandmarker' : 'HandLandmarker'} (error: mean over landmarks, px | % of ${kind === 'face' ? 'inter-ocular distance' : 'wrist-to-middle-MCP length'})`);
  lines.push('| darkening | mean luma | normalised | detected raw | detected norm | err px raw | err px norm | err % raw | err % norm | norm ms/frame |');
  lines.push('|---|---|---|---|---|---|---|---|---|---|');
  for (const cond of conditions) {
    const rows = out.rows.filter((r) => r.kind === kind && r.cond === cond.label);
    const rawAll = rows.flatMap((r) => r.raw);
    const normAll = rows.flatMap((r) => r.norm);
    const n = rawAll.length;
    const rawF = rawAll.filter(Boolean);
    const normF = normAll.filter(Boolean);
    // Errors over the detections found both raw and normalised (a fair comparison), then all found.
    const both = rawAll.map((r, i) => (r && normAll[i] ? [r, normAll[i]] : null)).filter(Boolean);
    lines.push(`| ${cond.label} | ${fmt(mean(rows.map((r) => r.meanBefore)))} | ${rows.filter((r) => r.applied).length}/${rows.length} | ${rawF.length}/${n} | ${normF.length}/${n} | ` +
      `${fmt(mean(both.map((b) => b[0].errPx)), 2)} | ${fmt(mean(both.map((b) => b[1].errPx)), 2)} | ` +
      `${fmt(100 * mean(both.map((b) => b[0].errRel)), 2)} | ${fmt(100 * mean(both.map((b) => b[1].errRel)), 2)} | ` +
      `${fmt(mean(rows.filter((r) => r.applied).map((r) => r.ms)), 2)} |`);
  }
  return lines.join('\n');
}
console.log(table('face'));
console.log(table('hand'));
console.log('\nErrors are averaged over the detections found both raw and normalised at that level; "normalised"');
console.log('counts frames where normalizeLight applied a gain (mean luma below its dim threshold, default 40); elsewhere');
console.log('the normalised column equals raw. ms/frame is at the photo\'s own resolution.');
console.log(`normalizeLight on a 640x480 frame (median of 50): in place ${out.vgaInPlaceMs.toFixed(2)} ms, copying ${out.vgaCopyMs.toFixed(2)} ms`);
if (jsonOut) fs.writeFileSync(jsonOut, JSON.stringify({ conditions, ...out }, null, 1));
