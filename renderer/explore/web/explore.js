// The explorer's page: controls for every noise parameter, and views that the server renders
// through its JSON API (docs/explore.md). Each view has a channel; a change aborts the view's
// request in flight and the server supersedes it, so dragging a slider never queues work.
const $ = (id) => document.getElementById(id);

const state = {
  type: 'isotropic', K: 1, a: 0.05, F0: 0.0625, w0: Math.PI / 4,
  F0min: 0.0625, F0max: 0.0625, w0min: 0, w0max: 2 * Math.PI,
  impulses: 64, seed: 1, seeding: 'mixed', window: 'truncated',
  viewZoom: 1, colormap: '', ramp: [[0, '#000000'], [1, '#ffffff']],
  zoom: 1, tilt: 0, material: 'ground', slot: 'baseColorTexture', uvScale: 128,
  reliefHeight: 1, normalScale: 1,
};
let config = null;
const explore = { state, timings: [], phases: [], updates: 0, errors: [], previewSpp: 0, lastError: '' };
window.explore = explore;

// --- query strings -------------------------------------------------------------------------
function noiseFields() {
  const f = { type: state.type, K: state.K, a: state.a, impulses: state.impulses,
              seed: state.seed, seeding: state.seeding };
  if (state.window !== 'truncated') f.window = state.window;
  if (state.type === 'bandlimited') {
    f['F0-range'] = `${state.F0min},${state.F0max}`;
    f['w0-range'] = `${state.w0min},${state.w0max}`;
  } else {
    f.F0 = state.F0;
    if (state.type === 'anisotropic') f.w0 = state.w0;
  }
  return f;
}
function colourFields() {
  if (state.colormap === 'custom') return { ramp: rampString() };
  return state.colormap ? { colormap: state.colormap } : {};
}
function rampString() {
  return [...state.ramp].sort((x, y) => x[0] - y[0]).map(([p, c]) => `${p}:${c}`).join(',');
}
function query(extra) {
  return new URLSearchParams({ ...noiseFields(), ...colourFields(), ...extra }).toString();
}
function relief() { return state.slot === 'normalTexture'; }
function lookFields() {
  const f = { material: state.material, slot: state.slot, 'uv-scale': state.uvScale };
  if (relief()) { f.height = state.reliefHeight; f['normal-scale'] = state.normalScale; }
  return f;
}

// --- requests: one in flight per channel ---------------------------------------------------
const inFlight = {};
async function request(channel, path, params) {
  if (inFlight[channel]) inFlight[channel].abort();
  const ctl = new AbortController();
  inFlight[channel] = ctl;
  const url = `${path}?${query({ ...params, channel })}`;
  const res = await fetch(url, { signal: ctl.signal });
  if (inFlight[channel] === ctl) delete inFlight[channel];
  if (res.status === 409) return null;  // superseded: a newer request is on its way
  if (!res.ok) {
    let message = `${res.status}`;
    try { message = (await res.json()).error; } catch (e) { /* not JSON */ }
    throw new Error(message);
  }
  return res;
}
function isAbort(e) { return e && e.name === 'AbortError'; }

async function drawPng(canvasId, res) {
  const bitmap = await createImageBitmap(await res.blob());
  const canvas = $(canvasId);
  if (canvas.width !== bitmap.width || canvas.height !== bitmap.height) {
    canvas.width = bitmap.width;
    canvas.height = bitmap.height;
  }
  canvas.getContext('2d').drawImage(bitmap, 0, 0);
}

// The server's display mapping (output/noise_image.h): t = 0.5 + 0.5 n / (3 sigma), clamped,
// through the ramp in display values, rounded to 8 bits.
async function drawFloats(canvasId, res) {
  const w = Number(res.headers.get('X-Width')), h = Number(res.headers.get('X-Height'));
  const sigma = Number(res.headers.get('X-Sigma'));
  const values = new Float32Array(await res.arrayBuffer());
  const canvas = $(canvasId);
  if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
  const ctx = canvas.getContext('2d');
  const image = ctx.createImageData(w, h);
  // One 32-bit store per pixel from the ramp's table: the colouring is on the critical path.
  const lut = rampTable().words, out = new Uint32Array(image.data.buffer);
  const k = sigma > 0 ? 4095 * 0.5 / (3 * sigma) : 0;
  for (let i = 0; i < w * h; ++i) {
    const t = 2047.5 + k * values[i];
    out[i] = lut[t > 0 ? Math.min(Math.round(t), 4095) : 0];
  }
  ctx.putImageData(image, 0, 0);
}
// The ramp at 4096 steps of t, RGBA bytes (finer than 8-bit output can tell apart), made again
// only when the colours change.
let rampCache = { key: null };
function rampTable() {
  const key = state.colormap === 'custom' ? `custom:${rampString()}` : state.colormap;
  if (rampCache.key === key) return rampCache;
  const bytes = new Uint8ClampedArray(4096 * 4);
  const linear = new Float32Array(4096 * 3);  // for three.js, which wants linear colours
  for (let k = 0; k < 4096; ++k) {
    const c = rampColour(k / 4095);
    for (let j = 0; j < 3; ++j) {
      bytes[4 * k + j] = Math.round(c[j] * 255);
      linear[3 * k + j] = Math.pow(c[j], 2.2);
    }
    bytes[4 * k + 3] = 255;
  }
  rampCache = { key, bytes, words: new Uint32Array(bytes.buffer), linear };
  return rampCache;
}

