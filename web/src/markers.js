// Markers drawn on the surface: the field's critical points (spheres, one
// colour per kind) and the user's constraints (pins standing on the surface,
// their heads coloured by the constrained value, so a constraint and the
// extremum it makes are both visible at one vertex).
import * as THREE from 'three';
import { colormap } from './field_material.js';

export const KIND_COLORS = { min: 0x00d5ff, max: 0xff2d95, saddle: 0xffe14d };
const SELECTED_COLOR = 0xff8c00;

const sphere = new THREE.SphereGeometry(1, 20, 14);
const octahedron = new THREE.OctahedronGeometry(1, 0);
const outlineMaterial = new THREE.MeshBasicMaterial({ color: 0x000000, side: THREE.BackSide });

// A lit solid with a black outline (its back faces drawn 25% larger), readable
// over any colour of the map.
function outlined(geometry, color, radius) {
  const group = new THREE.Group();
  const body = new THREE.Mesh(geometry, new THREE.MeshPhongMaterial({ color, shininess: 60 }));
  const outline = new THREE.Mesh(geometry, outlineMaterial);
  outline.scale.setScalar(1.25);
  group.add(body, outline);
  group.scale.setScalar(radius);
  group.userData.body = body;
  return group;
}

function valueColor(value) {
  const t = value === 'min' ? 0 : value === 'max' ? 1 : Number(value);
  return new THREE.Color(...colormap(t));
}

export class Markers {
  constructor() {
    this.critical = new THREE.Group();
    this.constraints = new THREE.Group();
    this.group = new THREE.Group();
    this.group.add(this.critical, this.constraints);
    this.radius = 0.01;
  }

  /** Marker sizes follow the model: a fraction of its bounding-box diagonal. */
  setScale(diagonal) {
    this.radius = diagonal * 0.009;
  }

  clearGroup(group) {
    for (const child of [...group.children]) {
      group.remove(child);
      child.traverse((o) => {
        if (o.material && o.material !== outlineMaterial) o.material.dispose();
        if (o.geometry && o.geometry !== sphere && o.geometry !== octahedron) o.geometry.dispose();
      });
    }
  }

  /** points: the "points" of a POST /api/field answer. */
  setCriticalPoints(points) {
    this.clearGroup(this.critical);
    for (const p of points ?? []) {
      const scale = p.kind === 'saddle' ? 0.85 : 1;
      const m = outlined(sphere, KIND_COLORS[p.kind] ?? 0xffffff, this.radius * scale);
      m.position.set(...p.position);
      this.critical.add(m);
    }
  }

  /**
   * items: the constraint list; input: the InputMesh (positions and normals);
   * selected: the id of the selected item or null; pending: a curve being drawn.
   */
  setConstraints(items, input, selected, pending) {
    this.clearGroup(this.constraints);
    const normals = input.geometry.getAttribute('normal');
    const lift = this.radius * 4;
    const place = (a) => {
      const p = new THREE.Vector3(...(a.position ?? input.position(a.vertex)));
      const n = new THREE.Vector3().fromBufferAttribute(normals, a.vertex);
      return { base: p, head: p.clone().addScaledVector(n, lift) };
    };
    const all = pending ? [...items, pending] : items;
    for (const item of all) {
      const isSelected = item.id === selected || item === pending;
      const color = isSelected ? new THREE.Color(SELECTED_COLOR) : valueColor(item.value);
      const isPoint = item.shape === 'point';
      item.anchors.forEach((a, k) => {
        const { base, head } = place(a);
        // A point is a pin on a stick (it stands clear of the extremum's
        // sphere); the points of a curve or loop are small beads on the
        // surface, so a loop of many points stays a readable line.
        const pin = outlined(octahedron, color, this.radius * (isPoint ? 1.1 : 0.6));
        pin.position.copy(isPoint ? head : base);
        pin.userData.pick = { id: item.id, anchor: k };
        this.constraints.add(pin);
        if (isPoint) {
          const stick = new THREE.Line(
            new THREE.BufferGeometry().setFromPoints([base, head]),
            new THREE.LineBasicMaterial({ color: 0x111111 }),
          );
          this.constraints.add(stick);
        }
      });
      if (!isPoint && item.anchors.length > 1) {
        // The server joins the points by shortest edge paths; straight chords
        // between them, lifted a little off the surface, show their order.
        const pts = item.anchors.map((a) => {
          const { base, head } = place(a);
          return base.lerp(head, 0.15);
        });
        if (item.shape === 'loop' && item !== pending) pts.push(pts[0]);
        const line = new THREE.Line(
          new THREE.BufferGeometry().setFromPoints(pts),
          new THREE.LineBasicMaterial({ color: isSelected ? SELECTED_COLOR : 0xffffff }),
        );
        this.constraints.add(line);
      }
    }
  }

  /** The pins a ray hits, nearest first: [{id, anchor}]. */
  pickConstraint(raycaster) {
    const bodies = [];
    this.constraints.traverse((o) => {
      if (o.parent && o.parent.userData.pick && o === o.parent.userData.body) bodies.push(o);
    });
    const hits = raycaster.intersectObjects(bodies, false);
    return hits.map((h) => h.object.parent.userData.pick);
  }
}
