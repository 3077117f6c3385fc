// Shared helpers of the end-to-end test and the benchmark: a static server for dist/ and a
// headless Debian Chromium launched through playwright-core (no browser download).
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import os from 'node:os';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.wasm': 'application/wasm',
  '.css': 'text/css; charset=utf-8',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
  '.json': 'application/json',
};

/** Serve `dir` on 127.0.0.1 (a free port); resolves to { url, close }. */
export function serve(dir) {
  const root = path.resolve(dir);
  const server = http.createServer((req, res) => {
    const url = new URL(req.url, 'http://127.0.0.1');
    let file = path.join(root, decodeURIComponent(url.pathname));
    if (!file.startsWith(root)) { res.writeHead(403); res.end(); return; }
    if (fs.existsSync(file) && fs.statSync(file).isDirectory()) file = path.join(file, 'index.html');
    fs.readFile(file, (err, data) => {
      if (err) { res.writeHead(404); res.end('not found'); return; }
      res.writeHead(200, {
        'content-type': TYPES[path.extname(file)] || 'application/octet-stream',
        'cache-control': 'no-store',
      });
      res.end(data);
    });
  });
  return new Promise((resolve) => {
    server.listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      resolve({ url: `http://127.0.0.1:${port}/`, close: () => new Promise((r) => server.close(r)) });
    });
  });
}

export const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';

/** Headless Chromium with the flags that work on these machines (DESIGN.md). */
export async function launch() {
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'hcrg-e2e-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width: 1440, height: 900 },
    deviceScaleFactor: 1,
    args: [
      '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
    ],
  });
  await context.addInitScript(PIXELS);
  return { context, close: async () => { await context.close(); fs.rmSync(userDataDir, { recursive: true, force: true }); } };
}

/** Defines `__pixels(canvas, x, y, w, h)` in every page: a canvas's ImageData (the whole
 * canvas by default). A live chart drawn by the live-chart worker (`data-painter="worker"`)
 * cannot be read through its own context; its placeholder's current frame is copied onto a
 * scratch canvas with `drawImage` and read there: the pixels the page shows. */
function PIXELS() {
  globalThis.__pixels = (c, x = 0, y = 0, w = c.width, h = c.height) => {
    if (c.dataset.painter !== 'worker') return c.getContext('2d').getImageData(x, y, w, h);
    const s = document.createElement('canvas');
    s.width = c.width;
    s.height = c.height;
    const g = s.getContext('2d');
    g.drawImage(c, 0, 0);
    return g.getImageData(x, y, w, h);
  };
}

/** Wait until #motion's data-updates exceeds `after`; returns the new count. */
export async function waitUpdate(page, after, timeout = 15000) {
  await page.waitForFunction(
    (n) => Number(document.querySelector('#motion')?.dataset.updates || 0) > n,
    after, { timeout },
  );
  return Number(await page.getAttribute('#motion', 'data-updates'));
}

export async function updates(page) {
  return Number(await page.getAttribute('#motion', 'data-updates'));
}

/** Run a sweep from the panel as a user does: wait (up to `idle` ms) until none is running,
 * set the parameter, range, points and direction, press Run, then wait (up to `timeout` ms)
 * for the status to say done. */
export async function runSweep(page, { param, from, to, points, dir = 'up', idle = 30000, timeout = 120000 }) {
  await page.waitForFunction(() => /no sweep yet|done|cancelled/.test(document.querySelector('#sweep-status')?.textContent || ''), null, { timeout: idle });
  await page.selectOption('#sweep-param', param);
  await page.fill('#sweep-from', String(from));
  await page.fill('#sweep-to', String(to));
  await page.fill('#sweep-points', String(points));
  await page.selectOption('#sweep-dir', dir);
  await page.click('#sweep-run');
  await page.waitForFunction(() => document.querySelector('#sweep-status')?.dataset.state === 'running', null, { timeout: 15000 }).catch(() => {});
  await page.waitForFunction(() => document.querySelector('#sweep-status')?.dataset.state === 'done', null, { timeout });
}

/** Set a range input and fire its input event, as a drag does. */
export async function setSlider(page, sel, value) {
  await page.evaluate(([s, v]) => {
    const el = document.querySelector(s);
    el.value = String(v);
    el.dispatchEvent(new Event('input', { bubbles: true }));
  }, [sel, value]);
}

