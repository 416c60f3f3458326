// SPDX-License-Identifier: MPL-2.0
// isosym report page: a three.js view of the mesh coloured by correspondence, local asymmetry
// or partial-symmetry membership, plus the tables and plots of a result folder. Bundled with
// three.js into one classic script (viewer.js) so the page works when opened from disk.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

import { HEAT_STOPS, css, elementColor, gradient, labelColor, ramp, srgbByteToLinear } from './colors.js';
import { decode, load, registry } from './data.js';
import { fmt, paretoPlot, spaceScatter, sweepPlot } from './plots.js';

const reg = registry();
const meta = reg.meta || {};
const symmetries = meta.symmetries || [];
const parts = (meta.partial && meta.partial.points) || [];
const hash = new URLSearchParams(location.hash.slice(1));
const shot = hash.get('shot');  // "viewer" | "space": picture mode for isosym report --png

// ---------------------------------------------------------------- DOM helpers
function h(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  for (const c of children) if (c !== null && c !== undefined) e.append(c);
  return e;
}

// Nested objects (parameters.zoomout, parameters.guide) as dotted keys; null as "none".
function kvTable(obj, digits = 4) {
  const t = h('table', { class: 'kv' });
  const rows = (o, prefix) => {
    for (const [k, v] of Object.entries(o || {})) {
      if (v && typeof v === 'object' && !Array.isArray(v)) {
        rows(v, `${prefix}${k}.`);
        continue;
      }
      const val = typeof v === 'number' ? fmt(v, digits) : Array.isArray(v) ? JSON.stringify(v) : v === null ? 'none' : String(v);
      t.append(h('tr', {}, h('td', { text: prefix + k }), h('td', { text: val })));
    }
  };
  rows(obj, '');
  return t;
}

function symmetryName(k) {
  const s = symmetries[k];
  if (!s) return `map ${k}`;
  const order = s.kind === 'identity' ? '' : ` (order ${s.order || '?'})`;
  return `${k}: ${s.kind}${order}`;
}

// ---------------------------------------------------------------- page skeleton
const app = document.getElementById('isosym-app') || document.body;
const missing = document.getElementById('isosym-missing');
if (missing) missing.remove();
if (shot) document.body.classList.add('shot', `shot-${shot}`);

const group = meta.group || null;
const subtitle = [];
if (meta.mesh) subtitle.push(`${meta.mesh.vertices} vertices, ${meta.mesh.faces} faces`);
if (symmetries.length) subtitle.push(`${symmetries.length} symmetries (identity included)`);
if (meta.method) subtitle.push(`method: ${meta.method}`);
const header = h('div', { class: 'hide-in-shot' },
  h('p', { class: 'subtitle' },
    group ? h('span', { class: 'badge', id: 'group-name', text: group.name }) : null,
    subtitle.join(' · ')));
app.querySelector('h1')?.classList.add('hide-in-shot');
app.append(header);

const layout = h('div', { class: 'layout' });
const colViewer = h('div', { class: 'col-viewer' });
const colSide = h('div', { class: 'col-side hide-in-shot' });
layout.append(colViewer, colSide);
app.append(layout);

// Controls.
const modes = [];
if (symmetries.length) modes.push(['correspondence', 'Correspondence'], ['asymmetry', 'Local asymmetry']);
if (symmetries.some((s) => s.area_asymmetry)) modes.push(['area', 'Area asymmetry (signed)']);
if (symmetries.some((s) => s.rigid)) modes.push(['mirror', 'Mirror distance (rigid)']);
if (symmetries.some((s) => s.rigid && s.rigid.surface)) modes.push(['surface', 'Mirror to surface (rigid, signed)']);
if (symmetries.length && meta.regions) modes.push(['regions', 'Paired regions']);
if (parts.length) modes.push(['membership', 'Part membership'], ['partmap', 'Partial correspondence']);
// The modes that show one symmetry (the symmetry selector applies to them).
const SYMMETRY_MODES = new Set(['correspondence', 'asymmetry', 'area', 'mirror', 'surface', 'regions']);
const modeSelect = h('select', { id: 'mode-select' },
  ...modes.map(([v, label]) => h('option', { value: v, text: label })));
const symSelect = h('select', { id: 'symmetry-select' },
  ...symmetries.map((s, k) => h('option', { value: String(k), text: symmetryName(k) })));
const partSelect = h('select', { id: 'part-select' },
  ...parts.map((p, k) => h('option', {
    value: String(k),
    text: `part ${k}: area ${fmt(p.area_fraction, 2)}, λ ${fmt(p.lambda, 3)}${p.pareto ? ' (Pareto)' : ''}`,
  })));
