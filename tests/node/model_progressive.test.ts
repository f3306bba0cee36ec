import { describe, expect, it } from 'vitest';
import type { AtlasModel } from '../../src/model/AtlasModel';
import { CORE_FILE, loadModel, loadModelProgressive } from '../../src/model/loadModel';
import { ModelFormatError } from '../../src/model/safetensors';
import { DEFAULT_MODEL_JSON, diskReader } from '../support/modelFiles';

// ATLAS_TEST_MODEL_JSON: another model folder's model.json (a scratch build), for checking by hand.
const MODEL_JSON = process.env.ATLAS_TEST_MODEL_JSON
  ? new URL(`file://${process.env.ATLAS_TEST_MODEL_JSON}`)
  : DEFAULT_MODEL_JSON;

const nameOf = (url: URL) => url.pathname.split('/').pop() ?? '';

/** Index of the first element where two arrays differ (−1: none); `toEqual` takes seconds on 5 M floats. */
function firstDifference(a: Float32Array, b: Float32Array): number {
  if (a.length !== b.length) return Math.min(a.length, b.length);
  for (let i = 0; i < a.length; i++) if (!Object.is(a[i], b[i])) return i;
  return -1;
}

/** A disk reader that logs each request and holds every file but model.json and the core back until released. */
function gatedReader(fail: string | null = null) {
  const disk = diskReader();
  const log: string[] = [];
  let release = () => {};
  const gate = new Promise<void>((resolve) => {
    release = resolve;
  });
  const read = async (url: URL) => {
    const name = nameOf(url);
    log.push(`request ${name}`);
    if (name !== 'model.json' && name !== CORE_FILE) await gate;
    if (name === fail) throw new Error('HTTP 503');
    const bytes = await disk(url);
    log.push(`got ${name}`);
    return bytes;
  };
  return { read, log, release: () => release() };
}

describe('progressive model loading', () => {
  it('hands over the mean body from model.json and the core file alone, then the whole model', async () => {
    const { read, log, release } = gatedReader();
    let core: AtlasModel | null = null;
    let logAtCore: string[] = [];
    const whole = loadModelProgressive(MODEL_JSON, {
      read,
      graphs: false,
      onCore: (m) => {
        core = m;
        logAtCore = [...log];
        release();
      },
    });
    const full = await whole;
    if (!core) throw new Error('onCore was not called');
    const c: AtlasModel = core;
    // Only model.json and the core file had arrived; the rest was asked for after the core file.
    expect(logAtCore.filter((l) => l.startsWith('got'))).toEqual(['got model.json', `got ${CORE_FILE}`]);
    expect(log.indexOf(`got ${CORE_FILE}`)).toBeLessThan(log.indexOf('request bases.safetensors'));
    expect(Object.keys(c.meta.files)).toEqual([CORE_FILE]);
    expect(c.counts).toMatchObject({ V: full.counts.V, J: full.counts.J, A: full.counts.A, S: 0, E: 0, Ve: 0 });
    expect(c.f32('shape.basis').length).toBe(0);
    expect(c.meta.learned).toEqual({ poseCorrectives: null, posePrior: null, handPoseSpace: null, jointLimits: null });
    // The core's tensors are the full model's, value for value.
    for (const name of ['template.vertices', 'skin.weights', 'skeleton.restOffsets', 'skeleton.basis']) {
      expect(firstDifference(c.f32(name), full.f32(name))).toBe(-1);
    }
    // The whole model is the one loadModel gives.
    const direct = await loadModel(MODEL_JSON, { read: diskReader(), graphs: false });
    expect(full.counts).toEqual(direct.counts);
    expect(full.counts.S).toBeGreaterThan(0);
    expect(firstDifference(full.f32('shape.basis'), direct.f32('shape.basis'))).toBe(-1);
    expect(firstDifference(full.f32('poseCorrectives.P'), direct.f32('poseCorrectives.P'))).toBe(-1);
  });

  it('rejects naming the later file that failed, after the core was handed over', async () => {
    const { read, release } = gatedReader('bases.safetensors');
    let cores = 0;
    const err = await loadModelProgressive(MODEL_JSON, {
      read,
      graphs: false,
      onCore: () => {
        cores++;
        release();
      },
    }).catch((e) => e);
    expect(cores).toBe(1);
    expect(err).toBeInstanceOf(ModelFormatError);
    expect(String(err.message)).toMatch(/bases\.safetensors: \(file\): could not be read \(HTTP 503\)/);
  });

  it('never calls onCore when the core file is corrupt', async () => {
    const read = diskReader({ [CORE_FILE]: (b) => b.slice(0, b.byteLength - 8) });
    let cores = 0;
    const err = await loadModelProgressive(MODEL_JSON, { read, onCore: () => cores++ }).catch((e) => e);
    expect(cores).toBe(0);
    expect(String(err.message)).toMatch(/model\.safetensors: \(file\): is \d+ bytes, model\.json says/);
  });
});
