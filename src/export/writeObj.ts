import type { DetailLevel } from '../model/lod';

const fmt = (v: number) => {
  const s = v.toFixed(6);
  return s === '-0.000000' ? '0.000000' : s;
};

/**
 * A Wavefront OBJ text of one level's mesh: `v` and `vn` per mesh vertex, `vt` per texture coordinate
 * (OBJ's v is up, like the model's), one `f v/vt/vn` per quad, a group per model part where the level's
 * faces are split by `parts`. Micrometre precision (6 decimals of a metre).
 * @param positions `[V,3]` row-major, metres
 * @param normals `[V,3]` unit normals
 */
export function writeObj(level: DetailLevel, positions: Float32Array, normals: Float32Array, name: string): string {
  const { quads, uvQuads, uvs } = level.mesh;
  const lines: string[] = [`# ATLAS Web export: ${name}, level ${level.name}, metres, +Y up, +Z forward`, `o ${name}`];
  for (let i = 0; i < positions.length; i += 3) {
    lines.push(`v ${fmt(positions[i])} ${fmt(positions[i + 1])} ${fmt(positions[i + 2])}`);
  }
  for (let i = 0; i < uvs.length; i += 2) lines.push(`vt ${fmt(uvs[i])} ${fmt(uvs[i + 1])}`);
  for (let i = 0; i < normals.length; i += 3) {
    lines.push(`vn ${fmt(normals[i])} ${fmt(normals[i + 1])} ${fmt(normals[i + 2])}`);
  }
  for (let f = 0; f < quads.length; f += 4) {
    const corners: string[] = [];
    let last = -1;
    for (let k = 0; k < 4; k++) {
      const v = quads[f + k];
      // A triangle is stored as (a, b, c, c): write it with three corners.
      if (v === last) continue;
      last = v;
      corners.push(`${v + 1}/${uvQuads[f + k] + 1}/${v + 1}`);
    }
    lines.push(`f ${corners.join(' ')}`);
  }
  lines.push('');
  return lines.join('\n');
}
