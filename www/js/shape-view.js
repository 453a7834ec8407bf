// The Shape view's picture, loaded only when that view opens: the track drawn at its own
// positions, with the rail, every semi-sleeper and every ballast mass moved by its own
// displacement Re{H e^{iωt}} (m/N per newton of the load, down positive, the module's e^{iωt}
// convention), the pad and the ballast as springs between them and the subgrade's spring and
// dashpot below. Animated in slow motion (one cycle of the load in a few seconds) with play,
// pause, step and speed; a frequency slider that snaps to the receptance's notable frequencies
// while dragged; PNG of the frame and a WebM video of two cycles. No physics here: every
// displacement is the module's `shape`.
import { card, eng, frame, niceTicks, palette, uPlot } from './plots.js';
import { fitCanvas, frameLoop, picturePng, recordCanvas } from './picture.js';

const css = (name) => getComputedStyle(document.documentElement).getPropertyValue(name).trim();
const TAU = 2 * Math.PI;
const PERIODS = [4, 2, 1]; // seconds per shown cycle

// Kept across redraws (a resize, a new frequency): the phase, the speed and a pause.
const kept = { phase: 0, period: 2, paused: null };

/// The value at phase φ of a complex amplitude: Re{(re + i im) e^{iφ}}.
const at = (re, im, phi) => re * Math.cos(phi) - im * Math.sin(phi);

function spring(c, x, y0, y1, w, turns = 4) {
  const n = 2 * turns;
  const lead = (y1 - y0) * 0.15;
  c.beginPath();
  c.moveTo(x, y0);
  c.lineTo(x, y0 + lead);
  for (let i = 1; i <= n; i++) c.lineTo(x + (i % 2 ? w : -w) / 2, y0 + lead + ((y1 - y0 - 2 * lead) * (i - 0.5)) / n);
  c.lineTo(x, y1 - lead);
  c.lineTo(x, y1);
  c.stroke();
}

function dashpot(c, x, y0, y1, w) {
  const mid = (y0 + y1) / 2;
  c.beginPath();
  c.moveTo(x, y0);
  c.lineTo(x, mid - 2);
  c.moveTo(x - w / 2, mid - 2);
  c.lineTo(x + w / 2, mid - 2); // the piston
  c.moveTo(x - w / 2 - 2, mid - 7);
  c.lineTo(x - w / 2 - 2, mid + 5);
  c.lineTo(x + w / 2 + 2, mid + 5);
  c.lineTo(x + w / 2 + 2, mid - 7); // the cylinder
  c.moveTo(x, mid + 5);
  c.lineTo(x, y1);
  c.stroke();
}

/// Where things go in a drawing of `width` × `height` CSS px: rest lines, the amplitude scale.
function layout(s, width, height) {
  const big = document.body.classList.contains('big');
  const pad = { l: big ? 96 : 74, r: 14 };
  const from = s.x[0];
  const to = s.x[s.x.length - 1];
  const px = (x) => pad.l + ((x - from) / (to - from)) * (width - pad.l - pad.r);
  const bay = s.sleeperX.length > 1 ? px(s.sleeperX[1]) - px(s.sleeperX[0]) : (width - pad.l - pad.r) / 10;
  let amax = s.amax || 0; // frames of a moving load share one scale
  for (const [re, im] of s.amax ? [] : [[s.wRe, s.wIm], [s.sleeperRe, s.sleeperIm], [s.ballastRe, s.ballastIm]]) {
    for (let i = 0; i < re.length; i++) amax = Math.max(amax, Math.hypot(re[i], im[i]));
  }
  const amp = 0.12 * height; // px for the largest amplitude
  return {
    big, pad, px, bay, amax, amp, scale: amax > 0 ? amp / amax : 0,
    rail: 0.26 * height, sleeper: 0.55 * height, ballast: 0.74 * height, ground: 0.9 * height,
    font: `${big ? 15 : 11}px system-ui, sans-serif`,
  };
}

/// The theme's colours, read once per picture (reading them in every frame would make the
/// browser recompute the page's style whenever an input had changed).
const theme = () => {
  const fg = css('--fg');
  return { fg, muted: css('--muted') || fg, panel: css('--panel') || css('--bg'), bg: css('--bg'), colors: palette() };
};

