/**
 * The loader's checks of the bone-length entry table (format version 2, `attributes.lengthStart`,
 * `lengthJoints`, `lengthDirections`): the model's own table passes and gives the rig what it needs,
 * and each kind of corruption is refused with the tensor named. ATLAS_TEST_MODEL_JSON points it at
 * another model folder's model.json (a scratch build) by hand.
 */
import { describe, expect, it } from 'vitest';
import type { AtlasModel } from '../../src/model/AtlasModel';
import { loadModel } from '../../src/model/loadModel';
import { toModelSource } from '../../src/model/toModelSource';
import { DEFAULT_MODEL_JSON, diskReader } from '../support/modelFiles';

const MODEL_JSON = process.env.ATLAS_TEST_MODEL_JSON
  ? new URL(`file://${process.env.ATLAS_TEST_MODEL_JSON}`)
  : DEFAULT_MODEL_JSON;

/** The twist joints the four spread lengths pass (spread over twist and end joint). */
const TWISTS = ['upperarm02', 'lowerarm02', 'upperleg02', 'lowerleg02'];

/** Rewrites element `index` of a 4-byte tensor in `model.safetensors`. */
function patch(name: string, index: number, write: (view: DataView, offset: number) => void) {
  return (b: ArrayBuffer) => {
    const c = b.slice(0);
    const view = new DataView(c);
    const headerLength = Number(view.getBigUint64(0, true));
    const header = JSON.parse(new TextDecoder().decode(new Uint8Array(c, 8, headerLength)));
    write(view, 8 + headerLength + header[name].data_offsets[0] + 4 * index);
    return c;
  };
}

const loadPatched = (edit: (b: ArrayBuffer) => ArrayBuffer): Promise<AtlasModel> =>
  loadModel(MODEL_JSON, { verifyHashes: false, read: diskReader({ 'model.safetensors': edit }) });

describe('bone-length entries in the model file', () => {
  it('spreads exactly the four twist-segment lengths over two joints, each other length over one', async () => {
    const m = await loadModel(MODEL_JSON, { read: diskReader() });
    const { A, J, Le } = m.counts;
    const start = m.tensor('attributes.lengthStart');
    const joints = m.tensor('attributes.lengthJoints');
    const directions = m.f32('attributes.lengthDirections');
    expect([start.length, start[A], directions.length]).toEqual([A + 1, Le, Le * 3]);
    const spread: string[] = [];
    m.meta.skeletalAttributes.forEach((a, i) => {
      const n = start[i + 1] - start[i];
      expect(n, a.name).toBe(a.kind === 'scale' ? 0 : n === 2 ? 2 : 1);
      if (n !== 2) return;
      const [w, e] = [joints[start[i]], joints[start[i] + 1]];
      spread.push(m.meta.joints[w].name);
      expect([m.meta.joints[e].parent, e], a.name).toEqual([w, a.joint]);
      // The shares sum to 1: the segment's path length grows by ℓ (f32 shares: measured within 3.0e-8 on a scratch build).
      let share = 0;
      for (const k of [start[i], start[i] + 1]) share += Math.hypot(...directions.subarray(k * 3, k * 3 + 3));
      expect(Math.abs(share - 1), a.name).toBeLessThan(3e-7);
    });
    expect(spread.map((n) => n.replace(/\.[LR]$/, '')).sort()).toEqual([...TWISTS, ...TWISTS].sort());
    expect(Le).toBe(60 + 8);
    expect(Math.max(...joints)).toBeLessThan(J);
    const s = toModelSource(m).skeleton;
    expect([s.lengthStart.length, s.lengthJoints.length, s.lengthDirections.length]).toEqual([A + 1, Le, 3 * Le]);
  });

  it('refuses a corrupt entry table with the tensor named', async () => {
    const m = await loadModel(MODEL_JSON, { read: diskReader() });
    const { A, J } = m.counts;
    const start = m.tensor('attributes.lengthStart');
    const firstLength = m.meta.skeletalAttributes.findIndex((a) => a.kind === 'boneLength');
    expect(m.meta.skeletalAttributes[firstLength - 1].kind, 'a scale just before the first length').toBe('scale');
    const u32 = (name: string, i: number, value: number) => patch(name, i, (v, o) => v.setUint32(o, value, true));
    const i32 = (name: string, i: number, value: number) => patch(name, i, (v, o) => v.setInt32(o, value, true));
    await expect(loadPatched(u32('attributes.lengthStart', A, start[A] - 1))).rejects.toThrow(
      /model\.safetensors: attributes\.lengthStart: must rise from 0 to \d+/,
    );
    await expect(loadPatched(u32('attributes.lengthStart', 0, 1))).rejects.toThrow(
      /attributes\.lengthStart: must rise/,
    );
    await expect(loadPatched(i32('attributes.lengthJoints', 0, J))).rejects.toThrow(
      /attributes\.lengthJoints: element 0 = \d+ is outside \[1, \d+\)/,
    );
    await expect(loadPatched(i32('attributes.lengthJoints', 3, 0))).rejects.toThrow(
      /attributes\.lengthJoints: element 3 = 0 is outside \[1,/,
    );
    // Move one entry from the first length to the scale before it, or take the first length's entries away.
    const scaleTakes = u32('attributes.lengthStart', firstLength, start[firstLength] + 1);
    await expect(loadPatched(scaleTakes)).rejects.toThrow(
      /attributes\.lengthStart: attribute \d+ \(scale\.[\w.]+\) is a scale with 1 length entries/,
    );
    const lengthLoses = u32('attributes.lengthStart', firstLength + 1, start[firstLength]);
    await expect(loadPatched(lengthLoses)).rejects.toThrow(
      /attributes\.lengthStart: attribute \d+ \(length\.[\w.]+\) is a bone length without entries/,
    );
    const nan = patch('attributes.lengthDirections', 1, (v, o) => v.setFloat32(o, Number.NaN, true));
    await expect(loadPatched(nan)).rejects.toThrow(/attributes\.lengthDirections: element 1 is NaN/);
  });
});
