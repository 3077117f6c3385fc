// End-to-end test of the operating point's rpm row under Ω (issue 11 item 5): a pinion speed
// typed in #op-rpm sets Ω through the Ω control (the Ω of `hcrg classify --rpm 13337 --json`,
// bit for bit), on Enter or after the typing pause; moving Ω writes the rpm back; the load
// read-out beside it (#op-load) says the paper's 200 kW and T₁ = P / ω₁; a bad speed (−5,
// or beyond Ω's range) shows a message beside the box and keeps the last result.
// Prints "e2e: N passed, M failed".
// Usage: node oppoint.mjs [dist-dir] [hcrg-cli]
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { tally, openPage, waitUpdate, updates, setSlider, waitOmega, testPaths } from './lib.mjs';

const { dist, cli, shots } = testPaths();
const { check, crashed, finish } = tally();
const { server, page, errors, close } = await openPage(dist);
await page.setViewportSize({ width: 1440, height: 1000 });
const text = async (sel) => (await page.textContent(sel)).trim();
const value = (sel) => page.inputValue(sel);
const omegaShown = async () => Number(await page.getAttribute('#motion', 'data-omega'));
const num = (s) => Number(s.replace(/[\u2009\u202f ]/g, '').replace(/[^0-9.\-]/g, ''));

async function typeRpm(t, enter = true) {
  await page.fill('#op-rpm', '');
  await page.type('#op-rpm', t);
  if (enter) await page.press('#op-rpm', 'Enter');
}

try {
  const cliOut = JSON.parse(execFileSync(cli, ['classify', '--rpm', '13337', '--json',
    '--transient', '20', '--periods', '8'], { encoding: 'utf8' }));
  const cliOmega = cliOut.omega;
  check('the CLI prints the Ω of 13 337 rpm', Number.isFinite(cliOmega) && Math.abs(cliOmega - 1) < 1e-3, `${cliOmega}`);

  await page.goto(server.url);
  await waitUpdate(page, 0, 30000);
  check('the row sits under Ω', await page.evaluate(() => {
    const o = document.querySelector('#omega-row');
    return o && o.nextElementSibling && o.nextElementSibling.id === 'op-row';
  }));
  const rpm0 = Number(await value('#op-rpm'));
  const rpmPerOmega = 13337 / cliOmega;
  check('at Ω = 1 the rpm box reads n₁ of Ω = 1', Math.abs(rpm0 - rpmPerOmega) < 0.01, `${rpm0} vs ${rpmPerOmega}`);
  const load0 = await text('#op-load');
  check('the load read-out says the paper\'s 200 kW', load0.startsWith('P = 200 kW'), load0);

  // Move Ω: the rpm box follows.
  await setSlider(page, '#omega', 1.5);
  await waitOmega(page, 1.5);
  await page.waitForFunction(() => document.querySelector('#op-rpm').value !== '' );
  const rpm15 = Number(await value('#op-rpm'));
  check('moving Ω writes the rpm back (1.5 n₁(1))', Math.abs(rpm15 - 1.5 * rpmPerOmega) < 0.01, `${rpm15}`);
  const load15 = await text('#op-load');
  const w1 = (rpm) => rpm * 2 * Math.PI / 60;
  const t15 = num(load15.split('T₁ =')[1] || '');
  check('T₁ = P / ω₁ at the new speed', Math.abs(t15 - 200e3 / w1(1.5 * rpmPerOmega)) <= 0.5, `${load15} vs ${200e3 / w1(1.5 * rpmPerOmega)}`);

  // Type 13 337 rpm, Enter: Ω is the CLI's Ω of --rpm 13337.
  await typeRpm('13337');
  await waitOmega(page, cliOmega);
  const om = await omegaShown();
  check('13 337 rpm sets Ω as `hcrg classify --rpm 13337` does', om === cliOmega, `${om} vs ${cliOmega}`);
  check('the Ω number box shows the new Ω', Math.abs(Number(await value('#omega-num')) - cliOmega) < 1e-8, await value('#omega-num'));
  check('the read-out speed is 13 337 rpm', num((await text('#speed')).split('rpm')[0]) === 13337, await text('#speed'));
  const force = num(await text('#force'));
  check('the read-out\'s mean mesh force is the CLI\'s', Math.abs(force - Math.round(cliOut.mean_mesh_force_n)) <= 1, `${force} vs ${cliOut.mean_mesh_force_n}`);
  const t1 = num((await text('#op-load')).split('T₁ =')[1] || '');
  check('T₁ = P / ω₁ at 13 337 rpm', Math.abs(t1 - 200e3 / w1(13337)) <= 0.5, `${t1}`);
  check('the link keeps Ω (no rpm key)', !page.url().includes('rpm='), page.url());

  // A bad speed: message beside the box, Ω and the result stay.
  const n = await updates(page);
  await typeRpm('-5');
  await page.waitForTimeout(300);
  const msg = await text('#op-rpm-msg');
  check('−5 rpm gives a message beside the box', msg.includes('> 0 rpm'), msg);
  check('the box is marked invalid', (await page.getAttribute('#op-rpm', 'aria-invalid')) === 'true');
  check('Ω and the result stay', (await omegaShown()) === cliOmega && (await updates(page)) === n, `${await omegaShown()}`);
  await page.screenshot({ path: path.join(shots, 'oppoint-bad.png'), fullPage: false });

  await typeRpm('99999999');
  await page.waitForTimeout(300);
  const msg2 = await text('#op-rpm-msg');
  check('beyond Ω\'s range: Ω\'s own limit in the message', msg2.includes('Ω') && msg2.includes('outside'), msg2);
  check('Ω still stays', (await omegaShown()) === cliOmega);

  // Typed without Enter: applied after the pause, and the message clears.
  await typeRpm('10000', false);
  await waitOmega(page, 10000 / rpmPerOmega, 20000).catch(() => {});
  const om2 = await omegaShown();
  check('typed without Enter: applied after the pause', Math.abs(om2 - 10000 / rpmPerOmega) < 1e-9, `${om2}`);
  check('the message clears once the value is good', (await text('#op-rpm-msg')) === '');
  check('no console errors', errors.length === 0, errors.join(' | '));
} catch (e) {
  crashed(e);
}
await close();
finish();
