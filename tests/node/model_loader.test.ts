import { describe, expect, it } from 'vitest';
import { loadModel } from '../../src/model/loadModel';
import { ModelFormatError } from '../../src/model/safetensors';
import { DEFAULT_MODEL_JSON, diskReader, editJson } from '../support/modelFiles';

const load = (replace: Parameters<typeof diskReader>[0] = {}) =>
  loadModel(DEFAULT_MODEL_JSON, { read: diskReader(replace) });

describe('model loader on the default model', () => {
  it('loads and validates every tensor', async () => {
    const m = await load();
    expect(m.meta.format).toBe('atlas-web-model');
    expect(m.counts.V).toBe(m.meta.mesh.vertices);
    expect(m.template.length).toBe(m.counts.V * 3);
    expect(m.counts.A).toBe(76);
    expect(m.meta.lods.map((l) => l.bodyVertices)).toEqual([13380, 53514, 214050]);
    expect(m.keypointSet('body').names.length).toBe(33);
  });

  it('can leave the ONNX graphs unread (the viewer does), and says so when one is asked for', async () => {
    const read: string[] = [];
    const disk = diskReader();
    const m = await loadModel(DEFAULT_MODEL_JSON, {
      graphs: false,
      read: (url) => {
        read.push(url.pathname.split('/').pop() ?? '');
        return disk(url);
      },
    });
    const graphs = Object.keys(m.meta.files).filter((f) => f.endsWith('.onnx'));
    expect(graphs.length).toBeGreaterThan(0);
    expect(read.filter((f) => f.endsWith('.onnx'))).toEqual([]);
    expect(m.f32('poseCorrectives.P').length).toBeGreaterThan(0);
    expect(() => m.file(graphs[0])).toThrow(/was not loaded/);
    expect((await load()).file(graphs[0]).byteLength).toBe(m.meta.files[graphs[0]].bytes);
  });

  it('names the file and field of a truncated tensor file', async () => {
    const err = await load({ 'model.safetensors': (b) => b.slice(0, b.byteLength - 100) }).catch((e) => e);
    expect(err).toBeInstanceOf(ModelFormatError);
    expect(err.message).toMatch(/^model\.safetensors: \(file\): is \d+ bytes, model\.json says/);
  });

  it('rejects flipped bytes by their hash', async () => {
    const flip = (b: ArrayBuffer) => {
      const c = new Uint8Array(b.slice(0));
      c[c.length - 5] ^= 0xff;
      return c.buffer;
    };
    await expect(load({ 'model.safetensors': flip })).rejects.toThrow(
      /model\.safetensors: \(file\): does not match its sha256/,
    );
  });

  it('names the field of a wrong model.json', async () => {
    await expect(
      load({ 'model.json': () => new TextEncoder().encode('{"format": ').buffer as ArrayBuffer }),
    ).rejects.toThrow(/model\.json: \(file\): is not valid JSON/);
    await expect(load({ 'model.json': editJson((m) => (m.format = 'smplx')) })).rejects.toThrow(
      /model\.json: format: must be "atlas-web-model"/,
    );
    await expect(load({ 'model.json': editJson((m) => (m.version = 7)) })).rejects.toThrow(
      /model\.json: version: 7 is not supported/,
    );
    await expect(load({ 'model.json': editJson((m) => (m.shapeComponents = 64)) })).rejects.toThrow(
      /bases\.safetensors: shape\.basis: shape \[128,13524,3\], expected \[64,13524,3\] from the counts/,
    );
    await expect(
      load({ 'model.json': editJson((m) => ((m.joints as { parent: number }[])[5].parent = 9)) }),
    ).rejects.toThrow(/model\.json: joints\[5\]\.parent: 9 must precede the joint/);
  });

  it('rejects NaN and out-of-range indices inside a tensor, with the tensor named', async () => {
    const m = await load();
    const patchTensor = (name: string, edit: (view: DataView, offset: number) => void) => (b: ArrayBuffer) => {
      const c = b.slice(0);
      const view = new DataView(c);
      const headerLength = Number(view.getBigUint64(0, true));
      const header = JSON.parse(new TextDecoder().decode(new Uint8Array(c, 8, headerLength)));
      edit(view, 8 + headerLength + header[name].data_offsets[0]);
      return c;
    };
    const noHash = { read: undefined, verifyHashes: false } as const;
    const nan = patchTensor('template.vertices', (v, o) => v.setFloat32(o + 4, Number.NaN, true));
    await expect(
      loadModel(DEFAULT_MODEL_JSON, { ...noHash, read: diskReader({ 'model.safetensors': nan }) }),
    ).rejects.toThrow(/model\.safetensors: template\.vertices: element 1 is NaN/);
    const badFace = patchTensor('mesh.faces', (v, o) => v.setUint32(o + 8, m.counts.V + 3, true));
    await expect(
      loadModel(DEFAULT_MODEL_JSON, { ...noHash, read: diskReader({ 'model.safetensors': badFace }) }),
    ).rejects.toThrow(/model\.safetensors: mesh\.faces: element 2 = \d+ is outside \[0, 13524\)/);
  });
});
