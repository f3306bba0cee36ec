import { readFile } from 'node:fs/promises';
import type { ModelFileReader } from '../../src/model/loadModel';

/** The default model's `model.json` on disk. */
export const DEFAULT_MODEL_JSON = new URL('../../public/models/default/model.json', import.meta.url);

/** Reads model files from disk, optionally replacing some with other bytes (corruption tests). */
export function diskReader(replace: Record<string, (bytes: ArrayBuffer) => ArrayBuffer> = {}): ModelFileReader {
  return async (url) => {
    const b = await readFile(url);
    const bytes = b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength) as ArrayBuffer;
    const name = url.pathname.split('/').pop() ?? '';
    return replace[name] ? replace[name](bytes) : bytes;
  };
}

/** Edits `model.json` as an object. */
export function editJson(edit: (m: Record<string, unknown>) => void): (bytes: ArrayBuffer) => ArrayBuffer {
  return (bytes) => {
    const m = JSON.parse(new TextDecoder().decode(bytes));
    edit(m);
    return new TextEncoder().encode(JSON.stringify(m)).buffer as ArrayBuffer;
  };
}
