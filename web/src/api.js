// The HTTP API of `hquad serve` (docs/SERVER.md): JSON requests, binary
// little-endian arrays for meshes and fields. Every function throws an Error
// whose message is the server's {"error": ...} text, so the page can show it.

async function check(response) {
  if (response.ok) return response;
  let message = `${response.status} ${response.statusText}`;
  try {
    const body = await response.json();
    if (body && body.error) message = body.error;
  } catch (_) {
    // Not JSON (a proxy or a crash page): the status line is all we have.
  }
  const err = new Error(message);
  err.status = response.status;
  throw err;
}

// fetch() rejects only when the server cannot be reached at all (stopped,
// or the network is down): say so in words a user can act on.
async function request(path, init) {
  try {
    return await fetch(path, init);
  } catch (err) {
    throw new Error(`cannot reach the hquad server (${err.message}): is \`hquad serve\` still running?`);
  }
}

async function getJson(path) {
  return (await check(await request(path))).json();
}

async function postJson(path, body) {
  const response = await request(path, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify(body),
  });
  return (await check(response)).json();
}

async function getBinary(path) {
  return (await check(await request(path))).arrayBuffer();
}

// Reads `count` little-endian uint32 / float32 from `buffer` at byte `offset`.
// Typed arrays use the platform's byte order; every browser we target is
// little-endian, which matches the wire format, and each field is 4-byte
// aligned, so views are taken without copying.
function u32(buffer, offset, count) {
  if (offset + 4 * count > buffer.byteLength) throw new Error('truncated binary answer from the server');
  return new Uint32Array(buffer, offset, count);
}
function f32(buffer, offset, count) {
  if (offset + 4 * count > buffer.byteLength) throw new Error('truncated binary answer from the server');
  return new Float32Array(buffer, offset, count);
}

/** GET /api/state -> {version, mesh, limits}. */
export function getState() {
  return getJson('/api/state');
}

/** POST /api/mesh?name=... with the file's bytes -> MESHINFO. */
export async function uploadMesh(file) {
  const response = await request(`/api/mesh?name=${encodeURIComponent(file.name)}`, {
    method: 'POST',
    headers: { 'Content-Type': 'application/octet-stream' },
    body: file,
  });
  return (await check(response)).json();
}

/**
 * GET /api/mesh/geometry -> {meshId, positions: Float32Array(3nv),
 * triangles: Uint32Array(3nt), inputVertex: Uint32Array(nv)} of the PREPARED mesh.
 */
export async function getGeometry() {
  const response = await check(await request('/api/mesh/geometry'));
  const meshId = response.headers.get('X-Hquad-Mesh');
  const buffer = await response.arrayBuffer();
  const [nv, nt] = u32(buffer, 0, 2);
  let at = 8;
  const positions = f32(buffer, at, 3 * nv);
  at += 12 * nv;
  const triangles = u32(buffer, at, 3 * nt);
  at += 12 * nt;
  const inputVertex = u32(buffer, at, nv);
  return { meshId, positions, triangles, inputVertex };
}

/** POST /api/field -> field summary (critical sets and marker points). */
export function solveField(meshId, constraints, weights) {
  const body = { mesh: meshId, constraints };
  if (weights) body.weights = weights;
  return postJson('/api/field', body);
}

/** GET /api/field/ID -> Float32Array(nv): u per prepared vertex. */
export async function getFieldValues(fieldId) {
  const buffer = await getBinary(`/api/field/${encodeURIComponent(fieldId)}`);
  return f32(buffer, 0, buffer.byteLength / 4);
}

/** POST /api/constraints/auto -> a constraint file object. */
export function autoConstraints(meshId, method) {
  return postJson('/api/constraints/auto', { mesh: meshId, method });
}

/** POST /api/remesh -> {job}. */
export function startRemesh(meshId, constraints, options) {
  return postJson('/api/remesh', { mesh: meshId, constraints, options });
}

/** GET /api/remesh/ID -> {job, state, stage, stages_done, fraction, error, report}. */
export function getJob(jobId) {
  return getJson(`/api/remesh/${encodeURIComponent(jobId)}`);
}

/**
 * GET /api/remesh/ID/mesh -> {positions: Float32Array(3nv),
 * faceSizes: Uint32Array(nf), faceVertices: Uint32Array(sum sizes)}.
 */
export async function getResultMesh(jobId) {
  const buffer = await getBinary(`/api/remesh/${encodeURIComponent(jobId)}/mesh`);
  const [nv, nf] = u32(buffer, 0, 2);
  let at = 8;
  const positions = f32(buffer, at, 3 * nv);
  at += 12 * nv;
  const faceSizes = u32(buffer, at, nf);
  at += 4 * nf;
  let total = 0;
  for (let i = 0; i < nf; ++i) total += faceSizes[i];
  const faceVertices = u32(buffer, at, total);
  return { positions, faceSizes, faceVertices };
}

/** GET /api/remesh/ID/lines -> [{family: 0 gradient | 1 isoline, points: Float32Array(3n)}]. */
export async function getResultLines(jobId) {
  const buffer = await getBinary(`/api/remesh/${encodeURIComponent(jobId)}/lines`);
  const [count] = u32(buffer, 0, 1);
  const lines = [];
  let at = 4;
  for (let i = 0; i < count; ++i) {
    const [family, n] = u32(buffer, at, 2);
    at += 8;
    lines.push({ family, points: f32(buffer, at, 3 * n) });
    at += 12 * n;
  }
  return lines;
}

/** URL of the result in a format `hquad remesh` writes (obj, ply, off, gltf, glb). */
export function resultDownloadUrl(jobId, format) {
  return `/api/remesh/${encodeURIComponent(jobId)}/download?format=${format}`;
}

/** URL of the job's report JSON. */
export function reportDownloadUrl(jobId) {
  return `/api/remesh/${encodeURIComponent(jobId)}/report`;
}
