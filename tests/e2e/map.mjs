// End-to-end test of the regime-map panel: a small map from a link runs on
// the worker pool (coarse image first) to done, its CSV equals the CLI's for the same
// settings, the URL restores it on reload, hover shows a pixel's values, a click sets the live
// panel, a dragged box zooms (recomputed) and Back returns, Cancel stops the workers, bad input
// is shown beside its field with the last good map kept, colour by LLE / impact, the presets
// run, and a hysteresis map (both ways, coexistence, curves) from a link equals the CLI's. Screenshots at 1280x720 in tests/e2e/screenshots/map-*.png.
// Usage: node map.mjs [dist-dir] [hcrg-cli]
// Parity reference: `hcrg map --csv` if the CLI has the command; otherwise the native
// reference writer `cargo test --test ui_map -- --ignored write_reference` (map::solve +
// map_csv::write, what `hcrg map` calls), and the test says which it used.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync, spawnSync } from 'node:child_process';
import { tally, openPage, waitUpdate, testPaths } from './lib.mjs';

const { root, dist, cli, shots } = testPaths();
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'hcrg-map-'));
const { check, finish } = tally();

const { server, browser, page, errors } = await openPage(dist);
await page.setViewportSize({ width: 1280, height: 720 });

const SMALL = { x: 'omega', x0: 0.5, x1: 2.5, nx: 12, y: 'b', y0: 0.5, y1: 4, ny: 6, tr: 20, pe: 16 };
const smallHash = `#mx=${SMALL.x}&mx0=${SMALL.x0}&mx1=${SMALL.x1}&mnx=${SMALL.nx}&my=${SMALL.y}&my0=${SMALL.y0}&my1=${SMALL.y1}&mny=${SMALL.ny}&mtr=${SMALL.tr}&mpe=${SMALL.pe}`;

const status = (k) => page.getAttribute('#map-status', `data-${k}`);
const state = () => status('state');
const pixels = async () => Number(await status('pixels'));
async function waitState(s, timeout = 60000) {
  await page.waitForFunction((x) => document.querySelector('#map-status')?.dataset.state === x, s, { timeout });
}
/** Page coordinates of the centre of map pixel (col, row), row 0 at the bottom. */
async function pixelPoint(col, row) {
  await page.locator('#map').scrollIntoViewIfNeeded();
  return page.evaluate(([c, r]) => {
    const el = document.querySelector('#map');
    const d = el.dataset;
    const b = el.getBoundingClientRect();
    const w = Number(d.width) / Number(d.nx);
    const h = Number(d.height) / Number(d.ny);
    return { x: b.x + Number(d.left) + (c + 0.5) * w, y: b.y + Number(d.top) + (Number(d.ny) - r - 0.5) * h };
  }, [col, row]);
}
async function download(id) {
  const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 15000 }), page.click(id)]);
  const file = path.join(tmp, dl.suggestedFilename());
  await dl.saveAs(file);
  return file;
}
const grid = (a, b, n) => Array.from({ length: n }, (_, i) => (n === 1 ? a : a + (b - a) * i / (n - 1)));
const shot = async (name) => {
  await page.locator('#map-section').scrollIntoViewIfNeeded();
  await page.screenshot({ path: path.join(shots, `map-${name}.png`) });
};

/** The CLI's CSV for SMALL (or the native reference writer's), and which one it is. */
function reference() {
  const out = path.join(tmp, 'cli.csv');
  const help = fs.existsSync(cli) ? spawnSync(cli, ['map', '--help'], { encoding: 'utf8' }) : { status: 1 };
  if (help.status === 0) {
    execFileSync(cli, ['map', '--x', SMALL.x, '--x-from', `${SMALL.x0}`, '--x-to', `${SMALL.x1}`, '--nx', `${SMALL.nx}`,
      '--y', SMALL.y, '--y-from', `${SMALL.y0}`, '--y-to', `${SMALL.y1}`, '--ny', `${SMALL.ny}`,
      '--transient', `${SMALL.tr}`, '--periods', `${SMALL.pe}`, '--csv', out], { stdio: ['ignore', 'ignore', 'ignore'] });
    return [fs.readFileSync(out, 'utf8'), 'hcrg map'];
  }
  const spec = [SMALL.x, SMALL.x0, SMALL.x1, SMALL.nx, SMALL.y, SMALL.y0, SMALL.y1, SMALL.ny, SMALL.tr, SMALL.pe, out].join(',');
  execFileSync('cargo', ['test', '--quiet', '--test', 'ui_map', '--', '--ignored', 'write_reference'],
    { cwd: root, env: { ...process.env, HCRG_MAP_REF: spec }, stdio: ['ignore', 'ignore', 'inherit'] });
  return [fs.readFileSync(out, 'utf8'), 'native map::solve + map_csv::write (hcrg map not in this build)'];
}

