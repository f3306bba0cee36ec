/**
 * The wasm buffer ids have one source, the tables of wasm/src/buffers.rs: the committed
 * src/kinematics/bufferIds.ts must be what scripts/bufferIds.mjs generates from them, the generator
 * must refuse tables that break its rules, and the built module must serve every entry of every table,
 * with the length its documented shape gives, and nothing past the table's end.
 */
import { readFile } from 'node:fs/promises';
import { beforeAll, describe, expect, it } from 'vitest';
import { generateBufferIds, parseTables, RUST_TABLES, TS_TABLES } from '../../scripts/bufferIds.mjs';
import {
  type BufferSpec,
  CORRECTIVE_BUFFERS,
  type CorrectiveBufferId,
  KEYPOINT_BUFFERS,
  type KeypointBufferId,
  MESH_BUFFERS,
  type MeshBufferId,
  RIG_BUFFERS,
  type RigBufferId,
} from '../../src/kinematics/bufferIds';
import { ABI_VERSION, type KinematicsExports } from '../../src/kinematics/exports';

const MODULE = new URL('../../wasm/pkg/atlas_kinematics.wasm', import.meta.url);

describe('the generated buffer-id tables', () => {
  it('are what the generator writes from wasm/src/buffers.rs', async () => {
    const [rust, committed] = await Promise.all([readFile(RUST_TABLES, 'utf8'), readFile(TS_TABLES, 'utf8')]);
    expect(committed, 'src/kinematics/bufferIds.ts is stale: run node scripts/bufferIds.mjs').toBe(
      generateBufferIds(rust),
    );
  });

  it('hold the four handles, each numbered from 0 in id order', async () => {
    const tables = parseTables(await readFile(RUST_TABLES, 'utf8'));
    expect(tables.map((t) => t.name)).toEqual(['RigBuffer', 'MeshBuffer', 'CorrectiveBuffer', 'KeypointBuffer']);
    for (const t of tables) expect(t.entries.map((e) => e.code)).toEqual(t.entries.map((_, i) => i));
    const lengths = [RIG_BUFFERS, MESH_BUFFERS, CORRECTIVE_BUFFERS, KEYPOINT_BUFFERS].map((t) => t.length);
    expect(lengths).toEqual(tables.map((t) => t.entries.length));
  });
});

describe('the generator', () => {
  const table = (entries: string) => `buffer_table! {\n    /// A table.\n    TestBuffer {\n${entries}    }\n}\n`;
  const good = '        /// Input `[N,3]` f32: points.\n        Points(F32) = 0,\n';

  it('reads a well-formed table', () => {
    const [t] = parseTables(table(`${good}        /// Output \`[N]\` u32: labels.\n        Labels(U32) = 1,\n`));
    expect(t.entries.map((e) => [e.variant, e.element, e.code, e.shape])).toEqual([
      ['Points', 'F32', 0, '[N,3]'],
      ['Labels', 'U32', 1, '[N]'],
    ]);
  });

  it.each([
    [
      'a doc whose element type disagrees',
      '        /// Input `[N,3]` u32: points.\n        Points(F32) = 0,\n',
      /doc says u32/,
    ],
    ['a doc without a shape', '        /// Input points.\n        Points(F32) = 0,\n', /must start with/],
    ['an entry without a doc', '        Points(F32) = 0,\n', /must start with/],
    [
      'an id that skips one',
      `${good}        /// Output \`[N]\` u32: labels.\n        Labels(U32) = 2,\n`,
      /without gaps/,
    ],
    ['an unknown element type', '        /// Input `[N]` i64: ids.\n        Ids(I64) = 0,\n', /unknown element/],
    ['a line it cannot read', `${good}        Labels = 1,\n`, /unexpected line/],
  ])('rejects %s', (_, entries, message) => {
    expect(() => parseTables(table(entries))).toThrow(message);
  });
});

/** Element count of a documented shape such as `[H·6·Σn_g]` or `[V+1]` for the given sizes. */
function elementCount(shape: string, sizes: Record<string, number>): number {
  const size = (factor: string): number => {
    if (/^\d+$/.test(factor)) return Number(factor);
    const plusOne = /^(.+)\+1$/.exec(factor);
    if (plusOne) return size(plusOne[1]) + 1;
    if (!(factor in sizes)) throw new Error(`shape ${shape}: no size ${factor}`);
    return sizes[factor];
  };
  return shape
    .slice(1, -1)
    .split(',')
    .flatMap((dim) => dim.split('·'))
    .reduce((n, factor) => n * size(factor.trim()), 1);
}

