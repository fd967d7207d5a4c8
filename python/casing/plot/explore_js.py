"""The one JavaScript callback of an interactive page's maps (``casing.plot.explorer``).

It runs in the browser on every change of a control and on hover. From the
packed grid (one ``uint16`` column per field and a ``flags`` column, C
order over the grid's axes, in one Bokeh ``ColumnDataSource`` per panel) it
slices the two map axes at the sliders' indices into each panel's map
source, sets the colour scale, the axes and the slider titles, and writes
the readout and the slice's counts into the page's ``#casing-readout`` and
``#casing-counts`` elements. On hover it only moves the readout to the cell
under the mouse.

Arguments (``CustomJS`` args): ``meta_json`` (the page's description, see
``casing.plot.explore_view.meta``), ``cols`` and ``maps`` (the panels'
sources), ``mapper``, ``bar``, ``xr``, ``yr``, ``xaxes``, ``yaxes``,
``field_sel``, ``x_sel``, ``y_sel``, ``scale_sel`` and ``sliders`` (in the
order of ``meta.slider_axes``), ``hatches`` and ``singulars`` (each panel's
overlays: the cells outside a stroke limit, and the singular ones).
"""

from __future__ import annotations

#: The name of the page's state on ``window``.
STATE = "__casing_explore"

