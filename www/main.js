// trackvib page: builds the form from the solver's own parameter table, calls the wasm
// module for every number, plots with uPlot. No physics here: the page only calls the module.
import init, * as tv from './pkg/trackvib.js';

const $ = (id) => document.getElementById(id);
const status = (msg, isError = false) => {
  const s = $('status');
  s.textContent = msg;
  s.classList.toggle('error', isError);
};

let table = [];        // [{name, unit, group, description, range}]
let presetValues = {}; // the selected preset, {name: value}
let last = null;       // last result {f, at, re, im}
let plots = [];

// Engineering notation for the form (280e6, 30.55e-6); "rigid" stays a word.
function fmt(v) {
  if (typeof v !== 'number' || v === 0 || !Number.isFinite(v)) return String(v);
  const a = Math.abs(v);
  if (a >= 1e-2 && a < 1e5) return String(Number(v.toPrecision(12)));
  const e = Math.floor(Math.log10(a) / 3) * 3;
  return `${Number((v / 10 ** e).toPrecision(12))}e${e}`;
}

function buildForm() {
  const root = $('params');
  root.textContent = '';
  const groups = {};
  for (const p of table) {
    if (!groups[p.group]) {
      const fs = document.createElement('fieldset');
      const lg = document.createElement('legend');
      lg.textContent = p.group;
      fs.append(lg);
      root.append(fs);
      groups[p.group] = fs;
    }
    const row = document.createElement('label');
    row.className = 'param';
    row.title = `${p.name}: ${p.description}, ${p.unit}; ${p.range}`;
    const name = document.createElement('span');
    name.className = 'name';
    name.textContent = p.name;
    const input = document.createElement('input');
    input.id = `p-${p.name}`;
    input.dataset.param = p.name;
    input.inputMode = 'decimal';
    input.addEventListener('input', schedule);
    const hint = document.createElement('span');
    hint.className = 'hint';
    hint.textContent = `${p.unit} · ${p.description}`;
    row.append(name, input, hint);
    groups[p.group].append(row);
  }
}

function loadPreset(name) {
  presetValues = tv.preset(name);
  $('preset').value = name;
  for (const p of table) $(`p-${p.name}`).value = fmt(presetValues[p.name]);
}

// Parameters the user changed relative to the preset, as typed.
function overrides() {
  const o = {};
  for (const p of table) {
    const typed = $(`p-${p.name}`).value.trim();
    if (typed !== fmt(presetValues[p.name])) o[p.name] = typed;
  }
  return o;
}

function state() {
  return {
    preset: $('preset').value,
    set: overrides(),
    fmin: $('fmin').value.trim(), fmax: $('fmax').value.trim(), df: $('df').value.trim(),
    at: $('at').value.trim(), method: $('method').value, bays: $('bays').value.trim(),
    speed: $('speed').value.trim(), history: $('show-history').checked,
    hf: $('hf').value.trim(), hT: $('hT').value.trim(), hx0: $('hx0').value.trim(), hp0: $('hp0').value.trim(),
  };
}

const FIELDS = ['fmin', 'fmax', 'df', 'at', 'method', 'bays', 'speed', 'hf', 'hT', 'hx0', 'hp0'];

function applyState(s) {
  if (s.preset) loadPreset(s.preset);
  for (const [k, v] of Object.entries(s.set || {})) {
    const el = $(`p-${k}`);
    if (el) el.value = v;
  }
  for (const k of FIELDS) if (s[k] !== undefined) $(k).value = s[k];
  if (s.history !== undefined) $('show-history').checked = s.history;
  $('bays').disabled = $('method').value !== 'finite';
}

const num = (v) => (v === '' ? NaN : Number(v));

// A speed field that is not exactly 0 asks for the moving load (a bad value is reported by it).
const isMoving = (s) => num(s.speed) !== 0;

function movingRequest(s) {
  return {
    model: { preset: s.preset, ...s.set },
    speed: num(s.speed), fmin: num(s.fmin), fmax: num(s.fmax), df: num(s.df),
    at: s.at.split(',').map((x) => num(x.trim())),
  };
}

function historyRequest(s) {
  return {
    model: { preset: s.preset, ...s.set },
    speed: num(s.speed), duration: num(s.hT), x0: num(s.hx0),
    force: { kind: 'harmonic', freq: num(s.hf), static: num(s.hp0) },
  };
}

