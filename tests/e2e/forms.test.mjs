// The Wheel–rail view's lists as rows of fields (www/js/spec-rows.js with the schemas of
// www/js/wheel-lists.js): every spec the CLI's grammar allows round-trips (text → rows → the
// same text, and link → rows → link gives the same request), editing a row writes the
// compact spec the link and the CLI line carry, rows are added and removed, and a bad row is
// named at the row by the module's message.
// Run: scripts/dist.sh && node --test tests/e2e/
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { cli, pageSession } from './harness.mjs';
import { IMPACTS, MODES, WHEELS, defects, vehicleChanges } from '../../www/js/wheel-lists.js';

const session = pageSession();
const open = (...args) => session.open(...args);
const DEFECTS = defects();
const CHANGES = vehicleChanges();

// Every form of every kind the CLI's grammar allows (docs/usage.md), as the rows write it.
const SPECS = [
  'flat:0.05', 'flat:0.05:worn', 'flat:0.05:new:2.025', 'flat:0.04:worn:1:2',
  'joint:1.5:0.01', 'joint:1.5:0.01:0.008', 'joint:1.5:0.01:0.008:0.4',
  'step:2:0.0005', 'step:2:-0.0003', 'gap:3:0.02', 'weld:4:0.2:0.0002', 'weld:4:0.2:-0.0001',
];
const LISTS = [
  [MODES, ['400:150:0.02', '400:150:0.02, 1200:60:0.05', '2e3:1e2:0']],
  [WHEELS, ['2.5', '2.5, 17.5, 20', '1e1']],
  [DEFECTS, ['12:kb*0.01', '12:kb*0.01,cb*0.01', '12:kb*0.01,cb*0.01; 20:kr=1e8', '-3:mb*2,kb=5e7,cb*0']],
  [CHANGES, ['c2*2', 'coupler_k=2e6,coupler_c=2e4', 'body_mass=3.2e4,k1*0.5']],
];

test('every impact spec reads into a row and back to the same spec', () => {
  for (const spec of SPECS) assert.equal(IMPACTS.write(IMPACTS.read(spec)), spec, spec);
  assert.equal(IMPACTS.write(IMPACTS.read(SPECS.join('; '))), SPECS.join('; '));
  // A later field given fills the earlier optional ones with their defaults.
  assert.equal(IMPACTS.writeItem({ kind: 'flat', length: '0.05', shape: '', first: '', wheel: '2' }), 'flat:0.05:new:0:2');
  assert.equal(IMPACTS.writeItem({ kind: 'joint', at: '1', angle: '0.01', out: '', length: '0.3' }), 'joint:1:0.01:0.01:0.3');
  assert.equal(IMPACTS.read('flat:0.05:new:0:1:9'), null, 'more fields than the kind has');
  assert.equal(IMPACTS.read('bump:1'), null, 'not a kind');
  assert.deepEqual(Object.keys(IMPACTS.kinds), ['flat', 'joint', 'step', 'gap', 'weld']);
});

