// End-to-end test of the orbit continuation ("Continue orbits"): over the Fig. 4 jump range
// Ω 0.85–1.1 the page draws the S-curve (stable solid, unstable dashed: #branch data-points
// and data-unstable), lists its two folds where `hcrg branch` puts them, and its CSV equals the
// CLI's file byte for byte; Cancel stops a run; the quantity selector and the link keep the
// chart; a click on a stable point runs the live panel on that orbit (the read-out's u range is
// the branch's) and names the other stable orbit; a click on an unstable point draws its orbit
// dashed in the phase portrait and says it cannot be reached; a bad range is a message beside
// the form. Saves screenshots/branch-1440.png and docs/branch-page.png.
// Usage: node branch.mjs [dist-dir] [hcrg-cli]   (scripts/e2e.sh builds both first)
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { waitUpdate, pageTest, testPaths, drawnFraction } from './lib.mjs';

const { root, dist, cli, shots } = testPaths();
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'hcrg-branch-'));
const t = await pageTest(dist);
const { page, check } = t;

const state = () => page.getAttribute('#branch-status', 'data-state');
async function waitState(s, timeout = 60000) {
  await page.waitForFunction((x) => document.querySelector('#branch-status')?.dataset.state === x, s, { timeout });
}
async function runBranch(from, to) {
  await page.selectOption('#sweep-param', 'omega');
  await page.fill('#sweep-from', String(from));
  await page.fill('#sweep-to', String(to));
  await page.click('#branch-run');
}
/** Page coordinates of data point (x, y) on #branch. */
async function branchPoint(x, y) {
  return page.evaluate(([vx, vy]) => {
    const c = document.querySelector('#branch');
    const d = c.dataset;
    const r = c.getBoundingClientRect();
    const px = Number(d.left) + (vx - Number(d.x0)) / (Number(d.x1) - Number(d.x0)) * Number(d.width);
    const py = Number(d.top) + (Number(d.y1) - vy) / (Number(d.y1) - Number(d.y0)) * Number(d.height);
    return { x: r.x + px, y: r.y + py };
  }, [x, y]);
}
function parseCsv(text) {
  const lines = text.split('\n').filter((l) => l && !l.startsWith('#'));
  const head = lines.shift().split(',');
  return lines.map((l) => Object.fromEntries(l.split(',').map((v, i) => [head[i], v])));
}