describe('the built module', () => {
  let x: KinematicsExports;
  /** Copies `data` into wasm memory; returns its address. */
  const put = (data: Float32Array | Int32Array | Uint32Array): number => {
    const ptr = x.atlas_alloc(data.byteLength);
    new (data.constructor as Uint32ArrayConstructor)(x.memory.buffer, ptr, data.length).set(data);
    return ptr;
  };
  // Distinct sizes, so that a length computed from the wrong one cannot pass.
  const rigSizes = { J: 3, A: 2, K: 1 };
  const meshSizes = { V: 5, S: 2, E: 3, Ve: 2, F: 4, nnz: 0 };
  const finerSizes = { V: 7, S: 0, E: 0, Ve: 0, F: 3, nnz: 11 };
  const correctiveSizes = { G: 2, Σn_g: 3, H: 4, C: 5, ΣV_g: 6 };
  let rig: number;

  /**
   * Every entry's length is its shape's (or 0 where `empty` says the handle has none of it), every
   * non-empty entry has its own address, and the id after the last is unknown.
   */
  function expectServed<Id extends number>(
    specs: readonly BufferSpec[],
    address: (id: Id) => number,
    length: (id: Id) => number,
    sizes: Record<string, number>,
    empty: string[] = [],
  ): void {
    const addresses = new Set<number>();
    specs.forEach((spec, i) => {
      const id = i as Id;
      const want = empty.includes(spec.name) ? 0 : elementCount(spec.shape, sizes);
      expect(length(id), `${spec.name} ${spec.shape}`).toBe(want);
      if (want > 0) {
        expect(address(id), spec.name).not.toBe(0);
        addresses.add(address(id));
      }
    });
    expect(addresses.size).toBe(
      specs.filter((s) => !empty.includes(s.name) && elementCount(s.shape, sizes) > 0).length,
    );
    const past = specs.length as Id;
    expect([address(past), length(past)]).toEqual([0, 0]);
  }

  beforeAll(async () => {
    const { instance } = await WebAssembly.instantiate(await readFile(MODULE), {});
    x = instance.exports as unknown as KinematicsExports;
    expect(x.atlas_abi_version()).toBe(ABI_VERSION);
    const { J, A, K } = rigSizes;
    rig = x.atlas_rig_new(
      J,
      put(Int32Array.of(-1, 0, 1)),
      put(new Float32Array(J * 3)),
      put(Float32Array.of(0, 0, 0, 0, 1, 0, 0, 1, 0)),
      A,
      put(Uint32Array.of(0, 1)), // a scale of joint 1, a bone length ending at joint 2
      put(Uint32Array.of(1, 2)),
      put(Uint32Array.of(0, 0, 1)),
      1,
      put(Uint32Array.of(2)),
      put(Float32Array.of(0, 1, 0)),
      K,
      put(new Float32Array(K * A).fill(0.1)),
      0,
      0,
    );
    expect(rig).not.toBe(0);
  });

  it('serves every rig buffer', () => {
    expectServed<RigBufferId>(
      RIG_BUFFERS,
      (id) => x.atlas_rig_buffer(rig, id),
      (id) => x.atlas_rig_buffer_len(rig, id),
      rigSizes,
    );
  });

  it('serves every mesh buffer, on the base level and on a finer one', () => {
    for (const [sizes, empty] of [
      [meshSizes, ['stencilRowOffsets']],
      [finerSizes, ['template']],
    ] as const) {
      const mesh = x.atlas_mesh_new(sizes.V, sizes.S, sizes.E, sizes.Ve, sizes.F, sizes.nnz, 0);
      expectServed<MeshBufferId>(
        MESH_BUFFERS,
        (id) => x.atlas_mesh_buffer(mesh, id),
        (id) => x.atlas_mesh_buffer_len(mesh, id),
        sizes,
        [...empty],
      );
      x.atlas_mesh_free(mesh);
    }
  });

  it("serves every corrective buffer, of a standalone set and of a mesh's", () => {
    const { G, H, C, Σn_g: n, ΣV_g: v } = correctiveSizes;
    const set = x.atlas_correctives_new(G, n, H, C, v, 0, 0);
    expectServed<CorrectiveBufferId>(
      CORRECTIVE_BUFFERS,
      (id) => x.atlas_correctives_buffer(set, id),
      (id) => x.atlas_correctives_buffer_len(set, id),
      correctiveSizes,
    );
    x.atlas_correctives_free(set);
    const mesh = x.atlas_mesh_new(meshSizes.V, 0, 0, 0, 0, 0, 0);
    expect(x.atlas_mesh_correctives_buffer_len(mesh, 0 as CorrectiveBufferId), 'no correctives yet').toBe(0);
    expect(x.atlas_mesh_add_correctives(mesh, G, n, H, C, v, 1)).toBe(0);
    expectServed<CorrectiveBufferId>(
      CORRECTIVE_BUFFERS,
      (id) => x.atlas_mesh_correctives_buffer(mesh, id),
      (id) => x.atlas_mesh_correctives_buffer_len(mesh, id),
      correctiveSizes,
    );
    x.atlas_mesh_free(mesh);
  });

  it('serves every keypoint output', () => {
    const N = 2;
    const set = x.atlas_keypoints_new(
      rig,
      N,
      put(Uint32Array.of(0, 1, 2)),
      put(Uint32Array.of(0, 2)),
      put(Float32Array.of(1, 1)),
      0,
      0,
      0,
      0,
      0,
    );
    expect(set).not.toBe(0);
    const { J, A, K } = rigSizes;
    expectServed<KeypointBufferId>(
      KEYPOINT_BUFFERS,
      (id) => x.atlas_keypoints_output(set, id),
      (id) => x.atlas_keypoints_output_len(set, id),
      { N, P: 3 * J + 3 + K + A },
    );
    x.atlas_keypoints_free(set);
  });
});
