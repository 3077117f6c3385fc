// End-to-end test of the design study: the panel opens with the pair's Campbell diagram (its
// CSV = `hcrg campbell` over the same speeds, byte for byte); a bad range box is a message
// beside it and nothing runs; an addendum study at the live operating point lists its
// impossible values with reasons and its CSV equals `hcrg design` for the same study, byte
// for byte; a range with no working pair is refused beside `from`; a click on a value puts
// it in the geometry form and applies that geometry; the link brings the study back.
// Saves screenshots/study-1440.png, screenshots/study-390.png and docs/study-page.png.
// Usage: node study.mjs [dist-dir] [hcrg-cli]   (scripts/e2e.sh builds both first)
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { waitUpdate, pageTest, testPaths, drawnFraction } from './lib.mjs';

const { root, dist, cli, shots } = testPaths();
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'hcrg-study-'));
const t = await pageTest(dist);
const { page, check } = t;

const state = () => page.getAttribute('#study-status', 'data-state');
async function waitState(s, timeout = 60000) {
  await page.waitForFunction((x) => document.querySelector('#study-status')?.dataset.state === x, s, { timeout });
}
async function runStudy(field, from, to, points) {
  await page.selectOption('#study-field', field);
  await page.fill('#study-from', String(from));
  await page.fill('#study-to', String(to));
  await page.fill('#study-points', String(points));
  await page.click('#study-run');
}
async function download(selector) {
  const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 15000 }), page.click(selector)]);
  const file = path.join(tmp, dl.suggestedFilename());
  await dl.saveAs(file);
  return fs.readFileSync(file, 'utf8');
}
const dataRows = (text) => text.split('\n').filter((l) => l && !l.startsWith('#'));

