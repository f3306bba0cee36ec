import type { Kinematics } from '../kinematics/Kinematics';
import type { AtlasModel } from '../model/AtlasModel';
import { BodyParameters, type BodyParams } from '../model/BodyParameters';
import type { LevelName } from '../model/lod';
import type { ModelSource } from '../model/ModelSource';
import { toModelSource } from '../model/toModelSource';
import { bakeBody } from './bakeBody';
import { bindAtPose } from './bindAtPose';
import { buildGltf } from './buildGltf';
import type { PoseClip } from './PoseClip';
import { addVrm, standOnGround, tPoseRotations } from './vrm';
import { writeObj } from './writeObj';

/** What the skinned exports (glTF, GLB, VRM) take. */
export interface SkinnedExportOptions {
  /** The level of detail (default `base`). */
  level?: LevelName;
  /** Joints at the body's pose, and a one-key animation `pose` of it (default false: zero pose). */
  includePose?: boolean;
  /** 4 influences per vertex (the largest, renormalised) for three.js's SkinnedMesh, or 8 (default). */
  influences?: 4 | 8;
  /** A clip to add as an animation. */
  clip?: PoseClip;
}

/** What the OBJ export takes. */
export interface ObjExportOptions {
  /** The level of detail (default `base`). */
  level?: LevelName;
  /** The body's pose (default true) or the zero pose. */
  includePose?: boolean;
}

/**
 * Writes a body's parameters as files: glTF 2.0 (GLB or `.gltf` with the buffer embedded), VRM 1.0
 * and OBJ. Each export evaluates the body once on the CPU reference evaluator (wasm), whatever backend
 * draws it, and holds nothing between exports but the model's data.
 */
export class BodyExporter {
  private readonly kinematics: Kinematics;
  private readonly model: AtlasModel;
  private readonly source: ModelSource;

  /**
   * @param kinematics the loaded wasm module
   * @param model the body's model (`body.model`)
   */
  constructor(kinematics: Kinematics, model: AtlasModel) {
    this.kinematics = kinematics;
    this.model = model;
    this.source = toModelSource(model);
  }

  /** A binary glTF (`.glb`) of the body: skinned mesh, named joints, expressions as morph targets. */
  toGlb(params: BodyParams, options: SkinnedExportOptions = {}): Uint8Array {
    const doc = this.document(params, options, false);
    return doc.writer.toGlb(doc.json);
  }

  /** The same as {@link BodyExporter.toGlb} as a `.gltf` JSON text with the buffer embedded (base64). */
  toGltf(params: BodyParams, options: SkinnedExportOptions = {}): string {
    const doc = this.document(params, options, false);
    return doc.writer.toGltf(doc.json);
  }

  /**
   * A VRM 1.0 file (GLB with `VRMC_vrm`): the body in a T-pose (VRM's rest) standing on Y = 0, humanoid bones, the
   * ARKit expressions bound to VRM's presets, the model's CC0 terms in its meta. The current pose is
   * not part of a VRM: avatar platforms pose the humanoid themselves.
   */
  toVrm(params: BodyParams, options: Omit<SkinnedExportOptions, 'includePose'> = {}): Uint8Array {
    this.check(params);
    const meta = this.model.meta;
    const rotations = tPoseRotations(
      this.kinematics,
      this.source,
      params,
      meta.joints.map((j) => j.name),
    );
    const baked = bakeBody(this.kinematics, this.source, params, {
      level: options.level,
      pose: { rotations, translation: [0, 0, 0] },
      bakeExpression: true,
      unlimited: true,
      clip: options.clip,
    });
    standOnGround(baked);
    bindAtPose(baked);
    const doc = buildGltf(baked, {
      jointNames: meta.joints.map((j) => j.name),
      expressionNames: meta.expressions,
      parts: this.source.parts,
      influences: options.influences ?? 8,
      name: meta.name,
    });
    addVrm(
      doc,
      baked,
      meta.joints.map((j) => j.name),
      meta.expressions,
      meta.name,
      meta.provenance,
    );
    return doc.writer.toGlb(doc.json);
  }

  /** A Wavefront OBJ of the posed mesh: positions, normals and the model's UVs, quads as faces. */
  toObj(params: BodyParams, options: ObjExportOptions = {}): string {
    this.check(params);
    const baked = bakeBody(this.kinematics, this.source, params, {
      level: options.level,
      pose: options.includePose === false ? 'rest' : 'current',
      bakeExpression: true,
    });
    return writeObj(baked.level, baked.posed, baked.posedNormals, this.model.meta.name);
  }

  /** The parameters checked as the body checks them. @throws ParameterError naming the bad one */
  private check(params: BodyParams): void {
    new BodyParameters(this.model.meta).setParams(params);
  }

  private document(params: BodyParams, options: SkinnedExportOptions, bakeExpression: boolean) {
    this.check(params);
    const meta = this.model.meta;
    const baked = bakeBody(this.kinematics, this.source, params, {
      level: options.level,
      pose: options.includePose ? 'current' : 'rest',
      bakeExpression,
      clip: options.clip,
    });
    return buildGltf(baked, {
      jointNames: meta.joints.map((j) => j.name),
      expressionNames: meta.expressions,
      parts: this.source.parts,
      influences: options.influences ?? 8,
      poseAnimation: options.includePose,
      name: meta.name,
    });
  }
}
