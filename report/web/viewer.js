// fxtruth report, a row's page: the pictures of one scene x effect x setting (truth, shader,
// height-field reference, signed and absolute error, FLIP, a gate's baseline and difference),
// compared two at a time by a wipe or an A/B flip, every view zoomed and panned together with
// nearest-neighbour pixels, and a readout of the values under the cursor.
"use strict";

FXT.startRow = async function () {
  const data = FXT.data("row");
  const truth = FXT.data("truth");
  if (!data || !truth) throw new Error("the row's data scripts did not load");
  const row = data.row;
  document.title = "fxtruth: " + data.identity;
  document.getElementById("title").textContent = row.scene + " / " + row.effect + " / " + row.setting;
  document.getElementById("subtitle").textContent =
      (row.scene_id !== row.scene ? "scene id " + row.scene_id + ", " : "") +
      (row.effect === "ao" ? "radius " + FXT.fmt(row.radius) + ", " : "") + "truth " + truth.label +
      " (" + truth.source + "), " + row.width + "x" + row.height + " px";
  for (const [id, page] of [["prev", data.prev], ["next", data.next]]) {
    const a = document.getElementById(id);
    if (page) a.setAttribute("href", page); else a.hidden = true;
  }
  FXT.showMetrics(data.metrics, row.effect);
  FXT.showGate(data.gate);
  FXT.showColumns(row);
  const notes = document.getElementById("notes");
  for (const note of data.notes || []) notes.append(FXT.el("p", {class: "note"}, note));
  const missing = data.missing || truth.missing;
  if (missing) {
    document.getElementById("viewer-section").replaceChildren(FXT.el("h2", {}, "Images"),
                                                              FXT.el("p", {class: "note"}, "No pictures: " + missing));
    return;
  }
  const layers = await FXT.buildLayers(data, truth);
  FXT.viewer = new FXT.Viewer(layers, row.effect === "ao" ? "visibility" : "linear RGB");
};

FXT.showMetrics = function (masks, effect) {
  const table = document.getElementById("metrics-table");
  const columns = ["mask", "pixels", "rmse", "mae", "bias", "max", "p95", "psnr", "ssim", "flip", "mse_noise_aware",
                   "resolved", "gt_variance"];
  const head = FXT.el("tr");
  for (const c of columns) head.append(FXT.el("th", {}, c === "mse_noise_aware" ? "noise-aware MSE [95%]" : c));
  table.append(head);
  for (const m of masks) {
    const tr = FXT.el("tr");
    for (const c of columns) {
      let text = FXT.fmt(m[c]);
      if (c === "mse_noise_aware" && m.mse_noise_aware_lo !== null && m[c] !== null) {
        text += " [" + FXT.fmt(m.mse_noise_aware_lo) + ", " + FXT.fmt(m.mse_noise_aware_hi) + "]";
      }
      tr.append(FXT.el("td", {class: typeof m[c] === "number" ? "num" : null}, text));
    }
    table.append(tr);
  }
  table.append(FXT.el("caption", {}, "q: " + (effect === "ao" ? "visibility in [0, 1]" : "linear RGB") +
                                         "; errors are shader - truth"));
};

FXT.showGate = function (gate) {
  if (!gate) return;
  document.getElementById("gate-section").hidden = false;
  const table = document.getElementById("gate-table");
  table.append(FXT.el("caption", {class: "verdict-" + gate.status}, "gate: " + gate.status));
  const columns = ["kind", "mask", "metric", "baseline", "candidate", "delta", "noise", "warn_limit", "fail_limit", "level"];
  const head = FXT.el("tr");
  for (const c of columns) head.append(FXT.el("th", {}, c));
  table.append(head);
  for (const check of gate.checks || []) {
    const tr = FXT.el("tr", {class: "level-" + check.level});
    for (const c of columns) tr.append(FXT.el("td", {}, FXT.fmt(check[c])));
    table.append(tr);
  }
  for (const note of gate.notes || []) table.append(FXT.el("caption", {}, note));
};

