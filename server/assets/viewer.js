// tpps viewer: edit a scene, drag to orbit (θ, φ as in the paper), wheel to zoom.
// Low resolution while dragging, full resolution on release; one request in flight at a
// time (the latest view wins). API errors are shown with their JSON path.
"use strict";
(function () {
  const $ = (id) => document.getElementById(id);
  const el = {
    img: $("view"), frame: $("frame"), stats: $("stats"), error: $("error"), busy: $("busy"),
    preset: $("preset"), method: $("method"), scene: $("scene"), render: $("render"), reset: $("reset"),
    theta: $("theta"), phi: $("phi"), radius: $("radius"), health: $("health"),
  };
  // The paper's control points; every preset is parametrized over A, B, C, D.
  const PAPER_POINTS = { A: [0, 0, 0], B: [3, 5, 0], C: [8, 3, 0], D: [4, 2, 7] };
  const DEFAULT_VIEW = { theta: 2.0, phi: 1.2, radius: 13 };
  const LOW_RES_DIVISOR = 4;

  // Observable state (the page test reads it through window.tppsViewer).
  const state = { renders: 0, errors: 0, lastError: null, lastStatus: 0, history: [], view: { ...DEFAULT_VIEW } };
  window.tppsViewer = state;

  let inFlight = false, pending = null, dragging = null, objectUrl = null;

  function presetScene(name) {
    return {
      solids: [{ preset: name, points: PAPER_POINTS, color: [0.9, 0.55, 0.25] }],
      camera: { orbit: { ...state.view } },
      image: { width: 640, height: 480, format: "png", background: [0.08, 0.09, 0.11, 1] },
      method: el.method.value || "auto",
    };
  }

  function showView() {
    el.theta.textContent = state.view.theta.toFixed(3);
    el.phi.textContent = state.view.phi.toFixed(3);
    el.radius.textContent = state.view.radius.toFixed(2);
  }

  // 2·max |coordinate| around the centroid: the server's default radius.
  function defaultRadius(scene) {
    const pts = [];
    for (const s of scene.solids || []) for (const p of Object.values(s.points || {})) if (Array.isArray(p)) pts.push(p);
    if (!pts.length) return DEFAULT_VIEW.radius;
    let m = 0;
    for (const p of pts) for (const c of p) m = Math.max(m, Math.abs(c));
    return 2 * m || DEFAULT_VIEW.radius;
  }

  // Reads the orbit from the textarea's scene so a pasted camera is where dragging starts.
  function adoptView(scene) {
    const orbit = scene && scene.camera && scene.camera.orbit;
    if (orbit) {
      state.view = { theta: Number(orbit.theta ?? DEFAULT_VIEW.theta), phi: Number(orbit.phi ?? DEFAULT_VIEW.phi),
                     radius: Number(orbit.radius ?? defaultRadius(scene)) };
    } else if (scene && scene.solids) {
      state.view = { theta: DEFAULT_VIEW.theta, phi: DEFAULT_VIEW.phi, radius: defaultRadius(scene) };
    }
    showView();
  }

  function parseScene() {
    try { return JSON.parse(el.scene.value); } catch (e) { return null; }
  }

  // The request body: the scene with the current view and size, or the raw text when it
  // is not JSON (so the server's error, with its byte offset, is what the user sees).
  function requestBody(lowRes) {
    const scene = parseScene();
    if (!scene || typeof scene !== "object" || Array.isArray(scene)) return { body: el.scene.value, w: 0, h: 0 };
    const camera = scene.camera && typeof scene.camera === "object" ? { ...scene.camera } : {};
    delete camera.eye; delete camera.up;
    camera.orbit = { ...state.view };
    scene.camera = camera;
    const image = scene.image && typeof scene.image === "object" ? { ...scene.image } : {};
    const w = Number(image.width) || 640, h = Number(image.height) || 480;
    image.format = "png";
    if (lowRes) {
      image.width = Math.max(16, Math.round(w / LOW_RES_DIVISOR));
      image.height = Math.max(16, Math.round(h / LOW_RES_DIVISOR));
    }
    scene.image = image;
    if (el.method.value) scene.method = el.method.value;
    return { body: JSON.stringify(scene), w: image.width || w, h: image.height || h };
  }

  function showError(err) {
    state.errors += 1;
    state.lastError = err;
    const where = err.path ? " at " + err.path : "";
    el.error.textContent = (err.code || "error") + where + ": " + (err.message || "");
    el.error.hidden = false;
  }

  function clearError() {
    el.error.hidden = true;
    el.error.textContent = "";
    state.lastError = null;
  }

  function request(lowRes) {
    pending = { lowRes };
    if (!inFlight) pump();
  }

  async function pump() {
    if (!pending) return;
    const { lowRes } = pending;
    pending = null;
    inFlight = true;
    el.busy.hidden = false;
    const { body, w, h } = requestBody(lowRes);
    const started = performance.now();
    try {
      const res = await fetch("v1/render", { method: "POST", headers: { "Content-Type": "application/json" }, body });
      state.lastStatus = res.status;
      if (!res.ok) {
        let err = { code: "http_" + res.status, message: res.statusText, path: "" };
        try { err = (await res.json()).error || err; } catch (e) { /* not JSON */ }
        showError(err);
      } else {
        const blob = await res.blob();
        if (objectUrl) URL.revokeObjectURL(objectUrl);
        objectUrl = URL.createObjectURL(blob);
        await new Promise((resolve) => { el.img.onload = resolve; el.img.onerror = resolve; el.img.src = objectUrl; });
        state.renders += 1;
        state.history.push({ width: w, height: h, lowRes });
        clearError();
        const total = performance.now() - started;
        const hdr = (k) => res.headers.get(k) || "?";
        el.stats.textContent = `${w}×${h}${lowRes ? " (drag preview)" : ""} · render ${hdr("X-Render-Ms")} ms · ` +
          `compile ${hdr("X-Compile-Ms")} ms · queue ${hdr("X-Queue-Ms")} ms · round trip ${total.toFixed(1)} ms · ` +
          `program ${hdr("X-Program-Cache")} · ${hdr("X-Renderer")}`;
      }
    } catch (e) {
      showError({ code: "network_error", message: String(e), path: "" });
    } finally {
      inFlight = false;
      el.busy.hidden = true;
      if (pending) pump();
    }
  }

  // Drag: θ follows x, φ follows y (φ kept inside (0, π) so the view never flips).
  el.frame.addEventListener("pointerdown", (e) => {
    dragging = { x: e.clientX, y: e.clientY, view: { ...state.view } };
    el.frame.setPointerCapture(e.pointerId);
    el.frame.classList.add("dragging");
  });
  el.frame.addEventListener("pointermove", (e) => {
    if (!dragging) return;
    const dx = e.clientX - dragging.x, dy = e.clientY - dragging.y;
    state.view.theta = dragging.view.theta - dx * 0.01;
    state.view.phi = Math.min(Math.PI - 0.01, Math.max(0.01, dragging.view.phi - dy * 0.01));
    showView();
    request(true);
  });
  const endDrag = () => {
    if (!dragging) return;
    dragging = null;
    el.frame.classList.remove("dragging");
    writeViewToText();
    request(false);
  };
  el.frame.addEventListener("pointerup", endDrag);
  el.frame.addEventListener("pointercancel", endDrag);
  el.frame.addEventListener("wheel", (e) => {
    e.preventDefault();
    state.view.radius = Math.max(0.1, state.view.radius * Math.exp(e.deltaY * 0.001));
    showView();
    request(true);
    clearTimeout(el.frame.wheelTimer);
    el.frame.wheelTimer = setTimeout(() => { writeViewToText(); request(false); }, 250);
  }, { passive: false });

  function writeViewToText() {
    const scene = parseScene();
    if (!scene || typeof scene !== "object") return;
    scene.camera = Object.assign({}, scene.camera, { orbit: { ...state.view } });
    delete scene.camera.eye; delete scene.camera.up;
    el.scene.value = JSON.stringify(scene, null, 2);
  }

  let editTimer = null;
  el.scene.addEventListener("input", () => {
    clearTimeout(editTimer);
    editTimer = setTimeout(() => { adoptView(parseScene()); request(false); }, 300);
  });
  el.render.addEventListener("click", () => { adoptView(parseScene()); request(false); });
  el.reset.addEventListener("click", () => {
    const scene = parseScene();
    state.view = { ...DEFAULT_VIEW, radius: scene ? defaultRadius(scene) : DEFAULT_VIEW.radius };
    showView();
    writeViewToText();
    request(false);
  });
  el.preset.addEventListener("change", () => {
    state.view = { ...DEFAULT_VIEW };
    el.scene.value = JSON.stringify(presetScene(el.preset.value), null, 2);
    showView();
    request(false);
  });
  el.method.addEventListener("change", () => {
    const scene = parseScene();
    if (scene && typeof scene === "object") { scene.method = el.method.value; el.scene.value = JSON.stringify(scene, null, 2); }
    request(false);
  });

  async function init() {
    try {
      const info = await (await fetch("v1/presets")).json();
      for (const p of info.presets) el.preset.add(new Option(`${p.name}  (${Object.values(p.weights).join(", ")})`, p.name));
      for (const m of info.methods) {
        const o = new Option(m.name + (m.available ? "" : " (not built)"), m.name);
        o.disabled = !m.available;
        o.title = m.summary;
        el.method.add(o);
      }
      el.method.value = "auto";
    } catch (e) {
      showError({ code: "network_error", message: "cannot load /v1/presets: " + e, path: "" });
    }
    try {
      const res = await fetch("healthz");
      const h = await res.json();
      el.health.textContent = res.ok ? `${h.backend} · ${h.renderer} · tpps ${h.version}` : `not ready: ${h.error.message}`;
      el.health.classList.toggle("bad", !res.ok);
    } catch (e) { el.health.textContent = "unreachable"; el.health.classList.add("bad"); }
    el.scene.value = JSON.stringify(presetScene(el.preset.value || "tetrahedron"), null, 2);
    showView();
    request(false);
  }
  init();
})();
