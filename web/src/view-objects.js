// The objects of a robot in the 3D view (geometries, materials, meshes, lines, labels),
// built once when the scene's structure changes (another robot) and only moved (matrices
// and vertex positions) for a scene of the same robot at other joint values, so that a
// slider's update costs no shader compilation and no GPU allocation; the colliding
// shapes outlined in a colour no module type uses. The base of View (view3d.js), which
// owns the renderer, the camera and the groups these methods fill.
import * as THREE from "three";
import { CSS2DObject } from "three/examples/jsm/renderers/CSS2DRenderer.js";
import { CLASH_RGB } from "./colours.js";
import { parseLabel, termHtml } from "./format.js";

// colours are given in sRGB (as the legend's swatches show them)
const CLASH = new THREE.Color().setRGB(CLASH_RGB[0], CLASH_RGB[1], CLASH_RGB[2], THREE.SRGBColorSpace);
const CLASH_GLOW = CLASH.clone().multiplyScalar(0.45);
const BLACK = new THREE.Color(0, 0, 0);
const UP = new THREE.Vector3(0, 1, 0);

export class Drawing {
  // ---- drawing ----------------------------------------------------------------
  // Build the objects when the structure changed, else move them; returns "built" or "moved".
  draw(s, meshes, colourOf) {
    const shapes = s.shapes || [];
    const signature = JSON.stringify([
      shapes.map((sh) => [sh.name, sh.kind, sh.dims, sh.mesh && Boolean(meshes[sh.mesh]), sh.type, sh.moving]),
      shapes.length ? [] : s.polygons.map((p) => p.corners.length),
      s.sticks.map((st) => [st.instance, st.points.length]),
      s.cylinders.map((c) => [c.instance, c.square]),
      s.axes.length, s.tools.length, s.frames.length]);
    let how = "moved";
    this.scale = s.scale;
    if (signature !== this.signature || this.colourKey !== colourOf.key) {
      this.build(s, meshes, colourOf);
      this.signature = signature;
      this.colourKey = colourOf.key;
      how = "built";
      // every material's shader now, the hidden collision outline's too: else the first
      // move into a collision compiled one in the middle of a drag
      this.renderer.compile(this.scene, this.camera);
    }
    this.move(s);
    const labelSignature = JSON.stringify(s.labels.map((l) => [l.text, l.instance]));
    if (labelSignature !== this.labelSignature) {
      this.clearLabels();
      for (const l of s.labels) this.addLabel(l);
      this.labelSignature = labelSignature;
    }
    s.labels.forEach((l, k) => {
      const obj = this.labelGroup.children[k];
      obj.position.copy(v3(l.position)).add(new THREE.Vector3(this.scale * 0.04, 0, this.scale * 0.02));
    });
    this.setClashing(new Set((s.collisions?.colliding || []).flat()));
    this.target.scale.setScalar(s.scale * 0.015);
    const step = niceStep(s.scale / 5);
    if (step !== this.gridStep) this.drawWorld(step);
    if (this.fresh) { this.resetView(); this.fresh = false; }
    this.highlight(this.hot);
    this.render();
    return how;
  }

  build(s, meshes, colourOf) {
    this.clear(this.robot);
    this.clear(this.frames);
    this.matUsed = 0;
    this.owned = new Map();
    this.pickable = [];
    const parts = { shapes: [], polygons: [], rods: [], axes: [], tools: [], frames: null };
    this.parts = parts;
    for (const sh of s.shapes || []) parts.shapes.push(this.addShape(sh, meshes, colourOf));
    if (!(s.shapes || []).length) for (const p of s.polygons) parts.polygons.push(this.addPolygon(p));
    for (const st of s.sticks) {
      for (let i = 0; i + 1 < st.points.length; i++) parts.rods.push(this.rod(colourOf(st), st.instance, false));
    }
    for (const c of s.cylinders) parts.rods.push(this.rod(colourOf(c), c.instance, c.square));
    for (const a of s.axes) parts.axes.push(this.addLine(this.robot, 2, 0x000000, true));
    for (const t of s.tools) parts.tools.push(this.addLine(this.robot, 2, 0x333333));
    if (s.frames.length) {
      const g = new THREE.BufferGeometry();
      g.setAttribute("position", new THREE.BufferAttribute(new Float32Array(s.frames.length * 18), 3));
      const colours = new Float32Array(s.frames.length * 18);
      const rgb = [[0.84, 0.15, 0.16], [0.17, 0.63, 0.17], [0.12, 0.47, 0.71]];
      for (let f = 0; f < s.frames.length; f++) {
        for (let i = 0; i < 3; i++) for (let e = 0; e < 2; e++) colours.set(rgb[i], f * 18 + i * 6 + e * 3);
      }
      g.setAttribute("color", new THREE.BufferAttribute(colours, 3));
      if (!this.frameMat) this.frameMat = new THREE.LineBasicMaterial({ vertexColors: true });
      parts.frames = new THREE.LineSegments(g, this.frameMat);
      parts.frames.frustumCulled = false;
      this.frames.add(parts.frames);
    }
  }

