/**
 * `[V,3]` unit vertex normals of a quad mesh, each the sum of its quads' area vectors (half the cross
 * product of the diagonals, as the evaluators' normal stage does), +Y where no face has area.
 * @param positions `[V,3]` row-major vertex positions
 * @param quads `[F,4]` vertex indices per quad, counter-clockwise seen from outside
 */
export function restNormals(positions: Float32Array, quads: Uint32Array): Float32Array {
  const n = new Float64Array(positions.length);
  const p = positions;
  for (let f = 0; f < quads.length; f += 4) {
    const [a, b, c, d] = [quads[f] * 3, quads[f + 1] * 3, quads[f + 2] * 3, quads[f + 3] * 3];
    const u = [p[c] - p[a], p[c + 1] - p[a + 1], p[c + 2] - p[a + 2]];
    const v = [p[d] - p[b], p[d + 1] - p[b + 1], p[d + 2] - p[b + 2]];
    const x = u[1] * v[2] - u[2] * v[1];
    const y = u[2] * v[0] - u[0] * v[2];
    const z = u[0] * v[1] - u[1] * v[0];
    for (const k of [a, b, c, d]) {
      n[k] += x;
      n[k + 1] += y;
      n[k + 2] += z;
    }
  }
  const out = new Float32Array(positions.length);
  for (let i = 0; i < n.length; i += 3) {
    const len = Math.hypot(n[i], n[i + 1], n[i + 2]);
    if (len > 0) {
      out[i] = n[i] / len;
      out[i + 1] = n[i + 1] / len;
      out[i + 2] = n[i + 2] / len;
    } else out[i + 1] = 1;
  }
  return out;
}
