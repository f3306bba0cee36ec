import type { CpuEvaluator } from '../../kinematics/CpuEvaluator';
import type { KeypointEvaluator } from '../../kinematics/KeypointEvaluator';
import type { Kinematics } from '../../kinematics/Kinematics';
import type { AtlasModel } from '../../model/AtlasModel';

/**
 * The face keypoints (the model's `face` set, 22 named vertices) as a function of the expression
 * coefficients β^f at a fixed body: q(β^f) = q(0) + A β^f exactly, since the expressions are linear
 * blend shapes on X̃ and skinning is linear in X̃ at a fixed pose (the correctives read the pose
 * alone). A `[N·3, E]` is Σ_e w_e Σ_m ω_vm G_{j_vm}[:3,:3] ℱ_i[v] over each keypoint's vertex entries,
 * computed here from the mesh's expression basis, skin and the rig's skinning transforms G.
 */
export class FaceExpressionModel {
  /** The face keypoint set. */
  readonly keypoints: KeypointEvaluator;
  /** Expression count E. */
  readonly expressionCount: number;
  private readonly rowOf: Map<number, number>;

  private constructor(
    private readonly evaluator: CpuEvaluator,
    keypoints: KeypointEvaluator,
    private readonly definition: { indptr: ArrayLike<number>; indices: ArrayLike<number>; weights: ArrayLike<number> },
  ) {
    this.keypoints = keypoints;
    const base = evaluator.meshes[0];
    const rows = base.expressionIndices;
    this.expressionCount = rows.length > 0 ? base.expressionBasis.length / (3 * rows.length) : 0;
    this.rowOf = new Map(Array.from(rows, (v, r) => [v, r]));
  }

  /**
   * The face set of `model` on `evaluator`'s rig and base mesh.
   * @throws Error when the model has no face keypoints or no expressions, or `evaluator` is not at the base level
   */
  static create(kinematics: Kinematics, model: AtlasModel, evaluator: CpuEvaluator): FaceExpressionModel {
    if (!model.meta.keypoints.face) throw new Error('FaceExpressionModel: the model has no face keypoint set');
    if (model.meta.expressions.length === 0) throw new Error('FaceExpressionModel: the model has no expressions');
    if (evaluator.meshes.length !== 1)
      throw new Error('FaceExpressionModel: the body must be evaluated at the base level');
    const set = model.keypointSet('face');
    const keypoints = kinematics.createKeypoints(evaluator.rig, set, evaluator.top);
    return new FaceExpressionModel(evaluator, keypoints, set);
  }

  /**
   * Linearises the face at the evaluator's last evaluation, which must be with zero expressions (the
   * caller poses the body: `BodyKeypointModel.poseRig(state, offsets, { rest: true })`).
   * @returns `q0` `[N,3]` world positions at β^f = 0, metres; `a` `[N·3, E]` row-major ∂q/∂β^f
   * @throws Error when the evaluator's expression coefficients are not zero
   */
  linearise(): { q0: Float64Array; a: Float64Array } {
    const ev = this.evaluator;
    const base = ev.meshes[0];
    if (base.expressionCoefficients.some((v) => v !== 0)) {
      throw new Error('FaceExpressionModel.linearise: evaluate the body with zero expressions first');
    }
    this.keypoints.setRestVertices(ev.rig, ev.top);
    this.keypoints.evaluate(ev.rig, false);
    const q0 = Float64Array.from(this.keypoints.positions);
    const N = this.keypoints.count;
    const E = this.expressionCount;
    const J = ev.rig.jointCount;
    const Ve = this.rowOf.size;
    const basis = base.expressionBasis;
    const joints = base.skinJoints;
    const skin = base.skinWeights;
    const G = ev.rig.skinningTransforms;
    const a = new Float64Array(3 * N * E);
    const { indptr, indices, weights } = this.definition;
    const M = new Float64Array(9);
    for (let n = 0; n < N; n++) {
      for (let e = indptr[n]; e < indptr[n + 1]; e++) {
        const v = indices[e] - J;
        const r = v >= 0 ? this.rowOf.get(v) : undefined;
        if (r === undefined) continue;
        // M = Σ_m ω_m G_m[:3,:3] (column-major 4x4 transforms).
        M.fill(0);
        for (let m = 0; m < 8; m++) {
          const w = skin[8 * v + m];
          if (w === 0) continue;
          const g = 16 * joints[8 * v + m];
          for (let row = 0; row < 3; row++)
            for (let col = 0; col < 3; col++) M[3 * row + col] += w * G[g + 4 * col + row];
        }
        const kw = weights[e];
        for (let i = 0; i < E; i++) {
          const d = 3 * (i * Ve + r);
          for (let row = 0; row < 3; row++) {
            const s = M[3 * row] * basis[d] + M[3 * row + 1] * basis[d + 1] + M[3 * row + 2] * basis[d + 2];
            a[(3 * n + row) * E + i] += kw * s;
          }
        }
      }
    }
    return { q0, a };
  }

  /** Frees the face keypoint set. */
  dispose(): void {
    this.keypoints.dispose();
  }
}
