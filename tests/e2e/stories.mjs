// Guided tours (stories): every story opened from the header and stepped through by
// keyboard (→ / PageDown, ← / PageUp in the panel), each step checked for the controls or
// sweep it sets and the pointer on the element it talks about (outline, callout, and the
// marker at the data coordinate on the bifurcation diagram), never covered by the panel;
// predict → reveal (the reveal runs the experiment: quasi-periodic at Ω = 1.06); the jump
// story's claim tried on the page (→ on the Ω slider from 0.88 jumps between 1.00 and 1.01);
// a link to step 3 opens at step 3 and a reload keeps it; an out-of-range step is clamped
// with a notice; Escape closes; axe-core with a story open; screenshots at 1440×900,
// 1280×720 (projector) and 390×844 with a story open.
// Usage: node stories.mjs [dist-dir]
import path from 'node:path';
import { waitUpdate, waitOmega, tally, openPage, testPaths } from './lib.mjs';

const { here, dist, shots } = testPaths();
const { check, finish } = tally();
const { server, browser, page, errors } = await openPage(dist);
const shot = (name) => page.screenshot({ path: path.join(shots, `${name}.png`) });

// What each step sets (the test's own reading of the stories; the Rust table is the page's).
const sweepOmega = (from, to, dir) => ({ param: 'omega', from, to, dir });
const STEPS = {
  jump: [
    { omega: 0.88, hold: true },
    { omega: 0.88, hold: true },
    { omega: 1.02, hold: true },
    { omega: 0.95, sweep: sweepOmega(0.85, 1.05, 'both') },
    { omega: 0.95, sweep: sweepOmega(0.85, 1.05, 'both') },
    { omega: 0.95, branch: true },
  ],
  hopf: [
    { omega: 1.04 },
    { omega: 1.1 },
    { omega: 1, preset: 'fig5', sweep: sweepOmega(1, 1.3, 'up') },
    { omega: 1, preset: 'fig5', sweep: sweepOmega(1, 1.3, 'up') },
  ],
  doubling: [
    { omega: 1.4 },
    { omega: 1.68 },
    { omega: 1.6, sweep: sweepOmega(1.28, 2.4, 'both') },
    { omega: 1.6, sweep: sweepOmega(1.28, 2.4, 'both') },
    { omega: 1.6, sweep: sweepOmega(1.28, 2.4, 'both') },
  ],
  backlash: [
    { omega: 1.283, b: 4, preset: 'fig7b', sweep: { param: 'b', from: 0, to: 1.5, dir: 'up' } },
    { omega: 1.283, b: 0.3 },
    { omega: 1.283, b: 0.6 },
    { omega: 1.283, b: 0.87 },
    { omega: 1.283, b: 4 },
  ],
  bearing: [
    { omega: 1.283, bearing: 1, preset: 'fig19c', sweep: { param: 'bearing', from: 0, to: 3, dir: 'up' } },
    { omega: 1.283, bearing: 1 },
    { omega: 1.283, bearing: 1 },
    { omega: 1.08, bearing: 1, preset: 'fig19b', sweep: { param: 'bearing', from: 0, to: 3, dir: 'up' } },
  ],
  basin: [
    { omega: 0.905, hold: true },
    { omega: 0.905, hold: true },
    { omega: 0.906, hold: true },
    { omega: 0.906, hold: true },
  ],
};

const panelState = () => page.evaluate(() => {
  const p = document.querySelector('#story-panel');
  const t = document.querySelector('[data-story-target]');
  return {
    open: !p.hidden,
    story: p.dataset.story,
    step: Number(p.dataset.step),
    target: p.dataset.target,
    outlined: t ? t.id : null,
    outlinedCount: document.querySelectorAll('[data-story-target]').length,
    text: document.querySelector('#story-text').textContent,
    predict: !document.querySelector('#story-predict').hidden,
    hash: location.hash,
  };
});

/** Rectangles (viewport px) of the panel, the pointed element and the parameter panel, and
 * whether the pointed element is at least partly on screen. */