/** Move the Ω slider to `value` with one input event and time it in the page: `drawn` ms to
 * the new result's charts drawn (#motion data-drawn-at, with data-charts bumped), `framed` ms
 * to the animation frame after it, `draw` the drawing's own ms (data-draw-ms). */
export async function timedOmegaInput(page, value) {
  return page.evaluate(async (v) => {
    const m = document.querySelector('#motion');
    const n0 = m.dataset.charts;
    const done = new Promise((resolve) => {
      const ob = new MutationObserver(() => {
        if (m.dataset.charts !== n0) { ob.disconnect(); resolve(); }
      });
      ob.observe(m, { attributes: true });
    });
    const el = document.querySelector('#omega');
    const t0 = performance.now();
    el.value = String(v);
    el.dispatchEvent(new Event('input', { bubbles: true }));
    await done;
    const drawn = Number(m.dataset.drawnAt) - t0;
    await new Promise((r) => requestAnimationFrame(() => r()));
    const framed = performance.now() - t0;
    return { drawn, framed, draw: Number(m.dataset.drawMs) };
  }, value);
}

/** Wait until the result on screen is for Ω = `omega` and nothing newer is pending. */
export async function waitOmega(page, omega, timeout = 20000) {
  await page.waitForFunction(
    (w) => {
      const m = document.querySelector('#motion');
      const s = document.querySelector('#status')?.textContent || '';
      return m && Math.abs(Number(m.dataset.omega) - w) < 1e-9 && !s.includes('solving');
    },
    omega, { timeout },
  );
  return (await page.textContent('#motion')).trim();
}

/** Fraction of pixels of a canvas that are not (near) white. */
export async function inkFraction(page, sel) {
  return page.evaluate((s) => {
    const c = document.querySelector(s);
    const { data } = __pixels(c);
    let ink = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (data[i] < 235 || data[i + 1] < 235 || data[i + 2] < 235) ink += 1;
    }
    return ink / (data.length / 4);
  }, sel);
}

// A tally of named checks: `check(name, ok, detail)` prints "ok"/"FAIL" lines; `crashed(err)`
// is the failed check of an exception that ended the test early; `finish()` prints the
// closing "e2e: N passed, M failed" line (read by scripts/test-all.sh) and exits.
export function tally() {
  let passed = 0;
  let failed = 0;
  const check = (name, ok, detail = '') => {
    if (ok) { passed += 1; console.log(`ok   ${name}${detail ? `  (${detail})` : ''}`); } else { failed += 1; console.log(`FAIL ${name} ${detail}`); }
  };
  return {
    check,
    crashed(err) {
      check('no exception in the test', false, err.stack || String(err));
    },
    finish() {
      console.log(`e2e: ${passed} passed, ${failed} failed`);
      process.exit(failed === 0 ? 0 : 1);
    },
  };
}

const HERE = path.dirname(fileURLToPath(import.meta.url));

/** A page test's folders: `dist` from the command line (else the repository's dist/), `cli`
 * the hcrg binary (second argument, else target/release/hcrg), `shots` the screenshots
 * folder (created), `here` this folder, `root` the repository. */
export function testPaths() {
  const root = path.join(HERE, '..', '..');
  const dist = process.argv[2] || path.join(root, 'dist');
  const cli = process.argv[3] || path.join(root, 'target', 'release', 'hcrg');
  const shots = path.join(HERE, 'screenshots');
  fs.mkdirSync(shots, { recursive: true });
  return { here: HERE, root, dist, cli, shots };
}

/** mulberry32: a small seeded PRNG; `prng(seed)()` is uniform in [0, 1). */
export function prng(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) | 0;
    let t = Math.imul(a ^ (a >>> 15), 1 | a);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

// Serve `dist`, launch Chromium, open one page and collect its console errors and uncaught
// exceptions into `errors` (the tests assert it stays empty). `close()` closes the browser,
// then the server.
export async function openPage(dist) {
  const server = await serve(dist);
  const browser = await launch();
  const page = await browser.context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  const close = async () => { await browser.close(); await server.close(); };
  return { server, browser, page, errors, close };
}

