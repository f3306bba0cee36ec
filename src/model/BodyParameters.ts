import type { ModelMeta } from './modelMeta';

/**
 * One body's parameters, grouped as MHR groups them. Arrays may be shorter than the model's sizes
 * (the rest are zero); omitted groups keep their previous values.
 */
export interface BodyParams {
  /** Surface: `[≤S]` β^s. */
  surface?: ArrayLike<number>;
  /** Skeleton: `coefficients` `[≤K]` β^k (PCA), `attributeOffsets` `[≤A]` δℓ (direct offsets). */
  skeleton?: { coefficients?: ArrayLike<number>; attributeOffsets?: ArrayLike<number> };
  /** Pose: `rotations` `[≤J,3]` XYZ Euler radians, `translation` `[3]` metres. */
  pose?: { rotations?: ArrayLike<number>; translation?: ArrayLike<number> };
  /** Expression: `[≤E]` β^f. */
  expression?: ArrayLike<number>;
}

/** A parameter that was rejected: unknown name or key, wrong length, not a finite number, or beyond its hard limits. */
export class ParameterError extends Error {
  /** The parameter's group and name, e.g. `attribute "upperArm.L.length"`. */
  readonly parameter: string;

  constructor(parameter: string, problem: string) {
    super(`${parameter}: ${problem}`);
    this.name = 'ParameterError';
    this.parameter = parameter;
  }
}

/**
 * A counter per parameter group, bumped by every change to it, so that an evaluator reruns only the
 * stages that read the group (ARCHITECTURE.md, "The path of an edit"): surface and expression the
 * blend shapes and everything after them; skeleton and translation the rig and skinning; pose the rig,
 * the correctives' MLP and everything after the blend shapes.
 */
export interface ParameterRevisions {
  /** Surface coefficients β^s. */
  surface: number;
  /** Expression coefficients β^f. */
  expression: number;
  /** Skeleton: PCA coefficients β^k and attribute offsets δℓ. */
  skeleton: number;
  /** Pose: joint rotations θ. */
  pose: number;
  /** Root translation τ. */
  translation: number;
}

/** Per-group names, in the model's order. */
export interface ParameterNames {
  /** `[S]` surface components: `surface.0` … */
  surface: readonly string[];
  /** `[K]` skeleton PCA components: `skeleton.0` … */
  skeleton: readonly string[];
  /** `[A]` skeletal attributes, the model's `skeletalAttributes[].name`. */
  attribute: readonly string[];
  /** `[E]` expressions, the model's `expressions`. */
  expression: readonly string[];
  /** `[J]` joints, the model's `joints[].name`. */
  joint: readonly string[];
}

function indexer(group: string, names: readonly string[]): (key: string | number) => number {
  const map = new Map(names.map((n, i) => [n, i]));
  return (key) => {
    const i = typeof key === 'number' ? key : map.get(key);
    if (i === undefined || !Number.isInteger(i) || i < 0 || i >= names.length) {
      throw new ParameterError(`${group} ${JSON.stringify(key)}`, `no such ${group} (the model has ${names.length})`);
    }
    return i;
  };
}

/**
 * Hard limits per group, beyond which a value is refused rather than clamped: no body is there (the
 * priors are unit Gaussians, the rig clamps ℓ to the attribute ranges and θ to the joint limits), so
 * a value past them is a bug or garbage in the caller. Sliders span less (docs/body.md, "Parameters").
 */
export const PARAMETER_LIMITS = {
  /** |β^s| ≤ 10 standard deviations. */
  surface: 10,
  /** |β^k| ≤ 10 standard deviations. */
  skeleton: 10,
  /** δℓ within its attribute's [min − w, max + w], w = max − min: past that ℓ is clamped whatever β^k. */
  attributeSpans: 1,
  /** β^f in [0, 1], as ARKit defines its blend shapes. */
  expression: [0, 1] as const,
  /** |θ| ≤ 2π per angle, radians. */
  rotation: 2 * Math.PI,
  /** |τ| ≤ 1000 m per axis. */
  translation: 1000,
} as const;

