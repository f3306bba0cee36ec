/**
 * Rasterises a projected mesh into a binary mask: every pixel whose centre lies inside (or on an edge
 * of) one of its triangles, either winding, is 1. Quads `(a, b, c, d)` are split into (a, b, c) and
 * (a, c, d); a triangle stored as a quad `(a, b, c, c)` gives one.
 * @param uv `[V,2]` row-major projected vertices, pixels (origin top-left, v down)
 * @param faces `[F,4]` row-major vertex indices
 * @param out optional `[H,W]` row-major to fill (cleared first)
 * @returns `[H,W]` row-major, 1 = covered
 * @throws Error when a face names a vertex that `uv` does not have
 */
export function rasteriseMesh(
  uv: ArrayLike<number>,
  faces: ArrayLike<number>,
  width: number,
  height: number,
  out: Uint8Array = new Uint8Array(width * height),
): Uint8Array {
  out.fill(0);
  const V = uv.length / 2;
  const triangle = (a: number, b: number, c: number) => {
    if (a >= V || b >= V || c >= V) throw new Error(`rasteriseMesh: a face names vertex ${Math.max(a, b, c)} of ${V}`);
    const [ax, ay, bx, by, cx, cy] = [uv[2 * a], uv[2 * a + 1], uv[2 * b], uv[2 * b + 1], uv[2 * c], uv[2 * c + 1]];
    const area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    if (area === 0 || !Number.isFinite(area)) return;
    const s = area > 0 ? 1 : -1;
    const x0 = Math.max(0, Math.floor(Math.min(ax, bx, cx) - 0.5));
    const x1 = Math.min(width - 1, Math.ceil(Math.max(ax, bx, cx) - 0.5));
    const y0 = Math.max(0, Math.floor(Math.min(ay, by, cy) - 0.5));
    const y1 = Math.min(height - 1, Math.ceil(Math.max(ay, by, cy) - 0.5));
    for (let y = y0; y <= y1; y++) {
      const py = y + 0.5;
      for (let x = x0; x <= x1; x++) {
        const px = x + 0.5;
        const w0 = s * ((bx - ax) * (py - ay) - (by - ay) * (px - ax));
        const w1 = s * ((cx - bx) * (py - by) - (cy - by) * (px - bx));
        const w2 = s * ((ax - cx) * (py - cy) - (ay - cy) * (px - cx));
        if (w0 >= 0 && w1 >= 0 && w2 >= 0) out[y * width + x] = 1;
      }
    }
  };
  for (let f = 0; f < faces.length; f += 4) {
    const [a, b, c, d] = [faces[f], faces[f + 1], faces[f + 2], faces[f + 3]];
    triangle(a, b, c);
    if (d !== c) triangle(a, c, d);
  }
  return out;
}
