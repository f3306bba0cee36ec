import type { BodyMeasurer, LengthMeasure, MeasuredParameters } from './BodyMeasurer';

/**
 * The bone lengths each "Set … to" moves, as groups that move together (a left/right pair by the same
 * amount, so that a symmetric body stays symmetric). Only lengths along the measure: stature the
 * spine, neck and legs; inseam the legs; arm span the upper and lower arms. No group widens the body,
 * so the shoulder width and the girths stay as they were (docs/measurements.md, "Set to").
 */
export const SOLVE_GROUPS: Readonly<Record<LengthMeasure, readonly (readonly string[])[]>> = {
  stature: [
    ['length.spine.lower'],
    ['length.spine.middle'],
    ['length.spine.upper'],
    ['length.spine.chest'],
    ['length.neck.offset'],
    ['length.neck.lower'],
    ['length.neck.middle'],
    ['length.neck.upper'],
    ['length.upperleg.L', 'length.upperleg.R'],
    ['length.lowerleg.L', 'length.lowerleg.R'],
  ],
  inseam: [
    ['length.upperleg.L', 'length.upperleg.R'],
    ['length.lowerleg.L', 'length.lowerleg.R'],
  ],
  armSpan: [
    ['length.upperarm.L', 'length.upperarm.R'],
    ['length.lowerarm.L', 'length.lowerarm.R'],
  ],
};

/** Stop when the measure is this close [m] to its target. */
export const SOLVE_TOLERANCE = 1e-5;
/** Finite-difference step [m] of a bone length for the measure's derivative. */
const STEP = 1e-3;
const MAX_ITERATIONS = 20;

/** What {@link solveLength} found. */
export interface LengthSolution {
  /** `[A]` the new attribute offsets δℓ (set them with `BodyParameters.setParams`). */
  attributeOffsets: Float32Array;
  /** The measure [m] the new offsets give. */
  value: number;
  /** Whether `value` is within {@link SOLVE_TOLERANCE} of the target. */
  reached: boolean;
  /** Gauss–Newton steps taken. */
  iterations: number;
}

/**
 * Finds attribute offsets δℓ that give the body `p` the length `name` = `target` [m], moving only the
 * bone lengths of {@link SOLVE_GROUPS}, each inside its attribute range (the crate clamps ℓ to it).
 * Gauss–Newton on the groups' shifts: each step is the least change, in units of each group's range,
 * that the measure's finite-difference derivative says reaches the target; a group at its limit in the
 * direction needed drops out. Where no group can move further it stops and says `reached: false`, with
 * the nearest value it got to. The surface and the skeleton coefficients β^k are never changed.
 * @param names `[A]` the model's attribute names, in order
 * @throws RangeError for a target that is not a positive finite number; Error for a model without
 *   the group's attributes
 */
export function solveLength(
  measurer: BodyMeasurer,
  p: MeasuredParameters,
  names: readonly string[],
  name: LengthMeasure,
  target: number,
): LengthSolution {
  if (!Number.isFinite(target) || target <= 0) {
    throw new RangeError(`Set ${name}: ${String(target)} m is not a positive length`);
  }
  const groups = SOLVE_GROUPS[name].map((g) =>
    g.map((n) => {
      const i = names.indexOf(n);
      if (i < 0) throw new Error(`Set ${name}: the model has no attribute ${n}`);
      return i;
    }),
  );
  const start = Float64Array.from({ length: names.length }, (_, i) => p.attributeOffsets[i] ?? 0);
  const base = measurer.baseAttributes(p.skeleton);
  const { min, max } = measurer.attributeRange;
  // Each group's shift s moves its members' ℓ_i = base_i + start_i + s, kept inside [min_i, max_i].
  const low = groups.map((g) => Math.max(...g.map((i) => min[i] - base[i] - start[i])));
  const high = groups.map((g) => Math.min(...g.map((i) => max[i] - base[i] - start[i])));
  const weight = groups.map((g) => {
    const range = (max[g[0]] - min[g[0]]) / 2;
    return Number.isFinite(range) && range > 0 ? range * range : 1;
  });
  const clampShift = (k: number, s: number) => Math.min(high[k], Math.max(low[k], s));
  const shifts = groups.map((_, k) => clampShift(k, 0));
  const offsets = new Float32Array(names.length);
  const valueAt = (s: readonly number[]) => {
    offsets.set(start);
    groups.forEach((g, k) => {
      for (const i of g) offsets[i] = start[i] + s[k];
    });
    return measurer.length(name, { surface: p.surface, skeleton: p.skeleton, attributeOffsets: offsets });
  };
  let value = valueAt(shifts);
  let iterations = 0;
  while (Math.abs(target - value) > SOLVE_TOLERANCE && iterations < MAX_ITERATIONS) {
    const error = target - value;
    const slope = shifts.map((s, k) => {
      const h = s + STEP <= high[k] ? STEP : -STEP;
      const moved = shifts.slice();
      moved[k] = s + h;
      return (valueAt(moved) - value) / h;
    });
    const free = slope.map((d, k) => Math.abs(d) > 1e-6 && (d * error > 0 ? shifts[k] < high[k] : shifts[k] > low[k]));
    const denominator = slope.reduce((sum, d, k) => sum + (free[k] ? d * d * weight[k] : 0), 0);
    if (denominator === 0) break;
    for (let k = 0; k < shifts.length; k++) {
      if (free[k]) shifts[k] = clampShift(k, shifts[k] + (error * slope[k] * weight[k]) / denominator);
    }
    value = valueAt(shifts);
    iterations++;
  }
  valueAt(shifts);
  return {
    attributeOffsets: offsets.slice(),
    value,
    reached: Math.abs(target - value) <= SOLVE_TOLERANCE,
    iterations,
  };
}
