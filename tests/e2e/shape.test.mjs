// End-to-end tests of the Shape view (the track's deflection shape, animated) in headless
// Chromium: its numbers are the CLI's, its physics is that of the other views at the same
// frequency, and the animation draws, moves, pauses, honours reduced motion and embeds.
// Run: scripts/dist.sh && node --test tests/e2e/
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { cli, download, pageSession } from './harness.mjs';

const session = pageSession();
const open = (...args) => session.open(...args);

/// The page's last shape, as plain arrays.
const shapeOf = (page) => page.evaluate(() => {
  const s = window.trackvib.last.results[0];
  return Object.fromEntries(Object.entries(s).map(([k, v]) => [k, typeof v === 'number' ? v : Array.from(v)]));
});

/// A hash of the canvas's pixels (what is drawn now).
const pixels = (page) => page.evaluate(() => {
  const c = document.querySelector('.shape-canvas');
  const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let h = 0;
  const distinct = new Set();
  for (let i = 0; i < d.length; i += 4) {
    h = (h * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) % 1e9;
    if (i % 400 === 0) distinct.add(d[i] * 65536 + d[i + 1] * 256 + d[i + 2]);
  }
  return { h, colours: distinct.size };
});

/// The CLI's `shape` CSV: the rail rows and the sleeper rows.
function cliShape(...args) {
  const { rows } = cli('shape', ...args);
  const cut = rows.findIndex((r) => r.some(Number.isNaN));
  return { rail: rows.slice(0, cut), sleepers: rows.slice(cut + 1).filter((r) => !r.some(Number.isNaN)) };
}

const near = (a, b, scale) => Math.abs(a - b) <= 1e-12 * scale;

test('the shape the page draws is the CLI\'s, its sleepers are the Support view\'s, and at pinned-pinned the rail barely moves above the sleepers', async () => {
  const { page, errors } = await open('#view=shape');
  const s = await shapeOf(page);
  const ref = cliShape('--freq', '1072', '--source', '0.3');
  assert.equal(s.x.length, ref.rail.length);
  const scale = Math.max(...s.wRe.map((r, i) => Math.hypot(r, s.wIm[i])));
  ref.rail.forEach(([x, re, im], i) => {
    assert.ok(Math.abs(x - s.x[i]) < 1e-12, `x ${x}`);
    assert.ok(near(s.wRe[i], re, scale) && near(s.wIm[i], im, scale), `rail at x = ${x}: page ${s.wRe[i]}, ${s.wIm[i]}; CLI ${re}, ${im}`);
  });
  ref.sleepers.forEach(([x, ...cols], n) => {
    const page_ = [s.railRe[n], s.railIm[n], s.sleeperRe[n], s.sleeperIm[n], s.ballastRe[n], s.ballastIm[n]];
    cols.forEach((v, k) => assert.ok(near(page_[k], v, scale), `sleeper at ${x}, column ${k}: page ${page_[k]}, CLI ${v}`));
  });
  // The sleeper block at x = 0 moves as the Support view's semi-sleeper for the same force
  // (the support's own solve: the rail's response at the sleeper through the support's
  // dynamic stiffness, not the shape's sampling).
  const support = await page.evaluate(() => {
    const r = window.trackvib.last.ctx.tv.supportReceptance({ model: { preset: 'mazilu2010' }, fmin: 1072, fmax: 1072, df: 1, source: 0.3 });
    return [r.re[2][0], r.im[2][0], r.re[4][0], r.im[4][0]];
  });
  const n0 = s.sleeperX.indexOf(0);
  const z = Math.hypot(support[0], support[1]);
  assert.ok(Math.hypot(s.sleeperRe[n0] - support[0], s.sleeperIm[n0] - support[1]) <= 1e-10 * z, 'the semi-sleeper = Support view');
  assert.ok(Math.hypot(s.ballastRe[n0] - support[2], s.ballastIm[n0] - support[3]) <= 1e-10 * Math.hypot(support[2], support[3]), 'the ballast = Support view');
  // Pinned-pinned, load at mid-span: the rail above the sleepers is a fifth of the load point's.
  const i0 = s.x.findIndex((x) => Math.abs(x - 0.3) < 1e-9);
  const load = Math.hypot(s.wRe[i0], s.wIm[i0]);
  const above = Math.max(...s.railRe.map((r, n) => Math.hypot(r, s.railIm[n])));
  console.log(`  pinned-pinned (1072 Hz), load at mid-span: rail above the sleepers ${(100 * above / load).toFixed(1)} % of the load point's`);
  assert.ok(above < 0.25 * load, `${above} vs ${load}`);
  // The text alternative says it with the same numbers.
  assert.match(await page.getAttribute('.shape-canvas', 'aria-label'), new RegExp(`${(100 * above / load).toFixed(1)} % of the load point's`));
  assert.deepEqual(errors, []);
});