const compareBox = h('input', { type: 'checkbox', id: 'compare-box', checked: '' });
const controls = h('div', { class: 'controls hide-in-shot' },
  modes.length ? h('label', {}, 'Show ', modeSelect) : null,
  symmetries.length ? h('label', { id: 'symmetry-control' }, 'Symmetry ', symSelect) : null,
  parts.length ? h('label', { id: 'part-control' }, 'Part ', partSelect) : null,
  h('label', { title: 'Draw the shape with its own colours on the left: a point and its image have the same colour' },
    compareBox, ' identity beside'));
const viewerBox = h('div', { id: 'viewer' });
const caption = h('div', { class: 'caption' });
viewerBox.append(caption, h('div', { class: 'hint hide-in-shot', text: 'drag: rotate · wheel: zoom · right drag: pan' }));
const colorbar = h('div', { class: 'colorbar', id: 'colorbar' });
// A reflection's fixed curve parts the surface in two halves; their areas measure its asymmetry.
// Guided detection: how far the symmetry puts the guide's landmarks from where the guide says.
function guideNote(s) {
  if (!(s.guide_points || []).length) return '';
  return ` Guide: ${s.guide_points.length} landmarks, the farthest ${fmt(s.guide_error_max, 4)} of the diameter ` +
    `from where the pairs say (mean ${fmt(s.guide_error_mean, 4)}).`;
}

function halvesNote(curve) {
  if (!curve || !(curve.area_positive_raw + curve.area_negative_raw > 0)) return '';
  const total = curve.area_positive_raw + curve.area_negative_raw;
  return ` The fixed curve parts the surface into halves of ${fmt(curve.area_positive_raw / total, 4)} and ` +
    `${fmt(curve.area_negative_raw / total, 4)} of the area (imbalance ${fmt(curve.area_imbalance, 4)}).`;
}
colViewer.append(controls, viewerBox, colorbar);

// ---------------------------------------------------------------- three.js view
const state = {
  mode: hash.get('mode') || (modes.length ? modes[0][0] : 'none'),
  symmetry: Number(hash.get('symmetry') ?? (symmetries.length > 1 ? 1 : 0)),
  part: Number(hash.get('part') ?? 0),
  compare: hash.get('compare') !== '0',
  region: hash.has('region') ? Number(hash.get('region')) : null,  // a highlighted region pair
};
if (!modes.some(([v]) => v === state.mode) && modes.length) state.mode = modes[0][0];
const clampIndex = (k, n) => (Number.isInteger(k) && k >= 0 && k < n ? k : 0);
state.symmetry = clampIndex(state.symmetry, symmetries.length);
state.part = clampIndex(state.part, parts.length);
modeSelect.value = state.mode;
symSelect.value = String(state.symmetry);
partSelect.value = String(state.part);
compareBox.checked = state.compare;

let view = null;  // {renderer, scene, camera, controls, main, ref, colors, base, n}

function initView() {
  if (!reg.mesh) {
    viewerBox.append(h('p', { class: 'note', text: 'No mesh in this folder: nothing to draw.' }));
    return;
  }
  const m = reg.mesh;
  const positions = decode(m.positions);
  const indices = decode(m.indices);
  const base = decode(m.colors);
  const n = positions.length / 3;
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    viewerBox.append(h('p', { class: 'error', text: `WebGL is not available in this browser: ${e.message}` }));
    return;
  }
  renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
  renderer.setClearColor(0xeef1f5, 1);
  viewerBox.prepend(renderer.domElement);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(35, 1, 1e-3, 1e4);
  scene.add(camera);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x667080, 1.6));
  const light = new THREE.DirectionalLight(0xffffff, 1.6);
  light.position.set(0.5, 1, 2);
  camera.add(light);

  const posAttr = new THREE.BufferAttribute(positions, 3);
  const indexAttr = new THREE.BufferAttribute(indices, 1);
  function makeMesh() {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', posAttr);
    g.setIndex(indexAttr);
    g.computeVertexNormals();
    const colors = new Float32Array(n * 3);
    g.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    // Pushed back a little in depth, so that curves drawn on the surface stay in front of it.
    const mat = new THREE.MeshLambertMaterial({
      vertexColors: true, side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
    });
    return new THREE.Mesh(g, mat);
  }
  const main = makeMesh();
  const ref = makeMesh();
  const refColors = ref.geometry.getAttribute('color');
  for (let i = 0; i < 3 * n; ++i) refColors.array[i] = srgbByteToLinear(base[i]);
  refColors.needsUpdate = true;
  main.geometry.computeBoundingBox();
  const box = main.geometry.boundingBox;
  const size = new THREE.Vector3();
  box.getSize(size);
  const center = new THREE.Vector3();
  box.getCenter(center);
  // Viewing frame from the bounding box: z up unless z is the thinnest axis (then y); the
  // camera looks along the thinner of the two others, so the shape shows its widest side.
  const ext = [size.x, size.y, size.z];
  const axis = (k) => new THREE.Vector3(k === 0 ? 1 : 0, k === 1 ? 1 : 0, k === 2 ? 1 : 0);
  const up = ext[2] <= Math.min(ext[0], ext[1]) ? 1 : 2;
  const rest = [0, 1, 2].filter((k) => k !== up);
  const back = ext[rest[0]] <= ext[rest[1]] ? rest[0] : rest[1];
  const side = rest[0] === back ? rest[1] : rest[0];
  const upVec = axis(up), backVec = axis(back);
  const rightVec = new THREE.Vector3().crossVectors(upVec, backVec);
  const frame = { up: upVec, back: backVec, right: rightVec, h: ext[up], w: ext[side], d: ext[back] };
  // Both copies centred; the reference one to the left of the main one.
  const gap = frame.w * 1.15 + 0.05 * size.length();
  main.position.copy(center).multiplyScalar(-1);
  ref.position.copy(center).multiplyScalar(-1).addScaledVector(rightVec, -gap);
  scene.add(main, ref);
  camera.up.copy(upVec);

  const controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;
  view = {
    renderer, scene, camera, controls, main, ref, base, n, frame, gap, frames: 0, curve: null, poles: [], marks: [],
    poleGeometry: new THREE.SphereGeometry(0.012 * size.length(), 16, 12),
    poleMaterial: new THREE.MeshBasicMaterial({ color: 0x111111 }),
    targetMaterial: new THREE.MeshBasicMaterial({ color: 0xffffff }),
    imageMaterial: new THREE.MeshBasicMaterial({ color: 0xd0208a }),
  };
  controls.addEventListener('change', render);
  window.addEventListener('resize', () => { resize(); fit(); render(); });
  resize();
  fit();
}

