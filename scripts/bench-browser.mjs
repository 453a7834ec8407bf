// Runs www/bench.html in headless Chromium and prints its timings (the page must be built).
import { chromium } from 'playwright-core';
import { serve, CHROMIUM_ARGS } from '../tests/e2e/server.mjs';

const root = new URL('../www', import.meta.url).pathname;
const server = await serve(root);
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', args: CHROMIUM_ARGS });
try {
  const page = await browser.newPage();
  await page.goto(`http://127.0.0.1:${server.address().port}/bench.html`);
  await page.waitForFunction(() => window.benchResult, null, { timeout: 300_000 });
  const results = await page.evaluate(() => window.benchResult);
  console.log(`wasm in headless Chromium ${browser.version()}:`);
  for (const r of results) console.log(`  ${r.name.padEnd(58)} ${r.ms.toFixed(3).padStart(9)} ms`);
} finally {
  await browser.close();
  server.close();
}