function finite(what: string, value: number): number {
  if (typeof value !== 'number' || !Number.isFinite(value)) {
    throw new ParameterError(what, `${String(value)} is not a finite number`);
  }
  return value;
}

function within(what: string, value: number, lower: number, upper: number): number {
  if (!(finite(what, value) >= lower && value <= upper)) {
    throw new ParameterError(what, `${value} is outside its hard limits [${lower}, ${upper}]`);
  }
  return value;
}

function knownKeys(what: string, value: object, keys: readonly string[]): void {
  for (const key of Object.keys(value)) {
    if (!keys.includes(key)) {
      throw new ParameterError(`${what}${JSON.stringify(key)}`, `unknown key (expected ${keys.join(', ')})`);
    }
  }
}

/** What {@link BodyParameters} checks a value as. */
type Group = 'surface' | 'skeleton' | 'attribute' | 'expression' | 'rotation' | 'translation';

const REVISION: Record<Group, keyof ParameterRevisions> = {
  surface: 'surface',
  skeleton: 'skeleton',
  attribute: 'skeleton',
  expression: 'expression',
  rotation: 'pose',
  translation: 'translation',
};

/**
 * One body's parameters by name, grouped the MHR way (surface, skeleton, pose, expression), with
 * revision counters so that evaluators redo only the stages a change reaches. Every setter checks its
 * input and throws {@link ParameterError} before changing anything: a NaN slider never reaches the
 * body, nor a value past {@link PARAMETER_LIMITS}. Skeletal attributes outside their `[min, max]` are clamped by the rig (docs/kinematics.md).
 */
export class BodyParameters {
  /** Names of every parameter, per group. */
  readonly names: ParameterNames;
  /** `[S]` surface coefficients β^s. */
  readonly surface: Float32Array;
  /** `[K]` skeleton PCA coefficients β^k. */
  readonly skeleton: Float32Array;
  /** `[A]` attribute offsets δℓ (ℓ = μ + Kβ^k + δℓ, clamped; the rig's `attributes`). */
  readonly attributeOffsets: Float32Array;
  /** `[E]` expression coefficients β^f. */
  readonly expression: Float32Array;
  /** `[J,3]` XYZ Euler angles θ per joint, radians. */
  readonly rotations: Float32Array;
  /** `[3]` root translation τ, metres. */
  readonly translation = new Float32Array(3);
  /** Bumped by every change, per stage. */
  readonly revisions: ParameterRevisions = { surface: 0, expression: 0, skeleton: 0, pose: 0, translation: 0 };
  private readonly index: Record<keyof ParameterNames, (key: string | number) => number>;
  private readonly listeners = new Set<() => void>();
  /** `[A,2]` per attribute the hard limits of δℓ (`PARAMETER_LIMITS.attributeSpans`). */
  private readonly attributeLimits: Float64Array;

  /** Zero parameters (the template) for the model that `meta` describes. */
  constructor(meta: ModelMeta) {
    const count = (prefix: string, n: number) => Array.from({ length: n }, (_, i) => `${prefix}.${i}`);
    this.names = {
      surface: count('surface', meta.shapeComponents),
      skeleton: count('skeleton', meta.skeletonComponents),
      attribute: meta.skeletalAttributes.map((a) => a.name),
      expression: [...meta.expressions],
      joint: meta.joints.map((j) => j.name),
    };
    this.surface = new Float32Array(meta.shapeComponents);
    this.skeleton = new Float32Array(meta.skeletonComponents);
    this.attributeOffsets = new Float32Array(meta.skeletalAttributes.length);
    this.expression = new Float32Array(meta.expressions.length);
    this.rotations = new Float32Array(meta.joints.length * 3);
    this.attributeLimits = new Float64Array(meta.skeletalAttributes.length * 2);
    meta.skeletalAttributes.forEach((a, i) => {
      const w = (a.max - a.min) * PARAMETER_LIMITS.attributeSpans;
      this.attributeLimits[i * 2] = a.min - w;
      this.attributeLimits[i * 2 + 1] = a.max + w;
    });
    this.index = {
      surface: indexer('surface component', this.names.surface),
      skeleton: indexer('skeleton component', this.names.skeleton),
      attribute: indexer('attribute', this.names.attribute),
      expression: indexer('expression', this.names.expression),
      joint: indexer('joint', this.names.joint),
    };
  }