  move(s) {
    const p = this.parts;
    this.scale = s.scale;
    (s.shapes || []).forEach((sh, k) => {
      const part = p.shapes[k];
      if (!part) return;
      part.mesh.matrix.copy(matrix4(sh.pose));
      if (part.edges) part.edges.matrix.copy(part.mesh.matrix);
      part.outline.matrix.multiplyMatrices(part.mesh.matrix, part.grow);
      part.mesh.matrixWorldNeedsUpdate = true;
    });
    if (!(s.shapes || []).length) {
      s.polygons.forEach((poly, k) => {
        const part = p.polygons[k];
        const c = poly.corners, pos = part.mesh.geometry.attributes.position;
        let n = 0;
        for (let j = 1; j + 1 < c.length; j++) for (const v of [c[0], c[j], c[j + 1]]) pos.setXYZ(n++, v[0], v[1], v[2]);
        pos.needsUpdate = true;
        part.mesh.geometry.computeVertexNormals();
        part.mesh.geometry.computeBoundingSphere();
        setPoints(part.ring, [...c, c[0]]);
      });
    }
    let r = 0;
    for (const st of s.sticks) {
      for (let i = 0; i + 1 < st.points.length; i++) placeRod(p.rods[r++], v3(st.points[i]), v3(st.points[i + 1]), s.scale * 0.008);
    }
    for (const c of s.cylinders) {
      const centre = v3(c.centre), axis = v3(c.axis);
      placeRod(p.rods[r++], centre.clone().addScaledVector(axis, -c.half_length), centre.clone().addScaledVector(axis, c.half_length), c.radius);
    }
    s.axes.forEach((a, k) => {
      setPoints(p.axes[k], a);
      p.axes[k].material.dashSize = s.scale * 0.01;
      p.axes[k].material.gapSize = s.scale * 0.006;
      p.axes[k].computeLineDistances();
    });
    s.tools.forEach((t, k) => setPoints(p.tools[k], t));
    if (p.frames) {
      const pos = p.frames.geometry.attributes.position;
      const L = s.scale * 0.07;
      s.frames.forEach((F, f) => {
        for (let i = 0; i < 3; i++) {
          pos.setXYZ(f * 6 + i * 2, F[0][3], F[1][3], F[2][3]);
          pos.setXYZ(f * 6 + i * 2 + 1, F[0][3] + L * F[0][i], F[1][3] + L * F[1][i], F[2][3] + L * F[2][i]);
        }
      });
      pos.needsUpdate = true;
    }
  }

  // The colliding shapes: their outline shown and their faces tinted (whatever the
  // module's colour, which is never this one); the names for the tests and assistive tools.
  setClashing(clash) {
    const names = [];
    for (const part of this.parts.shapes) {
      if (!part) continue;
      const on = clash.has(part.name);
      part.outline.visible = on;
      part.material.userData.base = on ? CLASH_GLOW : BLACK;
      if (on) names.push(part.name);
    }
    this.box.dataset.clashing = names.sort().join(" ");
  }

  own(instance, material, object) {
    object.userData.instance = instance;
    if (!instance) return;
    if (!this.owned.has(instance)) this.owned.set(instance, []);
    this.owned.get(instance).push(material);
    this.pickable.push(object);
  }

