// Soak test (not in the default test run: scripts/soak.sh). For
// SOAK_MINUTES (default 10) it drives one page with random actions, as a long lecture would:
// slider drags, typed values (good and bad), preset clicks, sweeps started and cancelled (or
// let finish), stiffness changes (Table 2, a random geometry, an impossible one), window
// resizes, hash changes and spectrum options. Seeded (SOAK_SEED) so a run can be repeated.
// Passes when
//  - zero console errors;
//  - every action reaches a settled state (a new result, a shown message, a sweep running then
//    done or cancelled, a stiffness read-out) within its bound;
//  - the page's JS heap (CDP Runtime.getHeapUsage after a forced GC), the bytes the page's
//    wasm heap holds live (its exported heap_in_use_bytes) and each worker's wasm memory
//    (memory.buffer.byteLength of its wasm exports, read in the worker through
//    worker_loader.js's self.hcrgWasm) grow less than 20 % between the baseline (minute 2 of
//    10, i.e. 20 % of the run, after a warm-up with the run's largest sweeps) and the end,
//    the page brought to the same state before both samples (settle()). The page's memory
//    size is reported beside its live bytes: it is a high-water mark, which depends on how
//    the run's requests happened to overlap, not only on what the page holds. Cancel replaces the busy
//    sweep workers by design, so a worker born after the baseline is compared with the largest
//    memory the workers it replaced (those gone by the end) had from the baseline on, and the
//    number of workers must stay the same.
// Prints a table of the samples and a JSON line of the figures (copied into RELIABILITY.md).
// Usage: node soak.mjs [dist-dir]
import path from 'node:path';
import { tally, openPage, updates, drawnFraction, LIVE_CHARTS, waitUpdate, testPaths, prng } from './lib.mjs';

const { dist, shots } = testPaths();
const MINUTES = Number(process.env.SOAK_MINUTES || 10);
const SEED = Number(process.env.SOAK_SEED || 2026);
const GROWTH_LIMIT = 0.2;
const { check, crashed, finish } = tally();

const rnd = prng(SEED);
const pick = (a) => a[Math.floor(rnd() * a.length)];
const between = (lo, hi) => lo + rnd() * (hi - lo);
const round = (x, d = 3) => Math.round(x * 10 ** d) / 10 ** d;

const { server, browser, page, errors, close } = await openPage(dist);
const cdp = await browser.context.newCDPSession(page);
const SLIDERS = ['omega', 'b', 'zeta', 'fe', 'bearing1'];
let ranges = {};
const value = (id) => { const [lo, hi] = ranges[id]; return round(between(lo + 0.02 * (hi - lo), hi)); };

// The viewport sizes a resize picks from (CSS px): width and height ranges.
const RESIZE = { w: [900, 1700], h: [650, 1100] };

// Settled states.
const liveSettled = (u0, bound) => page.waitForFunction(
  (n) => Number(document.querySelector('#motion').dataset.updates) > n && !document.querySelector('#status').textContent.includes('solving'),
  u0, { timeout: bound });
const sweepState = (states, bound) => page.waitForFunction(
  (s) => s.includes(document.querySelector('#sweep-status').dataset.state), states, { timeout: bound });
// Cancel, unless the sweep finished meanwhile (checked and clicked in one step in the page, so
// a sweep ending between the check and the click cannot leave a disabled button to wait on).
const cancel = () => page.evaluate(() => { const b = document.querySelector('#sweep-cancel'); if (!b.disabled) b.click(); });
const messageShown = (sel, bound) => page.waitForFunction((s) => (document.querySelector(s)?.textContent || '').trim() !== '', sel, { timeout: bound });

