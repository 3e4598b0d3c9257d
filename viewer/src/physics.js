// What the physics said (a run with the MuJoCo plant): the table of each method's totals, as
// summary.json's `physics` holds them, and a line for the scene's frame (docs/viewer.md).

const mm = (v) => (v === null || v === undefined ? 'none near' : `${(v * 1000).toFixed(1)} mm`);
const milli = (v) => `${(v * 1000).toFixed(2)}`;

// The rows of the table: a label and the cell of a method's `physics` object. The tracking error
// is in mrad for a revolute joint, mm for a prismatic one.
export const PHYSICS_ROWS = [
  ['arm–obstacle contacts', (p) => String(p.contacts)],
  ['steps in contact', (p) => `${p.contact_steps} of ${p.steps}`],
  ['deepest penetration', (p) => mm(p.max_penetration)],
  ['least clearance', (p) => mm(p.min_clearance)],
  ['self-contact steps', (p) => String(p.self_contact_steps)],
  ['torque saturation steps', (p) => String(p.torque_saturation_steps)],
  ['tracking error RMS (mrad/mm)', (p) => milli(p.tracking_error_rms)],
  ['tracking error max (mrad/mm)', (p) => milli(p.tracking_error_max)],
];

// The table (null when no method ran with the MuJoCo plant).
export function physicsTable(data, document) {
  const methods = data.methods.filter((m) => m.physics);
  if (!methods.length) return null;
  const table = document.createElement('table');
  table.id = 'physics';
  const caption = document.createElement('caption');
  caption.textContent = 'physics (MuJoCo)';
  table.appendChild(caption);
  const head = table.insertRow();
  for (const text of ['', ...methods.map((m) => m.name)]) {
    const th = document.createElement('th');
    th.textContent = text;
    head.appendChild(th);
  }
  for (const [label, cell] of PHYSICS_ROWS) {
    const row = table.insertRow();
    row.insertCell().textContent = label;
    for (const m of methods) row.insertCell().textContent = cell(m.physics);
  }
  return table;
}

// What the physics said at a method's frame: the pairs in contact and the clearance.
export function physicsNow(method, frame) {
  if (!method.contacts || frame >= method.contacts.length) return '';
  const n = method.contacts[frame], c = method.physics_clearance[frame];
  const contact = n ? `${n} arm–obstacle pair${n === 1 ? '' : 's'} in contact` : 'no contact';
  return `MuJoCo (${method.name}) at this frame: ${contact}, clearance ${Number.isFinite(c) ? mm(c) : 'none near'}`;
}
