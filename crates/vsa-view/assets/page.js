// The 3-D stiffness view: reads the scene JSON, draws the robot skeleton and the stiffness ellipsoids with
// three.js (global THREE, orbit controls in VSA_ORBIT), fills the numbers panel and the sliders, and sets
// document.body.dataset.vsaReady = "true" once the first frame is on screen.
(function () {
  "use strict";
  const scene = JSON.parse(document.getElementById("vsa-scene").textContent);
  const COLOURS = { desired: 0x2f6fdd, obtained: 0xee7722, link: 0x58585c, rigid: 0x9a9a9a, mesh: 0xb4b8c0 };
  // ColorBrewer YlGn (light: soft, dark: stiff); it has no blue or orange, the ellipsoids' colours.
  const RAMP = [
    [217, 240, 163], [173, 221, 142], [120, 198, 121], [65, 171, 93], [35, 132, 67], [0, 104, 55], [0, 69, 41],
  ];

  // ---------- numbers ----------
  function num(x, digits) {
    if (x === null || x === undefined || !Number.isFinite(x)) return "–";
    const a = Math.abs(x);
    if (a !== 0 && (a >= 1e6 || a < 1e-3)) return x.toExponential(digits - 1);
    if (a >= Math.pow(10, digits)) return x.toFixed(0);
    return x.toPrecision(digits);
  }
  function deg(x) { return x === null ? "undefined" : x.toFixed(2) + "°"; }
  function pct(x) { return (100 * x).toFixed(2) + " %"; }
  function el(tag, attrs, children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === "text") e.textContent = v; else if (k === "html") e.innerHTML = v; else e.setAttribute(k, v);
    }
    for (const c of children || []) e.appendChild(c);
    return e;
  }

  // ---------- joint stiffness colours (log scale) ----------
  const [kLo, kHi] = scene.k_range;
  function ramp(t) {
    const x = Math.min(1, Math.max(0, t)) * (RAMP.length - 1);
    const i = Math.min(RAMP.length - 2, Math.floor(x));
    const f = x - i;
    return RAMP[i].map((c, j) => Math.round(c + f * (RAMP[i + 1][j] - c)));
  }
  function kRgb(k) {
    if (k === null) return [154, 154, 154];
    const t = kHi > kLo ? (Math.log(k) - Math.log(kLo)) / (Math.log(kHi) - Math.log(kLo)) : 0.5;
    return ramp(t);
  }
  function css(rgb) { return "rgb(" + rgb.join(",") + ")"; }
  function hex(rgb) { return (rgb[0] << 16) | (rgb[1] << 8) | rgb[2]; }

  // ---------- geometry helpers ----------
  const V = (a) => new THREE.Vector3(a[0], a[1], a[2]);
  function toWorld(state, a) {
    // Task-frame vector to base coordinates (the tool frame rotates with the tool).
    if (scene.frame !== "tool") return V(a);
    const R = state.tool.rotation;
    return new THREE.Vector3(
      R[0][0] * a[0] + R[0][1] * a[1] + R[0][2] * a[2],
      R[1][0] * a[0] + R[1][1] * a[1] + R[1][2] * a[2],
      R[2][0] * a[0] + R[2][1] * a[1] + R[2][2] * a[2]);
  }
  function points(state) {
    return [new THREE.Vector3(0, 0, 0)].concat(state.joints.map((j) => V(j.origin)), [V(state.tool.position)]);
  }
  let reach = 0;
  for (const s of scene.states) for (const p of points(s)) reach = Math.max(reach, p.length());
  reach = Math.max(reach, 0.1);
  const maxValue = { translational: 0, rotational: 0 };
  for (const part of ["translational", "rotational"]) {
    maxValue[part] = Math.max(...scene.desired[part].values,
      ...scene.states.map((s) => Math.max(...s.obtained[part].values)));
  }
  // One scale per block for all states: the largest eigenvalue is a semi-axis of 0.3 reach.
  const metresPer = { translational: 0.3 * reach / maxValue.translational,
    rotational: 0.3 * reach / maxValue.rotational };

  // ---------- renderer, camera, controls ----------
  const holder = document.getElementById("vsa-canvas");
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    holder.appendChild(el("div", { id: "vsa-nowebgl", text: "This page needs WebGL, which this browser does not offer." }));
    throw e;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  holder.appendChild(renderer.domElement);
  const world = new THREE.Scene();
  world.background = new THREE.Color(0xf5f6f8);
  const camera = new THREE.PerspectiveCamera(40, 1, reach / 200, reach * 50);
  camera.up.set(0, 0, 1);
  world.add(new THREE.HemisphereLight(0xffffff, 0x909090, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(1, -0.5, 2);
  camera.add(sun);
  world.add(camera);
  const grid = new THREE.GridHelper(4 * reach, 16, 0xb8bcc6, 0xdde0e6);
  grid.rotation.x = Math.PI / 2;
  world.add(grid);
  world.add(new THREE.AxesHelper(0.25 * reach));
  const controls = new VSA_ORBIT.OrbitControls(camera, renderer.domElement);

  function resize() {
    const w = holder.clientWidth, h = holder.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
    render();
  }
  function render() { renderer.render(world, camera); }
  controls.addEventListener("change", render);
  window.addEventListener("resize", resize);

  // ---------- drawing ----------
  const robot = new THREE.Group();
  const ellipsoids = new THREE.Group();
  world.add(robot, ellipsoids);
  // ---------- URDF meshes (vsa view --meshes): one geometry each, placed on its joint frame per state ----------
  const meshGroup = new THREE.Group();
  world.add(meshGroup);
  function frameMatrix(f) {
    const R = f.rotation, p = f.position;
    return new THREE.Matrix4().set(R[0][0], R[0][1], R[0][2], p[0], R[1][0], R[1][1], R[1][2], p[1],
      R[2][0], R[2][1], R[2][2], p[2], 0, 0, 0, 1);
  }
  const meshObjects = (scene.meshes || []).map((m) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.Float32BufferAttribute(m.vertices, 3));
    g.setIndex(m.indices);
    g.computeVertexNormals();
    const mesh = new THREE.Mesh(g, new THREE.MeshPhongMaterial({
      color: COLOURS.mesh, transparent: true, opacity: 0.55, side: THREE.DoubleSide, depthWrite: false }));
    mesh.matrixAutoUpdate = false;
    meshGroup.add(mesh);
    return { view: m, mesh: mesh };
  });
  function placeMeshes(state) {
    for (const o of meshObjects) {
      const m = o.view.frame === null || o.view.frame === undefined
        ? new THREE.Matrix4() : frameMatrix(state.frames[o.view.frame]);
      m.multiply(frameMatrix(o.view.offset));
      m.multiply(new THREE.Matrix4().makeScale(o.view.scale[0], o.view.scale[1], o.view.scale[2]));
      o.mesh.matrix.copy(m);
      o.mesh.matrixWorldNeedsUpdate = true;
    }
  }
  function clear(group) {
    for (const c of [...group.children]) {
      group.remove(c);
      c.traverse((o) => { if (o.geometry) o.geometry.dispose(); if (o.material) o.material.dispose(); });
    }
  }
  function rod(a, b, radius, colour) {
    const d = new THREE.Vector3().subVectors(b, a);
    const len = d.length();
    const m = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, Math.max(len, 1e-9), 16),
      new THREE.MeshPhongMaterial({ color: colour }));
    m.position.copy(a).addScaledVector(d, 0.5);
    if (len > 0) m.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), d.normalize());
    return m;
  }
  function arrow(origin, axis, length, colour) {
    const g = new THREE.Group();
    const dir = axis.clone().normalize();
    const tail = origin.clone().addScaledVector(dir, -0.5 * length);
    const neck = origin.clone().addScaledVector(dir, 0.3 * length);
    g.add(rod(tail, neck, 0.018 * reach, colour));
    const head = new THREE.Mesh(new THREE.ConeGeometry(0.04 * reach, 0.2 * length, 20),
      new THREE.MeshPhongMaterial({ color: colour }));
    head.position.copy(neck).addScaledVector(dir, 0.1 * length);
    head.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), dir);
    g.add(head);
    return g;
  }
  function drawRobot(state) {
    clear(robot);
    const pts = points(state);
    for (let i = 0; i + 1 < pts.length; i++) robot.add(rod(pts[i], pts[i + 1], 0.008 * reach, COLOURS.link));
    state.joints.forEach((j, i) => {
      const c = hex(kRgb(state.k[i]));
      robot.add(arrow(V(j.origin), V(j.axis), 0.22 * reach, c));
      const ball = new THREE.Mesh(new THREE.SphereGeometry(0.022 * reach, 16, 12),
        new THREE.MeshPhongMaterial({ color: c }));
      ball.position.copy(V(j.origin));
      robot.add(ball);
    });
    const tool = V(state.tool.position);
    const R = state.tool.rotation;
    [0xd03030, 0x30a030, 0x3050d0].forEach((c, i) => {
      const a = new THREE.Vector3(R[0][i], R[1][i], R[2][i]);
      const line = new THREE.BufferGeometry().setFromPoints([tool, tool.clone().addScaledVector(a, 0.12 * reach)]);
      robot.add(new THREE.Line(line, new THREE.LineBasicMaterial({ color: c })));
    });
  }
  function ellipsoid(state, principal, colour, opacity, part, order) {
    const g = new THREE.Group();
    const axes = principal.axes.map((a) => toWorld(state, a).normalize());
    const lengths = principal.values.map((v) => Math.max(v, 0) * metresPer[part]);
    const basis = new THREE.Matrix4().makeBasis(axes[0], axes[1], axes[2]);
    const m = new THREE.Mesh(new THREE.SphereGeometry(1, 48, 32), new THREE.MeshPhongMaterial({
      color: colour, transparent: true, opacity: opacity, depthWrite: false, side: THREE.DoubleSide,
      shininess: 30,
    }));
    m.scale.set(Math.max(lengths[0], 1e-6), Math.max(lengths[1], 1e-6), Math.max(lengths[2], 1e-6));
    m.quaternion.setFromRotationMatrix(basis);
    m.renderOrder = order;
    g.add(m);
    const segs = [];
    axes.forEach((a, i) => {
      segs.push(a.clone().multiplyScalar(-1.15 * lengths[i]), a.clone().multiplyScalar(1.15 * lengths[i]));
    });
    g.add(new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(segs),
      new THREE.LineBasicMaterial({ color: colour })));
    // The three principal ellipses: the outline stays readable where the two ellipsoids overlap.
    for (const [i, j] of [[0, 1], [1, 2], [2, 0]]) {
      const ring = [];
      for (let t = 0; t <= 96; t++) {
        const a = 2 * Math.PI * t / 96;
        ring.push(axes[i].clone().multiplyScalar(lengths[i] * Math.cos(a))
          .addScaledVector(axes[j], lengths[j] * Math.sin(a)));
      }
      g.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(ring),
        new THREE.LineBasicMaterial({ color: colour })));
    }
    g.position.copy(V(state.tool.position));
    return g;
  }
  let part = "translational";
  let current = scene.initial;
  function drawEllipsoids(state) {
    clear(ellipsoids);
    if (show.desired) ellipsoids.add(ellipsoid(state, scene.desired[part], COLOURS.desired, 0.25, part, 1));
    if (show.obtained) ellipsoids.add(ellipsoid(state, state.obtained[part], COLOURS.obtained, 0.55, part, 2));
  }
  // "#hide=desired,obtained" in the URL starts with those ellipsoids hidden.
  const hidden = (/hide=([a-z,]+)/.exec(window.location.hash) || [, ""])[1].split(",");
  const show = { desired: !hidden.includes("desired"), obtained: !hidden.includes("obtained") };

  // ---------- panel ----------
  const panel = document.getElementById("vsa-panel");
  const numbers = el("div");
  function unitK(i) { return scene.robot.joint_kinds[i] === "prismatic" ? "N/m" : "Nm/rad"; }
  function fillNumbers(state) {
    const e = state.errors;
    const rows = [
      ["Δ<sub>T</sub><sup>Rot</sup> translational axes", deg(e.axis_t_deg)],
      ["Δ<sub>R</sub><sup>Rot</sup> rotational axes", deg(e.axis_r_deg)],
      ["Δ<sub>T</sub><sup>Rel</sup> translational eigenvalues", pct(e.rel_t)],
      ["Δ<sub>R</sub><sup>Rel</sup> rotational eigenvalues", pct(e.rel_r)],
      ["Δ<sub>K</sub> largest coupling (N)", num(e.coupling, 4)],
    ];
    const joints = scene.robot.joint_names.map((name, i) => {
      const q = state.q[i];
      const qText = scene.robot.joint_kinds[i] === "prismatic" ? num(q, 4) + " m"
        : num(q, 4) + " rad (" + (q * 180 / Math.PI).toFixed(1) + "°)";
      const k = state.k[i];
      return "<tr><td>" + escapeHtml(name) + "</td><td>" + qText + "</td><td><span class=\"swatch\" style=\"background:"
        + css(kRgb(k)) + "\"></span>" + (k === null ? "rigid" : num(k, 4) + " " + unitK(i)) + "</td></tr>";
    }).join("");
    const eig = (label, p) => "<tr><td>" + label + "</td>" + p.values.map((v) => "<td>" + num(v, 4) + "</td>").join("") + "</tr>";
    numbers.innerHTML = "<div class=\"state\">" + escapeHtml(state.label) + "</div>"
      + "<div class=\"big\">B = " + num(state.b, 5) + "</div>"
      + "<div>B / ‖K<sub>CD</sub>‖<sub>G</sub> = " + num(state.b_relative, 4) + " (‖K<sub>CD</sub>‖<sub>G</sub> = "
      + num(scene.desired_norm, 5) + ")</div>"
      + "<h2>Errors of eq. (11)</h2><table>" + rows.map((r) => "<tr><td>" + r[0] + "</td><td>" + r[1] + "</td></tr>").join("")
      + "</table><h2>Eigenvalues</h2><table><tr><th></th><th>λ<sub>1</sub></th><th>λ<sub>2</sub></th><th>λ<sub>3</sub></th></tr>"
      + eig("K<sub>T</sub> desired (N/m)", scene.desired.translational)
      + eig("K<sub>T</sub> obtained (N/m)", state.obtained.translational)
      + eig("K<sub>R</sub> desired (Nm/rad)", scene.desired.rotational)
      + eig("K<sub>R</sub> obtained (Nm/rad)", state.obtained.rotational) + "</table>"
      + "<h2>Joints</h2><table><tr><th>joint</th><th>q</th><th>k</th></tr>" + joints + "</table>";
  }
  function escapeHtml(s) {
    return String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", "\"": "&quot;" })[c]);
  }
  const scaleText = el("div", { class: "note" });
  function fillScale() {
    const unit = part === "translational" ? "N/m" : "Nm/rad";
    scaleText.textContent = "Ellipsoid semi-axes are proportional to the eigenvalues: 0.1 m of semi-axis = "
      + num(0.1 / metresPer[part], 4) + " " + unit + " (" + part + " block, the same for every posture).";
  }
  function showState(i) {
    current = i;
    const s = scene.states[i];
    drawRobot(s);
    placeMeshes(s);
    drawEllipsoids(s);
    fillNumbers(s);
    for (const sl of sliders) sl.sync(i);
    render();
  }

  function toggle(name, options, onChange) {
    const box = el("div", { class: "controls toggle" });
    options.forEach(([value, text], i) => {
      const input = el("input", { type: "radio", name: name, value: value });
      if (i === 0) input.checked = true;
      input.addEventListener("change", () => onChange(value));
      box.appendChild(el("label", {}, [input, el("span", { text: text })]));
    });
    return box;
  }
  function checkbox(text, colour, key) {
    const input = el("input", { type: "checkbox" });
    input.checked = show[key];
    input.addEventListener("change", () => { show[key] = input.checked; drawEllipsoids(scene.states[current]); render(); });
    return el("label", {}, [input, el("span", { class: "swatch", style: "background:#" + colour.toString(16).padStart(6, "0") }),
      el("span", { text: text })]);
  }
  const sliders = [];
  function buildPanel() {
    panel.appendChild(el("h2", { text: "View" }));
    const reset = el("button", { type: "button", id: "vsa-reset", text: "Reset view" });
    reset.addEventListener("click", () => { controls.reset(); render(); });
    const bar = el("div", { class: "controls" }, [reset, toggle("vsa-part",
      [["translational", "translational K_T"], ["rotational", "rotational K_R"]],
      (v) => { part = v; fillScale(); drawEllipsoids(scene.states[current]); render(); })]);
    panel.appendChild(bar);
    panel.appendChild(el("div", { class: "controls", style: "margin-top:6px" }, [
      checkbox("desired", COLOURS.desired, "desired"), checkbox("obtained", COLOURS.obtained, "obtained")]));
    panel.appendChild(scaleText);
    panel.appendChild(el("div", { class: "note", text: "Drag to orbit, wheel to zoom, right-drag (or shift-drag) to pan." }));
    for (const s of scene.sliders) {
      const input = el("input", { type: "range", min: "0", max: String(s.states.length - 1), value: String(s.initial), step: "1" });
      const status = el("div", { class: "state" });
      input.addEventListener("input", () => showState(s.states[Number(input.value)]));
      const sync = (stateIndex) => {
        const at = s.states.indexOf(stateIndex);
        status.textContent = at >= 0 ? (at + 1) + " / " + s.states.length : "(another slider's posture)";
        input.style.opacity = at >= 0 ? "1" : "0.5";
      };
      sliders.push({ sync: sync });
      panel.appendChild(el("div", { class: "slider" }, [el("h2", { text: s.label }), input, status]));
    }
    panel.appendChild(el("h2", { text: "Numbers" }));
    panel.appendChild(numbers);
    panel.appendChild(el("h2", { text: "Joint stiffness (log scale)" }));
    const stops = [];
    for (let i = 0; i <= 10; i++) stops.push(css(ramp(i / 10)) + " " + (10 * i) + "%");
    panel.appendChild(el("div", { id: "vsa-colourbar", style: "background:linear-gradient(to right," + stops.join(",") + ")" }));
    const mid = Math.sqrt(kLo * kHi);
    panel.appendChild(el("div", { class: "ticks" }, [num(kLo, 3), num(mid, 3), num(kHi, 3)].map((t) => el("span", { text: t }))));
    panel.appendChild(el("div", { class: "note", text: "Joint axes are arrows coloured by their stiffness (Nm/rad or N/m); grey: rigid." }));
    if (scene.notes.length) {
      panel.appendChild(el("h2", { text: "Notes" }));
      for (const n of scene.notes) panel.appendChild(el("div", { class: "note", text: n.text }));
    }
  }

  // ---------- start ----------
  document.title = "vsa view: " + scene.robot.name;
  document.getElementById("vsa-title").textContent = scene.robot.name + " (" + scene.robot.joint_names.length + " joints)";
  document.getElementById("vsa-sub").textContent = "desired stiffness in blue, obtained in orange, " + scene.frame
    + " frame; tip " + scene.robot.tip_link;
  buildPanel();
  fillScale();
  const first = scene.states[scene.initial];
  const centre = points(first).reduce((acc, p) => acc.add(p), new THREE.Vector3()).multiplyScalar(1 / points(first).length);
  controls.target.copy(centre);
  camera.position.copy(centre).add(new THREE.Vector3(1.6 * reach, -1.3 * reach, 0.9 * reach));
  controls.update();
  controls.saveState();
  resize();
  showState(scene.initial);
  requestAnimationFrame(() => {
    document.body.dataset.vsaRequests = String(performance.getEntriesByType("resource").length);
    document.body.dataset.vsaReady = "true";
  });
})();
