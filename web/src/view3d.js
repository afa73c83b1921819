// The 3D view: the robot as the server's scene gives it (module shapes and meshes, or
// sticks and joint bodies for modules without geometry), a ground grid, world axes,
// frames, labels with raised position numbers and lowered surface codes, the IK target,
// fit and reset of the camera, hover and highlight by instance, collisions in red.
import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { TransformControls } from "three/examples/jsm/controls/TransformControls.js";
import { CSS2DObject, CSS2DRenderer } from "three/examples/jsm/renderers/CSS2DRenderer.js";
import { parseLabel, termHtml } from "./format.js";

const HOME_DIRECTION = new THREE.Vector3(1.1, -1.6, 0.8).normalize();
const HOT = new THREE.Color(0x8a6d00);
const CLASH = new THREE.Color(0xc00000);

export class View {
  constructor(box, { onHover, onTargetMoved }) {
    this.box = box;
    this.onHover = onHover;
    this.onTargetMoved = onTargetMoved;
    this.meshCache = new Map();
    this.owned = new Map(); // instance → [materials]
    this.pickable = [];
    this.hot = null;
    this.scale = 1000;
    this.fresh = true;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    box.appendChild(this.renderer.domElement);
    this.renderer.domElement.setAttribute("aria-hidden", "true");
    this.labels = new CSS2DRenderer();
    Object.assign(this.labels.domElement.style, { position: "absolute", top: "0", left: "0", pointerEvents: "none" });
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
    this.scene.add(this.world, this.robot, this.frames);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener("change", () => this.render());
    this.target = new THREE.Mesh(new THREE.SphereGeometry(1, 16, 12), new THREE.MeshBasicMaterial({ color: 0xffcc00 }));
    this.scene.add(this.target);
    this.dragger = new TransformControls(this.camera, this.renderer.domElement);
    this.dragger.attach(this.target);
    this.dragger.setSize(0.6);
    this.dragger.addEventListener("dragging-changed", (e) => { this.controls.enabled = !e.value; });
    this.dragger.addEventListener("objectChange", () => this.onTargetMoved(this.target.position));
    this.dragger.addEventListener("change", () => this.render());
    this.scene.add(this.dragger.getHelper ? this.dragger.getHelper() : this.dragger);
    this.raycaster = new THREE.Raycaster();
    this.renderer.domElement.addEventListener("pointermove", (e) => this.pick(e));
    this.renderer.domElement.addEventListener("pointerleave", () => this.onHover(null));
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

  // Drawn on demand (a change of scene, camera, size or target), not in a loop: the page
  // stays idle when nothing moves.
  render() {
    if (this.frame) return;
    this.frame = requestAnimationFrame(() => {
      this.frame = 0;
      this.renderer.render(this.scene, this.camera);
      this.labels.render(this.scene, this.camera);
    });
  }

  setVisible({ labels, frames, grid }) {
    if (labels !== undefined) this.labels.domElement.style.display = labels ? "" : "none";
    if (frames !== undefined) this.frames.visible = frames;
    if (grid !== undefined) this.world.visible = grid;
    this.render();
  }

  // ---- drawing ----------------------------------------------------------------
  draw(s, meshes) {
    this.dispose(this.robot);
    this.dispose(this.frames);
    this.owned = new Map();
    this.pickable = [];
    this.scale = s.scale;
    const clash = new Set((s.collisions?.colliding || []).flat());
    for (const sh of s.shapes || []) this.addShape(sh, meshes, clash.has(sh.name));
    // the shapes drawn in red, for the tests and for assistive tools
    this.box.dataset.clashing = (s.shapes || []).filter((sh) => clash.has(sh.name)).map((sh) => sh.name).sort().join(" ");
    if (!(s.shapes || []).length) for (const p of s.polygons) this.addPolygon(p);
    for (const st of s.sticks) {
      for (let i = 0; i + 1 < st.points.length; i++) {
        this.rod(v3(st.points[i]), v3(st.points[i + 1]), s.scale * 0.008, st.colour, st.instance);
      }
    }
    for (const c of s.cylinders) {
      const centre = v3(c.centre), axis = v3(c.axis);
      this.rod(centre.clone().addScaledVector(axis, -c.half_length), centre.clone().addScaledVector(axis, c.half_length),
        c.radius, c.colour, c.instance, c.square);
    }
    for (const a of s.axes) this.robot.add(line([v3(a[0]), v3(a[1])], 0x000000, s.scale));
    for (const t of s.tools) this.robot.add(line([v3(t[0]), v3(t[1])], 0x333333));
    const L = s.scale * 0.07;
    for (const F of s.frames) {
      const o = v3([F[0][3], F[1][3], F[2][3]]);
      [0xd62728, 0x2ca02c, 0x1f77b4].forEach((col, i) => {
        this.frames.add(line([o, o.clone().add(v3([F[0][i], F[1][i], F[2][i]]).multiplyScalar(L))], col));
      });
    }
    for (const l of s.labels) this.addLabel(l);
    this.target.scale.setScalar(s.scale * 0.015);
    this.drawWorld(s.scale);
    if (this.fresh) { this.resetView(); this.fresh = false; }
    this.highlight(this.hot);
    this.render();
  }

  own(instance, material, object) {
    object.userData.instance = instance;
    if (!instance) return;
    if (!this.owned.has(instance)) this.owned.set(instance, []);
    this.owned.get(instance).push(material);
    this.pickable.push(object);
  }

  material(colour, clash, opacity = 1) {
    const m = new THREE.MeshLambertMaterial({ color: new THREE.Color(colour[0], colour[1], colour[2]), side: THREE.DoubleSide });
    if (opacity < 1) { m.transparent = true; m.opacity = opacity; }
    if (clash) {  // red whatever the module's colour
      m.color = CLASH.clone();
      m.emissive = new THREE.Color(0x500000);
      m.userData.base = m.emissive.clone();
    } else m.userData.base = new THREE.Color(0, 0, 0);
    return m;
  }

  addShape(sh, meshes, clash) {
    const d = sh.dims;
    let g;
    if (sh.kind === "box") g = new THREE.BoxGeometry(d[0], d[1], d[2]);
    else if (sh.kind === "cylinder") g = new THREE.CylinderGeometry(d[0], d[0], d[1], 24).rotateX(Math.PI / 2);
    else if (sh.kind === "sphere") g = new THREE.SphereGeometry(d[0], 20, 14);
    else if (sh.kind === "mesh" && sh.mesh && meshes[sh.mesh]) {
      const key = `${sh.mesh}|${d.join(",")}`;
      if (!this.meshCache.has(key)) {
        const m = meshes[sh.mesh];
        const geo = new THREE.BufferGeometry();
        geo.setAttribute("position", new THREE.Float32BufferAttribute(m.vertices.flat(), 3));
        geo.setIndex(m.faces.flat());
        geo.scale(d[0], d[1], d[2]);
        geo.computeVertexNormals();
        geo.userData.cached = true;
        this.meshCache.set(key, geo);
      }
      g = this.meshCache.get(key);
    } else return;
    const shade = sh.moving ? sh.colour : sh.colour.map((c) => 0.75 * c);
    const mat = this.material(shade, clash);
    const mesh = new THREE.Mesh(g, mat);
    mesh.matrixAutoUpdate = false;
    mesh.matrix.copy(matrix4(sh.pose));
    this.robot.add(mesh);
    this.own(sh.instance, mat, mesh);
    if (sh.kind === "box") {
      const edges = new THREE.LineSegments(new THREE.EdgesGeometry(g), new THREE.LineBasicMaterial({ color: 0x222222 }));
      edges.matrixAutoUpdate = false;
      edges.matrix.copy(mesh.matrix);
      this.robot.add(edges);
    }
  }

  addPolygon(p) {
    const c = p.corners, pos = [];
    for (let k = 1; k + 1 < c.length; k++) pos.push(...c[0], ...c[k], ...c[k + 1]);
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.Float32BufferAttribute(pos, 3));
    g.computeVertexNormals();
    this.robot.add(new THREE.Mesh(g, this.material(p.colour, false, 0.55)));
    const ring = [...c, c[0]].map(v3);
    this.robot.add(line(ring, 0x333333));
  }

