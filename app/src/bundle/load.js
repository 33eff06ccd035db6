// Loads the bundle and hydrates the page; on any failure (no WebAssembly, a blocked, truncated or missing file)
// marks the page so that it says so. The STOP button is a plain form and works either way.
((js, wasm) => {
  const failed = () => document.documentElement.setAttribute("data-bundle", "failed");
  if (typeof WebAssembly !== "object") return failed();
  import(js)
    .then((bundle) => bundle.default({ module_or_path: wasm }).then(() => bundle.hydrate()))
    .catch(failed);
})
