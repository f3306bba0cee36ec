/**
 * The loader against broken model folders (issue 15): ≥ 1,000 seeded cases a run of byte flips,
 * truncations and random edits of model.json and of safetensors headers and bodies, plus finite but
 * wrong values. Every case either loads (an edit that leaves a valid model, e.g. in `provenance`) or
 * fails with a ModelFormatError that names a file of the folder and a field; never another error, never
 * a hang. Flips and cuts of a hashed file always fail.
 */
import { readdir, readFile } from 'node:fs/promises';
import { describe, expect, it } from 'vitest';
import { loadModel } from '../../src/model/loadModel';
import { ModelFormatError } from '../../src/model/safetensors';
import { DEFAULT_MODEL_JSON } from '../support/modelFiles';
import {
  appendTensor,
  editJsonRandomly,
  flipBytes,
  jsonBytes,
  type ModelFiles,
  node,
  parseJson,
  type Random,
  readHeader,
  setF16Bits,
  setF32,
  setU32,
  truncate,
  withFewerComponents,
  withHeader,
} from '../support/modelMutations';
import { makeRandom } from '../support/syntheticSkin';

const SAFETENSORS = ['model.safetensors', 'bases.safetensors', 'learned.safetensors'];

async function readFolder(): Promise<ModelFiles> {
  const dir = new URL('.', DEFAULT_MODEL_JSON);
  const files: ModelFiles = new Map();
  for (const name of await readdir(dir)) {
    if (!/\.(json|safetensors|onnx)$/.test(name)) continue;
    const b = await readFile(new URL(name, dir));
    files.set(name, b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength) as ArrayBuffer);
  }
  return files;
}

type Outcome = { kind: 'loaded' } | { kind: 'refused'; error: ModelFormatError } | { kind: 'crashed'; error: unknown };

async function attempt(files: ModelFiles, verifyHashes: boolean): Promise<Outcome> {
  try {
    await loadModel(DEFAULT_MODEL_JSON, {
      graphs: false,
      verifyHashes,
      read: async (url) => {
        const bytes = files.get(url.pathname.split('/').pop() ?? '');
        if (!bytes) throw new Error('HTTP 404');
        return bytes;
      },
    });
    return { kind: 'loaded' };
  } catch (error) {
    return error instanceof ModelFormatError ? { kind: 'refused', error } : { kind: 'crashed', error };
  }
}

