import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { loadModel } from '../../src/model/loadModel';
import { parseModelMeta, SUPPORTED_VERSIONS } from '../../src/model/modelMeta';
import { ModelFormatError } from '../../src/model/safetensors';
import { DEFAULT_MODEL_JSON, diskReader } from '../support/modelFiles';

// Format version 2 (docs/model-format.md, "Versions"): F16 bases and correctives' P.
const HALF = ['shape.basis', 'expression.basis', 'poseCorrectives.P'];

describe('format version 2', () => {
  it('refuses another version, naming the version found and the one it reads', () => {
    expect(SUPPORTED_VERSIONS).toEqual([2]);
    for (const version of [1, 3]) {
      const parse = () => parseModelMeta('model.json', { format: 'atlas-web-model', version });
      expect(parse).toThrow(ModelFormatError);
      expect(parse).toThrow(
        new RegExp(`^model\\.json: version: ${version} is not supported \\(this loader reads version 2; rebuild`),
      );
    }
  });

  it('the default model is version 2, its bases and P stored as F16 and read as float32', async () => {
    const json = JSON.parse(readFileSync(DEFAULT_MODEL_JSON, 'utf8'));
    expect(json.version).toBe(2);
    const model = await loadModel(DEFAULT_MODEL_JSON, { read: diskReader(), graphs: false, verifyHashes: false });
    for (const name of HALF) {
      expect(model.meta.tensors[name].dtype).toBe('F16');
      const values = model.f32(name);
      expect(values.length).toBe(model.meta.tensors[name].shape.reduce((a, b) => a * b, 1));
    }
    // The recorded error of the rounding (mm; measured 0.043, 0.020 and 0.0071 on a quick build) stays
    // within the goal of 0.1 mm.
    const stats = json.statistics.float16;
    expect(stats['shape.basis'].maxMm).toBeLessThanOrEqual(0.1);
    expect(stats['expression.basis'].maxMm).toBeLessThanOrEqual(0.1);
    expect(json.learned.poseCorrectives.float16.maxMm).toBeLessThanOrEqual(0.1);
  });
});