test('the static shape (f = 0) is the deflection bowl: its load point is the static point receptance, nothing moves', async () => {
  const { page, errors } = await open('#view=shape&shf=0');
  const s = await shapeOf(page);
  const h0 = await page.evaluate(() => {
    const r = window.trackvib.last.ctx.tv.receptance({ model: { preset: 'mazilu2010' }, fmin: 0, fmax: 0, df: 1, at: [0.3] });
    return [r.re[0][0], r.im[0][0]];
  });
  const i0 = s.x.findIndex((x) => Math.abs(x - 0.3) < 1e-9);
  assert.ok(Math.abs(s.wRe[i0] - h0[0]) <= 1e-12 * h0[0] && s.wIm.every((v) => v === 0), `${s.wRe[i0]} vs ${h0[0]}`);
  // A bowl: the load point deflects most, the rail rises to either side.
  assert.ok(s.wRe.every((w) => w <= s.wRe[i0]));
  assert.equal(await page.isDisabled('.play'), true);
  const a = await pixels(page);
  await page.waitForTimeout(300);
  assert.deepEqual(await pixels(page), a, 'a static load: the picture stands still');
  assert.deepEqual(errors, []);
});

test('the animation draws, moves, pauses, steps by 30°; exports PNG, CSV and a WebM video', async () => {
  const { page, errors } = await open('#view=shape');
  const a = await pixels(page);
  assert.ok(a.colours > 5, `the canvas is drawn (${a.colours} colours)`);
  await page.waitForTimeout(150);
  assert.notDeepEqual(await pixels(page), a, 'it moves');
  assert.equal(await page.evaluate(() => window.trackvib.plots[0].playing()), true);
  await page.click('.play');
  const still = await pixels(page);
  await page.waitForTimeout(200);
  assert.deepEqual(await pixels(page), still, 'paused');
  const phase = await page.evaluate(() => window.trackvib.plots[0].phase());
  await page.click('.step');
  const stepped = await page.evaluate(() => window.trackvib.plots[0].phase());
  assert.ok(Math.abs(((stepped - phase + 2 * Math.PI) % (2 * Math.PI)) - Math.PI / 6) < 1e-9);
  await page.focus('.play');
  await page.keyboard.press('Space');
  assert.equal(await page.evaluate(() => window.trackvib.plots[0].playing()), true);
  const png = await download(page, '#plot-shape .png');
  assert.equal((await readFile(png.path)).subarray(1, 4).toString(), 'PNG');
  const csv = await readFile((await download(page, '#plot-shape .csv')).path, 'utf8');
  assert.match(csv, /^x_m,part,re_m_per_n,im_m_per_n\n/);
  assert.equal(csv.trim().split('\n').length, 1 + 201 + 3 * 10);
  await page.selectOption('.speed', '1');
  const video = await download(page, '#plot-shape .video');
  const bytes = await readFile(video.path);
  assert.equal(video.name, 'trackvib-shape.webm');
  assert.equal(bytes.readUInt32BE(0), 0x1a45dfa3, 'a WebM (EBML) file');
  console.log(`  WebM of two cycles: ${(bytes.length / 1024).toFixed(0)} kB`);
  assert.deepEqual(errors, []);
});