function showStatus(text, isError) {
  const s = $('status');
  s.textContent = text;
  s.classList.toggle('error', !!isError);
  if (isError) { explore.errors.push(text); explore.lastError = text; }
}

// --- the views -----------------------------------------------------------------------------
let changedAt = 0;
async function updateMain() {
  const t0 = changedAt;
  try {
    const scale = 1 / state.viewZoom;
    // Raw floats, coloured here: no PNG to encode or decode on the critical path.
    // Each step's end, for the latency benchmark's breakdown (bench/explore_latency.py).
    const marks = [performance.now()];
    // Both at once: the server renders the raster once (the spectrum's request waits for the
    // noise's render) and takes its FFT while the page colours the noise.
    const pending = request('spectrum', '/api/spectrum', { res: 512, scale });
    pending.catch(() => {});  // its error, if any, is met below
    const noise = await request('noise', '/api/noise', { res: 512, scale, format: 'f32' });
    if (!noise) return;
    marks.push(performance.now());
    await drawFloats('noise', noise);
    marks.push(performance.now());
    const spectrum = await pending;
    if (!spectrum) return;
    marks.push(performance.now());
    await drawPng('spectrum', spectrum);
    marks.push(performance.now());
    const ms = performance.now() - t0;
    explore.timings.push(ms);
    explore.phases.push({ wait: marks[0] - t0, noise: marks[1] - marks[0], colour: marks[2] - marks[1],
                          spectrum: marks[3] - marks[2], draw: marks[4] - marks[3] });
    explore.updates += 1;
    $('status').dataset.updates = String(explore.updates);
    explore.lastError = '';
    showStatus(`noise + spectrum on screen ${ms.toFixed(0)} ms after the change`);
  } catch (e) {
    if (!isAbort(e)) showStatus(e.message, true);
  } finally {
    // The other views follow the main ones, so that they do not compete for the cores.
    if (t0 === changedAt) {
      updateFiltering();
      updateHeight();
      updatePreview();
    }
  }
}

async function updateDerived() {
  try {
    const res = await request('sigma', '/api/sigma', {
      ...lookFields(), scale: 1 / state.zoom, tilt: state.tilt });
    if (!res) return;
    const s = await res.json();
    $('derived').textContent =
      `kernel radius r = ${s.radius.toPrecision(4)} noise units (${(s.radius / state.viewZoom).toPrecision(3)} px); ` +
      `sigma = ${s.sigma.toPrecision(4)}; impulse density ${s.impulseDensity.toPrecision(3)} per unit²`;
    $('relief-note').textContent =
      `RMS slope of the bumps ${s.slopeRms.toPrecision(3)} ` +
      `(${(Math.atan(s.slopeRms) * 180 / Math.PI).toFixed(1)}°); filtered at the filtering view's ` +
      `zoom ${s.filteredSlopeRms.toPrecision(3)}: the rest goes to the roughness`;
  } catch (e) { if (!isAbort(e)) showStatus(e.message, true); }
}

async function updateFiltering() {
  const view = { res: 256, scale: 1 / state.zoom, tilt: state.tilt };
  document.querySelectorAll('.zoom-label').forEach((el) => {
    el.textContent = `${state.zoom} units/px` + (state.tilt ? `, tilted ${state.tilt}°` : '');
  });
  const t0 = changedAt;
  try {
    const raw = await request('unfiltered', '/api/noise', { ...view, filter: 'none' });
    if (raw && t0 === changedAt) await drawPng('unfiltered', raw);
    const filtered = await request('filtered', '/api/noise', { ...view, filter: 'analytic' });
    if (filtered && t0 === changedAt) await drawPng('filtered', filtered);
  } catch (e) { if (!isAbort(e)) showStatus(e.message, true); }
}