  /** Sets surface component `key` (index or `surface.N`) of β^s, within `PARAMETER_LIMITS.surface`. */
  setSurface(key: string | number, value: number): void {
    const i = this.index.surface(key);
    this.surface[i] = this.checkValue('surface', i, value);
    this.markChanged('surface');
  }

  /** Sets skeleton PCA component `key` (index or `skeleton.N`) of β^k, within `PARAMETER_LIMITS.skeleton`. */
  setSkeleton(key: string | number, value: number): void {
    const i = this.index.skeleton(key);
    this.skeleton[i] = this.checkValue('skeleton', i, value);
    this.markChanged('skeleton');
  }

  /**
   * Sets the offset δℓ of the skeletal attribute `key` (name or index): log2 scale or metres, within
   * `PARAMETER_LIMITS.attributeSpans`.
   */
  setAttributeOffset(key: string | number, value: number): void {
    const i = this.index.attribute(key);
    this.attributeOffsets[i] = this.checkValue('attribute', i, value);
    this.markChanged('skeleton');
  }

  /** Sets expression `key` (ARKit name or index) of β^f, within `PARAMETER_LIMITS.expression`. */
  setExpression(key: string | number, value: number): void {
    const i = this.index.expression(key);
    this.expression[i] = this.checkValue('expression', i, value);
    this.markChanged('expression');
  }

  /** Sets joint `key`'s (name or index) XYZ Euler angles `[3]`, radians, within `PARAMETER_LIMITS.rotation`. */
  setJointRotation(key: string | number, euler: ArrayLike<number>): void {
    const j = this.index.joint(key);
    if (euler?.length !== 3) {
      throw new ParameterError(`rotation of joint ${this.names.joint[j]}`, `needs 3 angles, got ${euler?.length}`);
    }
    const v = [0, 1, 2].map((k) => this.checkValue('rotation', j * 3 + k, euler[k]));
    this.rotations.set(v, j * 3);
    this.markChanged('pose');
  }

  /** Sets the root translation τ `[3]`, metres, within `PARAMETER_LIMITS.translation`. */
  setTranslation(t: ArrayLike<number>): void {
    if (t?.length !== 3) throw new ParameterError('translation', `needs 3 components, got ${t?.length}`);
    const v = [0, 1, 2].map((k) => this.checkValue('translation', k, t[k]));
    this.translation.set(v);
    this.markChanged('translation');
  }

