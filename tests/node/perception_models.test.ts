/**
 * The shipped perception models (public/models/perception/, converted by `tools/perception`) in
 * onnxruntime-web's wasm execution provider (its Node build) against TFLite's own outputs on a rendered
 * input per model (tests/fixtures/perception/tflite/, written by the conversion with TensorFlow's
 * interpreter), and the manifest against the files: bytes, sha256, inputs and outputs, the size budget.
 */
import { createHash } from 'node:crypto';
import { readdirSync, readFileSync } from 'node:fs';
import { gunzipSync } from 'node:zlib';
import * as ort from 'onnxruntime-web';
import { describe, expect, it } from 'vitest';

ort.env.wasm.numThreads = 1;

const MODELS = new URL('../../public/models/perception/', import.meta.url);
const FIXTURES = new URL('../fixtures/perception/tflite/', import.meta.url);
// The budget for what the fitter downloads.
const BUDGET_BYTES = 25_000_000;
// A difference measured as exactly 0 (a saturated sigmoid) still gets a bound: 1e-6 of the output's scale.
const FLOOR = 1e-6;

interface TensorInfo {
  name: string;
  shape: number[];
  dtype: string;
}

interface ManifestEntry {
  file: string;
  bytes: number;
  sha256: string;
  inputs: TensorInfo[];
  outputs: (TensorInfo & { max_abs_diff: { images: number; random: number } })[];
}

interface Fixture {
  model: string;
  image: string;
  input: { name: string; shape: number[]; range: [number, number]; offset: number; bytes: number };
  outputs: {
    name: string;
    shape: number[];
    stride: number;
    offset: number;
    count: number;
    max_abs_diff_onnxruntime_cpu: number;
  }[];
}

const manifest = JSON.parse(readFileSync(new URL('manifest.json', MODELS), 'utf8')) as {
  total_bytes: number;
  models: Record<string, ManifestEntry>;
};
const names = Object.keys(manifest.models);

/** A fixture's input as the model takes it: [1,H,W,3] NHWC float32, lo + u8·(hi − lo)/255 rounded once. */
function fixtureInput(fixture: Fixture, blob: Buffer): Float32Array {
  const [lo, hi] = fixture.input.range;
  const step = (hi - lo) / 255;
  const pixels = blob.subarray(fixture.input.offset, fixture.input.offset + fixture.input.bytes);
  const x = new Float32Array(pixels.length);
  for (let i = 0; i < pixels.length; i++) x[i] = lo + pixels[i] * step;
  return x;
}

/** A float32 little-endian run of `count` values at `offset` of the fixture's data. */
function floats(blob: Buffer, offset: number, count: number): Float32Array {
  const copy = blob.subarray(offset, offset + 4 * count);
  return new Float32Array(copy.buffer.slice(copy.byteOffset, copy.byteOffset + copy.byteLength));
}

describe('perception models: manifest', () => {
  it('lists every .onnx file with its bytes and sha256, within the download budget', () => {
    const files = readdirSync(MODELS).filter((f) => f.endsWith('.onnx'));
    expect(files.sort()).toEqual(names.map((n) => manifest.models[n].file).sort());
    let total = 0;
    for (const name of names) {
      const entry = manifest.models[name];
      const bytes = readFileSync(new URL(entry.file, MODELS));
      expect(bytes.length, entry.file).toBe(entry.bytes);
      expect(createHash('sha256').update(bytes).digest('hex'), entry.file).toBe(entry.sha256);
      total += bytes.length;
    }
    expect(total).toBe(manifest.total_bytes);
    console.log(`perception models: ${names.length} files, ${total} bytes (budget ${BUDGET_BYTES})`);
    expect(total).toBeLessThanOrEqual(BUDGET_BYTES);
  });

  it('ships the source and licence beside the files', () => {
    expect(readFileSync(new URL('LICENSE', MODELS), 'utf8')).toContain('Apache License');
    expect(readFileSync(new URL('SOURCE.md', MODELS), 'utf8')).toContain('@mediapipe/');
  });
});

describe('perception models in onnxruntime-web (wasm EP) against TFLite', () => {
  it.each(names)('%s gives TFLite’s outputs within 10× the difference measured in onnxruntime CPU', async (name) => {
    const entry = manifest.models[name];
    const fixture = JSON.parse(readFileSync(new URL(`${name}.json`, FIXTURES), 'utf8')) as Fixture;
    const blob = gunzipSync(readFileSync(new URL(`${name}.bin.gz`, FIXTURES)));
    expect(fixture.model).toBe(entry.file);
    const session = await ort.InferenceSession.create(readFileSync(new URL(entry.file, MODELS)), {
      executionProviders: ['wasm'],
    });
    try {
      expect(session.inputNames).toEqual(entry.inputs.map((i) => i.name));
      expect(session.outputNames).toEqual(entry.outputs.map((o) => o.name));
      expect(fixture.input.shape).toEqual(entry.inputs[0].shape);
      const feeds = {
        [fixture.input.name]: new ort.Tensor('float32', fixtureInput(fixture, blob), fixture.input.shape),
      };
      const results = await session.run(feeds);
      for (const out of fixture.outputs) {
        const got = results[out.name];
        expect(got.dims, out.name).toEqual(out.shape);
        const data = got.data as Float32Array;
        const ref = floats(blob, out.offset, out.count);
        let worst = 0;
        let scale = 0;
        for (let k = 0; k < out.count; k++) {
          worst = Math.max(worst, Math.abs(data[k * out.stride] - ref[k]));
          scale = Math.max(scale, Math.abs(ref[k]));
        }
        const bound = 10 * Math.max(out.max_abs_diff_onnxruntime_cpu, FLOOR * Math.max(1, scale));
        console.log(
          `${name} ${out.name}${JSON.stringify(out.shape)}: max |ORT-web − TFLite| ${worst.toExponential(2)}` +
            ` (onnxruntime CPU ${out.max_abs_diff_onnxruntime_cpu.toExponential(2)}, bound ${bound.toExponential(2)}, |TFLite| ≤ ${scale.toExponential(2)})`,
        );
        expect(worst, out.name).toBeLessThanOrEqual(bound);
      }
    } finally {
      await session.release();
    }
  });
});
