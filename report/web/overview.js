// fxtruth report, the overview page: the run, the gate's verdict, every row (sortable and
// filterable), and the plots (Vega specs from report/plot_specs.cpp, drawn by Vega).
"use strict";

FXT.startOverview = async function () {
  const data = FXT.data("overview");
  if (!data) throw new Error("data/overview.js did not load");
  const run = data.run;
  document.getElementById("subtitle").textContent =
      (run.spec_name ? "spec " + run.spec_name + ", " : "") + data.rows.length + " rows" +
      (run.finished_utc ? ", finished " + run.finished_utc : "");
  FXT.showVerdict(data.verdict);
  FXT.showRun(run);
  FXT.showRows(data.columns, data.rows);
  // When the table was there, and when the last plot was: the browser test reports both.
  document.body.dataset.tableMs = Math.round(performance.now());
  await FXT.showPlots(data.plots);
  document.body.dataset.plotsMs = Math.round(performance.now());
};

FXT.showVerdict = function (verdict) {
  if (!verdict) return;
  const box = document.getElementById("verdict");
  box.hidden = false;
  const status = String(verdict.status || "").toUpperCase();
  box.append(FXT.el("h2", {class: "verdict-" + verdict.status}, "Gate: " + status));
  box.append(FXT.el("p", {}, `${verdict.passed} passed, ${verdict.warned} warned, ${verdict.failed} failed, ` +
                               `${verdict.new} new`));
  const list = FXT.el("ul");
  for (const note of verdict.notes || []) list.append(FXT.el("li", {}, note));
  for (const row of verdict.not_in_plan || []) list.append(FXT.el("li", {}, "baseline row not in this run: " + row));
  box.append(list);
};

FXT.showRun = function (run) {
  const table = document.getElementById("run-table");
  const add = (k, v) => {
    const tr = FXT.el("tr");
    tr.append(FXT.el("th", {}, k), FXT.el("td", {}, v));
    table.append(tr);
  };
  if (run.command_line) add("command line", run.command_line.join(" "));
  if (run.spec_name) add("spec", run.spec_name);
  for (const [k, v] of Object.entries(run.versions || {})) add("version " + k, v);
  if (run.device) add("device", run.device);
  if (run.cpu) add("CPU", run.cpu + (run.threads ? ", " + run.threads + " threads" : ""));
  if (run.started_utc) add("started", run.started_utc + (run.finished_utc ? " - " + run.finished_utc : ""));
  if (run.seconds) {
    add("seconds", Object.entries(run.seconds).map(([k, v]) => k + " " + FXT.fmt(v)).join(", "));
  }
  if (run.rows) add("rows", Object.entries(run.rows).map(([k, v]) => k + " " + v).join(", "));
  const notes = document.getElementById("notes");
  for (const scene of run.scenes || []) {
    for (const note of scene.notes || []) notes.append(FXT.el("p", {class: "note"}, scene.id + ": " + note));
    if (scene.skipped) notes.append(FXT.el("p", {class: "note"}, scene.id + ": skipped: " + scene.skipped));
  }
};

FXT.cellText = function (row, column) {
  const v = row[column];
  if (column === "all.mse_noise_aware" && v !== null && v !== undefined) {
    const lo = row["all.mse_noise_aware_lo"], hi = row["all.mse_noise_aware_hi"];
    return FXT.fmt(v) + (lo !== undefined && lo !== null ? " [" + FXT.fmt(lo) + ", " + FXT.fmt(hi) + "]" : "");
  }
  if (column === "ms" && v !== null && v !== undefined && row["ms.min"] !== undefined) {
    return FXT.fmt(v) + " [" + FXT.fmt(row["ms.min"]) + ", " + FXT.fmt(row["ms.max"]) + "]";
  }
  return FXT.fmt(v);
};

