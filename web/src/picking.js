// Mouse editing on the surface: a click (press and release without moving)
// on the surface reports the picked vertex; pressing on a constraint pin and
// dragging moves it along the surface. A drag anywhere else is left to the
// orbit controls.
import * as THREE from 'three';

const CLICK_SLOP_PX = 4; // a press that moves less than this is a click, not an orbit
const JITTER_PX = [[0, 0], [0.5, 0], [-0.5, 0], [0, 0.5], [0, -0.5]];

export class SurfacePicker {
  /**
   * viewport: the Viewport; getInput(): the InputMesh or null; markers: Markers.
   * handlers: {onClick(vertex, point, event), onPinDown(pick), onDrag(pick, vertex), onDragEnd(pick, moved),
   *   onHover({vertex, point} | null)}.
   */
  constructor(viewport, getInput, markers, handlers) {
    this.viewport = viewport;
    this.getInput = getInput;
    this.markers = markers;
    this.handlers = handlers;
    this.raycaster = new THREE.Raycaster();
    this.press = null;
    this.drag = null;

    // Registered on the container in the capture phase, so it runs before the
    // orbit controls' own listener on the canvas and can keep a pin drag from
    // also turning the camera.
    const container = viewport.container;
    container.addEventListener('pointerdown', (e) => this.down(e), { capture: true });
    container.addEventListener('pointermove', (e) => this.move(e), { capture: true });
    container.addEventListener('pointerup', (e) => this.up(e), { capture: true });
  }

  ray(event) {
    this.raycaster.setFromCamera(this.viewport.ndc(event), this.viewport.camera);
    return this.raycaster;
  }

  /** The surface under the pointer: {vertex, point} or null. */
  surfaceAt(event) {
    const input = this.getInput();
    if (!input || !input.surface.visible) return null;
    // A ray through a vertex or along an edge can slip between the
    // triangles' own tests (rounding), so a miss is retried half a pixel
    // away before the click counts as off the surface.
    for (const [dx, dy] of JITTER_PX) {
      const e = { clientX: event.clientX + dx, clientY: event.clientY + dy };
      const hit = this.ray(e).intersectObject(input.surface, false)[0];
      if (hit) return { vertex: input.nearestVertexOfHit(hit.faceIndex, hit.point), point: hit.point };
    }
    return null;
  }

  down(event) {
    if (event.button !== 0 || !this.getInput()) return;
    this.press = { x: event.clientX, y: event.clientY };
    const pick = this.markers.constraints.visible ? this.markers.pickConstraint(this.ray(event))[0] : null;
    if (pick) {
      this.viewport.controls.enabled = false;
      this.drag = { pick, moved: false };
      this.viewport.canvas.setPointerCapture?.(event.pointerId);
      this.handlers.onPinDown(pick);
    }
  }

  move(event) {
    if (this.drag) {
      const hit = this.surfaceAt(event);
      if (hit) {
        this.drag.moved = true;
        this.handlers.onDrag(this.drag.pick, hit.vertex);
      }
      return;
    }
    if (!this.press && this.getInput()) this.hoverSoon(event);
  }

  // Hover feedback (the cursor over a pin, the vertex and u under the
  // pointer) once per frame at most: a ray cast per mouse event would lag on
  // a large mesh.
  hoverSoon(event) {
    const had = this.hoverEvent;
    this.hoverEvent = { clientX: event.clientX, clientY: event.clientY };
    if (had) return;
    requestAnimationFrame(() => {
      const e = this.hoverEvent;
      this.hoverEvent = null;
      if (this.press || !this.getInput()) return;
      const overPin = this.markers.constraints.visible && this.markers.pickConstraint(this.ray(e)).length > 0;
      this.viewport.canvas.style.cursor = overPin ? 'grab' : 'crosshair';
      this.handlers.onHover?.(this.surfaceAt(e));
    });
  }

  up(event) {
    const press = this.press;
    this.press = null;
    if (this.drag) {
      const { pick, moved } = this.drag;
      this.drag = null;
      this.viewport.controls.enabled = true;
      this.handlers.onDragEnd(pick, moved);
      return;
    }
    if (!press || event.button !== 0) return;
    if (Math.hypot(event.clientX - press.x, event.clientY - press.y) > CLICK_SLOP_PX) return;
    const hit = this.surfaceAt(event);
    if (hit) this.handlers.onClick(hit.vertex, hit.point, event);
  }
}
