// fxtruth report: what both pages share. Data arrives through data/*.js scripts that push JSON
// objects onto window.FXT_DATA (file:// pages cannot fetch); every string from the run is put
// into the page with textContent, never as markup.
"use strict";
window.FXT = window.FXT || {};

// The pushed data object of a kind ("overview", "row", "truth").
FXT.data = function (kind) {
  return (window.FXT_DATA || []).find((d) => d && d.kind === kind);
};

// An element with text content (never markup) and plain attributes.
FXT.el = function (tag, attrs, text) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v !== undefined && v !== null) e.setAttribute(k, String(v));
  }
  if (text !== undefined && text !== null) e.textContent = String(text);
  return e;
};

// A number as the tables show it: 4 significant digits, integers whole, null empty.
FXT.fmt = function (v) {
  if (v === null || v === undefined) return "";
  if (typeof v === "boolean") return v ? "yes" : "no";
  if (typeof v !== "number") return String(v);
  if (!Number.isFinite(v)) return String(v);
  if (Number.isInteger(v) && Math.abs(v) < 1e7) return String(v);
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-3 || a >= 1e6)) return v.toExponential(3);
  return String(Number(v.toPrecision(4)));
};

// IEEE float16 bits to a number (NaN and infinities kept).
FXT.halfToFloat = function (h) {
  const s = h & 0x8000 ? -1 : 1;
  const e = (h >> 10) & 0x1f;
  const f = h & 0x3ff;
  if (e === 0) return s * f * Math.pow(2, -24);
  if (e === 31) return f ? NaN : s * Infinity;
  return s * (1 + f / 1024) * Math.pow(2, e - 15);
};

// A plane from report/plane_codec.h: base64 of zlib-deflated float16, inflated by the browser.
FXT.decodePlane = async function (plane) {
  if (plane.enc !== "f16-deflate-b64") throw new Error("unknown plane encoding " + plane.enc);
  const text = atob(plane.data);
  const bytes = new Uint8Array(text.length);
  for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
  const raw = await new Response(stream).arrayBuffer();
  const halves = new Uint16Array(raw);
  if (halves.length !== plane.w * plane.h) throw new Error("a plane inflates to the wrong size");
  const out = new Float32Array(halves.length);
  for (let i = 0; i < halves.length; ++i) out[i] = FXT.halfToFloat(halves[i]);
  return out;
};

// Perceptual colormaps: Matt Zucker's degree-6 polynomial fits (2019, CC0; shadertoy WlfXRN)
// to matplotlib's magma and viridis tables (van der Walt and Smith, 2015), within about 0.02
// of the tables. t in [0, 1] -> [r, g, b] in 0..255.
FXT.colormaps = {
  magma: [[-0.002136485053939582, -0.000749655052795221, -0.005386127855323933],
          [0.2516605407371642, 0.6775232436837668, 2.494026599312351],
          [8.353717279216625, -3.577719514958484, 0.3144679030132573],
          [-27.66873308576866, 14.26473078096533, -13.64921318813922],
          [52.17613981234068, -27.94360607168351, 12.94416944238394],
          [-50.76852536473588, 29.04658282127291, 4.23415299384598],
          [18.65570506591883, -11.48977351997711, -5.601961508734096]],
  viridis: [[0.2777273272234177, 0.005407344544966578, 0.3340998053353061],
            [0.1050930431085774, 1.404613529898575, 1.384590162594685],
            [-0.3308618287255563, 0.214847559468213, 0.09509516302823659],
            [-4.634230498983486, -5.799100973351585, -19.33244095627987],
            [6.228269936347081, 14.17993336680509, 56.69055260068105],
            [4.776384997670288, -13.74514537774601, -65.35303263337234],
            [-5.435455855934631, 4.645852612178535, 26.3124352495832]],
};
FXT.colormap = function (name, t) {
  const c = FXT.colormaps[name];
  t = Math.min(1, Math.max(0, t));
  const out = [0, 0, 0];
  for (let k = 0; k < 3; ++k) {
    let v = c[6][k];
    for (let d = 5; d >= 0; --d) v = c[d][k] + t * v;
    out[k] = Math.round(255 * Math.min(1, Math.max(0, v)));
  }
  return out;
};
// 256 entries, so a picture is mapped by lookup.
FXT.colormapTable = function (name) {
  const table = new Uint8Array(256 * 3);
  for (let i = 0; i < 256; ++i) table.set(FXT.colormap(name, i / 255), 3 * i);
  return table;
};

FXT.linearToSrgb = function (v) {
  if (!(v > 0)) return 0;
  if (v >= 1) return 1;
  return v <= 0.0031308 ? 12.92 * v : 1.055 * Math.pow(v, 1 / 2.4) - 0.055;
};

// Masked pixels (sky, no valid value) are hatched grey, in image space.
FXT.maskColor = function (x, y) {
  return (x + y) % 6 < 3 ? 112 : 150;
};

// A colorbar: the map from lo to hi with its labels, and what the hatching means.
FXT.colorbar = function (name, lo, hi, unit) {
  const box = FXT.el("div", {class: "colorbar"});
  const canvas = FXT.el("canvas", {width: 256, height: 12, class: "colorbar-ramp"});
  const g = canvas.getContext("2d");
  const img = g.createImageData(256, 12);
  for (let x = 0; x < 256; ++x) {
    const c = FXT.colormap(name, x / 255);
    for (let y = 0; y < 12; ++y) img.data.set([c[0], c[1], c[2], 255], 4 * (y * 256 + x));
  }
  g.putImageData(img, 0, 0);
  box.append(FXT.el("span", {class: "cb-lo"}, FXT.fmt(lo)), canvas, FXT.el("span", {class: "cb-hi"}, FXT.fmt(hi)),
             FXT.el("span", {class: "cb-unit"}, name + (unit ? ", " + unit : "")));
  return box;
};

FXT.fail = function (where, error) {
  console.error("fxtruth report: " + where + ": " + (error && error.stack ? error.stack : error));
  const main = document.querySelector("main") || document.body;
  main.prepend(FXT.el("p", {class: "error"}, "This page failed to load: " + where + ": " + error));
};

document.addEventListener("DOMContentLoaded", () => {
  const page = document.body.dataset.page;
  const start = page === "overview" ? FXT.startOverview : page === "row" ? FXT.startRow : null;
  if (!start) return FXT.fail("start", "unknown page " + page);
  Promise.resolve().then(start).then(() => {
    document.body.dataset.ready = "1";
  }, (e) => FXT.fail(page, e));
});
