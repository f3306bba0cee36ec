import { defineConfig, type Plugin } from 'vite';

/**
 * The wasm module's URL as the package ships it: beside the bundle, found at run time. Library mode would
 * otherwise inline the 1 MB module as base64 into the script (vite inlines every asset in `build.lib`).
 */
function wasmBesideBundle(): Plugin {
  return {
    name: 'atlas-wasm-beside-bundle',
    enforce: 'pre',
    transform(code, id) {
      if (!id.endsWith('src/kinematics/Kinematics.ts')) return null;
      const from = "new URL('../../wasm/pkg/atlas_kinematics.wasm', import.meta.url)";
      if (!code.includes(from)) this.error(`Kinematics.ts no longer has ${from}`);
      // A variable, so that vite leaves it to be resolved at run time.
      return code.replace(
        from,
        "new URL(/* @vite-ignore */ ['.', 'atlas_kinematics.wasm'].join('/'), import.meta.url)",
      );
    },
  };
}

/** `<atlas-body>` as an ES module library (`dist-lib/package/atlas-body.js`; not under dist/, which `vite build` empties); three.js stays the host's. */
export default defineConfig({
  plugins: [wasmBesideBundle()],
  publicDir: false,
  build: {
    outDir: 'dist-lib/package',
    emptyOutDir: true,
    target: 'es2022',
    lib: { entry: 'src/widget/library.ts', formats: ['es'], fileName: () => 'atlas-body.js' },
    rollupOptions: { external: [/^three(\/.*)?$/] },
  },
});
