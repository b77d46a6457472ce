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
    // above: the value must be greater than this; min / max: inclusive bounds.
    const number = (id, name, { above = -Infinity, min = -Infinity, max = Infinity, integer = false } = {}) => {
      const el = $(id);
      const x = Number(el.value);
      if (el.value.trim() === '' || !Number.isFinite(x) || x <= above || x < min || x > max || (integer && !Number.isInteger(x))) {
        el.focus();
        const bounds = [];
        if (Number.isFinite(above)) bounds.push(`greater than ${above}`);
        if (Number.isFinite(min)) bounds.push(`at least ${min}`);
        if (Number.isFinite(max)) bounds.push(`at most ${max}`);
        throw new Error(`${name}: "${el.value}" is not ${integer ? 'a whole number' : 'a number'}` +
          (bounds.length ? ` ${bounds.join(' and ')}` : ''));
      }
      return x;
    };
    const o = {};
    if (document.querySelector('input[name="size-by"]:checked').value === 'spacing') {
      o.spacing = number('opt-spacing', 'Spacing', { above: 0 });
    } else {
      o.target_vertices = number('opt-target', 'Target vertices', { min: 4, integer: true });
    }
    const alpha = number('opt-alpha', 'Alpha', { min: 0 });
    if (alpha !== 1) o.alpha = alpha;
    const tau = number('opt-tau', 'Tau', { above: 0, max: 1 });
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
