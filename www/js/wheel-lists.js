// The Wheel–rail view's lists in the command line's syntaxes (docs/usage.md), as schemas for
// the rows of spec-rows.js: impacts (--impact), wheel modes (--wheel-mode), further wheels
// (--axles), track defects (--defect) and the vehicle's changes (--vehicle-set). Each reads
// its text field into rows and writes rows back to the same text: form → link → form gives
// the same request. `key` is the list's name among the interaction's inputs and `alone(row)`
// that input with this row only (wheel-form.js finds a bad row with it).
import { attachSpecRows } from './spec-rows.js';

const items = (text, sep) => text.split(sep).map((t) => t.trim()).filter((t) => t);
const given = (v) => String(v ?? '').trim() !== '';

/// Positional `kind:A:B…` items (`kind:` left out where the list has one kind): an optional
/// field left empty takes its default where a later one is given.
function positional({ noun, add, key, sep, join, kinds, prefix = true, one = false }) {
  const readItem = (text) => {
    const parts = text.split(':').map((p) => p.trim());
    const kind = prefix ? parts.shift() : Object.keys(kinds)[0];
    const fields = kinds[kind]?.fields;
    if (!fields || parts.length > fields.length) return null;
    const row = { kind };
    fields.forEach((f, i) => { row[f.name] = parts[i] ?? ''; });
    return row;
  };
  const writeItem = (row) => {
    const fields = kinds[row.kind].fields;
    let last = 0;
    fields.forEach((f, i) => { if (given(row[f.name])) last = i; });
    const values = fields.slice(0, last + 1).map((f) => {
      const v = String(row[f.name] ?? '').trim();
      if (v !== '' || !f.optional) return v;
      return typeof f.fill === 'function' ? f.fill(row) : f.fill;
    });
    return (prefix ? [row.kind, ...values] : values).join(':');
  };
  return {
    noun, add, key, kinds, readItem, writeItem,
    read(text) {
      const rows = items(text, sep).map(readItem);
      return rows.some((r) => r === null) ? null : rows;
    },
    write: (rows) => rows.map(writeItem).join(join),
    alone: (row) => (row === null ? (one ? null : []) : (one ? writeItem(row) : [writeItem(row)])),
  };
}

/// `NAME=VALUE` or `NAME*FACTOR` → {name, op, value}, or null.
function readChange(text) {
  const m = /^\s*([A-Za-z_]\w*)\s*([=*])\s*(.*?)\s*$/.exec(text);
  return m ? { name: m[1], op: m[2], value: m[3] } : null;
}
const writeChange = (row) => `${row.name}${row.op}${String(row.value ?? '').trim()}`;
const OPS = [{ value: '*', label: '× a factor' }, { value: '=', label: '= a value' }];

/// A change's fields: one of the parameters `named` ({name, description, unit}), × a factor
/// or = a value in its SI unit (`factor`: the unit shown for a factor), starting at
/// `name` `*` `value`.
function changeFields(named, { name, value, factor }) {
  const unit = (row) => (row.op === '=' ? named.find((p) => p.name === row.name)?.unit ?? 'SI' : factor);
  return [
    { name: 'name', label: 'parameter', choices: named.map((p) => ({ value: p.name, label: `${p.name} — ${p.description}` })), value: name },
    { name: 'op', label: '', aria: 'times a factor or set to a value', choices: OPS, value: '*' },
    { name: 'value', label: '', aria: 'the factor or the value', unit, value },
  ];
}

// Impacts: the kinds and their fields in the spec's order.
export const IMPACTS = positional({
  noun: 'impact',
  add: 'Add an impact',
  key: 'impact',
  sep: ';',
  join: '; ',
  kinds: {
    flat: {
      label: 'wheel flat',
      fields: [
        { name: 'length', label: 'length', unit: 'm, > 0', value: '0.05' },
        { name: 'shape', label: 'shape', choices: ['new', 'worn'], value: 'new', optional: true, fill: 'new' },
        { name: 'first', label: 'first on the rail after', unit: 'm rolled', value: '', placeholder: '0', optional: true, fill: '0' },
        { name: 'wheel', label: 'on wheel', unit: '1 = the first', value: '', placeholder: '1', optional: true, fill: '1' },
      ],
    },
    joint: {
      label: 'dipped joint',
      fields: [
        { name: 'at', label: 'at', unit: 'm', value: '2' },
        { name: 'angle', label: 'slope in', unit: 'rad', value: '0.01' },
        { name: 'out', label: 'slope out', unit: 'rad (default: in)', value: '', optional: true, fill: (row) => row.angle },
        { name: 'length', label: 'over', unit: 'm', value: '', placeholder: '0.5', optional: true, fill: '0.5' },
      ],
    },
    step: { label: 'rail step', fields: [{ name: 'at', label: 'at', unit: 'm', value: '2' }, { name: 'height', label: 'height', unit: 'm (+ up)', value: '0.0005' }] },
    gap: { label: 'gap', fields: [{ name: 'at', label: 'at', unit: 'm', value: '2' }, { name: 'length', label: 'length', unit: 'm', value: '0.02' }] },
    weld: {
      label: 'weld',
      fields: [{ name: 'at', label: 'at', unit: 'm', value: '2' }, { name: 'length', label: 'length', unit: 'm', value: '0.2' }, { name: 'height', label: 'height', unit: 'm (− a dip)', value: '0.0002' }],
    },
  },
});

