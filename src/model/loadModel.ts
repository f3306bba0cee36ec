import { AtlasModel } from './AtlasModel';
import { parseModelMeta } from './modelMeta';
import { ModelFormatError } from './safetensors';

/** Reads one file of a model folder as bytes; replaceable for Node or for tests. */
export type ModelFileReader = (url: URL) => Promise<ArrayBuffer>;

/** Options of {@link loadModel}. */
export interface LoadModelOptions {
  /** How files are read (default: `fetch`, same origin). */
  read?: ModelFileReader;
  /** Also check each file's sha256 against `model.json` (default: true). */
  verifyHashes?: boolean;
  /**
   * Also fetch the ONNX graphs of the learned parts (default: true). The viewer does without them: it
   * runs the correctives' MLP stage in wasm from the tensors, so it saves their download.
   */
  graphs?: boolean;
}

async function fetchBytes(url: URL): Promise<ArrayBuffer> {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`HTTP ${response.status}`);
  return response.arrayBuffer();
}

async function sha256(bytes: ArrayBuffer): Promise<string> {
  const digest = new Uint8Array(await crypto.subtle.digest('SHA-256', bytes));
  return Array.from(digest, (b) => b.toString(16).padStart(2, '0')).join('');
}

/**
 * Loads a model folder: `model.json`, then every safetensors file it lists, in parallel. Checks
 * sizes, hashes, and every tensor (see {@link AtlasModel.fromFiles}).
 * @param modelJsonUrl URL of the folder's `model.json`
 * @throws ModelFormatError naming the file and the field for anything wrong with the model
 */
export async function loadModel(modelJsonUrl: URL, options: LoadModelOptions = {}): Promise<AtlasModel> {
  const read = options.read ?? fetchBytes;
  const fail = (file: string, error: unknown): never => {
    throw new ModelFormatError(
      file,
      '(file)',
      `could not be read (${error instanceof Error ? error.message : String(error)})`,
    );
  };
  const jsonBytes = await read(modelJsonUrl).catch((e) => fail('model.json', e));
  let raw: unknown;
  try {
    raw = JSON.parse(new TextDecoder().decode(jsonBytes));
  } catch (error) {
    throw new ModelFormatError('model.json', '(file)', `is not valid JSON (${String(error)})`);
  }
  const meta = parseModelMeta('model.json', raw);
  const files = new Map<string, ArrayBuffer>();
  const wanted = Object.entries(meta.files).filter(
    ([name]) => options.graphs !== false || name.endsWith('.safetensors'),
  );
  const skipped = new Set(Object.keys(meta.files).filter((name) => !wanted.some(([w]) => w === name)));
  await Promise.all(
    wanted.map(async ([name, info]) => {
      const bytes = await read(new URL(name, modelJsonUrl)).catch((e) => fail(name, e));
      if (bytes.byteLength !== info.bytes) {
        throw new ModelFormatError(
          name,
          '(file)',
          `is ${bytes.byteLength} bytes, model.json says ${info.bytes} (truncated or replaced?)`,
        );
      }
      if (options.verifyHashes !== false && info.sha256 && (await sha256(bytes)) !== info.sha256) {
        throw new ModelFormatError(name, '(file)', 'does not match its sha256 in model.json (corrupted?)');
      }
      files.set(name, bytes);
    }),
  );
  return AtlasModel.fromFiles(meta, files, skipped);
}