const geometry = () => page.evaluate(() => {
  const r = (e) => { const b = e.getBoundingClientRect(); return { l: b.left, t: b.top, r: b.right, b: b.bottom }; };
  const t = document.querySelector('[data-story-target]');
  return {
    panel: r(document.querySelector('#story-panel')),
    target: t ? r(t) : null,
    controls: r(document.querySelector('.layout > .panel')),
    vw: document.documentElement.clientWidth,
    vh: window.innerHeight,
  };
});
const overlap = (a, b) => Math.max(0, Math.min(a.r, b.r) - Math.max(a.l, b.l)) * Math.max(0, Math.min(a.b, b.b) - Math.max(a.t, b.t));
const onScreen = (a, g) => a.b > 0 && a.t < g.vh && a.r > 0 && a.l < g.vw;

/** The marker on the diagram: shown, at its x, at the pixel the diagram's axis puts x (it
 * follows the diagram within a follow tick, 400 ms, as the diagram is redrawn). */
async function markerPlaced() {
  await page.waitForFunction(() => !document.querySelector('#story-marker').hidden, null, { timeout: 30000 }).catch(() => {});
  const place = () => page.evaluate(() => {
    const m = document.querySelector('#story-marker');
    const c = document.querySelector('#bifurcation');
    const d = (k) => Number(c.dataset[k]);
    const x = Number(m.dataset.x);
    const want = d('left') + (x - d('x0')) / (d('x1') - d('x0')) * d('width');
    const got = m.getBoundingClientRect().left - c.getBoundingClientRect().left;
    return { shown: !m.hidden, x, x0: d('x0'), x1: d('x1'), want, got, label: document.querySelector('#story-marker-label').textContent };
  });
  let m = await place();
  for (let k = 0; k < 10 && Math.abs(m.got - m.want) >= 3; k++) {
    await page.waitForTimeout(250);
    m = await place();
  }
  return m;
}

async function checkStep(id, n) {
  const want = STEPS[id][n - 1];
  const s = await panelState();
  const where = `${id} step ${n}`;
  check(`${where}: the panel shows it, and the link says so`, s.open && s.story === id && s.step === n && s.hash.includes(`story=${id}&step=${n}`), `${s.story}/${s.step} ${s.hash}`);
  check(`${where}: the pointed element is outlined (one, #${s.target})`, s.outlined === s.target && s.outlinedCount === 1 && !!s.target, `${s.outlined} vs ${s.target}`);
  // The controls it set: the sliders' number boxes and the solve on screen.
  const num = async (sel) => Number(await page.inputValue(sel));
  await waitOmega(page, want.omega, 30000).catch(() => {});
  const omega = Number(await page.getAttribute('#motion', 'data-omega'));
  const set = [['Ω', await num('#omega-num'), want.omega], ['b', await num('#b-num'), want.b ?? 4], ['b̄', await num('#bearing1-num'), want.bearing ?? 1]];
  check(`${where}: controls set (${set.map(([k, , w]) => `${k} = ${w}`).join(', ')}) and solved`, set.every(([, g, w]) => Math.abs(g - w) < 1e-9) && Math.abs(omega - want.omega) < 1e-9, JSON.stringify(set) + ` solved Ω ${omega}`);
  if (want.hold !== undefined) check(`${where}: hold axes ${want.hold ? 'on' : 'off'}`, (await page.isChecked('#hold')) === want.hold);
  if (want.branch) {
    await page.waitForFunction(() => document.querySelector('#branch-status')?.dataset.state === 'done', null, { timeout: 60000 }).catch(() => {});
    const b = await page.evaluate(() => ({ state: document.querySelector('#branch-status').dataset.state, unstable: Number(document.querySelector('#branch').dataset.unstable), folds: document.querySelectorAll('#branch-events li[data-kind="fold"]').length }));
    check(`${where}: the orbits are continued, unstable middle and two folds`, b.state === 'done' && b.unstable > 0 && b.folds === 2, JSON.stringify(b));
  }
  if (want.sweep) {
    const f = await page.evaluate(() => ({
      param: document.querySelector('#sweep-param').value, from: Number(document.querySelector('#sweep-from').value),
      to: Number(document.querySelector('#sweep-to').value), dir: document.querySelector('#sweep-dir').value,
      state: document.querySelector('#sweep-status').dataset.state,
      preset: document.querySelector('[data-preset][aria-pressed="true"]')?.dataset.preset || null,
    }));
    const w = want.sweep;
    check(`${where}: the sweep ${w.param} ${w.from}…${w.to} ${w.dir} runs${want.preset ? ` (preset ${want.preset})` : ''}`, f.param === w.param && f.from === w.from && f.to === w.to && f.dir === w.dir && ['running', 'done'].includes(f.state) && f.preset === (want.preset || null), JSON.stringify(f));
    if (s.target === 'bifurcation') {
      const m = await markerPlaced();
      check(`${where}: marker on the diagram at ${m.x} (“${m.label}”), where the axis puts it`, m.shown && m.x > m.x0 && m.x < m.x1 && Math.abs(m.got - m.want) < 3, JSON.stringify(m));
    }
  }
  const g = await geometry();
  check(`${where}: the panel covers neither the pointed element nor the parameters, and the element is in view`, g.target && overlap(g.panel, g.target) === 0 && overlap(g.panel, g.controls) === 0 && onScreen(g.target, g), JSON.stringify(g));
  // The words at the pointer: the marker's label on the diagram, the callout elsewhere.
  const callout = await page.evaluate(() => {
    const c = document.querySelector('#story-callout');
    const m = document.querySelector('#story-marker');
    return m.hidden ? { shown: !c.hidden && c.offsetWidth > 0, text: c.textContent } : { shown: c.hidden, text: document.querySelector('#story-marker-label').textContent };
  });
  check(`${where}: the pointer says “${callout.text}”`, callout.shown && callout.text.length > 0);
}

