// The 3-D view: renderer, camera, orbit/pan/zoom controls and a head light.
// Renders on demand (after a camera move or a change in the scene), so an idle
// page costs no GPU time.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

export class Viewport {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(0x2b2e33);
    container.appendChild(this.renderer.domElement);

    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 1000);
    // The light rides with the camera (a head light, as MeshLab and Blender's
    // solid view do), so the side the user looks at is always lit.
    this.scene.add(this.camera);
    this.camera.add(new THREE.DirectionalLight(0xffffff, 2.2));
    this.scene.add(new THREE.AmbientLight(0xffffff, 0.6));

    // Left drag orbits, right drag (or shift + left) pans, the wheel zooms,
    // as in MeshLab; zoom goes towards the cursor.
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = false;
    this.controls.zoomToCursor = true;
    this.controls.addEventListener('change', () => this.requestRender());

    this.pending = false;
    this.diagonal = 1;
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
    this.resize();
  }

  get canvas() {
    return this.renderer.domElement;
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }

  requestRender() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.renderer.render(this.scene, this.camera);
      if (this.onRender) this.onRender();
    });
  }

  /** Frames the box [[x,y,z],[x,y,z]]: the whole model in view, seen from the front and a little above. */
  fit(bbox) {
    const min = new THREE.Vector3(...bbox[0]);
    const max = new THREE.Vector3(...bbox[1]);
    const center = min.clone().add(max).multiplyScalar(0.5);
    this.diagonal = Math.max(max.distanceTo(min), 1e-9);
    const direction = new THREE.Vector3(0.35, 0.3, 1).normalize();
    // The nearest distance from which every corner of the box is in view
    // (with a 5% margin): a corner at (x, y) across and z towards the camera
    // needs d - z >= |x| / tan(hfov/2) and >= |y| / tan(vfov/2). Tighter than
    // the bounding sphere for long or wide boxes (the result beside the input).
    const right = new THREE.Vector3(0, 1, 0).cross(direction).normalize();
    const up = direction.clone().cross(right);
    const tanV = Math.tan(THREE.MathUtils.degToRad(this.camera.fov / 2)) / 1.05;
    const tanH = tanV * this.camera.aspect;
    let distance = 0;
    for (let k = 0; k < 8; ++k) {
      const c = new THREE.Vector3(k & 1 ? max.x : min.x, k & 2 ? max.y : min.y, k & 4 ? max.z : min.z).sub(center);
      const z = c.dot(direction);
      distance = Math.max(distance, z + Math.abs(c.dot(right)) / tanH, z + Math.abs(c.dot(up)) / tanV);
    }
    distance = Math.max(distance, this.diagonal * 0.05);
    this.camera.near = distance / 100;
    this.camera.far = distance + this.diagonal * 10;
    this.camera.position.copy(center).addScaledVector(direction, distance);
    this.camera.up.set(0, 1, 0);
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(center);
    this.controls.update();
    this.home = { center, position: this.camera.position.clone() };
    this.requestRender();
  }

  /** Back to the view fit() chose. */
  resetView() {
    if (!this.home) return;
    this.camera.position.copy(this.home.position);
    this.camera.up.set(0, 1, 0);
    this.controls.target.copy(this.home.center);
    this.controls.update();
    this.requestRender();
  }

  /** Normalised device coordinates of a pointer event (for the raycaster). */
  ndc(event) {
    const rect = this.canvas.getBoundingClientRect();
    return new THREE.Vector2(
      ((event.clientX - rect.left) / rect.width) * 2 - 1,
      -((event.clientY - rect.top) / rect.height) * 2 + 1,
    );
  }

  /** Page (client) coordinates of a 3-D point, for tests and overlays. */
  toClient(point) {
    const p = new THREE.Vector3(...point).project(this.camera);
    const rect = this.canvas.getBoundingClientRect();
    return {
      x: rect.left + ((p.x + 1) / 2) * rect.width,
      y: rect.top + ((1 - p.y) / 2) * rect.height,
      inFront: p.z > -1 && p.z < 1,
    };
  }
}
