import { createReadStream, readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import type { Plugin } from 'vite';
import { ORT_DIR, ORT_FILES } from '../src/kinematics/ortFiles.ts';

/** onnxruntime-web's `dist/`, wherever npm put the package. */
function ortDist(): string {
  const require = createRequire(import.meta.url);
  return dirname(require.resolve(`onnxruntime-web/${ORT_FILES.wasm.wasm}`));
}

/** Every file of `ORT_FILES`, once. */
function fileNames(): string[] {
  return [...new Set(Object.values(ORT_FILES).flatMap((f) => [f.wasm, f.mjs]))];
}

/** onnxruntime-web's own fallback URL of its binary, `new URL("ort-wasm-….wasm", import.meta.url)`. */
const FALLBACK_URL = /new URL\(("ort-wasm-simd-threaded[\w.]*\.wasm"),import\.meta\.url\)/g;

/** The fallback rewrite of {@link ortFiles}, alone: what a Worker's bundle needs (`worker.plugins`). */
export function ortFallbackUrls(): Plugin {
  return { name: 'atlas:ort-fallback-urls', enforce: 'pre', transform: rewriteFallbackUrl };
}

function rewriteFallbackUrl(this: { warn(message: string): void }, code: string, id: string) {
  if (!/onnxruntime-web[\\/]dist[\\/]ort[\w.]*\.bundle\.min\.mjs$/.test(id.split('?')[0])) return null;
  const rewritten = code.replace(FALLBACK_URL, 'new URL($1,self.location.href)');
  if (rewritten === code) this.warn(`${id}: no fallback wasm URL found (onnxruntime-web changed?)`);
  return { code: rewritten, map: null };
}

/**
 * Serves onnxruntime-web's wasm binaries and glue from the app's own origin, under `<base>ort/`: the
 * dev server answers them from `node_modules`, `vite build` copies them into `dist/ort/`. Their names
 * stay onnxruntime-web's (no content hash), so `ort.env.wasm.wasmPaths` can name them.
 *
 * onnxruntime-web's bundles also name their binary as `new URL(…, import.meta.url)`, for when no
 * `wasmPaths` is set; `vite build` would copy each binary a second time (15 and 30 MB, hashed, into
 * `assets/`) for that dead fallback. The build rewrites it against the page's URL instead, which vite
 * does not follow (and which is still this origin, were it ever reached).
 */
export function ortFiles(): Plugin {
  const dist = ortDist();
  const names = new Set(fileNames());
  let base = '/';
  return {
    name: 'atlas:ort-files',
    // Before vite's own handling of `new URL(…, import.meta.url)`.
    enforce: 'pre',
    transform: rewriteFallbackUrl,
    configResolved(config) {
      base = config.base;
    },
    configureServer(server) {
      server.middlewares.use((req, res, next) => {
        const path = (req.url ?? '').split('?')[0];
        const prefix = `${base}${ORT_DIR}`;
        const name = path.startsWith(prefix) ? path.slice(prefix.length) : '';
        if (!names.has(name)) {
          next();
          return;
        }
        res.setHeader('Content-Type', name.endsWith('.wasm') ? 'application/wasm' : 'text/javascript');
        createReadStream(join(dist, name)).pipe(res);
      });
    },
    generateBundle() {
      for (const name of names) {
        this.emitFile({ type: 'asset', fileName: `${ORT_DIR}${name}`, source: readFileSync(join(dist, name)) });
      }
      // Where the copied files come from and under which license, beside them.
      const pkg = JSON.parse(readFileSync(join(dist, '..', 'package.json'), 'utf8')) as {
        version: string;
        license: string;
      };
      this.emitFile({
        type: 'asset',
        fileName: `${ORT_DIR}SOURCE.txt`,
        source:
          `${[...names].sort().join(', ')}: from the npm package onnxruntime-web ${pkg.version} (dist/), ` +
          `Microsoft Corporation, license ${pkg.license} (https://github.com/microsoft/onnxruntime).\n`,
      });
    },
  };
}
