import { type Box3, type BufferAttribute, type BufferGeometry, type Material, Mesh } from 'three/webgpu';
import { CpuEvaluator } from '../kinematics/CpuEvaluator';
import type { Kinematics } from '../kinematics/Kinematics';
import type { BodyParameters, ParameterRevisions } from '../model/BodyParameters';
import type { LevelName } from '../model/lod';
import type { ModelSource } from '../model/ModelSource';
import type { BodyBackend } from './BodyBackend';
import { createBodyGeometry } from './bodyGeometry';

const NEVER: ParameterRevisions = Object.freeze({
  surface: -1,
  expression: -1,
  skeleton: -1,
  pose: -1,
  translation: -1,
});

/**
 * The CPU path of a body: the wasm reference evaluator, drawn from ordinary vertex buffers — what
 * renders where WebGPU is missing, with three.js's WebGL backend. Same geometry layout, parts and
 * materials as the GPU path; each update writes the groups that changed into wasm, evaluates and
 * uploads the level's positions and normals. A skeleton or translation edit keeps the rest shape X̃
 * (only skinning and normals rerun); surface, expression and pose edits recompute it.
 */
export class CpuBodyBackend implements BodyBackend {
  /** This is the CPU path. */
  readonly kind = 'cpu';
  /** The mesh drawn. */
  readonly mesh: Mesh<BufferGeometry, Material | Material[]>;
  /** `[J,3]` joint positions at zero parameters. */
  readonly restJointPositions: Float32Array;
  private readonly kinematics: Kinematics;
  private readonly source: ModelSource;
  private evaluator: CpuEvaluator;
  private levelName: LevelName;
  private seen: ParameterRevisions = { ...NEVER };
  private stages: readonly string[] = [];

  /**
   * @param kinematics the loaded wasm module
   * @param source the model's data (`toModelSource`)
   * @param material one material, or one per model part in `source.parts` order
   * @param level the level of detail to start at
   */
  constructor(kinematics: Kinematics, source: ModelSource, material: Material | Material[], level: LevelName) {
    const evaluator = CpuEvaluator.create(kinematics, source, level);
    this.mesh = new Mesh(
      createBodyGeometry(evaluator.levels[evaluator.levels.length - 1], level, source.parts),
      material,
    );
    this.mesh.name = 'body';
    this.mesh.frustumCulled = false;
    Object.assign(this.mesh, { isBodyMesh: true });
    this.kinematics = kinematics;
    this.source = source;
    this.evaluator = evaluator;
    this.levelName = level;
    this.restJointPositions = evaluator.rig.jointPositions.slice();
  }

  /** The level of detail drawn. */
  get level(): LevelName {
    return this.levelName;
  }

  /** Vertex count of the level drawn. */
  get vertexCount(): number {
    const levels = this.evaluator.levels;
    return levels[levels.length - 1].mesh.vertexCount;
  }

  /** `[J,3]` joint positions after the last update (a view into wasm memory). */
  get jointPositions(): Float32Array {
    return this.evaluator.rig.jointPositions;
  }

  /** `[A]` ℓ after the last update (a view into wasm memory). */
  get attributes(): Float32Array {
    return this.evaluator.rig.attributes;
  }

  /** `[J,4,4]` G after the last update, column-major (a view into wasm memory). */
  get skinningTransforms(): Float32Array {
    return this.evaluator.rig.skinningTransforms;
  }

  /** `[J,4,4]` joint world transforms after the last update, column-major (a view into wasm memory). */
  get worldTransforms(): Float32Array {
    return this.evaluator.rig.worldTransforms;
  }

  /** Never called: the CPU backend has no asynchronous stage. */
  onAsyncChange: (() => void) | null = null;

  /** The stages the last update that changed something ran. */
  get lastStages(): readonly string[] {
    return this.stages;
  }

  /** Rebuilds the evaluator at `level`; the next {@link CpuBodyBackend.update} evaluates every group. */
  setLevel(level: LevelName): void {
    if (level === this.levelName) return;
    const next = CpuEvaluator.create(this.kinematics, this.source, level);
    this.evaluator.dispose();
    this.evaluator = next;
    this.levelName = level;
    this.mesh.geometry.dispose();
    this.mesh.geometry = createBodyGeometry(next.levels[next.levels.length - 1], level, this.source.parts);
    this.seen = { ...NEVER };
  }

  /** Evaluates the groups of `params` that changed and uploads the result. */
  update(params: BodyParameters): boolean {
    const rev = params.revisions;
    const seen = this.seen;
    const changed = (group: keyof ParameterRevisions) => rev[group] !== seen[group];
    const surface = changed('surface');
    const expression = changed('expression');
    const skeleton = changed('skeleton');
    const pose = changed('pose');
    const translation = changed('translation');
    if (!surface && !expression && !skeleton && !pose && !translation) return false;
    this.evaluator.setParams({
      surface: surface ? params.surface : undefined,
      expression: expression ? params.expression : undefined,
      skeleton: skeleton ? { coefficients: params.skeleton, attributeOffsets: params.attributeOffsets } : undefined,
      pose: {
        rotations: pose ? params.rotations : undefined,
        translation: translation ? params.translation : undefined,
      },
    });
    const rest = surface || expression || pose;
    this.evaluator.evaluate({ rest });
    this.seen = { ...rev };
    const finer = this.evaluator.levels.slice(1).map((l) => `subdivide-${l.name}`);
    this.stages = rest ? ['rest', ...finer, 'skin', 'normals'] : ['skin', 'normals'];
    const map = this.evaluator.levels[this.evaluator.levels.length - 1].render.renderVertices;
    const expand = (name: 'position' | 'normal', from: Float32Array) => {
      const attribute = this.mesh.geometry.getAttribute(name) as BufferAttribute;
      const to = attribute.array as Float32Array;
      for (let i = 0; i < map.length; i++) {
        const v = map[i] * 3;
        to[i * 3] = from[v];
        to[i * 3 + 1] = from[v + 1];
        to[i * 3 + 2] = from[v + 2];
      }
      attribute.needsUpdate = true;
    };
    expand('position', this.evaluator.positions);
    expand('normal', this.evaluator.normals);
    return true;
  }

  /** The CPU evaluator runs the crate's MLP inside its wasm mesh. */
  readonly correctiveRunner = 'crate';

  /** Declines: the CPU evaluator runs the crate's MLP inside its wasm mesh and takes no outside h. */
  handCorrectivesToOrt(): boolean {
    return false;
  }

  /** Nothing to do: three.js computes the bounds of CPU vertices when it needs them. */
  setBounds(_box: Box3): void {}

  /** Frees the wasm buffers and the geometry. */
  dispose(): void {
    this.evaluator.dispose();
    this.mesh.geometry.dispose();
  }
}
