import type { BodyParameters } from './BodyParameters';
import { StateError } from './StateError';

/**
 * A copy of every parameter group of one body, as float32 (the very bits `BodyParameters` holds), so that
 * putting it back restores the body exactly.
 */
export interface ParameterSnapshot {
  /** `[S]` surface coefficients β^s. */
  surface: Float32Array;
  /** `[K]` skeleton PCA coefficients β^k. */
  skeleton: Float32Array;
  /** `[A]` attribute offsets δℓ (log2 scale or metres, per attribute). */
  attributeOffsets: Float32Array;
  /** `[E]` expression coefficients β^f. */
  expression: Float32Array;
  /** `[J,3]` row-major XYZ Euler angles θ per joint, radians. */
  rotations: Float32Array;
  /** `[3]` root translation τ, metres. */
  translation: Float32Array;
}

/** The groups of a {@link ParameterSnapshot}, in the order links and files store them. */
export const SNAPSHOT_GROUPS = [
  'surface',
  'skeleton',
  'attributeOffsets',
  'expression',
  'rotations',
  'translation',
] as const satisfies readonly (keyof ParameterSnapshot)[];

/** One group's name. */
export type SnapshotGroup = (typeof SNAPSHOT_GROUPS)[number];

/** The length of each group for a model: `{ surface: S, …, rotations: 3J, translation: 3 }`. */
export type SnapshotSizes = Record<SnapshotGroup, number>;

/** The group lengths of `params`' model. */
export function snapshotSizes(params: BodyParameters): SnapshotSizes {
  return {
    surface: params.surface.length,
    skeleton: params.skeleton.length,
    attributeOffsets: params.attributeOffsets.length,
    expression: params.expression.length,
    rotations: params.rotations.length,
    translation: params.translation.length,
  };
}

/** A zero snapshot (the template in its rest pose) of the given sizes. */
export function zeroSnapshot(sizes: SnapshotSizes): ParameterSnapshot {
  return {
    surface: new Float32Array(sizes.surface),
    skeleton: new Float32Array(sizes.skeleton),
    attributeOffsets: new Float32Array(sizes.attributeOffsets),
    expression: new Float32Array(sizes.expression),
    rotations: new Float32Array(sizes.rotations),
    translation: new Float32Array(sizes.translation),
  };
}

/** A copy of `params`' current values. */
export function takeSnapshot(params: BodyParameters): ParameterSnapshot {
  return {
    surface: params.surface.slice(),
    skeleton: params.skeleton.slice(),
    attributeOffsets: params.attributeOffsets.slice(),
    expression: params.expression.slice(),
    rotations: params.rotations.slice(),
    translation: params.translation.slice(),
  };
}

/**
 * Puts `snapshot` back into `params`, bit for bit, bumping every group's revision. Checks the lengths
 * and values first (through `setParams`), so that a bad snapshot changes nothing.
 * @throws StateError when a group's length is not the model's; ParameterError on a non-finite value
 */
export function applySnapshot(params: BodyParameters, snapshot: ParameterSnapshot): void {
  const sizes = snapshotSizes(params);
  for (const group of SNAPSHOT_GROUPS) {
    if (snapshot[group].length !== sizes[group]) {
      throw new StateError(group, `${snapshot[group].length} values, the model has ${sizes[group]}`);
    }
  }
  params.setParams({
    surface: snapshot.surface,
    skeleton: { coefficients: snapshot.skeleton, attributeOffsets: snapshot.attributeOffsets },
    pose: { rotations: snapshot.rotations, translation: snapshot.translation },
    expression: snapshot.expression,
  });
}

/** Whether two snapshots hold the same bits in every group (so `-0` differs from `0`, as it would in a link). */
export function snapshotsEqual(a: ParameterSnapshot, b: ParameterSnapshot): boolean {
  for (const group of SNAPSHOT_GROUPS) {
    const x = new Uint32Array(a[group].buffer, a[group].byteOffset, a[group].length);
    const y = new Uint32Array(b[group].buffer, b[group].byteOffset, b[group].length);
    if (x.length !== y.length) return false;
    for (let i = 0; i < x.length; i++) if (x[i] !== y[i]) return false;
  }
  return true;
}
