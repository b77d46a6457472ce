// The remeshed result on screen: its polygons shaded, their edges (the real
// polygon edges, not the triangles used to draw them) and, optionally, the
// traced gradient lines and isolines the net was built from.
import * as THREE from 'three';

export const LINE_COLORS = { gradient: 0xff5a36, isoline: 0x2f9bff };

export class ResultView {
  constructor() {
    this.group = new THREE.Group();
    this.meshGroup = new THREE.Group();
    this.linesGroup = new THREE.Group();
    this.group.add(this.meshGroup, this.linesGroup);
    this.linesGroup.visible = false;
  }

  clear() {
    for (const g of [this.meshGroup, this.linesGroup]) {
      for (const child of [...g.children]) {
        g.remove(child);
        child.geometry.dispose();
        child.material.dispose();
      }
    }
    this.mesh = null;
  }

  /** mesh: the decoded GET /api/remesh/ID/mesh answer. */
  setMesh(mesh) {
    this.clear();
    this.mesh = mesh;
    const { positions, faceSizes, faceVertices } = mesh;
    // Fan triangles for drawing, and every polygon edge once for the wireframe.
    const tris = [];
    const edges = [];
    const seen = new Set();
    const nv = positions.length / 3;
    let at = 0;
    for (let f = 0; f < faceSizes.length; ++f) {
      const n = faceSizes[f];
      for (let k = 1; k + 1 < n; ++k) tris.push(faceVertices[at], faceVertices[at + k], faceVertices[at + k + 1]);
      for (let k = 0; k < n; ++k) {
        const a = faceVertices[at + k];
        const b = faceVertices[at + ((k + 1) % n)];
        const key = Math.min(a, b) * nv + Math.max(a, b);
        if (!seen.has(key)) {
          seen.add(key);
          edges.push(a, b);
        }
      }
      at += n;
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    g.setIndex(tris);
    g.computeVertexNormals();
    const surface = new THREE.Mesh(
      g,
      new THREE.MeshPhongMaterial({
        color: 0xc9c4b8,
        specular: 0x222222,
        shininess: 20,
        side: THREE.DoubleSide,
        flatShading: true,
        polygonOffset: true,
        polygonOffsetFactor: 1,
        polygonOffsetUnits: 1,
      }),
    );
    const eg = new THREE.BufferGeometry();
    eg.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    eg.setIndex(edges);
    const wire = new THREE.LineSegments(eg, new THREE.LineBasicMaterial({ color: 0x202020, transparent: true }));
    this.wire = wire;
    this.meshGroup.add(surface, wire);
  }

  /** Shows the traced lines; the polygon edges (mostly the same curves) fade under them. */
  setLinesVisible(visible) {
    this.linesGroup.visible = visible;
    if (this.wire) this.wire.material.opacity = visible ? 0.3 : 1;
  }

  /** lines: the decoded GET /api/remesh/ID/lines answer. */
  setLines(lines) {
    for (const [family, color] of [[0, LINE_COLORS.gradient], [1, LINE_COLORS.isoline]]) {
      const segs = [];
      for (const line of lines) {
        if (line.family !== family) continue;
        const p = line.points;
        for (let i = 0; i + 5 < p.length; i += 3) segs.push(p[i], p[i + 1], p[i + 2], p[i + 3], p[i + 4], p[i + 5]);
      }
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(segs, 3));
      const m = new THREE.LineBasicMaterial({ color });
      this.linesGroup.add(new THREE.LineSegments(g, m));
    }
  }

  /**
   * Counts a MeshLab user checks: faces by size, and the irregular vertices
   * (interior vertices of valence other than 4, the singularities of a quad layout).
   */
  meshStats() {
    if (!this.mesh) return null;
    const { positions, faceSizes, faceVertices } = this.mesh;
    const nv = positions.length / 3;
    const valence = new Uint32Array(nv);
    const edgeUse = new Map();
    let at = 0;
    const bySize = {};
    for (let f = 0; f < faceSizes.length; ++f) {
      const n = faceSizes[f];
      bySize[n] = (bySize[n] ?? 0) + 1;
      for (let k = 0; k < n; ++k) {
        const a = faceVertices[at + k];
        const b = faceVertices[at + ((k + 1) % n)];
        const key = Math.min(a, b) * nv + Math.max(a, b);
        edgeUse.set(key, (edgeUse.get(key) ?? 0) + 1);
      }
      at += n;
    }
    const onBoundary = new Uint8Array(nv);
    for (const [key, uses] of edgeUse) {
      const a = Math.floor(key / nv);
      const b = key - a * nv;
      ++valence[a];
      ++valence[b];
      if (uses === 1) onBoundary[a] = onBoundary[b] = 1;
    }
    let irregular = 0;
    for (let v = 0; v < nv; ++v) if (!onBoundary[v] && valence[v] > 0 && valence[v] !== 4) ++irregular;
    return { vertices: nv, faces: faceSizes.length, bySize, irregular };
  }
}