  rod(a, b, radius, colour, instance, square = false) {
    const dir = new THREE.Vector3().subVectors(b, a);
    const len = dir.length();
    if (len < 1e-9) return;
    const g = new THREE.CylinderGeometry(radius, radius, len, square ? 4 : 14);
    const mat = this.material(colour, false);
    const mesh = new THREE.Mesh(g, mat);
    mesh.position.copy(a).addScaledVector(dir, 0.5);
    mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), dir.normalize());
    this.robot.add(mesh);
    this.own(instance, mat, mesh);
  }

  addLabel(l) {
    const { name, surface } = parseLabel(l.text);
    const div = document.createElement("div");
    div.className = "label3d";
    div.dataset.instance = l.instance || name;
    div.innerHTML = termHtml(name, surface);
    div.addEventListener("pointerenter", () => this.onHover(div.dataset.instance));
    div.addEventListener("pointerleave", () => this.onHover(null));
    const obj = new CSS2DObject(div);
    obj.position.copy(v3(l.position)).add(new THREE.Vector3(this.scale * 0.04, 0, this.scale * 0.02));
    this.robot.add(obj);
  }

  drawWorld(scale) {
    this.dispose(this.world);
    const step = niceStep(scale / 5);
    const size = step * 20;
    const grid = new THREE.GridHelper(size, 20, 0x8c959e, 0xc9cfd4);
    grid.rotation.x = Math.PI / 2;  // the x-y plane (z up)
    this.world.add(grid);
    const L = step * 2;
    [[1, 0, 0, 0xd62728, "x"], [0, 1, 0, 0x2ca02c, "y"], [0, 0, 1, 0x1f77b4, "z"]].forEach(([x, y, z, col, name]) => {
      const tip = new THREE.Vector3(x, y, z).multiplyScalar(L);
      const l = line([new THREE.Vector3(), tip], col);
      l.material.linewidth = 2;
      this.world.add(l);
      const div = document.createElement("div");
      div.className = "axis3d";
      div.textContent = name;
      const label = new CSS2DObject(div);
      label.position.copy(tip.multiplyScalar(1.08));
      this.world.add(label);
    });
    this.world.userData.step = step;
  }

  dispose(group) {
    group.traverse((o) => {
      if (o.geometry && !o.geometry.userData.cached) o.geometry.dispose();
      if (o.material) o.material.dispose();
      if (o.element && o.element.parentNode) o.element.parentNode.removeChild(o.element);
    });
    group.clear();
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

function v3(p) { return new THREE.Vector3(p[0], p[1], p[2]); }

function matrix4(T) {
  const m = new THREE.Matrix4();
  m.set(T[0][0], T[0][1], T[0][2], T[0][3], T[1][0], T[1][1], T[1][2], T[1][3],
    T[2][0], T[2][1], T[2][2], T[2][3], T[3][0], T[3][1], T[3][2], T[3][3]);
  return m;
}

function line(points, colour, dashScale = 0) {
  const g = new THREE.BufferGeometry().setFromPoints(points);
  const m = dashScale ? new THREE.LineDashedMaterial({ color: colour, dashSize: dashScale * 0.01, gapSize: dashScale * 0.006 })
    : new THREE.LineBasicMaterial({ color: colour });
  const l = new THREE.Line(g, m);
  if (dashScale) l.computeLineDistances();
  return l;
}

function niceStep(x) {
  const p = Math.pow(10, Math.floor(Math.log10(Math.max(x, 1e-9))));
  const f = x / p;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}
