// The page's constraint list and its constraint file: the same JSON `hquad
// remesh -c` reads (README "Constraint file"), with vertices numbered as in
// the INPUT file, so the command line reproduces what the page made.
//
// Each item: {id, shape: 'point' | 'curve' | 'loop', value: 'min' | 'max' | number,
// anchors: [{vertex: prepared vertex, position: [x,y,z] | null}]}. An anchor with
// a position came from a file that gave positions, and is written back as one;
// every other anchor is written as its input vertex.

let nextId = 1;

export function makeItem(shape, value, anchors) {
  return { id: nextId++, shape, value, anchors };
}

/** "min", "max" or the number, as the file and the list show it. */
export function valueLabel(value) {
  if (value === 'min') return 'minimum';
  if (value === 'max') return 'maximum';
  return `u = ${Number(value).toFixed(3).replace(/\.?0+$/, '') || '0'}`;
}

/** Parses a value typed by the user: "min", "max" or a finite number. */
export function parseValue(text) {
  const t = String(text).trim().toLowerCase();
  if (t === 'min' || t === 'max') return t;
  const x = Number(t);
  if (t === '' || !Number.isFinite(x)) throw new Error(`"${text}" is not a value: type a number, min or max`);
  return x;
}

/** The constraint file object of `items` for the mesh `input` (an InputMesh). {} = automatic. */
export function toConstraintFile(items, input) {
  const file = {};
  const anchorOut = (a, single) => {
    if (a.position) return single ? { position: a.position } : a.position;
    const v = input.inputVertex[a.vertex];
    return single ? { vertex: v } : v;
  };
  for (const item of items) {
    if (item.shape === 'point') {
      (file.points ??= []).push({ ...anchorOut(item.anchors[0], true), value: item.value });
    } else {
      const key = item.shape === 'curve' ? 'curves' : 'loops';
      const byPosition = item.anchors.some((a) => a.position);
      const entry = byPosition
        ? { positions: item.anchors.map((a) => a.position ?? input.position(a.vertex)) }
        : { vertices: item.anchors.map((a) => anchorOut(a, false)) };
      entry.value = item.value;
      (file[key] ??= []).push(entry);
    }
  }
  return file;
}

/**
 * The list of a constraint file object (parsed JSON) on mesh `input`. Throws
 * an Error naming the item when it cannot be shown (the server checks the rest
 * and answers with the library's own message).
 */
export function fromConstraintFile(file, input) {
  if (!file || typeof file !== 'object' || Array.isArray(file)) {
    throw new Error('a constraint file is a JSON object with "points", "curves" and/or "loops"');
  }
  for (const key of Object.keys(file)) {
    if (!['points', 'curves', 'loops'].includes(key)) throw new Error(`unknown key "${key}" in the constraint file`);
  }
  const anchorOf = (entry, name) => {
    if (Array.isArray(entry)) return { vertex: input.nearestVertex(entry), position: entry.map(Number) };
    if (!Number.isInteger(entry) || entry < 0) throw new Error(`${name}: a vertex index must be a non-negative integer`);
    const v = input.preparedOf.get(entry);
    if (v === undefined) throw new Error(`${name}: the mesh has no input vertex ${entry}`);
    return { vertex: v, position: null };
  };
  const items = [];
  (file.points ?? []).forEach((p, i) => {
    const name = `points[${i}]`;
    const anchor = anchorOf('vertex' in p ? p.vertex : p.position, name);
    items.push(makeItem('point', p.value, [anchor]));
  });
  for (const key of ['curves', 'loops']) {
    (file[key] ?? []).forEach((c, i) => {
      const name = `${key}[${i}]`;
      const list = c.vertices ?? c.positions;
      if (!Array.isArray(list)) throw new Error(`${name}: needs "vertices" or "positions"`);
      items.push(makeItem(key === 'curves' ? 'curve' : 'loop', c.value, list.map((e, k) => anchorOf(e, `${name}[${k}]`))));
    });
  }
  return items;
}