function request(s) {
  const req = {
    model: { preset: s.preset, ...s.set },
    fmin: num(s.fmin), fmax: num(s.fmax), df: num(s.df),
    at: s.at.split(',').map((x) => num(x.trim())),
    method: s.method,
  };
  if (s.method === 'finite') req.bays = Math.max(0, Math.trunc(num(s.bays))) || 0;
  return req;
}

function cliLine(s) {
  const moving = num(s.speed) > 0;
  const model = [`--preset ${s.preset}`, ...Object.entries(s.set).map(([k, v]) => `--set ${k}=${v}`)];
  const parts = [moving ? 'trackvib moving' : 'trackvib receptance', ...model];
  if (moving) parts.push(`--speed ${s.speed}`);
  parts.push(`--freqs ${s.fmin}:${s.fmax}:${s.df}`, `--at ${s.at.replaceAll(' ', '')}`);
  if (!moving && s.method === 'finite') parts.push(`--method finite --bays ${s.bays}`);
  let line = parts.join(' ');
  if (s.history) {
    line += `  ·  trackvib history ${model.join(' ')} --speed ${s.speed} --freq ${s.hf} --duration ${s.hT} --x0 ${s.hx0}`;
    if (num(s.hp0) !== 0) line += ` --static ${s.hp0}`;
  }
  return line;
}

let historyPlot = null;
function plotHistory(h) {
  if (historyPlot) historyPlot.destroy();
  historyPlot = null;
  if (!h) return;
  const width = Math.max(320, $('results').clientWidth - 10);
  historyPlot = new uPlot({
    width, height: 260, title: 'Loading-point displacement w(Vt, t) (m)',
    scales: { x: { time: false } },
    series: [{ label: 't (s)' }, { label: 'w (m)', stroke: '#6a1b9a', width: 1 }],
    axes: [{ label: 'time (s)' }, { label: 'w (m)', size: 80, values: (u, v) => v.map((t) => (t == null ? '' : t.toExponential(1))) }],
  }, [Array.from(h.t), Array.from(h.w)], $('plot-history'));
}

function markBad(param) {
  document.querySelectorAll('input.bad').forEach((el) => el.classList.remove('bad'));
  const ids = {
    '--freqs': ['fmin', 'fmax', 'df'], '--at': ['at'], '--bays': ['bays'], '--speed': ['speed'],
    '--freq': ['hf'], '--duration': ['hT'], '--x0': ['hx0'], force: ['hp0'],
  }[param]
    || (param ? [`p-${param}`] : []);
  for (const id of ids) $(id)?.classList.add('bad');
}

function positionLabel(x, d) {
  const r = ((x % d) + d) % d;
  if (Math.abs(r) < 1e-12) return `x = ${x} m (above a sleeper)`;
  if (Math.abs(r - d / 2) < 1e-12) return `x = ${x} m (mid-span)`;
  return `x = ${x} m`;
}

const COLORS = ['#c62828', '#1565c0', '#2e7d32', '#ef6c00', '#6a1b9a', '#00838f'];

function plot(res, d) {
  for (const p of plots) p.destroy();
  plots = [];
  const width = Math.max(320, $('results').clientWidth - 10);
  const f = Array.from(res.f);
  const series = [{ label: 'f (Hz)' }];
  const mag = [f], ph = [f];
  res.at.forEach((x, j) => {
    const re = res.re[j], im = res.im[j];
    mag.push(f.map((_, i) => Math.hypot(re[i], im[i])));
    ph.push(f.map((_, i) => (Math.atan2(im[i], re[i]) * 180) / Math.PI));
    series.push({ label: positionLabel(x, d), stroke: COLORS[j % COLORS.length], width: 1.5 });
  });
  const axes = (ylabel, log) => [
    { label: 'frequency (Hz)' },
    { label: ylabel, size: 80, values: log ? (u, v) => v.map((t) => (t == null ? '' : t.toExponential(0))) : undefined },
  ];
  plots.push(new uPlot({
    width, height: 340, title: 'Receptance magnitude |H| (m/N)',
    scales: { x: { time: false }, y: { distr: 3 } }, series, axes: axes('|H| (m/N)', true),
  }, mag, $('plot-mag')));
  plots.push(new uPlot({
    width, height: 220, title: 'Phase (degrees)',
    scales: { x: { time: false }, y: { range: [-180, 0] } }, series, axes: axes('phase (°)', false),
  }, ph, $('plot-phase')));
}

