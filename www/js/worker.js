// The solver's worker: runs the wasm module off the main thread so the page never freezes.
// It only calls the module: a job is a list of calls {fn, arg}; after each call it reports
// progress, at the end the results. Cancelling a job terminates the worker (see solver.js).
import init, * as tv from '../pkg/trackvib.js';

// The calls a job may make: the module's heavy functions, by name (nothing else is callable).
const CALLS = {
  receptance: tv.receptance,
  movingReceptance: tv.movingReceptance,
  history: tv.history,
  supportReceptance: tv.supportReceptance,
  receptanceCsv: tv.receptanceCsv,
  movingCsv: tv.movingCsv,
  historyCsv: tv.historyCsv,
  supportReceptanceCsv: tv.supportReceptanceCsv,
  supportHistory: tv.supportHistory,
  supportHistoryCsv: tv.supportHistoryCsv,
  dispersion: tv.dispersion,
  dispersionCsv: tv.dispersionCsv,
  decayRates: tv.decayRates,
  decayCsv: tv.decayCsv,
  sweep: tv.sweep,
  sweepCsv: tv.sweepCsv,
  models: tv.models,
  modelsCsv: tv.modelsCsv,
  fit: tv.fit,
  fitCsv: tv.fitCsv,
  interaction: tv.interaction,
  interactionCsv: tv.interactionCsv,
};

let ready = null;

self.onmessage = async ({ data }) => {
  if (data.type === 'init') {
    ready = init({ module_or_path: data.module });
    await ready;
    self.postMessage({ type: 'ready' });
    return;
  }
  await ready;
  const { id, calls } = data;
  const results = [];
  try {
    for (let i = 0; i < calls.length; i++) {
      const fn = CALLS[calls[i].fn];
      if (!fn) throw new Error(`internal: no solver call '${calls[i].fn}'`);
      const t0 = performance.now();
      results.push(fn(calls[i].arg));
      self.postMessage({ type: 'progress', id, done: i + 1, total: calls.length, ms: performance.now() - t0 });
    }
    self.postMessage({ type: 'done', id, results });
  } catch (e) {
    self.postMessage({ type: 'error', id, message: String(e && e.message ? e.message : e) });
  }
};
