/** Height of the slabs triangles are filed under [m]: a plane visits only its slab's triangles. */
const SLAB = 0.01;

/**
 * Horizontal plane sections of a triangle mesh: the closed loops a plane y = h cuts from it, each as
 * `[n,2]` (x, z) points interleaved, metres. A vertex counts as above the plane when y ≥ h, so a
 * plane through a vertex still cuts each edge at most once; each crossing point is named by the mesh
 * edge it lies on, which is how the loops are chained. Call {@link MeshSlicer.setPositions} after
 * each evaluation; it files the triangles by height so that a section reads only the few near it.
 */
export class MeshSlicer {
  /** `[T,3]` vertex indices of each triangle. */
  readonly triangles: Uint32Array;
  /** `[T,3]` the edge id of each triangle's edges (k, k+1 mod 3). */
  private readonly triangleEdges: Uint32Array;
  /** `[E]` each edge's two vertices. */
  private readonly edgeEnds: Uint32Array;
  /** `[E]` the section's point on each edge, valid where `edgeStamp` is the current plane's. */
  private readonly edgePoint: Int32Array;
  private readonly edgeStamp: Uint32Array;
  private stamp = 0;
  private positions: Float32Array = new Float32Array(0);
  private slabBase = 0;
  private slabStart = new Uint32Array(1);
  private slabTriangles = new Uint32Array(0);

  /** @param triangles `[T,3]` vertex indices into the positions given later */
  constructor(triangles: Uint32Array) {
    if (triangles.length % 3 !== 0) throw new Error(`MeshSlicer: ${triangles.length} indices is not [T,3]`);
    this.triangles = triangles;
    // Edge ids once, so that a section names its points by edge without hashing.
    const ids = new Map<string, number>();
    const ends: number[] = [];
    this.triangleEdges = new Uint32Array(triangles.length);
    for (let e = 0; e < triangles.length; e++) {
      const a = triangles[e];
      const b = triangles[e - (e % 3) + ((e + 1) % 3)];
      const key = a < b ? `${a},${b}` : `${b},${a}`;
      let id = ids.get(key);
      if (id === undefined) {
        id = ends.length / 2;
        ids.set(key, id);
        ends.push(a, b);
      }
      this.triangleEdges[e] = id;
    }
    this.edgeEnds = Uint32Array.from(ends);
    this.edgePoint = new Int32Array(ends.length / 2);
    this.edgeStamp = new Uint32Array(ends.length / 2);
  }

  /**
   * The triangles of quads `[F,4]` (a, b, c, d) → (a, b, c), (a, c, d), for faces
   * `faceStart .. faceStart + faceCount`; a quad stored as a triangle (a, b, c, c) gives one.
   * @returns `[T,3]` vertex indices
   */
  static trianglesOfQuads(quads: Uint32Array, faceStart = 0, faceCount = quads.length / 4): Uint32Array {
    const out: number[] = [];
    const add = (a: number, b: number, c: number) => {
      if (a !== b && b !== c && c !== a) out.push(a, b, c);
    };
    for (let f = faceStart; f < faceStart + faceCount; f++) {
      const [a, b, c, d] = [quads[f * 4], quads[f * 4 + 1], quads[f * 4 + 2], quads[f * 4 + 3]];
      add(a, b, c);
      add(a, c, d);
    }
    return Uint32Array.from(out);
  }

