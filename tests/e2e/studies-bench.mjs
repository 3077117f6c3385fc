// Benchmark of the page's studies in headless Chromium (their speed targets; long, so not in
// the default e2e run):
//  - basins of attraction: a 200 x 200 plane of the default box at Ω = 0.95 (two coexisting
//    orbits), from Run to done (budget ≤ 10 s);
//  - the curve overlay: a 200 x 100 Ω × ζ_m map over the Fig. 4 jump region with the curves
//    on, from the map's done to the curves drawn (budget ≤ 5 s after the map).
// Prints a Markdown table and exits non-zero when a budget is exceeded.
// Usage: node studies-bench.mjs [dist-dir] [runs=1]
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { openPage, waitUpdate } from './lib.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const dist = process.argv[2] || path.join(here, '..', '..', 'dist');
const runs = Number(process.argv[3] || 1);
const loadavg = () => fs.readFileSync('/proc/loadavg', 'utf8').split(' ').slice(0, 3).join(' ');
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

const { server, browser, page, errors } = await openPage(dist);
await page.setViewportSize({ width: 1440, height: 1000 });

const attr = (sel, k) => page.getAttribute(sel, `data-${k}`);
async function waitAttr(sel, k, v, timeout) {
  await page.waitForFunction(([s, key, x]) => document.querySelector(s)?.dataset[key] === x, [sel, k, v], { timeout });
}

// Basins: the panel's worker is started by a first small run, so the figure is the plane's.
await page.goto(`${server.url}#omega=0.95`);
await waitUpdate(page, 0, 30000);
const plane = { 'u-from': -5, 'u-to': 15, 'du-from': -10, 'du-to': 10 };
async function basins(n) {
  for (const [id, v] of Object.entries({ ...plane, nu: n, ndu: n })) await page.fill(`#basins-${id}`, String(v));
  const t0 = Date.now();
  await page.click('#basins-run');
  await waitAttr('#basins-status', 'state', 'done', 300000);
  const ms = Date.now() - t0;
  const px = Number(await attr('#basins-status', 'pixels'));
  if (px !== n * n) throw new Error(`basins: ${px} pixels, expected ${n * n}`);
  return ms;
}
await basins(10);
const basinsMs = [];
for (let i = 0; i < runs; i++) basinsMs.push(await basins(200));
const basinsLoad = loadavg();

// The curve overlay on a 200 x 100 map: the time from the map's done to the curves drawn.
const mapLink = '#mx=omega&mx0=0.85&mx1=1.1&mnx=200&my=zeta&my0=0.04&my1=0.12&mny=100&mcv=1';
const afterMs = [];
const mapMs = [];
for (let i = 0; i < runs; i++) {
  await page.goto('about:blank');
  const t0 = Date.now();
  await page.goto(server.url + mapLink);
  await waitUpdate(page, 0, 30000);
  await page.evaluate(() => {
    window.__curvesAt = null;
    window.__mapDoneAt = null;
    const c = document.querySelector('#map');
    const s = document.querySelector('#map-status');
    const seen = () => {
      if (window.__mapDoneAt === null && s.dataset.state === 'done') window.__mapDoneAt = performance.now();
      if (window.__curvesAt === null && Number(c.dataset.curves || 0) > 0) window.__curvesAt = performance.now();
    };
    seen();
    new MutationObserver(seen).observe(c, { attributes: true });
    new MutationObserver(seen).observe(s, { attributes: true });
  });
  await page.waitForFunction(() => window.__mapDoneAt !== null && window.__curvesAt !== null, null, { timeout: 600000 });
  const [done, curves] = await page.evaluate(() => [window.__mapDoneAt, window.__curvesAt]);
  mapMs.push(Date.now() - t0);
  afterMs.push(Math.max(0, curves - done));
}
const mapLoad = loadavg();

const rows = [
  ['Basins of attraction, 200 × 200 starts at Ω = 0.95 (default box), Run → done', basinsMs, 10000, basinsLoad],
  ['Curve overlay on a 200 × 100 Ω × ζ_m map (0.85–1.1 × 0.04–0.12): map done → curves drawn', afterMs, 5000, mapLoad],
];
console.log('| what | median (runs) | budget | load average |');
console.log('|---|---|---|---|');
let over = false;
for (const [what, xs, budget, load] of rows) {
  const m = median(xs);
  over ||= m > budget;
  console.log(`| ${what} | ${(m / 1000).toFixed(2)} s (${xs.map((x) => (x / 1000).toFixed(2)).join(', ')}) | ≤ ${budget / 1000} s: ${m <= budget ? 'met' : 'not met'} | ${load} |`);
}
console.log(`(the map itself, link → map done and curves drawn: ${mapMs.map((x) => (x / 1000).toFixed(1)).join(', ')} s)`);
if (errors.length) console.log(`console errors: ${errors.join(' | ')}`);
await browser.close();
server.close();
process.exit(over || errors.length ? 1 : 0);
