// The option controls, made from the fields' own descriptions (/api/info "sections": name, type,
// default, min, max, odd, group, help, expected, choices), one fieldset per group.

const SECTION_ORDER = ['camera', 'mesh', 'synth', 'analogy'];

function inputFor(field, value) {
  let input;
  if (field.type === 'bool') {
    input = document.createElement('input');
    input.type = 'checkbox';
    input.checked = value === true || value === 'on';
  } else if (field.type === 'choice') {
    input = document.createElement('select');
    for (const c of field.choices) input.append(new Option(c, c));
    input.value = value;
  } else {
    input = document.createElement('input');
    input.type = 'number';
    if (field.min !== null) input.min = field.min;
    if (field.max !== null) input.max = field.max;
    input.step = field.type === 'real' ? 'any' : field.odd ? '2' : '1';
    input.value = value;
  }
  return input;
}

function readInput(field, input) {
  if (field.type === 'bool') return input.checked;
  if (field.type === 'choice') return input.value;
  return input.value === '' ? NaN : Number(input.value);
}

export class Controls {
  // sections: {section: [field]}; onChange(section, name, value) after a user's change.
  constructor(form, sections, onChange) {
    this.form = form;
    this.sections = sections;
    this.inputs = new Map();  // "section.name" -> {field, input, row}
    const groups = new Map();
    for (const section of SECTION_ORDER) {
      for (const field of sections[section] || []) {
        if (!groups.has(field.group)) {
          const set = document.createElement('fieldset');
          const legend = document.createElement('legend');
          legend.textContent = field.group;
          set.append(legend);
          groups.set(field.group, set);
          form.append(set);
        }
        const row = document.createElement('label');
        row.className = 'field';
        row.title = field.help + (field.expected ? ` (${field.expected})` : '');
        const name = document.createElement('span');
        name.textContent = field.name.replaceAll('_', ' ');
        const input = inputFor(field, field.default);
        input.id = `opt-${section}-${field.name}`;
        input.dataset.section = section;
        input.dataset.name = field.name;
        input.addEventListener('change', () => {
          const value = readInput(field, input);
          if (typeof value === 'number' && Number.isNaN(value)) return this.mark(section, field.name, 'a number');
          row.classList.remove('invalid');
          onChange(section, field.name, value);
        });
        row.append(name, input);
        groups.get(field.group).append(row);
        this.inputs.set(`${section}.${field.name}`, { field, input, row });
      }
    }
  }

  // The defaults of every field: {section: {name: value}}.
  defaults() {
    const out = {};
    for (const [key, { field }] of this.inputs) {
      const [section, name] = key.split('.');
      (out[section] ||= {})[name] = field.type === 'bool' ? field.default === true || field.default === 'on' : field.default;
    }
    return out;
  }

  // Shows `settings` ({section: {name: value}}) in the controls.
  show(settings) {
    for (const [key, { field, input, row }] of this.inputs) {
      const [section, name] = key.split('.');
      if (!(settings[section] && name in settings[section])) continue;
      const value = settings[section][name];
      if (field.type === 'bool') input.checked = value === true || value === 'on';
      else input.value = value;
      row.classList.remove('invalid');
    }
  }

  // Marks the control a server refusal names ("synth.window = 4: ...") as invalid.
  markFromMessage(message) {
    const m = /^(camera|synth|analogy|mesh)\.([a-z_]+)/.exec(message);
    if (m) this.mark(m[1], m[2]);
  }
  mark(section, name) {
    const entry = this.inputs.get(`${section}.${name}`);
    if (entry) entry.row.classList.add('invalid');
  }
}