// Each action does something and waits for its settled state; its bound (ms) is its timeout.
const ACTIONS = {
  async drag() {
    const id = pick(SLIDERS);
    const u0 = await updates(page);
    const [a, b] = [value(id), value(id)];
    const steps = Math.floor(between(10, 40));
    const gap = between(8, 30);
    await page.evaluate(async ([s, a0, b0, n, g]) => {
      const el = document.getElementById(s);
      for (let i = 0; i <= n; i++) {
        el.value = String(a0 + (b0 - a0) * i / n);
        el.dispatchEvent(new Event('input', { bubbles: true }));
        await new Promise((r) => setTimeout(r, g));
      }
      el.dispatchEvent(new Event('change', { bubbles: true }));
    }, [id, a, b, steps, gap]);
    await liveSettled(u0, 20000);
    return `${id} ${a}→${b}`;
  },
  async type() {
    const id = pick(SLIDERS);
    const u0 = await updates(page);
    if (rnd() < 0.7) {
      const v = value(id);
      await page.fill(`#${id}-num`, String(v));
      await liveSettled(u0, 20000);
      return `${id}-num ${v}`;
    }
    const v = pick(['abc', '-1', '1e9', 'NaN', '', '1..2']);
    await page.fill(`#${id}-num`, v);
    if (v !== '') await messageShown(`#${id}-msg`, 3000);
    await page.fill(`#${id}-num`, String(value(id)));
    await liveSettled(u0, 20000);
    return `${id}-num “${v}” then good`;
  },
  async preset() {
    const presets = await page.$$eval('[data-preset]:not([data-kind="map"])', (b) => b.map((x) => [x.dataset.preset, x.dataset.kind]));
    const [id, kind] = pick(presets);
    const u0 = await updates(page);
    await page.click(`[data-preset="${id}"]`);
    if (kind !== 'sweep') { // a response figure: the live panel shows it
      await liveSettled(u0, 20000);
      return `preset ${id} (response)`;
    }
    await sweepState(['running', 'done'], 15000);
    await page.waitForTimeout(between(300, 4000));
    await cancel();
    await sweepState(['cancelled', 'done'], 3000);
    return `preset ${id}`;
  },
  async sweep() {
    const param = pick(['omega', 'b', 'zeta', 'fe', 'bearing']);
    await page.selectOption('#sweep-param', param);
    const id = param === 'bearing' ? 'bearing1' : param;
    const [x, y] = [value(id), value(id)].sort((p, q) => p - q);
    const small = rnd() < 0.35;
    const points = small ? Math.floor(between(5, 30)) : Math.floor(between(100, 600));
    await page.fill('#sweep-from', String(x));
    await page.fill('#sweep-to', String(round(y + 0.01)));
    await page.fill('#sweep-points', String(points));
    await page.selectOption('#sweep-dir', pick(['up', 'down', 'both']));
    await page.click('#sweep-run');
    await sweepState(['running', 'done'], 15000);
    if (small) {
      await sweepState(['done'], 120000);
      return `sweep ${param} ${x}..${y} ×${points} to the end`;
    }
    await page.waitForTimeout(between(300, 6000));
    await cancel();
    await sweepState(['cancelled', 'done'], 3000);
    return `sweep ${param} ${x}..${y} ×${points} cancelled`;
  },
  async stiffness() {
    if ((await page.getAttribute('#stiffness-panel', 'open')) === null) await page.click('#stiffness-panel > summary');
    const waitSource = (s) => page.waitForFunction((x) => document.querySelector('#tvms-readout')?.dataset.source === x && !document.querySelector('#tvms-readout').hasAttribute('aria-busy'), s, { timeout: 30000 });
    const r = rnd();
    if (r < 0.35) {
      await page.check('#stiff-table2');
      await waitSource('table2');
      return 'stiffness Table 2';
    }
    // Choosing the geometry applies the form as it is; a form left impossible by an earlier
    // action is refused (its message shows, the radio goes back to Table 2): both settle.
    const refused = () => [...document.querySelectorAll('.geo-field .msg, #geo-apply-msg')].some((m) => m.textContent.trim() !== '');
    if (!(await page.isChecked('#stiff-geometry'))) {
      await page.click('#stiff-geometry');
      await page.waitForFunction((f) => (document.querySelector('#tvms-readout').dataset.source === 'geometry' && !document.querySelector('#tvms-readout').hasAttribute('aria-busy')) || new Function(`return (${f})()`)(), refused.toString(), { timeout: 30000 });
      if (!(await page.isChecked('#stiff-geometry'))) return 'stiffness geometry: the form was refused';
    }
    if (r < 0.5) {
      // Checked as typed: the message shows and Apply stays disabled.
      await page.fill('#geo-z1', '6');
      await messageShown('#geo-z1-msg', 30000);
      await page.fill('#geo-z1', '29');
      return 'stiffness z1 = 6 refused';
    }
    const z1 = Math.floor(between(22, 40));
    const z2 = Math.floor(between(22, 45));
    const x1 = round(between(-0.2, 0.2), 2);
    await page.fill('#geo-z1', String(z1));
    await page.fill('#geo-z2', String(z2));
    await page.fill('#geo-x1', String(x1));
    // A pair the form already refuses (e.g. undercut) keeps Apply disabled: nothing to send.
    if (await page.isDisabled('#geo-apply')) return `stiffness geometry z ${z1}/${z2} x1 ${x1} refused as typed`;
    await page.click('#geo-apply');
    await page.waitForFunction(() => (document.querySelector('#geo-apply-msg')?.textContent || '').trim() !== '' || document.querySelector('#tvms-readout').dataset.source === 'geometry', null, { timeout: 30000 });
    await page.waitForFunction(() => !document.querySelector('#tvms-readout').hasAttribute('aria-busy'), null, { timeout: 30000 });
    return `stiffness geometry z ${z1}/${z2} x1 ${x1}`;
  },
  async resize() {
    const w = Math.floor(between(...RESIZE.w));
    const h = Math.floor(between(...RESIZE.h));
    await page.setViewportSize({ width: w, height: h });
    await page.waitForTimeout(600);
    const ink = [];
    for (const id of LIVE_CHARTS) ink.push(await drawnFraction(page, id));
    if (!ink.every((f) => f > 0.02)) throw new Error(`a chart is blank after the resize: ${ink.map((f) => f.toFixed(3)).join(' ')}`);
    return `resize ${w}×${h}`;
  },
  async hash() {
    const u0 = await updates(page);
    const h = `omega=${value('omega')}&b=${value('b')}&zeta=${value('zeta')}&fe=${value('fe')}&bearing1=${value('bearing1')}&bearing2=${value('bearing1')}&apart=${pick([0, 1])}&log=${pick([0, 1])}&marks=${pick([0, 1])}`;
    await page.evaluate((x) => { location.hash = x; }, h);
    await liveSettled(u0, 20000);
    return `hash ${h}`;
  },
  async option() {
    const id = pick(['#log', '#marks', '#apart']);
    await page.click(id);
    await page.waitForTimeout(100);
    return `toggle ${id}`;
  },
  async restart() {
    const u0 = await updates(page);
    await page.click(pick(['#reset', '#defaults']));
    await liveSettled(u0, 20000);
    return 'restart/defaults';
  },
};
// The largest requests of the run: the largest preset (Fig. 4, 1400 values from rest) and the
// largest random sweep (600 values, both ways, Ω over its whole range), then Fig. 4 again: a new
// sweep's columns are built while the last one's are still held, so the page's peak is the
// largest sweep arriving while the largest is shown.
const WARM_UP = [
  { what: 'Fig. 4 preset', run: () => page.click('[data-preset="fig4"]') },
  {
    what: 'Ω sweep 600 values both ways',
    async run() {
      await page.selectOption('#sweep-param', 'omega');
      await page.fill('#sweep-from', String(ranges.omega[0]));
      await page.fill('#sweep-to', String(ranges.omega[1]));
      await page.fill('#sweep-points', '600');
      await page.selectOption('#sweep-dir', 'both');
      await page.click('#sweep-run');
    },
  },
  { what: 'Fig. 4 preset again', run: () => page.click('[data-preset="fig4"]') },
  // The regime map's own worker pool starts when the pointer first enters its panel (a drag or
  // a resize may pass over it): started here, with its largest preset map run to the end.
  {
    what: 'Ω × b map preset (200 × 100)',
    run: () => page.click('[data-preset="map-omega-b"]'),
    done: () => page.waitForFunction(() => document.querySelector('#map-status')?.dataset.state === 'done', null, { timeout: 240000 }),
  },
  // The largest window the run's resizes make: every chart, the diagram's and the map's pixel
  // images included, drawn at their largest size (their buffers live in the page's wasm
  // memory), then back to the run's first size.
  {
    what: `largest window ${RESIZE.w[1]}×${RESIZE.h[1]}`,
    async run() {
      await page.setViewportSize({ width: RESIZE.w[1], height: RESIZE.h[1] });
      await page.waitForTimeout(1500);
      await page.locator('#map-section').scrollIntoViewIfNeeded();
      await page.waitForTimeout(800);
      await page.setViewportSize({ width: 1440, height: 900 });
      await page.waitForTimeout(800);
    },
    done: () => Promise.resolve(),
  },
];
const WEIGHTS = { drag: 22, type: 14, preset: 8, sweep: 10, stiffness: 6, resize: 8, hash: 12, option: 8, restart: 4 };
const BAG = Object.entries(WEIGHTS).flatMap(([k, w]) => Array(w).fill(k));