function resize() {
  const w = viewerBox.clientWidth || 640, hgt = viewerBox.clientHeight || 480;
  view.renderer.setSize(w, hgt, false);
  view.camera.aspect = w / hgt;
  view.camera.updateProjectionMatrix();
}

// Frames the visible copies.
function fit() {
  const f = view.frame;
  const both = view.ref.visible;
  const target = new THREE.Vector3().addScaledVector(f.right, both ? -view.gap / 2 : 0);
  const width = f.w + (both ? view.gap : 0);
  const tan = Math.tan((view.camera.fov * Math.PI) / 360);
  // Distance at which the box fits vertically and horizontally, plus its depth and a margin.
  const dist = 1.12 * Math.max(f.h / 2 / tan, width / 2 / (tan * view.camera.aspect)) + f.d / 2;
  view.camera.position.copy(target).addScaledVector(f.back, dist);
  view.camera.near = dist / 100;
  view.camera.far = dist * 100;
  view.camera.updateProjectionMatrix();
  view.controls.target.copy(target);
  view.controls.update();
}

function render() {
  if (!view) return;
  view.renderer.render(view.scene, view.camera);
  view.frames++;
}

// Heat colours for one value per vertex, full scale the largest |value| but at least `floor`
// (so a near-symmetric shape stays near neutral instead of its noise filling the ramp); signed
// values are centred on 0. Returns the full scale.
function heatColors(a, floor, signed) {
  let hi = floor;
  for (let v = 0; v < a.length; ++v) hi = Math.max(hi, Math.abs(a[v]));
  setColors((v, rgb) => {
    const c = ramp(HEAT_STOPS, signed ? 0.5 + 0.5 * a[v] / hi : a[v] / hi);
    rgb[0] = c[0]; rgb[1] = c[1]; rgb[2] = c[2];
  });
  return hi;
}

function setColors(fn) {
  const attr = view.main.geometry.getAttribute('color');
  const a = attr.array;
  const rgb = [0, 0, 0];
  for (let v = 0; v < view.n; ++v) {
    fn(v, rgb);
    a[3 * v] = srgbByteToLinear(rgb[0]);
    a[3 * v + 1] = srgbByteToLinear(rgb[1]);
    a[3 * v + 2] = srgbByteToLinear(rgb[2]);
  }
  attr.needsUpdate = true;
}

// The reference copy: its own correspondence colours, or (regions mode) its region labels.
function setRefColors(fn) {
  const attr = view.ref.geometry.getAttribute('color');
  const a = attr.array;
  const rgb = [0, 0, 0];
  for (let v = 0; v < view.n; ++v) {
    if (fn) fn(v, rgb);
    else { rgb[0] = view.base[3 * v]; rgb[1] = view.base[3 * v + 1]; rgb[2] = view.base[3 * v + 2]; }
    a[3 * v] = srgbByteToLinear(rgb[0]);
    a[3 * v + 1] = srgbByteToLinear(rgb[1]);
    a[3 * v + 2] = srgbByteToLinear(rgb[2]);
  }
  attr.needsUpdate = true;
  view.refLabelled = !!fn;
}