try {
  await page.setViewportSize({ width: 1440, height: 900 });
  await page.goto(`${server.url}#omega=1`);
  await waitUpdate(page, 0);

  // ---- The entry point: the header's Stories button opens the list, by keyboard.
  await page.focus('#stories');
  await page.keyboard.press('Enter');
  await page.waitForSelector('#story-panel:not([hidden])');
  const menu = await page.evaluate(() => ({
    n: document.querySelectorAll('#story-list [data-story]').length,
    expanded: document.querySelector('#stories').getAttribute('aria-expanded'),
    focusIn: !!document.activeElement.closest('#story-panel'),
  }));
  check('Stories (header) opens the list of stories, ≥ 5, focus in the panel', menu.n >= 5 && menu.expanded === 'true' && menu.focusIn, JSON.stringify(menu));
  await shot('stories-0-menu-1440x900');

  // ---- Every story, every step, by keyboard.
  const ids = await page.$$eval('#story-list [data-story]', (bs) => bs.map((b) => b.dataset.story));
  check('the list names the stories', JSON.stringify(ids) === JSON.stringify(Object.keys(STEPS)), ids.join(','));
  for (const id of ids) {
    await page.click('#stories'); // from a story: back to the list
    if (!(await page.isVisible('#story-menu'))) await page.click('#stories');
    await page.focus(`#story-list [data-story="${id}"]`);
    await page.keyboard.press('Enter');
    await page.waitForFunction((s) => document.querySelector('#story-panel').dataset.story === s, id);
    const steps = STEPS[id].length;
    for (let n = 1; n <= steps; n++) {
      await checkStep(id, n);
      if (n === 1 && id === 'jump') await shot('stories-1-jump-step1-1440x900');
      if (id === 'doubling' && n === 3) await shot('stories-2-doubling-diagram-1440x900');
      if (n < steps) {
        await page.focus('#story-panel');
        await page.keyboard.press(n % 2 ? 'ArrowRight' : 'PageDown');
        await page.waitForFunction((k) => Number(document.querySelector('#story-panel').dataset.step) === k, n + 1);
      }
    }
    // Past the last step: nothing; ← and PageUp go back.
    await page.keyboard.press('ArrowRight');
    await page.waitForTimeout(100);
    const end = await panelState();
    await page.keyboard.press('ArrowLeft');
    await page.waitForFunction((k) => Number(document.querySelector('#story-panel').dataset.step) === k, steps - 1);
    await page.keyboard.press('PageUp');
    await page.waitForFunction((k) => Number(document.querySelector('#story-panel').dataset.step) === k, steps - 2);
    check(`${id}: → stops at the last step, ← and PageUp go back`, end.step === steps, `${end.step}`);
  }

  // ---- Predict → reveal: Fig. 5 step 1 asks what Ω = 1.06 shows; Reveal answers and runs it.
  await page.goto('about:blank');
  await page.goto(`${server.url}#story=hopf&step=1`);
  await waitUpdate(page, 0);
  await waitOmega(page, 1.04, 30000);
  const before = await page.evaluate(() => ({ answer: document.querySelector('#story-answer').hidden, reveal: !document.querySelector('#story-reveal').hidden, q: document.querySelector('#story-question').textContent }));
  check('a question to predict, the answer hidden, a Reveal button', before.answer && before.reveal && before.q.endsWith('?'), JSON.stringify(before));
  await page.click('#story-reveal');
  const motion = await waitOmega(page, 1.06, 30000);
  const after = await page.evaluate(() => ({ answer: document.querySelector('#story-answer').textContent, shown: !document.querySelector('#story-answer').hidden, reveal: !document.querySelector('#story-reveal').hidden, revealed: document.querySelector('#story-panel').dataset.revealed }));
  check('Reveal shows the answer and hides the button', after.shown && after.answer.length > 40 && !after.reveal && after.revealed === 'true', JSON.stringify(after));
  check('… and runs the experiment: Ω = 1.06 is quasi-periodic, as the answer says', /quasi-periodic/.test(motion) && /quasi-periodic/.test(after.answer), motion);
  await page.focus('#story-panel');
  await page.keyboard.press('ArrowRight');
  await page.waitForFunction(() => document.querySelector('#story-panel').dataset.step === '2');
  check('the next step asks again (answer hidden)', await page.evaluate(() => document.querySelector('#story-answer').hidden && !document.querySelector('#story-reveal').hidden));

  // ---- The jump story's claim on the page: → on the Ω slider from 0.88 jumps at 1.00 → 1.01.
  await page.goto('about:blank');
  await page.goto(`${server.url}#story=jump&step=2`);
  await waitUpdate(page, 0);
  await waitOmega(page, 0.88, 30000);
  await page.focus('#omega');
  let jumpAt = null;
  for (let k = 1; k <= 14; k++) {
    await page.keyboard.press('ArrowRight');
    const w = Math.round((0.88 + 0.01 * k) * 100) / 100;
    await waitOmega(page, w, 30000);
    if (jumpAt === null && Number(await page.getAttribute('#jump', 'data-jumps')) > 0) jumpAt = w;
  }
  const jumpLine = await page.textContent('#jump');
  check('jump story: raising Ω with → from 0.88, the read-out names one jump, at Ω = 1.01', jumpAt === 1.01 && /jump at Ω = 1\.01/.test(jumpLine), `${jumpAt} · ${jumpLine}`);
  check('… the story panel stayed open at step 2 (arrow keys on the slider are the slider’s)', (await panelState()).step === 2);
  await shot('stories-3-jump-after-the-jump-1440x900');

  // ---- A link to step 3 opens at step 3; a reload keeps it.
  await page.goto('about:blank');
  await page.goto(`${server.url}#story=backlash&step=3`);
  await waitUpdate(page, 0);
  let s = await panelState();
  check('a link to step 3 opens the story at step 3', s.open && s.story === 'backlash' && s.step === 3, JSON.stringify(s));
  await checkStep('backlash', 3);
  await page.reload();
  await waitUpdate(page, 0);
  s = await panelState();
  check('a reload keeps story and step', s.open && s.story === 'backlash' && s.step === 3 && s.hash.includes('story=backlash&step=3'), s.hash);

  // ---- A step beyond the story: clamped to its last, with a notice.
  await page.goto('about:blank');
  await page.goto(`${server.url}#story=jump&step=99`);
  await waitUpdate(page, 0);
  s = await panelState();
  const banner = await page.textContent('#banner');
  check('step=99: the last step, a notice says so, the link is corrected', s.step === 6 && /has 6 steps/.test(banner) && s.hash.includes('story=jump&step=6'), `${s.step} · ${banner} · ${s.hash}`);

  // ---- Escape closes (the pointer and the link's story go, focus back to the button).
  await page.click('#banner-close').catch(() => {});
  await page.focus('#story-next');
  await page.keyboard.press('Escape');
  await page.waitForFunction(() => document.querySelector('#story-panel').hidden);
  s = await panelState();
  const esc = await page.evaluate(() => ({ focus: document.activeElement.id, marker: document.querySelector('#story-marker').hidden, callout: document.querySelector('#story-callout').hidden, cls: document.documentElement.classList.contains('story-open') }));
  check('Escape closes the story: no pointer, no story in the link, focus on Stories', !s.open && s.outlinedCount === 0 && !s.hash.includes('story=') && esc.focus === 'stories' && esc.marker && esc.callout && !esc.cls, JSON.stringify({ ...esc, hash: s.hash }));

  // ---- axe-core with a story open (standard and projector), and the three screenshots.
  const axe = async () => {
    await page.addScriptTag({ path: path.join(here, 'node_modules', 'axe-core', 'axe.min.js') });
    return page.evaluate(async () => {
      const r = await window.axe.run(document, { resultTypes: ['violations'] });
      return { list: r.violations.map((v) => ({ id: v.id, impact: v.impact, targets: v.nodes.map((n) => n.target.join(' ')).slice(0, 4) })), passes: r.passes.length };
    });
  };
  const views = [
    ['1440x900', 1440, 900, 'story=doubling&step=1'],
    ['projector-1280x720', 1280, 720, 'view=projector&story=jump&step=1'],
    ['390x844', 390, 844, 'story=hopf&step=1'],
  ];
  for (const [name, w, h, hash] of views) {
    await page.setViewportSize({ width: w, height: h });
    await page.goto('about:blank');
    await page.goto(`${server.url}#${hash}`);
    await waitUpdate(page, 0);
    await page.waitForTimeout(600);
    const g = await geometry();
    const over = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
    check(`${name}: the story panel covers neither the pointed element nor the parameters; no sideways scroll`, g.target && overlap(g.panel, g.target) === 0 && overlap(g.panel, g.controls) === 0 && onScreen(g.target, g) && over <= 0, JSON.stringify({ ...g, over }));
    // Beside the panel the live charts keep a readable width; on the wide screen all four
    // stay on the first screen.
    if (w > 900) {
      const charts = await page.evaluate(() => [...document.querySelectorAll('.charts canvas')].map((c) => { const b = c.getBoundingClientRect(); return { w: Math.round(b.width), h: Math.round(b.height), bottom: Math.round(b.bottom) }; }));
      const firstScreen = w >= 1400 ? charts.every((c) => c.bottom <= h + 1) : true;
      check(`${name}: the four live charts keep ≥ 200 px of width beside the panel${w >= 1400 ? ', all on the first screen' : ''}`, charts.length === 4 && charts.every((c) => c.w >= 200 && c.h >= 80) && firstScreen, JSON.stringify(charts));
    }
    await shot(`stories-4-open-${name}`);
    const v = await axe();
    const bad = v.list.filter((x) => x.impact === 'serious' || x.impact === 'critical');
    check(`${name}: axe finds no serious / critical violation with a story open`, bad.length === 0 && v.passes > 20, JSON.stringify(bad));
    // Folded to a strip: the page gets its width back, the pointer and the keys stay.
    const width = () => page.evaluate(() => ({ panel: document.querySelector('#story-panel').getBoundingClientRect(), readout: document.querySelector('#readout').getBoundingClientRect().width }));
    const open = await width();
    await page.click('#story-min');
    await page.waitForFunction(() => document.documentElement.classList.contains('story-min'));
    await page.waitForTimeout(300);
    const folded = await width();
    const gf = await geometry();
    const small = w > 900 ? folded.panel.width <= 80 : folded.panel.height <= 90;
    check(`${name}: folded, the panel is a strip and the read-out widens; the pointer stays uncovered`, small && folded.readout >= open.readout && gf.target && overlap(gf.panel, gf.target) === 0 && overlap(gf.panel, gf.controls) === 0 && (await page.getAttribute('#story-min', 'aria-pressed')) === 'true', JSON.stringify({ open: [open.panel.width, open.panel.height, open.readout], folded: [folded.panel.width, folded.panel.height, folded.readout] }));
    await shot(`stories-5-folded-${name}`);
    await page.focus('#story-panel');
    await page.keyboard.press('PageDown');
    await page.waitForFunction(() => document.querySelector('#story-panel').dataset.step === '2');
    check(`${name}: folded, PageDown still steps (2/…)`, (await page.textContent('#story-mini')).startsWith('2/') && (await page.evaluate(() => document.documentElement.classList.contains('story-min'))));
    const vf = await axe();
    const badf = vf.list.filter((x) => x.impact === 'serious' || x.impact === 'critical');
    check(`${name}: axe, folded: no serious / critical violation`, badf.length === 0, JSON.stringify(badf));
    await page.click('#story-min');
    check(`${name}: unfolded again`, !(await page.evaluate(() => document.documentElement.classList.contains('story-min'))) && (await page.isVisible('#story-text')));
  }

  check('no console errors', errors.length === 0, errors.slice(0, 3).join(' | '));
} catch (e) {
  check('stories e2e ran to the end', false, String(e.stack || e));
} finally {
  await browser.close();
  await server.close();
}
finish();