/// One frame at phase `phi` on a 2-d context already scaled to CSS px, in theme `t`.
function paint(c, s, width, height, phi, t) {
  const g = layout(s, width, height);
  const { fg, muted, colors } = t;
  c.fillStyle = t.panel;
  c.fillRect(0, 0, width, height);
  c.font = g.font;
  c.lineWidth = 1;
  c.lineJoin = 'round';
  // The subgrade's surface.
  c.strokeStyle = muted;
  c.beginPath();
  c.moveTo(g.pad.l - 6, g.ground);
  c.lineTo(width - g.pad.r, g.ground);
  for (let x = g.pad.l; x < width - g.pad.r; x += 10) { c.moveTo(x, g.ground); c.lineTo(x - 6, g.ground + 6); }
  c.stroke();
  const hs = 0.055 * height;
  const hb = 0.06 * height;
  const sw = Math.min(0.42 * g.bay, 46);
  s.sleeperX.forEach((xs, n) => {
    const x = g.px(xs);
    const z = g.sleeper + g.scale * at(s.sleeperRe[n], s.sleeperIm[n], phi);
    const u = g.ballast + g.scale * at(s.ballastRe[n], s.ballastIm[n], phi);
    const w = g.rail + g.scale * at(s.railRe[n], s.railIm[n], phi);
    c.strokeStyle = muted;
    spring(c, x - 7, u + hb / 2, g.ground, 8, 3); // subgrade: spring beside a dashpot
    dashpot(c, x + 7, u + hb / 2, g.ground, 6);
    spring(c, x, z + hs / 2, u - hb / 2, 10); // ballast stiffness
    spring(c, x, w + 3, z - hs / 2, 10); // rail pad
    c.fillStyle = colors[2];
    c.beginPath(); // the ballast mass under this semi-sleeper
    c.moveTo(x - 0.3 * g.bay, u + hb / 2);
    c.lineTo(x + 0.3 * g.bay, u + hb / 2);
    c.lineTo(x + sw / 2, u - hb / 2);
    c.lineTo(x - sw / 2, u - hb / 2);
    c.closePath();
    c.globalAlpha = 0.55;
    c.fill();
    c.globalAlpha = 1;
    c.fillStyle = colors[1];
    c.fillRect(x - sw / 2, z - hs / 2, sw, hs);
  });
  // The amplitude's envelope ±|w| about the rail's rest line (a harmonic load) or the
  // reference (a moving load's static bowl), then the rail.
  c.strokeStyle = muted;
  c.setLineDash([3, 3]);
  const dashed = s.reference ? [s.reference] : s.f === 0 ? [] : [1, -1].map((sign) => s.wRe.map((r, i) => sign * Math.hypot(r, s.wIm[i])));
  for (const line of dashed) {
    c.beginPath();
    s.x.forEach((x, i) => c.lineTo(g.px(x), g.rail + g.scale * line[i]));
    c.stroke();
  }
  c.setLineDash([]);
  c.strokeStyle = colors[0];
  c.lineWidth = g.big ? 6 : 5;
  c.beginPath();
  s.x.forEach((x, i) => c.lineTo(g.px(x), g.rail + g.scale * at(s.wRe[i], s.wIm[i], phi)));
  c.stroke();
  drawLoad(c, s, g, phi, colors[3]);
  drawAxes(c, s, g, width, fg);
  c.fillStyle = fg;
  c.textAlign = 'left';
  const stat = s.f === 0;
  c.fillText(s.caption ?? (stat ? 'f = 0 Hz: the static deflection bowl under 1 N' : `f = ${eng(s.f, 5)} Hz · ωt = ${Math.round((((phi % TAU) + TAU) % TAU) * 180 / Math.PI)}°`), g.pad.l, 14);
  c.textAlign = 'right';
  c.fillStyle = muted;
  const aside = s.aside ?? (stat ? '' : `1 cycle (${eng(1e3 / s.f, 3)} ms) shown in ${kept.period} s`);
  if (width >= 560) c.fillText(aside, width - g.pad.r, 14);
}

