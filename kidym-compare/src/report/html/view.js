// The model page: the arm from its frames (the page's own forward kinematics from the
// elementary steps), a slider per coordinate, every body's frame axes, the named points,
// and every IK configuration of a given pose beside it.

const app = document.getElementById('app');
const n = D.coordinates.length, nb = D.steps.length, np = D.at.length;

// quaternion product a b, both [w, x, y, z]
const qmul = (a, b) => [
  a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
  a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
  a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
  a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
];
// every body's pose and every point's position for joint values q (frame layout of the
// comparison page: 7 per body, then 3 per point)
const place = (q) => {
  const f = new Float32Array(7 * nb + 3 * np);
  const P = [], Q = [];
  D.steps.forEach((steps, k) => {
    const parent = D.skeleton.bodies[k].parent;
    let p = parent == null ? [0, 0, 0] : P[parent].slice();
    let r = parent == null ? [1, 0, 0, 0] : Q[parent].slice();
    for (const s of steps) {
      const amount = s.offset + (s.coordinate != null ? s.scale * q[s.coordinate] : 0);
      if (s.rotate) {
        const h = amount / 2, sn = Math.sin(h);
        r = qmul(r, [Math.cos(h), sn * s.axis[0], sn * s.axis[1], sn * s.axis[2]]);
      } else {
        p = add(p, rotate(r, s.axis.map((a) => a * amount)));
      }
    }
    P.push(p); Q.push(r);
    f.set(p, 7 * k); f.set(r, 7 * k + 3);
  });
  D.skeleton.points.forEach((pt, i) => f.set(add(P[pt.body], rotate(Q[pt.body], D.at[i])), 7 * nb + 3 * i));
  return f;
};

app.append(el('h1', { text: `kidym — model ${D.model}` }));
app.append(el('p', { class: 'summary', text:
  `${n} coordinates, ${nb} bodies, ${np} named points. Drag in a view to turn the camera (shift or right button: pan, wheel: zoom); the sliders move the first view.` }));
for (const note of D.notes) app.append(el('p', { class: 'note', text: 'Note: ' + note }));
if (D.pose) app.append(el('p', { text: `Tool pose x, y, z, qw, qx, qy, qz = ${D.pose.map(fmt).join(', ')}: every configuration's joint values beside the sliders' view.` }));

// sliders
const q = new Array(n).fill(0);
const sliders = el('div', { class: 'sliders', id: 'sliders' });
const inputs = D.coordinates.map((name, i) => {
  const r = D.ranges[i] || (D.prismatic[i] ? [-1, 1] : [-Math.PI, Math.PI]);
  const lo = Math.min(r[0], 0), hi = Math.max(r[1], 0);
  const input = el('input', { type: 'range', min: lo, max: hi, step: (hi - lo) / 1000, value: 0, 'data-coordinate': name });
  const out = el('span', { class: 'clock' });
  input.oninput = () => { q[i] = +input.value; refresh(); };
  sliders.append(el('label', { text: name + (D.prismatic[i] ? ', m' : ', rad') }), input, out);
  return [input, out];
});
app.append(sliders);

const solved = D.configurations;
const views = el('div', { class: 'views', id: 'views' });
app.append(views);
const frames0 = [place(q), ...solved.filter((c) => c.q).map((c) => place(c.q))];
const stage = new Stage(views, 1 + solved.length, reachOf(frames0, nb));
const arms = [];
const labels = ['sliders', ...solved.map((c) => c.name)];
labels.forEach((name, i) => {
  const c = i === 0 ? null : solved[i - 1];
  const colour = c && !c.q ? GREY : PALETTE[i % PALETTE.length];
  const arm = new Arm(D.skeleton, colour, { allFrames: true });
  stage.scenes[i].add(arm.group);
  arms.push(arm);
  const cell = stage.cells[i];
  cell.dataset.config = name;
  cell.append(el('div', { class: 'label' }, el('span', { class: 'swatch', style: `background:${colour}` }), el('b', { text: name })));
  if (c) {
    const status = el('div', { class: 'status' });
    if (c.q) {
      status.textContent = c.q.map((v, j) => `${D.coordinates[j]} ${fmt(v)}`).join(', ');
      const b = el('button', { text: 'to the sliders' });
      b.onclick = (e) => { e.stopPropagation(); setQ(c.q); };
      status.append(' ', b);
    } else {
      cell.classList.add('infeasible');
      status.textContent = 'no joint values: ' + c.reason;
      status.title = status.textContent;
    }
    cell.append(status);
    if (c.q) arm.update(place(c.q));
  }
  // the asked pose as a frame in every view
  if (D.pose) {
    const [x, y, z, w, qx, qy, qz] = D.pose;
    const g = new THREE.BufferGeometry();
    const pts = [], cols = [];
    [[1, 0, 0], [0, 1, 0], [0, 0, 1]].forEach((e, a) => {
      const d = rotate([w, qx, qy, qz], e);
      pts.push(x, y, z, x + 0.1 * d[0], y + 0.1 * d[1], z + 0.1 * d[2]);
      const col = [[1, 0.5, 0.5], [0.5, 0.8, 0.5], [0.5, 0.5, 1]][a];
      cols.push(...col, ...col);
    });
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(pts), 3));
    g.setAttribute('color', new THREE.BufferAttribute(new Float32Array(cols), 3));
    stage.scenes[i].add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({ vertexColors: true })));
  }
});
const refresh = () => {
  arms[0].update(place(q));
  inputs.forEach(([input, out], i) => { out.textContent = fmt(q[i]); });
  stage.render();
};
const setQ = (v) => {
  v.forEach((x, i) => { q[i] = x; inputs[i][0].value = x; });
  refresh();
};
refresh();

window.kidymView = {
  ready: true,
  views: stage.cells.length,
  labels,
  sliders: inputs.length,
  q: () => q.slice(),
  setQ: (v) => { setQ(v); return q.slice(); },
  // the pose of body k for the sliders' joint values, by the page's kinematics
  bodyPose: (k) => Array.from(place(q).subarray(7 * k, 7 * k + 7)),
  toolPoint: (i) => {
    const m = arms[i].tool;
    if (!arms[i].group.visible || !m.visible) return null;
    const v = m.getWorldPosition(new THREE.Vector3());
    return [v.x, v.y, v.z];
  },
  pixels: () => stage.pixels(),
};
