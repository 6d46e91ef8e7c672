// One row of sliders per joint of the model (/api/model inputs): position within the joint's
// limits and velocity; planar joints have x, y, heading and (v, omega); floating ones xyz, rpy.
// The state they give is what /api/sweep and the labels' "state" take.

const REVOLUTE_SPAN = Math.PI;  // joints without limits (continuous)
const PRISMATIC_SPAN = 1.0;
const SPEED = { revolute: 2.0, prismatic: 1.0, linear: 1.0, angular: 1.0 };

function slider(container, label, lo, hi, value, onInput, unit) {
  const row = document.createElement('label');
  row.className = 'slider';
  const name = document.createElement('span');
  name.className = 'slider-name';
  name.textContent = label;
  const input = document.createElement('input');
  input.type = 'range';
  input.min = String(lo);
  input.max = String(hi);
  input.step = 'any';  // no snapping: set positions stay exact
  input.value = String(value);
  const shown = document.createElement('span');
  shown.className = 'slider-value';
  const show = () => {
    shown.textContent = `${Number(input.value).toFixed(3)}${unit ? ` ${unit}` : ''}`;
  };
  show();
  input.addEventListener('input', () => {
    show();
    onInput();
  });
  row.append(name, input, shown);
  container.append(row);
  return {
    input,
    get value() {
      return Number(input.value);
    },
    set value(v) {
      input.value = String(v);
      show();
    },
  };
}

export class Sliders {
  /// `home`: {joint: position} of the model's home posture (the sliders start and reset
  /// there; other joints at 0 or the limit nearest to it).
  constructor(container, inputs, onChange, home = {}) {
    this.onChange = onChange;
    this.joints = [];
    this.home = home || {};
    const changed = () => this.onChange(this.state());
    for (const input of inputs) {
      const group = document.createElement('div');
      group.className = 'joint';
      const title = document.createElement('div');
      title.className = 'joint-name';
      title.textContent = `${input.name} (${input.kind})`;
      group.append(title);
      const entry = { name: input.name, kind: input.kind, position: [], velocity: [] };
      if (input.kind === 'revolute' || input.kind === 'prismatic') {
        const span = input.kind === 'revolute' ? REVOLUTE_SPAN : PRISMATIC_SPAN;
        const [lo, hi] = input.limits || [-span, span];
        const unit = input.kind === 'revolute' ? 'rad' : 'm';
        entry.position.push(slider(group, 'q', lo, hi, Math.min(hi, Math.max(lo, this.home[input.name] ?? 0)), changed, unit));
        const vmax = SPEED[input.kind];
        entry.velocity.push(slider(group, 'v', -vmax, vmax, 0, changed, `${unit}/s`));
      } else if (input.kind === 'planar') {
        entry.position.push(slider(group, 'x', -3, 3, 0, changed, 'm'));
        entry.position.push(slider(group, 'y', -3, 3, 0, changed, 'm'));
        entry.position.push(slider(group, 'θ', -Math.PI, Math.PI, 0, changed, 'rad'));
        entry.velocity.push(slider(group, 'v', -SPEED.linear, SPEED.linear, 0, changed, 'm/s'));
        entry.velocity.push(slider(group, 'ω', -SPEED.angular, SPEED.angular, 0, changed, 'rad/s'));
      } else {
        for (const axis of ['x', 'y', 'z']) entry.position.push(slider(group, axis, -3, 3, 0, changed, 'm'));
        for (const axis of ['roll', 'pitch', 'yaw']) entry.position.push(slider(group, axis, -Math.PI, Math.PI, 0, changed, 'rad'));
      }
      container.append(group);
      this.joints.push(entry);
    }
  }

  /// {positions, velocities} for /api/sweep.
  state() {
    const positions = {};
    const velocities = {};
    for (const j of this.joints) {
      const p = j.position.map((s) => s.value);
      const v = j.velocity.map((s) => s.value);
      if (j.kind === 'revolute' || j.kind === 'prismatic') {
        positions[j.name] = p[0];
        velocities[j.name] = v[0];
      } else if (j.kind === 'planar') {
        positions[j.name] = p;
        velocities[j.name] = v;
      } else {
        positions[j.name] = { xyz: p.slice(0, 3), rpy: p.slice(3) };
      }
    }
    return { positions, velocities };
  }

  /// The configuration alone, as a STATE.json document (what labels were taken in).
  configuration() {
    const joints = {};
    const { positions } = this.state();
    for (const j of this.joints) {
      const p = positions[j.name];
      if (j.kind === 'planar') joints[j.name] = { pose: p };
      else if (j.kind === 'floating') joints[j.name] = p;
      else joints[j.name] = { position: p };
    }
    return { joints };
  }

  /// Sets positions ({joint: value}, as state() gives them) and zero velocities; unknown
  /// joints are errors. Fires one change.
  setPositions(positions, velocities = {}) {
    for (const [name, value] of Object.entries({ ...positions, ...velocities })) {
      if (!this.joints.some((j) => j.name === name)) throw new Error(`unknown joint '${name}'`);
    }
    for (const j of this.joints) {
      const p = positions[j.name];
      if (p !== undefined) {
        const values = j.kind === 'floating' ? [...p.xyz, ...p.rpy] : [p].flat();
        values.forEach((x, k) => {
          if (j.position[k]) j.position[k].value = x;
        });
      }
      const v = [velocities[j.name] ?? 0].flat();
      j.velocity.forEach((s, k) => {
        s.value = v[k] ?? 0;
      });
    }
    this.onChange(this.state());
  }

  /// Every joint at its home position, else 0 (or the limit nearest to it), no motion.
  reset() {
    for (const j of this.joints) {
      const home = j.position.length === 1 ? this.home[j.name] ?? 0 : 0;
      j.position.forEach((s, k) => {
        s.value = Math.min(Number(s.input.max), Math.max(Number(s.input.min), k === 0 ? home : 0));
      });
      for (const s of j.velocity) s.value = 0;
    }
    this.onChange(this.state());
  }

  /// Restores the sliders from a STATE.json document's positions (labels files).
  setConfiguration(doc) {
    const positions = {};
    for (const [name, entry] of Object.entries(doc.joints || {})) {
      if (entry.position !== undefined) positions[name] = entry.position;
      else if (entry.pose !== undefined) positions[name] = entry.pose;
      else if (entry.xyz !== undefined || entry.rpy !== undefined) positions[name] = { xyz: entry.xyz || [0, 0, 0], rpy: entry.rpy || [0, 0, 0] };
    }
    this.setPositions(positions);
  }
}
