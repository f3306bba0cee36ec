import { AtlasModel } from './AtlasModel';
import { type ModelMeta, parseModelMeta } from './modelMeta';
import { ModelFormatError } from './safetensors';

/**
 * Reads one file of a model folder as bytes; replaceable for Node or for tests. A reader that can
 * calls `onBytes` with the bytes read so far as they arrive (one that does not is reported whole
 * when it resolves).
 */
export type ModelFileReader = (url: URL, onBytes?: (loaded: number) => void) => Promise<ArrayBuffer>;

/** How far a {@link loadModelProgressive} has come: bytes of the files of one step read so far. */
export interface LoadProgress {
  /** `core`: {@link CORE_FILE} (the mean body); `rest`: the bases and learned parts. */
  step: 'core' | 'rest';
  /** The file that reported last. */
  file: string;
  /** Bytes of the step's files read so far (as decoded: what `model.json` counts). */
  loaded: number;
  /** Bytes of the step's files, from `model.json`. */
  total: number;
}

/** Options of {@link loadModel}. */
export interface LoadModelOptions {
  /** How files are read (default: `fetch`, same origin). */
  read?: ModelFileReader;
  /** Also check each file's sha256 against `model.json` (default: true). */
  verifyHashes?: boolean;
  /**
   * Also fetch the ONNX graphs of the learned parts (default: true). The viewer does without them: it
   * runs the correctives' MLP stage in wasm from the tensors, so it saves their download
   * ({@link loadModelFile} fetches one later, for onnxruntime-web).
   */
  graphs?: boolean;
}

async function fetchBytes(url: URL, onBytes?: (loaded: number) => void): Promise<ArrayBuffer> {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`HTTP ${response.status}`);
  if (!onBytes || !response.body) return response.arrayBuffer();
  // Streamed, to report progress: the decoded body's bytes, whatever the transfer's compression
  // (Content-Length would count the compressed ones).
  const reader = response.body.getReader();
  const chunks: Uint8Array[] = [];
  let loaded = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    chunks.push(value);
    loaded += value.byteLength;
    onBytes(loaded);
  }
  const bytes = new Uint8Array(loaded);
  let at = 0;
  for (const chunk of chunks) {
    bytes.set(chunk, at);
    at += chunk.byteLength;
  }
  return bytes.buffer;
}

async function sha256(bytes: ArrayBuffer): Promise<string> {
  const digest = new Uint8Array(await crypto.subtle.digest('SHA-256', bytes));
  return Array.from(digest, (b) => b.toString(16).padStart(2, '0')).join('');
}

/** The file that holds the mean body (template, mesh, skin, skeleton): read first by {@link loadModelProgressive}. */
export const CORE_FILE = 'model.safetensors';

/** Options of {@link loadModelProgressive}. */
export interface LoadModelProgressiveOptions extends LoadModelOptions {
  /**
   * Called with {@link AtlasModel.core} (the mean body, no bases) as soon as `model.json` and
   * {@link CORE_FILE} are in, while the other files are still arriving. An exception it throws rejects
   * the load.
   */
  onCore?: (core: AtlasModel) => void;
  /** Called as the files arrive, with each step's bytes read so far and its total. */
  onProgress?: (progress: LoadProgress) => void;
}

/** Sums the bytes read of a step's files for {@link LoadModelProgressiveOptions.onProgress}. */
function progressOf(
  step: LoadProgress['step'],
  files: [string, { bytes: number }][],
  report: ((progress: LoadProgress) => void) | undefined,
): (name: string) => ((loaded: number) => void) | undefined {
  if (!report) return () => undefined;
  const total = files.reduce((sum, [, info]) => sum + info.bytes, 0);
  const read = new Map<string, number>();
  return (file) => (loaded) => {
    read.set(file, Math.min(loaded, files.find(([name]) => name === file)?.[1].bytes ?? loaded));
    let sum = 0;
    for (const n of read.values()) sum += n;
    report({ step, file, loaded: sum, total });
  };
}

const failure = (file: string, error: unknown): never => {
  throw new ModelFormatError(
    file,
    '(file)',
    `could not be read (${error instanceof Error ? error.message : String(error)})`,
  );
};

async function readMeta(modelJsonUrl: URL, read: ModelFileReader): Promise<ModelMeta> {
  const jsonBytes = await read(modelJsonUrl).catch((e) => failure('model.json', e));
  let raw: unknown;
  try {
    raw = JSON.parse(new TextDecoder().decode(jsonBytes));
  } catch (error) {
    throw new ModelFormatError('model.json', '(file)', `is not valid JSON (${String(error)})`);
  }
  return parseModelMeta('model.json', raw);
}