test('the slider: the shape follows while dragged (the module\'s shape at each step), snaps to the notable frequencies, and the link keeps the frequency', async () => {
  const { page, errors } = await open('#view=shape');
  const snaps = await page.$$eval('.snaps button', (b) => b.map((x) => x.textContent));
  assert.ok(snaps.includes('static') && snaps.some((t) => /^resonance \d+ Hz$/.test(t)) && snaps.some((t) => /^pinned-pinned \d+ Hz$/.test(t)), snaps.join(', '));
  const box = await page.locator('.freq-slider').boundingBox();
  const y = box.y + box.height / 2;
  await page.mouse.move(box.x + box.width * 0.5, y);
  await page.mouse.down();
  const seen = [];
  for (const u of [0.4, 0.3, 0.2]) {
    await page.mouse.move(box.x + box.width * u, y);
    seen.push(await page.evaluate(() => [Number(document.getElementById('shf').value), window.trackvib.last.results[0].f, window.trackvib.liveMs]));
  }
  for (const [typed, drawn] of seen) assert.equal(drawn, typed, 'the picture is the frequency shown');
  console.log(`  live shape while dragging: ${seen.map((x) => `${x[0]} Hz in ${x[2].toFixed(1)} ms`).join(', ')}`);
  // Dragged to within 1 % of the range of the track resonance: it snaps there.
  const res = await page.evaluate(() => Number(document.querySelector('.snaps button:nth-child(3)').textContent.match(/(\d+) Hz/)[1]));
  const target = await page.evaluate(([lo, hi, f]) => lo + ((f + 5) / 2000) * (hi - lo), [box.x + 8, box.x + box.width - 8, res]);
  await page.mouse.move(target, y, { steps: 4 });
  await page.mouse.up();
  const snapped = await page.evaluate(() => Number(document.getElementById('shf').value));
  assert.ok(Math.abs(snapped - res) < 1, `snapped to ${snapped}, resonance ${res}`);
  // Typed digits are not snapped: the arrow keys step by one hertz from there.
  await page.focus('.freq-slider');
  await page.keyboard.press('ArrowRight');
  assert.equal(await page.evaluate(() => Number(document.getElementById('shf').value)), Math.round(snapped) + 1);
  assert.match(await page.evaluate(() => location.hash), new RegExp(`shf=${Math.round(snapped) + 1}`));
  // The same state from the link draws the same shape.
  const hash = await page.evaluate(() => location.hash);
  const again = await open(hash);
  assert.deepEqual(await shapeOf(again.page), await shapeOf(page));
  assert.deepEqual([...errors, ...again.errors], []);
});

test('reduced motion: a still at the load point\'s largest displacement, with a play button; embedded it animates in 720×520', async () => {
  const { page, errors } = await open('#view=shape', { reducedMotion: 'reduce' });
  assert.equal(await page.evaluate(() => window.trackvib.plots[0].playing()), false);
  assert.equal(await page.textContent('.play'), 'Play');
  const a = await pixels(page);
  await page.waitForTimeout(200);
  assert.deepEqual(await pixels(page), a, 'still');
  await page.click('.play');
  await page.waitForTimeout(150);
  assert.notDeepEqual(await pixels(page), a, 'plays when asked');
  const e = await open('#view=shape&embed=1', { width: 720, height: 520 });
  await e.page.evaluate(() => window.trackvib.embedFit);
  assert.ok(await e.page.evaluate(() => document.documentElement.scrollHeight) <= 520);
  assert.equal(await e.page.isVisible('.anim-controls'), true, 'the controls stay in an embed');
  assert.equal(await e.page.evaluate(() => window.trackvib.plots[0].playing()), true);
  assert.deepEqual([...errors, ...e.errors], []);
});

test('bad input is named at its field; the receptance view opens the shape at its notable frequencies', async () => {
  const { page, errors } = await open('#view=shape&shb=40');
  assert.match(await page.textContent('#status'), /bays each side/);
  assert.equal(await page.getAttribute('#shb', 'aria-invalid'), 'true');
  assert.equal(await page.inputValue('#shb'), '40', 'what was typed is kept');
  await page.fill('#shb', '5');
  await page.fill('#shf', '30000');
  await page.waitForFunction(() => document.getElementById('shf').getAttribute('aria-invalid') === 'true');
  assert.match(await page.textContent('#shf-msg'), /Hz/);
  const r = await open('#view=receptance');
  const link = r.page.locator('#plot-receptance .links a', { hasText: 'pinned-pinned' });
  const text = await link.textContent();
  const n = await r.page.evaluate(() => window.trackvib.done);
  await link.click();
  await r.page.waitForFunction((k) => window.trackvib.done > k && window.trackvib.last.view === 'shape', n);
  const f = Number(text.match(/at (\d+) Hz/)[1]);
  assert.ok(Math.abs((await shapeOf(r.page)).f - f) < 1, `${text}`);
  assert.deepEqual([...errors, ...r.errors], []);
});

