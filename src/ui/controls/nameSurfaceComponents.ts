import { nameFromParts, numberRepeats, type Part } from './componentNames';

/** The mesh split into named regions, with what the naming weighs each vertex by. */
export interface SurfaceRegions {
  /** `[R]` region names, e.g. `belly`. */
  names: readonly string[];
  /** `[V]` each vertex's region, an index into `names`. */
  vertexRegion: Uint8Array;
  /** `[V]` each vertex's share of the surface area, m² (a quarter of each quad around it). */
  vertexArea: Float32Array;
  /** `[V,3]` row-major, unit outward normals of the template. */
  vertexNormal: Float32Array;
}

/** A second region at least this fraction as displaced (per area) as the first is named with it. */
const PAIR_RATIO = 0.7;
/** Of the displacement's energy, at least this much along the normals … */
const GIRTH_NORMAL_SHARE = 0.5;
/** … outward (or inward) this consistently … */
const GIRTH_CONSISTENCY = 0.5;
/**
 * … over at least this share of the surface (where the squared displacement is at least a quarter of
 * its mean) makes a component `overall girth`.
 */
const GIRTH_SPREAD = 0.5;

/**
 * Names surface PCA components by where and how their displacement field moves the mesh. A component
 * that moves most of the body (half its area or more) mostly along its normals, the same way nearly
 * everywhere, is `overall girth`; any other is named by the regions it displaces most per unit area (mean squared
 * displacement in the region against the body's), the first alone or with the second where that is at
 * least 0.7 as displaced (`belly & chest`, or `belly vs chest` where one swells as the other shrinks).
 * Repeated names are numbered, `belly (2)`.
 * @param basis `[C,V,3]` row-major, metres per unit coefficient (the model's `shape.basis`)
 * @param regions the mesh's regions and per-vertex weights
 * @returns `[C]` names, lower case, unique
 */
export function nameSurfaceComponents(basis: Float32Array, regions: SurfaceRegions): string[] {
  const { names, vertexRegion, vertexArea, vertexNormal } = regions;
  const V = vertexRegion.length;
  if (vertexArea.length !== V || vertexNormal.length !== V * 3) {
    throw new Error(
      `nameSurfaceComponents: ${V} regions, ${vertexArea.length} areas, ${vertexNormal.length / 3} normals`,
    );
  }
  if (V === 0 || basis.length % (V * 3) !== 0) {
    throw new Error(`nameSurfaceComponents: a basis of ${basis.length} values is not [C,${V},3]`);
  }
  const R = names.length;
  const regionArea = new Float64Array(R);
  let totalArea = 0;
  for (let v = 0; v < V; v++) {
    regionArea[vertexRegion[v]] += vertexArea[v];
    totalArea += vertexArea[v];
  }
  const C = basis.length / (V * 3);
  const result: string[] = [];
  for (let c = 0; c < C; c++) {
    const energy = new Float64Array(R);
    const outward = new Float64Array(R);
    const outwardAbs = new Float64Array(R);
    let total = 0;
    let normalEnergy = 0;
    for (let v = 0; v < V; v++) {
      const o = (c * V + v) * 3;
      const x = basis[o];
      const y = basis[o + 1];
      const z = basis[o + 2];
      const a = vertexArea[v];
      const e = a * (x * x + y * y + z * z);
      const n = x * vertexNormal[v * 3] + y * vertexNormal[v * 3 + 1] + z * vertexNormal[v * 3 + 2];
      const r = vertexRegion[v];
      energy[r] += e;
      outward[r] += a * n;
      outwardAbs[r] += a * Math.abs(n);
      total += e;
      normalEnergy += a * n * n;
    }
    const mean = total / totalArea;
    let movedArea = 0;
    for (let v = 0; v < V; v++) {
      const o = (c * V + v) * 3;
      const squared = basis[o] * basis[o] + basis[o + 1] * basis[o + 1] + basis[o + 2] * basis[o + 2];
      if (squared >= 0.25 * mean) movedArea += vertexArea[v];
    }
    const out = outward.reduce((s, x) => s + x, 0);
    const outAbs = outwardAbs.reduce((s, x) => s + x, 0);
    const girth =
      normalEnergy >= GIRTH_NORMAL_SHARE * total &&
      Math.abs(out) >= GIRTH_CONSISTENCY * outAbs &&
      movedArea >= GIRTH_SPREAD * totalArea;
    if (total > 0 && girth) {
      result.push('overall girth');
      continue;
    }
    const parts: Part[] = [];
    for (let r = 0; r < R; r++) {
      if (regionArea[r] <= 0) continue;
      parts.push({
        name: names[r],
        weight: mean > 0 ? energy[r] / regionArea[r] / mean : 0,
        sign: outwardAbs[r] > 0 ? outward[r] / outwardAbs[r] : 0,
      });
    }
    result.push(nameFromParts(parts, PAIR_RATIO));
  }
  return numberRepeats(result);
}
