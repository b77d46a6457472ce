// The constraint list beside the view: one line per constraint (shape, value,
// where), click to select, a button to delete; and the click-mode controls
// that say what the next click on the surface adds.
import { parseValue, valueLabel } from './constraints.js';

const $ = (id) => document.getElementById(id);

export class ConstraintPanel {
  /** handlers: {onSelect(id), onDelete(id), onFinish(), onCancel()} */
  constructor(handlers) {
    this.handlers = handlers;
    this.list = $('constraint-list');
    $('finish-curve').addEventListener('click', () => handlers.onFinish());
    $('cancel-curve').addEventListener('click', () => handlers.onCancel());
    $('click-number').addEventListener('focus', () => {
      document.querySelector('input[name="click-value"][value="number"]').checked = true;
    });
  }

  /** What a click adds: {shape, value}; throws when the typed value is not a number. */
  clickMode() {
    const which = document.querySelector('input[name="click-value"]:checked').value;
    const value = which === 'number' ? parseValue($('click-number').value) : which;
    const shape = document.querySelector('input[name="click-shape"]:checked').value;
    return { shape, value };
  }

  /** items: the constraint list; input: InputMesh (input vertex numbers); pending: curve being drawn. */
  render(items, input, selected, pending) {
    this.list.replaceChildren();
    for (const item of items) {
      const li = document.createElement('li');
      li.dataset.id = item.id;
      if (item.id === selected) li.classList.add('selected');
      const where =
        item.shape === 'point'
          ? item.anchors[0].position
            ? 'at a position'
            : `vertex ${input.inputVertex[item.anchors[0].vertex]}`
          : `${item.anchors.length} points`;
      li.innerHTML = `<span class="what"></span> <span class="where"></span>`;
      li.querySelector('.what').textContent = `${item.shape === 'point' ? '' : item.shape + ' '}${valueLabel(item.value)}`;
      li.querySelector('.where').textContent = where;
      const del = document.createElement('button');
      del.type = 'button';
      del.textContent = '×';
      del.title = 'Delete (Del)';
      del.addEventListener('click', (e) => {
        e.stopPropagation();
        this.handlers.onDelete(item.id);
      });
      li.appendChild(del);
      li.addEventListener('click', () => this.handlers.onSelect(item.id));
      this.list.appendChild(li);
    }
    $('constraint-empty').hidden = items.length > 0;
    $('pending-curve').hidden = !pending;
    if (pending) {
      const need = pending.shape === 'loop' ? 3 : 2;
      $('pending-text').textContent = `${pending.shape}: ${pending.anchors.length} point(s)` +
        (pending.anchors.length < need ? `, click ${need - pending.anchors.length} more` : '');
      $('finish-curve').disabled = pending.anchors.length < need;
    }
  }
}
