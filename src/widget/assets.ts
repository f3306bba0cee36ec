let base: URL | null = null;

/**
 * Sets where the widget finds its files (the default model, the skin masks, the wasm module): the npm
 * package's entry points it at its own folder, so that a host page needs no copy in its `public/`.
 * @param url a folder URL (ending in `/`)
 */
export function setAssetBase(url: URL): void {
  base = url;
}

/**
 * A file of the widget's: under the asset base where one is set (the npm package), else under the
 * page's base path as the app serves `public/` (`/models/…`, `/assets/…`).
 * @param path relative to that folder, e.g. `models/default/model.json`
 */
export function assetUrl(path: string): URL {
  return base ? new URL(path, base) : new URL(`${import.meta.env.BASE_URL}${path}`, globalThis.location.href);
}

/** The wasm module's URL where the asset base is set, else `undefined` (the module's own default). */
export function wasmUrl(): URL | undefined {
  return base ? new URL('atlas_kinematics.wasm', base) : undefined;
}
