// The viewer page: wires the view, the panels and the server together. Each
// concern lives in its own module; this file holds the page's state (the mesh,
// the constraint list, the field shown, the result) and the order of updates.
import * as THREE from 'three';
import * as api from './api.js';
import { Viewport } from './scene.js';
import { InputMesh } from './input_mesh.js';
import { Markers } from './markers.js';
import { SurfacePicker } from './picking.js';
import { makeItem, toConstraintFile, fromConstraintFile } from './constraints.js';
import { ConstraintPanel } from './constraint_panel.js';
import { OptionsPanel } from './options_panel.js';
import { RemeshRunner } from './remesh_job.js';
import { ResultView } from './result_view.js';
import { renderStats } from './stats_panel.js';
import { initLegend, updateLegend, renderCritical } from './legend.js';
import { setResultDownloads, saveText, bindFilePicker } from './downloads.js';

const $ = (id) => document.getElementById(id);

const state = {
  meshInfo: null, // MESHINFO of the mesh shown
  input: null, // InputMesh
  items: [], // the constraint list (constraints.js)
  selected: null, // id of the selected constraint
  pending: null, // curve or loop being drawn
  field: null, // the last POST /api/field answer shown
  fieldBusy: false,
  fieldAgain: false,
  uploadLimit: null,
  jobId: null, // the result shown
};

const viewport = new Viewport($('viewport'));
const markers = new Markers();
const result = new ResultView();
viewport.scene.add(markers.group, result.group);
const constraintPanel = new ConstraintPanel({
  onSelect: (id) => select(id),
  onDelete: (id) => deleteItem(id),
  onFinish: () => finishPending(),
  onCancel: () => cancelPending(),
});
const optionsPanel = new OptionsPanel();
const runner = new RemeshRunner();
initLegend();
setResultDownloads(null);

function status(message, isError = false) {
  $('status').textContent = message;
  $('status').classList.toggle('error', isError);
}

function fail(err) {
  console.error(err);
  status(err.message ?? String(err), true);
  if (err.status === 409) reloadFromServer();
}

// ---- the mesh ------------------------------------------------------------

async function reloadFromServer() {
  const s = await api.getState();
  $('version').textContent = s.version ? `v${s.version}` : '';
  state.uploadLimit = s.limits?.upload_bytes ?? null;
  $('upload-limit').textContent = state.uploadLimit ? `up to ${formatBytes(state.uploadLimit)}` : '';
  if (s.mesh) await showMesh(s.mesh);
  else status('No mesh loaded: open a mesh file (or drop one on the view).');
}

function formatBytes(n) {
  return n >= 1 << 20 ? `${Math.round(n / (1 << 20))} MB` : `${Math.round(n / 1024)} kB`;
}

async function showMesh(meshInfo) {
  status(`Loading ${meshInfo.name}…`);
  const geometry = await api.getGeometry();
  if (state.input) {
    viewport.scene.remove(state.input.group);
    state.input.dispose();
  }
  state.meshInfo = meshInfo;
  state.input = new InputMesh(geometry);
  state.items = [];
  state.selected = null;
  state.pending = null;
  state.field = null;
  state.jobId = null;
  result.clear();
  setResultDownloads(null);
  $('result-section').hidden = true;
  $('show-result').disabled = $('show-lines').disabled = $('show-beside').disabled = true;
  $('show-result').checked = $('show-lines').checked = $('show-beside').checked = false;
  $('show-input').checked = true;
  viewport.scene.add(state.input.group);
  markers.setScale(meshInfo.diagonal);
  optionsPanel.setMeshScale(meshInfo.diagonal);
  viewport.fit(meshInfo.bbox);
  const info = meshInfo.info ?? {};
  $('mesh-name').textContent = meshInfo.name;
  $('mesh-name').classList.remove('muted');
  $('mesh-info').textContent =
    `${info.vertices} vertices, ${info.faces} faces, ${info.components} component(s), ` +
    `genus ${info.genus}, ${info.boundary_loops} boundary loop(s)`;
  applyViewToggles();
  refreshConstraints();
  document.body.dataset.mesh = meshInfo.id;
  document.title = `${meshInfo.name} — hquad viewer`;
  await updateField();
}