let snippets = null;
async function updateSnippets() {
  try {
    const res = await request('snippets', '/api/snippets', { ...lookFields(), res: 512, scale: 1 / state.viewZoom });
    if (!res) return;
    snippets = await res.json();
    $('command-noise').textContent = snippets.commands.noise;
    $('command-render').textContent = snippets.commands.render;
    $('overlay-json').textContent = JSON.stringify(snippets.overlay, null, 2);
    $('extension-json').textContent = JSON.stringify(snippets.extension, null, 2);
  } catch (e) { if (!isAbort(e)) showStatus(e.message, true); }
}

let previewJob = 0;
async function updatePreview() {
  if (!config || !config.lookdev.available) {
    $('preview-caption').textContent = 'look-dev: no scene (started with --no-preview)';
    return;
  }
  const job = ++previewJob;
  let spp = 0;
  try {
    for (;;) {
      const res = await request('preview', '/api/preview', { ...lookFields(), spp });
      if (!res || job !== previewJob) return;
      await drawPng('preview', res);
      spp = Number(res.headers.get('X-Spp'));
      explore.previewSpp = spp;
      $('preview-caption').textContent =
        `look-dev: ${config.lookdev.scene}, ${spp} spp (first frame ${res.headers.get('X-First-Frame-Ms')} ms)`;
      if (res.headers.get('X-Done') === '1') return;
    }
  } catch (e) { if (!isAbort(e)) showStatus(e.message, true); }
}

// --- height view (three.js, when the build found it) ---------------------------------------
let height = null;
async function initHeight() {
  if (!config.heightView) {
    $('height-caption').textContent = 'height view unavailable: three.js was not installed (scripts/setup-node)';
    return;
  }
  const THREE = await import('three');
  const { OrbitControls } = await import('/three/OrbitControls.js');
  const el = $('height');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setSize(el.clientWidth, el.clientHeight);
  el.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x202428);
  const camera = new THREE.PerspectiveCamera(40, el.clientWidth / el.clientHeight, 0.01, 100);
  camera.position.set(0, -2.2, 1.6);
  camera.up.set(0, 0, 1);
  const controls = new OrbitControls(camera, renderer.domElement);
  scene.add(new THREE.AmbientLight(0xffffff, 0.35));
  const sun = new THREE.DirectionalLight(0xffffff, 2.2);
  sun.position.set(-1, -1, 1.4);
  scene.add(sun);
  const n = 160;
  const geometry = new THREE.PlaneGeometry(2, 2, n - 1, n - 1);
  geometry.setAttribute('color', new THREE.BufferAttribute(new Float32Array(n * n * 3), 3));
  const mesh = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.8 }));
  scene.add(mesh);
  const draw = () => renderer.render(scene, camera);
  controls.addEventListener('change', draw);
  height = { THREE, geometry, n, draw };
  draw();
}
function rampColour(t) {
  const stops = state.colormap === 'custom' ? [...state.ramp].sort((x, y) => x[0] - y[0])
    : state.colormap ? config.colormaps[state.colormap] : [[0, '#000000'], [1, '#ffffff']];
  const rgb = (hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16) / 255);
  if (t <= stops[0][0]) return rgb(stops[0][1]);
  for (let i = 1; i < stops.length; ++i) {
    if (t <= stops[i][0]) {
      const [p0, c0] = stops[i - 1], [p1, c1] = stops[i];
      const u = p1 > p0 ? (t - p0) / (p1 - p0) : 1;
      const a = rgb(c0), b = rgb(c1);
      return a.map((v, k) => v + u * (b[k] - v));
    }
  }
  return rgb(stops[stops.length - 1][1]);
}
async function updateHeight() {
  if (!height) return;
  const t0 = changedAt;
  try {
    const n = height.n;
    // The centre of the noise view at its own sampling, so the relief resolves each kernel.
    const offset = ((512 - n) / 2) * state.viewZoom;
    const res = await request('height', '/api/noise', { res: n, scale: 1 / state.viewZoom, x: offset, y: offset, format: 'f32' });
    if (!res) return;
    const sigma = Number(res.headers.get('X-Sigma')) || 1;
    const values = new Float32Array(await res.arrayBuffer());
    // A change since: its own update follows the main views; this one would only hold up the
    // main thread (the mesh and a software-GL frame are the page's longest tasks).
    if (t0 !== changedAt) return;
    const pos = height.geometry.attributes.position, col = height.geometry.attributes.color;
    // Relief: the height field H = height N / sigma (times the normal scale) to scale, the mesh
    // spanning 2 units for n pixels of the view; otherwise +-3 sigma as a fixed 0.3.
    const unitsPerMesh = 2 / (n * state.viewZoom);
    const lut = rampTable().linear;
    for (let i = 0; i < n * n; ++i) {
      const t = Math.min(Math.max(0.5 + 0.5 * values[i] / (3 * sigma), 0), 1);
      pos.setZ(i, relief()
        ? state.normalScale * state.reliefHeight * (values[i] / sigma) * unitsPerMesh
        : (t - 0.5) * 0.3);
      const k = 3 * Math.round(t * 4095);
      col.setXYZ(i, lut[k], lut[k + 1], lut[k + 2]);
    }
    pos.needsUpdate = true;
    col.needsUpdate = true;
    height.geometry.computeVertexNormals();
    height.draw();
    $('height-caption').textContent = relief()
      ? `relief to scale: height ${state.reliefHeight} noise units per σ (drag to orbit)`
      : 'height: the centre of the noise view, ±3σ (drag to orbit)';
  } catch (e) { if (!isAbort(e)) showStatus(e.message, true); }
}

