// The Wheel–rail result in words and tables: the force note's impacts, each wheel's and each
// impact's numbers (those of the summary and of `--output peaks`), and the band advice.

// A peak in kN with its error figure (none for a preview).
const withError = (f, e) => `${(f / 1e3).toFixed(1)}${Number.isFinite(e) ? ` ± ${(e / 1e3).toFixed(2)}` : ''}`;

// P1 and P2 of the first impacts met (all of them: `--output peaks` on the CLI line).
export const peakNote = (peaks, advice) => {
  if (!peaks.length) return '';
  const raise = advice ? ` A P1's error figure is above 0.5 % of its dynamic peak P1 − P: a band of ${advice} Hz brings it within.` : '';
  const each = peaks.slice(0, 6).map((k) => `wheel ${k.wheel} ${k.kind} at ${Math.max(k.enter, 0).toFixed(3)} s: P1 ${withError(k.p1, k.p1Error)} kN, P2 ${withError(k.p2, k.p2Error)} kN`);
  const more = peaks.length > 6 ? ` (${peaks.length - 6} more)` : '';
  return ` Impacts (P2: the force low-passed at 200 Hz): ${each.join('; ')}${more}.${raise}`;
};

/// A table of `rows` under `headers` (text cells).
function table(caption, headers, rows) {
  const t = document.createElement('table');
  t.className = 'params';
  const c = document.createElement('caption');
  c.textContent = caption;
  const row = (cells, tag) => {
    const tr = document.createElement('tr');
    for (const text of cells) { const td = document.createElement(tag); td.textContent = text; tr.append(td); }
    return tr;
  };
  const head = document.createElement('thead');
  head.append(row(headers, 'th'));
  const body = document.createElement('tbody');
  body.append(...rows.map((r) => row(r, 'td')));
  t.append(c, head, body);
  return t;
}

/// The Wheel–rail result as tables: per wheel its extremes, contact loss and error figure;
/// per impact met, P1 and P2 (the numbers of the summary and of `--output peaks`).
export function resultTables(box, r) {
  const kn = (f) => (f / 1e3).toFixed(2);
  const wheels = [{ behind: 0, minForce: r.minForce, maxForce: r.maxForce, lossTimeWindow: r.lossTimeWindow, firstLoss: r.firstLoss, bandError: r.bandError }, ...r.axles];
  const perWheel = wheels.map((w, k) => [
    String(k + 1), w.behind.toFixed(3), kn(w.minForce), kn(w.maxForce),
    w.firstLoss === null ? 'never' : `${(1e3 * w.lossTimeWindow).toFixed(2)} ms`,
    Number.isFinite(w.bandError) ? `${(100 * w.bandError).toFixed(2)} %` : 'preview',
  ]);
  const tables = [table(`Each wheel after ${r.settle} s`, ['wheel', 'behind the first (m)', 'least F (kN)', 'largest F (kN)', 'contact lost', 'error ≤ (of P)'], perWheel)];
  if (r.peaks.length) {
    const within = (e) => (Number.isFinite(e) ? kn(e) : 'preview');
    tables.push(table('Each impact met (P2: the force low-passed at 200 Hz)', ['wheel', 'impact', 'at (s)', 'P1 (kN)', 'P1 error ≤ (kN)', 'P2 (kN)', 'P2 error ≤ (kN)'],
      r.peaks.map((k) => [String(k.wheel), k.kind, Math.max(k.enter, 0).toFixed(4), kn(k.p1), within(k.p1Error), kn(k.p2), within(k.p2Error)])));
  }
  if (r.bandAdvice) tables.push(bandAdvice(r.bandAdvice));
  box.replaceChildren(...tables);
}

/// The band that brings every P1's error figure within 0.5 % of its dynamic peak, as a button
/// that puts it in the Band field (which recomputes, as typing it would).
function bandAdvice(band) {
  const p = document.createElement('p');
  const b = document.createElement('button');
  b.type = 'button';
  b.id = 'wband-advice';
  b.textContent = `Use a band of ${band} Hz`;
  b.addEventListener('click', () => {
    const field = document.getElementById('wband');
    field.value = String(band);
    field.dispatchEvent(new Event('input', { bubbles: true }));
  });
  p.append(`A P1's error figure is above 0.5 % of its dynamic peak P1 − P. `, b);
  return p;
}