FXT.showColumns = function (row) {
  const table = document.getElementById("columns-table");
  for (const [k, v] of Object.entries(row)) {
    const tr = FXT.el("tr");
    tr.append(FXT.el("th", {}, k), FXT.el("td", {}, typeof v === "number" ? String(v) : FXT.fmt(v)));
    table.append(tr);
  }
};

// A quantile of the finite values (for heatmap ranges that one hot pixel cannot flatten).
FXT.quantile = function (values, q, transform) {
  const finite = [];
  for (const v of values) {
    const x = transform ? transform(v) : v;
    if (Number.isFinite(x)) finite.push(x);
  }
  if (!finite.length) return 0;
  finite.sort((a, b) => a - b);
  return finite[Math.min(finite.length - 1, Math.floor(q * (finite.length - 1)))];
};

// Layers: {id, label, kind, planes, lo, hi, map, note}. kind: "linear" (AO visibility as grey),
// "color" (linear RGB shown sRGB-encoded after the exposure), "heat" (a colormap over [lo, hi]).
FXT.buildLayers = async function (data, truth) {
  const decode = (list) => Promise.all(list.map(FXT.decodePlane));
  const L = data.layers, T = truth.layers;
  const color = data.row.effect !== "ao";
  const kind = color ? "color" : "linear";
  const layers = [];
  const truthPlanes = await decode(T.truth);
  const w = T.truth[0].w, h = T.truth[0].h;
  layers.push({id: "truth", label: "truth", kind, planes: truthPlanes});
  layers.push({id: "shader", label: "shader", kind, planes: await decode(L.shader)});
  if (T.heightfield) layers.push({id: "heightfield", label: "height-field reference", kind, planes: await decode(T.heightfield)});
  if (L.baseline) layers.push({id: "baseline", label: "baseline (approved)", kind, planes: await decode(L.baseline)});
  if (L.error) {
    const e = await FXT.decodePlane(L.error);
    const m = Math.max(FXT.quantile(e, 0.99, Math.abs), 1e-6);
    layers.push({id: "error", label: "signed error (shader - truth)", kind: "heat", map: "viridis", planes: [e], lo: -m, hi: m,
                 note: "clipped at the 99th percentile of |error|"});
    const a = e.map(Math.abs);
    layers.push({id: "abs-error", label: "|error|", kind: "heat", map: "magma", planes: [a], lo: 0, hi: m,
                 note: "clipped at its 99th percentile; max " + FXT.fmt(FXT.quantile(a, 1))});
  }
  if (L.flip) layers.push({id: "flip", label: "FLIP", kind: "heat", map: "magma", planes: [await FXT.decodePlane(L.flip)], lo: 0, hi: 1});
  if (L.baseline_diff) {
    const d = await FXT.decodePlane(L.baseline_diff);
    const top = FXT.quantile(d, 1, Math.abs);
    const m = Math.max(top, 1e-6);
    layers.push({id: "baseline-diff", label: "shader - baseline", kind: "heat", map: "viridis", planes: [d], lo: -m, hi: m,
                 note: top === 0 ? "identical: no pixel differs" : "range: the largest difference"});
  }
  if (T.stderr) {
    const s = await FXT.decodePlane(T.stderr);
    layers.push({id: "stderr", label: "truth stderr", kind: "heat", map: "magma", planes: [s], lo: 0,
                 hi: Math.max(FXT.quantile(s, 0.99), 1e-6), note: "clipped at its 99th percentile"});
  }
  for (const layer of layers) {
    layer.width = w;
    layer.height = h;
  }
  return {layers, width: w, height: h, stderr: layers.find((l) => l.id === "stderr"), truth: layers[0]};
};

