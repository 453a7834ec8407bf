// Exports of an animated picture (the Shape view's and the Wheel–rail view's, loaded with
// them): the frame on screen as a PNG, a WebM video.

/// The animation loop of a picture: at every display frame `advance(ms since the last)`, then
/// `render()`. → {start, stop, running, times} (the frame times, the last 600, for the tests).
export function frameLoop(advance, render) {
  const times = [];
  let raf = 0;
  let prev = null;
  const tick = (now) => {
    if (prev !== null) {
      times.push(now - prev);
      if (times.length > 600) times.shift();
      advance(now - prev);
    }
    prev = now;
    render();
    raf = requestAnimationFrame(tick);
  };
  return {
    start: () => { if (!raf) { prev = null; raf = requestAnimationFrame(tick); } },
    stop: () => { cancelAnimationFrame(raf); raf = 0; },
    running: () => raf !== 0,
    times: () => times.slice(),
  };
}

/// Sizes `canvas` to the width of its card `fig` (or its parent's) and a height of `ratio` of
/// that within [lo, hi] CSS px, at the display's pixel density. → {width, height} in CSS px.
export function fitCanvas(canvas, fig, parent, [lo, hi, ratio]) {
  const dpr = devicePixelRatio || 1;
  const width = Math.max(280, fig.clientWidth - 12 || parent.clientWidth - 20);
  const height = Math.round(Math.min(hi, Math.max(lo, width * ratio)));
  canvas.width = Math.round(width * dpr);
  canvas.height = Math.round(height * dpr);
  canvas.style.width = `${width}px`;
  canvas.style.height = `${height}px`;
  return { width, height };
}

/// The frame as a PNG, `k` times larger, the title above and `footer` lines below: `draw(c)`
/// paints it on a context scaled to the picture's CSS px (`width` × `height`).
export function picturePng({ width, height, title, look, draw }, footer = [], k = 1) {
  const dpr = (devicePixelRatio || 1) * k;
  const line = 16 * dpr;
  const out = document.createElement('canvas');
  out.width = Math.round(width * dpr);
  out.height = Math.round(height * dpr + line * (1.4 + footer.length));
  const c = out.getContext('2d');
  c.fillStyle = look.bg;
  c.fillRect(0, 0, out.width, out.height);
  c.fillStyle = look.fg;
  c.font = `600 ${13 * dpr}px system-ui, sans-serif`;
  c.fillText(title, 6 * dpr, 13 * dpr);
  c.setTransform(dpr, 0, 0, dpr, 0, 1.4 * line);
  draw(c);
  c.setTransform(1, 0, 0, 1, 0, 0);
  c.font = `${11 * dpr}px system-ui, sans-serif`;
  c.fillStyle = look.muted;
  footer.forEach((t, i) => c.fillText(t, 6 * dpr, height * dpr + line * (1.4 + i + 0.8)));
  return new Promise((resolve) => out.toBlob(resolve, 'image/png'));
}

/// A WebM video of `canvas` while `run` plays it for `ms` milliseconds (the browser's own
/// encoder: MediaRecorder on the canvas's stream).
export async function recordCanvas(canvas, ms, run) {
  const type = ['video/webm;codecs=vp9', 'video/webm;codecs=vp8', 'video/webm'].find((t) => globalThis.MediaRecorder?.isTypeSupported(t));
  if (!type || !canvas.captureStream) throw new Error('this browser cannot record a video of a canvas');
  const stream = canvas.captureStream(30);
  const rec = new MediaRecorder(stream, { mimeType: type });
  const chunks = [];
  rec.ondataavailable = (e) => { if (e.data.size) chunks.push(e.data); };
  const stopped = new Promise((resolve) => { rec.onstop = resolve; });
  const done = run();
  rec.start();
  await new Promise((resolve) => setTimeout(resolve, ms));
  rec.stop();
  await stopped;
  for (const t of stream.getTracks()) t.stop();
  done?.();
  return new Blob(chunks, { type: 'video/webm' });
}
