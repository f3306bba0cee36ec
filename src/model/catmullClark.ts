import type { SubdivisionStencil } from './meshData';

/** A quad mesh with face-varying texture coordinates. */
export interface QuadMesh {
  /** Vertex count V. */
  vertexCount: number;
  /** `[F,4]` vertex indices per quad, counter-clockwise seen from outside. */
  quads: Uint32Array;
  /** `[F,4]` texture-coordinate indices per quad corner. */
  uvQuads: Uint32Array;
  /** `[T,2]` texture coordinates. */
  uvs: Float32Array;
}

/** One Catmull-Clark step: the finer mesh and the stencil that maps coarse to fine positions. */
export interface SubdivisionStep {
  /** The refined mesh. */
  mesh: QuadMesh;
  /** `[V+E+F] × [V]` stencil: fine position = Σ w × coarse position. */
  stencil: SubdivisionStencil;
}

/**
 * One Catmull-Clark step, exactly as `docs/model-format.md` ("Levels of detail") specifies it.
 * Vertex order of the refined mesh: the V vertex points first (so coarse vertex i keeps index i),
 * then one edge point per edge in the order edges are first met walking faces in order and corners
 * k → k+1, then one face point per face in face order. Coarse face f becomes fine faces 4f..4f+3,
 * fine face 4f+k = (vertex point of corner k, edge point k→k+1, face point, edge point k−1→k).
 * Boundary edges are cubic B-spline curves: edge point = midpoint, a vertex on a boundary edge =
 * (v_prev + 6v + v_next)/8 over its two boundary neighbours (no corner rule).
 */
export function catmullClarkStep(coarse: QuadMesh): SubdivisionStep {
  const { vertexCount: V, quads } = coarse;
  const F = quads.length / 4;
  // Edges, numbered by first appearance; each remembers its two faces (−1 where on the boundary).
  const edgeIndex = new Map<number, number>();
  const edgeVerts: number[] = [];
  const edgeFaces: number[] = [];
  const faceEdges = new Uint32Array(F * 4);
  for (let f = 0; f < F; f++) {
    for (let k = 0; k < 4; k++) {
      const a = quads[f * 4 + k];
      const b = quads[f * 4 + ((k + 1) % 4)];
      const key = Math.min(a, b) * V + Math.max(a, b);
      let e = edgeIndex.get(key);
      if (e === undefined) {
        e = edgeVerts.length / 2;
        edgeIndex.set(key, e);
        edgeVerts.push(a, b);
        edgeFaces.push(f, -1);
      } else if (edgeFaces[e * 2 + 1] === -1) {
        edgeFaces[e * 2 + 1] = f;
      } else {
        throw new Error(`catmullClarkStep: edge ${a}-${b} has more than two faces (non-manifold mesh)`);
      }
      faceEdges[f * 4 + k] = e;
    }
  }
  const E = edgeVerts.length / 2;
  const rows: Map<number, number>[] = Array.from({ length: V + E + F }, () => new Map());
  const edgeRow = (e: number) => V + e;
  const faceRow = (f: number) => V + E + f;
  const add = (row: Map<number, number>, col: number, w: number) => row.set(col, (row.get(col) ?? 0) + w);
  const addFacePoint = (row: Map<number, number>, f: number, w: number) => {
    for (let k = 0; k < 4; k++) add(row, quads[f * 4 + k], w / 4);
  };
  for (let f = 0; f < F; f++) addFacePoint(rows[faceRow(f)], f, 1);
  // Per vertex: its incident faces and edges, and its boundary neighbours.
  const vertexFaces: number[][] = Array.from({ length: V }, () => []);
  for (let f = 0; f < F; f++) for (let k = 0; k < 4; k++) vertexFaces[quads[f * 4 + k]].push(f);
  const vertexEdges: number[][] = Array.from({ length: V }, () => []);
  for (let e = 0; e < E; e++) {
    vertexEdges[edgeVerts[e * 2]].push(e);
    vertexEdges[edgeVerts[e * 2 + 1]].push(e);
  }
  for (let e = 0; e < E; e++) {
    const row = rows[edgeRow(e)];
    const [a, b] = [edgeVerts[e * 2], edgeVerts[e * 2 + 1]];
    const [f1, f2] = [edgeFaces[e * 2], edgeFaces[e * 2 + 1]];
    if (f2 === -1) {
      add(row, a, 0.5);
      add(row, b, 0.5);
    } else {
      add(row, a, 0.25);
      add(row, b, 0.25);
      addFacePoint(row, f1, 0.25);
      addFacePoint(row, f2, 0.25);
    }
  }
  for (let v = 0; v < V; v++) {
    const row = rows[v];
    const edges = vertexEdges[v];
    const boundary = edges.filter((e) => edgeFaces[e * 2 + 1] === -1);
    const other = (e: number) => (edgeVerts[e * 2] === v ? edgeVerts[e * 2 + 1] : edgeVerts[e * 2]);
    if (edges.length === 0) {
      add(row, v, 1);
    } else if (boundary.length > 0) {
      if (boundary.length !== 2) throw new Error(`catmullClarkStep: vertex ${v} has ${boundary.length} boundary edges`);
      add(row, v, 0.75);
      add(row, other(boundary[0]), 0.125);
      add(row, other(boundary[1]), 0.125);
    } else {
      // (Q + 2R + (n − 3)P) / n with Q the mean face point and R the mean edge midpoint.
      const n = edges.length;
      for (const f of vertexFaces[v]) addFacePoint(row, f, 1 / (n * vertexFaces[v].length));
      for (const e of edges) {
        add(row, v, 1 / (n * n));
        add(row, other(e), 1 / (n * n));
      }
      add(row, v, (n - 3) / n);
    }
  }
  return { stencil: toCsr(rows, V), mesh: refineTopology(coarse, faceEdges, V, F, E) };
}