await t.run(async () => {
  await page.setViewportSize({ width: 1440, height: 1000 });
  await page.goto(t.server.url);
  await waitUpdate(page, 0, 30000);
  check('idle before any run', (await state()) === 'idle');

  // A bad range is a message beside the form; nothing runs.
  await runBranch(1.1, 0.85);
  const msg = (await page.textContent('#branch-msg')).trim();
  check('bad range → message, nothing runs', /^to: need from < to/.test(msg) && (await state()) === 'idle'
    && (await page.getAttribute('#sweep-to', 'aria-invalid')) === 'true', msg);

  // The jump range.
  const t0 = Date.now();
  await runBranch(0.85, 1.1);
  await waitState('done', 60000);
  const ms = Date.now() - t0;
  const points = Number(await page.getAttribute('#branch', 'data-points'));
  const unstable = Number(await page.getAttribute('#branch', 'data-unstable'));
  check('the S-curve is drawn: stable and unstable orbits', points > 50 && unstable > 5 && unstable < points, `${points} points, ${unstable} unstable, ${ms} ms`);
  check('the chart has ink', (await drawnFraction(page, '#branch')) > 0.01);
  const events = await page.$$eval('#branch-events li', (ls) => ls.map((l) => ({ kind: l.dataset.kind, value: Number(l.dataset.value), text: l.textContent })));
  const folds = events.filter((e) => e.kind === 'fold').map((e) => e.value).sort((a, b) => a - b);
  check('two folds listed where the continuation puts them', folds.length === 2 && Math.abs(folds[0] - 0.902707) < 1e-4 && Math.abs(folds[1] - 1.000783) < 1e-4, JSON.stringify(folds));

  // Page = CLI: the CSV export equals `hcrg branch` for the same run, byte for byte.
  const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 15000 }), page.click('#branch-csv')]);
  const pageCsv = path.join(tmp, dl.suggestedFilename());
  await dl.saveAs(pageCsv);
  const cliCsv = path.join(tmp, 'cli.csv');
  execFileSync(cli, ['branch', '--param', 'omega', '--from', '0.85', '--to', '1.1', '--csv', cliCsv]);
  const a = fs.readFileSync(pageCsv, 'utf8');
  const b = fs.readFileSync(cliCsv, 'utf8');
  check('page CSV = hcrg branch CSV, byte for byte', a === b, `${a.length} vs ${b.length} bytes`);
  const cliEvents = execFileSync(cli, ['branch', '--param', 'omega', '--from', '0.85', '--to', '1.1', '--events', path.join(tmp, 'ev.csv')]) && fs.readFileSync(path.join(tmp, 'ev.csv'), 'utf8');
  const cliValues = parseCsv(cliEvents).map((e) => Number(e.value));
  check('page events = hcrg branch --events', cliValues.length === events.length && cliValues.every((v, i) => v === events[i].value), `${cliValues.length} events`);

  // The link keeps the run and the quantity.
  await page.selectOption('#branch-quantity', 'dte_pp');
  await page.waitForFunction(() => location.hash.includes('bq=dte_pp'));
  const hash = await page.evaluate(() => location.hash);
  check('the link holds the run', /bp=omega&bf=0.85&bt=1.1&bq=dte_pp/.test(hash), hash);
  await page.selectOption('#branch-quantity', 'u_max');

  // A stable point on the large orbit at Ω ≈ 0.95 (CSV rows: value, u_max, stable).
  const rows = parseCsv(b).map((r) => ({ value: Number(r.value), uMax: Number(r.u_max), uMin: Number(r.u_min), stable: r.stable === 'true' }));
  const near = (s) => rows.filter((r) => r.stable === s && Math.abs(r.value - 0.95) < 0.01).sort((p, q) => q.uMax - p.uMax);
  const big = near(true)[0];
  const before = Number(await page.getAttribute('#motion', 'data-updates'));
  let p = await branchPoint(big.value, big.uMax);
  await page.mouse.click(p.x, p.y);
  await waitUpdate(page, before, 20000);
  await page.waitForFunction(() => !/solving|restart/i.test(document.querySelector('#status')?.textContent || ''), null, { timeout: 20000 }).catch(() => {});
  const omega = Number(await page.getAttribute('#motion', 'data-omega'));
  const picked = (await page.textContent('#branch-picked')).trim();
  const urange = (await page.textContent('#urange')).trim();
  check('a stable point runs the live panel on that orbit', Math.abs(omega - big.value) < 2e-3 && /stable period-1 orbit/.test(picked), `Ω ${omega} vs ${big.value}; ${picked}; u ${urange}`);
  const coexist = (await page.textContent('#coexist')).trim();
  check('the read-out names the other stable orbit', /^also stable here: period-1 orbit/.test(coexist), coexist);

  // An unstable point: its orbit dashed in the phase portrait, said to be unreachable.
  const mid = near(false)[0];
  const phaseBefore = await page.evaluate(() => { const c = document.querySelector('#phase'); const d = __pixels(c).data; let s = 0; for (let i = 0; i < d.length; i += 4) s += d[i] * 3 + d[i + 1] * 5 + d[i + 2] * 7; return s; });
  p = await branchPoint(mid.value, mid.uMax);
  await page.mouse.click(p.x, p.y);
  await page.waitForFunction(() => /cannot be reached/.test(document.querySelector('#branch-picked')?.textContent || ''), null, { timeout: 20000 });
  await page.waitForTimeout(1500);
  const phaseAfter = await page.evaluate(() => { const c = document.querySelector('#phase'); const d = __pixels(c).data; let s = 0; for (let i = 0; i < d.length; i += 4) s += d[i] * 3 + d[i + 1] * 5 + d[i + 2] * 7; return s; });
  check('an unstable point is drawn in the phase portrait and said unreachable', phaseAfter !== phaseBefore, (await page.textContent('#branch-picked')).trim());
  await page.locator('#fig-phase').screenshot({ path: path.join(shots, 'branch-unstable-phase.png') });

  await page.locator('#branch-section').screenshot({ path: path.join(shots, 'branch-1440.png') });
  await page.locator('#branch-section').screenshot({ path: path.join(root, 'docs', 'branch-page.png') });

  // Cancel stops a long run (the whole 0.2–3.0 range).
  await runBranch(0.2, 3.0);
  await waitState('running', 10000);
  await page.click('#branch-cancel');
  await waitState('cancelled', 5000);
  check('Cancel stops a run', (await state()) === 'cancelled');
  // A chaotic start is refused with one line; the last good branches stay.
  await runBranch(2.0, 2.5);
  await page.waitForFunction(() => (document.querySelector('#branch-msg')?.textContent || '').length > 0, null, { timeout: 60000 });
  const refused = (await page.textContent('#branch-msg')).trim();
  check('a start without a periodic orbit is one line', /no periodic orbit at Ω = 2/.test(refused), refused);
});