/// The load's arrow at ξ: F(t) = cos ωt newtons, down when positive (a constant 1 N at f = 0).
function drawLoad(c, s, g, phi, color) {
  const x = g.px(s.source);
  const f = s.f === 0 ? 1 : Math.cos(phi);
  const len = 0.1 * (g.sleeper - g.rail) * 2.2 * f;
  let i = 0;
  while (i < s.x.length - 1 && s.x[i + 1] <= s.source) i++;
  const y = g.rail + g.scale * at(s.wRe[i], s.wIm[i], phi) - 4;
  c.strokeStyle = color;
  c.fillStyle = color;
  c.lineWidth = 3;
  c.beginPath();
  c.moveTo(x, y - Math.abs(len) - 4);
  c.lineTo(x, y);
  c.stroke();
  const tip = len >= 0 ? y : y - Math.abs(len) - 4; // the head points the way the force does
  const dir = len >= 0 ? 1 : -1;
  c.beginPath();
  c.moveTo(x, tip + dir * 2);
  c.lineTo(x - 6, tip - dir * 8);
  c.lineTo(x + 6, tip - dir * 8);
  c.closePath();
  c.fill();
  c.lineWidth = 1;
  c.textAlign = 'left';
  c.fillText(s.f === 0 ? 'F = 1 N' : `F = cos ωt = ${f.toFixed(2)} N`, x + 8, g.rail - g.amp - 6);
}

/// The amplitude axis (m/N, about the rail's rest line) and the sleepers' positions.
function drawAxes(c, s, g, width, fg) {
  c.strokeStyle = fg;
  c.fillStyle = fg;
  c.lineWidth = 1;
  const ax = g.pad.l - 10;
  c.beginPath();
  c.moveTo(ax, g.rail - g.amp);
  c.lineTo(ax, g.rail + g.amp);
  c.stroke();
  c.textAlign = 'right';
  for (const v of niceTicks(-g.amax, g.amax, 4)) {
    const y = g.rail + g.scale * v;
    c.fillRect(ax - 4, y, 4, 1);
    c.fillText(eng(v, 2), ax - 6, y + 4);
  }
  c.save();
  c.translate(12, g.rail);
  c.rotate(-Math.PI / 2);
  c.textAlign = 'center';
  c.fillText('w (m/N), down +', 0, 0);
  c.restore();
  c.textAlign = 'center';
  const every = Math.max(1, Math.ceil(48 / g.bay));
  s.sleeperX.forEach((xs, n) => {
    if (n % every) return;
    c.fillText(`${Number(xs.toFixed(3))}`, g.px(xs), g.ground + 20);
  });
  c.textAlign = 'left';
  c.fillText('x (m)', 4, g.ground + 20);
}

function control(tag, props, text) {
  const el = document.createElement(tag);
  Object.assign(el, props);
  if (text) el.textContent = text;
  return el;
}