async function openMeshFile(file) {
  if (state.uploadLimit && file.size > state.uploadLimit) {
    status(`${file.name} is ${formatBytes(file.size)}: the server takes files up to ${formatBytes(state.uploadLimit)} (hquad serve --max-upload-mb)`, true);
    return;
  }
  try {
    status(`Uploading ${file.name} (${formatBytes(file.size)})…`);
    await showMesh(await api.uploadMesh(file));
  } catch (err) {
    fail(err);
  }
}

// ---- the field -----------------------------------------------------------

function constraintFile() {
  return toConstraintFile(state.items, state.input);
}

/**
 * Solves the field for the current list and shows it. Edits made while a
 * solve is under way are folded into one more solve after it, so the view
 * always ends on the latest list without queueing a request per edit.
 */
async function updateField() {
  if (!state.input) return;
  if (state.fieldBusy) {
    state.fieldAgain = true;
    return;
  }
  state.fieldBusy = true;
  document.body.dataset.fieldState = 'solving';
  try {
    do {
      state.fieldAgain = false;
      const input = state.input;
      const started = performance.now();
      const field = await api.solveField(input.meshId, constraintFile(), optionsPanel.weights());
      const solved = performance.now();
      const u = await api.getFieldValues(field.field);
      if (state.input !== input || state.fieldAgain) continue;
      input.fieldValues = u;
      applyViewToggles();
      state.field = field;
      markers.setCriticalPoints(field.points);
      // Time from the edit to the new field on screen (the frame after the
      // upload to the GPU), shown beside the server's solve time.
      await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
      field.timing = { request_ms: solved - started, on_screen_ms: performance.now() - started };
      renderCritical(field);
      const c = field.critical;
      status(`Field: ${c.minima.length} minima, ${c.maxima.length} maxima, ${c.saddles.length} saddles` +
        (state.items.length ? '' : ' (automatic constraints)') + (field.morse_ok ? '' : ' — Morse check failed'));
      document.body.dataset.fieldState = 'ready';
    } while (state.fieldAgain);
  } catch (err) {
    // The list stays as the user made it (so it can be fixed); the view
    // shows no field rather than one that does not belong to the list.
    state.field = null;
    if (state.input) state.input.fieldValues = null;
    applyViewToggles();
    markers.setCriticalPoints([]);
    renderCritical(null);
    document.body.dataset.fieldState = 'error';
    fail(err);
  } finally {
    state.fieldBusy = false;
    viewport.requestRender();
  }
}

// ---- constraint editing --------------------------------------------------

function refreshConstraints() {
  if (!state.input) return;
  markers.setConstraints(state.items, state.input, state.selected, state.pending);
  constraintPanel.render(state.items, state.input, state.selected, state.pending);
  viewport.requestRender();
}

function select(id) {
  state.selected = state.selected === id ? null : id;
  refreshConstraints();
}

function deleteItem(id) {
  state.items = state.items.filter((it) => it.id !== id);
  if (state.selected === id) state.selected = null;
  refreshConstraints();
  updateField();
}

function finishPending() {
  const p = state.pending;
  if (!p) return;
  const need = p.shape === 'loop' ? 3 : 2;
  if (p.anchors.length < need) {
    status(`A ${p.shape} needs at least ${need} points.`, true);
    return;
  }
  state.items.push(p);
  state.selected = p.id;
  state.pending = null;
  refreshConstraints();
  updateField();
}

function cancelPending() {
  state.pending = null;
  refreshConstraints();
}

function replaceItems(items) {
  state.items = items;
  state.selected = null;
  state.pending = null;
  refreshConstraints();
  return updateField();
}

function onSurfaceClick(vertex) {
  let mode;
  try {
    mode = constraintPanel.clickMode();
  } catch (err) {
    status(err.message, true);
    return;
  }
  const anchor = { vertex, position: null };
  if (mode.shape === 'point') {
    const item = makeItem('point', mode.value, [anchor]);
    state.items.push(item);
    state.selected = item.id;
    refreshConstraints();
    updateField();
    return;
  }
  if (!state.pending || state.pending.shape !== mode.shape) state.pending = makeItem(mode.shape, mode.value, []);
  state.pending.value = mode.value;
  state.pending.anchors.push(anchor);
  refreshConstraints();
}

