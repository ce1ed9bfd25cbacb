// tppsExr.decode(ArrayBuffer) -> {width, height, channels: {name: Float32Array}}: a reader
// of what the viewer asks tpps for, a single-part scanline OpenEXR file written with
// "image.exr_compression": "none" (api.md, Outputs). Channels of type HALF, FLOAT and UINT
// are read into Float32Arrays, row 0 at the top. Anything else (compressed, tiled, deep,
// multi-part, subsampled) is refused with an Error saying what it found.
"use strict";
(function () {
  const TYPE_BYTES = [4, 2, 4];  // UINT, HALF, FLOAT
  const COMPRESSION = ["none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab"];

  function halfToFloat(h) {
    const s = h & 0x8000 ? -1 : 1, e = (h >> 10) & 0x1f, m = h & 0x3ff;
    if (e === 0) return s * m * 2 ** -24;
    if (e === 31) return m ? NaN : s * Infinity;
    return s * (1 + m / 1024) * 2 ** (e - 15);
  }

  function decode(buffer) {
    const view = new DataView(buffer);
    const bytes = new Uint8Array(buffer);
    let at = 0;
    const need = (n) => { if (at + n > bytes.length) throw new Error(`EXR: truncated at byte ${at}`); };
    const cstring = () => {
      const start = at;
      while (at < bytes.length && bytes[at] !== 0) at++;
      need(1);
      const s = new TextDecoder().decode(bytes.subarray(start, at));
      at++;
      return s;
    };
    need(8);
    if (view.getUint32(0, true) !== 20000630) throw new Error("EXR: not an OpenEXR file (bad magic number)");
    const version = view.getUint32(4, true);
    if ((version & 0xff) !== 2) throw new Error(`EXR: version ${version & 0xff}, expected 2`);
    if (version & 0x200) throw new Error("EXR: tiled files are not read here (scanline only)");
    if (version & 0x1800) throw new Error("EXR: deep or multi-part files are not read here");
    at = 8;
    let channels = null, compression = null, dataWindow = null, lineOrder = 0;
    for (;;) {
      const name = cstring();
      if (name === "") break;
      const type = cstring();
      need(4);
      const size = view.getInt32(at, true);
      at += 4;
      need(size);
      const end = at + size;
      if (name === "channels" && type === "chlist") {
        channels = [];
        for (;;) {
          const ch = cstring();
          if (ch === "") break;
          const pixelType = view.getInt32(at, true), xs = view.getInt32(at + 8, true), ys = view.getInt32(at + 12, true);
          at += 16;
          if (!(pixelType in TYPE_BYTES)) throw new Error(`EXR: channel ${ch} has unknown pixel type ${pixelType}`);
          if (xs !== 1 || ys !== 1) throw new Error(`EXR: channel ${ch} is subsampled (${xs}×${ys})`);
          channels.push({ name: ch, pixelType });
        }
      } else if (name === "compression") {
        compression = bytes[at];
      } else if (name === "dataWindow") {
        dataWindow = [0, 4, 8, 12].map((k) => view.getInt32(at + k, true));
      } else if (name === "lineOrder") {
        lineOrder = bytes[at];
      }
      at = end;
    }
    if (!channels || compression === null || !dataWindow) throw new Error("EXR: header lacks channels, compression or dataWindow");
    if (compression !== 0)
      throw new Error(`EXR: compression "${COMPRESSION[compression] || compression}"; ask for "image.exr_compression": "none"`);
    const [x0, y0, x1, y1] = dataWindow;
    const width = x1 - x0 + 1, height = y1 - y0 + 1;
    if (width <= 0 || height <= 0) throw new Error(`EXR: empty data window ${dataWindow}`);
    const out = {};
    for (const c of channels) out[c.name] = new Float32Array(width * height);
    // The offset table: one block a scanline when uncompressed, each block at its file offset.
    const table = at;
    need(8 * height);
    for (let b = 0; b < height; b++) {
      let p = Number(view.getBigUint64(table + 8 * b, true));
      if (p + 8 > bytes.length) throw new Error(`EXR: scanline block ${b} lies outside the file`);
      const y = view.getInt32(p, true) - y0, size = view.getInt32(p + 4, true);
      p += 8;
      if (y < 0 || y >= height || p + size > bytes.length) throw new Error(`EXR: bad scanline block ${b} (y ${y + y0})`);
      const row = y * width;
      for (const c of channels) {
        const dst = out[c.name];
        if (c.pixelType === 2) for (let x = 0; x < width; x++, p += 4) dst[row + x] = view.getFloat32(p, true);
        else if (c.pixelType === 1) for (let x = 0; x < width; x++, p += 2) dst[row + x] = halfToFloat(view.getUint16(p, true));
        else for (let x = 0; x < width; x++, p += 4) dst[row + x] = view.getUint32(p, true);
      }
    }
    return { width, height, channels: out, lineOrder };
  }

  window.tppsExr = { decode, halfToFloat };
})();
