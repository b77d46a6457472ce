// The page's constraint list <-> constraint file (web/src/constraints.js),
// without a browser: vertices go out as INPUT vertex numbers (through the
// geometry's input_vertex array) and come back as prepared vertices.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { makeItem, toConstraintFile, fromConstraintFile, parseValue, valueLabel } from '../../web/src/constraints.js';

// A prepared mesh of 4 vertices made from an input of 6: input vertices 4 and
// 5 were welded into prepared vertices 0 and 1 (duplicates of 0 and 1).
function fakeInput() {
  const positions = new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]);
  const preparedOf = new Map([[0, 0], [1, 1], [2, 2], [3, 3], [4, 0], [5, 1]]);
  return {
    inputVertex: new Uint32Array([0, 1, 2, 3]),
    positions,
    preparedOf,
    position: (v) => [positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]],
    nearestVertex: (p) => {
      let best = 0;
      let bestD = Infinity;
      for (let v = 0; v < 4; ++v) {
        const d = Math.hypot(p[0] - positions[3 * v], p[1] - positions[3 * v + 1], p[2] - positions[3 * v + 2]);
        if (d < bestD) [best, bestD] = [v, d];
      }
      return best;
    },
  };
}

test('no constraints is the empty file (automatic constraints)', () => {
  assert.deepEqual(toConstraintFile([], fakeInput()), {});
});

test('points, curves and loops are written by input vertex, in the -c format', () => {
  const input = fakeInput();
  input.inputVertex = new Uint32Array([7, 8, 9, 6]); // prepared v -> input vertex
  const items = [
    makeItem('point', 'min', [{ vertex: 0, position: null }]),
    makeItem('loop', 1, [{ vertex: 1, position: null }, { vertex: 2, position: null }, { vertex: 3, position: null }]),
    makeItem('point', 0.25, [{ vertex: 3, position: [0, 0, 0.9] }]),
    makeItem('curve', 'max', [{ vertex: 2, position: null }, { vertex: 3, position: null }]),
  ];
  assert.deepEqual(toConstraintFile(items, input), {
    points: [{ vertex: 7, value: 'min' }, { position: [0, 0, 0.9], value: 0.25 }],
    loops: [{ vertices: [8, 9, 6], value: 1 }],
    curves: [{ vertices: [9, 6], value: 'max' }],
  });
});

test('a file read back gives the same file', () => {
  const input = fakeInput();
  const file = {
    points: [{ vertex: 4, value: 'min' }, { position: [0.9, 0, 0], value: 0.5 }],
    curves: [{ vertices: [2, 3], value: 'max' }],
    loops: [{ positions: [[0, 0, 0], [1, 0, 0], [0, 1, 0]], value: 0 }],
  };
  const items = fromConstraintFile(file, input);
  assert.equal(items.length, 4);
  // Input vertex 4 was welded into prepared vertex 0 (whose input vertex is 0).
  assert.equal(items[0].anchors[0].vertex, 0);
  assert.equal(items[1].anchors[0].vertex, 1); // nearest to the position, for the pin
  assert.deepEqual(toConstraintFile(items, input), {
    points: [{ vertex: 0, value: 'min' }, { position: [0.9, 0, 0], value: 0.5 }],
    curves: [{ vertices: [2, 3], value: 'max' }],
    loops: [{ positions: [[0, 0, 0], [1, 0, 0], [0, 1, 0]], value: 0 }],
  });
});

test('a file the page cannot show is refused with the item named', () => {
  const input = fakeInput();
  assert.throws(() => fromConstraintFile({ point: [] }, input), /unknown key "point"/);
  assert.throws(() => fromConstraintFile({ points: [{ vertex: 99, value: 'min' }] }, input), /points\[0\].*no input vertex 99/);
  assert.throws(() => fromConstraintFile({ curves: [{ vertices: [0, -1], value: 1 }] }, input), /curves\[0\]\[1\]/);
  assert.throws(() => fromConstraintFile([], input), /JSON object/);
});

test('typed values are numbers, min or max', () => {
  assert.equal(parseValue(' 0.3 '), 0.3);
  assert.equal(parseValue('MAX'), 'max');
  assert.throws(() => parseValue('high'), /not a value/);
  assert.throws(() => parseValue(''), /not a value/);
  assert.equal(valueLabel('min'), 'minimum');
  assert.equal(valueLabel(0.5), 'u = 0.5');
  assert.equal(valueLabel(0), 'u = 0');
});
