// The comparison page: header, shared timeline, one 3D view per configuration, energy bars,
// plots against t per configuration (uPlot, cursors synchronised), the terminal table.

const app = document.getElementById('app');
const T = D.duration, dof = D.coordinates.length, nb = D.skeleton.bodies.length;
const FW = 7 * nb + 3 * D.skeleton.points.length, SW = 6 * dof + 1;
const configs = D.configurations.map((c, i) => ({
  ...c,
  index: i,
  times: unpack(c.t),
  frameData: unpack(c.frames),
  seriesData: unpack(c.series),
  colour: c.feasible ? PALETTE[i % PALETTE.length] : GREY,
}));
const frameOf = (c, r) => c.frameData.subarray(r * FW, (r + 1) * FW);
const column = (c, col) => Array.from(c.seriesData.subarray(col * c.count, (col + 1) * c.count));

// header
const title = `${D.model}${D.motion ? ', motion ' + D.motion : ''}`;
const selName = D.selected != null ? D.configurations[D.selected].name : null;
app.append(el('h1', { text: `kidym — ${title}` }));
app.append(el('p', { class: 'summary', text:
  `T = ${fmt(T)} s, ${D.samples} samples (drawn at ${configs.length ? Math.max(...configs.map((c) => c.count)) : 0} instants). ` +
  `Criterion: ${D.criterion_description}. ` +
  (selName ? `Selected: ${selName}.` : D.tie.length ? `Selected: none — a tie between ${D.tie.map((i) => D.configurations[i].name).join(', ')}.` : 'Selected: none — no configuration can carry the motion out.') }));
for (const n of D.notes) app.append(el('p', { class: 'note', text: 'Note: ' + n }));
if (!configs.some((c) => c.count > 0)) {
  app.append(el('p', { class: 'banner', id: 'none-drawn', text:
    'No configuration can carry the motion out from its start: every one is infeasible at t = 0, so there is no arm to draw. The reasons are listed below and in the table.' }));
} else if (!configs.some((c) => c.feasible)) {
  app.append(el('p', { class: 'banner', text: 'No configuration can carry the whole motion out; each is drawn up to where it fails.' }));
}

// timeline
const state = { t: 0, playing: false, speed: 1, dirty: true, frames: 0 };
const bar = el('div', { class: 'timeline' });
const play = el('button', { id: 'play', text: '▶ play' });
const back = el('button', { id: 'step-back', text: '◀ step', title: 'one drawn instant back' });
const fwd = el('button', { id: 'step-forward', text: 'step ▶', title: 'one drawn instant on' });
const start = el('button', { id: 'to-start', text: '|◀ start' });
const end = el('button', { id: 'to-end', text: 'end ▶|' });
const speed = el('select', { id: 'speed', title: 'speed' });
for (const s of [0.1, 0.25, 0.5, 1, 2, 4]) {
  const o = el('option', { value: s, text: `${s}×` });
  if (s === 1) o.selected = true;
  speed.append(o);
}
const scrub = el('input', { id: 'scrub', type: 'range', min: 0, max: 1000, step: 1, value: 0 });
const clock = el('span', { id: 'clock', class: 'clock' });
bar.append(start, back, play, fwd, end, speed, scrub, clock);
app.append(bar);
const dt = T / 200;
const setTime = (t) => {
  state.t = Math.max(0, Math.min(T, t));
  state.dirty = true;
};
play.onclick = () => { state.playing = !state.playing; play.textContent = state.playing ? '⏸ pause' : '▶ play'; };
back.onclick = () => setTime(Math.round(state.t / dt - 1) * dt);
fwd.onclick = () => setTime(Math.round(state.t / dt + 1) * dt);
start.onclick = () => setTime(0);
end.onclick = () => setTime(T);
speed.onchange = () => { state.speed = +speed.value; };
scrub.oninput = () => setTime(scrub.value / 1000 * T);

