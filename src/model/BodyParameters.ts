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

/** A parameter that was rejected: unknown name, wrong length or not a finite number. */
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

function finite(what: string, value: number): number {
  if (typeof value !== 'number' || !Number.isFinite(value)) {
    throw new ParameterError(what, `${String(value)} is not a finite number`);
  }
  return value;
}

/**
 * One body's parameters by name, grouped the MHR way (surface, skeleton, pose, expression), with
 * revision counters so that evaluators redo only the stages a change reaches. Every setter checks its
 * input and throws {@link ParameterError} before changing anything: a NaN slider never reaches the
 * body. Skeletal attributes outside their `[min, max]` are clamped by the rig (docs/kinematics.md).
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
    this.index = {
      surface: indexer('surface component', this.names.surface),
      skeleton: indexer('skeleton component', this.names.skeleton),
      attribute: indexer('attribute', this.names.attribute),
      expression: indexer('expression', this.names.expression),
      joint: indexer('joint', this.names.joint),
    };
  }

  /** Sets surface component `key` (index or `surface.N`) of β^s. */
  setSurface(key: string | number, value: number): void {
    const i = this.index.surface(key);
    this.surface[i] = finite(`surface component ${this.names.surface[i]}`, value);
    this.markChanged('surface');
  }

  /** Sets skeleton PCA component `key` (index or `skeleton.N`) of β^k. */
  setSkeleton(key: string | number, value: number): void {
    const i = this.index.skeleton(key);
    this.skeleton[i] = finite(`skeleton component ${this.names.skeleton[i]}`, value);
    this.markChanged('skeleton');
  }

  /** Sets the offset δℓ of the skeletal attribute `key` (name or index): log2 scale or metres. */
  setAttributeOffset(key: string | number, value: number): void {
    const i = this.index.attribute(key);
    this.attributeOffsets[i] = finite(`attribute ${this.names.attribute[i]}`, value);
    this.markChanged('skeleton');
  }

  /** Sets expression `key` (ARKit name or index) of β^f. */
  setExpression(key: string | number, value: number): void {
    const i = this.index.expression(key);
    this.expression[i] = finite(`expression ${this.names.expression[i]}`, value);
    this.markChanged('expression');
  }

  /** Sets joint `key`'s (name or index) XYZ Euler angles `[3]`, radians. */
  setJointRotation(key: string | number, euler: ArrayLike<number>): void {
    const j = this.index.joint(key);
    const what = `rotation of joint ${this.names.joint[j]}`;
    if (euler.length !== 3) throw new ParameterError(what, `needs 3 angles, got ${euler.length}`);
    const v = [finite(what, euler[0]), finite(what, euler[1]), finite(what, euler[2])];
    this.rotations.set(v, j * 3);
    this.markChanged('pose');
  }

  /** Sets the root translation τ `[3]`, metres. */
  setTranslation(t: ArrayLike<number>): void {
    if (t.length !== 3) throw new ParameterError('translation', `needs 3 components, got ${t.length}`);
    this.translation.set([finite('translation', t[0]), finite('translation', t[1]), finite('translation', t[2])]);
    this.markChanged('translation');
  }

  /**
   * Sets whole groups at once; arrays may be shorter than the model's sizes (the rest become zero) and
   * omitted groups keep their values. Checks every group before changing any.
   */
  setParams(p: BodyParams): void {
    const checked: [Float32Array, ArrayLike<number>, string, keyof ParameterRevisions][] = [];
    const take = (
      target: Float32Array,
      values: ArrayLike<number> | undefined,
      what: string,
      rev: keyof ParameterRevisions,
    ) => {
      if (!values) return;
      if (values.length > target.length) {
        throw new ParameterError(what, `${values.length} values, the model has ${target.length}`);
      }
      for (let i = 0; i < values.length; i++) finite(`${what}[${i}]`, values[i]);
      checked.push([target, values, what, rev]);
    };
    take(this.surface, p.surface, 'surface coefficients', 'surface');
    take(this.skeleton, p.skeleton?.coefficients, 'skeleton coefficients', 'skeleton');
    take(this.attributeOffsets, p.skeleton?.attributeOffsets, 'attribute offsets', 'skeleton');
    take(this.rotations, p.pose?.rotations, 'rotations', 'pose');
    take(this.translation, p.pose?.translation, 'translation', 'translation');
    take(this.expression, p.expression, 'expression coefficients', 'expression');
    for (const [target, values, , rev] of checked) {
      target.fill(0);
      target.set(values);
      this.revisions[rev]++;
    }
    if (checked.length > 0) this.notify();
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
