// End-to-end test of the mesh-stiffness panel: Table 2 / gear geometry, the TVMS chart and
// read-out, each field checked as typed (message beside it in the label's words, whole, Apply
// disabled, cleared when fixed), a small gear with the derived hub bore, the ISO 6336 K_v
// curve of the applied pair (design-check screenshots into docs/), the URL hash, and back to
// Table 2. Prints "e2e: N passed, M failed".
// Usage: node stiffness.mjs [dist-dir] [hcrg-cli]
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { waitUpdate, setSlider, waitOmega, inkFraction, tally, openPage, runSweep, testPaths } from './lib.mjs';

const { dist, shots, here } = testPaths();
// Optional CLI for the bit-for-bit check (argv[3], else target/{release,debug}/hcrg if built).
const cli = [process.argv[3], path.join(here, '..', '..', 'target', 'release', 'hcrg'), path.join(here, '..', '..', 'target', 'debug', 'hcrg')]
  .find((p) => p && fs.existsSync(p));
const docs = path.join(here, '..', '..', 'docs');

const { check, finish } = tally();

const { server, browser, page, errors } = await openPage(dist);
const readout = () => page.textContent('#tvms-readout');
const eps = async () => Number(await page.getAttribute('#tvms-readout', 'data-contact-ratio'));
const waitSource = (s) => page.waitForFunction((x) => document.querySelector('#tvms-readout')?.dataset.source === x && !document.querySelector('#tvms-readout').hasAttribute('aria-busy'), s, { timeout: 90000 });

