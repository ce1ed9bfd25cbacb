// tpps viewer: edit a scene, drag to orbit (θ, φ as in the paper), wheel to zoom.
// Low resolution while dragging, full resolution on release; one request in flight at a
// time (the latest view wins). API errors are shown with their JSON path. After each
// full-resolution image, the data channels (an uncompressed EXR at half size, exr.js) are
// drawn in false colour (channels.js), and, for a chosen method, the heat map of its depth
// against `exact`'s; a newer view cancels those requests.
"use strict";
(function () {
  const $ = (id) => document.getElementById(id);
  const el = {
    img: $("view"), frame: $("frame"), stats: $("stats"), error: $("error"), busy: $("busy"),
    preset: $("preset"), method: $("method"), scene: $("scene"), render: $("render"), reset: $("reset"),
    theta: $("theta"), phi: $("phi"), radius: $("radius"), health: $("health"),
    channels: $("channels"), chStatus: $("channels-status"), heatMethod: $("heat-method"), capHeat: $("cap-heat"),
    canvas: { depth: $("ch-depth"), normal: $("ch-normal"), face: $("ch-face"), iterations: $("ch-iterations"),
              uvw: $("ch-uvw"), heat: $("ch-heat") },
    cap: { depth: $("cap-depth"), face: $("cap-face"), iterations: $("cap-iterations") },
  };
  // The paper's control points; every preset is parametrized over A, B, C, D.
  const PAPER_POINTS = { A: [0, 0, 0], B: [3, 5, 0], C: [8, 3, 0], D: [4, 2, 7] };
  const DEFAULT_VIEW = { theta: 2.0, phi: 1.2, radius: 13 };
  const LOW_RES_DIVISOR = 4;
  const DATA_DIVISOR = 2;  // the data channels at half the image's size
  const DATA_CHANNELS = ["Z", "N", "face", "iterations", "u", "v", "w"];
  const DATA_KINDS = ["depth", "normal", "face", "iterations", "uvw"];

  // Observable state (the page test reads it through window.tppsViewer).
  const state = { renders: 0, errors: 0, lastError: null, lastStatus: 0, history: [], view: { ...DEFAULT_VIEW },
                  channels: { renders: 0, lastError: null, stats: null, width: 0, height: 0 },
                  heat: { renders: 0, method: null, lastError: null, stats: null } };
  window.tppsViewer = state;

  let inFlight = false, pending = null, dragging = null, objectUrl = null;
  let dataGen = 0, dataAbort = null, lastScene = null;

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
    if (!scene || typeof scene !== "object" || Array.isArray(scene)) return { body: el.scene.value, w: 0, h: 0, scene: null };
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
    return { body: JSON.stringify(scene), w: image.width || w, h: image.height || h, scene };
  }

  function formatError(err) {
    const where = err.path ? " at " + err.path : "";
    return (err.code || "error") + where + ": " + (err.message || "");
  }

  function showError(err) {
    state.errors += 1;
    state.lastError = err;
    el.error.textContent = formatError(err);
    el.error.hidden = false;
    dataError(err);
  }

  // The API's error of a failed answer ({code, message, path}; api.md, Errors).
  async function problem(res) {
    let err = { code: "http_" + res.status, message: res.statusText, path: "" };
    try { err = (await res.json()).error || err; } catch (e) { /* not JSON */ }
    return err;
  }

  // --- data channels and the heat map -------------------------------------------------
  function setDataStatus(text, bad) {
    el.chStatus.textContent = text;
    el.chStatus.classList.toggle("bad", !!bad);
  }

  function cancelData() {
    dataGen += 1;
    if (dataAbort) dataAbort.abort();
    dataAbort = null;
  }

  // A failed image or data request: the error where the views are, the views cleared.
  function dataError(err) {
    cancelData();
    lastScene = null;
    state.channels.lastError = err;
    setDataStatus("data channels: " + formatError(err), true);
    for (const c of Object.values(el.canvas)) c.getContext("2d").clearRect(0, 0, c.width, c.height);
    el.channels.classList.remove("stale");
  }

  // The scene of a data request: EXR at DATA_DIVISOR of the size, uncompressed (exr.js
  // reads that), only `channels`, `method` when given.
  function dataScene(scene, method, channels) {
    const s = JSON.parse(JSON.stringify(scene));
    const image = { ...(s.image || {}) };
    image.width = Math.max(16, Math.round((Number(image.width) || 640) / DATA_DIVISOR));
    image.height = Math.max(16, Math.round((Number(image.height) || 480) / DATA_DIVISOR));
    image.format = "exr";
    image.exr_compression = "none";
    image.channels = channels;
    delete image.png_compression;
    s.image = image;
    if (method) s.method = method;
    return s;
  }

  async function fetchExr(scene, signal) {
    const res = await fetch("v1/render", { method: "POST", body: JSON.stringify(scene), signal,
                                           headers: { "Content-Type": "application/json", Accept: "image/x-exr" } });
    if (!res.ok) throw await problem(res);
    const data = await res.arrayBuffer();
    try { return window.tppsExr.decode(data); } catch (e) { throw { code: "exr_decode", message: e.message, path: "" }; }
  }

  async function refreshData(scene) {
    cancelData();
    lastScene = scene;
    const gen = dataGen, ctl = new AbortController();
    dataAbort = ctl;
    el.channels.classList.add("stale");
    setDataStatus("rendering the data channels…", false);
    try {
      const exr = await fetchExr(dataScene(scene, null, DATA_CHANNELS), ctl.signal);
      if (gen !== dataGen) return;
      const stats = {};
      for (const kind of DATA_KINDS) stats[kind] = window.tppsChannels.paint(kind, exr, el.canvas[kind]);
      const num = (x) => Number.isFinite(x) ? x.toPrecision(4) : "–";
      el.cap.depth.textContent = `${num(stats.depth.min)} (bright) … ${num(stats.depth.max)}`;
      el.cap.iterations.textContent = `${stats.iterations.min} … ${stats.iterations.max}`;
      el.cap.face.innerHTML = "";
      for (const f of stats.face.faces) {
        const sw = document.createElement("span");
        sw.className = "swatch";
        sw.style.background = `rgb(${window.tppsChannels.FACE_COLORS[window.tppsChannels.FACE_NAMES.indexOf(f)]})`;
        el.cap.face.append(sw, f);
      }
      Object.assign(state.channels, { renders: state.channels.renders + 1, lastError: null, stats,
                                      width: exr.width, height: exr.height });
      el.channels.classList.remove("stale");
      setDataStatus(`data channels ${exr.width}×${exr.height} · method ${scene.method || "auto"} · ` +
                    `EXR ${DATA_CHANNELS.join(" ")}`, false);
      await refreshHeat(scene, exr, gen, ctl.signal);
    } catch (err) {
      if (gen !== dataGen || err.name === "AbortError") return;
      dataError(err);
    } finally {
      if (dataAbort === ctl) dataAbort = null;
    }
  }

  // |ΔZ| of the chosen method against `exact` (CPU, double) at the data channels' size.
  async function refreshHeat(scene, exr, gen, signal) {
    const method = el.heatMethod.value;
    el.capHeat.classList.remove("bad");
    if (!method) {
      el.capHeat.textContent = "";
      return;
    }
    el.capHeat.textContent = "rendering…";
    try {
      const own = (scene.method || "auto") === method ? exr : await fetchExr(dataScene(scene, method, ["Z"]), signal);
      if (gen !== dataGen) return;
      const exact = await fetchExr(dataScene(scene, "exact", ["Z"]), signal);
      if (gen !== dataGen) return;
      const s = window.tppsChannels.heat(own.channels.Z, exact.channels.Z, exact.width, exact.height, el.canvas.heat);
      state.heat = { renders: state.heat.renders + 1, method, lastError: null, stats: s };
      const pct = (x) => (100 * x).toFixed(1) + "%";
      el.capHeat.textContent = `log10 ${window.tppsChannels.HEAT_LO} (dark) … ${window.tppsChannels.HEAT_HI}; ` +
        `${pct(s.both ? s.agree / s.both : 1)} of ${s.both} pixels agree (≤ ${window.tppsChannels.AGREE}), ` +
        `max ${s.max.toExponential(1)}, p99 ${s.p99.toExponential(1)}; magenta: hit/miss differ (${s.mismatch})`;
    } catch (err) {
      if (gen !== dataGen || err.name === "AbortError") return;
      state.heat = { ...state.heat, method, lastError: err };
      el.capHeat.textContent = formatError(err);
      el.capHeat.classList.add("bad");
      const c = el.canvas.heat;
      c.getContext("2d").clearRect(0, 0, c.width, c.height);
    }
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
    cancelData();  // a newer view: the data of the last one would be stale
    el.channels.classList.add("stale");
    const { body, w, h, scene } = requestBody(lowRes);
    const started = performance.now();
    try {
      const res = await fetch("v1/render", { method: "POST", headers: { "Content-Type": "application/json" }, body });
      state.lastStatus = res.status;
      if (!res.ok) {
        showError(await problem(res));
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
        if (!lowRes && scene && !pending) refreshData(scene);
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
  el.heatMethod.addEventListener("change", () => { if (lastScene && !inFlight) refreshData(lastScene); });

  async function init() {
    try {
      const info = await (await fetch("v1/presets")).json();
      for (const p of info.presets) el.preset.add(new Option(`${p.name}  (${Object.values(p.weights).join(", ")})`, p.name));
      for (const m of info.methods) {
        const o = new Option(m.name + (m.available ? "" : " (not built)"), m.name);
        o.disabled = !m.available;
        o.title = m.summary;
        el.method.add(o);
        if (m.available && m.name !== "exact") el.heatMethod.add(new Option(m.name, m.name, false, false));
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