  /**
   * Sets whole groups at once; arrays may be shorter than the model's sizes (the rest become zero) and
   * omitted groups keep their values. Checks every group, every value against its hard limits and
   * every key (an unknown one, a typo, is refused) before changing any.
   */
  setParams(p: BodyParams): void {
    if (p === null || typeof p !== 'object') throw new ParameterError('parameters', 'must be an object');
    knownKeys('', p, ['surface', 'skeleton', 'pose', 'expression']);
    if (p.skeleton) knownKeys('skeleton.', p.skeleton, ['coefficients', 'attributeOffsets']);
    if (p.pose) knownKeys('pose.', p.pose, ['rotations', 'translation']);
    const checked: [Float32Array, ArrayLike<number>, keyof ParameterRevisions][] = [];
    const take = (target: Float32Array, values: ArrayLike<number> | undefined, group: Group, what: string) => {
      if (values === undefined) return;
      if (values === null || typeof values !== 'object' || typeof values.length !== 'number') {
        throw new ParameterError(what, 'must be an array of numbers');
      }
      if (values.length > target.length) {
        throw new ParameterError(what, `${values.length} values, the model has ${target.length}`);
      }
      for (let i = 0; i < values.length; i++) this.checkValue(group, i, values[i], `${what}[${i}]`);
      checked.push([target, values, REVISION[group]]);
    };
    take(this.surface, p.surface, 'surface', 'surface coefficients');
    take(this.skeleton, p.skeleton?.coefficients, 'skeleton', 'skeleton coefficients');
    take(this.attributeOffsets, p.skeleton?.attributeOffsets, 'attribute', 'attribute offsets');
    take(this.rotations, p.pose?.rotations, 'rotation', 'rotations');
    take(this.translation, p.pose?.translation, 'translation', 'translation');
    take(this.expression, p.expression, 'expression', 'expression coefficients');
    for (const [target, values, rev] of checked) {
      target.fill(0);
      target.set(values);
      this.revisions[rev]++;
    }
    if (checked.length > 0) this.notify();
  }

  /** Value `i` of `group` if it is finite and inside its hard limits; a {@link ParameterError} naming it if not. */
  private checkValue(group: Group, i: number, value: number, label?: string): number {
    const L = PARAMETER_LIMITS;
    const n = this.names;
    switch (group) {
      case 'surface':
        return within(label ?? `surface component ${n.surface[i]}`, value, -L.surface, L.surface);
      case 'skeleton':
        return within(label ?? `skeleton component ${n.skeleton[i]}`, value, -L.skeleton, L.skeleton);
      case 'attribute': {
        const [lower, upper] = [this.attributeLimits[i * 2], this.attributeLimits[i * 2 + 1]];
        return within(label ?? `attribute ${n.attribute[i]}`, value, lower, upper);
      }
      case 'expression':
        return within(label ?? `expression ${n.expression[i]}`, value, L.expression[0], L.expression[1]);
      case 'rotation': {
        const what = label ?? `rotation of joint ${n.joint[Math.floor(i / 3)]}`;
        return within(what, value, -L.rotation, L.rotation);
      }
      case 'translation':
        return within(label ?? `translation[${i}]`, value, -L.translation, L.translation);
    }
  }

  /** A copy of every group, as {@link BodyParameters.setParams} takes it. */
  getParams(): Required<{ [K in keyof BodyParams]-?: NonNullable<BodyParams[K]> }> {
    return {
      surface: Array.from(this.surface),
      skeleton: { coefficients: Array.from(this.skeleton), attributeOffsets: Array.from(this.attributeOffsets) },
      pose: { rotations: Array.from(this.rotations), translation: Array.from(this.translation) },
      expression: Array.from(this.expression),
    };
  }

  /** Back to zero parameters: the template in its rest pose. */
  reset(): void {
    const groups = [
      this.surface,
      this.skeleton,
      this.attributeOffsets,
      this.expression,
      this.rotations,
      this.translation,
    ];
    for (const a of groups) a.fill(0);
    for (const group of Object.keys(this.revisions) as (keyof ParameterRevisions)[]) this.revisions[group]++;
    this.notify();
  }

  /**
   * Calls `listener` after every change (each setter, {@link BodyParameters.setParams},
   * {@link BodyParameters.reset}, {@link BodyParameters.markChanged}), so that a viewer can draw only
   * when something changed instead of every frame.
   * @returns a function that removes the listener
   */
  onChange(listener: () => void): () => void {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  }

  /**
   * Bumps `group`'s revision and tells the listeners: for code that wrote one of the arrays
   * (e.g. {@link BodyParameters.rotations}) in place instead of through a setter.
   */
  markChanged(group: keyof ParameterRevisions): void {
    this.revisions[group]++;
    this.notify();
  }

  private notify(): void {
    for (const listener of this.listeners) listener();
  }
}
