// End-to-end test of the page in headless Chromium: it loads the wasm module, computes the
// default receptance, matches the native golden values, reports bad input by name without
// losing it, and restores shared state. Run: node --test tests/e2e/
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile, mkdir } from 'node:fs/promises';
import { execFileSync } from 'node:child_process';
import { chromium } from 'playwright-core';
import { serve, CHROMIUM_ARGS } from './server.mjs';

const root = new URL('../../', import.meta.url).pathname;
let server, browser, base;

before(async () => {
  server = await serve(`${root}www`);
  base = `http://127.0.0.1:${server.address().port}/`;
  browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', args: CHROMIUM_ARGS });
});
after(async () => { await browser?.close(); server?.close(); });

async function open(hash = '') {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(base + hash);
  await page.waitForFunction(() => window.trackvib && window.trackvib.last);
  return { page, errors };
}

test('default page computes the paper track and matches the native golden values', async () => {
  const { page, errors } = await open();
  const last = await page.evaluate(() => {
    const l = window.trackvib.last;
    return { f: Array.from(l.f), re: l.re.map((a) => Array.from(a)), im: l.im.map((a) => Array.from(a)) };
  });
  const golden = JSON.parse(await readFile(`${root}tests/golden/receptance.json`, 'utf8'))[0];
  assert.equal(last.f.length, 1600);
  let worst = 0;
  for (let j = 0; j < 2; j++) {
    for (let i = 0; i < 1600; i++) {
      const [gr, gi] = [golden.re[j][i], golden.im[j][i]];
      worst = Math.max(worst, Math.hypot(last.re[j][i] - gr, last.im[j][i] - gi) / Math.hypot(gr, gi));
    }
  }
  console.log(`page (wasm) vs native golden: worst relative difference ${worst.toExponential(1)}`);
  assert.ok(worst <= 1e-12);
  assert.equal(await page.locator('.uplot').count(), 2, 'magnitude and phase plots');
  await mkdir(`${root}target/e2e`, { recursive: true });
  await page.screenshot({ path: `${root}target/e2e/page.png`, fullPage: true });
  assert.deepEqual(errors, []);
});

test('bad input names the parameter and keeps what was typed', async () => {
  const { page } = await open();
  await page.fill('#p-kr', '-5');
  await page.waitForFunction(() => document.getElementById('status').classList.contains('error'));
  const msg = await page.textContent('#status');
  assert.match(msg, /kr/);
  assert.equal(await page.inputValue('#p-kr'), '-5');
  assert.ok(await page.locator('#p-kr.bad').count());
  await page.fill('#fmax', 'abc');
  await page.fill('#p-kr', '140e6');
  await page.waitForFunction(() => /freqs/.test(document.getElementById('status').textContent));
  assert.equal(await page.inputValue('#fmax'), 'abc');
  await page.fill('#fmax', '1600');
  await page.waitForFunction(() => /computed/.test(document.getElementById('status').textContent));
});

test('a shared link restores the state', async () => {
  const state = { preset: 'classic', set: { kr: '140e6' }, fmin: '0', fmax: '800', df: '2', at: '0.3', method: 'periodic', bays: '50' };
  const { page } = await open(`#${encodeURIComponent(JSON.stringify(state))}`);
  assert.equal(await page.inputValue('#preset'), 'classic');
  assert.equal(await page.inputValue('#p-kr'), '140e6');
  const n = await page.evaluate(() => window.trackvib.last.f.length);
  assert.equal(n, 401);
});

test('moving load: the pinned-pinned peak splits and the time history is drawn', async () => {
  const state = { preset: 'mazilu2010', set: {}, fmin: '900', fmax: '1300', df: '1', at: '0.3', method: 'periodic', bays: '50',
    speed: '80', history: true, hf: '1074', hT: '0.1', hx0: '0', hp0: '0' };
  const { page, errors } = await open(`#${encodeURIComponent(JSON.stringify(state))}`);
  const r = await page.evaluate(() => {
    const l = window.trackvib.last;
    const mag = Array.from(l.re[0]).map((re, i) => Math.hypot(re, l.im[0][i]));
    const f = Array.from(l.f);
    const peaks = f.filter((_, i) => i > 0 && i < f.length - 1 && mag[i] > mag[i - 1] && mag[i] > mag[i + 1]);
    return { peaks, steps: l.history.t.length, status: document.getElementById('status').textContent };
  });
  console.log(`page at 80 m/s: mid-span peaks ${r.peaks.join(', ')} Hz; ${r.status}`);
  assert.ok(r.peaks.some((p) => Math.abs(p - 1011) < 6) && r.peaks.some((p) => Math.abs(p - 1145) < 6));
  assert.ok(r.steps > 100);
  assert.equal(await page.locator('.uplot').count(), 3);
  await page.screenshot({ path: `${root}target/e2e/moving.png`, fullPage: true });
  assert.deepEqual(errors, []);
});

test('the exported CSV is the command line\'s CSV (same header, numbers to 1e-12)', async () => {
  const { page } = await open();
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#csv')]);
  const exported = (await readFile(await download.path(), 'utf8')).trim().split('\n');
  const cli = execFileSync('cargo', ['run', '--release', '--quiet', '--bin', 'trackvib', '--',
    'receptance', '--preset', 'mazilu2010', '--freqs', '1:1600:1', '--at', '0.3,0'], { cwd: root, encoding: 'utf8' })
    .trim().split('\n');
  assert.equal(exported[0], cli[0]);
  assert.equal(exported.length, cli.length);
  let worst = 0;
  for (let i = 1; i < cli.length; i++) {
    const a = exported[i].split(',').map(Number);
    const b = cli[i].split(',').map(Number);
    assert.equal(a[0], b[0]);
    for (let c = 1; c < b.length; c += 2) {
      worst = Math.max(worst, Math.hypot(a[c] - b[c], a[c + 1] - b[c + 1]) / Math.hypot(b[c], b[c + 1]));
    }
  }
  console.log(`page CSV export vs CLI: ${cli.length - 1} rows, worst relative difference ${worst.toExponential(1)}`);
  assert.ok(worst <= 1e-12);
});
