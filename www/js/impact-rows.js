// The Wheel–rail view's impacts as rows a student can fill in: a kind chooser, then that
// kind's own fields with their units, add and remove. The rows write the compact spec the link
// and the command line carry (`flat:LENGTH[:new|worn[:FIRST[:WHEEL]]]`, …) into the Impacts
// text field, which "as text" shows for those who would rather type it. No checks here: the
// module reads the spec (as the CLI does) and names a bad row (wheel-form.js).

/// The kinds and their fields in the spec's order; an optional field left empty takes its
/// default where a later one is given (the spec is positional).
export const KINDS = {
  flat: {
    label: 'wheel flat',
    fields: [
      { name: 'length', label: 'length', unit: 'm', value: '0.05' },
      { name: 'shape', label: 'shape', choices: ['new', 'worn'], value: 'new', optional: true },
      { name: 'first', label: 'first on the rail after', unit: 'm rolled', value: '', fill: '0', optional: true },
      { name: 'wheel', label: 'on wheel', unit: '1 = the first', value: '', fill: '1', optional: true },
    ],
  },
  joint: {
    label: 'dipped joint',
    fields: [
      { name: 'at', label: 'at', unit: 'm', value: '2' },
      { name: 'angle', label: 'slope in', unit: 'rad', value: '0.01' },
      { name: 'out', label: 'slope out', unit: 'rad (default: in)', value: '', fill: (row) => row.angle, optional: true },
      { name: 'length', label: 'over', unit: 'm', value: '', fill: '0.5', optional: true },
    ],
  },
  step: { label: 'rail step', fields: [{ name: 'at', label: 'at', unit: 'm', value: '2' }, { name: 'height', label: 'height', unit: 'm (+ up)', value: '0.0005' }] },
  gap: { label: 'gap', fields: [{ name: 'at', label: 'at', unit: 'm', value: '2' }, { name: 'length', label: 'length', unit: 'm', value: '0.02' }] },
  weld: {
    label: 'weld',
    fields: [{ name: 'at', label: 'at', unit: 'm', value: '2' }, { name: 'length', label: 'length', unit: 'm', value: '0.2' }, { name: 'height', label: 'height', unit: 'm (− a dip)', value: '0.0002' }],
  },
};

/// One spec item → {kind, values by field name}, or null if the rows cannot show it.
export function parseItem(text) {
  const parts = text.split(':').map((p) => p.trim());
  const kind = KINDS[parts[0]];
  if (!kind || parts.length - 1 > kind.fields.length) return null;
  const row = { kind: parts[0] };
  kind.fields.forEach((f, i) => { row[f.name] = parts[i + 1] ?? ''; });
  return row;
}

/// A row → its spec item: the fields up to the last one given, earlier optional ones filled.
export function itemOf(row) {
  const fields = KINDS[row.kind].fields;
  let last = 0;
  fields.forEach((f, i) => { if (String(row[f.name] ?? '').trim() !== '') last = i; });
  const values = fields.slice(0, last + 1).map((f) => {
    const v = String(row[f.name] ?? '').trim();
    if (v !== '' || !f.optional) return v;
    return typeof f.fill === 'function' ? f.fill(row) : (f.fill ?? f.value);
  });
  return [row.kind, ...values].join(':');
}

const el = (tag, props = {}, text = '') => {
  const e = document.createElement(tag);
  Object.assign(e, props);
  if (text) e.textContent = text;
  return e;
};

/// Puts the rows under the text field `input` (its id `wimp`); → {refresh}: draws the rows
/// again from the field (after the link changed it).
export function attachImpactRows(input) {
  const field = input.closest('.field');
  const box = el('div', { className: 'spec-rows', id: `${input.id}-rows` });
  const toggle = el('input', { type: 'checkbox', id: `${input.id}-astext` });
  const toggleLabel = el('label', { htmlFor: toggle.id, className: 'astext' }, ' as text');
  toggleLabel.prepend(toggle);
  field.after(box);
  field.querySelector('label').after(toggleLabel);
  let rows = [];

  const write = () => {
    input.value = rows.map(itemOf).join('; ');
    input.dispatchEvent(new Event('input', { bubbles: true }));
  };
  const draw = () => {
    box.replaceChildren();
    rows.forEach((row, i) => box.append(rowElement(row, i)));
    const add = el('button', { type: 'button', className: 'add' }, 'Add an impact');
    add.addEventListener('click', () => {
      rows.push({ kind: 'flat', ...Object.fromEntries(KINDS.flat.fields.map((f) => [f.name, f.value])) });
      draw();
      write();
      box.querySelector(`#${input.id}-row-${rows.length - 1} select`)?.focus();
    });
    box.append(add);
  };
  const rowElement = (row, i) => {
    const div = el('div', { className: 'spec-row', id: `${input.id}-row-${i}` });
    const kind = el('select', { id: `${input.id}-row-${i}-kind` });
    kind.setAttribute('aria-label', `impact ${i + 1}: kind`);
    for (const [k, d] of Object.entries(KINDS)) kind.append(el('option', { value: k }, d.label));
    kind.value = row.kind;
    kind.addEventListener('change', () => {
      rows[i] = { kind: kind.value, ...Object.fromEntries(KINDS[kind.value].fields.map((f) => [f.name, f.value])) };
      draw();
      write();
    });
    div.append(kind);
    for (const f of KINDS[row.kind].fields) {
      const id = `${input.id}-row-${i}-${f.name}`;
      const label = el('label', { htmlFor: id }, `${f.label} `);
      const control = f.choices ? el('select', { id }) : el('input', { id, inputMode: 'decimal', autocomplete: 'off', placeholder: f.fill !== undefined && typeof f.fill !== 'function' ? f.fill : '' });
      if (f.choices) for (const c of f.choices) control.append(el('option', { value: c }, c));
      control.value = row[f.name] || (f.choices ? f.value : '');
      control.addEventListener(f.choices ? 'change' : 'input', () => { row[f.name] = control.value; write(); });
      label.append(control);
      if (f.unit) label.append(el('span', { className: 'unit' }, ` ${f.unit}`));
      div.append(label);
    }
    const remove = el('button', { type: 'button', className: 'remove', title: `Remove impact ${i + 1}` }, 'Remove');
    remove.addEventListener('click', () => { rows.splice(i, 1); draw(); write(); });
    div.append(remove, el('span', { className: 'msg', id: `${input.id}-row-${i}-msg` }));
    return div;
  };
  // The text shown for typing (or when the rows cannot show what the link carries).
  const mode = (text) => {
    toggle.checked = text;
    input.hidden = !text;
    box.hidden = text;
  };
  const refresh = () => {
    const items = input.value.split(';').map((t) => t.trim()).filter((t) => t);
    const parsed = items.map(parseItem);
    if (parsed.some((p) => p === null)) { mode(true); return; }
    rows = parsed;
    draw();
    mode(toggle.checked);
  };
  toggle.addEventListener('change', () => { if (!toggle.checked) refresh(); mode(toggle.checked); });
  input.addEventListener('change', () => { if (!box.hidden) return; refresh(); });
  refresh();
  return { refresh };
}
