import { ModelFormatError } from './safetensors';

/** A JSON object as parsed. */
export type Json = Record<string, unknown>;

/** `v` as an object, or a {@link ModelFormatError} naming `file` and `field`. */
export function obj(file: string, field: string, v: unknown): Json {
  if (v === null || typeof v !== 'object' || Array.isArray(v))
    throw new ModelFormatError(file, field, 'must be an object');
  return v as Json;
}

/** `v` as an integer ≥ `min`. */
export function int(file: string, field: string, v: unknown, min = 0): number {
  if (typeof v !== 'number' || !Number.isInteger(v) || v < min) {
    throw new ModelFormatError(file, field, `must be an integer ≥ ${min}, got ${JSON.stringify(v)}`);
  }
  return v;
}

/** `v` as a finite number. */
export function num(file: string, field: string, v: unknown): number {
  if (typeof v !== 'number' || !Number.isFinite(v))
    throw new ModelFormatError(file, field, `must be a finite number, got ${JSON.stringify(v)}`);
  return v;
}

/** `v` as a string. */
export function str(file: string, field: string, v: unknown): string {
  if (typeof v !== 'string') throw new ModelFormatError(file, field, `must be a string, got ${JSON.stringify(v)}`);
  return v;
}

/** `v` as an array. */
export function arr(file: string, field: string, v: unknown): unknown[] {
  if (!Array.isArray(v)) throw new ModelFormatError(file, field, 'must be an array');
  return v;
}

/** `v` as an array of joint indices below `J`. */
export function joints(file: string, field: string, v: unknown, J: number): number[] {
  return arr(file, field, v).map((j, i) => {
    const k = int(file, `${field}[${i}]`, j);
    if (k >= J) throw new ModelFormatError(file, `${field}[${i}]`, `${k} is not a joint`);
    return k;
  });
}

/** `v` as the name of a file that `files` lists. */
export function listedFile(file: string, field: string, v: unknown, files: Json): string {
  const name = str(file, field, v);
  if (!(name in files)) throw new ModelFormatError(file, field, `${name} is not listed in files`);
  return name;
}

/** `names`, where no name appears twice (sliders and parameters are addressed by name). */
export function unique(file: string, field: string, names: string[]): string[] {
  const seen = new Set<string>();
  names.forEach((n, i) => {
    if (seen.has(n)) throw new ModelFormatError(file, `${field}[${i}]`, `${JSON.stringify(n)} appears twice`);
    seen.add(n);
  });
  return names;
}
