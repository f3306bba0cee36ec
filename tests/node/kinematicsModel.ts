/** Shared helpers of the kinematics and CPU-evaluator tests: the default model from disk, array diffs. */
import { readFile } from 'node:fs/promises';
import { expect } from 'vitest';
import { KinematicsError } from '../../src/kinematics/Kinematics';
import type { AtlasModel } from '../../src/model/AtlasModel';
import { loadModel } from '../../src/model/loadModel';

/**
 * `model.json` of the default model, or of another model folder (a scratch build) named by the
 * ATLAS_TEST_MODEL_JSON environment variable, for checking by hand.
 */
export const MODEL_JSON = process.env.ATLAS_TEST_MODEL_JSON
  ? new URL(`file://${process.env.ATLAS_TEST_MODEL_JSON}`)
  : new URL('../../public/models/default/model.json', import.meta.url);

/** Loads the default model through the app's loader, reading files from disk. */
export function loadDefaultModel(): Promise<AtlasModel> {
  return loadModel(MODEL_JSON, {
    read: async (url) => {
      const bytes = await readFile(url);
      return bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
    },
  });
}

/** Largest absolute difference of two equally long arrays. */
export function maxDiff(a: ArrayLike<number>, b: ArrayLike<number>): number {
  expect(a.length).toBe(b.length);
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i] - b[i]));
  return m;
}

/** The KinematicsError code `f` throws, or undefined when it returns (other errors are rethrown). */
export function codeOf(f: () => unknown): number | undefined {
  try {
    f();
  } catch (e) {
    if (e instanceof KinematicsError) return e.code;
    throw e;
  }
  return undefined;
}
