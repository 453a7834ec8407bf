// The model diagram: one drawing of the paper's track (its Fig. 1: the Timoshenko rail on a
// support every d, each support a three-directional rail pad, a semi-sleeper, a ballast mass
// with longitudinal and rotational resistance and a Kelvin–Voigt subgrade with a Maxwell branch)
// on which every parameter of the model sits at its element. `diagramSvg` is plain text (no
// DOM: scripts/diagram.mjs writes the same drawing, coloured, to docs/model-diagram.svg); `attachDiagram`
// makes its parts name their parameters and open them in the form.

/// The model's parts: where each sits (an SVG group drawn by `drawings`), what it is and the
/// parameters it holds (the parameter table's names; every one in exactly one part).
export const PARTS = [
  { id: 'rail', what: 'the rail: a Timoshenko beam, infinite, with a support every d', params: ['m', 'S', 'I', 'rho', 'E', 'G', 'kappa', 'h', 'd', 'eta_rail'] },
  { id: 'pad', what: 'the rail pad: vertical, longitudinal (at the rail foot, h below the neutral fibre) and rotational Kelvin–Voigt elements', params: ['kr', 'cr', 'kx', 'cx', 'ka', 'ca', 'eta_kr', 'eta_kx', 'eta_ka'] },
  { id: 'sleeper', what: 'the semi-sleeper: a rigid block (longitudinal, vertical and rotational motion), the pad h₁ above its centroid', params: ['Ms', 'Js', 'h1'] },
  { id: 'ballast', what: 'the ballast: a vibrating mass under the sleeper on the vertical kb/cb, and the longitudinal and rotational resistance it offers the sleeper', params: ['Mb', 'kb', 'cb', 'kl', 'cl', 'kbeta', 'cbeta', 'eta_kb', 'eta_kl', 'eta_kbeta'] },
  { id: 'subgrade', what: 'the subgrade: a Kelvin–Voigt element ks ∥ cs beside a Maxwell branch ks1 in series with cs1', params: ['ks', 'cs', 'ks1', 'cs1', 'eta_ks', 'eta_ks1'] },
];
/// Parameters of the whole model rather than one element.
export const GLOBAL = ['f_eta'];

const sub = (base, s) => `${base}<tspan class="sub" dy="3">${s}</tspan><tspan dy="-3"> </tspan>`;

function spring(x, y0, y1, w = 12, turns = 4) {
  const n = 2 * turns;
  const lead = (y1 - y0) * 0.15;
  let d = `M${x} ${y0}L${x} ${y0 + lead}`;
  for (let i = 1; i <= n; i++) d += `L${x + (i % 2 ? w : -w) / 2} ${y0 + lead + ((y1 - y0 - 2 * lead) * (i - 0.5)) / n}`;
  return `<path class="line" d="${d}L${x} ${y1 - lead}L${x} ${y1}"/>`;
}

function hspring(y, x0, x1, h = 10, turns = 3) {
  const n = 2 * turns;
  const lead = (x1 - x0) * 0.15;
  let d = `M${x0} ${y}L${x0 + lead} ${y}`;
  for (let i = 1; i <= n; i++) d += `L${x0 + lead + ((x1 - x0 - 2 * lead) * (i - 0.5)) / n} ${y + (i % 2 ? h : -h) / 2}`;
  return `<path class="line" d="${d}L${x1 - lead} ${y}L${x1} ${y}"/>`;
}

function dashpot(x, y0, y1, w = 10) {
  const m = (y0 + y1) / 2;
  return `<path class="line" d="M${x} ${y0}L${x} ${m - 3}M${x - w / 2} ${m - 3}L${x + w / 2} ${m - 3}M${x - w / 2 - 3} ${m - 9}L${x - w / 2 - 3} ${m + 5}L${x + w / 2 + 3} ${m + 5}L${x + w / 2 + 3} ${m - 9}M${x} ${m + 5}L${x} ${y1}"/>`;
}

/// A rotational spring: a spiral about (x, y).
const coil = (x, y, r = 9) => `<path class="line" d="M${x} ${y}m${r} 0a${r} ${r} 0 1 1 -${r} -${r}a${r * 0.6} ${r * 0.6} 0 1 1 ${r * 0.6} ${r * 0.6}"/>`;

const text = (x, y, body, cls = 'label', anchor = 'start') => `<text class="${cls}" x="${x}" y="${y}" text-anchor="${anchor}">${body}</text>`;

