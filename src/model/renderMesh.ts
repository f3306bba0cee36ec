import type { QuadMesh } from './catmullClark';

/** What the renderer draws for a quad mesh: vertices split at texture seams, and triangles. */
export interface RenderMesh {
  /** `[R]` mesh vertex of each render vertex (R ≥ V: seams duplicate vertices). */
  renderVertices: Uint32Array;
  /** `[R,2]` texture coordinates per render vertex. */
  uvs: Float32Array;
  /** `[F*6]` triangle indices into render vertices: quad (a,b,c,d) → (a,b,c), (a,c,d). */
  index: Uint32Array;
}

/**
 * Splits a quad mesh's vertices where their texture coordinates differ and triangulates its quads.
 * Render vertices are numbered in order of first use, walking faces and corners in order.
 */
export function buildRenderMesh(mesh: QuadMesh): RenderMesh {
  const { quads, uvQuads, uvs } = mesh;
  const T = uvs.length / 2;
  const ids = new Map<number, number>();
  const renderVertices: number[] = [];
  const renderUvs: number[] = [];
  const corner = new Uint32Array(quads.length);
  for (let i = 0; i < quads.length; i++) {
    const key = quads[i] * T + uvQuads[i];
    let r = ids.get(key);
    if (r === undefined) {
      r = renderVertices.length;
      ids.set(key, r);
      renderVertices.push(quads[i]);
      renderUvs.push(uvs[uvQuads[i] * 2], uvs[uvQuads[i] * 2 + 1]);
    }
    corner[i] = r;
  }
  const index = new Uint32Array((quads.length / 4) * 6);
  for (let f = 0; f < quads.length / 4; f++) {
    const [a, b, c, d] = corner.subarray(f * 4, f * 4 + 4);
    index.set([a, b, c, a, c, d], f * 6);
  }
  return { renderVertices: Uint32Array.from(renderVertices), uvs: Float32Array.from(renderUvs), index };
}