new SurfacePicker(viewport, () => state.input, markers, {
  onClick: onSurfaceClick,
  onPinDown: (pick) => {
    state.selected = pick.id;
    refreshConstraints();
  },
  onDrag: (pick, vertex) => {
    const item = state.items.find((it) => it.id === pick.id) ?? (state.pending?.id === pick.id ? state.pending : null);
    if (!item || item.anchors[pick.anchor].vertex === vertex) return;
    item.anchors[pick.anchor] = { vertex, position: null };
    refreshConstraints();
    // The field follows the pin while it moves: solves are coalesced, so
    // this asks for at most one more solve after the one under way.
    if (item !== state.pending) updateField();
  },
  onDragEnd: (pick, moved) => {
    if (moved && state.pending?.id !== pick.id) updateField();
  },
  onHover: (hit) => {
    const el = $('hover');
    if (!hit || !state.input) {
      el.textContent = '';
      return;
    }
    const u = state.input.fieldValues?.[hit.vertex];
    el.textContent = `vertex ${state.input.inputVertex[hit.vertex]}` + (u === undefined ? '' : ` · u = ${u.toFixed(3)}`);
  },
});

$('auto-constraints').addEventListener('click', () => fillAutomatic('auto'));
$('diameter-constraints').addEventListener('click', () => fillAutomatic('diameter'));
$('clear-constraints').addEventListener('click', () => replaceItems([]));

async function fillAutomatic(method) {
  if (!state.input) return;
  try {
    const file = await api.autoConstraints(state.input.meshId, method);
    await replaceItems(fromConstraintFile(file, state.input));
  } catch (err) {
    fail(err);
  }
}

$('save-constraints').addEventListener('click', () => {
  if (!state.input) return;
  const name = (state.meshInfo?.name ?? 'mesh').replace(/\.[^.]*$/, '');
  saveText(`${name}_constraints.json`, JSON.stringify(constraintFile(), null, 2) + '\n');
});

bindFilePicker('load-constraints', 'constraint-file', async (file) => {
  if (!state.input) return;
  try {
    let parsed;
    try {
      parsed = JSON.parse(await file.text());
    } catch (e) {
      throw new Error(`${file.name}: not valid JSON (${e.message})`);
    }
    await replaceItems(fromConstraintFile(parsed, state.input));
    status(`Loaded ${file.name}: ${state.items.length} constraint(s).`);
  } catch (err) {
    fail(err);
  }
});

bindFilePicker('open-mesh', 'mesh-file', openMeshFile);

// ---- view toggles --------------------------------------------------------

function applyViewToggles() {
  const input = state.input;
  const resultShown = $('show-result').checked && !!result.mesh;
  // Beside: the result moved right by the input's width and a gap, the input
  // shown, so the two can be compared at once.
  const beside = $('show-beside').checked && resultShown && !!state.meshInfo;
  if (beside) $('show-input').checked = true;
  const [lo, hi] = state.meshInfo?.bbox ?? [[0, 0, 0], [0, 0, 0]];
  result.group.position.x = beside ? (hi[0] - lo[0]) * 1.15 : 0;
  if (input) {
    input.surface.visible = $('show-input').checked;
    input.wireframe.visible = $('show-wireframe').checked && $('show-input').checked;
    input.setField($('show-field').checked ? input.fieldValues ?? null : null);
    const n = Math.round(Number($('isoline-count').value));
    input.material.uniforms.isolines.value = Number.isFinite(n) && n > 0 ? Math.min(n, 200) : 0;
  }
  markers.group.visible = $('show-markers').checked;
  result.meshGroup.visible = resultShown;
  result.setLinesVisible($('show-lines').checked && !!result.mesh);
  const fieldShown = !!input && $('show-input').checked && $('show-field').checked && !!input.fieldValues;
  updateLegend({
    visible: !!input && (fieldShown || $('show-markers').checked || result.linesGroup.visible),
    ramp: fieldShown,
    lines: result.linesGroup.visible,
  });
  viewport.requestRender();
}

for (const id of ['show-input', 'show-field', 'show-wireframe', 'show-markers', 'show-result', 'show-lines', 'show-beside', 'isoline-count']) {
  $(id).addEventListener(id === 'isoline-count' ? 'input' : 'change', applyViewToggles);
}
$('show-beside').addEventListener('change', () => {
  if (!state.meshInfo) return;
  const [lo, hi] = state.meshInfo.bbox;
  const shift = $('show-beside').checked ? (hi[0] - lo[0]) * 1.15 : 0;
  viewport.fit([lo, [hi[0] + shift, hi[1], hi[2]]]);
});
$('opt-weights').addEventListener('change', () => updateField());
$('reset-view').addEventListener('click', () => viewport.resetView());