// Wheel modes F:MASS:ZETA at the contact (the module's limits in the units).
export const MODES = positional({
  noun: 'wheel mode',
  add: 'Add a wheel mode',
  key: 'wheel-mode',
  sep: ',',
  join: ', ',
  prefix: false,
  kinds: {
    mode: {
      label: 'wheel mode',
      fields: [
        { name: 'f', label: 'frequency', unit: 'Hz, (0, 100 000]', value: '400' },
        { name: 'mass', label: 'modal mass at the contact', unit: 'kg, > 0', value: '150' },
        { name: 'zeta', label: 'damping ratio', unit: '–, [0, 10)', value: '0.02' },
      ],
    },
  },
});

// Further wheels: m behind the first.
export const WHEELS = positional({
  noun: 'further wheel',
  add: 'Add a wheel',
  key: 'axles',
  sep: ',',
  join: ', ',
  prefix: false,
  one: true,
  kinds: { wheel: { label: 'wheel', fields: [{ name: 'behind', label: 'behind the first by', unit: 'm, (0, 1000]', value: '2.5' }] } },
});

/// Track defects `SLEEPER:CHANGE,CHANGE` as one row per change (its sleeper, the parameter,
/// × a factor or = a value); the rows of one sleeper are written as one item, in the order
/// their sleepers first appear. A sleeper given in two items is not shown as rows (the module
/// refuses it, at the text). `params`: the model's parameter table (a defect changes a
/// support, not the rail).
export function defects(params = []) {
  const support = params.filter((p) => p.group !== 'rail' && p.name !== 'eta_rail');
  return {
    noun: 'defect',
    add: 'Add a change to a sleeper',
    key: 'defect',
    kinds: {
      change: {
        label: 'change',
        fields: [
          { name: 'sleeper', label: 'sleeper', unit: 'n (at n·d)', value: '12' },
          ...changeFields(support, { name: 'kb', value: '0.01', factor: '× (0 removes it)' }),
        ],
      },
    },
    read(text) {
      const rows = [];
      const seen = new Set();
      for (const item of items(text, ';')) {
        const at = item.indexOf(':');
        const sleeper = item.slice(0, at).trim();
        const changes = items(item.slice(at + 1), ',').map(readChange);
        if (at < 0 || seen.has(sleeper) || !changes.length || changes.some((c) => c === null)) return null;
        seen.add(sleeper);
        rows.push(...changes.map((c) => ({ kind: 'change', sleeper, ...c })));
      }
      return rows;
    },
    write(rows) {
      const bySleeper = new Map();
      for (const row of rows) {
        const n = String(row.sleeper ?? '').trim();
        bySleeper.set(n, [...(bySleeper.get(n) ?? []), writeChange(row)]);
      }
      return [...bySleeper].map(([n, changes]) => `${n}:${changes.join(',')}`).join('; ');
    },
    alone: (row) => (row === null ? [] : [`${String(row.sleeper).trim()}:${writeChange(row)}`]),
  };
}

/// The vehicle's changes `NAME=VALUE,NAME*FACTOR`; `fields`: the module's vehicle parameters.
export function vehicleChanges(fields = []) {
  return {
    noun: 'vehicle change',
    add: 'Add a change to the vehicle',
    key: 'vehicle-set',
    kinds: {
      change: {
        label: 'change',
        fields: changeFields(fields, { name: 'c2', value: '2', factor: '×' }),
      },
    },
    read(text) {
      const rows = items(text, ',').map(readChange);
      return rows.some((r) => r === null) ? null : rows.map((c) => ({ kind: 'change', ...c }));
    },
    write: (rows) => rows.map(writeChange).join(','),
    alone: (row) => (row === null ? null : writeChange(row)),
  };
}

/// The schemas by their text field's id.
export const schemas = (params, fields) => ({ wimp: IMPACTS, wmodes: MODES, waxles: WHEELS, wdef: defects(params), wvset: vehicleChanges(fields) });

/// Rows under each list's text field → {refresh}: draws them all again from the fields.
export function attachWheelLists(doc, params, fields) {
  const handles = Object.entries(schemas(params, fields)).map(([id, schema]) => attachSpecRows(doc.getElementById(id), schema));
  return { refresh: () => handles.forEach((h) => h.refresh()) };
}