/// The animated picture as a plot card. spec: {id, title, shape, alt (text alternative),
/// snaps: [{f, label}], fmax, onFrequency(f) (the slider and the snap buttons)} for a
/// harmonic load, animated in its phase; or {id, title, frames: [shape-like frame], alt} for a
/// moving load, animated through its frames (one bay of travel per shown period).
/// Returns the card's interface (toCsv, toPng, toVideo, update, destroy, frames, …).
export function shapeAnimation(parent, spec) {
  const film = spec.frames || null;
  const { fig, csvBtn, pngBtn, printBtn } = frame(parent, spec.id, spec.title);
  const videoBtn = control('button', { type: 'button', className: 'video', title: 'Download two cycles of the animation as a WebM video' }, 'WebM');
  fig.querySelector('.tools').append(videoBtn);
  const canvas = control('canvas', { className: 'shape-canvas' });
  canvas.setAttribute('role', 'img');
  const bar = control('div', { className: 'anim-controls' });
  const play = control('button', { type: 'button', className: 'play' });
  const step = control('button', { type: 'button', className: 'step', title: film ? 'One frame on' : 'One twelfth of a cycle on (30°)' }, 'Step');
  const speed = control('select', { className: 'speed', title: film ? 'Seconds per bay the load crosses' : 'Seconds per shown cycle' });
  const speedLabel = control('label', {}, 'speed ');
  speedLabel.append(speed);
  for (const p of PERIODS) speed.append(control('option', { value: String(p) }, `${p} s per ${film ? 'bay' : 'cycle'}`));
  speed.value = String(kept.period);
  const slider = control('input', { type: 'range', min: '0', max: String(spec.fmax), step: '1', className: 'freq-slider' });
  slider.setAttribute('aria-label', 'Frequency (Hz)');
  const snaps = control('span', { className: 'snaps' });
  for (const sn of spec.snaps || []) {
    const b = control('button', { type: 'button', title: `Show the shape at ${sn.label}` }, sn.label);
    b.addEventListener('click', () => spec.onFrequency(sn.f));
    snaps.append(b);
  }
  const label = control('label', { className: 'slider' }, 'f ');
  const shown = control('output');
  label.append(slider, shown);
  bar.append(play, step, speedLabel, ...(film ? [] : [label, snaps]));
  const note = control('p', { className: 'features' });
  fig.append(canvas, bar, note);

  let shape = film ? film[0] : spec.shape;
  // What is drawn now: the harmonic shape at the phase, or the moving load's frame.
  const current = () => (film ? film[Math.min(film.length - 1, Math.floor((kept.phase / TAU) * film.length))] : shape);
  const phiNow = () => (film ? 0 : kept.phase);
  const look = theme();
  const reduced = matchMedia('(prefers-reduced-motion: reduce)').matches;
  let width = 0;
  let height = 0;
  const size = () => { ({ width, height } = fitCanvas(canvas, fig, parent, [230, 360, 0.38])); };
  size();
  const render = () => {
    const c = canvas.getContext('2d');
    const dpr = devicePixelRatio || 1;
    c.setTransform(dpr, 0, 0, dpr, 0, 0);
    paint(c, current(), width, height, phiNow(), look);
  };

  // The loop: the phase advances with the display's frames.
  const loop = frameLoop((ms) => { kept.phase = (kept.phase + (TAU * ms) / (1000 * kept.period)) % TAU; }, render);
  const moving = loop.running;
  const setPlay = (on) => {
    const can = film ? film.length > 1 : shape.f > 0;
    if (on && can) loop.start();
    else loop.stop();
    play.textContent = moving() ? 'Pause' : 'Play';
    play.setAttribute('aria-pressed', String(moving()));
    play.disabled = step.disabled = videoBtn.disabled = !can;
    play.title = can ? 'Play or pause the animation (Space when focused)' : 'A static load: nothing moves';
  };
  play.addEventListener('click', () => { kept.paused = moving(); setPlay(!moving()); });
  step.addEventListener('click', () => { kept.paused = true; setPlay(false); kept.phase = (kept.phase + TAU / (film ? film.length : 12)) % TAU; render(); });
  speed.addEventListener('change', () => { kept.period = Number(speed.value); if (!moving()) render(); });
  // While dragged the slider snaps to a notable frequency within 1 % of its range (the keys
  // step by 1 Hz without snapping, so that every frequency stays reachable).
  let dragging = false;
  slider.addEventListener('pointerdown', () => { dragging = true; });
  slider.addEventListener('pointerup', () => { dragging = false; });
  slider.addEventListener('input', () => {
    let f = Number(slider.value);
    const near = dragging && spec.snaps.find((sn) => Math.abs(sn.f - f) < 0.01 * spec.fmax);
    if (near) f = near.f;
    spec.onFrequency(f);
  });

  const update = (s, alt) => {
    shape = s;
    slider.value = String(s.f);
    shown.textContent = `${eng(s.f, 5)} Hz`;
    canvas.setAttribute('aria-label', alt);
    note.textContent = alt;
    if (s.f === 0 && !film) kept.phase = 0;
    // Reduced motion: a still at the load point's largest displacement (a moving load's
    // first frame), with a play button.
    if (film && reduced && kept.paused === null) kept.phase = 0;
    else if (reduced && kept.paused === null) {
      let i = 0;
      while (i < s.x.length - 1 && s.x[i + 1] <= s.source) i++;
      kept.phase = -Math.atan2(s.wIm[i], s.wRe[i]);
    }
    setPlay(!(kept.paused ?? reduced));
    render();
  };
  update(shape, spec.alt);

  const toCsv = () => {
    if (film) {
      const rows = ['frame,load_m,x_m,part,w_m_per_n'];
      film.forEach((f, k) => {
        f.x.forEach((x, i) => rows.push(`${k},${f.source},${x},rail,${f.wRe[i]}`));
        f.sleeperX.forEach((x, n) => rows.push(`${k},${f.source},${x},sleeper,${f.sleeperRe[n]}`, `${k},${f.source},${x},ballast,${f.ballastRe[n]}`));
      });
      return `${rows.join('\n')}\n`;
    }
    const rows = ['x_m,part,re_m_per_n,im_m_per_n'];
    shape.x.forEach((x, i) => rows.push(`${x},rail,${shape.wRe[i]},${shape.wIm[i]}`));
    shape.sleeperX.forEach((x, n) => {
      rows.push(`${x},rail_at_sleeper,${shape.railRe[n]},${shape.railIm[n]}`);
      rows.push(`${x},sleeper,${shape.sleeperRe[n]},${shape.sleeperIm[n]}`);
      rows.push(`${x},ballast,${shape.ballastRe[n]},${shape.ballastIm[n]}`);
    });
    return `${rows.join('\n')}\n`;
  };
  /// The frame on screen, `k` times larger, with the title and `footer` lines below.
  const toPng = (footer = [], k = 1) => picturePng({ width, height, title: spec.title, look, draw: (c) => paint(c, current(), width, height, phiNow(), look) }, footer, k);
  /// Two cycles (two bays) of the animation recorded from the canvas.
  const toVideo = () => recordCanvas(canvas, 2000 * kept.period, () => {
    const was = moving();
    kept.phase = 0;
    setPlay(true);
    return () => { if (!was) setPlay(false); };
  });
  const destroy = () => { loop.stop(); fig.remove(); };
  return {
    fig, spec, csvBtn, pngBtn, printBtn, videoBtn, canvas, toCsv, toPng, toVideo, update, destroy,
    frames: loop.times, playing: moving, phase: () => kept.phase, shape: () => shape,
    resize: () => { size(); render(); },
  };
}

