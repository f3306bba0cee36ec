import { CORRECTIVE_ARRAYS, type CorrectiveSet } from '../model/ModelSource';
import { CORRECTIVE_BUFFERS, CorrectiveBufferId } from './bufferIds';
import { check, type KinematicsExports } from './exports';
import type { Rig } from './Rig';
import { ARRAY_TYPE, WasmBuffer } from './WasmBuffer';

/**
 * The MLP stage of the sparse non-linear pose correctives (paper §3.3) in wasm: h_g for every group
 * from the rig's pose features, for the GPU pass that applies the sparse P_j itself. The same weights
 * and code as the CPU evaluator's correctives. Create with `Kinematics.createCorrectiveMlp`.
 */
export class CorrectiveMlp {
  /** Groups G. */
  readonly groupCount: number;
  /** Output width C. */
  readonly outputWidth: number;
  private readonly exports: KinematicsExports;
  private readonly handle: number;
  private readonly out: WasmBuffer<Float32Array>;
  private freed = false;

  /** @internal use `Kinematics.createCorrectiveMlp` */
  constructor(exports: KinematicsExports, handle: number, set: CorrectiveSet) {
    this.exports = exports;
    this.handle = handle;
    this.groupCount = set.sizes.groupCount;
    this.outputWidth = set.sizes.outputWidth;
    for (const name of CORRECTIVE_ARRAYS) {
      const id = CorrectiveBufferId[name];
      const { element, shape } = CORRECTIVE_BUFFERS[id];
      const len = exports.atlas_correctives_buffer_len(handle, id);
      if (len !== set[name].length)
        throw new Error(`CorrectiveMlp: ${name} ${shape} has ${set[name].length} values, expected ${len}`);
      new ARRAY_TYPE[element](exports.memory.buffer, exports.atlas_correctives_buffer(handle, id), len).set(set[name]);
    }
    const id = CorrectiveBufferId.outputs;
    this.out = new WasmBuffer(
      exports.memory,
      Float32Array,
      exports.atlas_correctives_buffer(handle, id),
      exports.atlas_correctives_buffer_len(handle, id),
    );
  }

  /** Output `[G,C]` h_g per group after {@link CorrectiveMlp.evaluate} (a view into wasm memory). */
  get outputs(): Float32Array {
    return this.out.view;
  }

  /** h_g for every group at `rig`'s last update. @throws KinematicsError for tables that do not fit the rig */
  evaluate(rig: Rig): void {
    if (this.freed) throw new Error('CorrectiveMlp: used after dispose()');
    check('CorrectiveMlp.evaluate', this.exports.atlas_correctives_evaluate_mlp(this.handle, rig.live()));
  }

  /** Frees the wasm memory. */
  dispose(): void {
    if (this.freed) return;
    this.freed = true;
    this.exports.atlas_correctives_free(this.handle);
  }
}
