// The remesh options, by the names `hquad batch --manifest` lines use (the
// CLI's long option with '_' for '-'). Only options that differ from the CLI's
// defaults are sent, so a report's "options" reads like the command line.
const $ = (id) => document.getElementById(id);

export class OptionsPanel {
  constructor() {
    for (const radio of document.querySelectorAll('input[name="size-by"]')) {
      radio.addEventListener('change', () => this.syncSizeBy());
    }
    $('opt-no-features').addEventListener('change', () => {
      $('opt-feature-angle').disabled = $('opt-no-features').checked;
    });
    this.syncSizeBy();
  }

  syncSizeBy() {
    const bySpacing = document.querySelector('input[name="size-by"]:checked').value === 'spacing';
    // Switching to a spacing starts from the suggestion rather than an empty field.
    if (bySpacing && !$('opt-spacing').value) $('opt-spacing').value = $('opt-spacing').placeholder;
    $('opt-spacing').disabled = !bySpacing;
    $('opt-target').disabled = bySpacing;
  }

  /** A spacing suggestion for the loaded mesh (the field a user types into starts sensible). */
  setMeshScale(diagonal) {
    if (!$('opt-spacing').value) $('opt-spacing').placeholder = (diagonal / 100).toPrecision(3);
  }

  weights() {
    return $('opt-weights').value;
  }

  /** The options object of POST /api/remesh; throws an Error naming a bad field. */
  options() {
    const number = (id, name, { min = -Infinity, max = Infinity, integer = false } = {}) => {
      const el = $(id);
      const x = Number(el.value);
      if (el.value.trim() === '' || !Number.isFinite(x) || x < min || x > max || (integer && !Number.isInteger(x))) {
        el.focus();
        throw new Error(`${name}: "${el.value}" is not ${integer ? 'a whole number' : 'a number'}` +
          (Number.isFinite(min) ? ` of at least ${min}` : '') + (Number.isFinite(max) ? ` and at most ${max}` : ''));
      }
      return x;
    };
    const o = {};
    if (document.querySelector('input[name="size-by"]:checked').value === 'spacing') {
      o.spacing = number('opt-spacing', 'Spacing', { min: Number.MIN_VALUE });
    } else {
      o.target_vertices = number('opt-target', 'Target vertices', { min: 4, integer: true });
    }
    const alpha = number('opt-alpha', 'Alpha', { min: 0 });
    if (alpha !== 1) o.alpha = alpha;
    const tau = number('opt-tau', 'Tau', { min: Number.MIN_VALUE, max: 1 });
    if (tau !== 0.5) o.tau = tau;
    if (this.weights() !== 'cotan') o.weights = this.weights();
    if ($('opt-no-features').checked) o.no_features = true;
    else {
      const angle = number('opt-feature-angle', 'Feature angle', { min: 0, max: 180 });
      if (angle !== 40) o.feature_angle = angle;
    }
    if ($('opt-conforming').checked) o.conforming = true;
    if ($('opt-triangulate').checked) o.triangulate = true;
    if ($('opt-keep-t-junctions').checked) o.keep_t_junctions = true;
    return o;
  }

  /** The target the statistics compare with (null when sized by spacing). */
  target() {
    return 'target_vertices' in this.options() ? Number($('opt-target').value) : null;
  }
}