  /** Takes the mesh's current vertices `[V,3]` (kept by reference, not copied) and files the triangles by height. */
  setPositions(positions: Float32Array): void {
    this.positions = positions;
    const t = this.triangles;
    const T = t.length / 3;
    let low = Number.POSITIVE_INFINITY;
    let high = Number.NEGATIVE_INFINITY;
    for (let i = 0; i < t.length; i++) {
      const y = positions[t[i] * 3 + 1];
      if (!Number.isFinite(y)) throw new Error(`MeshSlicer: vertex ${t[i]} has y = ${y}`);
      low = Math.min(low, y);
      high = Math.max(high, y);
    }
    this.slabBase = low;
    const slabs = Math.floor((high - low) / SLAB) + 1;
    // Each triangle's first and last slab, then a CSR table of the triangles per slab.
    const first = new Int32Array(T);
    const last = new Int32Array(T);
    const start = new Uint32Array(slabs + 1);
    for (let i = 0; i < T; i++) {
      const y0 = positions[t[i * 3] * 3 + 1];
      const y1 = positions[t[i * 3 + 1] * 3 + 1];
      const y2 = positions[t[i * 3 + 2] * 3 + 1];
      first[i] = Math.floor((Math.min(y0, y1, y2) - low) / SLAB);
      last[i] = Math.floor((Math.max(y0, y1, y2) - low) / SLAB);
      for (let s = first[i]; s <= last[i]; s++) start[s + 1]++;
    }
    for (let s = 0; s < slabs; s++) start[s + 1] += start[s];
    const fill = start.slice(0, slabs);
    const filed = new Uint32Array(start[slabs]);
    for (let i = 0; i < T; i++) for (let s = first[i]; s <= last[i]; s++) filed[fill[s]++] = i;
    this.slabStart = start;
    this.slabTriangles = filed;
  }

  /**
   * The loops the plane y = `h` cuts from the mesh, each `[n,2]` (x, z) interleaved, in walking order.
   * An open chain (a mesh with a boundary) comes back as one too.
   */
  loops(h: number): Float64Array[] {
    const s = Math.floor((h - this.slabBase) / SLAB);
    if (s < 0 || s >= this.slabStart.length - 1) return [];
    const p = this.positions;
    const t = this.triangles;
    const stamp = ++this.stamp;
    const xs: number[] = [];
    const zs: number[] = [];
    const links: number[] = [];
    const point = (edge: number): number => {
      if (this.edgeStamp[edge] === stamp) return this.edgePoint[edge];
      const n = xs.length;
      this.edgeStamp[edge] = stamp;
      this.edgePoint[edge] = n;
      const i = this.edgeEnds[edge * 2];
      const j = this.edgeEnds[edge * 2 + 1];
      const u = (h - p[i * 3 + 1]) / (p[j * 3 + 1] - p[i * 3 + 1]);
      xs.push(p[i * 3] + u * (p[j * 3] - p[i * 3]));
      zs.push(p[i * 3 + 2] + u * (p[j * 3 + 2] - p[i * 3 + 2]));
      links.push(-1, -1);
      return n;
    };
    const link = (a: number, b: number) => {
      links[a * 2 + (links[a * 2] < 0 ? 0 : 1)] = b;
      links[b * 2 + (links[b * 2] < 0 ? 0 : 1)] = a;
    };
    for (let e = this.slabStart[s]; e < this.slabStart[s + 1]; e++) {
      const tri = this.slabTriangles[e] * 3;
      const a0 = p[t[tri] * 3 + 1] >= h;
      const a1 = p[t[tri + 1] * 3 + 1] >= h;
      const a2 = p[t[tri + 2] * 3 + 1] >= h;
      if (a0 === a1 && a1 === a2) continue;
      // Exactly two of the three edges cross: the one whose ends agree does not.
      const edges = this.triangleEdges;
      if (a0 === a1) link(point(edges[tri + 1]), point(edges[tri + 2]));
      else if (a1 === a2) link(point(edges[tri]), point(edges[tri + 2]));
      else link(point(edges[tri]), point(edges[tri + 1]));
    }
    const seen = new Uint8Array(xs.length);
    const walk = (from: number): Float64Array => {
      const out: number[] = [];
      let prev = -1;
      let cur = from;
      while (cur >= 0 && !seen[cur]) {
        seen[cur] = 1;
        out.push(xs[cur], zs[cur]);
        const next = links[cur * 2] === prev || seen[links[cur * 2]] ? links[cur * 2 + 1] : links[cur * 2];
        prev = cur;
        cur = next;
      }
      return Float64Array.from(out);
    };
    const loops: Float64Array[] = [];
    // Open chains from one of their ends first, so that none is split in two.
    for (let n = 0; n < xs.length; n++) if (!seen[n] && links[n * 2 + 1] < 0) loops.push(walk(n));
    for (let n = 0; n < xs.length; n++) if (!seen[n]) loops.push(walk(n));
    return loops;
  }
}