test('a moving load: the frames are the CLI\'s moving-shape, the bowl lags behind the load, and the load\'s frame shows the same numbers', async () => {
  const { page, errors } = await open('#view=shape&shm=moving&shv=80');
  await page.waitForFunction(() => !window.trackvib.last.preview);
  const m = await page.evaluate(() => {
    const r = window.trackvib.last.results[0];
    return { x: Array.from(r.x), sleeperX: Array.from(r.sleeperX), load: Array.from(r.load), w: r.w.map((a) => Array.from(a)), z: r.z.map((a) => Array.from(a)) };
  });
  const { rows } = cli('moving-shape', '--speed', '80');
  const per = m.x.length + 2 * m.sleeperX.length;
  assert.equal(rows.length, per * m.load.length);
  const peak = Math.max(...m.w.flat().map(Math.abs));
  let worst = 0;
  m.load.forEach((X, k) => {
    assert.ok(Math.abs(rows[k * per][2] - X) < 1e-12, 'the same load positions');
    m.x.forEach((x, i) => { worst = Math.max(worst, Math.abs(rows[k * per + i][5] - m.w[k][i]) / peak); });
    m.sleeperX.forEach((x, n) => { worst = Math.max(worst, Math.abs(rows[k * per + m.x.length + 2 * n][5] - m.z[k][n]) / peak); });
  });
  console.log(`  moving load 80 m/s: page vs CLI ${worst.toExponential(1)} of the peak`);
  assert.ok(worst <= 1e-12, `${worst}`);
  // The text alternative: the bowl is deepest behind the load.
  assert.match(await page.getAttribute('.shape-canvas', 'aria-label'), /deepest \d+ mm behind the load/);
  assert.equal(await page.isVisible('.freq-slider'), false, 'no frequency slider for a moving load');
  // It moves through the frames; Step goes one frame on.
  const a = await pixels(page);
  await page.waitForTimeout(150);
  assert.notDeepEqual(await pixels(page), a);
  await page.click('.play');
  const n = m.load.length;
  const before = await page.evaluate(() => window.trackvib.plots[0].phase());
  await page.click('.step');
  const after = await page.evaluate(() => window.trackvib.plots[0].phase());
  assert.ok(Math.abs(((after - before + 2 * Math.PI) % (2 * Math.PI)) - (2 * Math.PI) / n) < 1e-9);
  // Seen from the load: the same numbers, the positions relative to it.
  const l = await open('#view=shape&shm=moving&shv=80&shfr=load');
  await l.page.waitForFunction(() => !window.trackvib.last.preview);
  assert.deepEqual(await l.page.evaluate(() => window.trackvib.last.results[0].w.map((a) => Array.from(a))), m.w);
  assert.match(await l.page.textContent('#cli'), /trackvib moving-shape --preset mazilu2010 --speed 80/);
  // A speed the frames cannot take is named at its field.
  await l.page.fill('#shv', '0.5');
  await l.page.waitForFunction(() => document.getElementById('shv').getAttribute('aria-invalid') === 'true');
  assert.match(await l.page.textContent('#status'), /V ≥ 1 m\/s/);
  assert.deepEqual([...errors, ...l.errors], []);
});