// the views
const views = el('div', { class: 'views', id: 'views' });
app.append(views);
const allFrames = [];
for (const c of configs) for (let r = 0; r < c.count; r++) allFrames.push(frameOf(c, r));
const stage = new Stage(views, configs.length, reachOf(allFrames, nb));
const arms = configs.map((c, i) => {
  const arm = new Arm(D.skeleton, c.colour);
  stage.scenes[i].add(arm.group);
  const cell = stage.cells[i];
  cell.dataset.config = c.name;
  if (i === D.selected) cell.classList.add('selected');
  if (!c.feasible) cell.classList.add('infeasible');
  const label = el('div', { class: 'label' },
    el('span', { class: 'swatch', style: `background:${c.colour}` }),
    el('b', { text: c.name }),
    i === D.selected ? el('span', { class: 'badge', text: '★ selected' }) : '');
  cell.append(label);
  const status = el('div', { class: 'status' });
  status.textContent = c.feasible ? 'feasible' : `infeasible at t = ${fmt(c.infeasible_at)} s: ${c.reason}`;
  // a long reason is cut to two lines over the arm; all of it on hover and in the list below
  status.title = status.textContent;
  cell.append(status);
  return arm;
});
// the tool's path: the tool's origin and every named point (the three points of a
// three-point law among them), along the configuration drawn furthest
const furthest = configs.reduce((b, c) => (b == null || c.count > b.count ? c : b), null);
if (furthest && furthest.count > 1 && D.skeleton.tool != null) {
  const tool = D.skeleton.tool;
  const tracks = [(f) => [f[7 * tool], f[7 * tool + 1], f[7 * tool + 2]]];
  D.skeleton.points.forEach((p, i) => {
    tracks.push((f) => [f[7 * nb + 3 * i], f[7 * nb + 3 * i + 1], f[7 * nb + 3 * i + 2]]);
  });
  for (const track of tracks) {
    const xyz = new Float32Array(furthest.count * 3);
    for (let r = 0; r < furthest.count; r++) xyz.set(track(frameOf(furthest, r)), 3 * r);
    const g = new THREE.BufferGeometry().setAttribute('position', new THREE.BufferAttribute(xyz, 3));
    for (const s of stage.scenes) s.add(new THREE.Line(g, new THREE.LineBasicMaterial({ color: 0xff9900 })));
  }
}

// a configuration's frame at time t: linear between drawn instants (quaternions
// normalised, on one side of the double cover), held at its last one after it fails
const scratch = new Float32Array(FW);
const frameAt = (c, t) => {
  if (c.count === 0) return null;
  const ts = c.times;
  if (t <= ts[0]) return frameOf(c, 0);
  if (t >= ts[c.count - 1]) return frameOf(c, c.count - 1);
  let lo = 0, hi = c.count - 1;
  while (hi - lo > 1) { const m = (lo + hi) >> 1; if (ts[m] <= t) lo = m; else hi = m; }
  const w = (t - ts[lo]) / (ts[hi] - ts[lo]);
  const a = frameOf(c, lo), b = frameOf(c, hi);
  for (let i = 0; i < FW; i++) scratch[i] = a[i] + w * (b[i] - a[i]);
  for (let k = 0; k < nb; k++) {
    const o = 7 * k + 3;
    const dot = a[o] * b[o] + a[o + 1] * b[o + 1] + a[o + 2] * b[o + 2] + a[o + 3] * b[o + 3];
    if (dot < 0) for (let j = 0; j < 4; j++) scratch[o + j] = a[o + j] - w * (b[o + j] + a[o + j]);
    const n = Math.hypot(scratch[o], scratch[o + 1], scratch[o + 2], scratch[o + 3]) || 1;
    for (let j = 0; j < 4; j++) scratch[o + j] /= n;
  }
  return scratch;
};