/// One support at x (labels only on the first: the others are the same).
function support(x, labels) {
  const L = (...a) => (labels ? text(...a) : '');
  return {
    pad: `${spring(x - 14, 92, 136)}${dashpot(x + 14, 92, 136)}${hspring(96, x + 36, x + 62, 8)}<path class="line" d="M${x + 30} 92L${x + 36} 96M${x + 62} 96L${x + 62} 138"/>${coil(x - 44, 112)}`
      + L(x + 68, 100, `${sub('k', 'x')}, ${sub('c', 'x')}`) + L(x - 118, 124, `${sub('k', 'z')}, ${sub('c', 'z')}`) + L(x - 118, 106, `${sub('k', 'α')}, ${sub('c', 'α')}`),
    sleeper: `<rect class="sleeper-fill" x="${x - 48}" y="136" width="96" height="34" rx="3"/><circle class="line" cx="${x}" cy="153" r="2.5"/>`
      + L(x + 56, 160, `${sub('M', 's')}, ${sub('J', 's')}, ${sub('h', '1')}`),
    ballast: `${spring(x - 14, 170, 214)}${dashpot(x + 14, 170, 214)}<path class="ballast-fill" d="M${x - 70} 250L${x + 70} 250L${x + 46} 214L${x - 46} 214Z"/>`
      + `${hspring(153, x - 92, x - 48, 8)}<path class="line" d="M${x - 92} 140L${x - 92} 166"/>${coil(x, 186, 7)}`
      + L(x + 54, 196, `${sub('k', 'b')}, ${sub('c', 'b')}`) + L(x + 76, 240, sub('M', 'b')) + L(x - 160, 150, `${sub('k', 'l')}, ${sub('c', 'l')}`) + L(x - 160, 190, `${sub('k', 'β')}, ${sub('c', 'β')}`),
    subgrade: `${spring(x - 40, 250, 330)}${dashpot(x - 14, 250, 330)}<path class="line" d="M${x + 24} 250L${x + 24} 262"/>${spring(x + 24, 262, 296, 12, 3)}${dashpot(x + 24, 296, 330)}`
      + L(x + 40, 284, `${sub('k', 's1')}`) + L(x + 40, 318, `${sub('c', 's1')} (Maxwell)`) + L(x - 130, 292, `${sub('k', 's')}, ${sub('c', 's')}`),
  };
}

/// The drawing: two supports d apart under the rail (labels on the first). `style` (a
/// `<style>` element) colours it for a file on its own; the page colours it from its style
/// sheet, as its Content-Security-Policy requires.
export function diagramSvg({ style = '' } = {}) {
  const [a, b] = [support(170, true), support(400, false)]; // the second cut by the frame's edge
  const ground = `<path class="ground" d="M4 330L420 330${Array.from({ length: 21 }, (_, i) => `M${14 + 20 * i} 330l-10 10`).join('')}"/>`;
  // Each part answers the pointer over its whole band of the drawing (its lines are thin).
  const bands = { rail: [24, 94], pad: [94, 136], sleeper: [136, 170], ballast: [170, 252], subgrade: [252, 330] };
  const part = (id, body) => {
    const p = PARTS.find((q) => q.id === id);
    const [y0, y1] = bands[id];
    return `<g class="part" id="diagram-${id}" data-part="${id}" data-params="${p.params.join(',')}" tabindex="0" role="button" aria-label="${p.what}: ${p.params.join(', ')}"><title>${p.what} (${p.params.join(', ')})</title>`
      + `<rect class="hit" x="0" y="${y0}" width="420" height="${y1 - y0}" fill="transparent"/>${body}</g>`;
  };
  return `<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 420 352" class="model-diagram" role="group" aria-label="The model: rail, rail pad, semi-sleeper, ballast and subgrade; every parameter at its element">${style}`
    + part('rail', `<rect class="rail-fill" x="0" y="70" width="420" height="22" rx="2"/><path class="line" d="M0 81L420 81" stroke-dasharray="5 4"/>`
      + `<path class="line" d="M170 28L170 62M400 28L400 62M170 40L400 40M170 40l8 -4M170 40l8 4M400 40l-8 -4M400 40l-8 4"/>${text(285, 34, 'd', 'label', 'middle')}`
      + `<path class="line" d="M300 81L300 92M294 81L306 81M294 92L306 92"/>${text(310, 90, 'h')}`
      + text(6, 62, `rail: m, S, I, ρ, E, μ, κ, ${sub('η', 'r')}`))
    + part('pad', a.pad + b.pad) + part('sleeper', a.sleeper + b.sleeper) + part('ballast', a.ballast + b.ballast) + part('subgrade', a.subgrade + b.subgrade)
    + ground + text(416, 350, 'a support every d, both ways', 'what', 'end') + '</svg>';
}

/// Makes the drawing in `box` answer: pointing at (or focusing) a part names its parameters
/// with their values in `caption`; a click (or Enter) calls `open(name)` with its first one.
/// `describe(name)` → "symbol = value unit" of a parameter.
export function attachDiagram(box, caption, { describe, open }) {
  box.innerHTML = diagramSvg(); // our own constant markup, no input in it
  const idle = 'Point at a part of the track to see its parameters; click it to edit them.';
  caption.textContent = idle;
  for (const g of box.querySelectorAll('.part')) {
    const part = PARTS.find((p) => p.id === g.dataset.part);
    const show = () => {
      for (const o of box.querySelectorAll('.part.on')) o.classList.remove('on');
      g.classList.add('on');
      caption.textContent = `${part.what}: ${part.params.map(describe).join('; ')}.`;
    };
    g.addEventListener('pointerenter', show);
    g.addEventListener('focus', show);
    g.addEventListener('pointerleave', () => { g.classList.remove('on'); });
    g.addEventListener('click', () => open(part.params[0]));
    g.addEventListener('keydown', (e) => { if (e.key === 'Enter' || e.key === ' ') { e.preventDefault(); open(part.params[0]); } });
  }
}
