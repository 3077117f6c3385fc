// End-to-end test of the basins panel ("Basins of attraction"): every id the panel's contract
// names is on the page; a bad box is a message beside its input; a run at the Fig. 4 jump
// range (Ω = 0.906) goes running → done with data-pixels = nu × ndu, drawn coarse first; the
// legend's shares sum to 1 and name the kicks; the page's CSV equals `hcrg basins --csv` for
// the same settings byte for byte; Cancel stops a run; the link keeps the plane; a hover names
// a start's attractor and a click starts the live panel there; the fractions against Ω mark
// where the rest start changes basin, as `hcrg basins --param omega --fractions` says.
// Saves screenshots/basins-1440.png.
// Usage: node basins.mjs [dist-dir] [hcrg-cli]   (scripts/e2e.sh builds both first)
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { waitUpdate, pageTest, testPaths, drawnFraction } from './lib.mjs';

const { dist, cli, shots } = testPaths();
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'hcrg-basins-'));
const t = await pageTest(dist);
const { page, check } = t;

const IDS = ['basins-u-from', 'basins-u-to', 'basins-nu', 'basins-du-from', 'basins-du-to', 'basins-ndu',
  'basins-run', 'basins-cancel', 'basins', 'basins-status', 'basins-msg', 'basins-legend', 'basins-hover',
  'basins-picked', 'basins-csv', 'basins-png', 'basins-fr-from', 'basins-fr-to', 'basins-fr-points',
  'basins-fr-samples', 'basins-fr-run', 'basins-fractions', 'basins-fr-status', 'basins-fr-legend',
  'basins-fr-csv'];
const state = () => page.getAttribute('#basins-status', 'data-state');
async function waitState(s, timeout = 120000) {
  await page.waitForFunction((x) => document.querySelector('#basins-status')?.dataset.state === x, s, { timeout });
}
async function fillPlane(p) {
  for (const [id, v] of Object.entries(p)) await page.fill(`#basins-${id}`, String(v));
}
/** Page coordinates of pixel (col, row) of #basins (row 0 at the bottom). */
async function pixelPoint(col, row) {
  return page.evaluate(([c, r]) => {
    const el = document.querySelector('#basins');
    const d = el.dataset;
    const b = el.getBoundingClientRect();
    const w = Number(d.width) / Number(d.nu);
    const h = Number(d.height) / Number(d.ndu);
    return { x: b.x + Number(d.left) + (c + 0.5) * w, y: b.y + Number(d.top) + Number(d.height) - (r + 0.5) * h };
  }, [col, row]);
}