// --- controls ------------------------------------------------------------------------------
let scheduled = false;
// The views that follow the main ones: still loading on a change, they show settings the user
// has left, and their renders would hold the cores that the new noise and spectrum need.
const followers = ['unfiltered', 'filtered', 'height', 'preview'];
function cancelFollowers() {
  const stale = followers.filter((c) => inFlight[c]);
  if (!stale.length) return;
  for (const c of stale) { inFlight[c].abort(); delete inFlight[c]; }
  fetch(`/api/cancel?channels=${stale.join(',')}`).catch(() => {});
}
function changed(what) {
  changedAt = performance.now();
  cancelFollowers();
  if (scheduled) return;
  scheduled = true;
  // A task, not requestAnimationFrame: frames wait for the compositor, which on a software GL
  // (headless, or a machine without a GPU) is busy with the height view for up to seconds.
  // Changes within one task still coalesce.
  setTimeout(() => {
    scheduled = false;
    updateMain();
    updateDerived();
    updateSnippets();
  }, 0);
}

function showTypeFields() {
  document.querySelectorAll('.only-single').forEach((e) => { e.hidden = state.type === 'bandlimited'; });
  document.querySelectorAll('.only-aniso').forEach((e) => { e.hidden = state.type !== 'anisotropic'; });
  document.querySelectorAll('.only-band').forEach((e) => { e.hidden = state.type !== 'bandlimited'; });
  document.querySelectorAll('.only-relief').forEach((e) => { e.hidden = !relief(); });
}

function buildParam(div) {
  const name = div.dataset.name, min = Number(div.dataset.min), max = Number(div.dataset.max);
  const log = div.dataset.log === '1';
  const label = document.createElement('span');
  label.textContent = `${div.dataset.label || name} `;
  const range = document.createElement('input');
  range.type = 'range';
  range.id = `${name}-slider`;
  range.min = 0; range.max = 1000; range.step = 1;
  const number = document.createElement('input');
  number.type = 'number';
  number.id = name;
  number.min = min; number.max = max; number.step = div.dataset.step;
  const unit = document.createElement('span');
  unit.className = 'unit';
  unit.textContent = ` ${div.dataset.unit || ''}`;
  const toSlider = (v) => 1000 * (log ? Math.log(v / min) / Math.log(max / min) : (v - min) / (max - min));
  const fromSlider = (s) => {
    const u = s / 1000;
    const v = log ? min * Math.pow(max / min, u) : min + u * (max - min);
    const step = Number(div.dataset.step);
    return Math.round(v / step) * step;
  };
  const set = (v) => {
    state[name] = v;
    number.value = String(Number(v.toPrecision(6)));
    range.value = String(toSlider(v));
  };
  range.addEventListener('input', () => { set(fromSlider(Number(range.value))); changed(name); });
  number.addEventListener('change', () => {
    const v = Number(number.value);
    if (Number.isFinite(v)) { set(v); changed(name); }
  });
  set(state[name]);
  div.append(label, range, number, unit);
}