// energy bars
const measures = [['total_work', 'total work, J'], ['energy_drawn', 'energy drawn, J'], ['energy_absolute', 'absolute energy, J']];
if (configs.some((c) => c.electrical != null)) measures.push(['electrical', 'electrical energy drawn, J']);
const bars = el('section', { class: 'bars', id: 'bars' }, el('h2', { text: 'Energy per configuration' }));
for (const [key, label] of measures) {
  const group = el('div', { class: 'bar-group' }, el('h3', { text: label }));
  const max = Math.max(1e-300, ...configs.map((c) => Math.abs(c[key] ?? 0)));
  for (const c of configs) {
    const v = c[key];
    const row = el('div', { class: 'bar-row' + (c.index === D.selected ? ' selected' : '') });
    row.append(el('span', { class: 'bar-name', text: (c.index === D.selected ? '★ ' : '') + c.name }));
    const track = el('span', { class: 'bar-track' });
    if (v != null) track.append(el('span', { class: 'bar', style: `width:${(100 * Math.abs(v) / max).toFixed(2)}%;background:${c.colour}` }));
    row.append(track, el('span', { class: 'bar-value', text: v != null ? fmt(v) : 'infeasible' }));
    group.append(row);
  }
  bars.append(group);
}
const perDrive = el('div', { class: 'bar-group' }, el('h3', { text: 'work per drive, J' }));
const wmax = Math.max(1e-300, ...configs.flatMap((c) => (c.work ?? []).map(Math.abs)));
for (const c of configs) {
  const row = el('div', { class: 'bar-row' + (c.index === D.selected ? ' selected' : '') });
  row.append(el('span', { class: 'bar-name', text: (c.index === D.selected ? '★ ' : '') + c.name }));
  const cells = el('span', { class: 'drive-bars' });
  D.drives.forEach((d, i) => {
    const v = c.work ? c.work[i] : null;
    const b = el('span', { class: 'drive-bar', title: `${d}: ${v != null ? fmt(v) + ' J' : 'infeasible'}` });
    if (v != null) b.append(el('span', { class: 'bar ' + (v < 0 ? 'neg' : 'pos'), style: `height:${(100 * Math.abs(v) / wmax).toFixed(2)}%;background:${PALETTE[i % PALETTE.length]}` }));
    b.append(el('span', { class: 'drive-name', text: d }));
    cells.append(b);
  });
  row.append(cells);
  perDrive.append(row);
}
bars.append(perDrive);
app.append(bars);

// plots
const plotsSection = el('section', { class: 'plots', id: 'plots' }, el('h2', { text: 'Laws against t' }));
app.append(plotsSection);
const syncKey = uPlot.sync('kidym');
const groups = [
  { key: 'q', title: 'q, rad', from: 0, names: D.coordinates, limits: D.ranges.map((r) => r && [r[0], r[1]]) },
  { key: 'qd', title: 'q̇, rad/s', from: dof, names: D.coordinates, limits: D.rates.map((r) => r != null && [-r, r]) },
  { key: 'qdd', title: 'q̈, rad/s²', from: 2 * dof, names: D.coordinates, limits: [] },
  { key: 'drive', title: 'drive values, N·m', from: 3 * dof, names: D.drives, limits: D.bounds.map((b) => b != null && [-b, b]) },
  { key: 'power', title: 'power, W', from: 4 * dof, names: D.drives, limits: [] },
  { key: 'work', title: 'cumulative work, J', from: 5 * dof, names: D.drives, limits: [], total: true },
];
const plots = [];
const cursors = [];
// a transform, not `left`: moving the 48 cursors then needs no layout of the page
const cursorAt = (u, line) => {
  line.style.transform = `translateX(${u.valToPos(state.t, 'x')}px)`;
};
let hoverDriven = false;
for (const c of configs) {
  const sec = el('div', { class: 'config-plots' + (c.index === D.selected ? ' selected' : ''), 'data-config': c.name });
  sec.append(el('h3', {}, el('span', { class: 'swatch', style: `background:${c.colour}` }), c.name + (c.index === D.selected ? ' ★ selected' : '') +
    (c.feasible ? '' : ` — infeasible at t = ${fmt(c.infeasible_at)} s: ${c.reason}`)));
  const row = el('div', { class: 'plot-row' });
  sec.append(row);
  plotsSection.append(sec);
  c.plots = {};
  if (c.count === 0) { row.append(el('p', { class: 'note', text: 'nothing to plot: infeasible at the first sample' })); continue; }
  const x = Array.from(c.times);
  for (const g of groups) {
    const data = [x];
    const series = [{}];
    g.names.forEach((n, i) => {
      data.push(column(c, g.from + i));
      series.push({ label: n, stroke: PALETTE[i % PALETTE.length], width: 1.5 });
    });
    if (g.total) { data.push(column(c, 6 * dof)); series.push({ label: 'total', stroke: '#000', width: 2, dash: [6, 3] }); }
    const box = el('div', { class: 'plot', 'data-plot': g.key });
    row.append(box);
    const limits = g.limits;
    const u = new uPlot({
      title: g.title, width: 330, height: 190, series, data,
      scales: { x: { time: false, range: [0, T] } },
      legend: { live: true },
      cursor: { sync: { key: syncKey.key } },
      hooks: {
        draw: [(u) => {
          const ctx = u.ctx;
          ctx.save();
          ctx.setLineDash([4, 4]);
          limits.forEach((lim, i) => {
            if (!lim) return;
            ctx.strokeStyle = PALETTE[i % PALETTE.length];
            for (const v of lim) {
              const y = u.valToPos(v, 'y', true);
              if (y < u.bbox.top || y > u.bbox.top + u.bbox.height) continue;
              ctx.beginPath(); ctx.moveTo(u.bbox.left, y); ctx.lineTo(u.bbox.left + u.bbox.width, y); ctx.stroke();
            }
          });
          if (!c.feasible && c.infeasible_at != null) {
            const xf = u.valToPos(c.infeasible_at, 'x', true);
            ctx.strokeStyle = '#c00';
            ctx.beginPath(); ctx.moveTo(xf, u.bbox.top); ctx.lineTo(xf, u.bbox.top + u.bbox.height); ctx.stroke();
          }
          ctx.restore();
        }],
        setCursor: [(u) => {
          if (state.playing || u.cursor.left == null || u.cursor.left < 0 || !u.cursor.event) return;
          hoverDriven = true;
          setTime(u.posToVal(u.cursor.left, 'x'));
        }],
      },
    }, data, box);
    const line = el('div', { class: 'time-cursor' });
    u.over.append(line);
    u.over.addEventListener('click', () => { if (u.cursor.left != null) setTime(u.posToVal(u.cursor.left, 'x')); });
    cursors.push([u, line]);
    plots.push(u);
    c.plots[g.key] = u;
    // the limits are drawn where in view; say them in the title too
    const said = limits.map((l, i) => l && `${g.names[i]} ∈ [${fmt(l[0])}, ${fmt(l[1])}]`).filter(Boolean);
    if (said.length) box.append(el('div', { class: 'limits', text: 'limits (dashed): ' + said.join(', ') }));
  }
}