await t.run(async () => {
  await page.setViewportSize({ width: 1440, height: 1000 });
  // The live panel at Ω = 0.906, inside the Fig. 4 jump range, from the link.
  await page.goto(`${t.server.url}#omega=0.906`);
  await waitUpdate(page, 0, 30000);
  const missing = [];
  for (const id of IDS) if ((await page.$(`#${id}`)) === null) missing.push(id);
  check('every id of the panel is on the page', missing.length === 0, missing.join(' '));
  check('idle before any run', (await state()) === 'idle');
  const order = await page.evaluate(() => {
    const ids = [...document.querySelectorAll('section')].map((s) => s.id);
    return ids.indexOf('basins-section') === ids.indexOf('branch-section') + 1;
  });
  check('the panel follows the orbit continuation', order);

  // A bad box is a message beside its input; nothing runs.
  await fillPlane({ 'u-from': 15, 'u-to': -5 });
  await page.click('#basins-run');
  const msg = (await page.textContent('#basins-msg')).trim();
  check('bad box → message beside the field, nothing runs', /^u₀ from: need u₀ from < u₀ to/.test(msg)
    && (await state()) === 'idle' && (await page.getAttribute('#basins-u-from', 'aria-invalid')) === 'true', msg);

  // A 40 × 30 plane at the live panel's Ω: running, coarse first, done.
  const plane = { 'u-from': -5, 'u-to': 15, nu: 40, 'du-from': -10, 'du-to': 10, ndu: 30 };
  await fillPlane(plane);
  // Every drawing's own pixels (data-drawn), in order.
  await page.evaluate(() => {
    window.__basinsDrawn = [];
    const c = document.querySelector('#basins');
    new MutationObserver(() => window.__basinsDrawn.push(Number(c.dataset.drawn)))
      .observe(c, { attributes: true, attributeFilter: ['data-drawn'] });
  });
  const t0 = Date.now();
  await page.click('#basins-run');
  await waitState('running', 10000);
  await waitState('done');
  await page.waitForFunction(() => Number(document.querySelector('#basins')?.dataset.drawn) === 1200, null, { timeout: 10000 });
  const drawn = await page.evaluate(() => window.__basinsDrawn);
  const coarseMs = Number(await page.getAttribute('#basins-status', 'data-coarse-ms'));
  const pixels = Number(await page.getAttribute('#basins-status', 'data-pixels'));
  check('run → done with data-pixels = nu × ndu', pixels === 40 * 30, `${pixels} pixels, ${Date.now() - t0} ms`);
  const partial = drawn.filter((n) => n > 0 && n < 40 * 30);
  check('drawn coarse first, then full', partial.length > 0 && drawn.indexOf(partial[0]) < drawn.indexOf(40 * 30) && coarseMs > 0,
    `own pixels drawn: ${drawn.join(' ')}; coarse rows in after ${coarseMs} ms`);
  check('the plane has ink', (await drawnFraction(page, '#basins')) > 0.2);

  // The legend: shares sum to 1; both orbits with their kicks.
  const legend = await page.$$eval('#basins-legend li', (ls) => ls.map((l) => ({ n: Number(l.dataset.attractor), f: Number(l.dataset.fraction), text: l.textContent })));
  const sum = legend.reduce((s, l) => s + l.f, 0);
  check('legend fractions sum to 1', legend.length >= 2 && Math.abs(sum - 1) < 1e-9, JSON.stringify(legend));
  check('the legend names motion, u range and kick in m/s', legend.every((l) => /period-1, u from/.test(l.text)) && legend.some((l) => /m\/s/.test(l.text)), legend.map((l) => l.text).join(' | '));

  // Page = CLI: the CSV export equals `hcrg basins --csv` for the same settings, byte for byte.
  const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 15000 }), page.click('#basins-csv')]);
  const pageCsv = path.join(tmp, dl.suggestedFilename());
  await dl.saveAs(pageCsv);
  const cliCsv = path.join(tmp, 'cli.csv');
  execFileSync(cli, ['basins', '--omega', '0.906', '--u-from', '-5', '--u-to', '15', '--nu', '40', '--du-from', '-10', '--du-to', '10', '--ndu', '30', '--csv', cliCsv]);
  const a = fs.readFileSync(pageCsv, 'utf8');
  const b = fs.readFileSync(cliCsv, 'utf8');
  check('page CSV = hcrg basins --csv, byte for byte', a === b, `${a.length} vs ${b.length} bytes`);
  const [png] = await Promise.all([page.waitForEvent('download', { timeout: 15000 }), page.click('#basins-png')]);
  check('PNG export', /\.png$/.test(png.suggestedFilename()), png.suggestedFilename());

  // The link keeps the plane.
  const hash = await page.evaluate(() => location.hash);
  check('the link holds the plane', /au=-5,15,40&av=-10,10,30/.test(hash), hash);

  // Hover names a start's attractor; a click starts the live panel from it.
  await page.locator('#basins').scrollIntoViewIfNeeded();
  const p = await pixelPoint(30, 20);
  await page.mouse.move(p.x, p.y);
  const hover = (await page.textContent('#basins-hover')).trim();
  check('hover names the attractor of a start', /→ attractor \d: period-1/.test(hover), hover);
  const before = Number(await page.getAttribute('#motion', 'data-updates'));
  await page.mouse.click(p.x, p.y);
  await waitUpdate(page, before, 20000);
  const picked = (await page.textContent('#basins-picked')).trim();
  const omega = Number(await page.getAttribute('#motion', 'data-omega'));
  check('a click starts the live panel from that start', /^live panel started from u₀ = /.test(picked) && omega === 0.906, `${picked}; Ω ${omega}`);
  await page.locator('#basins-section').screenshot({ path: path.join(shots, 'basins-1440.png') });

  // The fractions against Ω: where the rest start changes basin, as the CLI says.
  await page.fill('#basins-fr-from', '0.88');
  await page.fill('#basins-fr-to', '0.96');
  await page.fill('#basins-fr-points', '9');
  await page.fill('#basins-fr-samples', '60');
  await page.click('#basins-fr-run');
  await page.waitForFunction(() => document.querySelector('#basins-fr-status')?.dataset.state === 'done', null, { timeout: 180000 });
  const change = await page.getAttribute('#basins-fr-status', 'data-rest-change');
  const fr = path.join(tmp, 'fr.csv');
  execFileSync(cli, ['basins', '--omega', '0.906', '--u-from', '-5', '--u-to', '15', '--du-from', '-10', '--du-to', '10', '--param', 'omega', '--from', '0.88', '--to', '0.96', '--points', '9', '--samples', '60', '--fractions', fr]);
  const line = fs.readFileSync(fr, 'utf8').split('\n').find((l) => l.startsWith('# rest start changes basin')) || '';
  const [x0, x1] = change.split(',');
  check('the fractions mark the rest start\'s change of basin where the CLI does', change !== '' && line.includes(`omega = ${x0} and ${x1}`), `${change} vs ${line}`);
  check('the fractions chart has ink', (await drawnFraction(page, '#basins-fractions')) > 0.01);

  // Cancel stops a long run.
  await fillPlane({ nu: 400, ndu: 300 });
  await page.click('#basins-run');
  await waitState('running', 10000);
  await page.click('#basins-cancel');
  await waitState('cancelled', 5000);
  check('Cancel stops a run', (await state()) === 'cancelled');
});