function toggle(id) {
  const el = $(id);
  if (el.disabled) return;
  el.checked = !el.checked;
  applyViewToggles();
}

window.addEventListener('keydown', (e) => {
  const typing = e.target instanceof HTMLInputElement && e.target.type !== 'checkbox' && e.target.type !== 'radio';
  if (typing || e.target instanceof HTMLSelectElement || e.ctrlKey || e.metaKey || e.altKey) return;
  if ((e.key === 'Delete' || e.key === 'Backspace') && state.selected !== null) deleteItem(state.selected);
  else if (e.key === 'Enter' && state.pending) finishPending();
  else if (e.key === 'Escape') {
    if (state.pending) cancelPending();
    else if (state.selected !== null) select(state.selected);
  } else if (e.key === 'w' || e.key === 'W') toggle('show-wireframe');
  else if (e.key === 'f' || e.key === 'F') viewport.resetView();
  else return;
  e.preventDefault();
});

// Dropping a mesh file anywhere on the view opens it.
const viewEl = $('viewport');
viewEl.addEventListener('dragover', (e) => {
  e.preventDefault();
  $('drop-hint').hidden = false;
});
viewEl.addEventListener('dragleave', () => ($('drop-hint').hidden = true));
viewEl.addEventListener('drop', (e) => {
  e.preventDefault();
  $('drop-hint').hidden = true;
  const file = e.dataTransfer.files[0];
  if (file) openMeshFile(file);
});

// ---- remesh --------------------------------------------------------------

$('remesh').addEventListener('click', async () => {
  if (!state.input) return;
  let options;
  try {
    options = optionsPanel.options();
  } catch (err) {
    status(err.message, true);
    return;
  }
  const target = 'target_vertices' in options ? options.target_vertices : null;
  const input = state.input;
  try {
    const done = await runner.run(input.meshId, constraintFile(), options);
    if (!done || state.input !== input) return; // superseded by another remesh or mesh
    const [mesh, lines] = await Promise.all([api.getResultMesh(done.job), api.getResultLines(done.job)]);
    if (runner.current !== done.job) return;
    result.setMesh(mesh);
    result.setLines(lines);
    state.jobId = done.job;
    renderStats(done.report, result.meshStats(), target);
    setResultDownloads(done.job);
    $('result-section').hidden = false;
    $('show-result').disabled = $('show-lines').disabled = $('show-beside').disabled = false;
    $('show-result').checked = true;
    // The result is drawn where the input is: hide the input so the two
    // surfaces do not fight for the same pixels (the toggles bring it back).
    $('show-input').checked = false;
    applyViewToggles();
    $('result-section').scrollIntoView({ block: 'nearest' });
    document.body.dataset.result = done.job;
    status(`Remeshed: ${done.report.vertices} vertices, ${done.report.faces} faces.`);
  } catch (err) {
    fail(err);
  }
});

// ---- hooks for the browser test (tests/web/) -------------------------------

window.hquadViewer = {
  state,
  viewport,
  runner,
  /** Client coordinates of prepared vertex v, and whether the surface shows it there. */
  clientPointOfVertex(v) {
    const p = state.input.position(v);
    const c = viewport.toClient(p);
    const rect = viewport.canvas.getBoundingClientRect();
    const inside = c.inFront && c.x > rect.left && c.x < rect.right && c.y > rect.top && c.y < rect.bottom;
    let visible = false;
    if (inside) {
      const ray = new THREE.Raycaster();
      ray.setFromCamera(viewport.ndc({ clientX: c.x, clientY: c.y }), viewport.camera);
      const hit = ray.intersectObject(state.input.surface, false)[0];
      visible = !!hit && hit.point.distanceTo(new THREE.Vector3(...p)) < 0.01 * viewport.diagonal;
    }
    return { x: c.x, y: c.y, visible };
  },
};

viewport.onRender = () => {
  document.body.dataset.frames = String(Number(document.body.dataset.frames ?? 0) + 1);
};

reloadFromServer().catch(fail);
