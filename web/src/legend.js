// The legend over the view (colour ramp of u, marker and line keys) and the
// critical-point panel: counts of the field's minima, maxima and saddles.
import { colormapCss } from './field_material.js';

const $ = (id) => document.getElementById(id);

export function initLegend() {
  $('legend-ramp').style.background = colormapCss();
}

/** Shows or hides the legend's parts: the field ramp, the line keys. */
export function updateLegend({ visible, ramp, lines }) {
  $('legend').hidden = !visible;
  document.querySelector('.legend-bar').hidden = !ramp;
  for (const li of document.querySelectorAll('.lines-key')) li.hidden = !lines;
}

/** field: a POST /api/field answer, or null while none is shown. */
export function renderCritical(field) {
  const count = (k) => (field ? String(field.critical?.[k]?.length ?? 0) : '–');
  $('crit-minima').textContent = count('minima');
  $('crit-maxima').textContent = count('maxima');
  $('crit-saddles').textContent = count('saddles');
  $('crit-morse').textContent = field ? (field.morse_ok ? 'ok' : 'failed') : '–';
  $('crit-morse').title = field && !field.morse_ok ? 'minima - saddles + maxima differs from the Euler characteristic' : '';
  const t = field?.timing;
  $('field-time').textContent = field
    ? `${(field.solve_seconds * 1000).toFixed(0)}` + (t ? ` / ${t.on_screen_ms.toFixed(0)}` : '') + ' ms'
    : '–';
  $('field-time').title = field ? `solve on the server (${field.weights} weights); from the edit to the new field drawn` : '';
  $('critical-panel').dataset.field = field ? field.field : '';
}