// Region label colours; grey where unlabelled or outside the highlighted pair.
function regionPainter(labels, highlight) {
  const none = labels.BYTES_PER_ELEMENT === 2 ? 65535 : 0xffffffff;
  return (label, rgb) => {
    if (label === none || (highlight && !highlight.has(label))) {
      rgb[0] = rgb[1] = rgb[2] = label === none ? 185 : 215;
      return;
    }
    const c = labelColor(label);
    rgb[0] = c[0]; rgb[1] = c[1]; rgb[2] = c[2];
  };
}

function showColorbar(label, lo, hi, note) {
  colorbar.replaceChildren(...[
    h('div', { text: label }),
    h('div', { class: 'ramp', style: `background: ${gradient(HEAT_STOPS)}` }),
    h('div', { class: 'ticks' }, ...[lo, (lo + hi) / 2, hi].map((x) => h('span', { text: String(Number(x.toPrecision(3))) }))),
    note ? h('div', { class: 'note', text: note }) : null].filter(Boolean));
}

async function update() {
  document.body.dataset.state = 'loading';
  const symCtl = document.getElementById('symmetry-control');
  const partCtl = document.getElementById('part-control');
  const usesSym = SYMMETRY_MODES.has(state.mode);
  if (symCtl) symCtl.style.display = usesSym ? '' : 'none';
  if (partCtl) partCtl.style.display = usesSym ? 'none' : '';
  highlightRows();
  showRegionTable();
  if (!view) {
    document.body.dataset.state = 'ready';
    return;
  }
  const base = view.base;
  if (view.curve) {
    view.main.remove(view.curve);
    view.curve.geometry.dispose();
    view.curve.material.dispose();
    view.curve = null;
  }
  for (const m of view.poles) view.main.remove(m);
  view.poles = [];
  for (const m of view.marks) {
    view.main.remove(m);
    if (m.isLineSegments) m.geometry.dispose();
  }
  view.marks = [];
  let curveSegments = 0;
  let guidePoints = 0;
  try {
    if (usesSym) {
      const k = state.symmetry;
      const s = symmetries[k];
      const data = await load(`symmetry_${k}`, s.data);
      if (data.curve) {
        // The reflection's fixed curve (its intrinsic symmetry curve), on the surface.
        const g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.BufferAttribute(decode(data.curve), 3));
        view.curve = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: 0x111111 }));
        view.main.add(view.curve);
        curveSegments = g.getAttribute('position').count / 2;
      }
      // A rotation's fixed points (poles), as small black balls.
      for (const p of s.fixed_points || []) {
        const ball = new THREE.Mesh(view.poleGeometry, view.poleMaterial);
        ball.position.set(p.position[0], p.position[1], p.position[2]);
        view.main.add(ball);
        view.poles.push(ball);
      }
      // Guided detection's landmarks (detect --pairs): a white ball where the guide sends each
      // point, a magenta one where this symmetry does, and a line between them.
      const guide = s.guide_points || [];
      const ends = [];
      for (const p of guide) {
        for (const [at, material] of [[p.target_position, view.targetMaterial], [p.image_position, view.imageMaterial]]) {
          const ball = new THREE.Mesh(view.poleGeometry, material);
          ball.position.set(at[0], at[1], at[2]);
          view.main.add(ball);
          view.marks.push(ball);
        }
        ends.push(...p.target_position, ...p.image_position);
      }
      if (guide.length) {
        const g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(ends), 3));
        const lines = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: 0xd0208a }));
        view.main.add(lines);
        view.marks.push(lines);
      }
      guidePoints = guide.length;
      if (state.mode === 'regions') {
        // x takes the colour of the region g(x) lies in; the copy beside shows the regions.
        const map = decode(data.map);
        const labels = decode((await load('regions', meta.regions.data)).labels);
        const pair = regionPair(s);
        const paint = regionPainter(labels, pair);
        setColors((v, rgb) => paint(labels[map[v]], rgb));
        setRefColors((v, rgb) => paint(labels[v], rgb));
        caption.textContent = `${symmetryName(k)}: x has the colour of the region g(x) lies in` +
          (state.compare ? ' (left: the regions)' : '') + (pair ? `; regions ${[...pair].join(' and ')} only` : '');
        colorbar.replaceChildren(h('div', { class: 'note', text:
          'A region of the right copy coloured as its partner on the left maps onto it; ' +
          'the table lists each region\'s partner, overlap and area ratio.' }));
      } else if (state.mode === 'correspondence') {
        const map = decode(data.map);
        setColors((v, rgb) => {
          const w = map[v];
          rgb[0] = base[3 * w]; rgb[1] = base[3 * w + 1]; rgb[2] = base[3 * w + 2];
        });
        caption.textContent = `${symmetryName(k)}: x has the colour of g(x)` + (state.compare ? ' (left: the shape\'s own colours)' : '') +
          (curveSegments ? '; black: the fixed curve' : '') + ((s.fixed_points || []).length ? '; black: the fixed points' : '') +
          (guidePoints ? '; white: where the guide pairs send its landmarks, magenta: where this symmetry does' : '');
        colorbar.replaceChildren(h('div', { class: 'note',
          text: `Mean distortion ${fmt(s.distortion_mean)}, max ${fmt(s.distortion_max)} (fractions of the diameter). ` +
            'Points of matching colour correspond under the selected symmetry.' + halvesNote(s.fixed_curve) + guideNote(s) }));
      } else if (state.mode === 'area') {
        // Signed: red where the part is larger than its image, blue where smaller, light at 0.
        const a = data.area ? decode(data.area) : new Float32Array(view.n);
        const hi = heatColors(a, 0.05, true);  // full scale at least ±0.05 (5% of area)
        caption.textContent = `${symmetryName(k)}: signed area asymmetry (red: larger than its image)`;
        showColorbar('log(area / image area), made odd under the symmetry (scale of this symmetry, at least ±0.05)', -hi, hi,
          '0.26 ≈ 30% more area than the mirror part; a part and its image read opposite values.');
      } else if (state.mode === 'mirror') {
        // How far each vertex's partner lies from where the best rigid motion puts it.
        const a = data.mirror ? decode(data.mirror) : new Float32Array(view.n);
        const D = (meta.detect_mesh && meta.detect_mesh.diameter) || 1;
        const hi = heatColors(a, 0.01 * D, false);  // full scale at least 1% of the diameter
        const fit = s.rigid || {};
        const plane = fit.plane ? ` Mirror plane: normal (${fit.plane.normal.map((x) => fmt(x, 3)).join(', ')}), ` +
          `offset ${fmt(fit.plane.offset, 4)}.` : '';
        caption.textContent = `${symmetryName(k)}: distance of each partner from its rigid ${fit.plane ? 'mirror' : 'motion'} position`;
        showColorbar('mirror distance (fraction of the diameter; at least 0.01 full scale)', 0, hi / D,
          `RMS ${fmt(fit.rms_over_diameter, 4)} of the diameter.${plane} On a posed body this measures the pose.`);
      } else if (state.mode === 'surface') {
        // Signed distance of each mirrored vertex to the surface: red outside (the part reaches
        // beyond its partner's mirror image), blue inside.
        const a = data.surface ? decode(data.surface) : new Float32Array(view.n);
        const D = (meta.detect_mesh && meta.detect_mesh.diameter) || 1;
        const hi = heatColors(a, 0.01 * D, true);  // at least ±1% of the diameter, as the mirror distance
        const surface = (s.rigid && s.rigid.surface) || {};
        caption.textContent = `${symmetryName(k)}: signed distance of each vertex's rigid mirror image to the surface (red: outside)`;
        showColorbar('distance to the surface (fraction of the diameter; at least ±0.01 full scale)', -hi / D, hi / D,
          `RMS ${fmt(surface.rms_over_diameter, 4)} of the diameter. Only the offset across the surface counts, ` +
          'not the map sliding along it; a part longer than its partner reads red where it reaches beyond.');
      } else {
        const a = data.asymmetry ? decode(data.asymmetry) : new Float32Array(view.n);
        let hi = 0;
        for (let v = 0; v < a.length; ++v) hi = Math.max(hi, a[v]);
        if (!(hi > 0)) hi = 1;
        setColors((v, rgb) => {
          const c = ramp(HEAT_STOPS, a[v] / hi);
          rgb[0] = c[0]; rgb[1] = c[1]; rgb[2] = c[2];
        });
        caption.textContent = `${symmetryName(k)}: local asymmetry`;
        const D = meta.detect_mesh && meta.detect_mesh.diameter;
        if (D) showColorbar('local asymmetry (fraction of the geodesic diameter; scale of this symmetry)', 0, hi / D, null);
        else showColorbar('local asymmetry (mesh units; scale of this symmetry)', 0, hi, null);
      }
    } else if (!parts.length) {
      // Only a mesh (e.g. a space-only folder): its own correspondence colours.
      setColors((v, rgb) => {
        rgb[0] = base[3 * v]; rgb[1] = base[3 * v + 1]; rgb[2] = base[3 * v + 2];
      });
      caption.textContent = 'the shape (no symmetry maps in this folder: run isosym detect on it)';
    } else {
      const k = state.part;
      const p = parts[k];
      const data = await load(`part_${k}`, p.data);
      const u = decode(data.membership);
      if (state.mode === 'membership') {
        setColors((v, rgb) => {
          const c = ramp(HEAT_STOPS, u[v]);
          rgb[0] = c[0]; rgb[1] = c[1]; rgb[2] = c[2];
        });
        caption.textContent = `part ${k}: membership u (λ = ${fmt(p.lambda)}, area ${fmt(p.area_fraction, 2)})`;
        showColorbar('membership u (1 = in the symmetric part)', 0, 1, null);
      } else {
        const map = data.map ? decode(data.map) : null;
        const outside = map ? (map.BYTES_PER_ELEMENT === 2 ? 65535 : 0xffffffff) : -1;
        setColors((v, rgb) => {
          const w = map ? map[v] : outside;
          if (w === outside) {
            rgb[0] = rgb[1] = rgb[2] = 185;
          } else {
            rgb[0] = base[3 * w]; rgb[1] = base[3 * w + 1]; rgb[2] = base[3 * w + 2];
          }
        });
        caption.textContent = `part ${k}: partial correspondence (grey: outside the part)`;
        colorbar.replaceChildren(h('div', { class: 'note', text: 'Inside the part, x has the colour of its image.' }));
      }
    }
  } catch (e) {
    caption.textContent = `error: ${e.message}`;
  }
  if (state.mode !== 'regions' && view.refLabelled) setRefColors(null);
  const compareModes = state.mode === 'correspondence' || state.mode === 'partmap' || state.mode === 'regions';
  const wasVisible = view.ref.visible;
  view.ref.visible = state.compare && compareModes;
  if (wasVisible !== view.ref.visible || view.frames === 0) fit();
  render();
  document.body.dataset.state = 'ready';
  document.body.dataset.symmetry = String(state.symmetry);
  document.body.dataset.mode = state.mode;
  document.body.dataset.curveSegments = String(curveSegments);
  document.body.dataset.fixedPoints = String(view.poles.length);
  document.body.dataset.guidePoints = String(guidePoints);
  document.body.dataset.region = state.region === null ? '' : String(state.region);
}

