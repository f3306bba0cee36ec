import { type BufferAttribute, type BufferGeometry, type Material, Mesh } from 'three/webgpu';
import { CpuEvaluator } from '../kinematics/CpuEvaluator';
import type { Kinematics } from '../kinematics/Kinematics';
import type { BodyParameters } from '../model/BodyParameters';
import type { LevelName } from '../model/lod';
import type { ModelSource } from '../model/ModelSource';
import { createBodyGeometry } from './bodyGeometry';

/**
 * A body evaluated on the CPU (the wasm reference evaluator) and drawn from ordinary vertex buffers:
 * what renders where WebGPU is missing, with three.js's WebGL backend. Same geometry layout, parts and
 * materials as the GPU {@link BodyMesh}; each update uploads the level's positions and normals.
 */
export class CpuBodyMesh extends Mesh<BufferGeometry, Material | Material[]> {
  /** Marks this object as a body for code that walks a scene. */
  readonly isBodyMesh = true;
  private readonly kinematics: Kinematics;
  private readonly source: ModelSource;
  private evaluator: CpuEvaluator;
  private levelName: LevelName;
  private revisions = { surface: -1, expression: -1, rig: -1 };

  /**
   * @param kinematics the loaded wasm module
   * @param source the model's data (`toModelSource`)
   * @param material one material, or one per model part in `source.parts` order
   * @param level the level of detail to start at
   */
  constructor(kinematics: Kinematics, source: ModelSource, material: Material | Material[], level: LevelName) {
    const evaluator = CpuEvaluator.create(kinematics, source, level);
    super(createBodyGeometry(evaluator.levels[evaluator.levels.length - 1], level, source.parts), material);
    this.kinematics = kinematics;
    this.source = source;
    this.evaluator = evaluator;
    this.levelName = level;
    this.name = 'body';
    this.frustumCulled = false;
  }

  /** The level of detail drawn. */
  get level(): LevelName {
    return this.levelName;
  }

  /** Vertex count of the level drawn (its subdivided mesh, before the split at texture seams). */
  get vertexCount(): number {
    const levels = this.evaluator.levels;
    return levels[levels.length - 1].mesh.vertexCount;
  }

  /** The evaluator's rig after the last update (joint positions, attributes). */
  get rig(): CpuEvaluator['rig'] {
    return this.evaluator.rig;
  }

  /** Switches the level of detail; the next {@link CpuBodyMesh.update} evaluates it. */
  setLevel(level: LevelName): void {
    if (level === this.levelName) return;
    const next = CpuEvaluator.create(this.kinematics, this.source, level);
    this.evaluator.dispose();
    this.evaluator = next;
    this.levelName = level;
    this.geometry.dispose();
    this.geometry = createBodyGeometry(next.levels[next.levels.length - 1], level, this.source.parts);
    this.revisions = { surface: -1, expression: -1, rig: -1 };
  }

  /**
   * Evaluates `params` when they changed since the last update and uploads the result.
   * @returns whether the mesh changed
   * @throws KinematicsError where the evaluator rejects the values; the mesh then keeps its last shape
   */
  update(params: BodyParameters): boolean {
    const r = params.revisions;
    const seen = this.revisions;
    if (r.surface === seen.surface && r.expression === seen.expression && r.rig === seen.rig) return false;
    this.evaluator.setParams(params.getParams());
    this.evaluator.evaluate();
    this.revisions = { ...r };
    const map = this.evaluator.levels[this.evaluator.levels.length - 1].render.renderVertices;
    const expand = (name: 'position' | 'normal', from: Float32Array) => {
      const attribute = this.geometry.getAttribute(name) as BufferAttribute;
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

  /** Frees the wasm buffers and the geometry. */
  override dispose(): void {
    this.evaluator.dispose();
    this.geometry.dispose();
  }
}
