// Flight playback for `boomerang fly/compare --view`. DATA is inlined by the program:
// world coordinates in metres, z up; body quaternions [w, x, y, z] rotate body axes to
// the world; a smoothed model's quaternion is its (ξ, η, ζ) frame (a disk, no spin phase).
"use strict";
(function () {
  const errors = document.getElementById("errors");
  function report(msg) {
    errors.textContent += msg + "\n";
    errors.hidden = false;
  }
  window.addEventListener("error", (e) => report("script error: " + e.message));
  window.addEventListener("unhandledrejection", (e) => report("script error: " + e.reason));

  const D = DATA;
  const models = D.models;
  const tEnd = Math.max(...models.map((m) => m.t[m.t.length - 1]));
  const readout = document.getElementById("readout");
  const slider = document.getElementById("time");
  const playButton = document.getElementById("play");
  const rateSelect = document.getElementById("rate");
  const follow = document.getElementById("follow");
  slider.max = tEnd;
  slider.step = Math.min(0.001, tEnd / 1000);

  // Scene, z up.
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const view = document.getElementById("view");
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f6f8);
  const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 2000);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8899aa, 0.9));
  const sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(10, -20, 30);
  scene.add(sun);

  // Extent of all paths, for the grid and the first camera.
  let lo = [Infinity, Infinity, 0], hi = [-Infinity, -Infinity, 0];
  for (const m of models) {
    for (let i = 0; i < m.p.length; i += 3) {
      for (let k = 0; k < 3; k++) {
        lo[k] = Math.min(lo[k], m.p[i + k]);
        hi[k] = Math.max(hi[k], m.p[i + k]);
      }
    }
  }
  const centre = new THREE.Vector3((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0);
  const half = Math.ceil(Math.max(hi[0] - lo[0], hi[1] - lo[1], 10) / 2 / 5) * 5 + 5;

  // Ground: 1-m grid, 5-m lines darker, labelled every 5 m along x and y.
  function grid(step, colour) {
    const g = new THREE.GridHelper(2 * half, (2 * half) / step, colour, colour);
    g.rotation.x = Math.PI / 2;
    g.position.set(Math.round(centre.x / 5) * 5, Math.round(centre.y / 5) * 5, 0);
    return g;
  }
  scene.add(grid(1, 0xd0d5da));
  const g5 = grid(5, 0x9aa3ab);
  g5.position.z = 0.002;
  scene.add(g5);
  function label(text, colour, size) {
    const c = document.createElement("canvas");
    const ctx = c.getContext("2d");
    ctx.font = "bold 40px sans-serif";
    c.width = Math.ceil(ctx.measureText(text).width) + 16;
    c.height = 56;
    ctx.font = "bold 40px sans-serif";
    ctx.fillStyle = colour;
    ctx.textAlign = "center";
    ctx.textBaseline = "middle";
    ctx.fillText(text, c.width / 2, 28);
    const s = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(c) }));
    s.scale.set((size * c.width) / c.height, size, 1);
    return s;
  }
  const gx = g5.position.x, gy = g5.position.y;
  for (let v = -half; v <= half; v += 5) {
    const sx = label("x " + (gx + v) + " m", "#556", 0.8);
    sx.position.set(gx + v, gy - half - 1.2, 0);
    scene.add(sx);
    const sy = label("y " + (gy + v) + " m", "#556", 0.8);
    sy.position.set(gx - half - 2.5, gy + v, 0);
    scene.add(sy);
  }

  // The thrower at the launch point: a figure 1.8 m tall.
  const standMat = new THREE.MeshLambertMaterial({ color: 0x44505c });
  const thrower = new THREE.Group();
  const trunk = new THREE.Mesh(new THREE.CylinderGeometry(0.17, 0.2, 1.5, 16), standMat);
  trunk.rotation.x = Math.PI / 2;
  trunk.position.z = 0.75;
  const head = new THREE.Mesh(new THREE.SphereGeometry(0.14, 16, 12), standMat);
  head.position.z = 1.66;
  thrower.add(trunk, head);
  thrower.position.set(D.thrower_m[0], D.thrower_m[1], 0);
  scene.add(thrower);
  const throwerLabel = label("thrower", "#334", 0.5);
  throwerLabel.position.set(D.thrower_m[0], D.thrower_m[1], 2.1);
  scene.add(throwerLabel);

  // The boomerang mesh (body coordinates) with its arms coloured.
  const geom = new THREE.BufferGeometry();
  geom.setAttribute("position", new THREE.Float32BufferAttribute(D.mesh.positions, 3));
  geom.setAttribute("color", new THREE.Float32BufferAttribute(D.mesh.colours, 3));
  geom.computeVertexNormals();

  const bodies = models.map((m) => {
    const group = new THREE.Group();
    if (m.kind === "body") {
      group.add(new THREE.Mesh(geom, new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide })));
    } else {
      const disk = new THREE.Mesh(
        new THREE.CircleGeometry(D.radius_m, 48),
        new THREE.MeshLambertMaterial({ color: m.colour, transparent: true, opacity: 0.45, side: THREE.DoubleSide })
      );
      group.add(disk);
      // ξ: the in-plane direction opposite the velocity.
      const xi = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), D.radius_m * 1.3, m.colour);
      group.add(xi);
    }
    const ring = new THREE.Mesh(
      new THREE.TorusGeometry(D.radius_m * 1.15, 0.01, 6, 48),
      new THREE.MeshBasicMaterial({ color: m.colour })
    );
    group.add(ring);
    scene.add(group);
    // Trail: the path so far.
    const tg = new THREE.BufferGeometry();
    tg.setAttribute("position", new THREE.Float32BufferAttribute(m.p, 3));
    const trail = new THREE.Line(tg, new THREE.LineBasicMaterial({ color: m.colour }));
    scene.add(trail);
    // First contact: a cross on the ground.
    if (m.touchdown) {
      const c = m.touchdown.p;
      const mat = new THREE.LineBasicMaterial({ color: m.colour });
      const s = 0.4;
      for (const [a, b] of [[[-s, -s], [s, s]], [[-s, s], [s, -s]]]) {
        const g = new THREE.BufferGeometry().setFromPoints([
          new THREE.Vector3(c[0] + a[0], c[1] + a[1], 0.01),
          new THREE.Vector3(c[0] + b[0], c[1] + b[1], 0.01),
        ]);
        scene.add(new THREE.Line(g, mat));
      }
      const tl = label(m.name + " first contact", m.colour, 0.45);
      tl.position.set(c[0], c[1], 0.6);
      scene.add(tl);
    }
    return { group, trail };
  });

  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  const extent = Math.max(hi[0] - lo[0], hi[1] - lo[1], 2 * (hi[2] - lo[2]), 5);
  function overview() {
    controls.target.set(centre.x, centre.y, 0.3 * hi[2]);
    camera.position.set(centre.x - 0.15 * extent, centre.y - 1.05 * extent, 0.6 * extent);
    controls.update();
  }
  overview();

  // State at time t by linear interpolation between rows (slerp for the attitude).
  function index(m, t) {
    let a = 0, b = m.t.length - 1;
    if (t <= m.t[0]) return [0, 0];
    if (t >= m.t[b]) return [b, 0];
    while (b - a > 1) {
      const c = (a + b) >> 1;
      if (m.t[c] <= t) a = c; else b = c;
    }
    return [a, (t - m.t[a]) / (m.t[a + 1] - m.t[a])];
  }
  const lerp = (arr, i, s) => (s === 0 ? arr[i] : arr[i] + s * (arr[i + 1] - arr[i]));
  const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
  function state(m, t) {
    const [i, s] = index(m, t);
    const j = Math.min(i + 1, m.t.length - 1);
    const p = [0, 1, 2].map((k) => m.p[3 * i + k] + s * (m.p[3 * j + k] - m.p[3 * i + k]));
    qa.set(m.q[4 * i + 1], m.q[4 * i + 2], m.q[4 * i + 3], m.q[4 * i]);
    qb.set(m.q[4 * j + 1], m.q[4 * j + 2], m.q[4 * j + 3], m.q[4 * j]);
    const q = new THREE.Quaternion().slerpQuaternions(qa, qb, s);
    return {
      p, q, i, ended: t > m.t[m.t.length - 1],
      speed: lerp(m.speed, i, s), spin: lerp(m.spin, i, s), theta: lerp(m.theta, i, s),
      nut: m.nut ? lerp(m.nut, i, s) : null,
    };
  }

  let t = 0, playing = true, last = null;
  const frag = /(?:^#|&)t=([0-9.eE+-]+)/.exec(window.location.hash);
  if (frag) {
    t = Math.min(Math.max(parseFloat(frag[1]) || 0, 0), tEnd);
    playing = false;
  }
  const f = (x, n) => x.toFixed(n);
  function show() {
    const lines = [];
    models.forEach((m, k) => {
      const st = state(m, t);
      bodies[k].group.position.set(st.p[0], st.p[1], st.p[2]);
      bodies[k].group.quaternion.copy(st.q);
      bodies[k].trail.geometry.setDrawRange(0, st.i + 1);
      const who = models.length > 1 ? m.name + ": " : "";
      lines.push(
        who + "x = " + f(st.p[0], 3) + " m, y = " + f(st.p[1], 3) + " m, z = " + f(st.p[2], 3) + " m, " +
        "speed = " + f(st.speed, 2) + " m/s, spin = " + f(st.spin, 2) + " rev/s, θ = " + f(st.theta, 1) + "°" +
        (st.nut === null ? "" : ", nutation = " + f(st.nut, 2) + "°") + (st.ended ? " (landed)" : "")
      );
    });
    readout.textContent = "t = " + f(t, 3) + " s\n" + lines.join("\n");
    slider.value = t;
    if (follow.checked) {
      const st = state(models[lead], t);
      const p = new THREE.Vector3(st.p[0], st.p[1], st.p[2]);
      const offset = camera.position.clone().sub(controls.target);
      controls.target.copy(p);
      camera.position.copy(p).add(offset);
    }
  }
  playButton.textContent = playing ? "pause" : "play";
  playButton.addEventListener("click", () => {
    playing = !playing;
    if (playing && t >= tEnd) t = 0;
    playButton.textContent = playing ? "pause" : "play";
  });
  slider.addEventListener("input", () => {
    t = parseFloat(slider.value);
    playing = false;
    playButton.textContent = "play";
  });
  // The camera follows the first full body (a smoothed disk if there is none).
  const lead = Math.max(0, models.findIndex((m) => m.kind === "body"));
  function followNow() {
    const st = state(models[lead], t);
    controls.target.set(st.p[0], st.p[1], st.p[2]);
    // Look onto the disk: along its axis (the body 3-axis), a little from above.
    const axis = new THREE.Vector3(0, 0, 1).applyQuaternion(st.q);
    if (axis.z < 0) axis.negate();
    const eye = axis.multiplyScalar(1.8).add(new THREE.Vector3(0, 0, 0.6));
    camera.position.set(st.p[0] + eye.x, st.p[1] + eye.y, st.p[2] + eye.z);
    controls.update();
  }
  follow.addEventListener("change", () => (follow.checked ? followNow() : overview()));
  document.getElementById("overview").addEventListener("click", () => {
    follow.checked = false;
    overview();
  });
  // Open close to the boomerang: the wobble is what one comes to see.
  follow.checked = true;
  followNow();

  function resize() {
    const w = view.clientWidth, h = view.clientHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
  }
  window.addEventListener("resize", resize);
  resize();

  let frames = 0;
  function frame(now) {
    if (playing && last !== null) {
      t = Math.min(t + ((now - last) / 1000) * parseFloat(rateSelect.value), tEnd);
      if (t >= tEnd) {
        playing = false;
        playButton.textContent = "play";
      }
    }
    last = now;
    show();
    controls.update();
    renderer.render(scene, camera);
    frames += 1;
    if (frames === 2) {
      // For tests and for the curious: how much of the canvas is drawn on.
      const gl = renderer.getContext();
      const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
      const px = new Uint8Array(w * h * 4);
      gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
      let drawn = 0;
      for (let i = 0; i < px.length; i += 4) {
        if (Math.abs(px[i] - 244) + Math.abs(px[i + 1] - 246) + Math.abs(px[i + 2] - 248) > 24) drawn++;
      }
      document.body.dataset.drawnPixels = String(drawn);
      document.body.dataset.ready = "1";
    }
    requestAnimationFrame(frame);
  }
  show();
  requestAnimationFrame(frame);
})();