// ---- the view: the picture, the amplitude and phase along x, the text alternative ----------

const mags = (re, im) => Array.from(re, (r, i) => Math.hypot(r, im[i]));
const nearest = (xs, x) => xs.reduce((best, v, i) => (Math.abs(v - x) < Math.abs(xs[best] - x) ? i : best), 0);

/// What the picture shows, in words and numbers (the canvas's text alternative).
function describe(s) {
  const w = mags(s.wRe, s.wIm);
  const i0 = nearest(s.x, s.source);
  const top = w.indexOf(Math.max(...w));
  const above = Math.max(...mags(s.railRe, s.railIm));
  const phase = (Math.atan2(s.wIm[i0], s.wRe[i0]) * 180) / Math.PI;
  const what = s.f === 0 ? 'Static deflection under 1 N' : `At ${eng(s.f, 5)} Hz, per newton of the load`;
  return `${what} at ξ = ${s.source} m: the rail there moves ${eng(w[i0])} m/N`
    + `${s.f === 0 ? '' : ` (phase ${phase.toFixed(0)}°)`}; the largest rail amplitude is ${eng(w[top])} m/N at x = ${Number(s.x[top].toFixed(3))} m; `
    + `above the sleepers at most ${eng(above)} m/N (${((100 * above) / w[i0]).toFixed(1)} % of the load point's); `
    + `the semi-sleepers at most ${eng(Math.max(...mags(s.sleeperRe, s.sleeperIm)))} m/N, the ballast masses ${eng(Math.max(...mags(s.ballastRe, s.ballastIm)))} m/N `
    + `(${s.sleeperX.length} sleepers, x from ${Number(s.x[0].toFixed(3))} to ${Number(s.x[s.x.length - 1].toFixed(3))} m; every part on the same scale about its own rest position).`;
}

/// The slider's snap points: the static case and the notable frequencies of the load point's
/// receptance (found by the module).
function snapsOf(ctx, r) {
  const f = Float64Array.from(r.f);
  const found = ctx.tv.notable(f, Float64Array.from(mags(r.re[0], r.im[0])), ctx.fpp, 2);
  return [{ f: 0, label: 'static' }, ...found.map((x) => ({ f: Number(x.f.toFixed(1)), label: `${x.kind} ${x.f.toFixed(0)} Hz` }))];
}

/// The phase of the rail along x, unwrapped from the left and shifted so that the load
/// point's lies in (−180°, 180°]: a travelling wave is a slope, a standing wave steps by 180°.
function unwrapped(s) {
  const out = [];
  let prev = null;
  let turn = 0;
  s.x.forEach((_, i) => {
    const p = (Math.atan2(s.wIm[i], s.wRe[i]) * 180) / Math.PI;
    if (prev !== null) turn += Math.round((prev - p) / 360);
    prev = p;
    out.push(p + 360 * turn);
  });
  const at0 = out[nearest(s.x, s.source)];
  const shift = 360 * Math.round(-at0 / 360);
  return out.map((v) => v + shift);
}

