import type { CorrectiveSizes } from '../model/ModelSource';
import { CORRECTIVE_BUFFERS, CorrectiveBufferId, MESH_BUFFERS, MeshBufferId } from './bufferIds';
import { check, type KinematicsExports } from './exports';
import type { Rig } from './Rig';
import { ARRAY_TYPE, WasmBuffer } from './WasmBuffer';

/** Sizes of one level of detail. */
export interface MeshSizes {
  /** V */
  vertexCount: number;
  /** S, surface components (0 on a finer level). */
  surfaceCount: number;
  /** E, expression components (0 on a finer level). */
  expressionCount: number;
  /** Ve, vertices the expression basis covers. */
  expressionVertexCount: number;
  /** F, quads. */
  faceCount: number;
  /** Subdivision stencil entries; 0 for the base level, > 0 for a level made from the one below. */
  stencilEntryCount: number;
}

/** Which stages follow X̃ in {@link CpuMesh.evaluate}. */
export interface EvaluateOptions {
  /** The level below, for a finer level (its last X̃ is subdivided). */
  source?: CpuMesh;
  /** Skin X̃ into positions (default true; false for a level that only feeds a finer one). */
  skin?: boolean;
  /** Compute normals of the posed mesh (default true; needs `skin`). */
  normals?: boolean;
  /**
   * Keep X̃ as the last evaluation left it (default false): after an edit of the skeleton or the
   * translation only, which X̃ does not read, skinning and normals are all that need to rerun.
   */
  keepRest?: boolean;
}

type View = Float32Array | Uint32Array | Uint8Array;

/** The arrays of a mesh's pose correctives (docs/kinematics.md, "Pose correctives"). */
export type CorrectiveArrayName = Exclude<keyof typeof CorrectiveBufferId, 'outputs'>;

/**
 * One level of detail of the CPU reference evaluator (paper eq. 1–2): the base level blends
 * X̃ = X̄ + Σβ^s S + Σβ^f F (+ pose correctives), a finer level subdivides the level below's X̃ with
 * its stencil; both skin X̃ with 8 influences and compute area-weighted quad normals. Fill the data
 * arrays once, call {@link CpuMesh.validate}, then per frame set coefficients and
 * {@link CpuMesh.evaluate}. Create with `Kinematics.createMesh`.
 */
export class CpuMesh {
  /** The sizes it was created with. */
  readonly sizes: MeshSizes;
  /** @internal the `*mut Mesh` handle */
  readonly handle: number;
  private readonly exports: KinematicsExports;
  private readonly views = new Map<MeshBufferId, WasmBuffer<View>>();
  private readonly correctiveViews = new Map<CorrectiveBufferId, WasmBuffer<Float32Array | Uint32Array>>();
  private freed = false;

  /** @internal use `Kinematics.createMesh` */
  constructor(exports: KinematicsExports, handle: number, sizes: MeshSizes) {
    this.exports = exports;
    this.handle = handle;
    this.sizes = sizes;
  }

  /** `[V,3]` template X̄ (base level). */
  get template(): Float32Array {
    return this.f32(MeshBufferId.template);
  }
  /** `[S,V,3]` surface basis, component-major. */
  get surfaceBasis(): Float32Array {
    return this.f32(MeshBufferId.surfaceBasis);
  }
  /** `[E,Ve,3]` expression basis over {@link CpuMesh.expressionIndices}. */
  get expressionBasis(): Float32Array {
    return this.f32(MeshBufferId.expressionBasis);
  }
  /** `[Ve]` vertex of each expression-basis row. */
  get expressionIndices(): Uint32Array {
    return this.view(MeshBufferId.expressionIndices) as Uint32Array;
  }
  /** `[V,8]` joint per influence (one byte). */
  get skinJoints(): Uint8Array {
    return this.view(MeshBufferId.skinJoints) as Uint8Array;
  }
  /** `[V,8]` weight per influence. */
  get skinWeights(): Float32Array {
    return this.f32(MeshBufferId.skinWeights);
  }
  /** `[F,4]` quads, counter-clockwise seen from outside (a triangle is (a, b, c, c)). */
  get faces(): Uint32Array {
    return this.view(MeshBufferId.faces) as Uint32Array;
  }
  /** `[V+1]` stencil row offsets (finer level). */
  get stencilRowOffsets(): Uint32Array {
    return this.view(MeshBufferId.stencilRowOffsets) as Uint32Array;
  }
  /** `[nnz]` coarse vertex per stencil entry (finer level). */
  get stencilCols(): Uint32Array {
    return this.view(MeshBufferId.stencilCols) as Uint32Array;
  }
  /** `[nnz]` weight per stencil entry (finer level). */
  get stencilWeights(): Float32Array {
    return this.f32(MeshBufferId.stencilWeights);
  }
  /** Input `[S]` surface coefficients β^s. */
  get surfaceCoefficients(): Float32Array {
    return this.f32(MeshBufferId.surfaceCoefficients);
  }
  /** Input `[E]` expression coefficients β^f. */
  get expressionCoefficients(): Float32Array {
    return this.f32(MeshBufferId.expressionCoefficients);
  }
  /** Output `[V,3]` X̃, before skinning. */
  get restVertices(): Float32Array {
    return this.f32(MeshBufferId.restVertices);
  }
  /** Output `[V,3]` posed vertices, metres. */
  get positions(): Float32Array {
    return this.f32(MeshBufferId.positions);
  }
  /** Output `[V,3]` unit normals of the posed mesh (+Y where no face has area). */
  get normals(): Float32Array {
    return this.f32(MeshBufferId.normals);
  }