test('every wheel-mode, further-wheel, defect and vehicle-change spec reads into rows and back to the same spec', () => {
  for (const [schema, specs] of LISTS) {
    for (const spec of specs) assert.equal(schema.write(schema.read(spec)), spec, `${schema.noun}: ${spec}`);
  }
  // One row per change of a defect: its sleeper on every row, written back as one item.
  assert.deepEqual(DEFECTS.read('12:kb*0.01,cb=2e4').map((r) => [r.sleeper, r.name, r.op, r.value]), [['12', 'kb', '*', '0.01'], ['12', 'cb', '=', '2e4']]);
  // Rows of one sleeper apart from each other are still one item (the sleeper's first place).
  assert.equal(DEFECTS.write([['12', 'kb'], ['20', 'kr'], ['12', 'cb']].map(([sleeper, name]) => ({ sleeper, name, op: '*', value: '0.5' }))), '12:kb*0.5,cb*0.5; 20:kr*0.5');
  // Spacing is not kept, the request is: typed loosely, written tightly, read the same.
  const loose = ' 400 : 150 : 0.02 ,1200:60:0.05';
  assert.deepEqual(MODES.read(MODES.write(MODES.read(loose))), MODES.read(loose));
  // What the rows cannot show stays as text (the module names the fault there).
  for (const [schema, text] of [[DEFECTS, '12:kb*0.5; 12:cb*0.5'], [DEFECTS, '12'], [DEFECTS, '12:'], [DEFECTS, '12:kb'], [CHANGES, 'c2'], [MODES, '400:150:0.02:9']]) {
    assert.equal(schema.read(text), null, `${schema.noun}: ${text}`);
  }
  // The row alone, as the interaction's input (how a bad row is found).
  assert.deepEqual(DEFECTS.alone(DEFECTS.read('12:kb*0.01,cb*0.01')[1]), ['12:cb*0.01']);
  assert.equal(WHEELS.alone(WHEELS.read('2.5, 17.5')[1]), '17.5');
  assert.equal(CHANGES.alone(null), null);
  assert.deepEqual(MODES.alone(null), []);
});

test('the rows show what the link carries, write what is typed into the link and the CLI line, and name a bad row', async () => {
  const all = 'flat:0.04:worn:1:2; joint:1.5:0.01:0.008:0.4; step:2:0.0005; gap:3:0.02; weld:4:0.2:0.0002';
  const { page, errors } = await open(`#view=wheel&wT=0.1&wband=1000&waxles=2.5&wimp=${encodeURIComponent(all)}`);
  await page.waitForSelector('#wimp-row-4');
  const shown = await page.evaluate(() => [...document.querySelectorAll('#wimp-rows .spec-row')].map((r) => [...r.querySelectorAll('select, input')].map((i) => i.value)));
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
  assert.deepEqual(await page.evaluate(() => [...document.querySelectorAll('#wimp-rows .spec-row')].map((r) => [...r.querySelectorAll('select, input')].map((i) => i.value))), [['step', '1', '0.001']]);
  assert.deepEqual([...errors, ...again.errors], []);
});

test('the result as tables: each wheel\'s extremes, contact loss and error figure, each impact\'s P1 and P2 with their error figures, as the result has them', async () => {
  const { page, errors } = await open('#view=wheel&wv=27.78&wr=smooth&wT=0.15&waxles=2.5&wimp=flat:0.05');
  await page.waitForFunction(() => !window.trackvib.last.preview, null, { timeout: 120_000 });
  const [wheels, impacts, want] = await page.evaluate(() => {
    const cells = (t) => [...t.querySelectorAll('tbody tr')].map((tr) => [...tr.children].map((td) => td.textContent));
    const [a, b] = document.querySelectorAll('#wtable table');
    const r = window.trackvib.last.results[0];
    return [cells(a), b ? cells(b) : [], { min: [r.minForce, ...r.axles.map((x) => x.minForce)], max: [r.maxForce, ...r.axles.map((x) => x.maxForce)], peaks: r.peaks.map((k) => [k.wheel, k.p1, k.p1Error, k.p2, k.p2Error]) }];
  });
  assert.equal(wheels.length, 2);
  wheels.forEach((row, k) => {
    assert.equal(row[2], (want.min[k] / 1e3).toFixed(2));
    assert.equal(row[3], (want.max[k] / 1e3).toFixed(2));
  });
  assert.ok(impacts.length >= 1 && impacts.length === want.peaks.length, `${impacts.length} impacts`);
  const kn = (f) => (f / 1e3).toFixed(2);
  impacts.forEach((row, i) => {
    const [wheel, ...forces] = want.peaks[i];
    // The full result's figures are finite: shown, not 'preview'.
    assert.ok(forces.every(Number.isFinite), `${forces}`);
    assert.deepEqual([Number(row[0]), ...row.slice(3, 7)], [wheel, ...forces.map(kn)]);
  });
  assert.deepEqual(errors, []);
});