try {
  // 1. A small map from the link: runs (coarse 3 x 2 first), to done, 72 pixels.
  await page.goto(server.url + smallHash);
  await waitUpdate(page, 0);
  const t0 = Date.now();
  await waitState('done', 60000);
  const tDone = Date.now() - t0;
  check('link map: runs to done with every pixel', (await pixels()) === 72 && Number(await page.getAttribute('#map', 'data-drawn')) === 72,
    `${await pixels()} pixels, ${tDone} ms, page says ${await status('elapsed-ms')} ms`);
  check('link map: the coarse map (3 x 2) came first', Number(await status('coarse')) === 2 && Number(await status('coarse-ms')) <= Number(await status('elapsed-ms')),
    `coarse after ${await status('coarse-ms')} ms`);
  check('link map: the form shows the link', (await page.inputValue('#map-nx')) === '12' && (await page.inputValue('#map-y')) === 'b' && (await page.inputValue('#map-y-to')) === '4');
  check('progress bar at 100 %', Number(await page.getAttribute('#map-progress', 'value')) === 100);
  const hash = await page.evaluate(() => location.hash);
  check('the URL records the map', hash.includes('mnx=12') && hash.includes('mtr=20') && hash.includes('my=b'), hash);
  await page.locator('#map-section').scrollIntoViewIfNeeded();
  await shot('done-motion');

  // 2. CSV export equal to the CLI's.
  const csv = fs.readFileSync(await download('#map-export-csv'), 'utf8');
  const [want, source] = reference();
  const diff = () => {
    const [a, b] = [csv.split('\n'), want.split('\n')];
    const bad = a.map((l, i) => [l, b[i]]).filter(([l, r]) => l !== r);
    const cols = new Set(bad.flatMap(([l, r]) => l.split(',').map((v, i) => (v === (r || '').split(',')[i] ? null : i)).filter((i) => i !== null)));
    return `${bad.length} of ${a.length} lines differ, in columns ${[...cols].join(' ')}; first: ${bad.slice(0, 2).map(([l, r]) => `page ${l} | cli ${r}`).join(' ; ')}`;
  };
  check(`CSV export equals the CLI's byte for byte (${source})`, csv === want, csv === want ? `${csv.length} B` : diff());
  const png = fs.statSync(await download('#map-export-png')).size;
  check('PNG export', png > 5000, `${png} B`);

  // 3. Hover: a pixel's values.
  const xs = grid(SMALL.x0, SMALL.x1, SMALL.nx);
  const ys = grid(SMALL.y0, SMALL.y1, SMALL.ny);
  const p52 = await pixelPoint(5, 2);
  await page.mouse.move(p52.x, p52.y);
  const hover = await page.textContent('#map-hover');
  const row = csv.split('\n').filter((l) => l && !l.startsWith('#')).slice(1)[2 * SMALL.nx + 5].split(',');
  check('hover shows the pixel\'s values', hover.startsWith('Ω = ') && hover.includes(', b = ') && hover.includes(`: ${row[2]},`) && hover.includes(row[5]), `${hover} | csv: ${row.slice(0, 6).join(',')}`);

  // 4. Click: the live panel goes to that point.
  await page.mouse.click(p52.x, p52.y);
  await page.waitForTimeout(300);
  const omega = Number(await page.inputValue('#omega-num'));
  const b = Number(await page.inputValue('#b-num'));
  check('click sets the live panel to the pixel', Math.abs(omega - xs[5]) < 0.01 && Math.abs(b - ys[2]) < 0.05 && /live panel set to/.test(await page.textContent('#map-picked')),
    `Ω ${omega} (${xs[5]}), b ${b} (${ys[2]})`);
  // The click set the live controls: put them back so the map's base is the default.
  await page.click('#defaults');
  await page.waitForTimeout(300);

  // 5. Zoom: a box from pixel (2, 1) to (8, 4) recomputes that range; Back returns.
  const a = await pixelPoint(2, 1);
  const z = await pixelPoint(8, 4);
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  await page.mouse.move((a.x + z.x) / 2, (a.y + z.y) / 2, { steps: 3 });
  await page.mouse.move(z.x, z.y, { steps: 3 });
  await page.mouse.up();
  const zoomFrom = Number(await page.inputValue('#map-x-from'));
  const zoomTo = Number(await page.inputValue('#map-x-to'));
  check('zoom: the form shows the box\'s range', Math.abs(zoomFrom - xs[2]) < 1e-3 && Math.abs(zoomTo - xs[8]) < 1e-3 && Math.abs(Number(await page.inputValue('#map-y-from')) - ys[1]) < 1e-3,
    `x ${zoomFrom}..${zoomTo}`);
  await waitState('done', 60000);
  const zh = new URLSearchParams((await page.evaluate(() => location.hash)).slice(1));
  check('zoom: recomputed at the same resolution, URL updated', (await pixels()) === 72 && Math.abs(Number(zh.get('mx0')) - xs[2]) < 1e-9, zh.toString());
  await shot('zoomed');
  await page.click('#map-back');
  await waitState('done', 60000);
  check('Back returns to the map before the zoom', Number(await page.inputValue('#map-x-from')) === SMALL.x0 && (await page.getAttribute('#map-back', 'disabled')) !== null);

  // 6. URL restore: reload gives the same map (and CSV).
  await page.reload();
  await waitState('done', 60000);
  const csv2 = fs.readFileSync(await download('#map-export-csv'), 'utf8');
  check('reload restores the map from the URL (same CSV as before the reload)', csv2 === csv && (await page.inputValue('#map-x-to')) === '2.5');

  // 6b. A hand-edited hash (hashchange, no reload) with other map keys restarts the map as a
  // fresh load does; a colouring alone in the hash only redraws.
  const before = await page.evaluate(() => location.hash);
  await page.evaluate((h) => { location.hash = h; }, before.replace('mnx=12', 'mnx=10'));
  await page.waitForFunction(() => document.querySelector('#map-status')?.dataset.state === 'running' || Number(document.querySelector('#map')?.dataset.nx) === 10, null, { timeout: 10000 });
  await waitState('done', 60000);
  check('hashchange with other map keys restarts the map (10 x 6)', (await pixels()) === 60 && (await page.inputValue('#map-nx')) === '10' && Number(await page.getAttribute('#map', 'data-nx')) === 10,
    `${await pixels()} pixels, nx field ${await page.inputValue('#map-nx')}`);
  const restarted = await status('elapsed-ms');
  await page.evaluate(() => { location.hash = `${location.hash}&mc=lle`; });
  await page.waitForFunction(() => /λ = 0/.test(document.querySelector('#map-legend')?.textContent || ''), null, { timeout: 10000 });
  check('hashchange of the colouring alone redraws without a new run', (await state()) === 'done' && (await status('elapsed-ms')) === restarted && (await page.inputValue('#map-colour')) === 'lle');
  await page.evaluate((h) => { location.hash = h; }, before);
  await waitState('done', 60000);
  check('hashchange back to the first map gives it again (same CSV)', fs.readFileSync(await download('#map-export-csv'), 'utf8') === csv && (await page.inputValue('#map-colour')) === 'motion');

  // 7. Colourings: LLE (diverging, centred on 0) and impact, with legends in words.
  await page.selectOption('#map-colour', 'lle');
  const lleLegend = await page.textContent('#map-legend');
  check('colour by LLE: legend in words', /λ < 0/.test(lleLegend) && /λ = 0/.test(lleLegend) && (await page.evaluate(() => location.hash)).includes('mc=lle'));
  await shot('lle');
  await page.selectOption('#map-colour', 'impact');
  check('colour by impact: legend', /double-sided/.test(await page.textContent('#map-legend')));
  // Colour by K_v: a sequential map over the shown range, its stops labelled by value; the
  // hover's K_v is the CSV's dynamic_factor (the CLI's, by the parity check above).
  await page.selectOption('#map-colour', 'kv');
  const kvLegend = await page.textContent('#map-legend');
  const header = csv.split('\n').find((l) => l.startsWith('x,y,'));
  const kvCol = header.split(',').indexOf('dynamic_factor');
  const kvs = csv.split('\n').filter((l) => l && !l.startsWith('#') && !l.startsWith('x,')).map((l) => Number(l.split(',')[kvCol]));
  const lo = Math.min(...kvs.filter((v) => v > 0));
  const hi = Math.max(...kvs);
  check('colour by K_v: legend from the smallest to the largest K_v of the map', kvCol === 8 && kvLegend.includes(`K_v = ${lo.toFixed(3)}`) && kvLegend.includes(`K_v = ${hi.toFixed(3)}`) &&
    /diverged/.test(kvLegend) && (await page.evaluate(() => location.hash)).includes('mc=kv'), `${kvLegend.trim().slice(0, 120)} | CSV K_v ${lo}..${hi}`);
  const pHover = await pixelPoint(5, 2);
  await page.mouse.move(pHover.x, pHover.y);
  const kvHover = /K_v (\d+\.\d+)/.exec(await page.textContent('#map-hover'))?.[1];
  check('hover shows the pixel\'s K_v (the CSV\'s dynamic_factor)', kvHover === kvs[2 * SMALL.nx + 5].toFixed(4), `${kvHover} vs ${kvs[2 * SMALL.nx + 5]}`);
  const kvColours = await page.evaluate(() => {
    const c = document.querySelector('#map');
    const d = c.dataset;
    const g = c.getContext('2d');
    const seen = new Set();
    for (let i = 0; i < 12; i++) {
      for (let j = 0; j < 6; j++) {
        const x = Number(d.left) + (i + 0.5) * Number(d.width) / 12;
        const y = Number(d.top) + (j + 0.5) * Number(d.height) / 6;
        const p = g.getImageData(Math.round(x * devicePixelRatio), Math.round(y * devicePixelRatio), 1, 1).data;
        seen.add(`${p[0]},${p[1]},${p[2]}`);
      }
    }
    return seen.size;
  });
  check('colour by K_v: the pixels take several colours of the scale', kvColours >= 4, `${kvColours} colours`);
  await shot('kv');
  await page.selectOption('#map-colour', 'motion');
  const legend = await page.textContent('#map-legend');
  check('colour by motion: legend names every class', ['period-1', 'period-2', 'period ≥ 3', 'quasi-periodic', 'chaotic', 'diverged'].every((w) => legend.includes(w)), legend);

  // 8. Bad input: the message beside the field, the last good map kept.
  await page.fill('#map-nx', '0');
  await page.click('#map-run');
  check('nx = 0: error beside the field, last good map kept', (await state()) === 'error' && /--nx/.test(await page.textContent('#map-msg')) &&
    (await page.getAttribute('#map-nx', 'aria-invalid')) === 'true' && Number(await page.getAttribute('#map', 'data-drawn')) === 72,
    (await page.textContent('#map-msg')).trim());
  await page.fill('#map-nx', '12');
  await page.selectOption('#map-y', 'omega');
  await page.fill('#map-y-from', '0.5');
  await page.fill('#map-y-to', '2');
  await page.click('#map-run');
  check('same parameter on both axes: error at #map-y', (await state()) === 'error' && (await page.getAttribute('#map-y', 'aria-invalid')) === 'true', (await page.textContent('#map-msg')).trim());
  await page.selectOption('#map-y', 'b');
  await page.fill('#map-y-from', '0.5');
  await page.fill('#map-y-to', '4');

  // 9. Cancel: a larger map at the default window; Cancel stops the workers within 200 ms.
  await page.fill('#map-nx', '60');
  await page.fill('#map-ny', '30');
  await page.evaluate(() => { location.hash = ''; });
  // The coarse 15 x 8 image is dispatched first and on screen within 2 s of Run.
  const coarseSeen = page.evaluate(() => new Promise((resolve) => {
    const st = document.querySelector('#map-status');
    const c = document.querySelector('#map');
    const ob = new MutationObserver(() => {
      if (st.dataset.coarseMs) { ob.disconnect(); resolve({ ms: Number(st.dataset.coarseMs), full: Number(st.dataset.pixels), drawn: Number(c.dataset.drawn) }); }
    });
    ob.observe(st, { attributes: true });
  }));
  await page.click('#map-run');
  const cs = await coarseSeen;
  check('coarse image first, on screen within 2 s of Run (60 x 30 at 300 + 100 periods)', cs.ms <= 2000 && cs.full === 0 && cs.drawn === 60 * 30,
    `coarse complete after ${cs.ms.toFixed(0)} ms, ${cs.full} full pixels then, ${cs.drawn} pixels drawn (blocks)`);
  await page.waitForFunction(() => Number(document.querySelector('#map-status')?.dataset.pixels || 0) >= 1, null, { timeout: 60000 });
  const tc = await page.evaluate(async () => {
    const st = document.querySelector('#map-status');
    const t = performance.now();
    document.querySelector('#map-cancel').click();
    while (st.dataset.state !== 'cancelled' && performance.now() - t < 5000) await new Promise((r) => requestAnimationFrame(r));
    return { ms: performance.now() - t, state: st.dataset.state };
  });
  const frozen = await pixels();
  const coarseFrozen = Number(await status('coarse'));
  await page.waitForTimeout(1500);
  check('Cancel stops within 200 ms and nothing arrives after it', tc.state === 'cancelled' && tc.ms < 200 && (await pixels()) === frozen && Number(await status('coarse')) === coarseFrozen,
    `${tc.ms.toFixed(1)} ms, ${frozen} pixels`);
  await shot('cancelled');

  // 10. Preset Ω × b (200 x 100 at the default window): coarse image time, then cancel.
  await page.click('[data-preset="map-omega-b"]');
  const tp = Date.now();
  await page.waitForFunction(() => document.querySelector('#map-status')?.dataset.state === 'running', null, { timeout: 5000 });
  let coarseMs = null;
  try {
    await page.waitForFunction(() => document.querySelector('#map-status')?.dataset.coarseMs, null, { timeout: 120000 });
    coarseMs = Number(await status('coarse-ms'));
  } catch { /* measured below */ }
  await page.waitForTimeout(3000);
  const px = await pixels();
  const secs = (Date.now() - tp) / 1000;
  check('preset Ω × b runs (coarse 50 x 25 first)', coarseMs !== null && (await page.inputValue('#map-nx')) === '200',
    `coarse image complete after ${coarseMs} ms; ${px} full pixels after ${secs.toFixed(1)} s (≈ ${(px / secs).toFixed(0)} px/s overall)`);
  await shot('preset-omega-b');
  await page.click('#map-cancel');
  for (const id of ['map-omega-fe', 'map-omega-zeta', 'map-omega-bearing']) {
    await page.click(`[data-preset="${id}"]`);
    const ok = (await state()) === 'running';
    await page.click('#map-cancel');
    check(`preset ${id} runs`, ok && (await state()) === 'cancelled');
  }

  // 11. A hysteresis map from a link: both ways over the Fig. 4 jump region, coloured by
  // coexistence, with the curves drawn over it.
  const hyst = '#mx=omega&mx0=0.88&mx1=1.02&mnx=6&my=zeta&my0=0.04&my1=0.08&mny=3&md=both&mc=coexistence&mcv=1';
  await page.goto(server.url + hyst);
  await waitUpdate(page, 0);
  await waitState('done', 120000);
  check('both ways: every pixel solved up and down', (await pixels()) === 36 && Number(await page.getAttribute('#map', 'data-drawn')) === 18);
  check('both ways: the form shows both ways, coexistence, curves on', (await page.inputValue('#map-dir')) === 'both' &&
    (await page.inputValue('#map-colour')) === 'coexistence' && (await page.isChecked('#map-curves')));
  check('both ways: the legend names coexistence', (await page.textContent('#map-legend')).includes('two attractors (up ≠ down)'));
  if (fs.existsSync(cli)) {
    const out = path.join(tmp, 'both.csv');
    execFileSync(cli, ['map', '--x', 'omega', '--x-from', '0.88', '--x-to', '1.02', '--nx', '6', '--y', 'zeta', '--y-from', '0.04',
      '--y-to', '0.08', '--ny', '3', '--direction', 'both', '--csv', out], { stdio: ['ignore', 'ignore', 'ignore'] });
    const bothCsv = fs.readFileSync(await download('#map-export-csv'), 'utf8');
    check('both ways: CSV export equals hcrg map --direction both byte for byte', bothCsv === fs.readFileSync(out, 'utf8'));
  }
  await page.waitForFunction(() => /^curves: \d+ curves/.test(document.querySelector('#map-curves-status')?.textContent || ''), null, { timeout: 120000 });
  check('curves: drawn over the map, labelled in the legend', Number(await page.getAttribute('#map', 'data-curves')) >= 1 &&
    (await page.textContent('#map-legend')).includes('fold curve'), await page.textContent('#map-curves-status'));
  const hh = await page.evaluate(() => location.hash);
  check('curves: the URL records both ways, coexistence and the curves', ['md=both', 'mc=coexistence', 'mcv=1'].every((k) => hh.includes(k)), hh);
  await shot('hysteresis');
  await page.uncheck('#map-curves');
  await page.waitForTimeout(300);
  check('curves off: none drawn, mcv gone from the URL', Number(await page.getAttribute('#map', 'data-curves')) === 0 &&
    !(await page.evaluate(() => location.hash)).includes('mcv'));

  check('zero console errors', errors.length === 0, errors.join(' | '));
} catch (e) {
  check('no exception in the test', false, e.stack || String(e));
  await page.screenshot({ path: path.join(shots, 'map-99-failure.png'), fullPage: true }).catch(() => {});
} finally {
  await browser.close();
  await server.close();
  fs.rmSync(tmp, { recursive: true, force: true });
}
finish();