  /**
   * Gives the base level pose correctives; fill them through {@link CpuMesh.correctiveBuffer}.
   * @param activation of the hidden layer
   */
  addCorrectives(sizes: CorrectiveSizes, activation: 'relu' | 'tanh'): void {
    const s = sizes;
    const code = this.exports.atlas_mesh_add_correctives(
      this.live(),
      s.groupCount,
      s.neighbourCount,
      s.hiddenWidth,
      s.outputWidth,
      s.vertexEntryCount,
      activation === 'relu' ? 0 : 1,
    );
    check('CpuMesh.addCorrectives', code);
    this.correctiveViews.clear();
  }

  /** A corrective array by name (`groupJoints`, `w1`, … as in docs/kinematics.md). */
  correctiveBuffer(name: CorrectiveArrayName): Float32Array | Uint32Array {
    const id = CorrectiveBufferId[name];
    let b = this.correctiveViews.get(id);
    if (!b) {
      const h = this.live();
      b = new WasmBuffer<Float32Array | Uint32Array>(
        this.exports.memory,
        ARRAY_TYPE[CORRECTIVE_BUFFERS[id].element],
        this.exports.atlas_mesh_correctives_buffer(h, id),
        this.exports.atlas_mesh_correctives_buffer_len(h, id),
      );
      this.correctiveViews.set(id, b);
    }
    return b.view;
  }

  /** Checks the filled data: every float finite, every index in range. @throws KinematicsError */
  validate(): void {
    check('CpuMesh.validate', this.exports.atlas_mesh_validate(this.live()));
  }

  /**
   * Evaluates at `rig`'s last update.
   * @throws KinematicsError on NaN coefficients, out-of-range indices, a finer level without its
   *   source; the outputs then keep their previous values
   */
  evaluate(rig: Rig, options: EvaluateOptions = {}): void {
    const skin = options.skin ?? true;
    const flags = (skin ? 1 : 0) | (skin && (options.normals ?? true) ? 2 : 0) | (options.keepRest ? 4 : 0);
    const source = options.source ? options.source.live() : 0;
    check('CpuMesh.evaluate', this.exports.atlas_mesh_evaluate(this.live(), rig.live(), source, flags));
  }

  /** Frees the mesh's wasm memory. */
  dispose(): void {
    if (this.freed) return;
    this.freed = true;
    this.exports.atlas_mesh_free(this.handle);
    this.views.clear();
    this.correctiveViews.clear();
  }

  /** @internal the handle, after checking the mesh is alive */
  live(): number {
    if (this.freed) throw new Error('CpuMesh: used after dispose()');
    return this.handle;
  }

  /** @internal byte address of buffer `id` */
  address(id: MeshBufferId): number {
    return this.exports.atlas_mesh_buffer(this.live(), id);
  }

  private f32(id: MeshBufferId): Float32Array {
    return this.view(id) as Float32Array;
  }

  private view(id: MeshBufferId): View {
    let b = this.views.get(id);
    if (!b) {
      const h = this.live();
      b = new WasmBuffer<View>(
        this.exports.memory,
        ARRAY_TYPE[MESH_BUFFERS[id].element],
        this.exports.atlas_mesh_buffer(h, id),
        this.exports.atlas_mesh_buffer_len(h, id),
      );
      this.views.set(id, b);
    }
    return b.view;
  }
}