test('an impact whose P1 figure is above 0.5 % of its dynamic peak offers the CLI\'s band that brings it within, and one click runs it', async () => {
  // The worn 50 mm flat at 130 km/h: the second impact's figure is 7.9e-3 of its dynamic peak.
  const { page, errors } = await open('#view=wheel&wv=36.111&wT=0.161&wr=smooth&wimp=flat:0.05:worn:2.025');
  await page.waitForFunction(() => !window.trackvib.last.preview, null, { timeout: 120_000 });
  const advice = await page.evaluate(() => window.trackvib.last.results[0].bandAdvice);
  const c = cli('interaction', '--preset', 'mazilu2010', '--speed', '36.111', '--duration', '0.161', '--roughness', 'smooth', '--impact', 'flat:0.05:worn:2.025');
  assert.match(c.stderr, new RegExp(`--band ${advice} brings it within`));
  assert.match(await page.textContent('#wband-advice'), new RegExp(`${advice} Hz`));
  await page.click('#wband-advice');
  await page.waitForFunction(() => !window.trackvib.last.preview && window.trackvib.last.results[0].bandAdvice === null, null, { timeout: 120_000 });
  assert.equal(await page.inputValue('#wband'), String(advice));
  assert.match(page.url(), new RegExp(`wband=${advice}`));
  const figures = await page.evaluate(() => window.trackvib.last.results[0].peaks.map((k) => k.p1Error / (k.p1 - 98_100)));
  console.log(`  band ${advice} Hz offered and run: P1 figures ${figures.map((f) => f.toExponential(1)).join(', ')} of the dynamic peaks`);
  assert.ok(figures.every((f) => f <= 5e-3), `${figures}`);
  assert.equal(await page.$('#wband-advice'), null);
  assert.deepEqual(errors, []);
});

// The values shown in each row of a list (its selects and inputs, in order).
const rowsOf = (page, id) => page.evaluate((i) => [...document.querySelectorAll(`#${i}-rows .spec-row`)].map((r) => [...r.querySelectorAll('select, input')].map((c) => c.value)), id);
// The last full result is of the lists as they are now (not of an earlier edit's).
const idle = (page) => page.waitForFunction(() => {
  const last = window.trackvib.last;
  return last && !last.preview && ['wmodes', 'waxles', 'wdef', 'wvset', 'wimp'].every((id) => last.ctx.s[id] === document.getElementById(id).value);
}, null, { timeout: 60_000 });

