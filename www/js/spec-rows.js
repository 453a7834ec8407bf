// A list the command line types as compact specs (`flat:0.05; joint:1.5:0.01`,
// `400:150:0.02, 900:60:0.02`, `12:kb*0.01,cb*0.01`, …) as rows a student can fill in: a kind
// chooser where the list has several kinds, then that kind's own fields with their units and
// ranges, add and remove. The rows write the spec into the text field the link and the CLI
// line carry; "as text" shows that field for those who would rather type it. What a list's
// specs look like is its schema (wheel-lists.js). No checks here: the module reads the spec,
// as the CLI does, and a bad row is named at the row (wheel-form.js).

/// A schema: {noun ('impact'), add ('Add an impact'), kinds: {kind: {label, fields}},
/// read(text) → rows | null (null: the rows cannot show it, the text stays), write(rows) →
/// text}. A row is {kind, [field name]: text}. A field: {name, label, unit (text, or row →
/// text), value (a new row's), aria? (the control's name where
/// the label is empty), choices? ([value] or [{value, label}]), placeholder?}.

const el = (tag, props = {}, text = '') => {
  const e = document.createElement(tag);
  Object.assign(e, props);
  if (text) e.textContent = text;
  return e;
};

/// A new row of `kind` with its fields' starting values.
export const newRow = (schema, kind) => ({ kind, ...Object.fromEntries(schema.kinds[kind].fields.map((f) => [f.name, f.value])) });

/// A select of `choices` showing `value`, which is added if it is not one of them (a typed
/// name the module then names as unknown, at the row).
function chooser(id, choices, value) {
  const select = el('select', { id });
  for (const c of choices) {
    const { value: v, label } = typeof c === 'string' ? { value: c, label: c } : c;
    select.append(el('option', { value: v }, label));
  }
  if (value !== '' && ![...select.options].some((o) => o.value === value)) select.append(el('option', { value }, `${value} (not one of these)`));
  if (value !== '') select.value = value;
  return select;
}

/// Puts the rows under the text field `input` (rows `${id}-row-${i}`, fields
/// `${id}-row-${i}-${name}`, messages `${id}-row-${i}-msg`); → {refresh}: draws the rows again
/// from the field (after the link changed it).
export function attachSpecRows(input, schema) {
  const field = input.closest('.field');
  const box = el('div', { className: 'spec-rows', id: `${input.id}-rows` });
  const toggle = el('input', { type: 'checkbox', id: `${input.id}-astext` });
  const toggleLabel = el('label', { htmlFor: toggle.id, className: 'astext' }, ' as text');
  toggleLabel.prepend(toggle);
  // Inside the field (hidden with it), after the text and its message.
  const msg = input.nextElementSibling?.classList.contains('msg') ? input.nextElementSibling : input;
  msg.after(box);
  field.querySelector('label').after(toggleLabel);
  const kinds = Object.keys(schema.kinds);
  let rows = [];

  const write = () => {
    input.value = schema.write(rows);
    input.dispatchEvent(new Event('input', { bubbles: true }));
  };
  const draw = (focus) => {
    box.replaceChildren(...rows.map(rowElement));
    const add = el('button', { type: 'button', className: 'add' }, schema.add);
    add.addEventListener('click', () => {
      rows.push(newRow(schema, kinds[0]));
      draw(`${input.id}-row-${rows.length - 1}`);
      write();
    });
    box.append(add);
    if (focus) box.querySelector(`#${focus} select, #${focus} input, #${focus}`)?.focus();
  };
  const fieldElement = (row, i, f) => {
    const id = `${input.id}-row-${i}-${f.name}`;
    const label = el('label', { htmlFor: id }, `${f.label} `);
    const control = f.choices
      ? chooser(id, f.choices, row[f.name] ?? '')
      : el('input', { id, inputMode: 'decimal', autocomplete: 'off', placeholder: f.placeholder ?? '', value: row[f.name] ?? '' });
    // A choice may change the row's other units (× or = a value): the row is drawn again.
    control.addEventListener(f.choices ? 'change' : 'input', () => {
      row[f.name] = control.value;
      if (f.choices) draw(id);
      write();
    });
    if (f.aria) control.setAttribute('aria-label', `${schema.noun} ${i + 1}: ${f.aria}`);
    label.append(control);
    const unit = typeof f.unit === 'function' ? f.unit(row) : f.unit;
    if (unit) label.append(el('span', { className: 'unit' }, ` ${unit}`));
    return label;
  };
  const rowElement = (row, i) => {
    const div = el('div', { className: 'spec-row', id: `${input.id}-row-${i}` });
    div.setAttribute('role', 'group');
    div.setAttribute('aria-label', `${schema.noun} ${i + 1}`);
    if (kinds.length > 1) {
      const kind = chooser(`${input.id}-row-${i}-kind`, kinds.map((k) => ({ value: k, label: schema.kinds[k].label })), row.kind);
      kind.setAttribute('aria-label', `${schema.noun} ${i + 1}: kind`);
      kind.addEventListener('change', () => {
        rows[i] = newRow(schema, kind.value);
        draw(kind.id);
        write();
      });
      div.append(kind);
    }
    for (const f of schema.kinds[row.kind].fields) div.append(fieldElement(row, i, f));
    const remove = el('button', { type: 'button', className: 'remove', title: `Remove ${schema.noun} ${i + 1}` }, 'Remove');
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
    const read = schema.read(input.value);
    if (read === null) { mode(true); return; }
    rows = read;
    draw();
    mode(toggle.checked);
  };
  toggle.addEventListener('change', () => { if (!toggle.checked) refresh(); mode(toggle.checked); });
  input.addEventListener('change', () => { if (!box.hidden) return; refresh(); });
  refresh();
  return { refresh };
}
