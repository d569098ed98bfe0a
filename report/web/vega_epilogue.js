// Assembles window.vega from the registered modules, like Vega's packages/vega/index.js:
// every module's exports in one namespace, and the transforms registered with the dataflow.
(function (global) {
  "use strict";
  const b = global.__fxtVega;
  const vega = {};
  for (const name of ["vega-util", "vega-loader", "vega-format", "vega-time", "vega-statistics",
                      "vega-dataflow", "vega-scale", "vega-scenegraph", "vega-expression",
                      "vega-event-selector", "vega-selection", "vega-functions", "vega-runtime",
                      "vega-encode", "vega-transforms", "vega-view-transforms", "vega-view",
                      "vega-parser", "vega-interpreter"]) {
    Object.assign(vega, b.load(name));
  }
  const transforms = b.load("vega-dataflow").transforms;
  for (const name of ["vega-transforms", "vega-view-transforms", "vega-encode"]) {
    Object.assign(transforms, b.load(name));
  }
  vega.transforms = transforms;
  global.vega = vega;
  delete global.__fxtVega;
})(window);
