// End-to-end test of the sweep section: the Fig. 4 preset runs on the worker
// pool to completion (progress 100 %, columns streaming), Cancel stops within 200 ms, clicking a
// column sets the live panel, a dragged box zooms (recomputed at higher density) with back /
// reset, a preset link reloads to the same figure, exports download non-empty files, the page's
// sweep (the continuation) equals the CLI's `hcrg bifurcation` bit for bit, columns and events
// (parity; when the CLI has no --events yet, the same library calls through
// tests/ui_branches.rs write_parity_reference), and the Ω 0.85..1.05 both-way sweep shows its
// events (markers, tap targets, the list) and its shaded coexistence range. Saves
// docs/fig4-page.png, docs/fig7b-page.png and screenshots/sweep-events-1280.png.
// Usage: node sweep.mjs [dist-dir] [hcrg-cli]   (scripts/e2e.sh builds both first)
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { waitUpdate, inkFraction, tally, openPage } from './lib.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.join(here, '..', '..');
const dist = process.argv[2] || path.join(root, 'dist');
const cli = process.argv[3] || path.join(root, 'target', 'release', 'hcrg');
const docs = path.join(root, 'docs');
const shots = path.join(here, 'screenshots');
fs.mkdirSync(docs, { recursive: true });
fs.mkdirSync(shots, { recursive: true });
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'hcrg-sweep-'));

const { check, finish } = tally();

const { server, browser, page, errors } = await openPage(dist);
await page.setViewportSize({ width: 1440, height: 1000 });

const state = () => page.getAttribute('#sweep-status', 'data-state');
const columns = async () => Number(await page.getAttribute('#sweep-status', 'data-columns'));
async function waitState(s, timeout = 60000) {
  await page.waitForFunction((x) => document.querySelector('#sweep-status')?.dataset.state === x, s, { timeout });
}
async function waitPoolIdle() {
  await page.waitForFunction(() => /no sweep yet|done|cancelled/.test(document.querySelector('#sweep-status')?.textContent || '') || document.querySelector('#sweep-status')?.dataset.state === 'running', null, { timeout: 15000 });
}
/** Canvas-relative CSS px of a data point on #bifurcation. */
async function bifPoint(x, yFrac = 0.5) {
  return page.evaluate(([v, f]) => {
    const c = document.querySelector('#bifurcation');
    const d = c.dataset;
    const r = c.getBoundingClientRect();
    const px = Number(d.left) + (v - Number(d.x0)) / (Number(d.x1) - Number(d.x0)) * Number(d.width);
    const py = Number(d.top) + f * Number(d.height);
    return { x: r.x + px, y: r.y + py };
  }, [x, yFrac]);
}
async function download(id) {
  const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 15000 }), page.click(id)]);
  const file = path.join(tmp, dl.suggestedFilename());
  await dl.saveAs(file);
  return file;
}
function parseCsv(text) {
  const lines = text.split('\n').filter((l) => l && !l.startsWith('#'));
  const head = lines.shift().split(',');
  return lines.map((l) => Object.fromEntries(l.split(',').map((v, i) => [head[i], v])));
}
const sectionShot = async (file) => {
  await page.locator('#sweep-section').scrollIntoViewIfNeeded();
  await page.locator('#sweep-section').screenshot({ path: file });
};

