/**
 * The npm package's entry (`scripts/buildLibrary.mjs`): the widget's files — default model, skin masks,
 * wasm module — are found beside this module, wherever the host's bundler or server put the package.
 */
import { setAssetBase } from './assets';

// A variable, not a literal: vite would otherwise try to resolve and inline the folder at build time.
const here = './';
setAssetBase(new URL(here, import.meta.url));

export { assetUrl, setAssetBase } from './assets';
export * from './index';