/// The two plots along x: their x, their series and the amplitude plot's title.
function alongX(s) {
  const joined = uPlot.join([[Array.from(s.x), mags(s.wRe, s.wIm)], [Array.from(s.sleeperX), mags(s.sleeperRe, s.sleeperIm)], [Array.from(s.sleeperX), mags(s.ballastRe, s.ballastIm)]]);
  return { joined, phase: unwrapped(s), title: `Amplitude along the track at ${eng(s.f, 5)} Hz` };
}

function cards(ctx, s) {
  const { joined, phase, title } = alongX(s);
  const c = ctx.colors;
  return [
    card(ctx.root, {
      id: 'shape-amplitude', title, xLabel: 'x (m)', yLabel: '|w| (m/N)', x: joined[0],
      series: [
        { label: 'rail |w|', y: joined[1], color: c[0] },
        { label: 'semi-sleeper |z|', y: joined[2], color: c[1], points: true },
        { label: 'ballast |u|', y: joined[3], color: c[2], points: true },
      ],
      csvHeader: ['x_m', 'rail_abs_m_per_n', 'sleeper_abs_m_per_n', 'ballast_abs_m_per_n'], heightScale: 0.7,
    }),
    card(ctx.root, {
      id: 'shape-phase', title: 'Phase of the rail along the track (unwrapped)', xLabel: 'x (m)', yLabel: 'phase (°)', x: Array.from(s.x),
      series: [{ label: 'rail', y: phase, color: c[0] }], csvHeader: ['x_m', 'phase_deg'], heightScale: 0.6,
    }),
  ];
}

// ---- a moving load: its frames, in the track's frame or the load's ----------------------------

/// The picture's frames of a moving load `m` (the module's movingShape): in the track's frame
/// (the load moves) or the load's (the track moves past it, the window ±bays·d about the
/// load), each with the same load standing where it is (dashed, the module's shape): for a
/// constant load its static bowl, for a harmonic one cos(Ω t) its steady shape at that time,
/// Re{H(x, X, f) e^{iΩt}}.
function movingFrames(ctx, m, inLoadFrame) {
  const half = Math.trunc(Number(ctx.s.shb)) * ctx.d;
  const atSleeper = Array.from(m.sleeperX, (xs) => nearest(m.x, xs));
  const frames = Array.from(m.load, (X, k) => {
    const keep = (x) => !inLoadFrame || Math.abs(x - X) <= half + 1e-9;
    const idx = [...m.x.keys()].filter((i) => keep(m.x[i]));
    const sl = [...m.sleeperX.keys()].filter((n) => keep(m.sleeperX[n]));
    const shift = inLoadFrame ? X : 0;
    const zeros = (n) => new Array(n).fill(0);
    const still = ctx.tv.shape({ model: ctx.model, freq: m.freq, source: X, from: m.x[idx[0]], to: m.x[idx[idx.length - 1]], points: idx.length });
    const [c, s] = [Math.cos(2 * Math.PI * m.freq * m.t[k]), Math.sin(2 * Math.PI * m.freq * m.t[k])];
    return {
      f: 0, source: X - shift, x: idx.map((i) => m.x[i] - shift), wRe: idx.map((i) => m.w[k][i]), wIm: zeros(idx.length),
      sleeperX: sl.map((n) => m.sleeperX[n] - shift), railRe: sl.map((n) => m.w[k][atSleeper[n]]), railIm: zeros(sl.length),
      sleeperRe: sl.map((n) => m.z[k][n]), sleeperIm: zeros(sl.length), ballastRe: sl.map((n) => m.u[k][n]), ballastIm: zeros(sl.length),
      reference: Array.from(still.wRe, (re, i) => re * c - still.wIm[i] * s),
      caption: `V = ${m.speed} m/s${m.freq > 0 ? ` · ${m.freq} Hz` : ''} · the load at x = ${X.toFixed(3)} m${inLoadFrame ? ' (the track moves past it)' : ''}`,
      aside: 'dashed: the same load standing there',
    };
  });
  const amax = Math.max(...frames.flatMap((f) => [...f.wRe, ...f.sleeperRe, ...f.ballastRe, ...f.reference].map(Math.abs)));
  for (const f of frames) f.amax = amax;
  return frames;
}