// the table of the terminal
app.append(el('section', { class: 'table' }, el('h2', { text: 'The numbers (as `kidym run` prints them)' }), el('pre', { id: 'table', text: D.table })));

// the loop
const draw = () => {
  const t0 = performance.now();
  configs.forEach((c, i) => arms[i].update(frameAt(c, state.t)));
  stage.render();
  const pos = Math.round(state.t / T * 1000);
  if (+scrub.value !== pos) scrub.value = pos;
  clock.textContent = `t = ${state.t.toFixed(3)} s`;
  for (const [u, line] of cursors) cursorAt(u, line);
  state.dirty = false;
  state.frames++;
  state.drawMs += performance.now() - t0;
};
state.drawMs = 0;
let lastNow = null;
const loop = (now) => {
  if (state.playing && lastNow != null) {
    let t = state.t + (now - lastNow) / 1000 * state.speed;
    if (t > T) t = 0;
    state.t = t;
    state.dirty = true;
  }
  lastNow = now;
  if (state.dirty) draw();
  requestAnimationFrame(loop);
};
draw();
requestAnimationFrame(loop);

// What the browser tests read.
window.kidymReport = {
  ready: true,
  views: stage.cells.length,
  configurations: configs.map((c) => c.name),
  selected: selName,
  marked: () => stage.cells.filter((c) => c.classList.contains('selected')).map((c) => c.dataset.config),
  setTime: (t) => { setTime(t); draw(); return state.t; },
  time: () => state.t,
  // the tool point as drawn: the tool sphere's position in the scene
  toolPoint: (i) => {
    const m = arms[i].tool;
    if (!arms[i].group.visible || !m.visible) return null;
    const v = m.getWorldPosition(new THREE.Vector3());
    return [v.x, v.y, v.z];
  },
  pixels: () => stage.pixels(),
  seriesCount: (i, key) => { const u = configs[i].plots[key]; return u ? u.series.length - 1 : null; },
  seriesLabels: (i, key) => { const u = configs[i].plots[key]; return u ? u.series.slice(1).map((s) => s.label) : null; },
  fps: (ms) => new Promise((resolve) => {
    state.playing = true;
    const f0 = state.frames, t0 = performance.now(), d0 = state.drawMs;
    setTimeout(() => {
      const n = state.frames - f0;
      state.playing = false;
      state.lastDrawMs = (state.drawMs - d0) / n;
      resolve(n * 1000 / (performance.now() - t0));
    }, ms);
  }),
  hoverDriven: () => hoverDriven,
  // the page's own time per drawn frame (JavaScript and WebGL calls) in the last fps()
  drawMs: () => state.lastDrawMs,
};