try {
  await page.goto(server.url);
  await waitUpdate(page, 0);
  await waitOmega(page, 1.0);
  check('panel collapsed by default', !(await page.getAttribute('#stiffness-panel', 'open') !== null));
  await page.click('#stiffness-panel > summary');
  await page.waitForTimeout(200);
  check('Table 2 chosen by default', await page.isChecked('#stiff-table2'));
  check('Table 2 curve drawn when the panel opens', (await inkFraction(page, '#tvms')) > 0.02);
  check('Table 2 read-out', /Table 2/.test(await readout()), await readout());
  check('default geometry in the inputs', (await page.inputValue('#geo-z1')) === '29' && (await page.inputValue('#geo-module')) === '3');

  // Geometry: Table 1's pair.
  await page.check('#stiff-geometry');
  await page.click('#geo-apply');
  await waitSource('geometry');
  const e = await eps();
  check('geometry: contact ratio ε in [2.08, 2.12]', e >= 2.08 && e <= 2.12, `${e} “${await readout()}”`);
  check('geometry: read-out shows ε and k0', /ε = 2\.1/.test(await readout()) && /k₀ =/.test(await readout()), await readout());
  const ink = await inkFraction(page, '#tvms');
  check('geometry: TVMS canvas has ink', ink > 0.02, ink.toFixed(4));
  const hash = await page.evaluate(() => location.hash);
  check('geometry in the URL hash', /stiff=geometry&gz1=29&gz2=31&gm=3/.test(hash), hash);
  await page.locator('#stiffness-panel').screenshot({ path: path.join(shots, '20-stiffness-panel.png') });

  await setSlider(page, '#omega', 0.5);
  const text = await waitOmega(page, 0.5);
  check('geometry: Ω = 0.5 still period-1', /^period-1\b/.test(text), text);

  // Each field is checked as typed: message beside it in the label's words, whole; Apply off.
  const before = await readout();
  const msgOf = (id) => page.evaluate((i) => (document.getElementById(`${i}-msg`).textContent || '').trim(), id);
  const applyOff = () => page.isDisabled('#geo-apply');
  /** The message element shows its whole text: not cut off, no ellipsis. */
  const whole = (id) => page.evaluate((i) => {
    const m = document.getElementById(`${i}-msg`);
    const cs = getComputedStyle(m);
    return m.scrollWidth <= m.clientWidth + 1 && m.scrollHeight <= m.clientHeight + 1 && cs.textOverflow !== 'ellipsis';
  }, id);
  await page.fill('#geo-z1', '6');
  const msg = await msgOf('geo-z1');
  check('z1 = 6: message beside z1 as typed, in the label words', msg.startsWith('z₁ pinion teeth: 6 teeth are undercut by the rack'), msg);
  check('z1 = 6: no internal names, no ellipsis', !/teeth\[|z1|_m\b|…/.test(msg), msg);
  check('z1 = 6: the whole message is visible', await whole('geo-z1'), msg);
  check('z1 = 6: Apply disabled', await applyOff());
  check('z1 = 6: other fields unmarked', (await msgOf('geo-module')) === '' && (await msgOf('geo-nu')) === '');
  await page.locator('#stiffness-panel').screenshot({ path: path.join(shots, '21-stiffness-bad-z1.png') });
  await page.fill('#geo-z1', '29');
  check('z1 fixed: message cleared, Apply enabled', (await msgOf('geo-z1')) === '' && !(await applyOff()) && (await page.getAttribute('#geo-z1', 'aria-invalid')) === null, await msgOf('geo-z1'));
  check('z1: read-out unchanged', (await readout()) === before);
  const geoKeys = (h) => h.replace(/^#/, '').split('&').filter((kv) => /^(stiff|g[a-z0-9]+)=/.test(kv)).join('&');
  const now = await page.evaluate(() => location.hash);
  check('hash keeps the applied geometry', geoKeys(now) === geoKeys(hash) && geoKeys(hash).includes('gz1=29'), `${geoKeys(now)} vs ${geoKeys(hash)}`);
  for (const [id, bad, want] of [
    ['geo-z1', 'abc', 'z₁ pinion teeth: “abc” is not a number'],
    ['geo-nu', '0.7', "ν Poisson's ratio: 0.7 is outside [0, 0.5]"],
    ['geo-e', '0', "E Young's modulus: 0 GPa is outside [0.1, 10000] GPa"],
    ['geo-bore1', '40', "pinion hub bore radius: 40 mm must be less than the pinion's root radius, 38.55 mm"],
    ['geo-center', '80', 'a′ centre distance: 80 mm is below the zero-backlash centre distance 89.6961 mm of these teeth and shifts'],
  ]) {
    const old = await page.inputValue(`#${id}`);
    await page.fill(`#${id}`, bad);
    const m = await msgOf(id);
    check(`${id} = ${bad}: “${want}” beside it, whole`, m === want && (await whole(id)) && (await applyOff()), m);
    await page.fill(`#${id}`, old);
    check(`${id} fixed: cleared`, (await msgOf(id)) === '' && !(await applyOff()), await msgOf(id));
  }

  // A small gear (root radius 17.5 mm < Table 1's 25 mm bore): the derived bore is used.
  for (const [id, v] of [['geo-z1', '20'], ['geo-z2', '40'], ['geo-module', '2'], ['geo-ha', '1'], ['geo-x1', '0'], ['geo-width', '20']]) {
    await page.fill(`#${id}`, v);
  }
  const ph = await page.getAttribute('#geo-bore1', 'placeholder');
  check('small gear: derived bore as placeholder (17.5 / 1.542 = 11.35 mm)', ph === '11.35' && (await page.inputValue('#geo-bore1')) === '', ph);
  check('small gear: no message, Apply enabled', !(await applyOff()) && (await page.evaluate(() => [...document.querySelectorAll('.geo-field .msg')].every((m) => m.textContent.trim() === ''))));
  await page.click('#geo-apply');
  await page.waitForFunction(() => { const e = Number(document.querySelector('#tvms-readout')?.dataset.contactRatio); return e > 1.5 && e < 1.8 && !document.querySelector('#tvms-readout').hasAttribute('aria-busy'); }, null, { timeout: 30000 });
  const small = await readout();
  check('small gear applied: ε ≈ 1.64, 1–2 pairs', /ε = 1\.6/.test(small) && /pairs in contact 1–2/.test(small), small);
  check('small gear applied: no Sainsot h_f warning', !/h_f/.test(small), small);
  const k0 = Number(await page.getAttribute('#tvms-readout', 'data-k0'));
  check('small gear: k0 ≈ 3.88e8 N/m (as the native test)', Math.abs(k0 / 3.8804e8 - 1) < 1e-3, String(k0));
  if (cli) {
    // The CLI's `--stiffness geometry` flags give the same pair: k0 bit for bit.
    const v = JSON.parse(execFileSync(cli, ['tvms', '--json', '--teeth1', '20', '--teeth2', '40', '--module-mm', '2', '--addendum', '1', '--shift1', '0', '--face-width-mm', '20'], { encoding: 'utf8' }));
    check('small gear: page k0 = `hcrg tvms` k0 bit for bit', v.k0 === k0, `${v.k0} vs ${k0}`);
  }
  await page.locator('#stiffness-panel').screenshot({ path: path.join(shots, '22-stiffness-small-gear.png') });
  await page.locator('#stiffness-panel').screenshot({ path: path.join(docs, 'design-check-geometry.png') });
  const smallHash = await page.evaluate(() => location.hash);
  check('small gear in the hash, derived bore left out', /gz1=20&gz2=40&gm=2/.test(smallHash) && !/gri1|gcd/.test(smallHash), smallHash);

  // The ISO 6336 K_v curve follows the applied pair; design check on the rpm axis.
  const kvAttr = (name) => page.getAttribute('#sweep-kv', `data-${name}`);
  const sweepOmega = () => runSweep(page, { param: 'omega', from: 0.5, to: 1.5, points: 24, idle: 60000, timeout: 180000 });
  await sweepOmega();
  const isoSmall = [await kvAttr('iso-teeth'), Number(await kvAttr('iso-kv-max'))];
  check('ISO curve of the applied pair (20/40)', isoSmall[0] === '20/40' && isoSmall[1] > 1, JSON.stringify(isoSmall));
  await page.selectOption('#sweep-kv-x', 'rpm');
  await page.waitForFunction(() => document.getElementById('sweep-kv').dataset.axis === 'rpm', null, { timeout: 5000 });
  await setSlider(page, '#omega', 1.0);
  await waitOmega(page, 1.0);
  await page.locator('#sweep-kv-figure').scrollIntoViewIfNeeded();
  await page.locator('#sweep-kv-figure').screenshot({ path: path.join(docs, 'design-check-kv.png') });
  await page.locator('#readout').screenshot({ path: path.join(docs, 'design-check-readout.png') });
  const kvText = (await page.textContent('#design-kv')).trim();
  check('design row shows K_v for the small gear', Number(kvText) >= 1, kvText);
  // Back to Table 2: the ISO curve is Table 1's again.
  await page.check('#stiff-table2');
  await waitSource('table2').catch(async (e) => {
    const state = await page.evaluate(() => ({ source: document.querySelector('#tvms-readout').dataset.source, busy: document.querySelector('#tvms-readout').hasAttribute('aria-busy'), msg: document.querySelector('#geo-apply-msg').textContent, table2: document.querySelector('#stiff-table2').checked }));
    throw new Error(`Table 2 not applied: ${JSON.stringify(state)} (${e.message})`);
  });
  await sweepOmega();
  const isoT1 = [await kvAttr('iso-teeth'), Number(await kvAttr('iso-kv-max'))];
  check('ISO curve changes with the applied pair (Table 1: 29/31)', isoT1[0] === '29/31' && isoT1[1] !== isoSmall[1], `${JSON.stringify(isoT1)} vs ${JSON.stringify(isoSmall)}`);
  // A fresh load with the first hash (a hash-only navigation would be a hashchange), then a
  // reload: the geometry comes back.
  await page.goto('about:blank');
  await page.goto(server.url + hash);
  await page.reload();
  await waitUpdate(page, 0);
  await waitSource('geometry');
  check('reload: geometry restored', (await page.isChecked('#stiff-geometry')) && (await page.inputValue('#geo-z1')) === '29', await readout());
  const e2 = await eps();
  check('reload: ε restored', e2 >= 2.08 && e2 <= 2.12, String(e2));

  // Back to Table 2.
  await page.click('#stiffness-panel > summary');
  await page.check('#stiff-table2');
  await waitSource('table2');
  check('Table 2 again: read-out', /Table 2/.test(await readout()), await readout());
  await page.waitForFunction(() => !location.hash.includes('stiff='), null, { timeout: 5000 });
  check('Table 2 again: stiffness keys leave the hash', true);
  await setSlider(page, '#omega', 1.6);
  const t2 = await waitOmega(page, 1.6);
  check('Table 2 again: the live panel answers', t2.length > 0, t2);

  // A hostile stiffness hash: notice, defaults.
  await page.goto(server.url + '#stiff=geometry&gz1=%3Cimg%20src=x%3E&gm=1e999');
  await waitUpdate(page, 0);
  await waitSource('geometry');
  check('hostile stiffness hash: notice', /not valid/.test(await page.textContent('#banner')), await page.textContent('#banner'));
  check('hostile stiffness hash: defaults used', (await page.inputValue('#geo-z1')) === '29' && (await page.inputValue('#geo-module')) === '3');
  check('zero console errors', errors.length === 0, errors.join(' | '));
} catch (err) {
  check('no exception in the test', false, err.stack || String(err));
  await page.screenshot({ path: path.join(shots, '29-stiffness-failure.png') }).catch(() => {});
} finally {
  await browser.close();
  await server.close();
}
finish();