// Memory: JS heap after a forced GC; wasm memory of the page and of each worker.
async function sample(label) {
  await cdp.send('HeapProfiler.collectGarbage');
  const heap = await cdp.send('Runtime.getHeapUsage');
  const [pageWasm, pageLive] = await page.evaluate(() => {
    const w = window.hcrgBoot?.wasm;
    return [w?.memory?.buffer.byteLength ?? null, w?.heap_in_use_bytes ? w.heap_in_use_bytes() : null];
  });
  const workers = [];
  for (const w of page.workers()) {
    // Each worker gets a name on first sight, so a replaced worker (Cancel terminates the busy
    // sweep workers and starts fresh ones, by design) is told apart from a growing one.
    const r = await w.evaluate(() => {
      self.soakName ??= Math.random().toString(36).slice(2, 8);
      const x = self.hcrgWasm;
      return [self.soakName, x?.memory?.buffer.byteLength ?? null, x?.heap_in_use_bytes ? x.heap_in_use_bytes() : null];
    }).catch(() => null);
    if (r) workers.push({ name: r[0], bytes: r[1], live: r[2], url: w.url().split("/").pop() });
  }
  return { label, t: Date.now(), jsHeapUsed: heap.usedSize, jsHeapTotal: heap.totalSize, pageWasm, pageLive, workers };
}

