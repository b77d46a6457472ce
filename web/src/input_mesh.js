// The prepared input mesh on screen: the surface (field shading), its
// wireframe, and the vertex lookups picking and constraint files need.
import * as THREE from 'three';
import { makeFieldMaterial } from './field_material.js';

export class InputMesh {
  /** geometry: the decoded GET /api/mesh/geometry answer. */
  constructor(geometry) {
    this.meshId = geometry.meshId;
    this.positions = geometry.positions;
    this.triangles = geometry.triangles;
    this.inputVertex = geometry.inputVertex;
    this.vertexCount = geometry.positions.length / 3;

    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(this.positions, 3));
    g.setIndex(new THREE.BufferAttribute(this.triangles, 1));
    g.setAttribute('u', new THREE.BufferAttribute(new Float32Array(this.vertexCount), 1));
    g.computeVertexNormals();
    g.computeBoundingSphere();
    this.geometry = g;
    this.material = makeFieldMaterial();
    this.surface = new THREE.Mesh(g, this.material);

    this.wireframe = new THREE.LineSegments(
      new THREE.WireframeGeometry(g),
      new THREE.LineBasicMaterial({ color: 0x1a1a1a, transparent: true, opacity: 0.45 }),
    );
    this.wireframe.visible = false;

    this.group = new THREE.Group();
    this.group.add(this.surface, this.wireframe);

    // Prepared vertices of each input vertex (welding merges several input
    // vertices into one; splitting a non-manifold vertex makes several of one).
    this.preparedOf = new Map();
    for (let v = 0; v < this.vertexCount; ++v) {
      const i = this.inputVertex[v];
      if (!this.preparedOf.has(i)) this.preparedOf.set(i, v);
    }
  }

  dispose() {
    this.geometry.dispose();
    this.material.dispose();
    this.wireframe.geometry.dispose();
    this.wireframe.material.dispose();
  }

  position(v) {
    return [this.positions[3 * v], this.positions[3 * v + 1], this.positions[3 * v + 2]];
  }

  /** Sets u per prepared vertex (Float32Array, nv values in [0, 1]); null shows the plain surface. */
  setField(u) {
    const attr = this.geometry.getAttribute('u');
    if (u) {
      if (u.length !== this.vertexCount) throw new Error(`the field has ${u.length} values for ${this.vertexCount} vertices`);
      attr.array.set(u);
      attr.needsUpdate = true;
    }
    this.field = u;
    this.material.uniforms.showField.value = u ? 1 : 0;
  }

  /** The prepared vertex closest to a ray hit on triangle `face` at `point`. */
  nearestVertexOfHit(face, point) {
    let best = -1;
    let bestD = Infinity;
    for (let k = 0; k < 3; ++k) {
      const v = this.triangles[3 * face + k];
      const dx = this.positions[3 * v] - point.x;
      const dy = this.positions[3 * v + 1] - point.y;
      const dz = this.positions[3 * v + 2] - point.z;
      const d = dx * dx + dy * dy + dz * dz;
      if (d < bestD) {
        bestD = d;
        best = v;
      }
    }
    return best;
  }

  /** The prepared vertex nearest to a 3-D position (a constraint given by position). */
  nearestVertex(p) {
    let best = 0;
    let bestD = Infinity;
    for (let v = 0; v < this.vertexCount; ++v) {
      const dx = this.positions[3 * v] - p[0];
      const dy = this.positions[3 * v + 1] - p[1];
      const dz = this.positions[3 * v + 2] - p[2];
      const d = dx * dx + dy * dy + dz * dz;
      if (d < bestD) {
        bestD = d;
        best = v;
      }
    }
    return best;
  }
}
