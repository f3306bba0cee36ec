/**
 * WGSL host-shareable layout rules (WGSL spec §"Memory Layout"), enough for our uniform and storage
 * structs: scalars, vectors, matrices, fixed arrays and nested structs. Tests use it to check that a
 * TS packing function writes exactly the bytes a WGSL struct declares.
 */

interface Layout {
  size: number;
  align: number;
}

const roundUp = (k: number, n: number) => Math.ceil(n / k) * k;

/** Splits struct members on commas outside `<...>`. */
function splitTopLevel(body: string): string[] {
  const parts: string[] = [];
  let depth = 0;
  let start = 0;
  for (let i = 0; i < body.length; i++) {
    if (body[i] === '<') depth++;
    else if (body[i] === '>') depth--;
    else if (body[i] === ',' && depth === 0) {
      parts.push(body.slice(start, i));
      start = i + 1;
    }
  }
  parts.push(body.slice(start));
  return parts;
}

/** Parses every `struct` in `source` into name → list of [field, type]. */
export function parseStructs(source: string): Map<string, [string, string][]> {
  const structs = new Map<string, [string, string][]>();
  const noComments = source.replace(/\/\/[^\n]*/g, '');
  for (const m of noComments.matchAll(/struct\s+(\w+)\s*\{([^}]*)\}/g)) {
    const fields: [string, string][] = [];
    for (const raw of splitTopLevel(m[2])) {
      const f = raw.trim().replace(/@\w+(\([^)]*\))?\s*/g, '');
      if (!f) continue;
      const colon = f.indexOf(':');
      fields.push([f.slice(0, colon).trim(), f.slice(colon + 1).trim()]);
    }
    structs.set(m[1], fields);
  }
  return structs;
}

function layoutOf(type: string, structs: Map<string, [string, string][]>): Layout {
  const t = type.replace(/\s+/g, '');
  if (/^(f32|u32|i32)$/.test(t)) return { size: 4, align: 4 };
  if (t === 'f16') return { size: 2, align: 2 };
  const vec = t.match(/^vec([234])<(\w+)>$/) ?? t.match(/^vec([234])([fiu])$/);
  if (vec) {
    const n = Number(vec[1]);
    const s = vec[2] === 'f16' || vec[2] === 'h' ? 2 : 4;
    return { size: n * s, align: (n === 3 ? 4 : n) * s };
  }
  const mat = t.match(/^mat([234])x([234])<f32>$/) ?? t.match(/^mat([234])x([234])f$/);
  if (mat) {
    const column = layoutOf(`vec${mat[2]}<f32>`, structs);
    return { size: Number(mat[1]) * roundUp(column.align, column.size), align: column.align };
  }
  const arr = t.match(/^array<(.+),(\d+)u?>$/);
  if (arr) {
    const e = layoutOf(arr[1], structs);
    return { size: Number(arr[2]) * roundUp(e.align, e.size), align: e.align };
  }
  const fields = structs.get(t);
  if (!fields) throw new Error(`wgslLayout: unknown type ${type}`);
  let offset = 0;
  let align = 1;
  for (const [, ft] of fields) {
    const l = layoutOf(ft, structs);
    offset = roundUp(l.align, offset) + l.size;
    align = Math.max(align, l.align);
  }
  return { size: roundUp(align, offset), align };
}

/** Byte size of struct `name` declared in `source`. */
export function wgslStructSize(source: string, name: string): number {
  return layoutOf(name, parseStructs(source)).size;
}
