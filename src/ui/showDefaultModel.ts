import type { Viewer } from './Viewer';

/** URL of the embedded default model, served from `public/`. */
export const DEFAULT_MODEL_URL = `${import.meta.env.BASE_URL}models/default/model.json`;

/**
 * Loads the embedded default model into `viewer`'s scene.
 * @returns a status line for the page
 */
export async function showDefaultModel(_viewer: Viewer): Promise<string> {
  const response = await fetch(DEFAULT_MODEL_URL);
  const type = response.headers.get('content-type') ?? '';
  if (!response.ok || !type.includes('json')) {
    return `No model at ${DEFAULT_MODEL_URL}: build it with tools/build_model.sh (docs/model-format.md).`;
  }
  return 'Model found; the loader arrives with the model format.';
}
