// The Wheel–rail view's impacts as rows of fields (www/js/impact-rows.js): every kind the CLI
// accepts round-trips (link → rows → the same spec and request), editing a row writes the
// compact spec the link and the CLI line carry, rows are added and removed, and a bad row is
// named at the row by the module's message.
// Run: scripts/dist.sh && node --test tests/e2e/
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { pageSession } from './harness.mjs';
import { KINDS, itemOf, parseItem } from '../../www/js/impact-rows.js';

const session = pageSession();
const open = (...args) => session.open(...args);

// Every form of every kind the CLI's grammar allows (docs/usage.md).
const SPECS = [
  'flat:0.05', 'flat:0.05:worn', 'flat:0.05:new:2.025', 'flat:0.04:worn:1:2',
  'joint:1.5:0.01', 'joint:1.5:0.01:0.008', 'joint:1.5:0.01:0.008:0.4',
  'step:2:0.0005', 'step:2:-0.0003', 'gap:3:0.02', 'weld:4:0.2:0.0002', 'weld:4:0.2:-0.0001',
];

test('every impact spec reads into a row and back to the same spec', () => {
  for (const spec of SPECS) assert.equal(itemOf(parseItem(spec)), spec, spec);
  // A later field given fills the earlier optional ones with their defaults.
  assert.equal(itemOf({ kind: 'flat', length: '0.05', shape: '', first: '', wheel: '2' }), 'flat:0.05:new:0:2');
  assert.equal(itemOf({ kind: 'joint', at: '1', angle: '0.01', out: '', length: '0.3' }), 'joint:1:0.01:0.01:0.3');
  assert.equal(parseItem('flat:0.05:new:0:1:9'), null, 'more fields than the kind has');
  assert.equal(parseItem('bump:1'), null, 'not a kind');
  assert.deepEqual(Object.keys(KINDS), ['flat', 'joint', 'step', 'gap', 'weld']);
});

test('the rows show what the link carries, write what is typed into the link and the CLI line, and name a bad row', async () => {
  const all = 'flat:0.04:worn:1:2; joint:1.5:0.01:0.008:0.4; step:2:0.0005; gap:3:0.02; weld:4:0.2:0.0002';
  const { page, errors } = await open(`#view=wheel&wT=0.1&wband=1000&waxles=2.5&wimp=${encodeURIComponent(all)}`);
  await page.waitForSelector('#wimp-row-4');
  const shown = await page.evaluate(() => [...document.querySelectorAll('.spec-row')].map((r) => [...r.querySelectorAll('select, input')].map((i) => i.value)));
  assert.deepEqual(shown, [['flat', '0.04', 'worn', '1', '2'], ['joint', '1.5', '0.01', '0.008', '0.4'], ['step', '2', '0.0005'], ['gap', '3', '0.02'], ['weld', '4', '0.2', '0.0002']]);
  assert.equal(await page.isVisible('#wimp'), false, 'the text is behind "as text"');
  // The request is the one the text gives.
  const request = await page.evaluate(() => JSON.stringify(window.trackvib.last.ctx.setup.impacts));
  // Edit a row: the spec, the link and the CLI line follow.
  let n = await page.evaluate(() => window.trackvib.done);
  await page.fill('#wimp-row-3-length', '0.03');
  await page.waitForFunction((k) => window.trackvib.done > k && !window.trackvib.last.preview, n, { timeout: 60_000 });
  const edited = all.replace('gap:3:0.02', 'gap:3:0.03');
  assert.equal(await page.inputValue('#wimp'), edited);
  assert.match(decodeURIComponent(await page.evaluate(() => location.hash)), /wimp=flat:0.04:worn:1:2; joint.*gap:3:0.03/);
  assert.match(await page.textContent('#cli'), /--impact gap:3:0.03/);
  // Remove a row, add one (a new flat), change its kind.
  n = await page.evaluate(() => window.trackvib.done);
  await page.click('#wimp-row-2 .remove');
  await page.click('#wimp-rows .add');
  await page.selectOption('#wimp-row-4-kind', 'weld');
  await page.waitForFunction((k) => window.trackvib.done > k, n, { timeout: 60_000 });
  assert.equal(await page.inputValue('#wimp'), 'flat:0.04:worn:1:2; joint:1.5:0.01:0.008:0.4; gap:3:0.03; weld:4:0.2:0.0002; weld:2:0.2:0.0002');
  // The same link in a new page: the same rows, the same request.
  const again = await open(`#view=wheel&wT=0.1&wband=1000&waxles=2.5&wimp=${encodeURIComponent(all)}`);
  await again.page.waitForSelector('#wimp-row-4');
  assert.equal(await again.page.evaluate(() => JSON.stringify(window.trackvib.last.ctx.setup.impacts)), request);
  // A bad row is named at the row (the module's message), and what was typed stays.
  await page.fill('#wimp-row-2-length', '-1');
  await page.waitForFunction(() => document.getElementById('wimp-row-2').classList.contains('bad'), null, { timeout: 20_000 });
  assert.match(await page.textContent('#wimp-row-2-msg'), /gap at 3 m/);
  assert.equal(await page.inputValue('#wimp-row-2-length'), '-1');
  // "as text": the compact spec to type; back to rows reads it.
  await page.check('#wimp-astext');
  assert.equal(await page.isVisible('#wimp'), true);
  assert.equal(await page.isVisible('#wimp-rows'), false);
  await page.fill('#wimp', 'step:1:0.001');
  await page.uncheck('#wimp-astext');
  assert.deepEqual(await page.evaluate(() => [...document.querySelectorAll('.spec-row')].map((r) => [...r.querySelectorAll('select, input')].map((i) => i.value))), [['step', '1', '0.001']]);
  assert.deepEqual([...errors, ...again.errors], []);
});

test('the result as tables: each wheel\'s extremes, contact loss and error figure, each impact\'s P1 and P2, as the result has them', async () => {
  const { page, errors } = await open('#view=wheel&wv=27.78&wr=smooth&wT=0.15&waxles=2.5&wimp=flat:0.05');
  await page.waitForFunction(() => !window.trackvib.last.preview, null, { timeout: 120_000 });
  const [wheels, impacts, want] = await page.evaluate(() => {
    const cells = (t) => [...t.querySelectorAll('tbody tr')].map((tr) => [...tr.children].map((td) => td.textContent));
    const [a, b] = document.querySelectorAll('#wtable table');
    const r = window.trackvib.last.results[0];
    return [cells(a), b ? cells(b) : [], { min: [r.minForce, ...r.axles.map((x) => x.minForce)], max: [r.maxForce, ...r.axles.map((x) => x.maxForce)], peaks: r.peaks.map((k) => [k.wheel, k.p1, k.p2]) }];
  });
  assert.equal(wheels.length, 2);
  wheels.forEach((row, k) => {
    assert.equal(row[2], (want.min[k] / 1e3).toFixed(2));
    assert.equal(row[3], (want.max[k] / 1e3).toFixed(2));
  });
  assert.ok(impacts.length >= 1 && impacts.length === want.peaks.length, `${impacts.length} impacts`);
  impacts.forEach((row, i) => assert.deepEqual([Number(row[0]), row[3], row[4]], [want.peaks[i][0], (want.peaks[i][1] / 1e3).toFixed(2), (want.peaks[i][2] / 1e3).toFixed(2)]));
  assert.deepEqual(errors, []);
});