describe('the model loader under broken input', async () => {
  // Two surface components instead of 128: the checks are the same, a valid load is several times faster.
  const original = await withFewerComponents(await readFolder(), 2);
  const meta = parseJson(original.get('model.json') as ArrayBuffer) as Record<string, unknown>;
  const V = (meta.mesh as { vertices: number }).vertices;
  const replaced = (name: string, bytes: ArrayBuffer): ModelFiles => new Map([...original, [name, bytes]]);

  it('refuses or loads every one of ≥ 1,000 seeded random breakages, naming the file and field; never crashes', async () => {
    const rnd: Random = makeRandom(15);
    const cases: { label: string; files: ModelFiles; verifyHashes: boolean; mustFail: boolean }[] = [];
    const json = original.get('model.json') as ArrayBuffer;
    for (let i = 0; i < 350; i++) {
      const { doc, edit } = editJsonRandomly(meta, rnd, 4);
      cases.push({
        label: `model.json: ${edit}`,
        files: replaced('model.json', jsonBytes(doc)),
        verifyHashes: true,
        mustFail: false,
      });
    }
    for (let i = 0; i < 200; i++)
      cases.push({
        label: 'model.json: bit flips',
        files: replaced('model.json', flipBytes(json, rnd)),
        verifyHashes: true,
        mustFail: false,
      });
    for (let i = 0; i < 25; i++)
      cases.push({
        label: 'model.json: cut',
        files: replaced('model.json', truncate(json, rnd)),
        verifyHashes: true,
        mustFail: false,
      });
    for (let i = 0; i < 150; i++) {
      const name = SAFETENSORS[i % 3];
      const bytes = original.get(name) as ArrayBuffer;
      const { doc, edit } = editJsonRandomly(readHeader(bytes).header, rnd, 3);
      const broken = withHeader(bytes, doc);
      // The size in model.json follows the new header, so that the header's own checks are reached.
      const m = structuredClone(meta) as { files: Record<string, { bytes: number }> };
      m.files[name].bytes = broken.byteLength;
      const files = new Map([...original, [name, broken], ['model.json', jsonBytes(m)]]);
      cases.push({ label: `${name} header: ${edit}`, files, verifyHashes: false, mustFail: false });
    }
    for (let i = 0; i < 100; i++) {
      const name = SAFETENSORS[i % 3];
      const bytes = original.get(name) as ArrayBuffer;
      const broken = flipBytes(bytes, rnd, 0, readHeader(bytes).dataStart);
      cases.push({
        label: `${name} header: bit flips`,
        files: replaced(name, broken),
        verifyHashes: false,
        mustFail: false,
      });
    }
    for (let i = 0; i < 60; i++) {
      const name = SAFETENSORS[i % 3];
      const bytes = original.get(name) as ArrayBuffer;
      const broken = flipBytes(bytes, rnd, readHeader(bytes).dataStart);
      cases.push({
        label: `${name} data: bit flips, hashed`,
        files: replaced(name, broken),
        verifyHashes: true,
        mustFail: true,
      });
    }
    for (let i = 0; i < 60; i++) {
      const bytes = original.get('model.safetensors') as ArrayBuffer;
      const broken = flipBytes(bytes, rnd, readHeader(bytes).dataStart);
      cases.push({
        label: 'model.safetensors data: bit flips, unhashed',
        files: replaced('model.safetensors', broken),
        verifyHashes: false,
        mustFail: false,
      });
    }
    for (let i = 0; i < 60; i++) {
      const name = SAFETENSORS[i % 3];
      cases.push({
        label: `${name}: cut`,
        files: replaced(name, truncate(original.get(name) as ArrayBuffer, rnd)),
        verifyHashes: true,
        mustFail: true,
      });
    }
    expect(cases.length).toBeGreaterThanOrEqual(1000);

    const crashed: string[] = [];
    const unnamed: string[] = [];
    const passedThrough: string[] = [];
    const tally = new Map<string, { loaded: number; refused: number }>();
    let slowest = 0;
    const started = performance.now();
    for (const c of cases) {
      const t0 = performance.now();
      const outcome = await attempt(c.files, c.verifyHashes);
      slowest = Math.max(slowest, performance.now() - t0);
      const group = c.label.replace(/:.*?(bit flips|cut|header)?.*$/, (_, w) => `: ${w ?? 'edit'}`);
      const t = tally.get(group) ?? { loaded: 0, refused: 0 };
      tally.set(group, t);
      if (outcome.kind === 'crashed') crashed.push(`${c.label} → ${String(outcome.error)}`);
      else if (outcome.kind === 'loaded') {
        t.loaded++;
        if (c.mustFail) passedThrough.push(c.label);
      } else {
        t.refused++;
        const e = outcome.error;
        if (!original.has(e.file) || !e.field || !e.message.startsWith(`${e.file}: ${e.field}: `))
          unnamed.push(`${c.label} → ${e.message}`);
      }
    }
    const seconds = (performance.now() - started) / 1000;
    console.info(
      `${cases.length} cases in ${seconds.toFixed(1)} s (slowest ${slowest.toFixed(0)} ms):`,
      Object.fromEntries(tally),
    );
    expect(crashed, 'errors other than ModelFormatError').toEqual([]);
    expect(unnamed, 'errors that name no file of the folder or no field').toEqual([]);
    expect(passedThrough, 'broken hashed files that loaded').toEqual([]);
    // Measured: 2.5 s at most for one case (a whole valid load); a hang would take far longer.
    expect(slowest).toBeLessThan(20_000);
  }, 300_000);

  it('names the tensor and the problem for finite but wrong values and broken structure', async () => {
    const core = original.get('model.safetensors') as ArrayBuffer;
    const learned = original.get('learned.safetensors') as ArrayBuffer;
    const bases = original.get('bases.safetensors') as ArrayBuffer;
    const { header } = readHeader(core);
    const mirror = new Uint32Array(
      core.slice(readHeader(core).dataStart + (header['mesh.mirror'] as { data_offsets: number[] }).data_offsets[0]),
      0,
      V,
    );
    const unpaired = mirror.findIndex((m, i) => m !== i);
    const editMeta = (edit: (m: Record<string, unknown>) => void) => {
      const m = structuredClone(meta) as Record<string, unknown>;
      edit(m);
      return jsonBytes(m);
    };
    const editHeader = (bytes: ArrayBuffer, name: string, edit: (h: Record<string, unknown>) => void) => {
      const h = structuredClone(readHeader(bytes).header) as Record<string, unknown>;
      edit(h);
      const broken = withHeader(bytes, h);
      const m = editMeta((mm) => {
        node(mm, 'files', name).bytes = broken.byteLength;
      });
      return new Map([...original, [name, broken], ['model.json', m]]);
    };
    const withExtra = (() => {
      const broken = appendTensor(core, 'extra.tensor', 8);
      const m = editMeta((mm) => {
        node(mm, 'files', 'model.safetensors').bytes = broken.byteLength;
      });
      return new Map([...original, ['model.safetensors', broken], ['model.json', m]]);
    })();
    const faces = header['mesh.faces'] as { data_offsets: number[] };
    const cases: [string, ModelFiles, boolean, RegExp][] = [
      [
        'a vertex at 3e38',
        replaced('model.safetensors', setF32(core, 'template.vertices', 7, 3e38)),
        false,
        /^model\.safetensors: template\.vertices: element 7 = 3\.\d+e\+38 is beyond ±10$/,
      ],
      [
        'a weight of −5',
        replaced('model.safetensors', setF32(core, 'skin.weights', 3, -5)),
        false,
        /^model\.safetensors: skin\.weights: row 0 has weight -5, outside \[0, 1\]$/,
      ],
      [
        'a row of weights summing to 3',
        replaced(
          'model.safetensors',
          setF32(setF32(setF32(core, 'skin.weights', 81, 1), 'skin.weights', 82, 1), 'skin.weights', 80, 1),
        ),
        false,
        /^model\.safetensors: skin\.weights: row 10 sums to 3, not 1$/,
      ],
      [
        'a broken mirror map',
        replaced('model.safetensors', setU32(core, 'mesh.mirror', unpaired, unpaired)),
        false,
        /^model\.safetensors: mesh\.mirror: vertex \d+ mirrors to \d+, which mirrors to \d+, not back$/,
      ],
      [
        'overlapping tensors',
        editHeader(core, 'model.safetensors', (h) => {
          h.alias = { dtype: 'U32', shape: node(h, 'mesh.faces').shape, data_offsets: [...faces.data_offsets] };
        }),
        false,
        /^model\.safetensors: (alias|mesh\.faces): bytes \d+\.\.\d+ overlap (alias|mesh\.faces)'s$/,
      ],
      [
        'a tensor model.json does not list',
        withExtra,
        false,
        /^model\.safetensors: extra\.tensor: is not listed for this file in model\.json$/,
      ],
      [
        'a null header entry',
        editHeader(core, 'model.safetensors', (h) => {
          h['mesh.faces'] = null;
        }),
        false,
        /^model\.safetensors: mesh\.faces: header entry is null, not an object$/,
      ],
      [
        'a hole in the data',
        editHeader(core, 'model.safetensors', (h) => {
          delete h['mesh.uvs'];
        }),
        false,
        /^model\.safetensors: .*: bytes \d+\.\.\d+ before it belong to no tensor$/,
      ],
      [
        'an absurd shape',
        editHeader(core, 'model.safetensors', (h) => {
          node(h, 'mesh.faces').shape = [1e9, 1e9, 4];
        }),
        false,
        /^model\.safetensors: mesh\.faces: shape \[1000000000,1000000000,4\] has more elements than the file has bytes$/,
      ],
      [
        'an absurd header length',
        replaced(
          'model.safetensors',
          (() => {
            const c = core.slice(0);
            new DataView(c).setBigUint64(0, 2n ** 62n, true);
            return c;
          })(),
        ),
        false,
        /^model\.safetensors: header: header length \d+ exceeds the file/,
      ],
      [
        'NaN in a float16 basis',
        replaced('bases.safetensors', setF16Bits(bases, 'shape.basis', 1000, 0x7e00)),
        false,
        /^bases\.safetensors: shape\.basis: element 1000 is NaN$/,
      ],
      [
        'infinity in the correctives',
        replaced('learned.safetensors', setF16Bits(learned, 'poseCorrectives.P', 5, 0x7c00)),
        false,
        /^learned\.safetensors: poseCorrectives\.P: element 5 is Infinity$/,
      ],
      [
        'an expression vertex beyond the mesh',
        replaced(
          'bases.safetensors',
          (() => {
            const { header: h, dataStart } = readHeader(bases);
            const c = bases.slice(0);
            new DataView(c).setUint32(
              dataStart + (h['expression.vertexIndices'] as { data_offsets: number[] }).data_offsets[0] + 8,
              V + 1,
              true,
            );
            return c;
          })(),
        ),
        false,
        new RegExp(`^bases\\.safetensors: expression\\.vertexIndices: element 2 = ${V + 1} is outside \\[0, ${V}\\)$`),
      ],
      [
        'keypoint weights that do not sum to 1',
        replaced('model.safetensors', setF32(core, 'keypoints.leftHand.weights', 0, 0.5)),
        false,
        /^model\.safetensors: keypoints\.leftHand\.weights: keypoint 0's weights sum to 0\.5, not 1$/,
      ],
      [
        'a bone direction longer than the bone',
        replaced('model.safetensors', setF32(core, 'attributes.lengthDirections', 0, 2)),
        false,
        /^model\.safetensors: attributes\.lengthDirections: entry 0 has norm 2/,
      ],
      [
        'a joint limit beyond 2π',
        replaced('learned.safetensors', setF32(learned, 'jointLimits.lower', 0, -10)),
        false,
        /^learned\.safetensors: jointLimits\.lower: element 0 = -10 is beyond ±6\.28/,
      ],
      [
        'a zero hand-pose deviation',
        replaced('learned.safetensors', setF32(learned, 'handPose.std', 0, 0)),
        false,
        /^learned\.safetensors: handPose\.std: element 0 = 0 is not > 0$/,
      ],
      [
        'a tensor without its shape in model.json',
        replaced(
          'model.json',
          editMeta((m) => {
            delete node(m, 'tensors', 'mesh.faces').shape;
          }),
        ),
        true,
        /^model\.json: tensors\.mesh\.faces\.shape: must be an array$/,
      ],
      [
        'a tensor of an unknown dtype in model.json',
        replaced(
          'model.json',
          editMeta((m) => {
            node(m, 'tensors', 'mesh.faces').dtype = 'F64';
          }),
        ),
        true,
        /^model\.json: tensors\.mesh\.faces\.dtype: unknown dtype "F64"$/,
      ],
      [
        'a joint whose twin is another',
        replaced(
          'model.json',
          editMeta((m) => {
            const j = (m.joints as { mirror: number }[]).findIndex((x, i) => x.mirror !== i);
            node(m, 'joints', j).mirror = j;
          }),
        ),
        true,
        /^model\.json: joints\[\d+\]\.mirror: \d+'s twin is \d+, not \d+$/,
      ],
      [
        'an attribute twin of another kind',
        replaced(
          'model.json',
          editMeta((m) => {
            const attributes = m.skeletalAttributes as { kind: string }[];
            node(m, 'skeletalAttributes', 0).mirror = attributes.findIndex((a) => a.kind === 'boneLength');
          }),
        ),
        true,
        /^model\.json: skeletalAttributes\[0\]\.mirror: \d+ \(.+\) is not this attribute's twin$/,
      ],
      [
        'two joints of one name',
        replaced(
          'model.json',
          editMeta((m) => {
            node(m, 'joints', 2).name = node(m, 'joints', 1).name;
          }),
        ),
        true,
        /^model\.json: joints\[2\]: ".+" appears twice$/,
      ],
      [
        'a sha256 that is not one',
        replaced(
          'model.json',
          editMeta((m) => {
            node(m, 'files', 'model.safetensors').sha256 = 'abc';
          }),
        ),
        true,
        /^model\.json: files\.model\.safetensors\.sha256: must be 64 hex digits, got "abc"$/,
      ],
      [
        'a level without its stored flag',
        replaced(
          'model.json',
          editMeta((m) => {
            delete node(m, 'lods', 0).stored;
          }),
        ),
        true,
        /^model\.json: lods\[0\]\.stored: must be true or false$/,
      ],
      [
        'a tensor listed that no one reads',
        (() => {
          const m = editMeta((mm) => {
            node(mm, 'tensors')['extra.tensor'] = { file: 'model.safetensors', dtype: 'U8', shape: [8] };
            node(mm, 'files', 'model.safetensors').bytes = withExtra.get('model.safetensors')?.byteLength;
          });
          return new Map([...withExtra, ['model.json', m]]);
        })(),
        false,
        /^model\.json: tensors\.extra\.tensor: is not a tensor this loader reads$/,
      ],
      [
        'a flipped byte in a hashed file',
        replaced('learned.safetensors', flipBytes(learned, makeRandom(1), readHeader(learned).dataStart)),
        true,
        /^learned\.safetensors: \(file\): does not match its sha256 in model\.json/,
      ],
    ];
    const results: string[] = [];
    for (const [what, files, verifyHashes, expected] of cases) {
      const outcome = await attempt(files, verifyHashes);
      const message = outcome.kind === 'loaded' ? '(loaded)' : String((outcome.error as Error).message);
      results.push(expected.test(message) && outcome.kind === 'refused' ? 'ok' : `${what}: ${message}`);
    }
    expect(results.filter((r) => r !== 'ok')).toEqual([]);
  }, 120_000);
});
