// Benchmark of the built page in headless Chromium (this machine's Debian Chromium):
//  - slider change → all four charts redrawn (median over N changes at the default settings)
//  - page load → first charts drawn
//  - wasm + JS shipped, gzipped
//  - lanes in the worker's wasm: simd128 f64x2 against the scalar RK4 step (lane-steps/s)
// Usage: node bench.mjs [dist-dir] [changes=40] [loads=5]
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { fileURLToPath } from 'node:url';
import { serve, launch, timedOmegaInput, waitUpdate, waitOmega } from './lib.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const dist = process.argv[2] || path.join(here, '..', '..', 'dist');
const changes = Number(process.argv[3] || 40);
const loads = Number(process.argv[4] || 5);

const median = (xs) => { const s = [...xs].sort((a, b) => a - b); const m = s.length >> 1; return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2; };
const pct = (xs, p) => { const s = [...xs].sort((a, b) => a - b); return s[Math.min(s.length - 1, Math.floor(p * s.length))]; };
const f = (x) => x.toFixed(1);

const server = await serve(dist);
const browser = await launch();
const page = await browser.context.newPage();

// Page load → first charts (data-drawn-at is performance.now() at the end of the first redraw,
// i.e. milliseconds since navigation start).
const loadTimes = [];
for (let i = 0; i < loads; i++) {
  await page.goto(`${server.url}?run=${i}`);
  await waitUpdate(page, 0);
  loadTimes.push(Number(await page.getAttribute('#motion', 'data-drawn-at')));
}

// Slider change → redraw, at the default settings (Ω alternating 1.00 / 1.01).
await page.goto(server.url);
await waitUpdate(page, 0);
await waitOmega(page, 1.0);
const redraw = [];
const frame = [];
const draw = [];
for (let i = 0; i < changes; i++) {
  const v = i % 2 === 0 ? 1.01 : 1.0;
  const r = await timedOmegaInput(page, v);
  redraw.push(r.drawn); frame.push(r.framed); draw.push(r.draw);
}
// Sweeps: the Fig. 4 preset (1400 Ω values, 300 + 100 periods, LLE) on the worker pool, from
// the click to the last column drawn, and to the first columns on screen; then the redraw of a
// synthetic 500 000-point diagram (median of 10, #sweep-status[data-bench-ms]).
const fig4 = [];
const firstCols = [];
let workers = 0;
const fig4Runs = Number(process.env.FIG4_RUNS || 2);
await page.setViewportSize({ width: 1440, height: 900 });
for (let i = 0; i < fig4Runs; i++) {
  await page.goto(`${server.url}?fig4=${i}`);
  await waitUpdate(page, 0);
  await page.waitForFunction(() => /no sweep yet/.test(document.querySelector('#sweep-status').textContent), null, { timeout: 15000 });
  await page.waitForTimeout(300); // the pool's workers have loaded their wasm
  await page.click('[data-preset="fig4"]');
  await page.waitForFunction(() => document.querySelector('#sweep-status').dataset.state === 'done', null, { timeout: 120000 });
  fig4.push(Number(await page.getAttribute('#sweep-status', 'data-elapsed-ms')));
  firstCols.push(Number(await page.getAttribute('#sweep-status', 'data-first-ms')));
  workers = Number(/\((\d+) workers\)/.exec(await page.textContent('#sweep-status'))?.[1] || 0);
}
// The same Ω range as a continuation both ways (1400 values up and 1400 down, exponents
// and events), the run `hcrg bifurcation --param omega --from 0.2 --to 3 --points 1400
// --direction both --events …` makes natively.
const both = [];
for (let i = 0; i < fig4Runs; i++) {
  await page.goto(`${server.url}?both=${i}`);
  await waitUpdate(page, 0);
  await page.waitForFunction(() => /no sweep yet/.test(document.querySelector('#sweep-status').textContent), null, { timeout: 15000 });
  await page.waitForTimeout(300);
  await page.selectOption('#sweep-param', 'omega');
  await page.fill('#sweep-from', '0.2');
  await page.fill('#sweep-to', '3');
  await page.fill('#sweep-points', '1400');
  await page.selectOption('#sweep-dir', 'both');
  if (await page.isChecked('#sweep-reset')) await page.uncheck('#sweep-reset');
  await page.click('#sweep-run');
  await page.waitForFunction(() => document.querySelector('#sweep-status').dataset.state === 'done', null, { timeout: 180000 });
  both.push(Number(await page.getAttribute('#sweep-status', 'data-elapsed-ms')));
}
// Continue orbits over the Fig. 4 jump range Ω 0.85–1.1 (`hcrg branch --param omega --from
// 0.85 --to 1.1`): the first run starts the panel's worker, the others reuse it.
const branch = [];
await page.goto(`${server.url}?branch`);
await waitUpdate(page, 0);
for (let i = 0; i < 3; i++) {
  await page.selectOption('#sweep-param', 'omega');
  await page.fill('#sweep-from', '0.85');
  await page.fill('#sweep-to', '1.1');
  await page.evaluate(() => document.querySelector('#branch-status').removeAttribute('data-elapsed-ms'));
  await page.click('#branch-run');
  await page.waitForFunction(() => {
    const s = document.querySelector('#branch-status');
    return s.dataset.state === 'done' && s.dataset.elapsedMs;
  }, null, { timeout: 60000 });
  branch.push(Number(await page.getAttribute('#branch-status', 'data-elapsed-ms')));
  await page.waitForTimeout(200);
}
await page.evaluate(() => document.dispatchEvent(new Event('hcrg-bench-redraw')));
await page.waitForFunction(() => document.querySelector('#sweep-status').dataset.benchMs, null, { timeout: 60000 });
const redraw500k = Number(await page.getAttribute('#sweep-status', 'data-bench-ms'));
const benchPoints = Number(await page.getAttribute('#sweep-status', 'data-bench-points'));

