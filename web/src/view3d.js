// The 3D view: the robot as the server's scene gives it (module shapes and meshes, or
// sticks and joint bodies for modules without geometry), a ground grid, world axes,
// frames, labels with raised position numbers and lowered surface codes, the IK target,
// fit and reset of the camera (also by keyboard), hover and highlight by instance,
// collisions outlined in a colour no module type uses.
//
// This class owns the renderer, the camera, the controls and the groups; the robot's
// objects in them are built once and then only moved by its base, Drawing
// (view-objects.js).
import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { TransformControls } from "three/examples/jsm/controls/TransformControls.js";
import { CSS2DRenderer } from "three/examples/jsm/renderers/CSS2DRenderer.js";
import { CLASH_RGB } from "./colours.js";
import { separateLabels } from "./labels.js";
import { Drawing } from "./view-objects.js";

const HOME_DIRECTION = new THREE.Vector3(1.1, -1.6, 0.8).normalize();
const HOT = new THREE.Color(0x8a6d00);
// colours are given in sRGB (as the legend's swatches show them)
const CLASH = new THREE.Color().setRGB(CLASH_RGB[0], CLASH_RGB[1], CLASH_RGB[2], THREE.SRGBColorSpace);

export class View extends Drawing {
  constructor(box, { onHover, onTargetMoved, onRendered }) {
    super();
    this.box = box;
    this.onHover = onHover;
    this.onTargetMoved = onTargetMoved;
    this.onRendered = onRendered || (() => {});
    this.meshCache = new Map();   // mesh id and scale → BufferGeometry (kept for the page's life)
    this.lineMats = new Map();    // colour → LineBasicMaterial (shared, never disposed)
    this.matPool = [];            // MeshLambertMaterials reused across robots
    this.matUsed = 0;
    this.unitRod = { round: new THREE.CylinderGeometry(1, 1, 1, 14), square: new THREE.CylinderGeometry(1, 1, 1, 4) };
    this.outlineMat = new THREE.MeshBasicMaterial({ color: CLASH, side: THREE.BackSide });
    this.owned = new Map(); // instance → [materials]
    this.pickable = [];
    this.parts = null;      // what draw() built: shapes, polygons, rods, lines
    this.signature = "";
    this.labelSignature = "";
    this.hot = null;
    this.scale = 1000;
    this.gridStep = 0;
    this.fresh = true;
    this.renders = 0;
    // Multisampling only on a GPU: a software rasterizer (SwiftShader, llvmpipe: a
    // browser without GPU access) spent most of each frame's CPU on it (an IMPROV arm:
    // 54 ms a frame with it, 20 ms without), which every slider move waits for.
    const software = softwareGL();
    this.renderer = new THREE.WebGLRenderer({ antialias: !software, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    box.dataset.gl = software ? "software" : "gpu";
    box.appendChild(this.renderer.domElement);
    this.renderer.domElement.setAttribute("aria-hidden", "true");
    this.labels = new CSS2DRenderer();
    Object.assign(this.labels.domElement.style, { position: "absolute", top: "0", left: "0", pointerEvents: "none" });
    this.labels.domElement.setAttribute("aria-hidden", "true");
    box.appendChild(this.labels.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xf4f5f7);
    this.camera = new THREE.PerspectiveCamera(40, 1, 1, 1e6);
    this.camera.up.set(0, 0, 1);
    this.scene.add(new THREE.AmbientLight(0xffffff, 0.75));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1, -2, 3);
    this.scene.add(sun);
    const fill = new THREE.DirectionalLight(0xffffff, 0.5);
    fill.position.set(-2, 1, 1);
    this.scene.add(fill);
    this.world = new THREE.Group();   // grid and axes
    this.robot = new THREE.Group();
    this.frames = new THREE.Group();
    this.labelGroup = new THREE.Group();
    this.scene.add(this.world, this.robot, this.frames, this.labelGroup);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener("change", () => this.render());
    this.target = new THREE.Mesh(new THREE.SphereGeometry(1, 16, 12), new THREE.MeshBasicMaterial({ color: 0xffcc00 }));
    this.scene.add(this.target);
    this.dragger = new TransformControls(this.camera, this.renderer.domElement);
    this.dragger.attach(this.target);
    this.dragger.setSize(0.6);
    this.dragger.addEventListener("dragging-changed", (e) => { this.controls.enabled = !e.value && this.orbiting; });
    this.dragger.addEventListener("objectChange", () => this.onTargetMoved(this.target.position));
    this.dragger.addEventListener("change", () => this.render());
    this.scene.add(this.dragger.getHelper ? this.dragger.getHelper() : this.dragger);
    this.raycaster = new THREE.Raycaster();
    this.renderer.domElement.addEventListener("pointermove", (e) => this.pick(e));
    this.renderer.domElement.addEventListener("pointerleave", () => this.onHover(null));
    this.setOrbit(true);
    const resize = () => {
      const w = Math.max(box.clientWidth, 1), h = Math.max(box.clientHeight, 1);
      this.renderer.setSize(w, h);
      this.labels.setSize(w, h);
      this.camera.aspect = w / h;
      this.camera.updateProjectionMatrix();
      this.render();
    };
    new ResizeObserver(resize).observe(box);
    resize();
  }

  // Whether dragging on the view orbits the camera (else a swipe scrolls the page and
  // two fingers orbit: the phone's default, with an explicit toggle).
  setOrbit(on) {
    this.orbiting = on;
    this.controls.enabled = on;
    this.dragger.enabled = on;
    // off: one finger pans the page, two fingers are the page's (touch-orbit.js)
    this.box.style.touchAction = on ? "none" : "pan-x pan-y";
    this.box.dataset.orbit = String(on);
  }

  // Drawn on demand (a change of scene, camera, size or target), not in a loop: the page
  // stays idle when nothing moves.
  render() {
    if (this.frame) return;
    this.frame = requestAnimationFrame(() => {
      this.frame = 0;
      const t0 = performance.now();
      this.renderer.render(this.scene, this.camera);
      this.labels.render(this.scene, this.camera);
      if (this.labels.domElement.style.display !== "none") separateLabels(this.labels.domElement);
      performance.measure("acdm:render", { start: t0, end: performance.now() });
      this.renders += 1;
      const c = this.camera.position;
      this.box.dataset.camera = [c.x, c.y, c.z].map((v) => v.toPrecision(6)).join(" ");
      this.box.dataset.programs = String(this.renderer.info.programs.length);  // compiled shaders
      this.box.dataset.renders = String(this.renders);
      this.onRendered();
    });
  }

  setVisible({ labels, frames, grid }) {
    if (labels !== undefined) this.labels.domElement.style.display = labels ? "" : "none";
    if (frames !== undefined) this.frames.visible = frames;
    if (grid !== undefined) this.world.visible = grid;
    this.render();
  }

  // ---- camera -----------------------------------------------------------------
  fit(direction) {
    const box = new THREE.Box3().setFromObject(this.robot);
    if (box.isEmpty()) return;
    const centre = box.getCenter(new THREE.Vector3());
    const radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 1e-6);
    const fov = THREE.MathUtils.degToRad(this.camera.fov);
    const fit = Math.min(fov, 2 * Math.atan(Math.tan(fov / 2) * this.camera.aspect));
    const distance = radius / Math.sin(fit / 2) * 1.05;
    const dir = direction || this.camera.position.clone().sub(this.controls.target).normalize();
    this.camera.position.copy(centre).addScaledVector(dir, distance);
    this.camera.near = distance / 100;
    this.camera.far = distance * 100;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(centre);
    this.controls.update();
    this.render();
  }