// A page test on one open page: the tally's check/crashed/finish, openPage's server, page,
// errors and close, and `run(body)`, the test's frame: it runs `body`, checks "no page errors"
// after it (an exception in it is the `crashed` check instead), closes the browser and the
// server and prints the closing line.
export async function pageTest(dist) {
  const t = tally();
  const p = await openPage(dist);
  const run = async (body) => {
    try {
      await body();
      t.check('no page errors', p.errors.length === 0, p.errors.join(' | '));
    } catch (e) {
      t.crashed(e);
    } finally {
      await p.close();
    }
    t.finish();
  };
  return { ...t, ...p, run };
}

// ---- Additions for the deployment tests (deploy.mjs, offline.mjs, hostile.mjs, soak.mjs) ----

/** A static server for tests that move builds around: serves `root` under `prefix` (a
 * sub-path such as '/course/~lecturer/gears/'; everything else is 404, and the prefix without
 * its slash redirects, as static servers do). `setRoot(dir)` swaps in another build,
 * `setDown(true)` drops every connection (the network is gone), `log` lists
 * "status path" of every request. Resolves to { url, setRoot, setDown, log, close }. */
export function serveAt(root, { prefix = '/' } = {}) {
  let base = path.resolve(root);
  let down = false;
  const log = [];
  const sockets = new Set();
  const server = http.createServer((req, res) => {
    if (down) { log.push(`DROP ${req.url}`); req.socket.destroy(); return; }
    const url = new URL(req.url, 'http://127.0.0.1');
    const p = decodeURIComponent(url.pathname);
    const done = (status, body, headers = {}) => {
      log.push(`${status} ${url.pathname}`);
      res.writeHead(status, { 'cache-control': 'no-cache', ...headers });
      res.end(body);
    };
    if (p === prefix.replace(/\/$/, '') && prefix !== '/') { done(301, '', { location: prefix }); return; }
    if (!p.startsWith(prefix)) { done(404, 'not found'); return; }
    let file = path.join(base, p.slice(prefix.length));
    if (!file.startsWith(base)) { done(403, ''); return; }
    if (fs.existsSync(file) && fs.statSync(file).isDirectory()) file = path.join(file, 'index.html');
    fs.readFile(file, (err, data) => {
      if (err) { done(404, 'not found'); return; }
      done(200, data, { 'content-type': TYPES[path.extname(file)] || 'application/octet-stream' });
    });
  });
  server.on('connection', (s) => { sockets.add(s); s.on('close', () => sockets.delete(s)); });
  return new Promise((resolve) => {
    server.listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      resolve({
        url: `http://127.0.0.1:${port}${encodeURI(prefix)}`,
        log,
        setRoot: (dir) => { base = path.resolve(dir); },
        setDown: (d) => { down = d; if (d) for (const s of sockets) s.destroy(); },
        close: () => new Promise((r) => { for (const s of sockets) s.destroy(); server.close(r); }),
      });
    });
  });
}

/** A copy of `dir` in a new temporary folder (removed by the caller or left in /tmp). */
export function copyDir(dir) {
  const to = fs.mkdtempSync(path.join(os.tmpdir(), 'hcrg-dist-'));
  fs.cpSync(dir, to, { recursive: true });
  return to;
}

/** Collect a page's console errors and uncaught exceptions into the returned array. */
export function watchErrors(page) {
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  return errors;
}

/** Fraction of a canvas's pixels that are painted (alpha > 0) and not near-white: 0 for a
 * canvas never drawn or cleared (transparent) as well as for a blank white one. */
export async function drawnFraction(page, sel) {
  return page.evaluate((s) => {
    const c = document.querySelector(s);
    if (!c || !c.width || !c.height) return 0;
    const { data } = __pixels(c);
    let ink = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (data[i + 3] > 0 && (data[i] < 235 || data[i + 1] < 235 || data[i + 2] < 235)) ink += 1;
    }
    return ink / (data.length / 4);
  }, sel);
}

/** The four live charts. */
export const LIVE_CHARTS = ['#waveform', '#phase', '#poincare', '#spectrum'];

/** Wait for the first result and return the drawn fraction of each live chart. */
export async function firstCharts(page, timeout = 20000) {
  await waitUpdate(page, 0, timeout);
  const out = {};
  for (const id of LIVE_CHARTS) out[id] = await drawnFraction(page, id);
  return out;
}