// Lanes in the worker's wasm module: lane-steps per second of the scalar RK4 step
// and of each lane backend (simd128 f64x2 and the scalar width-1 fallback) over the same 16
// points as benches/lanes.rs, in one run of a worker of our own (`bench_lanes` message).
const lanes = await page.evaluate(() => new Promise((resolve, reject) => {
  const w = new Worker('./worker_loader.js');
  const timer = setTimeout(() => reject(new Error('no bench_lanes answer in 120 s')), 120000);
  let asked = false;
  w.onmessage = (e) => {
    if (e.data && e.data.kind === 'bench_lanes') { clearTimeout(timer); w.terminate(); resolve(JSON.parse(e.data.result)); return; }
    if (!asked) { asked = true; w.postMessage({ kind: 'bench_lanes' }); }
  };
}));
const simd = lanes.Simd128_state || NaN;
const simdT = lanes.Simd128_tangent || NaN;
const M = (v) => `${(v / 1e6).toFixed(1)} M/s`;

const ua = await page.evaluate(() => navigator.userAgent);
await browser.close();
await server.close();

// Shipped size: every .wasm and .js in dist, gzipped (level 9). The study worker's files
// (study_worker*) load when a study panel is first used: counted apart from the first load.
let raw = 0;
let gz = 0;
let studyGz = 0;
const files = [];
for (const name of fs.readdirSync(dist)) {
  if (!/\.(wasm|js)$/.test(name)) continue;
  const data = fs.readFileSync(path.join(dist, name));
  const g = zlib.gzipSync(data, { level: 9 }).length;
  if (name.startsWith('study_worker')) studyGz += g;
  else { raw += data.length; gz += g; }
  files.push(`${name} ${(data.length / 1024).toFixed(0)} KiB → ${(g / 1024).toFixed(0)} KiB`);
}

const chrome = /Chrome\/([\d.]+)/.exec(ua)?.[1] || ua;
console.log(`Headless Chromium ${chrome}, ${changes} slider changes, ${loads} loads\n`);
console.log('| measure | result | budget |');
console.log('|---|---|---|');
console.log(`| slider change → all four charts redrawn, median (p90) | ${f(median(redraw))} ms (${f(pct(redraw, 0.9))} ms) | ≤ 50 ms |`);
console.log(`| … until the next frame is presented, median | ${f(median(frame))} ms | |`);
console.log(`| … of which drawing the four charts + read-out, median | ${f(median(draw.filter(Number.isFinite)))} ms | |`);
console.log(`| page load → first charts, median (max) | ${f(median(loadTimes))} ms (${f(Math.max(...loadTimes))} ms) | ≤ 1000 ms |`);
console.log(`| Fig. 4 sweep (1400 Ω, 300 + 100 periods, LLE), ${workers} workers, median of ${fig4.length} (max) | ${(median(fig4) / 1000).toFixed(2)} s (${(Math.max(...fig4) / 1000).toFixed(2)} s) | ≤ 15 s |`);
console.log(`| Fig. 4 range as a continuation both ways (2 × 1400 Ω, LLE, events), ${workers} workers, median of ${both.length} (max) | ${(median(both) / 1000).toFixed(2)} s (${(Math.max(...both) / 1000).toFixed(2)} s) | ≤ 6 s |`);
console.log(`| … first columns on screen, median (max) | ${f(median(firstCols))} ms (${f(Math.max(...firstCols))} ms) | ≤ 300 ms |`);
console.log(`| Continue orbits over Ω 0.85–1.1 (the jump's S-curve), first run (with the worker's start) / median of the next ${branch.length - 1} | ${(branch[0] / 1000).toFixed(2)} s / ${(median(branch.slice(1)) / 1000).toFixed(2)} s | ≤ 2 s |`);
console.log(`| redraw of a ${benchPoints.toLocaleString('en')}-point bifurcation diagram, median of 10 | ${f(redraw500k)} ms | ≤ 50 ms |`);
console.log(`| wasm lanes (${lanes.backend}), state only: scalar RK4 step → simd128 f64x2 | ${M(lanes.scalar_rk4_state)} → ${M(simd)} (${(simd / lanes.scalar_rk4_state).toFixed(2)}×; width-1 lanes ${M(lanes.Scalar_state)}; lanes = scalar bit for bit: ${lanes.Simd128_bit_equal}) | ≥ 1.7× |`);
console.log(`| wasm lanes, with the tangent: scalar RK4 step → simd128 f64x2 | ${M(lanes.scalar_rk4_tangent)} → ${M(simdT)} (${(simdT / lanes.scalar_rk4_tangent).toFixed(2)}×; width-1 lanes ${M(lanes.Scalar_tangent)}) | |`);
console.log(`| wasm + JS of the first load, gzipped | ${(gz / 1024).toFixed(0)} KiB (raw ${(raw / 1024).toFixed(0)} KiB) | ≤ 1024 KiB |`);
console.log(`| … the study worker, loaded when a study panel is first used, gzipped | ${(studyGz / 1024).toFixed(0)} KiB | |`);
console.log('');
for (const l of files) console.log(`- ${l}`);
const ok = median(redraw) <= 50 && median(loadTimes) <= 1000 && gz <= 1024 * 1024 &&
  median(fig4) <= 15000 && median(both) <= 6000 && median(firstCols) <= 300 && redraw500k <= 50 &&
  Math.max(...branch) <= 2000 &&
  simd / lanes.scalar_rk4_state >= 1.7 && lanes.Simd128_bit_equal === true;
console.log(`\nbench: ${ok ? 'within' : 'OVER'} budget`);
process.exit(ok ? 0 : 1);