  material(colour, opacity = 1) {
    let m = this.matPool[this.matUsed];
    if (!m) {
      m = new THREE.MeshLambertMaterial({ side: THREE.DoubleSide });
      this.matPool.push(m);
    }
    this.matUsed += 1;
    m.color.setRGB(colour[0], colour[1], colour[2], THREE.SRGBColorSpace);
    m.emissive.setRGB(0, 0, 0);
    m.userData.base = BLACK;
    if (m.transparent !== opacity < 1) { m.transparent = opacity < 1; m.needsUpdate = true; }
    m.opacity = opacity;
    return m;
  }

  lineMaterial(colour, dashed = false) {
    const key = `${colour}|${dashed}`;
    if (!this.lineMats.has(key)) {
      this.lineMats.set(key, dashed ? new THREE.LineDashedMaterial({ color: colour, dashSize: 10, gapSize: 6 })
        : new THREE.LineBasicMaterial({ color: colour }));
    }
    return this.lineMats.get(key);
  }

  addLine(group, n, colour, dashed = false) {
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(new Float32Array(n * 3), 3));
    // a dashed material is shared; each axis keeps its own (scale-dependent) copy
    const mat = dashed ? this.lineMaterial(colour, true).clone() : this.lineMaterial(colour);
    const l = new THREE.Line(g, mat);
    l.frustumCulled = false;
    group.add(l);
    return l;
  }

  addShape(sh, meshes, colourOf) {
    const d = sh.dims;
    let g;
    if (sh.kind === "box") g = cached(this.meshCache, `box|${d}`, () => new THREE.BoxGeometry(d[0], d[1], d[2]));
    else if (sh.kind === "cylinder") g = cached(this.meshCache, `cyl|${d}`, () => new THREE.CylinderGeometry(d[0], d[0], d[1], 24).rotateX(Math.PI / 2));
    else if (sh.kind === "sphere") g = cached(this.meshCache, `sph|${d}`, () => new THREE.SphereGeometry(d[0], 20, 14));
    else if (sh.kind === "mesh" && sh.mesh && meshes[sh.mesh]) {
      g = cached(this.meshCache, `${sh.mesh}|${d.join(",")}`, () => {
        const m = meshes[sh.mesh];
        const geo = new THREE.BufferGeometry();
        geo.setAttribute("position", new THREE.Float32BufferAttribute(m.vertices.flat(), 3));
        geo.setIndex(m.faces.flat());
        geo.scale(d[0], d[1], d[2]);
        geo.computeVertexNormals();
        return geo;
      });
    } else return null;
    const base = colourOf(sh);
    const shade = sh.moving ? base : base.map((c) => 0.75 * c);
    const mat = this.material(shade);
    const mesh = new THREE.Mesh(g, mat);
    mesh.matrixAutoUpdate = false;
    this.robot.add(mesh);
    this.own(sh.instance, mat, mesh);
    // the outline: the shape's back faces, grown about its centre by a fixed width
    if (!g.boundingSphere) g.computeBoundingSphere();
    const { center, radius } = g.boundingSphere;
    const k = 1 + Math.max(this.scaleHint(), 1e-9) * 0.012 / Math.max(radius, 1e-9);
    const grow = new THREE.Matrix4().makeTranslation(center.x, center.y, center.z)
      .multiply(new THREE.Matrix4().makeScale(k, k, k))
      .multiply(new THREE.Matrix4().makeTranslation(-center.x, -center.y, -center.z));
    const outline = new THREE.Mesh(g, this.outlineMat);
    outline.matrixAutoUpdate = false;
    outline.visible = false;
    outline.userData.outline = sh.name;
    this.robot.add(outline);
    let edges = null;
    if (sh.kind === "box") {
      const eg = cached(this.meshCache, `edges|${d}`, () => new THREE.EdgesGeometry(g));
      edges = new THREE.LineSegments(eg, this.lineMaterial(0x222222));
      edges.matrixAutoUpdate = false;
      this.robot.add(edges);
    }
    return { name: sh.name, mesh, edges, outline, grow, material: mat };
  }

  scaleHint() { return this.scale; }

  addPolygon(p) {
    const c = p.corners;
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(new Float32Array((c.length - 2) * 9), 3));
    const mesh = new THREE.Mesh(g, this.material(p.colour, 0.55));
    mesh.frustumCulled = false;
    this.robot.add(mesh);
    const ring = this.addLine(this.robot, c.length + 1, 0x333333);
    return { mesh, ring };
  }

  rod(colour, instance, square) {
    const mat = this.material(colour);
    const mesh = new THREE.Mesh(square ? this.unitRod.square : this.unitRod.round, mat);
    this.robot.add(mesh);
    this.own(instance, mat, mesh);
    return mesh;
  }

  addLabel(l) {
    const { name, surface } = parseLabel(l.text);
    const div = document.createElement("div");
    div.className = "label3d-anchor";
    const inner = document.createElement("div");
    inner.className = "label3d";
    inner.dataset.instance = l.instance || name;
    inner.innerHTML = termHtml(name, surface);
    inner.addEventListener("pointerenter", () => this.onHover(inner.dataset.instance));
    inner.addEventListener("pointerleave", () => this.onHover(null));
    div.appendChild(inner);
    this.labelGroup.add(new CSS2DObject(div));
  }

  clearLabels() {
    for (const o of this.labelGroup.children) if (o.element && o.element.parentNode) o.element.parentNode.removeChild(o.element);
    this.labelGroup.clear();
  }

  drawWorld(step) {
    this.dispose(this.world);
    this.gridStep = step;
    const size = step * 20;
    const grid = new THREE.GridHelper(size, 20, 0x8c959e, 0xc9cfd4);
    grid.rotation.x = Math.PI / 2;  // the x-y plane (z up)
    this.world.add(grid);
    const L = step * 2;
    [[1, 0, 0, 0xd62728, "x"], [0, 1, 0, 0x2ca02c, "y"], [0, 0, 1, 0x1f77b4, "z"]].forEach(([x, y, z, col, name]) => {
      const tip = new THREE.Vector3(x, y, z).multiplyScalar(L);
      const g = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), tip]);
      this.world.add(new THREE.Line(g, this.lineMaterial(col)));
      const div = document.createElement("div");
      div.className = "axis3d";
      div.textContent = name;
      const label = new CSS2DObject(div);
      label.position.copy(tip.multiplyScalar(1.08));
      this.world.add(label);
    });
    this.world.userData.step = step;
  }

  // Remove a group's objects; geometries are disposed unless cached or shared, materials
  // never (they are pooled or shared, so their shader programs stay compiled).
  clear(group) {
    const shared = new Set([...this.meshCache.values(), this.unitRod.round, this.unitRod.square]);
    group.traverse((o) => {
      if (o.geometry && !shared.has(o.geometry)) o.geometry.dispose();
      if (o.element && o.element.parentNode) o.element.parentNode.removeChild(o.element);
    });
    group.clear();
  }

  dispose(group) {
    group.traverse((o) => {
      if (o.geometry) o.geometry.dispose();
      if (o.element && o.element.parentNode) o.element.parentNode.removeChild(o.element);
    });
    group.clear();
  }
}