FXT.Viewer = class {
  constructor(set, unit) {
    this.layers = set.layers;
    this.width = set.width;
    this.height = set.height;
    this.unit = unit;
    this.color = this.layers[0].kind === "color";
    this.exposure = 0;
    this.zoom = 1;
    this.panX = 0;  // image coordinates at the view's top-left corner
    this.panY = 0;
    this.mode = "wipe";
    this.showB = false;  // flip mode: which of A and B is shown
    this.wipe = 0.5;
    // Fitted to about 960x540 CSS pixels, whatever the image size (a 32x18 gate run included).
    this.fit = Math.max(1, Math.min(960 / this.width, 540 / this.height));
    this.pixels = {};  // layer id -> canvas at image resolution
    this.canvas = document.getElementById("compare-canvas");
    this.canvas.width = Math.round(this.width * this.fit);
    this.canvas.height = Math.round(this.height * this.fit);
    this.a = "truth";
    this.b = "shader";
    this.setupControls();
    this.setupPanels();
    this.renderLayers();
    this.draw();
  }

  layer(id) { return this.layers.find((l) => l.id === id); }

  // The layer's pixels at image resolution, as RGBA.
  renderLayer(layer) {
    const w = this.width, h = this.height;
    const canvas = this.pixels[layer.id] || FXT.el("canvas", {width: w, height: h});
    const g = canvas.getContext("2d");
    const img = g.createImageData(w, h);
    const out = img.data;
    const scale = Math.pow(2, this.exposure);
    const table = layer.kind === "heat" ? FXT.colormapTable(layer.map) : null;
    for (let y = 0; y < h; ++y) {
      for (let x = 0; x < w; ++x) {
        const i = y * w + x;
        let r, gg, b;
        const v0 = layer.planes[0][i];
        if (!Number.isFinite(v0)) {
          r = gg = b = FXT.maskColor(x, y);
        } else if (layer.kind === "heat") {
          const t = (v0 - layer.lo) / (layer.hi - layer.lo);
          const k = 3 * Math.round(255 * Math.min(1, Math.max(0, t)));
          r = table[k]; gg = table[k + 1]; b = table[k + 2];
        } else if (layer.kind === "color") {
          r = Math.round(255 * FXT.linearToSrgb(v0 * scale));
          gg = Math.round(255 * FXT.linearToSrgb(layer.planes[1][i] * scale));
          b = Math.round(255 * FXT.linearToSrgb(layer.planes[2][i] * scale));
        } else {
          r = gg = b = Math.round(255 * Math.min(1, Math.max(0, v0)));  // visibility, linear
        }
        out[4 * i] = r; out[4 * i + 1] = gg; out[4 * i + 2] = b; out[4 * i + 3] = 255;
      }
    }
    g.putImageData(img, 0, 0);
    this.pixels[layer.id] = canvas;
  }

  renderLayers(onlyColor) {
    for (const layer of this.layers) {
      if (!onlyColor || layer.kind === "color") this.renderLayer(layer);
    }
  }

  setupControls() {
    const selects = [document.getElementById("layer-a"), document.getElementById("layer-b")];
    selects.forEach((select, k) => {
      for (const layer of this.layers) select.append(FXT.el("option", {value: layer.id}, layer.label));
      select.value = k === 0 ? this.a : this.b;
      select.addEventListener("change", () => {
        if (k === 0) this.a = select.value; else this.b = select.value;
        this.draw();
      });
    });
    document.getElementById("mode-wipe").addEventListener("change", () => this.setMode("wipe"));
    document.getElementById("mode-flip").addEventListener("change", () => this.setMode("flip"));
    const wipe = document.getElementById("wipe");
    wipe.style.width = this.canvas.width + "px";
    wipe.addEventListener("input", () => {
      this.wipe = Number(wipe.value) / 1000;
      this.draw();
    });
    const exposure = document.getElementById("exposure");
    if (!this.color) {
      document.getElementById("exposure-label").hidden = true;
    }
    exposure.addEventListener("input", () => {
      this.exposure = Number(exposure.value);
      document.getElementById("exposure-value").textContent = (this.exposure > 0 ? "+" : "") + this.exposure + " EV";
      this.renderLayers(true);
      this.draw();
    });
    document.getElementById("zoom-reset").addEventListener("click", () => this.setZoom(1, 0, 0));
    document.addEventListener("keydown", (e) => {
      if (e.target && (e.target.tagName === "INPUT" && e.target.type !== "range" && e.target.type !== "radio" ||
                       e.target.tagName === "SELECT")) return;
      if (e.key === " ") { this.setMode("flip"); this.showB = !this.showB; this.draw(); e.preventDefault(); }
      else if (e.key === "1") { this.setMode("flip"); this.showB = false; this.draw(); }
      else if (e.key === "2") { this.setMode("flip"); this.showB = true; this.draw(); }
      else if (e.key === "w") this.setMode("wipe");
      else if (e.key === "+" || e.key === "=") this.zoomAt(2, this.width / 2, this.height / 2, true);
      else if (e.key === "-") this.zoomAt(0.5, this.width / 2, this.height / 2, true);
      else if (e.key === "0") this.setZoom(1, 0, 0);
    });
    this.attachPointer(this.canvas, () => this.fit);
    this.legend();
  }

  setMode(mode) {
    this.mode = mode;
    document.getElementById("mode-" + mode).checked = true;
    document.getElementById("wipe").hidden = mode !== "wipe";
    this.draw();
  }

  setupPanels() {
    const box = document.getElementById("panels");
    this.panels = [];
    const panelFit = Math.max(1, Math.min(480 / this.width, 270 / this.height));
    for (const layer of this.layers) {
      const figure = FXT.el("figure", {class: "panel", "data-layer": layer.id});
      const canvas = FXT.el("canvas", {width: Math.round(this.width * panelFit), height: Math.round(this.height * panelFit)});
      figure.append(FXT.el("figcaption", {}, layer.label), canvas);
      if (layer.kind === "heat") {
        figure.append(FXT.colorbar(layer.map, layer.lo, layer.hi, this.unit));
        if (layer.note) figure.append(FXT.el("p", {class: "hint"}, layer.note));
      }
      box.append(figure);
      this.panels.push({layer, canvas, fit: panelFit});
      this.attachPointer(canvas, () => panelFit);
      canvas.addEventListener("dblclick", () => { this.b = layer.id; document.getElementById("layer-b").value = layer.id; this.draw(); });
    }
  }

  legend() {
    const box = document.getElementById("legend");
    box.replaceChildren();
    box.append(FXT.el("span", {class: "hatch-swatch"}),
               FXT.el("span", {}, " hatched grey: masked (sky or no valid value: left out of every metric). " +
                                  (this.color ? "Colour: linear RGB, shown sRGB-encoded after the exposure." :
                                                "Visibility: shown linear, 0 black, 1 white.")));
  }

  // Drag pans, the wheel zooms about the cursor, moving reads out; every view shares it.
  attachPointer(canvas, fit) {
    let drag = null;
    const toImage = (e) => {
      const rect = canvas.getBoundingClientRect();
      const s = fit() * this.zoom * (canvas.width / rect.width);
      return [this.panX + (e.clientX - rect.left) * (canvas.width / rect.width) / (fit() * this.zoom),
              this.panY + (e.clientY - rect.top) * (canvas.height / rect.height) / (fit() * this.zoom), s];
    };
    canvas.addEventListener("mousedown", (e) => { drag = {x: e.clientX, y: e.clientY, panX: this.panX, panY: this.panY}; e.preventDefault(); });
    window.addEventListener("mouseup", () => { drag = null; });
    canvas.addEventListener("mousemove", (e) => {
      if (drag) {
        const rect = canvas.getBoundingClientRect();
        const k = (canvas.width / rect.width) / (fit() * this.zoom);
        this.panX = drag.panX - (e.clientX - drag.x) * k;
        this.panY = drag.panY - (e.clientY - drag.y) * k;
        this.clampPan();
        this.draw();
      }
      const [x, y] = toImage(e);
      this.readout(Math.floor(x), Math.floor(y));
    });
    canvas.addEventListener("wheel", (e) => {
      const [x, y] = toImage(e);
      this.zoomAt(e.deltaY < 0 ? 2 : 0.5, x, y, false);
      e.preventDefault();
    }, {passive: false});
  }

  // Zoom by `factor` keeping image point (x, y) where it is (or centred, for the keys).
  zoomAt(factor, x, y, centre) {
    const zoom = Math.min(64, Math.max(1, this.zoom * factor));
    const viewW = this.width / this.zoom, viewH = this.height / this.zoom;
    const fx = centre ? 0.5 : (x - this.panX) / viewW, fy = centre ? 0.5 : (y - this.panY) / viewH;
    const cx = centre ? this.panX + viewW / 2 : x, cy = centre ? this.panY + viewH / 2 : y;
    this.setZoom(zoom, cx - fx * this.width / zoom, cy - fy * this.height / zoom);
  }

  setZoom(zoom, panX, panY) {
    this.zoom = zoom;
    this.panX = panX;
    this.panY = panY;
    this.clampPan();
    document.getElementById("zoom-value").textContent = this.zoom + "x";
    this.draw();
  }

  clampPan() {
    this.panX = Math.min(Math.max(0, this.panX), this.width - this.width / this.zoom);
    this.panY = Math.min(Math.max(0, this.panY), this.height - this.height / this.zoom);
  }

  paint(canvas, fit, id, clipFrom) {
    const g = canvas.getContext("2d");
    g.imageSmoothingEnabled = false;
    const s = fit * this.zoom;
    g.save();
    if (clipFrom !== undefined) {
      g.beginPath();
      g.rect(clipFrom, 0, canvas.width - clipFrom, canvas.height);
      g.clip();
    }
    g.setTransform(s, 0, 0, s, -this.panX * s, -this.panY * s);
    g.drawImage(this.pixels[id], 0, 0);
    g.restore();
  }

  draw() {
    const c = this.canvas;
    const g = c.getContext("2d");
    g.fillStyle = "#222";
    g.fillRect(0, 0, c.width, c.height);
    if (this.mode === "flip") {
      this.paint(c, this.fit, this.showB ? this.b : this.a);
      c.dataset.shown = this.showB ? this.b : this.a;
    } else {
      const split = Math.round(this.wipe * c.width);
      this.paint(c, this.fit, this.a);
      this.paint(c, this.fit, this.b, split);
      g.fillStyle = "#ff0";
      g.fillRect(split, 0, 1, c.height);
      c.dataset.shown = this.a + "|" + this.b;
    }
    for (const p of this.panels) this.paint(p.canvas, p.fit, p.layer.id);
  }

  // The values of every layer at image pixel (x, y).
  readout(x, y) {
    const table = document.getElementById("readout-table");
    if (x < 0 || y < 0 || x >= this.width || y >= this.height) return;
    const i = y * this.width + x;
    table.replaceChildren();
    table.dataset.x = x;
    table.dataset.y = y;
    const row = (k, v, id) => {
      const tr = FXT.el("tr", {"data-layer": id});
      tr.append(FXT.el("th", {}, k), FXT.el("td", {class: "num"}, v));
      table.append(tr);
    };
    row("pixel", "x " + x + ", y " + y, "pixel");
    const stderr = this.layer("stderr");
    for (const layer of this.layers) {
      if (layer.id === "stderr") continue;
      const values = layer.planes.map((p) => p[i]);
      let text = values.every((v) => !Number.isFinite(v)) ? "masked" : values.map(FXT.fmt).join(", ");
      if (layer.id === "truth" && stderr && Number.isFinite(stderr.planes[0][i])) {
        text += " \u00b1 " + FXT.fmt(stderr.planes[0][i]) + " (stderr)";
      }
      row(layer.label, text, layer.id);
    }
  }
};
