import type { BodyParams } from '../model/BodyParameters';
import { buildDetailLevels, type DetailLevel, type LevelName } from '../model/lod';
import { CORRECTIVE_ARRAYS, type ModelSource } from '../model/ModelSource';
import { createLimitedRig } from './BodyRig';
import type { CpuMesh } from './CpuMesh';
import type { Kinematics } from './Kinematics';
import type { Rig } from './Rig';

function assign(target: Float32Array, values: ArrayLike<number> | undefined, what: string): void {
  if (!values) return;
  if (values.length > target.length)
    throw new Error(`CpuEvaluator: ${values.length} ${what}, the model has ${target.length}`);
  target.fill(0);
  target.set(values);
}

/**
 * The CPU reference evaluator of the whole model at one level of detail (paper eq. 1–2): blend shapes
 * at the base, subdivision to the level, 8-influence LBS and area-weighted normals, in wasm. It is what
 * the GPU path is tested against and what renders where WebGPU is missing. Allocates its wasm buffers
 * once; {@link CpuEvaluator.evaluate} allocates nothing.
 */
export class CpuEvaluator {
  /** The rig (write pose and skeleton inputs here, or through {@link CpuEvaluator.setParams}). */
  readonly rig: Rig;
  /** Levels base .. the evaluated one, as the lead's `buildDetailLevels` makes them. */
  readonly levels: readonly DetailLevel[];
  /** One wasm mesh per level; the last is the evaluated one. */
  readonly meshes: readonly CpuMesh[];

  private constructor(rig: Rig, levels: DetailLevel[], meshes: CpuMesh[]) {
    this.rig = rig;
    this.levels = levels;
    this.meshes = meshes;
  }

  /**
   * Copies the model into wasm memory for levels base .. `levelName`.
   * @throws KinematicsError or Error for inconsistent model data
   */
  static create(kinematics: Kinematics, source: ModelSource, levelName: LevelName = 'base'): CpuEvaluator {
    const V = source.template.length / 3;
    const rows = source.surface.rows;
    if (rows.length !== V || rows.some((r, i) => r !== i)) {
      throw new Error('CpuEvaluator: the surface basis must cover every vertex in order');
    }
    const rig = createLimitedRig(kinematics, source);
    const levels = buildDetailLevels(source.baseMesh, source.influences, levelName);
    const meshes: CpuMesh[] = [];
    try {
      levels.forEach((level, l) => {
        const expressions = l === 0 ? source.expressions : null;
        const mesh = kinematics.createMesh({
          vertexCount: level.mesh.vertexCount,
          surfaceCount: l === 0 ? source.surface.componentCount : 0,
          expressionCount: expressions?.componentCount ?? 0,
          expressionVertexCount: expressions?.rows.length ?? 0,
          faceCount: level.mesh.quads.length / 4,
          stencilEntryCount: level.stencil?.cols.length ?? 0,
        });
        meshes.push(mesh);
        const correctives = l === 0 ? source.correctives : undefined;
        if (correctives) {
          mesh.addCorrectives(correctives.sizes, correctives.activation);
          for (const name of CORRECTIVE_ARRAYS) mesh.correctiveBuffer(name).set(correctives[name]);
        }
        if (l === 0) {
          mesh.template.set(source.template);
          mesh.surfaceBasis.set(source.surface.basis);
          if (expressions) {
            mesh.expressionBasis.set(expressions.basis);
            mesh.expressionIndices.set(expressions.rows);
          }
        } else if (level.stencil) {
          mesh.stencilRowOffsets.set(level.stencil.rowOffsets);
          mesh.stencilCols.set(level.stencil.cols);
          mesh.stencilWeights.set(level.stencil.weights);
        }
        mesh.skinJoints.set(level.influences.joints);
        mesh.skinWeights.set(level.influences.weights);
        mesh.faces.set(level.mesh.quads);
        mesh.validate();
      });
    } catch (error) {
      for (const m of meshes) m.dispose();
      rig.dispose();
      throw error;
    }
    const evaluator = new CpuEvaluator(rig, levels, meshes);
    evaluator.evaluate();
    return evaluator;
  }

  /** The evaluated level's mesh. */
  get top(): CpuMesh {
    return this.meshes[this.meshes.length - 1];
  }

  /** Writes the given parameter groups into the wasm inputs (see {@link BodyParams}). */
  setParams(p: BodyParams): void {
    const base = this.meshes[0];
    assign(base.surfaceCoefficients, p.surface, 'surface coefficients');
    assign(base.expressionCoefficients, p.expression, 'expression coefficients');
    assign(this.rig.skeletonCoefficients, p.skeleton?.coefficients, 'skeleton coefficients');
    assign(this.rig.attributeOffsets, p.skeleton?.attributeOffsets, 'attribute offsets');
    assign(this.rig.rotations, p.pose?.rotations, 'rotation angles');
    assign(this.rig.translation, p.pose?.translation, 'translation components');
  }

  /**
   * FK, then every level in order: the base blends (and only passes X̃ on when finer levels follow),
   * finer levels subdivide, the top one skins and computes normals. With `rest: false` the levels keep
   * X̃ as the last evaluation left it and only the top one skins: right after an edit of the skeleton
   * or the translation alone, which X̃ does not read.
   * @returns values clamped to their limits
   * @throws KinematicsError on NaN/∞ parameters; outputs then keep their previous values
   */
  evaluate(stages: { rest?: boolean } = {}): number {
    const clamped = this.rig.update();
    const top = this.meshes.length - 1;
    if (stages.rest === false) {
      this.meshes[top].evaluate(this.rig, { source: top > 0 ? this.meshes[top - 1] : undefined, keepRest: true });
      return clamped;
    }
    this.meshes.forEach((mesh, l) => {
      mesh.evaluate(this.rig, { source: l > 0 ? this.meshes[l - 1] : undefined, skin: l === top });
    });
    return clamped;
  }

  /** `[V,3]` posed vertices of the evaluated level (a view into wasm memory). */
  get positions(): Float32Array {
    return this.top.positions;
  }

  /** `[V,3]` unit normals of the evaluated level. */
  get normals(): Float32Array {
    return this.top.normals;
  }

  /** Frees every wasm buffer. */
  dispose(): void {
    for (const m of this.meshes) m.dispose();
    this.rig.dispose();
  }
}
