// Video of an animation (the Shape view's and the Wheel–rail view's pictures), loaded with them.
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
