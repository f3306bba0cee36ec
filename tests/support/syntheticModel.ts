import { catmullClarkStep, type QuadMesh } from '../../src/model/catmullClark';
import type { MeshSource } from '../../src/model/ModelSource';
import { makeRandom } from './syntheticSkin';

/** A closed quad mesh: a cube refined `steps` times, with one uv per corner. */
export function makeClosedMesh(steps: number): { mesh: QuadMesh; positions: Float32Array } {
  const cube = new Float32Array([-1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1, -1, -1, 1, 1, -1, 1, 1, 1, 1, -1, 1, 1]);
  const quads = new Uint32Array([0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 2, 3, 7, 6, 1, 2, 6, 5, 0, 4, 7, 3]);
  // Face-varying uvs: each face gets its own unit square, so every cube edge is a seam.
  const uvs = new Float32Array(6 * 4 * 2);
  const uvQuads = new Uint32Array(24);
  for (let f = 0; f < 6; f++) {
    uvs.set([f / 6, 0, (f + 1) / 6, 0, (f + 1) / 6, 1, f / 6, 1], f * 8);
    for (let k = 0; k < 4; k++) uvQuads[f * 4 + k] = f * 4 + k;
  }
  let mesh: QuadMesh = { vertexCount: 8, quads, uvQuads, uvs };
  let positions = cube;
  for (let s = 0; s < steps; s++) {
    const step = catmullClarkStep(mesh);
    const fine = new Float32Array(step.mesh.vertexCount * 3);
    for (let r = 0; r < step.stencil.rowCount; r++) {
      for (let k = step.stencil.rowOffsets[r]; k < step.stencil.rowOffsets[r + 1]; k++) {
        for (let a = 0; a < 3; a++)
          fine[r * 3 + a] += step.stencil.weights[k] * positions[step.stencil.cols[k] * 3 + a];
      }
    }
    mesh = step.mesh;
    positions = fine;
  }
  return { mesh, positions };
}

/** A small random model on a closed mesh: 6 surface and 3 expression components, 5 joints. */
export function makeSyntheticModel(seed: number): MeshSource {
  const rnd = makeRandom(seed);
  const { mesh, positions } = makeClosedMesh(2);
  const V = mesh.vertexCount;
  const surface = {
    componentCount: 6,
    rows: Uint32Array.from({ length: V }, (_, i) => i),
    basis: new Float32Array(6 * V * 3),
  };
  for (let i = 0; i < surface.basis.length; i++) surface.basis[i] = (rnd() - 0.5) * 0.05;
  const exprRows = Uint32Array.from({ length: Math.floor(V / 4) }, (_, k) => k * 4);
  const expressions = { componentCount: 3, rows: exprRows, basis: new Float32Array(3 * exprRows.length * 3) };
  for (let i = 0; i < expressions.basis.length; i++) expressions.basis[i] = (rnd() - 0.5) * 0.05;
  const joints = new Uint8Array(V * 8);
  const weights = new Float32Array(V * 8);
  for (let v = 0; v < V; v++) {
    let s = 0;
    for (let k = 0; k < 3; k++) {
      joints[v * 8 + k] = Math.floor(rnd() * 5);
      weights[v * 8 + k] = rnd();
      s += weights[v * 8 + k];
    }
    for (let k = 0; k < 3; k++) weights[v * 8 + k] /= s;
  }
  return {
    jointCount: 5,
    template: positions,
    surface,
    expressions,
    baseMesh: mesh,
    influences: { joints, weights, jointCount: 5 },
  };
}