// ---------------------------------------------------------------- side panels
let symRows = [];
let partRows = [];
function highlightRows() {
  symRows.forEach((r, k) => r.classList.toggle('selected', k === state.symmetry));
  partRows.forEach((r, k) => r.classList.toggle('selected', k === state.part));
}

function selectSymmetry(k) {
  state.symmetry = k;
  symSelect.value = String(k);
  if (!SYMMETRY_MODES.has(state.mode)) {
    state.mode = 'correspondence';
    modeSelect.value = state.mode;
  }
  return update();
}

function selectPart(k) {
  state.part = k;
  partSelect.value = String(k);
  if (state.mode !== 'membership' && state.mode !== 'partmap') {
    state.mode = 'membership';
    modeSelect.value = state.mode;
  }
  return update();
}

if (symmetries.length) {
  colSide.append(h('h2', { text: 'Symmetries' }));
  const t = h('table', { id: 'symmetry-table' },
    h('tr', {}, ...['#', 'kind', 'order', 'reverses orientation', 'distortion mean', 'distortion max', 'asymmetry max']
      .map((x, i) => h('th', { class: i === 1 ? 'left' : '', text: x }))));
  symmetries.forEach((s, k) => {
    const r = h('tr', { class: 'selectable', onclick: () => selectSymmetry(k) },
      h('td', { text: String(k) }), h('td', { class: 'left', text: s.kind }), h('td', { text: String(s.order) }),
      h('td', { text: s.orientation_reversing ? 'yes' : 'no' }),
      h('td', { text: fmt(s.distortion_mean, 4) }), h('td', { text: fmt(s.distortion_max, 4) }),
      h('td', { text: fmt(s.global_asymmetry, 4) }));
    symRows.push(r);
    t.append(r);
  });
  colSide.append(t, h('p', { class: 'note', text: 'Distortion and asymmetry as fractions of the geodesic diameter. Click a row to show it.' }));
}