await t.run(async () => {
  await page.setViewportSize({ width: 1440, height: 1000 });
  await page.goto(t.server.url);
  await waitUpdate(page, 0, 30000);
  await page.click('#study-panel > summary');
  check('idle before any study', (await state()) === 'idle');

  // The Campbell diagram of the pair, over Ω's range in rpm.
  await page.waitForFunction(() => Number(document.querySelector('#campbell-crossings')?.dataset.count) > 0, null, { timeout: 30000 });
  const crossings = await page.$$eval('#campbell-crossings li', (ls) => ls.map((l) => Number(l.dataset.rpm)));
  check('the Campbell diagram lists resonance speeds', crossings.length > 3 && crossings.every((r, i) => i === 0 || r >= crossings[i - 1]), `${crossings.length} crossings`);
  check('the Campbell diagram has ink', (await drawnFraction(page, '#campbell')) > 0.01);
  const camp = await download('#campbell-csv');
  const speeds = dataRows(camp).slice(1).map((l) => l.split(',')[0]);
  const cliCamp = execFileSync(cli, ['campbell', '--rpm-from', speeds[0], '--rpm-to', speeds[speeds.length - 1], '--points', String(speeds.length)]).toString();
  check('page Campbell CSV = hcrg campbell, byte for byte', camp === cliCamp, `${camp.length} vs ${cliCamp.length} bytes`);

  // A bad box: a message beside it, nothing runs.
  await runStudy('addendum', 1, 1.35, 1);
  const msg = (await page.textContent('#study-msg')).trim();
  check('bad points → message beside the box, nothing runs', /^points: must be a whole number in/.test(msg)
    && (await page.getAttribute('#study-points', 'aria-invalid')) === 'true' && (await state()) === 'idle', msg);

  // An addendum study past the rack's limit: some values impossible, listed with reasons.
  await runStudy('addendum', 1, 1.6, 7);
  await waitState('done', 60000);
  const values = Number(await page.getAttribute('#study-status', 'data-values'));
  const invalid = await page.$$eval('#study-invalid li', (ls) => ls.map((l) => l.textContent));
  check('the study is drawn with its impossible values listed', values === 7 && invalid.length > 0 && invalid.length < 7
    && invalid.every((s) => /rack-tip-radius|addendum|tip|undercut|interference/.test(s)), `${values} values; ${invalid.join(' | ')}`);
  check('the study chart has ink', (await drawnFraction(page, '#study')) > 0.01);
  const csv = await download('#study-csv');
  const rpm = /# rpm = (.*)/.exec(csv)[1];
  const cliCsv = execFileSync(cli, ['design', '--vary', 'addendum', '--from', '1', '--to', '1.6', '--points', '7', '--rpm', rpm]).toString();
  check('page study CSV = hcrg design, byte for byte', csv === cliCsv, `${csv.length} vs ${cliCsv.length} bytes at ${rpm} rpm`);
  check('the same values impossible as the CLI says', (cliCsv.match(/# invalid/g) || []).length === invalid.length);
  const hash = await page.evaluate(() => location.hash);
  check('the link holds the study', /ds=addendum&dsf=1&dst=1.6&dsn=7/.test(hash), hash);

  // A click on a valid value applies that geometry.
  await page.locator('#study').scrollIntoViewIfNeeded();
  const pick = await page.evaluate(() => {
    const c = document.querySelector('#study');
    const d = c.dataset;
    const r = c.getBoundingClientRect();
    const v = 1.2;
    return { x: r.x + Number(d.left) + (v - Number(d.x0)) / (Number(d.x1) - Number(d.x0)) * Number(d.width), y: r.y + Number(d.top) + Number(d.height) / 2 };
  });
  await page.mouse.click(pick.x, pick.y);
  await page.waitForFunction(() => document.querySelector('#tvms-readout')?.dataset.source === 'geometry', null, { timeout: 30000 });
  check('a picked value goes into the geometry form and is applied', (await page.inputValue('#geo-ha')) === '1.2'
    && (await page.getAttribute('#tvms-readout', 'data-source')) === 'geometry');

  await page.locator('#study-panel').screenshot({ path: path.join(shots, 'study-1440.png') });
  await page.locator('#study-panel').screenshot({ path: path.join(root, 'docs', 'study-page.png') });

  // No working pair anywhere in the range: refused beside `from`, the last study stays.
  await runStudy('addendum', 2.1, 2.5, 3);
  await page.waitForFunction(() => /no value/.test(document.querySelector('#study-msg')?.textContent || ''), null, { timeout: 60000 });
  check('a wholly impossible range is refused beside from', (await page.getAttribute('#study-from', 'aria-invalid')) === 'true'
    && Number(await page.getAttribute('#study-status', 'data-values')) === 7, (await page.textContent('#study-msg')).trim());

  // Cancel stops a long study.
  await runStudy('face-width-mm', 10, 40, 150);
  await waitState('running', 10000);
  await page.click('#study-cancel');
  await waitState('cancelled', 5000);
  check('Cancel stops a study', (await state()) === 'cancelled');

  // The link brings the study back in a fresh page (a new document, not a hash change).
  await page.goto('about:blank');
  await page.goto(`${t.server.url}#ds=shift1&dsf=-0.2&dst=0.3&dsn=6`);
  await waitUpdate(page, 0, 30000);
  await page.waitForFunction(() => Number(document.querySelector('#study-status')?.dataset.values) > 0, null, { timeout: 60000 });
  const linked = {
    values: Number(await page.getAttribute('#study-status', 'data-values')),
    field: await page.inputValue('#study-field'),
    status: (await page.textContent('#study-status')).trim(),
  };
  check('a link runs its study', linked.values === 6 && linked.field === 'shift1', JSON.stringify(linked));

  await page.setViewportSize({ width: 390, height: 844 });
  await page.click('#study-panel > summary').catch(() => {});
  await page.evaluate(() => document.querySelector('#study-panel').setAttribute('open', ''));
  await page.waitForTimeout(800);
  await page.locator('#study-panel').screenshot({ path: path.join(shots, 'study-390.png') });
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  check('the panel fits a phone', overflow <= 1, `${overflow} px wider than the screen`);
});
