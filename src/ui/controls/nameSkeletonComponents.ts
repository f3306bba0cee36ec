import { nameFromParts, numberRepeats, type Part } from './componentNames';

/** Features that are one limb's parts: two of them moving together are named by the limb. */
const LIMBS: Record<string, string> = {
  'thigh length': 'leg length',
  'lower-leg length': 'leg length',
  'upper-arm length': 'arm length',
  'forearm length': 'arm length',
};

/** A second feature weighing at least this share of the first is named with it. */
const PAIR_RATIO = 0.5;

/**
 * Names skeleton PCA components by the attributes they load most. Each loading is weighed by how far
 * it moves the body — `effect[a]` metres per unit of attribute a (1 for a bone length; for a scale,
 * ln 2 times the size of the part it scales) — and the squared weights are summed per feature (the
 * attribute's name without its side, e.g. `thigh length`). The heaviest feature names the component,
 * with the second where it weighs at least half as much (`A & B`, or `A vs B` when one lengthens as the
 * other shortens); two parts of one limb moving together give the limb (`leg length`). Repeated names
 * are numbered, `foot length (2)`.
 * @param basis `[K,A]` row-major, the model's `skeleton.basis` (row k = component k's loadings)
 * @param features `[A]` each attribute's feature (`describeAttribute(...).feature`)
 * @param effect `[A]` metres the body moves per unit of each attribute
 * @returns `[K]` names, lower case, unique
 */
export function nameSkeletonComponents(
  basis: Float32Array,
  features: readonly string[],
  effect: Float32Array,
): string[] {
  const A = features.length;
  if (effect.length !== A) throw new Error(`nameSkeletonComponents: ${effect.length} effects for ${A} attributes`);
  if (A === 0 || basis.length % A !== 0) {
    throw new Error(`nameSkeletonComponents: a basis of ${basis.length} values is not [K,${A}]`);
  }
  const K = basis.length / A;
  const names: string[] = [];
  for (let k = 0; k < K; k++) {
    const weight = new Map<string, number>();
    const signed = new Map<string, number>();
    const absolute = new Map<string, number>();
    for (let a = 0; a < A; a++) {
      const m = basis[k * A + a] * effect[a];
      const f = features[a];
      weight.set(f, (weight.get(f) ?? 0) + m * m);
      signed.set(f, (signed.get(f) ?? 0) + m);
      absolute.set(f, (absolute.get(f) ?? 0) + Math.abs(m));
    }
    const parts: Part[] = [...weight].map(([name, w]) => ({
      name,
      weight: w,
      sign: (signed.get(name) ?? 0) / Math.max(absolute.get(name) ?? 0, Number.MIN_VALUE),
    }));
    parts.sort((x, y) => y.weight - x.weight);
    const [first, second] = parts;
    const limb = first && second ? LIMBS[first.name] : undefined;
    const sameLimb =
      limb !== undefined &&
      LIMBS[second.name] === limb &&
      second.weight >= PAIR_RATIO * first.weight &&
      first.sign * second.sign > 0;
    names.push(sameLimb ? limb : nameFromParts(parts, PAIR_RATIO));
  }
  return numberRepeats(names);
}
