import { buildDetailLevels, type DetailLevel, LEVEL_NAMES, type LevelName } from '../model/lod';
import type { MeshSource } from '../model/ModelSource';
import { BlendPass, type GpuBlendBasis } from './BlendPass';
import { uploadBuffer } from './ComputeKernel';
import { CorrectivePass } from './CorrectivePass';
import { type GpuQuadTopology, NormalsPass } from './NormalsPass';
import { type GpuSkinInfluences, SkinningPass } from './SkinningPass';
import { type GpuStencil, SubdivisionPass } from './SubdivisionPass';

/** A level of detail on the GPU. */
export interface GpuDetailLevel {
  /** The CPU description (meshes, stencil, weights, render mesh). */
  readonly level: DetailLevel;
  /** Stencil from the previous level; `null` at the base. */
  readonly stencil: GpuStencil | null;
  /** Skin weights at this level. */
  readonly influences: GpuSkinInfluences;
  /** Topology for normals and render-vertex expansion. */
  readonly topology: GpuQuadTopology;
}

/**
 * A body model's data and kernels on one device, shared by every body of that model drawn there:
 * bases, stencils and skin weights are uploaded once, levels of detail on first use.
 */
export class BodyModelGpu<S extends MeshSource = MeshSource> {
  /** The device. */
  readonly device: GPUDevice;
  /** The model data this was built from (a whole `ModelSource` where bodies with a rig are made from it). */
  readonly source: S;
  /** Blend shapes kernel. */
  readonly blend: BlendPass;
  /** Subdivision kernel. */
  readonly subdivide: SubdivisionPass;
  /** Skinning kernel. */
  readonly skin: SkinningPass;
  /** Normals kernel. */
  readonly normals: NormalsPass;
  /** `[V,3]` template, copied into each body's `surfaced` buffer. */
  readonly template: GPUBuffer;
  /** The surface basis. */
  readonly surface: GpuBlendBasis;
  /** The expression basis, if any. */
  readonly expressions: GpuBlendBasis | null;
  /** The pose correctives' sparse stage, if the model has correctives. */
  readonly correctives: CorrectivePass | null;
  private readonly levels = new Map<LevelName, GpuDetailLevel>();
  private cpuLevels: DetailLevel[] = [];

  /** Uploads `source` to `device` and builds the kernels. */
  constructor(device: GPUDevice, source: S) {
    this.device = device;
    this.source = source;
    this.blend = new BlendPass(device);
    this.subdivide = new SubdivisionPass(device);
    this.skin = new SkinningPass(device);
    this.normals = new NormalsPass(device);
    this.template = uploadBuffer(
      device,
      'model/template',
      source.template,
      GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC,
    );
    this.surface = this.blend.uploadBasis(source.surface);
    this.expressions = source.expressions ? this.blend.uploadBasis(source.expressions) : null;
    this.correctives = source.correctives ? new CorrectivePass(device, source.correctives, this.vertexCount) : null;
  }

  /** Base vertex count V. */
  get vertexCount(): number {
    return this.source.template.length / 3;
  }

  /**
   * The levels whose data (stencil, skin weights, topology) is on the device, in the order first
   * asked for: a level is uploaded once, by the first body that evaluates it, and shared after.
   */
  get uploadedLevels(): LevelName[] {
    return [...this.levels.keys()];
  }

  /**
   * The level `name` on the device, uploaded on first use (the CPU levels up to it are built then
   * too; a `BodyEvaluator` asks for each level up to its own).
   */
  level(name: LevelName): GpuDetailLevel {
    const cached = this.levels.get(name);
    if (cached) return cached;
    const index = LEVEL_NAMES.indexOf(name);
    if (this.cpuLevels.length <= index) {
      this.cpuLevels = buildDetailLevels(this.source.baseMesh, this.source.influences, name);
    }
    const level = this.cpuLevels[index];
    const gpu: GpuDetailLevel = {
      level,
      stencil: level.stencil ? this.subdivide.uploadStencil(level.stencil) : null,
      influences: this.skin.uploadInfluences(level.influences),
      topology: this.normals.uploadTopology(level.mesh.quads, level.mesh.vertexCount, level.render.renderVertices),
    };
    this.levels.set(name, gpu);
    return gpu;
  }

  /** Frees every buffer the model holds on the device. */
  destroy(): void {
    this.template.destroy();
    this.surface.destroy();
    this.expressions?.destroy();
    this.correctives?.destroy();
    for (const l of this.levels.values()) {
      l.stencil?.destroy();
      l.influences.destroy();
      l.topology.destroy();
    }
    this.levels.clear();
  }
}