  resetView() { this.fit(HOME_DIRECTION.clone()); }

  // The camera by keyboard: orbit by `degrees` about the vertical and across, zoom by a factor.
  orbit(azimuthDeg, polarDeg, zoom = 1) {
    const t = this.controls.target;
    const offset = this.camera.position.clone().sub(t);
    const sph = new THREE.Spherical().setFromVector3(new THREE.Vector3(offset.x, offset.z, -offset.y));
    sph.theta += THREE.MathUtils.degToRad(azimuthDeg);
    sph.phi = THREE.MathUtils.clamp(sph.phi - THREE.MathUtils.degToRad(polarDeg), 0.02, Math.PI - 0.02);
    sph.radius *= zoom;
    const v = new THREE.Vector3().setFromSpherical(sph);
    this.camera.position.set(t.x + v.x, t.y - v.z, t.z + v.y);
    this.camera.lookAt(t);
    this.controls.update();
    this.render();
  }

  // ---- hover and highlight ----------------------------------------------------
  pick(e) {
    const r = this.renderer.domElement.getBoundingClientRect();
    const p = new THREE.Vector2((e.clientX - r.left) / r.width * 2 - 1, -(e.clientY - r.top) / r.height * 2 + 1);
    this.raycaster.setFromCamera(p, this.camera);
    const hit = this.raycaster.intersectObjects(this.pickable, false)[0];
    this.onHover(hit ? hit.object.userData.instance : null);
  }

  highlight(instance) {
    this.hot = instance;
    for (const [name, mats] of this.owned) {
      for (const m of mats) m.emissive.copy(name === instance ? HOT : m.userData.base);
    }
    for (const el of this.labels.domElement.querySelectorAll(".label3d")) {
      el.classList.toggle("hot", el.dataset.instance === instance);
    }
    this.render();
  }

  placeTarget(xyz) { this.target.position.set(xyz[0], xyz[1], xyz[2]); this.render(); }
}

// Whether WebGL draws with a software rasterizer (the renderer's name, where the browser
// gives it; a browser that hides it counts as a GPU).
function softwareGL() {
  try {
    const gl = document.createElement("canvas").getContext("webgl2") || document.createElement("canvas").getContext("webgl");
    if (!gl) return false;
    const info = gl.getExtension("WEBGL_debug_renderer_info");
    const name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
    gl.getExtension("WEBGL_lose_context")?.loseContext();  // a context less held
    return /swiftshader|llvmpipe|softpipe|software/i.test(name);
  } catch (e) {
    return false;
  }
}
