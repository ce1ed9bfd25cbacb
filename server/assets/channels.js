// tppsChannels: false-colour pictures of a render's data channels (api.md, Outputs) and the
// accuracy heat map of one method's depth against `exact`'s, painted into canvases. Pure
// drawing: viewer.js fetches the EXR files (exr.js decodes them) and calls these.
"use strict";
(function () {
  const BACKGROUND = [13, 14, 16];
  const MISMATCH = [255, 0, 255];  // one of the two hits, the other misses
  // Entry faces 0..5 (u=0, u=1, v=0, v=1, w=0, w=1): opposite faces in related hues.
  const FACE_NAMES = ["u=0", "u=1", "v=0", "v=1", "w=0", "w=1"];
  const FACE_COLORS = [[230, 75, 60], [245, 165, 70], [70, 190, 90], [60, 200, 200], [70, 110, 235], [175, 95, 225]];
  // The heat map's scale: log10 of the relative error |ΔZ|/Z from HEAT_LO (and below, 0
  // included: float32 rounding stays dark) to HEAT_HI (and above).
  const HEAT_LO = -6, HEAT_HI = 0;
  // "Agrees with exact": |ΔZ|/Z at most this (~100 float32 ulps).
  const AGREE = 1e-5;

  // Polynomial fits of matplotlib's viridis and inferno (t in [0, 1]).
  function poly(c, t) {
    const out = [0, 0, 0];
    for (let k = 0; k < 3; k++) {
      let v = c[6][k];
      for (let i = 5; i >= 0; i--) v = v * t + c[i][k];
      out[k] = Math.round(255 * Math.min(1, Math.max(0, v)));
    }
    return out;
  }
  const VIRIDIS = [[0.2777273272234177, 0.005407344544966578, 0.3340998053353061],
    [0.1050930431085774, 1.404613529898575, 1.384590162594685],
    [-0.3308618287255563, 0.214847559468213, 0.09509516302823659],
    [-4.634230498983486, -5.799100973351585, -19.33244095627987],
    [6.228269936347081, 14.17993336680509, 56.69055260068105],
    [4.776384997670288, -13.74514537774601, -65.35303263337234],
    [-5.435455855934631, 4.645852612178535, 26.3124352495832]];
  const INFERNO = [[0.0002189403691192265, 0.001651004631001012, -0.01948089843709184],
    [0.1065134194856116, 0.5639564367884091, 3.932712388889277],
    [11.60249308247187, -3.972853965665698, -15.9423941062914],
    [-41.70399613139459, 17.43639888205313, 44.35414519872813],
    [77.162935699427, -33.40235894210092, -81.80730925738993],
    [-71.31942824499214, 32.62606426397723, 73.20951985803202],
    [25.13112622477341, -12.24266895238567, -23.07032500287172]];
  const viridis = (t) => poly(VIRIDIS, t);
  const inferno = (t) => poly(INFERNO, t);

  // Fills `canvas` (width × height) from colourOf(i) -> [r, g, b] or null (background).
  function fill(canvas, width, height, colourOf) {
    canvas.width = width;
    canvas.height = height;
    const ctx = canvas.getContext("2d");
    const img = ctx.createImageData(width, height);
    const d = img.data;
    for (let i = 0, p = 0; i < width * height; i++, p += 4) {
      const c = colourOf(i) || BACKGROUND;
      d[p] = c[0]; d[p + 1] = c[1]; d[p + 2] = c[2]; d[p + 3] = 255;
    }
    ctx.putImageData(img, 0, 0);
  }

  function range(values, keep) {
    let lo = Infinity, hi = -Infinity;
    for (let i = 0; i < values.length; i++) {
      if (!keep(i)) continue;
      const v = values[i];
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
    return [lo, hi];
  }

  // One data view: kind is "depth", "normal", "face", "iterations" or "uvw". Returns what its
  // caption says ({min, max} for depth and iterations, {faces: [names]} for face).
  function paint(kind, exr, canvas) {
    const { width, height, channels: ch } = exr;
    const need = { depth: ["Z"], normal: ["N.X", "N.Y", "N.Z"], face: ["face"], iterations: ["iterations"],
                   uvw: ["u", "v", "w"] }[kind];
    for (const n of need) if (!ch[n]) throw new Error(`the EXR has no ${n} channel`);
    const face = ch.face;
    const hit = (i) => face ? face[i] >= 0 : Number.isFinite(ch.Z[i]);
    if (kind === "depth") {
      const [lo, hi] = range(ch.Z, (i) => Number.isFinite(ch.Z[i]));
      const span = hi > lo ? hi - lo : 1;
      fill(canvas, width, height, (i) => Number.isFinite(ch.Z[i]) ? viridis(1 - (ch.Z[i] - lo) / span) : null);
      return { min: lo, max: hi };
    }
    if (kind === "iterations") {  // every pixel iterates, hit or miss
      const [lo, hi] = range(ch.iterations, () => true);
      fill(canvas, width, height, (i) => viridis(hi > 0 ? ch.iterations[i] / hi : 0));
      return { min: lo, max: hi };
    }
    if (kind === "face") {
      const seen = new Set();
      fill(canvas, width, height, (i) => {
        const f = face[i];
        if (!(f >= 0 && f < 6)) return null;
        seen.add(f);
        return FACE_COLORS[f];
      });
      return { faces: [...seen].sort().map((f) => FACE_NAMES[f]) };
    }
    const [a, b, c] = need.map((n) => ch[n]);
    const scale = kind === "normal" ? (x) => 127.5 * (x + 1) : (x) => 255 * x;
    fill(canvas, width, height, (i) => hit(i) ? [scale(a[i]), scale(b[i]), scale(c[i])] : null);
    return {};
  }

  // The heat map of |Z_method − Z_exact| / Z_exact (log scale); magenta where one hits and
  // the other misses. Returns counts: pixels both hit, how many of those agree (AGREE),
  // mismatched hit/miss, the largest and the 99th-percentile relative error.
  function heat(zMethod, zExact, width, height, canvas) {
    const errors = [];
    let both = 0, agree = 0, mismatch = 0;
    fill(canvas, width, height, (i) => {
      const hm = Number.isFinite(zMethod[i]), he = Number.isFinite(zExact[i]);
      if (hm !== he) { mismatch++; return MISMATCH; }
      if (!hm) return null;
      const e = Math.abs(zMethod[i] - zExact[i]) / Math.max(1e-30, Math.abs(zExact[i]));
      both++;
      errors.push(e);
      if (e <= AGREE) agree++;
      const t = e > 0 ? (Math.log10(e) - HEAT_LO) / (HEAT_HI - HEAT_LO) : 0;
      return inferno(0.12 + 0.88 * Math.min(1, Math.max(0, t)));  // 0.12: "zero" stays visible on black
    });
    errors.sort((x, y) => x - y);
    return { both, agree, mismatch, pixels: width * height, max: errors.length ? errors[errors.length - 1] : 0,
             p99: errors.length ? errors[Math.floor(0.99 * (errors.length - 1))] : 0 };
  }

  window.tppsChannels = { paint, heat, FACE_NAMES, FACE_COLORS, HEAT_LO, HEAT_HI, AGREE, viridis, inferno };
})();
