// The console in a real browser (Debian's chromium, headless, driven by puppeteer-core): a
// person's input path end to end. Usage: node browser_test.mjs URL SCREENSHOT_DIR
import puppeteer from 'puppeteer-core';
import { writeFileSync } from 'node:fs';

const [url, shots, mode] = process.argv.slice(2);
let failures = 0;
const check = (ok, what, detail = '') => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}${detail ? `: ${detail}` : ''}`);
  if (!ok) failures++;
};
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--window-size=1000,640'],
});
if (mode === 'replay') {
  // A trial file replayed: the probabilities drawn over it, the trial's goal on top at its end.
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1000, height: 640 });
    const errors = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(url, { waitUntil: 'load' });
    await page.waitForFunction(() => window.ig && window.ig.state && window.ig.state.replay, { timeout: 20000 });
    let best = null;
    const end = Date.now() + 15000;
    while (Date.now() < end) {
      const s = await page.evaluate(() => window.ig.state);
      if (s.t > 0.9 * s.replay_duration) { best = s; break; }
      await sleep(50);
    }
    check(best !== null, 'the replay plays to its end');
    if (best) {
      const sum = best.p.reduce((a, b) => a + b, 0);
      check(Math.abs(sum - 1) < 1e-3, 'replay: the probabilities sum to 1', sum.toFixed(6));
      check(best.p[best.prompted] === Math.max(...best.p), "replay: the trial's goal is the most probable near its end",
            `goal ${best.prompted}, ${best.p.map((p) => p.toFixed(2))}`);
    }
    check(errors.length === 0, 'replay: no page error', errors.join(' | '));
    await page.screenshot({ path: `${shots}/console-replay.png` });
  } finally {
    await browser.close();
  }
  console.log(failures ? `${failures} check(s) failed` : 'all checks passed');
  process.exit(failures ? 1 : 0);
}
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1000, height: 640 });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.ig && window.ig.state && window.ig.id >= 0 && window.ig.id === window.ig.controller,
                             { timeout: 20000 });
  await sleep(500);
  check(errors.length === 0, 'the page loads with no console error', errors.join(' | '));
  await page.screenshot({ path: `${shots}/console-start.png` });

  const state = () => page.evaluate(() => window.ig.state);
  // Clutch on, pointer over the prompted object, then lower the target toward it.
  await page.mouse.move(640, 400);
  await page.keyboard.down('Space');
  await page.waitForFunction(() => window.ig.state.clutch && window.ig.state.prompted >= 0, { timeout: 5000 });
  let s = await state();
  const k = s.prompted;
  const obj = s.objects[k];
  const p0 = s.p[k];
  const h = await page.evaluate(() => window.ig.input.height);
  const [sx, sy] = await page.evaluate((o, hh) => window.ig.project(o[0], o[1], hh), obj, h);
  await page.mouse.move(sx, sy, { steps: 10 });
  const target0 = await page.evaluate(() => window.ig.input.target.slice());
  const d0 = Math.hypot(s.ee[0] - target0[0], s.ee[1] - target0[1], s.ee[2] - target0[2]);
  check(Math.hypot(target0[0] - obj[0], target0[1] - obj[1]) < 0.03, 'the pointer puts the target over the prompted object',
        `target ${target0.map((x) => x.toFixed(3))}, object ${obj.map((x) => x.toFixed(3))}`);
  // With guidance on, mid-reach: the arrow points toward the predicted goal.
  let arrowOk = null;
  for (let i = 0; i < 40 && arrowOk === null; i++) {
    await sleep(50);
    const a = await page.evaluate(() => ({ dir: window.ig.arrowDir, s: window.ig.state }));
    if (a.dir && a.s.goal >= 0 && a.s.force_n > 0.2) {
      const g = a.s.objects[a.s.goal];
      const to = [g[0] - a.s.ee[0], g[1] - a.s.ee[1], g[2] - a.s.ee[2]];
      const cos = (a.dir[0] * to[0] + a.dir[1] * to[1] + a.dir[2] * to[2]) / (Math.hypot(...a.dir) * Math.hypot(...to));
      arrowOk = cos;
    }
  }
  check(arrowOk !== null && arrowOk > 0.5, 'with guidance on, the force arrow points toward the predicted goal', `cos ${arrowOk}`);
  await page.screenshot({ path: `${shots}/console-reach.png` });
  await sleep(1500);
  s = await state();
  const target = await page.evaluate(() => window.ig.input.target.slice());
  const d1 = Math.hypot(s.ee[0] - target[0], s.ee[1] - target[1], s.ee[2] - target[2]);
  check(d1 < 0.5 * d0, 'with the clutch held, the arm moves toward the input', `EE-target ${d0.toFixed(3)} -> ${d1.toFixed(3)} m`);
  const sum = s.p.reduce((a, b) => a + b, 0);
  check(Math.abs(sum - 1) < 1e-3, 'the probabilities shown sum to 1', sum.toFixed(6));
  check(s.p[k] > p0 && s.p[k] === Math.max(...s.p), "the prompted object's probability rises to the top",
        `${p0.toFixed(3)} -> ${s.p[k].toFixed(3)} (${s.p.map((p) => p.toFixed(2))})`);
  // Down to the object (Q/E: height), for the contact.
  await page.keyboard.down('KeyE');
  await sleep(900);
  await page.keyboard.up('KeyE');
  await sleep(1200);
  s = await state();
  check(s.contact_time > 0, 'the prompted object is reached; time to contact shown', `${s.contact_time.toFixed(2)} s`);
  // Guidance off: no arrow; on again: back.
  // (Within 2 s: the latency is measured below, on its own; a loaded machine may take a while.)
  const arrowGone = () => page.waitForFunction(() => window.ig.arrowDir === null, { timeout: 2000 }).then(() => true, () => false);
  await page.click('#guidance');
  check(await arrowGone(), 'guidance off: the arrow vanishes');
  await page.click('#guidance');
  await page.keyboard.up('Space');
  check(await arrowGone(), 'clutch released: the arrow vanishes');
  const frozen = (await state()).ee;
  await page.mouse.move(200, 200, { steps: 5 });
  await sleep(400);
  const after = (await state()).ee;
  check(Math.hypot(after[0] - frozen[0], after[1] - frozen[1], after[2] - frozen[2]) < 0.005, 'clutch released: the robot holds still');
  await page.waitForFunction(() => window.ig.recorded.length > 0, { timeout: 5000 }).catch(() => {});
  const recorded = await page.evaluate(() => window.ig.recorded);
  const timeouts = (await state()).input_timeouts;
  check(recorded.length === 1 && !recorded[0].startsWith('error'), 'the clutch press was recorded as one trial file',
        `${recorded.join(', ')} (clutch released for want of input: ${timeouts} times)`);
  writeFileSync(`${shots}/console-recorded.txt`, recorded.join('\n') + '\n');

  // Speed: round trip input -> state, state rate, the loop's own timing.
  const speed = await page.evaluate(() => {
    const r = window.ig.rtts.slice().sort((a, b) => a - b);
    const t = window.ig.stateTimes;
    return { n: r.length, median: r[r.length >> 1], p99: r[Math.floor(r.length * 0.99)],
             rate: (t.length - 1) / ((t[t.length - 1] - t[0]) / 1000), loop: window.ig.state.loop };
  });
  console.log(`round trip input -> state: median ${speed.median.toFixed(2)} ms, p99 ${speed.p99.toFixed(2)} ms (${speed.n} inputs); ` +
              `state ${speed.rate.toFixed(1)} Hz; loop ${speed.loop.rate_hz.toFixed(0)} Hz, late <= ${speed.loop.late_max_us.toFixed(0)} us, ` +
              `${speed.loop.overruns} overruns`);
  // Timing is asserted in the release build; a sanitizer build reports it (INTENTGUIDE_TIMING=report).
  const timing = process.env.INTENTGUIDE_TIMING === 'report' ? (ok, what, d) => console.log(`info ${what}: ${ok ? 'yes' : 'no'} ${d || ''}`) : check;
  // The median is asserted; the tail is reported: on a shared VM its p99 ranged 8-233 ms with
  // the same code (CPU steal, the software renderer on the same two cores).
  timing(speed.n > 50 && speed.median < 20, 'input-to-state round trip median under 20 ms', `${speed.median.toFixed(2)} ms`);
  console.log(`info input-to-state round trip p99: ${speed.p99.toFixed(2)} ms (reported, not asserted)`);
  timing(speed.rate >= 55, 'state pushed at about 60 Hz', `${speed.rate.toFixed(1)} Hz`);
  timing(speed.loop.rate_hz > 950, 'the loop keeps 1 kHz with a client connected', `${speed.loop.rate_hz.toFixed(0)} Hz`);

  // A hostile message: an error reply, and the loop goes on.
  const before = await page.evaluate(() => window.ig.states);
  await page.evaluate(() => {
    window.ig.send({ type: 'input', seq: 1, target: [1e9, 0, 0], clutch: true });
    window.ig.send({ type: 'launch_missiles' });
  });
  await sleep(500);
  const errs = await page.evaluate(() => window.ig.errors.slice());
  check(errs.some((e) => e.includes("'target'")) && errs.some((e) => e.includes('unknown message type')),
        'malformed and unknown messages get an error reply', errs.join(' | '));
  check((await page.evaluate(() => window.ig.states)) > before + 15, 'the state keeps coming after them');

  // A second client watches; control passes when the first leaves.
  const watcher = await browser.newPage();
  await watcher.goto(url, { waitUntil: 'load' });
  await watcher.waitForFunction(() => window.ig && window.ig.id >= 0 && window.ig.state, { timeout: 20000 });
  const w = await watcher.evaluate(() => ({ id: window.ig.id, controller: window.ig.controller }));
  check(w.controller !== w.id, 'a second client watches', JSON.stringify(w));
  await watcher.evaluate(() => window.ig.send({ type: 'input', seq: 5, target: [0.5, 0, 0.2], clutch: true }));
  await sleep(300);
  check((await watcher.evaluate(() => window.ig.errors)).some((e) => e.includes('watching')), "the watcher's input is refused");
  await page.close();
  await sleep(500);
  await watcher.evaluate(() => window.ig.send({ type: 'control', action: 'request' }));
  await watcher.waitForFunction(() => window.ig.controller === window.ig.id, { timeout: 3000 }).catch(() => {});
  check(await watcher.evaluate(() => window.ig.controller === window.ig.id), 'control is released on disconnect and taken on request');
  await watcher.screenshot({ path: `${shots}/console-watcher.png` });
} finally {
  await browser.close();
}
console.log(failures ? `${failures} check(s) failed` : 'all checks passed');
process.exit(failures ? 1 : 0);