test('a harmonic moving load: the frames are the CLI\'s moving-shape of a 1 N cos(2πft) load, at most a tenth of its period apart, the standing load dashed', async () => {
  const started = Date.now();
  const { page, errors } = await open('#view=shape&shm=moving-harmonic&shf=300&shv=80');
  await page.waitForFunction(() => !window.trackvib.last.preview, null, { timeout: 120_000 });
  console.log(`  harmonic moving load 300 Hz at 80 m/s: full frames after ${((Date.now() - started) / 1000).toFixed(1)} s`);
  const m = await page.evaluate(() => {
    const r = window.trackvib.last.results[0];
    return { freq: r.freq, t: Array.from(r.t), load: Array.from(r.load), x: Array.from(r.x), sleeperX: Array.from(r.sleeperX), w: r.w.map((a) => Array.from(a)) };
  });
  const frames = Math.ceil((12 * 300 * 0.6) / 80); // 27 asked: a twelfth of the period apart
  assert.equal(m.freq, 300);
  // The module takes them at whole time steps (at most one a step: here 24 a bay).
  assert.ok(m.t[1] - m.t[0] <= 1 / (10 * 300), `frames ${m.t[1] - m.t[0]} s apart`);
  assert.match(await page.textContent('#cli'), new RegExp(`trackvib moving-shape --preset mazilu2010 --speed 80 --amplitude 1 --freq 300 --frames ${frames}`));
  const { rows } = cli('moving-shape', '--speed', '80', '--amplitude', '1', '--freq', '300', '--frames', String(frames));
  const per = m.x.length + 2 * m.sleeperX.length;
  assert.equal(rows.length, per * m.load.length);
  const peak = Math.max(...m.w.flat().map(Math.abs));
  let worst = 0;
  m.load.forEach((X, k) => m.x.forEach((x, i) => { worst = Math.max(worst, Math.abs(rows[k * per + i][5] - m.w[k][i]) / peak); }));
  assert.ok(worst <= 1e-12, `${worst}`);
  // The standing load dashed at the first frame: Re{H e^{iΩt}} of the CLI's shape there.
  const drawn = await page.evaluate(() => {
    const card = window.trackvib.plots.find((p) => p.spec.id === 'shape-moving');
    return { x: Array.from(card.u.data[0]), y: Array.from(card.u.data[2]) };
  });
  const x0 = m.load[0];
  const sh = cli('shape', '--freq', '300', '--source', String(x0), '--range', `${x0 + drawn.x[0]}:${x0 + drawn.x[drawn.x.length - 1]}`, '--points', String(drawn.x.length));
  const [c, sn] = [Math.cos(2 * Math.PI * 300 * m.t[0]), Math.sin(2 * Math.PI * 300 * m.t[0])];
  const want = sh.rows.slice(0, drawn.x.length).map(([, re, im]) => re * c - im * sn);
  const top = Math.max(...want.map(Math.abs));
  drawn.y.forEach((v, i) => assert.ok(Math.abs(v - want[i]) <= 1e-9 * top, `point ${i}: ${v} vs ${want[i]}`));
  assert.match(await page.getAttribute('.shape-canvas', 'aria-label'), /1 N load of 300 Hz/);
  assert.deepEqual(errors, []);
});