function compute() {
  const s = state();
  $('cli').textContent = cliLine(s);
  let res, model;
  try {
    model = tv.checkModel({ preset: s.preset, ...s.set });
    const moving = isMoving(s);
    const t0 = performance.now();
    res = moving ? tv.movingReceptance(movingRequest(s)) : tv.receptance(request(s));
    const hist = s.history ? tv.history(historyRequest(s)) : null;
    const ms = performance.now() - t0;
    markBad(null);
    last = { ...res, model, state: s, history: hist };
    plot(res, model.d);
    plotHistory(hist);
    let msg = `computed ${res.f.length} frequencies × ${res.at.length} positions`;
    if (moving) msg += ` at V = ${s.speed} m/s (Green's functions to ${res.fStop.toFixed(0)} Hz, estimated error ≤ ${(res.bandError * 100).toFixed(2)} %)`;
    if (hist) msg += `; history of ${hist.t.length} steps (estimated error ≤ ${(hist.bandError * 100).toFixed(2)} % of max |w|)`;
    status(`${msg} in ${ms.toFixed(1)} ms`);
    history.replaceState(null, '', `#${encodeURIComponent(JSON.stringify(s))}`);
  } catch (e) {
    // Keep everything the user typed; name and mark the offending input.
    const msg = String(e.message || e);
    status(`error: ${msg}`, true);
    markBad(msg.split(' ')[0]);
  }
  window.trackvib.last = last;
}

let timer = null;
function schedule() {
  clearTimeout(timer);
  timer = setTimeout(compute, 250);
}

function download(name, text, type) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

async function main() {
  window.trackvib = { last: null, compute };
  await init();
  table = tv.paramTable();
  const sel = $('preset');
  for (const [name, desc] of tv.presets()) {
    const o = document.createElement('option');
    o.value = name;
    o.textContent = name;
    o.title = desc;
    sel.append(o);
  }
  buildForm();
  loadPreset('mazilu2010');
  if (location.hash.length > 1) {
    try { applyState(JSON.parse(decodeURIComponent(location.hash.slice(1)))); } catch { /* ignore a bad link */ }
  }
  sel.addEventListener('change', () => { loadPreset(sel.value); compute(); });
  $('reset').addEventListener('click', () => { loadPreset(sel.value); compute(); });
  for (const id of ['fmin', 'fmax', 'df', 'at', 'bays', 'speed', 'hf', 'hT', 'hx0', 'hp0']) $(id).addEventListener('input', schedule);
  $('show-history').addEventListener('change', compute);
  $('method').addEventListener('change', () => { $('bays').disabled = $('method').value !== 'finite'; compute(); });
  // Exports come from the module (the same CSV as the command line), for the last computed state.
  const exportCsv = (name, make) => {
    if (!last) return;
    try { download(name, make(last.state), 'text/csv'); } catch (e) { status(`error: ${e.message}`, true); }
  };
  $('csv').addEventListener('click', () => exportCsv('trackvib-receptance.csv', (s) => (isMoving(s)
    ? tv.movingCsv(movingRequest(s)) : tv.receptanceCsv(request(s)))));
  $('hcsv').addEventListener('click', () => {
    if (!(last && last.history)) { status('tick "loading-point time history" first', true); return; }
    exportCsv('trackvib-history.csv', (s) => tv.historyCsv(historyRequest(s)));
  });
  $('json').addEventListener('click', () => {
    try {
      const m = tv.checkModel({ preset: $('preset').value, ...overrides() });
      download('trackvib-model.json', JSON.stringify(m, null, 2) + '\n', 'application/json');
    } catch (e) { status(`error: ${e.message}`, true); }
  });
  $('import').addEventListener('change', async (ev) => {
    const file = ev.target.files[0];
    if (!file) return;
    try {
      const m = tv.checkModel(JSON.parse(await file.text()));
      for (const p of table) $(`p-${p.name}`).value = fmt(m[p.name]);
      compute();
    } catch (e) { status(`error in ${file.name}: ${e.message}`, true); }
  });
  $('share').addEventListener('click', async () => {
    const url = `${location.origin}${location.pathname}#${encodeURIComponent(JSON.stringify(state()))}`;
    try { await navigator.clipboard.writeText(url); status('share link copied'); } catch { status(url); }
  });
  window.addEventListener('resize', () => last && (plot(last, last.model.d), plotHistory(last.history)));
  compute();
}

main().catch((e) => status(`cannot start the solver: ${e.message || e}`, true));