/** Reads one listed file and checks its size and (unless `verifyHashes: false`) its sha256. */
async function readFile(
  modelJsonUrl: URL,
  name: string,
  info: { bytes: number; sha256: string },
  options: LoadModelOptions,
  onBytes?: (loaded: number) => void,
): Promise<ArrayBuffer> {
  const read = options.read ?? fetchBytes;
  const bytes = await read(new URL(name, modelJsonUrl), onBytes).catch((e) => failure(name, e));
  onBytes?.(bytes.byteLength);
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
  return bytes;
}

/** The files `loadModel` reads (all, or the safetensors only with `graphs: false`) and those it skips. */
function filesToRead(meta: ModelMeta, options: LoadModelOptions) {
  const wanted = Object.entries(meta.files).filter(
    ([name]) => options.graphs !== false || name.endsWith('.safetensors'),
  );
  const skipped = new Set(Object.keys(meta.files).filter((name) => !wanted.some(([w]) => w === name)));
  return { wanted, skipped };
}

/**
 * Loads a model folder: `model.json`, then every safetensors file it lists, in parallel. Checks
 * sizes, hashes, and every tensor (see {@link AtlasModel.fromFiles}).
 * @param modelJsonUrl URL of the folder's `model.json`
 * @throws ModelFormatError naming the file and the field for anything wrong with the model
 */
export async function loadModel(modelJsonUrl: URL, options: LoadModelOptions = {}): Promise<AtlasModel> {
  const meta = await readMeta(modelJsonUrl, options.read ?? fetchBytes);
  const { wanted, skipped } = filesToRead(meta, options);
  const files = new Map<string, ArrayBuffer>();
  await Promise.all(
    wanted.map(async ([name, info]) => files.set(name, await readFile(modelJsonUrl, name, info, options))),
  );
  return AtlasModel.fromFiles(meta, files, skipped);
}

/**
 * Reads one file that `model.json` lists, alone, with the checks {@link loadModel} makes (size,
 * sha256): for an ONNX graph a `graphs: false` load left out, fetched later when a runtime wants it.
 * @param modelJsonUrl URL of the folder's `model.json`
 * @param meta the model's `model.json` (`AtlasModel.meta`)
 * @param name the file, e.g. `meta.learned.poseCorrectives.mlp`
 * @throws ModelFormatError naming the file where it is not listed, not readable or not as listed
 */
export async function loadModelFile(
  modelJsonUrl: URL,
  meta: ModelMeta,
  name: string,
  options: LoadModelOptions = {},
): Promise<ArrayBuffer> {
  const info = meta.files[name];
  if (!info) throw new ModelFormatError('model.json', `files.${name}`, 'is missing');
  return readFile(modelJsonUrl, name, info, options);
}

/**
 * Loads a model folder in two steps, so that a viewer can draw the mean body from the first ~0.6 MB
 * (gzip): `model.json` and {@link CORE_FILE} first, handed to `onCore` as {@link AtlasModel.core}; then
 * the bases and learned parts (requested once the core file is in, so that they do not share its
 * bandwidth), and the whole model as {@link loadModel} gives it.
 * @param modelJsonUrl URL of the folder's `model.json`
 * @returns the whole model
 * @throws ModelFormatError naming the file and the field; a failure after `onCore` leaves what
 *   `onCore` was given intact
 */
export async function loadModelProgressive(
  modelJsonUrl: URL,
  options: LoadModelProgressiveOptions = {},
): Promise<AtlasModel> {
  const meta = await readMeta(modelJsonUrl, options.read ?? fetchBytes);
  const { wanted, skipped } = filesToRead(meta, options);
  const coreInfo = meta.files[CORE_FILE];
  if (!coreInfo) throw new ModelFormatError('model.json', `files.${CORE_FILE}`, 'is missing');
  const coreProgress = progressOf('core', [[CORE_FILE, coreInfo]], options.onProgress);
  coreProgress(CORE_FILE)?.(0);
  const core = await readFile(modelJsonUrl, CORE_FILE, coreInfo, options, coreProgress(CORE_FILE));
  const restFiles = wanted.filter(([name]) => name !== CORE_FILE);
  const restProgress = progressOf('rest', restFiles, options.onProgress);
  if (restFiles.length > 0) restProgress(restFiles[0][0])?.(0);
  const rest = restFiles.map(
    async ([name, info]) => [name, await readFile(modelJsonUrl, name, info, options, restProgress(name))] as const,
  );
  // Settled before any await below, so that a failure of a later file is never unhandled.
  const later = Promise.all(rest);
  later.catch(() => {});
  options.onCore?.(AtlasModel.core(meta, new Map([[CORE_FILE, core]])));
  const files = new Map<string, ArrayBuffer>([[CORE_FILE, core], ...(await later)]);
  return AtlasModel.fromFiles(meta, files, skipped);
}
