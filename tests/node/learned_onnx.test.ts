/**
 * The learned parts' ONNX graphs (`pose_correctives.onnx`, `pose_prior_encoder.onnx`,
 * `pose_prior_decoder.onnx`) run in onnxruntime-web's wasm backend in Node and agree with Python
 * onnxruntime's outputs (`tests/fixtures/learned/onnx.json`, written by `tools/atlas_learn`) within
 * ~10x of the largest difference measured.
 */
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import * as ort from 'onnxruntime-web';
import { describe, expect, it } from 'vitest';
import { MODEL_JSON, maxDiff } from './kinematicsModel';

const FIXTURE = new URL('../fixtures/learned/onnx.json', import.meta.url);

interface Tensor {
  dims: number[];
  data: number[];
}

const fixture = JSON.parse(readFileSync(FIXTURE, 'utf8')) as {
  modelFiles: Record<string, string>;
  cases: { file: string; inputs: Record<string, Tensor>; outputs: Record<string, Tensor> }[];
};

ort.env.wasm.numThreads = 1;

/** Measured: h 9.5e-7; mean 1.2e-6, logVariance 7.2e-7; features and rotations 1.8e-7 (float32 kernels). */
const BOUNDS: Record<string, number> = {
  'pose_correctives.onnx': 1e-5,
  'pose_prior_encoder.onnx': 1e-5,
  'pose_prior_decoder.onnx': 2e-6,
};

describe('ONNX graphs of the learned parts in onnxruntime-web (wasm)', () => {
  it('the fixture was generated from the committed model files', () => {
    for (const [name, sha] of Object.entries(fixture.modelFiles)) {
      const got = createHash('sha256')
        .update(readFileSync(new URL(name, MODEL_JSON)))
        .digest('hex');
      expect(got, `${name} changed: run tools/.venv/bin/python -m tools.atlas_learn`).toBe(sha);
    }
  });

  for (const c of fixture.cases) {
    const bound = BOUNDS[c.file];
    it(`${c.file} matches Python onnxruntime within ${bound?.toExponential()}`, async () => {
      expect(bound, `a bound for ${c.file}`).toBeDefined();
      const bytes = readFileSync(new URL(c.file, MODEL_JSON));
      const session = await ort.InferenceSession.create(new Uint8Array(bytes), { executionProviders: ['wasm'] });
      const feeds: Record<string, ort.Tensor> = {};
      for (const [name, t] of Object.entries(c.inputs))
        feeds[name] = new ort.Tensor('float32', Float32Array.from(t.data), t.dims);
      const results = await session.run(feeds);
      expect(Object.keys(c.outputs).length).toBeGreaterThan(0);
      for (const [name, want] of Object.entries(c.outputs)) {
        const got = results[name];
        expect(got, `output ${name}`).toBeDefined();
        expect(got.dims).toEqual(want.dims);
        expect(maxDiff(got.data as Float32Array, want.data), name).toBeLessThan(bound);
      }
      await session.release();
    });
  }
});