function cached(map, key, make) {
  if (!map.has(key)) map.set(key, make());
  return map.get(key);
}

function v3(p) { return new THREE.Vector3(p[0], p[1], p[2]); }

// A unit rod (radius 1, length 1 along y) placed from a to b with a radius.
function placeRod(mesh, a, b, radius) {
  const dir = new THREE.Vector3().subVectors(b, a);
  const len = dir.length();
  mesh.visible = len > 1e-9;
  if (!mesh.visible) return;
  mesh.position.copy(a).addScaledVector(dir, 0.5);
  mesh.quaternion.setFromUnitVectors(UP, dir.multiplyScalar(1 / len));
  mesh.scale.set(radius, len, radius);
}

function setPoints(line, points) {
  const pos = line.geometry.attributes.position;
  points.forEach((p, i) => pos.setXYZ(i, p[0], p[1], p[2]));
  pos.needsUpdate = true;
}

function matrix4(T) {
  const m = new THREE.Matrix4();
  m.set(T[0][0], T[0][1], T[0][2], T[0][3], T[1][0], T[1][1], T[1][2], T[1][3],
    T[2][0], T[2][1], T[2][2], T[2][3], T[3][0], T[3][1], T[3][2], T[3][3]);
  return m;
}

function niceStep(x) {
  const p = Math.pow(10, Math.floor(Math.log10(Math.max(x, 1e-9))));
  const f = x / p;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}