test('the wheel–rail picture: draws, moves, pauses; at its time the bars are the interaction\'s forces, the force plot\'s cursor is there, the body and bogies at their bounce and pitch; a WebM; reduced motion is a still; it embeds at 720×520', async () => {
  const { page, errors } = await open('#view=wheel&wT=0.2&wband=1000&wveh=coach');
  await page.waitForFunction(() => !window.trackvib.last.preview, null, { timeout: 120_000 });
  const sel = '#plot-wheel-anim canvas';
  const shot = () => page.evaluate((s) => {
    const c = document.querySelector(s);
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let h = 0;
    for (let i = 0; i < d.length; i += 4) h = (h * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) % 1e9;
    return h;
  }, sel);
  const a = await shot();
  await page.waitForTimeout(150);
  assert.notEqual(await shot(), a, 'it moves');
  await page.click('#plot-wheel-anim .play');
  const still = await shot();
  await page.waitForTimeout(150);
  assert.equal(await shot(), still, 'paused');
  // At a chosen time: each wheel's bar is its contact force there, and the force plot's cursor
  // stands at that time.
  const check = await page.evaluate(() => {
    const anim = window.trackvib.plots[0];
    const r = window.trackvib.last.results[0];
    const t = 0.15 + 0.37 * r.dt; // between two steps
    anim.seek(t);
    const i = Math.floor((t - r.t[0]) / r.dt);
    const lin = (y) => y[i] + ((t - r.t[i]) / r.dt) * (y[i + 1] - y[i]);
    const want = [lin(r.force), ...r.axles.map((x) => lin(x.force))];
    const force = window.trackvib.plots.find((p) => p.spec.id === 'wheel-force').u;
    return { got: anim.forcesAt(anim.time()), want, cursor: r.t[force.cursor.idx], t, dt: r.dt };
  });
  assert.equal(check.got.length, 4);
  check.got.forEach((f, k) => assert.ok(Math.abs(f - check.want[k]) <= 1e-9 * Math.abs(check.want[k]), `wheel ${k + 1}`));
  assert.ok(Math.abs(check.cursor - check.t) <= check.dt, `cursor ${check.cursor} at ${check.t}`);
  // The body and both bogie frames at the result's bounce and pitch, on one vertical scale:
  // each frame's centre moves by the scale times its bounce (down on the screen), and its
  // rear (drawn to the left) is lowered by a positive pitch, by the scale over px per m
  // times the pitch and its length.
  const scales = await page.evaluate(() => {
    const anim = window.trackvib.plots[0];
    const r = window.trackvib.last.results[0];
    // Two sample times of the result (the picture reads between samples linearly).
    const [ia, ib] = [0.12, 0.19].map((t) => Math.round((t - r.t[0]) / r.dt));
    const [ta, tb] = [r.t[ia], r.t[ib]];
    const at = (y, t) => y[t === ta ? ia : ib];
    const series = [r.bodies[0], ...r.bodies[0].bogies];
    const [fa, fb] = [anim.framesAt(ta), anim.framesAt(tb)];
    return fa.map((f, k) => {
      const centre = (g) => (g.front[1] + g.rear[1]) / 2;
      return {
        kind: f.kind,
        bounce: (centre(fb[k]) - centre(f)) / (at(series[k].bounce, tb) - at(series[k].bounce, ta)),
        pitch: (fb[k].rear[1] - fb[k].front[1]) / (at(series[k].pitch, tb) * (fb[k].front[0] - fb[k].rear[0])),
      };
    });
  });
  assert.deepEqual(scales.map((f) => f.kind), ['body', 'bogie', 'bogie']);
  for (const f of scales) {
    assert.ok(f.bounce > 0 && Math.abs(f.bounce / scales[0].bounce - 1) < 1e-6, `${f.kind} bounce scale ${f.bounce}`);
    assert.ok(f.pitch > 0 && Math.abs(f.pitch / scales[0].pitch - 1) < 1e-6, `${f.kind} pitch scale ${f.pitch}`);
  }
  // Four seconds of it as a WebM video.
  const video = await download(page, '#plot-wheel-anim .video');
  assert.equal(video.name, 'trackvib-wheel-anim.webm');
  assert.equal((await readFile(video.path)).readUInt32BE(0), 0x1a45dfa3, 'a WebM (EBML) file');
  const r = await open('#view=wheel&wT=0.1', { reducedMotion: 'reduce' });
  await r.page.waitForFunction(() => !window.trackvib.last.preview, null, { timeout: 120_000 });
  assert.equal(await r.page.evaluate(() => window.trackvib.plots[0].playing()), false);
  // Embedded at 720×520: it animates with its controls, without scrolling.
  const e = await open('#view=wheel&wT=0.1&wband=1000&wveh=coach&embed=1', { width: 720, height: 520 });
  await e.page.waitForFunction(() => !window.trackvib.last.preview, null, { timeout: 120_000 });
  await e.page.evaluate(() => window.trackvib.embedFit);
  assert.ok(await e.page.evaluate(() => document.documentElement.scrollHeight) <= 520, 'no scrolling');
  assert.equal(await e.page.isVisible('#plot-wheel-anim .anim-controls'), true);
  assert.equal(await e.page.evaluate(() => window.trackvib.plots[0].playing()), true);
  const before = await e.page.evaluate(() => window.trackvib.plots[0].time());
  await e.page.waitForTimeout(200);
  assert.notEqual(await e.page.evaluate(() => window.trackvib.plots[0].time()), before, 'it moves');
  assert.deepEqual([...errors, ...r.errors, ...e.errors], []);
});