// Paired regions (detect --regions / --region-seeds): each region of the selected symmetry,
// the region its image falls in, how much of it does, and how their areas compare.
const regionPanel = symmetries.some((s) => s.regions) ? h('div', { id: 'region-panel' }) : null;
if (regionPanel) colSide.append(regionPanel);

// The highlighted region and its partner under symmetry s, or null.
function regionPair(s) {
  if (state.region === null || !s || !s.regions) return null;
  const r = s.regions.find((x) => x.label === state.region);
  return r ? new Set([r.label, r.partner]) : null;
}

function selectRegion(label) {
  state.region = state.region === label ? null : label;
  if (state.mode !== 'regions' && meta.regions) {
    state.mode = 'regions';
    modeSelect.value = state.mode;
  }
  return update();
}

function swatch(label) {
  return h('span', { class: 'swatch', style: `background:${label >= 0 ? css(labelColor(label)) : '#b9b9b9'}` });
}

function showRegionTable() {
  if (!regionPanel) return;
  const s = symmetries[state.symmetry];
  if (!s || !s.regions) {
    regionPanel.replaceChildren(h('h2', { text: 'Paired regions' }),
      h('p', { class: 'note', text: `${symmetryName(state.symmetry)} pairs no regions (the identity maps each onto itself).` }));
    return;
  }
  const t = h('table', { id: 'region-table' },
    h('tr', {}, ...['region', 'partner', 'overlap', 'area', 'partner area', 'area ratio', 'asymmetry mean', 'area asymmetry', 'mirror distance', 'to surface']
      .map((x) => h('th', { text: x }))));
  for (const r of s.regions) {
    const row = h('tr', { class: 'selectable', onclick: () => selectRegion(r.label) },
      h('td', {}, swatch(r.label), ` ${r.label}`), h('td', {}, swatch(r.partner), ` ${r.partner >= 0 ? r.partner : '–'}`),
      h('td', { text: fmt(r.overlap, 3) }), h('td', { text: fmt(r.area, 4) }), h('td', { text: fmt(r.partner_area, 4) }),
      h('td', { text: fmt(r.area_ratio, 3) }), h('td', { text: fmt(r.asymmetry_mean, 4) }),
      h('td', { text: r.area_asymmetry_mean === undefined ? '–' : fmt(r.area_asymmetry_mean, 3) }),
      h('td', { text: r.mirror_distance_mean === undefined ? '–' : fmt(r.mirror_distance_mean, 4) }),
      h('td', { text: r.surface_distance_mean === undefined ? '–' : fmt(r.surface_distance_mean, 4) }));
    row.classList.toggle('selected', r.label === state.region);
    t.append(row);
  }
  regionPanel.replaceChildren(h('h2', { text: `Paired regions under ${symmetryName(state.symmetry)}` }), t,
    h('p', { class: 'note', text: 'Partner: the region most of the image falls in; overlap: the share of the region that does; ' +
      'area ratio: area / partner area (> 1: the larger); asymmetry as a fraction of the diameter; area asymmetry: ' +
      'the mean signed log area ratio (> 0: larger than its image); mirror distance: the mean distance of the ' +
      'partners from their rigid mirror positions, a fraction of the diameter. Click a row to show that pair.' }));
}