// The same state before the baseline and the end samples, so that what the page holds live
// (the last sweep's and the last map's data, the charts at one window size) is the same
// request both times: the run's first window, the paper's defaults, the Fig. 4 preset and the
// Ω × b map preset run to the end.
async function settle() {
  await cancel();
  await page.evaluate(() => { const b = document.querySelector('#map-cancel'); if (b && !b.disabled) b.click(); });
  await page.setViewportSize({ width: 1440, height: 900 });
  const u = await updates(page);
  await page.click('#defaults');
  await waitUpdate(page, u, 20000).catch(() => {});
  await page.click('[data-preset="fig4"]');
  await sweepState(['done'], 240000);
  await page.click('[data-preset="map-omega-b"]');
  await page.waitForFunction(() => document.querySelector('#map-status')?.dataset.state === 'done', null, { timeout: 240000 });
  await page.waitForTimeout(1000);
}
const mb = (x) => (x == null ? '—' : (x / 1048576).toFixed(2));

const violations = [];
const counts = {};
const samples = [];
try {
  await page.goto(server.url);
  await waitUpdate(page, 0);
  ranges = await page.evaluate((ids) => Object.fromEntries(ids.map((id) => {
    const el = document.getElementById(id);
    return [id, [Number(el.min), Number(el.max)]];
  })), SLIDERS);
  // Warm-up: the largest requests the run can make, run to the end, so that the wasm memories'
  // high-water marks (a linear memory grows to its largest request and never shrinks) are set
  // before the baseline: the growth judged after it is then a leak, not a first large sweep.
  const warm = [];
  for (const spec of WARM_UP) {
    const w0 = Date.now();
    await spec.run();
    await (spec.done ? spec.done() : sweepState(['done'], 240000));
    warm.push(`${spec.what} ${((Date.now() - w0) / 1000).toFixed(0)} s`);
  }
  console.log(`warm-up: ${warm.join('; ')}`);
  samples.push(await sample('warm'));
  const t0 = Date.now();
  const end = t0 + MINUTES * 60000;
  const baselineAt = t0 + 0.2 * MINUTES * 60000;
  let nextSample = t0 + 60000;
  let baseline = null;
  samples.push(await sample('0:00'));
  let n = 0;
  while (Date.now() < end) {
    const kind = pick(BAG);
    const e0 = errors.length;
    const a0 = Date.now();
    try {
      const what = await ACTIONS[kind]();
      counts[kind] = (counts[kind] || 0) + 1;
      if (process.env.SOAK_VERBOSE) console.log(`${((a0 - t0) / 1000).toFixed(0)} s  ${kind}: ${what} (${Date.now() - a0} ms)`);
    } catch (e) {
      const lines = e.message.split('\n');
      const why = [lines[0], ...lines.slice(1).filter((l) => /intercepts|not enabled|not visible|not stable/.test(l)).slice(-2)].join(' / ');
      const state = await page.evaluate(() => {
        const q = (x) => document.querySelector(x);
        const g = q('#stiff-geometry').getBoundingClientRect();
        return `sweep ${q('#sweep-status').dataset.state}, run ${q('#sweep-run').disabled ? 'disabled' : 'enabled'}, status “${q('#status').textContent}”, `
          + `stiffness panel ${q('#stiffness-panel').open ? 'open' : 'closed'}, geometry radio ${q('#stiff-geometry').checked ? 'checked' : 'unchecked'} at ${Math.round(g.x)},${Math.round(g.y)} ${Math.round(g.width)}×${Math.round(g.height)}, `
          + `read-out ${q('#tvms-readout').dataset.source}${q('#tvms-readout').hasAttribute('aria-busy') ? ' busy' : ''}, hash ${location.hash.slice(0, 60)}`;
      }).catch(() => '');
      violations.push(`${((a0 - t0) / 1000).toFixed(0)} s ${kind}: ${why} [${state}]`);
    }
    if (errors.length > e0) violations.push(`${kind}: console error ${errors.slice(e0).join(' | ').slice(0, 200)}`);
    n += 1;
    if (!baseline && Date.now() >= baselineAt) {
      await settle();
      baseline = await sample(`baseline ${((Date.now() - t0) / 60000).toFixed(1)} min`);
      samples.push(baseline);
    }
    if (Date.now() >= nextSample) { samples.push(await sample(`${((Date.now() - t0) / 60000).toFixed(1)} min`)); nextSample += 60000; }
  }
  // The state of the baseline again, then the final sample.
  await settle();
  const last = await sample(`end ${((Date.now() - t0) / 60000).toFixed(1)} min`);
  samples.push(last);
  await page.screenshot({ path: path.join(shots, 'soak-end.png') });

  console.log('sample                  JS heap MB  page wasm MB (live)  worker wasm MB (live)');
  for (const s of samples) console.log(`${s.label.padEnd(22)}  ${mb(s.jsHeapUsed).padStart(10)}  ${`${mb(s.pageWasm)} (${mb(s.pageLive)})`.padStart(19)}  ${s.workers.map((w) => `${w.name}:${w.url}:${mb(w.bytes)} (${mb(w.live)})`).join(' ')}`);
  const growth = (a, b) => (a ? (b - a) / a : null);
  // A worker alive at both samples is compared with itself; a worker started after the
  // baseline (a sweep worker replaced by Cancel: it runs the same wasm on the same kinds of
  // chunk) with the largest memory that the workers gone by the end (the replaced ones) had at
  // any sample from the baseline on: a fresh worker reaching the mark its predecessors reached
  // is no leak, one growing past it is. (The live worker, which is never replaced, is not a
  // yardstick: its working set is larger.)
  const since = samples.slice(samples.indexOf(baseline));
  const alive = (w) => last.workers.some((l) => l.name === w.name);
  const gone = since.flatMap((s) => s.workers.filter((w) => !alive(w)));
  const largest = Math.max(...(gone.length ? gone : baseline.workers).map((w) => w.bytes || 0));
  const workerGrowth = last.workers.map((w) => {
    const before = baseline.workers.find((b) => b.name === w.name);
    return { name: w.name, same: !!before, growth: w.bytes == null ? null : growth(before ? before.bytes : largest, w.bytes) };
  });
  const g = {
    jsHeap: growth(baseline.jsHeapUsed, last.jsHeapUsed),
    pageWasm: growth(baseline.pageWasm, last.pageWasm),
    pageLive: growth(baseline.pageLive, last.pageLive),
    workers: workerGrowth.map((w) => w.growth),
  };
  const pct = (x) => (x == null ? 'n/a' : `${(100 * x).toFixed(1)} %`);
  console.log(`actions: ${n} (${Object.entries(counts).map(([k, c]) => `${k} ${c}`).join(', ')})`);
  console.log(`SOAK ${JSON.stringify({ minutes: MINUTES, seed: SEED, actions: n, counts, violations: violations.length, consoleErrors: errors.length, baseline: baseline.label, growth: { jsHeap: pct(g.jsHeap), pageWasm: pct(g.pageWasm), pageLive: pct(g.pageLive), workers: g.workers.map(pct) }, jsHeapMB: [mb(baseline.jsHeapUsed), mb(last.jsHeapUsed)], pageWasmMB: [mb(baseline.pageWasm), mb(last.pageWasm)], pageLiveMB: [mb(baseline.pageLive), mb(last.pageLive)], workerWasmMB: [baseline.workers.map((w) => mb(w.bytes)), last.workers.map((w) => mb(w.bytes))], workersKept: workerGrowth.filter((w) => w.same).length })}`);

  check(`${n} actions in ${MINUTES} min, each settled within its bound`, violations.length === 0, violations.slice(0, 8).join(' ;; '));
  check('zero console errors', errors.length === 0, errors.slice(0, 5).join(' | '));
  check('as many workers at the end as at the baseline (cancelled ones are terminated, not piling up)', baseline.workers.length === last.workers.length && last.workers.length >= 3, `${baseline.workers.length} → ${last.workers.length}; ${workerGrowth.filter((w) => w.same).length} the same`);
  check(`JS heap grows < 20 % after the baseline`, g.jsHeap != null && g.jsHeap < GROWTH_LIMIT, `${mb(baseline.jsHeapUsed)} → ${mb(last.jsHeapUsed)} MB (${pct(g.jsHeap)})`);
  check(`page wasm heap in use grows < 20 % (the same state at both samples)`, g.pageLive != null && g.pageLive < GROWTH_LIMIT,
    `${mb(baseline.pageLive)} → ${mb(last.pageLive)} MB live (${pct(g.pageLive)}); the memory's size ${mb(baseline.pageWasm)} → ${mb(last.pageWasm)} MB (${pct(g.pageWasm)})`);
  check(`every worker's wasm memory grows < 20 %`, g.workers.length >= 2 && g.workers.every((x) => x != null && x < GROWTH_LIMIT), workerGrowth.map((w) => `${w.name}${w.same ? '' : ' (new)'} ${pct(w.growth)}`).join(', '));
} catch (err) {
  crashed(err);
} finally {
  await close();
}
finish();