FXT.showRows = function (columns, rows) {
  const table = document.getElementById("row-table");
  const head = table.querySelector("thead");
  const body = table.querySelector("tbody");
  const state = {sort: null, descending: false};
  const headRow = FXT.el("tr");
  columns.forEach((c) => {
    const th = FXT.el("th", {"data-column": c.column, title: c.unit ? "unit: " + c.unit : null}, c.label);
    th.addEventListener("click", () => {
      state.descending = state.sort === c.column ? !state.descending : false;
      state.sort = c.column;
      render();
    });
    headRow.append(th);
  });
  head.append(headRow);
  const filter = document.getElementById("filter");
  const effect = document.getElementById("effect-filter");
  const compare = (a, b) => {
    const x = a[state.sort], y = b[state.sort];
    if (x === y) return a.i - b.i;
    if (x === null || x === undefined) return 1;
    if (y === null || y === undefined) return -1;
    const r = typeof x === "number" && typeof y === "number" ? x - y : String(x).localeCompare(String(y));
    return state.descending ? -r : r;
  };
  function render() {
    const words = filter.value.toLowerCase().split(/\s+/).filter((w) => w);
    const shown = rows.filter((r) => {
      if (effect.value && r.effect !== effect.value) return false;
      const text = [r.scene_id, r.scene, r.effect, r.tier, r.setting, r.gate].join(" ").toLowerCase();
      return words.every((w) => text.includes(w));
    });
    if (state.sort) shown.sort(compare);
    body.replaceChildren();
    for (const r of shown) {
      const tr = FXT.el("tr", {"data-row": r.i, class: r.gate ? "gate-" + r.gate : null});
      columns.forEach((c) => {
        const td = FXT.el("td", {}, null);
        if (c.column === "setting") {
          td.append(FXT.el("a", {href: r.page}, r.setting));
        } else {
          td.textContent = FXT.cellText(r, c.column);
        }
        if (typeof r[c.column] === "number") td.className = "num";
        tr.append(td);
      });
      tr.addEventListener("click", (e) => {
        if (e.target.tagName !== "A") window.location.href = r.page;
      });
      body.append(tr);
    }
    for (const th of head.querySelectorAll("th")) {
      th.classList.toggle("sorted", th.dataset.column === state.sort);
      th.classList.toggle("descending", th.dataset.column === state.sort && state.descending);
    }
    document.getElementById("row-count").textContent = shown.length + " of " + rows.length + " rows";
  }
  filter.addEventListener("input", render);
  effect.addEventListener("change", render);
  render();
};

// Vega's own tooltip handler would write the title attribute; this one shows every field of
// the tooltip object in a box, as text.
FXT.tooltip = function (handler, event, item, value) {
  const tip = document.getElementById("tooltip");
  if (value === null || value === undefined || value === "") {
    tip.hidden = true;
    return;
  }
  tip.replaceChildren();
  const entries = typeof value === "object" ? Object.entries(value) : [["", value]];
  for (const [k, v] of entries) {
    if (v === undefined || v === null || v === "") continue;
    const line = FXT.el("div");
    if (k) line.append(FXT.el("b", {}, k + ": "));
    line.append(document.createTextNode(FXT.fmt(v)));
    tip.append(line);
  }
  tip.hidden = false;
  tip.style.left = event.pageX + 12 + "px";
  tip.style.top = event.pageY + 12 + "px";
};

FXT.showPlots = async function (plots) {
  const list = document.getElementById("plot-list");
  FXT.views = {};
  for (const plot of plots) {
    const figure = FXT.el("figure", {class: "plot", id: plot.id});
    figure.append(FXT.el("figcaption", {}, plot.title));
    const container = FXT.el("div", {class: "plot-view"});
    figure.append(container);
    list.append(figure);
    // AST mode with Vega's interpreter: no eval(), which the page's policy forbids.
    const view = new vega.View(vega.parse(plot.spec, null, {ast: true}),
                               {renderer: "svg", container, hover: true, expr: vega.expressionInterpreter});
    view.tooltip(FXT.tooltip);
    view.addEventListener("click", (event, item) => {
      if (item && item.datum && item.datum.i !== undefined) {
        window.location.href = "row-" + String(item.datum.i).padStart(4, "0") + ".html";
      }
    });
    FXT.views[plot.id] = view;
  }
  await Promise.all(Object.values(FXT.views).map((v) => v.runAsync()));
};
