/** Compressed lists of the faces around each vertex, for gathering per-vertex sums without atomics. */
export interface VertexFaces {
  /** `[V+1]` offsets into `faces`; vertex v's faces are `faces[offsets[v] .. offsets[v+1])`. */
  offsets: Uint32Array;
  /** `[Σ valence]` face indices, ascending per vertex. */
  faces: Uint32Array;
}

/**
 * Builds the faces around each vertex of a quad mesh.
 * @param quads `[F,4]` vertex indices
 * @param vertexCount V; every index must be below it
 */
export function buildVertexFaces(quads: Uint32Array, vertexCount: number): VertexFaces {
  if (quads.length % 4 !== 0) throw new Error(`buildVertexFaces: ${quads.length} indices are not whole quads`);
  const counts = new Uint32Array(vertexCount + 1);
  for (const v of quads) {
    if (v >= vertexCount) throw new Error(`buildVertexFaces: index ${v} is not below the vertex count ${vertexCount}`);
    counts[v + 1]++;
  }
  for (let v = 0; v < vertexCount; v++) counts[v + 1] += counts[v];
  const offsets = counts.slice();
  const cursor = counts.subarray(0, vertexCount).slice();
  const faces = new Uint32Array(quads.length);
  for (let f = 0; f < quads.length / 4; f++) {
    for (let k = 0; k < 4; k++) {
      const v = quads[f * 4 + k];
      // A degenerate quad that repeats a vertex counts once per corner, as its area does.
      faces[cursor[v]++] = f;
    }
  }
  return { offsets, faces };
}
