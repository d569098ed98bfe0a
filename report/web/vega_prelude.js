// fxtruth report: Debian's libjs-vega ships Vega 5 as one UMD file per module, whose
// browser-global branch replaces window.vega with each module's own exports. The build
// (report/embed_vega.cmake) wraps every module in a function that hands it the `define` below,
// so each takes its AMD branch and registers its factory by name; the epilogue instantiates
// them in dependency order and assembles `window.vega` as Vega's own index module does.
(function (global) {
  "use strict";
  const factories = {};
  const instances = {};
  const aliases = {"vega-selections": "vega-selection"};
  function load(name) {
    name = aliases[name] || name;
    if (instances[name]) return instances[name];
    const entry = factories[name];
    if (!entry) throw new Error("fxtruth vega bundle: module " + name + " is missing");
    const exports = {};
    instances[name] = exports;
    const args = entry.deps.map((d) => (d === "exports" ? exports : load(d)));
    const returned = entry.factory.apply(null, args);
    if (returned && returned !== exports) Object.assign(exports, returned);
    return exports;
  }
  function definer(name) {
    const define = function (deps, factory) { factories[name] = {deps, factory}; };
    define.amd = {};
    return define;
  }
  global.__fxtVega = {definer, load};
})(window);
