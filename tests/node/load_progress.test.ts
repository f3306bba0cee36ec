/** loadModelProgressive's byte counts: per step, growing, ending at the totals model.json gives. */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { type LoadProgress, loadModelProgressive } from '../../src/model/loadModel';
import { DEFAULT_MODEL_JSON, diskReader } from '../support/modelFiles';

/** `model.json`'s byte count per file, read with a JSON parser of its own. */
const listed = (): Record<string, number> => {
  const json = JSON.parse(readFileSync(fileURLToPath(DEFAULT_MODEL_JSON), 'utf8')) as {
    files: Record<string, { bytes: number }>;
  };
  return Object.fromEntries(Object.entries(json.files).map(([name, f]) => [name, f.bytes]));
};

describe('loadModelProgressive progress', () => {
  it('reports the core file, then the bases and learned parts, in growing byte counts that end at the totals', async () => {
    const disk = diskReader();
    // A reader that streams: each file in 64 KiB steps.
    const read = async (url: URL, onBytes?: (loaded: number) => void) => {
      const bytes = await disk(url);
      for (let at = 65536; at < bytes.byteLength; at += 65536) onBytes?.(at);
      return bytes;
    };
    const reports: LoadProgress[] = [];
    await loadModelProgressive(DEFAULT_MODEL_JSON, { read, graphs: false, onProgress: (p) => reports.push(p) });
    const bytes = listed();
    const core = reports.filter((r) => r.step === 'core');
    const rest = reports.filter((r) => r.step === 'rest');
    // Every core report comes before the first rest report.
    expect(reports.findIndex((r) => r.step === 'rest')).toBe(core.length);
    expect(core[0].loaded).toBe(0);
    expect(core.at(-1)).toMatchObject({ loaded: bytes['model.safetensors'], total: bytes['model.safetensors'] });
    // Without the ONNX graphs (graphs: false): bases and learned parts.
    const restTotal = bytes['bases.safetensors'] + bytes['learned.safetensors'];
    expect(rest.every((r) => r.total === restTotal)).toBe(true);
    expect(rest.at(-1)?.loaded).toBe(restTotal);
    for (const step of [core, rest]) {
      for (let i = 1; i < step.length; i++) expect(step[i].loaded).toBeGreaterThanOrEqual(step[i - 1].loaded);
    }
    // 1,486,684 bytes in 64 KiB steps: 22 in-between reports, the start and the end.
    expect(core.length).toBe(Math.ceil(bytes['model.safetensors'] / 65536) - 1 + 2);
  });

  it('reports each file whole where the reader cannot stream', async () => {
    const reports: LoadProgress[] = [];
    await loadModelProgressive(DEFAULT_MODEL_JSON, {
      read: diskReader(),
      graphs: false,
      onProgress: (p) => reports.push(p),
    });
    expect(reports.filter((r) => r.step === 'core').map((r) => r.loaded)).toEqual([0, listed()['model.safetensors']]);
  });
});