function buildRampEditor() {
  const list = $('ramp-stops');
  list.replaceChildren();
  state.ramp.forEach((stop, i) => {
    const row = document.createElement('div');
    row.className = 'ramp-stop';
    const pos = document.createElement('input');
    pos.type = 'number'; pos.min = 0; pos.max = 1; pos.step = 0.01; pos.value = stop[0];
    const colour = document.createElement('input');
    colour.type = 'color'; colour.value = stop[1];
    const remove = document.createElement('button');
    remove.type = 'button'; remove.textContent = '×';
    remove.disabled = state.ramp.length <= 2;
    pos.addEventListener('change', () => { stop[0] = Math.min(Math.max(Number(pos.value), 0), 1); drawRamp(); changed('ramp'); });
    colour.addEventListener('input', () => { stop[1] = colour.value; drawRamp(); changed('ramp'); });
    remove.addEventListener('click', () => { state.ramp.splice(i, 1); buildRampEditor(); changed('ramp'); });
    row.append(pos, colour, remove);
    list.append(row);
  });
  drawRamp();
}
function drawRamp() {
  const c = $('ramp-preview'), ctx = c.getContext('2d');
  for (let x = 0; x < c.width; ++x) {
    const [r, g, b] = rampColour((x + 0.5) / c.width);
    ctx.fillStyle = `rgb(${r * 255},${g * 255},${b * 255})`;
    ctx.fillRect(x, 0, 1, c.height);
  }
}

function download(name, text) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type: 'application/json' }));
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
async function copy(text) {
  try { await navigator.clipboard.writeText(text); showStatus('copied'); }
  catch (e) { showStatus('copy failed (select the text below instead)', true); }
}

async function init() {
  config = await (await fetch('/api/config')).json();
  explore.config = config;
  const cm = $('colormap');
  for (const name of Object.keys(config.colormaps)) {
    const o = document.createElement('option');
    o.value = name; o.textContent = name;
    cm.insertBefore(o, cm.lastElementChild);
  }
  $('impulses').max = config.defaults.maxImpulses;
  if (config.lookdev.available) {
    const sel = $('material');
    config.lookdev.materials.forEach((m, i) => {
      const o = document.createElement('option');
      o.value = m || String(i); o.textContent = m || `material ${i}`;
      sel.append(o);
    });
    if (!config.lookdev.materials.includes(state.material)) state.material = sel.value;
    sel.value = state.material;
  }
  $('save-overlay').hidden = !config.save;
  try { await initHeight(); } catch (e) { $('height-caption').textContent = `height view failed: ${e.message}`; }
  changed('init');
}

document.querySelectorAll('.param').forEach(buildParam);
for (const id of ['type', 'seeding', 'window', 'material', 'slot']) {
  $(id).addEventListener('change', () => {
    state[id] = $(id).value;
    if (id === 'type' || id === 'slot') showTypeFields();
    changed(id);
  });
}
$('seed').addEventListener('change', () => {
  const v = Number($('seed').value);
  if (Number.isInteger(v) && v >= 0) { state.seed = v; changed('seed'); }
});
$('colormap').addEventListener('change', () => {
  state.colormap = $('colormap').value;
  $('ramp-editor').hidden = state.colormap !== 'custom';
  if (state.colormap === 'custom') buildRampEditor();
  changed('colormap');
});
$('ramp-add').addEventListener('click', () => { state.ramp.push([0.5, '#808080']); buildRampEditor(); changed('ramp'); });
$('download-overlay').addEventListener('click', () => { if (snippets) download('overlay.json', JSON.stringify(snippets.overlay, null, 2) + '\n'); });
$('copy-noise').addEventListener('click', () => snippets && copy(snippets.commands.noise));
$('copy-render').addEventListener('click', () => snippets && copy(snippets.commands.render));
$('save-overlay').addEventListener('click', async () => {
  const name = prompt('file name in the save folder', 'overlay.json');
  if (!name) return;
  try {
    const res = await request('save', '/api/save', { ...lookFields(), name });
    if (res) showStatus(`saved ${(await res.json()).saved}`);
  } catch (e) { showStatus(e.message, true); }
});
showTypeFields();

// For tests and scripts: the query of the current state, the requests in flight, and setting a
// control as a user would (the input event included).
explore.query = query;
explore.inFlight = inFlight;
explore.set = (name, value) => {
  const el = $(name);
  el.value = String(value);
  el.dispatchEvent(new Event(el.tagName === 'SELECT' || el.type === 'number' ? 'change' : 'input'));
};
init().catch((e) => showStatus(`start-up failed: ${e.message}`, true));