CALLBACK = r"""
const S = window.__casing_explore || (window.__casing_explore = {
  meta: JSON.parse(meta_json), cell: null, busy: false, X: -1, Y: -1, base: 0,
});
const meta = S.meta;
const axes = meta.axes;
const NAN = meta.nan_code;
const byName = (n) => axes.findIndex((a) => a.name === n);

function fmt(v, digits) {
  if (!Number.isFinite(v)) return "n/a";
  return String(Number(v.toPrecision(digits)));
}
function unitText(u) { return (u === "" || u === "1") ? "" : " " + u; }
function axisText(a, i) {
  return a.name + " = " + fmt(a.values[i], 6) + (a.unit === "°" ? "°" : " " + a.unit);
}
function field() { return meta.fields[meta.field_keys.indexOf(field_sel.value)]; }
function held(k) {
  const m = meta.slider_axes.indexOf(axes[k].name);
  return m < 0 ? 0 : sliders[m].value;
}
function value(f, p, idx) {
  const code = cols[p].data[f.col][idx];
  if (code === NAN) return NaN;
  return (f.lo[p] + code * f.step[p]) * f.factor;
}
function valueText(f, v) {
  if (f.categories !== null) return Number.isFinite(v) ? f.categories[v] : "none";
  return fmt(v, 5) + unitText(f.unit);
}
function stateText(fl) {
  const parts = [];
  parts.push((fl & 1) ? "reachable" : "outside a stroke limit");
  if (fl & 2) parts.push("singular");
  return parts.join(", ");
}

function readout() {
  const el = document.getElementById("casing-readout");
  if (el === null || S.cell === null) return;
  const f = field();
  const [ix, iy] = S.cell;
  const ax = axes[S.X], ay = axes[S.Y];
  const idx = S.base + ix * ax.stride + iy * ay.stride;
  const index = axes.map((a, k) => (k === S.X ? ix : k === S.Y ? iy : held(k)));
  const pose = axes.map((a, k) => axisText(a, index[k])).join(", ");
  el.replaceChildren();
  el.dataset.index = JSON.stringify(index);
  el.dataset.field = f.key;
  const head = document.createElement("div");
  head.className = "pose";
  head.textContent = pose;
  el.appendChild(head);
  for (let p = 0; p < cols.length; p++) {
    const v = value(f, p, idx);
    const fl = cols[p].data.flags[idx];
    const line = document.createElement("div");
    line.className = "value";
    line.dataset.panel = String(p);
    line.dataset.value = Number.isFinite(v) ? String(v) : "NaN";
    const label = meta.panels.length > 1 ? meta.panels[p] + ": " : "";
    line.textContent = label + f.label + " = " + valueText(f, v) + " (" + stateText(fl) + ")";
    el.appendChild(line);
  }
}

function update() {
  if (S.busy) return;
  S.busy = true;
  try {
    let X = byName(x_sel.value), Y = byName(y_sel.value);
    if (X === Y) {
      // the axis just chosen stays; the other takes the axis it left (a swap)
      const alt = axes.findIndex((a, k) => k !== X && a.n > 1);
      const other = alt >= 0 ? alt : axes.findIndex((a, k) => k !== X);
      if (cb_obj === y_sel) {
        X = S.Y >= 0 && S.Y !== Y ? S.Y : other;
        x_sel.value = axes[X].name;
      } else {
        Y = S.X >= 0 && S.X !== X ? S.X : other;
        y_sel.value = axes[Y].name;
      }
    }
    const moved = X !== S.X || Y !== S.Y;
    S.X = X; S.Y = Y;
    const ax = axes[X], ay = axes[Y];
    const nx = ax.n, ny = ay.n;
    let base = 0;
    for (let k = 0; k < axes.length; k++) {
      if (k !== X && k !== Y) base += held(k) * axes[k].stride;
    }
    S.base = base;
    if (moved || S.cell === null) S.cell = [held(X), held(Y)];
    const f = field();
    let lo = Infinity, hi = -Infinity;
    const counts = [];
    for (let p = 0; p < cols.length; p++) {
      const fl = cols[p].data.flags;
      const n = nx * ny;
      const x = new Float64Array(n), y = new Float64Array(n), w = new Float64Array(n);
      const h = new Float64Array(n), v = new Float64Array(n), sing = new Float64Array(n);
      const hatch = new Array(n), vtext = new Array(n), pose = new Array(n), state = new Array(n);
      let nOut = 0, nSing = 0;
      // the pose in the grid's axis order; the map axes' parts vary per cell
      const parts = axes.map((a, k) => (k === X || k === Y ? null : axisText(a, held(k))));
      const xText = ax.values.map((_, i) => axisText(ax, i));
      const yText = ay.values.map((_, j) => axisText(ay, j));
      for (let j = 0; j < ny; j++) {
        for (let i = 0; i < nx; i++) {
          const r = j * nx + i;
          const idx = base + i * ax.stride + j * ay.stride;
          const val = value(f, p, idx);
          const flag = fl[idx];
          x[r] = ax.values[i]; w[r] = ax.edges[i + 1] - ax.edges[i];
          y[r] = ay.values[j]; h[r] = ay.edges[j + 1] - ay.edges[j];
          v[r] = val;
          if (Number.isFinite(val)) { if (val < lo) lo = val; if (val > hi) hi = val; }
          const reach = (flag & 1) !== 0, sg = (flag & 2) !== 0;
          if (!reach) nOut++;
          if (sg) nSing++;
          hatch[r] = reach ? " " : "/";
          sing[r] = sg ? 1 : 0;
          vtext[r] = f.label + " = " + valueText(f, val);
          parts[X] = xText[i];
          parts[Y] = yText[j];
          pose[r] = parts.join(", ");
          state[r] = stateText(flag);
        }
      }
      maps[p].data = { x, y, w, h, v, hatch, sing, vtext, pose, state };
      // the marked cells, each overlay drawn with one pattern or colour
      const overlays = [
        [hatches[p], (r) => hatch[r] === "/"],
        [singulars[p], (r) => sing[r] === 1],
      ];
      for (const [src, mark] of overlays) {
        const rows = [];
        for (let r = 0; r < n; r++) if (mark(r)) rows.push(r);
        src.data = {
          x: rows.map((r) => x[r]), y: rows.map((r) => y[r]),
          w: rows.map((r) => w[r]), h: rows.map((r) => h[r]),
        };
      }
      counts.push([nOut, nSing]);
    }
    if (f.categories !== null) {
      const k = f.categories.length;
      mapper.palette = meta.category_palette.slice(0, Math.max(k, 1));
      mapper.low = -0.5; mapper.high = k - 0.5;
    } else {
      mapper.palette = meta.palette;
      if (scale_sel.value === "grid") { lo = f.glo; hi = f.ghi; }
      if (!Number.isFinite(lo) || !Number.isFinite(hi)) { lo = 0; hi = 1; }
      if (!(hi > lo)) { lo -= 0.5; hi += 0.5; }
      mapper.low = lo; mapper.high = hi;
    }
    bar.title = f.label + (f.unit === "" || f.unit === "1" ? "" : " (" + f.unit + ")");
    xr.start = ax.edges[0]; xr.end = ax.edges[nx];
    yr.start = ay.edges[0]; yr.end = ay.edges[ny];
    const alabel = (a) => a.name + " (" + a.unit + ")";
    for (const a of xaxes) a.axis_label = alabel(ax);
    for (const a of yaxes) a.axis_label = alabel(ay);
    for (let m = 0; m < sliders.length; m++) {
      const k = byName(meta.slider_axes[m]);
      const onMap = k === X || k === Y;
      sliders[m].disabled = onMap;
      sliders[m].title = axisText(axes[k], sliders[m].value) + (onMap ? " (a map axis)" : "");
    }
    const el = document.getElementById("casing-counts");
    if (el !== null) {
      el.textContent = counts.map((c, p) =>
        (meta.panels.length > 1 ? meta.panels[p] + ": " : "") +
        "outside a stroke limit (hatched) " + c[0] + ", singular (red) " + c[1] + " of " +
        (nx * ny) + " cells").join("; ");
    }
  } finally {
    S.busy = false;
  }
  readout();
}

if (cb_data !== undefined && cb_data !== null && cb_data.index !== undefined) {
  const ind = cb_data.index.indices;
  if (ind !== undefined && ind.length > 0 && S.X >= 0) {
    const nx = axes[S.X].n;
    S.cell = [ind[0] % nx, Math.floor(ind[0] / nx)];
    readout();
  }
} else {
  update();
}
"""