/// Where the bowl is deepest relative to the load (the parabola through the deepest drawn point
/// and its neighbours), m: negative behind.
function deepest(f) {
  const w = f.wRe;
  const i = Math.min(w.length - 2, Math.max(1, w.indexOf(Math.max(...w))));
  const h = f.x[i + 1] - f.x[i];
  return f.x[i] + (0.5 * h * (w[i - 1] - w[i + 1])) / (w[i - 1] - 2 * w[i] + w[i + 1]) - f.source;
}

function describeMoving(m, frames) {
  if (m.freq > 0) return describeMovingHarmonic(m, frames);
  const lags = frames.map(deepest);
  const mean = lags.reduce((a, b) => a + b, 0) / lags.length;
  const top = Math.max(...frames.flatMap((f) => f.wRe));
  const still = Math.max(...frames.flatMap((f) => f.reference));
  return `A 1 N load moving at ${m.speed} m/s crosses a bay in ${frames.length} frames: the rail deflects at most ${eng(top)} m/N, ${Math.abs((100 * (top - still)) / still).toFixed(1)} % ${top < still ? 'less' : 'more'} than under the same load standing (${eng(still)} m/N); `
    + `the bowl is deepest ${Math.abs(1e3 * mean).toFixed(0)} mm ${mean < 0 ? 'behind' : 'ahead of'} the load on average (${(1e3 * Math.min(...lags)).toFixed(0)} … ${(1e3 * Math.max(...lags)).toFixed(0)} mm over the bay; the standing load's bowl, dashed, is centred under it). `
    + `Green's functions band-limit error ≤ ${(100 * m.bandError).toFixed(2)} % of the largest deflection.`;
}

/// A harmonic moving load's text alternative: its largest deflection moving and standing.
function describeMovingHarmonic(m, frames) {
  const top = Math.max(...frames.flatMap((f) => f.wRe.map(Math.abs)));
  const still = Math.max(...frames.flatMap((f) => f.reference.map(Math.abs)));
  return `A 1 N load of ${m.freq} Hz (cos 2πft) moving at ${m.speed} m/s, ${frames.length} frames over a bay: the rail deflects at most ${eng(top)} m/N, the same load standing at its place at most ${eng(still)} m/N (dashed). `
    + `Green's functions band-limit error ≤ ${(100 * m.bandError).toFixed(2)} % of the largest deflection.`;
}

function renderMoving(ctx, m) {
  const frames = movingFrames(ctx, m, ctx.s.shfr === 'load');
  const first = ctx.s.shfr === 'load' ? frames[0] : movingFrames(ctx, m, true)[0];
  const load = m.freq > 0 ? `1 N load of ${m.freq} Hz` : '1 N load';
  const anim = shapeAnimation(ctx.root, { id: 'shape', title: `The track around a ${load} moving at ${m.speed} m/s`, frames, alt: describeMoving(m, frames) });
  return [anim, card(ctx.root, {
    id: 'shape-moving', title: 'The rail around the load: moving and standing (the load above a sleeper)', xLabel: 'x − load (m)', yLabel: 'w (m/N)', x: first.x,
    series: [{ label: `moving at ${m.speed} m/s`, y: first.wRe, color: ctx.colors[0] }, { label: 'standing', y: first.reference, color: ctx.colors[4], dash: [5, 3] }],
    csvHeader: ['x_minus_load_m', 'w_moving_m_per_n', 'w_standing_m_per_n'], heightScale: 0.7,
  })];
}

/// The view's plots for [shape, the load point's receptance] (a harmonic load) or [the
/// moving load's frames].
export function render(ctx, [s, r]) {
  if (ctx.s.shm !== 'harmonic') return renderMoving(ctx, s);
  const anim = shapeAnimation(ctx.root, {
    id: 'shape', title: `Deflection shape under a unit harmonic load at ξ = ${s.source} m`, shape: s, alt: describe(s),
    snaps: snapsOf(ctx, r), fmax: Math.max(2000, Math.ceil(s.f)), onFrequency: ctx.onFrequency,
  });
  return [anim, ...cards(ctx, s)];
}

/// A new frequency from the slider or a snap button: the shape computed on the main thread
/// (`request` is the view's request at that frequency); the picture and the two plots along x
/// keep their places and take the new data. → the shape.
export function live(ctx, request, [anim, amplitude, phasePlot]) {
  const s = ctx.tv.shape(request);
  anim.update(s, describe(s));
  const { joined, phase, title } = alongX(s);
  amplitude.update(joined[0], joined.slice(1), title);
  phasePlot.update(Array.from(s.x), [phase]);
  return s;
}