function toCsr(rows: Map<number, number>[], colCount: number): SubdivisionStencil {
  const rowOffsets = new Uint32Array(rows.length + 1);
  let nnz = 0;
  for (let r = 0; r < rows.length; r++) {
    nnz += rows[r].size;
    rowOffsets[r + 1] = nnz;
  }
  const cols = new Uint32Array(nnz);
  const weights = new Float32Array(nnz);
  let k = 0;
  for (const row of rows) {
    for (const c of [...row.keys()].sort((x, y) => x - y)) {
      cols[k] = c;
      weights[k++] = row.get(c) ?? 0;
    }
  }
  return { rowCount: rows.length, colCount, rowOffsets, cols, weights };
}

function refineTopology(coarse: QuadMesh, faceEdges: Uint32Array, V: number, F: number, E: number): QuadMesh {
  const { quads, uvQuads, uvs } = coarse;
  const fine = new Uint32Array(F * 16);
  const fineUv = new Uint32Array(F * 16);
  // Texture coordinates are interpolated linearly per face (face-varying), so seams stay seams:
  // corners keep their uv, each face adds its centre, and an edge's midpoint is shared by the two
  // faces only where they share the edge's uvs.
  const T = uvs.length / 2;
  const newUvs: number[] = Array.from(uvs);
  const midpoints = new Map<number, number>();
  const uvPoint = (u: number, v: number) => {
    newUvs.push(u, v);
    return newUvs.length / 2 - 1;
  };
  const midpoint = (a: number, b: number) => {
    const key = Math.min(a, b) * T + Math.max(a, b);
    let m = midpoints.get(key);
    if (m === undefined) {
      m = uvPoint((uvs[a * 2] + uvs[b * 2]) / 2, (uvs[a * 2 + 1] + uvs[b * 2 + 1]) / 2);
      midpoints.set(key, m);
    }
    return m;
  };
  for (let f = 0; f < F; f++) {
    const c = [0, 1, 2, 3].map((k) => uvQuads[f * 4 + k]);
    const centre = uvPoint(
      (uvs[c[0] * 2] + uvs[c[1] * 2] + uvs[c[2] * 2] + uvs[c[3] * 2]) / 4,
      (uvs[c[0] * 2 + 1] + uvs[c[1] * 2 + 1] + uvs[c[2] * 2 + 1] + uvs[c[3] * 2 + 1]) / 4,
    );
    const mids = [0, 1, 2, 3].map((k) => midpoint(c[k], c[(k + 1) % 4]));
    for (let k = 0; k < 4; k++) {
      const prev = (k + 3) % 4;
      fine.set([quads[f * 4 + k], V + faceEdges[f * 4 + k], V + E + f, V + faceEdges[f * 4 + prev]], (f * 4 + k) * 4);
      fineUv.set([c[k], mids[k], centre, mids[prev]], (f * 4 + k) * 4);
    }
  }
  return { vertexCount: V + E + F, quads: fine, uvQuads: fineUv, uvs: Float32Array.from(newUvs) };
}