if (group) {
  colSide.append(h('h2', { text: `Group: ${group.name}` }));
  const info = [`order ${group.order}`];
  if (group.aliases && group.aliases.length) info.push(`also ${group.aliases.join(', ')}`);
  if (group.generators) info.push(`generators ${JSON.stringify(group.generators)}`);
  if (group.abelian !== undefined) info.push(group.abelian ? 'abelian' : 'not abelian');
  if (group.closed !== undefined && !group.closed) info.push('composition table not closed');
  colSide.append(h('p', { class: 'note', text: info.join(' · ') }));
  if (group.cayley && group.cayley.length) {
    const N = group.cayley.length;
    const t = h('table', { class: 'cayley', id: 'cayley-table' },
      h('tr', {}, h('th', { text: '∘' }), ...group.cayley.map((_, b) => h('th', { text: String(b) }))));
    group.cayley.forEach((row, a) => {
      t.append(h('tr', {}, h('th', { text: String(a) }),
        ...row.map((c, b) => h('td', { text: c >= 0 ? String(c) : '·', style: c >= 0 ? `background:${elementColor(c, N)}` : '',
          title: `${a} ∘ ${b} = ${c >= 0 ? c : 'none within δ'}` }))));
    });
    colSide.append(t, h('p', { class: 'note', text: 'Row a, column b: the symmetry nearest to a ∘ b (a after b).' }));
  }
}

// Symmetry space (paper Sec. 3, Figs. 13-17).
if (meta.space) {
  const sp = meta.space;
  const section = h('div', { id: 'space-plot' });
  const title = h('h2', { class: 'hide-in-shot', text: 'Symmetry space' });
  const pr = sp.parameters || {};
  const note = h('p', { class: 'note hide-in-shot', text:
    `${(sp.points || []).length} candidate maps embedded by SMACOF in R^${pr.dim || 2} ` +
    `(d_Π ${pr.metric || 'max'} form, normalised stress ${fmt(sp.normalized_stress)}); ` +
    `${(sp.clusters || []).length} clusters of maps with distortion ≤ ${fmt(pr.cluster_epsilon_over_R, 2)} R, ` +
    `${sp.symmetry_clusters ?? '?'} of them detected symmetries (labelled, click to show).` });
  section.append(spaceScatter(sp, symmetries, (k) => selectSymmetry(k)));
  const target = shot === 'space' ? app : colSide;
  target.append(title, note, section);
  if (sp.clusters && sp.clusters.length && shot !== 'space') {
    const t = h('table', { id: 'cluster-table' },
      h('tr', {}, ...['cluster', 'symmetry', 'name', 'maps', 'least distortion on the samples'].map((x) => h('th', { text: x }))));
    sp.clusters.forEach((c) => t.append(h('tr', {},
      h('td', { text: String(c.label) }), h('td', { text: c.symmetry >= 0 ? String(c.symmetry) : '–' }),
      h('td', { class: 'left', text: c.name || '' }), h('td', { text: String(c.size) }),
      h('td', { text: fmt(c.distortion_min, 4) }))));
    colSide.append(t);
  }
  if (sp.epsilon_sweep && sp.epsilon_sweep.length && shot !== 'space') {
    colSide.append(h('h2', { text: 'Clusters against ε (Fig. 14)' }), sweepPlot(sp.epsilon_sweep, sp.covering_radius_over_diameter),
      h('p', { class: 'note', text: 'Maps with distortion up to ε, grouped by single linkage at δ: small ε keeps only the identity, growing ε adds the symmetries, large ε merges everything.' }));
  }
  if (shot === 'space') layout.style.display = 'none';
}

