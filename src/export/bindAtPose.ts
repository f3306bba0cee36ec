import { invertAffine, multiply } from './affine';
import type { BakedBody } from './bakeBody';

/**
 * Rebinds a baked body at its baked pose: the file's vertices become the evaluator's posed vertices and
 * each inverse bind matrix the inverse of its joint's world transform there, so that skinning the file
 * at rest is the identity for every vertex, whatever number of influences a reader skins with. A VRM
 * needs this: its rest is the avatar runtimes' T-pose, and three.js and Unity skin 4 influences (of 8)
 * — bound to the template skeleton, three-vrm's mesh at rest lay 14.7 mm from the body.
 *
 * Each expression's offsets are carried to the posed frame by its vertex's blended skinning transform
 * (the linear part of Σ w_j·T_j·IBM_j): LBS is linear in the rest vertices, so a morph target added to
 * the posed vertices moves them as the same offset added before skinning does.
 * The body's pose-dependent correctives stay those of the baked pose.
 */
export function bindAtPose(baked: BakedBody): void {
  const { joints, weights } = baked.level.influences;
  const J = baked.parents.length;
  const V = baked.rest.length / 3;
  const skinning = new Float64Array(J * 16);
  for (let j = 0; j < J; j++) {
    skinning.set(
      multiply(baked.world.subarray(j * 16, j * 16 + 16), baked.inverseBind.subarray(j * 16, j * 16 + 16)),
      j * 16,
    );
  }
  // `[V,9]` column-major 3×3 blended linear parts, only for the vertices an expression moves.
  const linear = new Map<number, Float64Array>();
  const blended = (v: number) => {
    let m = linear.get(v);
    if (m) return m;
    m = new Float64Array(9);
    for (let k = 0; k < 8; k++) {
      const w = weights[v * 8 + k];
      if (w === 0) continue;
      const at = joints[v * 8 + k] * 16;
      for (let c = 0; c < 3; c++) for (let r = 0; r < 3; r++) m[c * 3 + r] += w * skinning[at + c * 4 + r];
    }
    linear.set(v, m);
    return m;
  };
  for (const e of baked.expressions) {
    e.rows.forEach((v, i) => {
      if (v >= V) throw new Error(`export: expression row ${v} past the mesh's ${V} vertices`);
      const m = blended(v);
      const [x, y, z] = [e.deltas[i * 3], e.deltas[i * 3 + 1], e.deltas[i * 3 + 2]];
      for (let r = 0; r < 3; r++) e.deltas[i * 3 + r] = m[r] * x + m[3 + r] * y + m[6 + r] * z;
    });
  }
  baked.rest = baked.posed.slice();
  for (let j = 0; j < J; j++) {
    baked.inverseBind.set(invertAffine(baked.world.subarray(j * 16, j * 16 + 16)), j * 16);
  }
}