test('wheel modes, further wheels and defects as rows: shown from the link, edited into the link and the CLI line, the same request in a new page, a bad row named at the row', async () => {
  const hash = '#view=wheel&wT=0.1&wband=1000&wmodes=400:150:0.02&waxles=2.5&wdef=12:kb*0.01,cb*0.01';
  const { page, errors } = await open(hash);
  await page.waitForSelector('#wdef-row-1');
  assert.deepEqual(await rowsOf(page, 'wmodes'), [['400', '150', '0.02']]);
  assert.deepEqual(await rowsOf(page, 'waxles'), [['2.5']]);
  assert.deepEqual(await rowsOf(page, 'wdef'), [['12', 'kb', '*', '0.01'], ['12', 'cb', '*', '0.01']]);
  for (const id of ['wmodes', 'waxles', 'wdef']) assert.equal(await page.isVisible(`#${id}`), false, `${id}: the text is behind "as text"`);
  // Add a row to each and fill it in.
  await page.click('#wmodes-rows .add');
  await page.fill('#wmodes-row-1-f', '1200');
  await page.click('#waxles-rows .add');
  await page.fill('#waxles-row-1-behind', '17.5');
  await page.click('#wdef-rows .add');
  await page.fill('#wdef-row-2-sleeper', '20');
  await page.selectOption('#wdef-row-2-name', 'kr');
  await page.selectOption('#wdef-row-2-op', '=');
  await page.fill('#wdef-row-2-value', '1e8');
  assert.match(await page.textContent('#wdef-row-2'), /N\/m/, 'a value is in the parameter\'s SI unit');
  await idle(page);
  assert.equal(await page.inputValue('#wmodes'), '400:150:0.02, 1200:150:0.02');
  assert.equal(await page.inputValue('#waxles'), '2.5, 17.5');
  assert.equal(await page.inputValue('#wdef'), '12:kb*0.01,cb*0.01; 20:kr=1e8');
  const cliLine = await page.textContent('#cli');
  for (const part of ['--wheel-mode 1200:150:0.02', '--defect 20:kr=1e8', '17.5']) assert.ok(cliLine.includes(part), `${part} in ${cliLine}`);
  const setup = await page.evaluate(() => JSON.stringify(window.trackvib.last.ctx.setup));
  const link = await page.evaluate(() => location.hash);
  // The link in a new page: the same rows, the same request.
  const again = await open(link);
  await again.page.waitForSelector('#wdef-row-2');
  await again.page.waitForFunction(() => !window.trackvib.last.preview, null, { timeout: 60_000 });
  assert.deepEqual(await rowsOf(again.page, 'wdef'), [['12', 'kb', '*', '0.01'], ['12', 'cb', '*', '0.01'], ['20', 'kr', '=', '1e8']]);
  assert.equal(await again.page.evaluate(() => JSON.stringify(window.trackvib.last.ctx.setup)), setup);
  // A bad row is named at the row with the module's message; what was typed stays.
  for (const [field, bad, row, message] of [['wmodes-row-1-mass', '-5', 'wmodes-row-1', /modal mass/], ['waxles-row-1-behind', '-1', 'waxles-row-1', /-1 m/], ['wdef-row-1-value', '-1', 'wdef-row-1', /factor -1 for cb/]]) {
    const good = await page.inputValue(`#${field}`);
    await page.fill(`#${field}`, bad);
    // That row marked, and only that one, with the module's message.
    const shown = await page.waitForFunction((r) => document.getElementById(r).classList.contains('bad')
      && document.querySelectorAll('.spec-row.bad').length === 1 && document.getElementById(`${r}-msg`).textContent, row, { timeout: 20_000 });
    assert.match(await shown.jsonValue(), message);
    assert.equal(await page.inputValue(`#${field}`), bad);
    await page.fill(`#${field}`, good);
    await idle(page);
  }
  assert.deepEqual([...errors, ...again.errors], []);
});

test('the vehicle\'s changes as rows, shown only with a vehicle, whose own mass and load hide the wheel\'s fields', async () => {
  const { page, errors } = await open('#view=wheel&wT=0.1&wband=1000&wveh=coach&wvset=c2*2');
  await page.waitForSelector('#wvset-row-0');
  await page.waitForFunction(() => !window.trackvib.last.preview, null, { timeout: 60_000 });
  assert.deepEqual(await rowsOf(page, 'wvset'), [['c2', '*', '2']]);
  assert.equal(await page.isVisible('#wM'), false, 'the vehicle has its own unsprung mass');
  await page.click('#wvset-rows .add');
  await page.selectOption('#wvset-row-1-name', 'coupler_k');
  await page.selectOption('#wvset-row-1-op', '=');
  await page.fill('#wvset-row-1-value', '2e6');
  await idle(page);
  assert.equal(await page.inputValue('#wvset'), 'c2*2,coupler_k=2e6');
  assert.match(await page.textContent('#cli'), /--vehicle-set c2\*2,coupler_k=2e6/);
  assert.equal(await page.evaluate(() => window.trackvib.last.ctx.setup.vehicle.coupler_k), 2e6);
  // A bad change (a negative damping) at its row, named.
  await page.fill('#wvset-row-0-value', '-1');
  await page.waitForFunction(() => document.getElementById('wvset-row-0').classList.contains('bad'), null, { timeout: 20_000 });
  assert.match(await page.textContent('#wvset-row-0-msg'), /c2/);
  // No vehicle: its fields go, the wheel's come back.
  await page.selectOption('#wveh', 'none');
  assert.equal(await page.isVisible('#wvset-rows'), false);
  assert.equal(await page.isVisible('#wM'), true);
  assert.deepEqual(errors, []);
});