// Partial symmetries (paper Sec. 5, Figs. 20-25).
if (parts.length) {
  colSide.append(h('h2', { text: 'Partial symmetries' }),
    paretoPlot(parts, (k) => selectPart(k)));
  const t = h('table', { id: 'part-table' },
    h('tr', {}, ...['part', 'λ', 'η', 'area', 'boundary', 'distortion mean', 'Pareto'].map((x) => h('th', { text: x }))));
  parts.forEach((p, k) => {
    const r = h('tr', { class: 'selectable', onclick: () => selectPart(k) },
      h('td', { text: String(k) }), h('td', { text: fmt(p.lambda) }), h('td', { text: fmt(p.eta) }),
      h('td', { text: fmt(p.area_fraction, 3) }), h('td', { text: fmt(p.boundary_length, 3) }),
      h('td', { text: fmt(p.distortion_mean, 4) }), h('td', { text: p.pareto ? 'yes' : '' }));
    partRows.push(r);
    t.append(r);
  });
  colSide.append(t);
}

// Parameters and timings.
const tables = h('div', { class: 'tables' });
if (meta.parameters) tables.append(h('div', {}, h('h2', { text: 'Detection parameters' }), kvTable(meta.parameters)));
if (meta.timings_s) tables.append(h('div', {}, h('h2', { text: 'Detection timings (s)' }), kvTable(meta.timings_s, 3)));
if (meta.space && meta.space.parameters) tables.append(h('div', {}, h('h2', { text: 'Space parameters' }), kvTable(meta.space.parameters)));
if (meta.space && meta.space.timings_s) tables.append(h('div', {}, h('h2', { text: 'Space timings (s)' }), kvTable(meta.space.timings_s, 3)));
if (meta.partial && meta.partial.parameters) tables.append(h('div', {}, h('h2', { text: 'Partial parameters' }), kvTable(meta.partial.parameters)));
if (meta.partial && meta.partial.timings_s) tables.append(h('div', {}, h('h2', { text: 'Partial timings (s)' }), kvTable(meta.partial.timings_s, 3)));
const tablesBox = h('div', { class: 'hide-in-shot' }, tables,
  h('p', { class: 'note', text: `isosym ${meta.isosym_version || ''} report; opens from disk, no network.` }));
app.append(tablesBox);

// ---------------------------------------------------------------- events and start
modeSelect.addEventListener('change', () => { state.mode = modeSelect.value; update(); });
symSelect.addEventListener('change', () => { state.symmetry = Number(symSelect.value); update(); });
partSelect.addEventListener('change', () => { state.part = Number(partSelect.value); update(); });
compareBox.addEventListener('change', () => { state.compare = compareBox.checked; update(); });

if (shot !== 'space') initView();
else viewerBox.remove();

// Test and scripting hooks (tests/browser/report_test.mjs).
window.isosymViewer = {
  selectSymmetry,
  selectPart,
  setMode: (m) => { state.mode = m; modeSelect.value = m; return update(); },
  selectRegion,
  state: () => ({ ...state, frames: view ? view.frames : 0, webgl: !!view }),
  /** Pixel statistics of the canvas: how much of it differs from the background, and a hash. */
  pixels() {
    if (!view) return null;
    render();
    const c = view.renderer.domElement;
    const cv = document.createElement('canvas');
    cv.width = c.width;
    cv.height = c.height;
    const ctx = cv.getContext('2d');
    ctx.drawImage(c, 0, 0);
    const d = ctx.getImageData(0, 0, cv.width, cv.height).data;
    let drawn = 0, hashv = 0;
    const bg = [0xee, 0xf1, 0xf5];
    for (let i = 0; i < d.length; i += 4) {
      if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 12) {
        drawn++;
        hashv = (hashv * 31 + d[i] * 7 + d[i + 1] * 13 + d[i + 2]) >>> 0;
      }
    }
    return { width: cv.width, height: cv.height, drawn, fraction: drawn / (cv.width * cv.height), hash: hashv };
  },
};
update();