try {
  await page.goto(server.url);
  await waitUpdate(page, 0);
  await waitPoolIdle();
  check('sweep panel: idle at load, contract elements present', (await state()) === 'idle' &&
    (await page.$$eval('#sweep-param option', (o) => o.map((x) => x.value).join(','))) === 'omega,b,zeta,fe,bearing' &&
    (await page.$$('#sweep-from, #sweep-to, #sweep-points, #sweep-run, #sweep-cancel, progress#sweep-progress, canvas#bifurcation, canvas#lle')).length === 8);
  const presetIds = await page.$$eval('[data-preset]', (b) => b.map((x) => x.dataset.preset));
  const want = ['fig4', 'fig5', 'fig6a', 'fig6b', 'fig6j', 'fig6k', 'fig6l', 'fig6o', 'fig7a', 'fig7b', 'fig7c', 'fig7d', 'fig8', 'fig9', 'fig10', 'fig11', 'fig12', 'fig13', 'fig14a', 'fig15a', 'fig16a', 'fig17a', 'fig18a', 'fig19d'];
  check('every figure has a preset', want.every((w) => presetIds.includes(w)), `${presetIds.length} presets`);

  // 1. Fig. 4: runs to completion on the pool, streaming, progress 100 %.
  await page.click('[data-preset="fig4"]');
  await page.waitForFunction(() => Number(document.querySelector('#bifurcation')?.dataset.drawnColumns || 0) > 0, null, { timeout: 10000 });
  const midCols = await columns();
  const midState = await state();
  check('Fig. 4: columns stream in while running', midState === 'running' && midCols > 0 && midCols < 1400, `${midCols} columns, ${midState}`);
  const caption = (await page.textContent('#sweep-caption')).trim();
  check('Fig. 4: caption shown', /^Fig\. 4: Ω sweep/.test(caption), caption);
  const presetReset = await page.$eval('#sweep-reset', (c) => c.checked);
  const presetHash = await page.evaluate(() => location.hash);
  check('Fig. 4: the preset applies its protocol: "start every value from rest" checked, sr=1 in the link', presetReset && /[#&]sr=1(&|$)/.test(presetHash), `checked ${presetReset}, ${presetHash}`);
  await waitState('done', 90000);
  const elapsed = Number(await page.getAttribute('#sweep-status', 'data-elapsed-ms'));
  const first = Number(await page.getAttribute('#sweep-status', 'data-first-ms'));
  check('Fig. 4: runs to completion (1400 columns)', (await columns()) === 1400, `${(elapsed / 1000).toFixed(1)} s, first columns after ${first} ms`);
  check('Fig. 4: progress bar reaches 100 %', Number(await page.getAttribute('#sweep-progress', 'value')) === 100);
  await page.waitForTimeout(100);
  const inkB = await inkFraction(page, '#bifurcation');
  const inkL = await inkFraction(page, '#lle');
  check('Fig. 4: diagram and LLE chart drawn', inkB > 0.05 && inkL > 0.03, `ink ${inkB.toFixed(3)} / ${inkL.toFixed(3)}`);
  const hash4 = await page.evaluate(() => location.hash);
  check('Fig. 4: the URL holds the sweep', /sp=omega&sf=0\.2&st=3&sn=1400&sd=up&sr=1&preset=fig4/.test(hash4), hash4);
  await sectionShot(path.join(docs, 'fig4-page.png'));

  // 2. Click a column → the live panel shows that Ω.
  const target = 0.5;
  const p = await bifPoint(target);
  await page.mouse.click(p.x, p.y);
  await page.waitForFunction((w) => Math.abs(Number(document.querySelector('#motion').dataset.omega) - w) < 0.003 && !document.querySelector('#status').textContent.includes('solving'), target, { timeout: 15000 });
  const omegaNum = Number(await page.inputValue('#omega-num'));
  const liveText = (await page.textContent('#motion')).trim();
  check('click a column: the live panel is set to its Ω', Math.abs(omegaNum - target) < 0.003, `Ω = ${omegaNum}, ${liveText}`);
  check('click a column: marker and note', /live panel set to Ω/.test(await page.textContent('#sweep-picked')));

  // 3. Exports: PNG at print resolution and CSV with the settings header.
  const png = await download('#export-bifurcation-png');
  const pngBytes = fs.readFileSync(png);
  const w = pngBytes.readUInt32BE(16);
  check('export: bifurcation PNG at print resolution', pngBytes.length > 10000 && pngBytes.slice(1, 4).toString() === 'PNG' && w >= 3 * 900, `${path.basename(png)} ${pngBytes.length} B, ${w} px wide`);
  const csv = fs.readFileSync(await download('#export-bifurcation-csv'), 'utf8');
  check('export: bifurcation CSV with every parameter', csv.startsWith('# hcrg bifurcation') && /# controls = \{.*"omega"/.test(csv) && /# window = /.test(csv) && csv.includes('direction,value,u,du\nup,0.2,'), `${csv.length} B`);
  const sum = fs.readFileSync(await download('#export-lle-csv'), 'utf8');
  check('export: LLE summary CSV', sum.includes('direction,value,motion,period,lle,lle_per_period') && parseCsv(sum).length === 1400);
  const lpng = fs.statSync(await download('#export-lle-png')).size;
  const wpng = fs.statSync(await download('#export-spectrum-png')).size;
  const wcsv = fs.readFileSync(await download('#export-waveform-csv'), 'utf8');
  check('export: LLE and live charts (PNG, CSV)', lpng > 5000 && wpng > 5000 && wcsv.startsWith('# hcrg simulate') && wcsv.includes('tau,u,du'), `${lpng} B, ${wpng} B, ${wcsv.length} B`);

  // 4. Cancel stops at once (Fig. 5: 600 columns).
  await page.click('[data-preset="fig5"]');
  await page.waitForFunction(() => Number(document.querySelector('#sweep-status').dataset.columns) > 0, null, { timeout: 10000 });
  const cancelMs = await page.evaluate(async () => {
    const s = document.querySelector('#sweep-status');
    const t0 = performance.now();
    const done = new Promise((resolve) => {
      const ob = new MutationObserver(() => { if (s.dataset.state === 'cancelled') { ob.disconnect(); resolve(performance.now() - t0); } });
      ob.observe(s, { attributes: true });
    });
    document.querySelector('#sweep-cancel').click();
    return done;
  });
  const colsAtCancel = await columns();
  await page.waitForTimeout(800);
  check('Cancel stops within 200 ms', cancelMs <= 200 && (await state()) === 'cancelled', `${cancelMs.toFixed(1)} ms`);
  const drawnAfter = Number(await page.getAttribute('#bifurcation', 'data-drawn-columns'));
  check('after Cancel no more columns arrive, drawn ones stay', (await columns()) === colsAtCancel && colsAtCancel < 600 && drawnAfter === colsAtCancel, `${colsAtCancel} columns, ${drawnAfter} drawn`);

  // 5. Parity with the CLI on the same settings. The model takes sin, cos and log from the
  // `libm` crate on both platforms and the CLI converts units exactly (3.0 / 1e3, not
  // 3.0 * 1e-3), so the page and the CLI agree bit for bit, chaotic columns included;
  // `afterChaos` (columns continued out of chaos) is reported but exempts nothing.
  // The reference: `hcrg bifurcation --events` when the CLI has it (the continuation), else the
  // same library calls through a native test (tests/ui_branches.rs write_parity_reference).
  const cliHasEvents = (() => {
    try { return execFileSync(cli, ['bifurcation', '--help'], { encoding: 'utf8' }).includes('--events'); } catch { return false; }
  })();
  function reference(from, to, points, tr, pe, reset) {
    if (cliHasEvents || reset) {
      const args = ['bifurcation', '--param', 'omega', '--from', String(from), '--to', String(to), '--points', String(points), '--direction', 'both', '--transient', String(tr), '--periods', String(pe), '--csv', path.join(tmp, 'cli.csv'), '--events', path.join(tmp, 'cli-events.csv'), ...(reset ? ['--reset'] : [])];
      execFileSync(cli, args, { stdio: ['ignore', 'ignore', 'ignore'] });
    } else {
      execFileSync('cargo', ['test', '--locked', '--test', 'ui_branches', 'write_parity_reference', '--', '--ignored', '--exact'], { cwd: root, stdio: ['ignore', 'ignore', 'inherit'], env: { ...process.env, HCRG_PARITY: `${from},${to},${points},${tr},${pe},${tmp}` } });
    }
    const eventRows = fs.readFileSync(path.join(tmp, 'cli-events.csv'), 'utf8').split('\n').filter((l) => l && !l.startsWith('#')).slice(1);
    return {
      rows: parseCsv(fs.readFileSync(path.join(tmp, 'cli.csv'), 'utf8')),
      sum: parseCsv(fs.readFileSync(path.join(tmp, 'cli-summary.csv'), 'utf8')),
      eventRows,
    };
  }
  async function parity(from, to, points = 44, tr = 150, pe = 40, reset = false) {
    const ref = reference(from, to, points, tr, pe, reset);
    const cliRows = ref.rows;
    const cliSum = ref.sum;
    await page.goto(`${server.url}#sp=omega&sf=${from}&st=${to}&sn=${points}&sd=both${reset ? '&sr=1' : ''}&tr=${tr}&pe=${pe}`);
    await waitState('done', 90000);
    const pageCsv = fs.readFileSync(await download('#export-bifurcation-csv'), 'utf8');
    const pageRows = parseCsv(pageCsv);
    const pageSum = parseCsv(fs.readFileSync(await download('#export-lle-csv'), 'utf8'));
    const pageEvents = pageCsv.split('\n').filter((l) => l.startsWith('# event = ')).map((l) => l.slice('# event = '.length));
    const eventsSame = pageEvents.length === ref.eventRows.length && pageEvents.every((e, i) => e === ref.eventRows[i]);
    const protocol = (reset ? /# protocol = reset\n/ : /# protocol = continuation\n/).test(pageCsv) &&
      (await page.$eval('#sweep-reset', (c) => c.checked)) === reset;
    const key = (r) => `${r.direction} ${r.value}`;
    // Columns continued out of chaos: any earlier column of the same chunk (lead-in included)
    // chaotic in the CLI's run.
    const afterChaos = new Set();
    for (const dir of ['up', 'down']) {
      const col = cliSum.filter((r) => r.direction === dir);
      col.forEach((r, i) => {
        const chunkStart = Math.floor(i / 20) * 20;
        for (let j = Math.max(0, chunkStart - 3); j < i; j++) if (col[j].motion === 'chaotic') afterChaos.add(key(r));
      });
    }
    const motionOf = new Map(cliSum.map((r) => [key(r), r.motion]));
    let same = 0;
    let sameClean = true;
    const keysSame = cliSum.length === pageSum.length && cliSum.every((r, i) => key(r) === key(pageSum[i]));
    cliSum.forEach((r, i) => {
      if (pageSum[i] && r.motion === pageSum[i].motion) same += 1;
      else if (!afterChaos.has(key(r))) sameClean = false;
    });
    let worst = 0;
    let worstAll = 0;
    let periodic = 0;
    let rowsSame = cliRows.length === pageRows.length;
    for (let i = 0; i < Math.min(cliRows.length, pageRows.length); i++) {
      const a = cliRows[i];
      const b = pageRows[i];
      if (key(a) !== key(b)) { rowsSame = false; break; }
      const gap = Math.max(Math.abs(Number(a.u) - Number(b.u)), Math.abs(Number(a.du) - Number(b.du)));
      worstAll = Math.max(worstAll, gap);
      if (/^period-/.test(motionOf.get(key(a)) || '')) {
        periodic += 1;
        worst = Math.max(worst, gap);
      }
    }
    // bit for bit: the same text in every row
    const exact = rowsSame && cliRows.every((a, i) => a.u === pageRows[i].u && a.du === pageRows[i].du);
    return { n: cliSum.length, keysSame, same, sameClean, afterChaos: afterChaos.size, rowsSame, exact, periodic, worst, worstAll, pageSum, eventsSame, pageEvents, refEvents: ref.eventRows, protocol };
  }
  const refName = cliHasEvents ? 'hcrg bifurcation --events' : 'run_continuation + events::detect (native; the CLI has no --events yet)';

  // 5b. The paper's protocol: a rest start at every value (`sr=1`, the form's
  // #sweep-reset checked) equals `hcrg bifurcation --reset` bit for bit, columns and events,
  // across the jump at the paper's Ω = 0.906.
  const rest = await parity(0.85, 1.05, 41, 150, 40, true);
  check('rest start at every value: columns bit for bit and the same events as hcrg bifurcation --reset', rest.exact && rest.eventsSame && rest.protocol && rest.keysSame, `${rest.n} columns, ${rest.pageEvents.length} events`);
  const calm = await parity(1.35, 1.66);
  check('parity with the CLI, Ω ∈ [1.35, 1.66] (periodic): same motion type in every column', calm.keysSame && calm.n === 88 && calm.same === 88 && calm.afterChaos === 0, `${calm.same} / ${calm.n}`);
  check('parity with the CLI, Ω ∈ [1.35, 1.66]: same Poincaré values to 1e-9', calm.rowsSame && calm.periodic >= 40 * 80 && calm.worst <= 1e-9, `${calm.periodic} samples, max |Δ| = ${calm.worst.toExponential(1)}`);
  const wild = await parity(1.5, 2.1);
  check('parity with the CLI, Ω ∈ [1.5, 2.1] (chaotic): same motion type in every column', wild.keysSame && wild.same === wild.n, `${wild.same} / ${wild.n} columns the same; ${wild.afterChaos} continued out of chaos`);
  check('parity with the CLI, Ω ∈ [1.5, 2.1]: same Poincaré values to 1e-9 for periodic points', wild.rowsSame && wild.periodic > 0 && wild.worst <= 1e-9, `${wild.periodic} samples, max |Δ| = ${wild.worst.toExponential(1)}`);
  check('parity with the CLI, Ω ∈ [1.5, 2.1]: chaotic columns too agree to 1e-9 (libm on both sides)', wild.rowsSame && wild.worstAll <= 1e-9, `max |Δ| over all samples = ${wild.worstAll.toExponential(1)}`);
  check(`parity, Ω ∈ [1.5, 2.1]: columns bit for bit and the same events as ${refName}`, wild.exact && wild.eventsSame && wild.protocol, `${wild.pageEvents.length} events on the page, ${wild.refEvents.length} in the reference`);
  const pageSum = wild.pageSum;

  // 6. Zoom: drag a box over Ω ∈ [1.6, 1.8] → a new sweep of 44 points there; Back and Reset.
  const inRange = (rows, a, b) => rows.filter((r) => Number(r.value) >= a && Number(r.value) <= b).length;
  const before = inRange(pageSum, 1.6, 1.8);
  const a = await bifPoint(1.6, 0.1);
  const b = await bifPoint(1.8, 0.9);
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  await page.mouse.move((a.x + b.x) / 2, (a.y + b.y) / 2, { steps: 4 });
  await page.mouse.move(b.x, b.y, { steps: 4 });
  await page.mouse.up();
  await waitState('running', 5000).catch(() => {});
  await waitState('done', 60000);
  const zf = Number(await page.inputValue('#sweep-from'));
  const zt = Number(await page.inputValue('#sweep-to'));
  const zoomSum = parseCsv(fs.readFileSync(await download('#export-lle-csv'), 'utf8'));
  const after = inRange(zoomSum, zf, zt);
  check('zoom: recomputed over the dragged range', Math.abs(zf - 1.6) < 0.01 && Math.abs(zt - 1.8) < 0.01, `[${zf}, ${zt}]`);
  check('zoom: more points in the range (not a pixel zoom)', after > before && (await columns()) === 88, `${before} → ${after} columns`);
  check('zoom: Back is enabled', !(await page.isDisabled('#zoom-back')));
  await page.click('#zoom-back');
  await page.waitForTimeout(100);
  check('zoom: Back restores the previous sweep', Number(await page.inputValue('#sweep-from')) === 1.5 && Number(await page.inputValue('#sweep-to')) === 2.1 && (await state()) === 'done' && (await columns()) === 88);
  check('zoom: Reset disabled at the top level', await page.isDisabled('#zoom-reset'));

  // 7. Fig. 7b and a preset link that reloads to the same figure.
  await page.click('[data-preset="fig7b"]');
  await waitState('done', 60000);
  const hash7 = await page.evaluate(() => location.hash);
  await page.waitForTimeout(100);
  check('Fig. 7b: b sweep done and drawn', (await columns()) === 500 && (await inkFraction(page, '#bifurcation')) > 0.03, hash7);
  await sectionShot(path.join(docs, 'fig7b-page.png'));
  await page.reload();
  await waitState('done', 60000);
  check('preset link reloads to the same figure', (await page.evaluate(() => location.hash)) === hash7 && (await page.inputValue('#sweep-param')) === 'b' && (await page.inputValue('#sweep-points')) === '500' && (await columns()) === 500 && /^Fig\. 7b/.test(await page.textContent('#sweep-caption')) && (await page.getAttribute('[data-preset="fig7b"]', 'aria-pressed')) === 'true');
  await page.goto(server.url + '#preset=fig10');
  await waitUpdate(page, 0);
  await page.waitForFunction(() => Math.abs(Number(document.querySelector('#motion').dataset.omega) - 1.283) < 1e-9, null, { timeout: 15000 });
  check('a response preset link sets the live panel (Fig. 10: Ω = 1.283, b = 0.75)', (await page.inputValue('#b-num')) === '0.75', await page.textContent('#motion'));

  // 7b. The hysteresis sweep across the jump, Ω 0.85..1.05 both ways: events drawn and listed, the
  // coexistence range shaded, the same events as the CLI. At 1280 x 720 (a laptop).
  await page.setViewportSize({ width: 1280, height: 720 });
  const hyst = await parity(0.85, 1.05, 101, 150, 40);
  check(`hysteresis sweep Ω ∈ [0.85, 1.05]: columns bit for bit and events equal to ${refName}`, hyst.exact && hyst.eventsSame && hyst.keysSame, `${hyst.pageEvents.length} events: ${hyst.pageEvents.map((e) => e.split(',').slice(0, 3).join(' ')).join('; ')}`);
  const listed = await page.$$eval('#sweep-events li.event', (l) => l.map((x) => ({ kind: x.dataset.kind, dir: x.dataset.direction, value: Number(x.dataset.value), text: x.textContent })));
  const names = ['fold', 'period-doubling', 'neimark-sacker', 'grazing', 'chaos-onset', 'crisis'];
  check('events listed under the chart, one entry per event, data-kind the exact kind name', listed.length === hyst.pageEvents.length && listed.length > 0 && listed.every((e, i) => names.includes(e.kind) && hyst.pageEvents[i].split(',')[1] === e.kind) && (await page.getAttribute('#sweep-events', 'data-state')) === 'done', listed.map((e) => `${e.kind}@${e.value.toFixed(4)} ${e.dir}`).join(', '));
  // Both jumps are folds, the turning points of the S-curve (Ω = 1.000783 going up, 0.902707
  // going down, `hcrg branch`), whatever the grid; neither is a crisis.
  const folds = listed.filter((e) => e.kind === 'fold');
  check('both jumps named folds at the turning points: up near Ω = 1.00078, down near 0.90271, no crisis', folds.some((e) => e.dir === 'up' && Math.abs(e.value - 1.000783) < 1e-4) && folds.some((e) => e.dir === 'down' && Math.abs(e.value - 0.902707) < 1e-4) && !listed.some((e) => e.kind === 'crisis'), listed.map((e) => `${e.kind} ${e.dir} ${e.value.toFixed(5)}`).join(', '));
  const marks = await page.evaluate(() => {
    const c = document.querySelector('#bifurcation');
    const ctx = c.getContext('2d');
    const s = c.width / c.getBoundingClientRect().width;
    const cr = c.getBoundingClientRect();
    return [...document.querySelectorAll('#sweep-marks .event-mark')].map((m) => {
      const r = m.getBoundingClientRect();
      const x = (r.x - cr.x + 3) * s;
      const y = (r.y - cr.y + r.height / 2) * s;
      const d = ctx.getImageData(Math.floor(x), Math.floor(y), 1, 1).data;
      const inside = r.x >= cr.x - 1 && r.right <= cr.right + 1 && r.y >= cr.y - 1 && r.bottom <= cr.bottom + 1;
      return { kind: m.dataset.kind, count: Number(m.dataset.count), title: m.title, rgb: [d[0], d[1], d[2]], inside, w: r.width, h: r.height, x: r.x, right: r.right };
    });
  });
  const up = [31, 78, 153];
  const down = [214, 60, 30];
  const same = (a, b) => a.every((v, i) => Math.abs(v - b[i]) <= 2);
  const grouped = marks.reduce((n, m) => n + m.count, 0);
  const apart = marks.every((m, i) => i === 0 || m.x >= marks[i - 1].right - 0.5);
  check('overlapping labels are grouped in one row, not stacked: every event in one label, no two labels overlap', grouped === listed.length && apart, `${marks.length} labels for ${listed.length} events`);
  check('event markers drawn on the diagram (label in its sweep colour) with a tap target inside the canvas', marks.length > 0 && marks.every((m) => (same(m.rgb, up) || same(m.rgb, down)) && m.inside && m.w >= 16 && m.h >= 12), marks.map((m) => `${m.kind} ${m.rgb}`).join('; '));
  check('a marker\'s tooltip gives the value and the multipliers', marks.filter((m) => m.kind === 'fold').every((m) => /Ω = 0\.9|Ω = 1\.0/.test(m.title) && /mu = /.test(m.title)) && marks.some((m) => m.kind === 'fold'), marks.map((m) => m.title).slice(0, 2).join(' | '));
  await page.click('#sweep-marks .event-mark');
  check('tapping a marker shows its details', /at Ω = /.test(await page.textContent('#sweep-event-detail')), await page.textContent('#sweep-event-detail'));
  const coexist = JSON.parse((await page.evaluate(() => document.querySelector('#bifurcation').parentElement.dataset.coexistence)) || '[]');
  const shade = await page.evaluate(([ranges]) => {
    const c = document.querySelector('#bifurcation');
    const d = c.dataset;
    const ctx = c.getContext('2d');
    const s = c.width / c.getBoundingClientRect().width;
    const tinted = (v) => {
      const x = Math.floor((Number(d.left) + (v - Number(d.x0)) / (Number(d.x1) - Number(d.x0)) * Number(d.width)) * s);
      const top = Math.floor(Number(d.top) * s);
      const h = Math.floor(Number(d.height) * s * 0.9);
      const px = ctx.getImageData(x, top, 1, h).data;
      let n = 0;
      for (let i = 0; i < h; i++) if (px[4 * i] >= 250 && Math.abs(px[4 * i + 1] - 239) <= 6 && Math.abs(px[4 * i + 2] - 200) <= 8) n += 1;
      return n / h;
    };
    const r = ranges[0] || [0, 0];
    return { inside: tinted(0.5 * (r[0] + r[1]) + 0.003), outside: tinted(0.86) };
  }, [coexist]);
  check('coexistence range shaded and exposed (data-coexistence)', coexist.length === 1 && coexist[0][0] < 0.915 && coexist[0][0] > 0.895 && coexist[0][1] > 0.99 && coexist[0][1] < 1.01 && shade.inside > 0.3 && shade.outside < 0.02, `${JSON.stringify(coexist)}, tinted ${shade.inside.toFixed(2)} inside / ${shade.outside.toFixed(2)} outside`);
  const both = await page.evaluate(() => {
    const c = document.querySelector('#bifurcation');
    const ctx = c.getContext('2d');
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    let u = 0;
    let w = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (d[i] === 31 && d[i + 1] === 78 && d[i + 2] === 153) u += 1;
      if (d[i] === 214 && d[i + 1] === 60 && d[i + 2] === 30) w += 1;
    }
    return { up: u, down: w };
  });
  check('both branches visible where they overlap (down dots ring the up dots)', both.up > 200 && both.down > 200, `${both.up} up px, ${both.down} down px`);
  await page.locator('.chart-bif').scrollIntoViewIfNeeded();
  await page.screenshot({ path: path.join(shots, 'sweep-events-1280.png') });
  await page.locator('.sweep-events-box').screenshot({ path: path.join(shots, 'sweep-events-list.png') });
  await page.setViewportSize({ width: 1440, height: 1000 });

  // 8. Bad sweep input: a message naming the field, nothing runs.
  await page.fill('#sweep-from', '5');
  await page.click('#sweep-run');
  check('bad sweep range → message, nothing runs', /from/.test(await page.textContent('#sweep-msg')) && (await state()) !== 'running', (await page.textContent('#sweep-msg')).trim());

  check('zero console errors', errors.length === 0, errors.join(' | '));
} catch (e) {
  check('no exception in the test', false, e.stack || String(e));
  await page.screenshot({ path: path.join(shots, '99-sweep-failure.png'), fullPage: true }).catch(() => {});
} finally {
  await browser.close();
  await server.close();
  fs.rmSync(tmp, { recursive: true, force: true });
}
finish();
