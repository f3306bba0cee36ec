import type { ParameterNames } from './BodyParameters';
import { LEVEL_NAMES, type LevelName } from './lod';
import { type SnapshotSizes, zeroSnapshot } from './parameterSnapshot';
import { StateError } from './StateError';
import { type CameraView, checkCameraView, type SharedState } from './stateCodec';

/** `format` of a body state file. */
export const STATE_JSON_FORMAT = 'atlas-web-body';
/** Version of the body state file that {@link toStateJson} writes. */
export const STATE_JSON_VERSION = 1;
/** `format` (and version 1) of the Fit panel's saved fit (`src/ui/fitResultJson.ts`), also read here. */
const FIT_FORMAT = 'atlas-web-fit';

/** What a state file is checked against: the model's name and its parameters' names. */
export interface StateModel {
  /** The model's name (`model.json`'s `name`). */
  name: string;
  /** Every parameter's name, per group (`BodyParameters.names`). */
  names: ParameterNames;
}

const KEYS = [
  'format',
  'version',
  'model',
  'level',
  'surface',
  'skeleton',
  'attributes',
  'expressions',
  'joints',
  'translation',
];
/** Fields a body file may leave out. */
const OPTIONAL_KEYS = ['camera'];

/**
 * `state` as a body state file: `format`, `version`, the model's name, the level, `surface` `[S]` and
 * `skeleton` `[K]` (components have no names), `attributes` {name: δℓ}, `expressions` {ARKit name: β^f},
 * `joints` {name: `[3]` XYZ Euler radians}, `translation` `[3]` metres, and where the state has one
 * `camera` {`position`: `[3]`, `target`: `[3]`} metres, world (optional: files without it still load). Every value is written as the
 * shortest decimal of its float32, so reading it back gives the same bits (but `-0` comes back as `0`).
 */
export function toStateJson(state: SharedState, model: StateModel): string {
  const p = state.parameters;
  const n = model.names;
  const byName = (names: readonly string[], values: Float32Array) =>
    Object.fromEntries(names.map((name, i) => [name, values[i]]));
  const file = {
    format: STATE_JSON_FORMAT,
    version: STATE_JSON_VERSION,
    model: model.name,
    level: state.level,
    surface: Array.from(p.surface),
    skeleton: Array.from(p.skeleton),
    attributes: byName(n.attribute, p.attributeOffsets),
    expressions: byName(n.expression, p.expression),
    joints: Object.fromEntries(n.joint.map((name, j) => [name, Array.from(p.rotations.subarray(j * 3, j * 3 + 3))])),
    translation: Array.from(p.translation),
    ...(state.camera
      ? {
          camera: {
            position: Array.from(Float32Array.from(state.camera.position)),
            target: Array.from(Float32Array.from(state.camera.target)),
          },
        }
      : {}),
  };
  return `${JSON.stringify(file, null, 1)}\n`;
}

const isObject = (v: unknown): v is Record<string, unknown> => typeof v === 'object' && v !== null && !Array.isArray(v);

/** A finite number that float32 holds (as its float32), or a {@link StateError} naming `field`. */
function float32(field: string, v: unknown): number {
  if (typeof v !== 'number') throw new StateError(field, `${JSON.stringify(v)} is not a number`);
  const f = Math.fround(v);
  if (!Number.isFinite(f)) throw new StateError(field, `${v} is not a finite float32`);
  return f;
}

/** `v` as an array of at most (`exact`: exactly) `length` float32s into `target`. */
function readArray(field: string, v: unknown, target: Float32Array, exact: boolean): void {
  if (!Array.isArray(v)) throw new StateError(field, 'must be an array of numbers');
  if (exact ? v.length !== target.length : v.length > target.length) {
    throw new StateError(field, `${v.length} values, the model has ${target.length}`);
  }
  for (let i = 0; i < v.length; i++) target[i] = float32(`${field}[${i}]`, v[i]);
}

/** `v` as {name: value} into `target` by the model's names; names left out stay zero. */
function readNamed(field: string, v: unknown, names: readonly string[], width: number, target: Float32Array): void {
  if (!isObject(v)) throw new StateError(field, 'must be an object of names and values');
  const index = new Map(names.map((name, i) => [name, i]));
  for (const [name, value] of Object.entries(v)) {
    const i = index.get(name);
    const where = `${field}[${JSON.stringify(name)}]`;
    if (i === undefined) throw new StateError(where, `the model has no such name (it has ${names.length})`);
    if (width === 1) target[i] = float32(where, value);
    else readArray(where, value, target.subarray(i * width, (i + 1) * width), true);
  }
}

/** A body state file's contents, checked against `model`. */
function readBodyFile(file: Record<string, unknown>, model: StateModel, sizes: SnapshotSizes): SharedState {
  for (const key of Object.keys(file)) {
    if (!KEYS.includes(key) && !OPTIONAL_KEYS.includes(key)) {
      throw new StateError(key, `unknown field (a body file has ${[...KEYS, ...OPTIONAL_KEYS].join(', ')})`);
    }
  }
  for (const key of KEYS) if (!(key in file)) throw new StateError(key, 'missing');
  if (file.version !== STATE_JSON_VERSION) {
    throw new StateError('version', `${JSON.stringify(file.version)} is unknown; this app reads ${STATE_JSON_VERSION}`);
  }
  if (file.model !== model.name) {
    throw new StateError(
      'model',
      `the file is for model ${JSON.stringify(file.model)}, this is ${JSON.stringify(model.name)}`,
    );
  }
  if (!LEVEL_NAMES.includes(file.level as LevelName)) {
    throw new StateError('level', `${JSON.stringify(file.level)} is not one of ${LEVEL_NAMES.join(', ')}`);
  }
  const p = zeroSnapshot(sizes);
  readArray('surface', file.surface, p.surface, true);
  readArray('skeleton', file.skeleton, p.skeleton, true);
  readNamed('attributes', file.attributes, model.names.attribute, 1, p.attributeOffsets);
  readNamed('expressions', file.expressions, model.names.expression, 1, p.expression);
  readNamed('joints', file.joints, model.names.joint, 3, p.rotations);
  readArray('translation', file.translation, p.translation, true);
  const camera = file.camera === undefined ? undefined : readCamera(file.camera);
  return { parameters: p, level: file.level as LevelName, ...(camera ? { camera } : {}) };
}

/** A body file's `camera`: `position` and `target`, `[3]` float32s each, checked as a link's camera is. */
function readCamera(v: unknown): CameraView {
  if (!isObject(v)) throw new StateError('camera', 'must be an object with position and target');
  for (const key of Object.keys(v)) {
    if (key !== 'position' && key !== 'target') throw new StateError(`camera.${key}`, 'unknown field');
  }
  const xyz = (key: 'position' | 'target'): [number, number, number] => {
    const out = new Float32Array(3);
    readArray(`camera.${key}`, v[key], out, true);
    return [out[0], out[1], out[2]];
  };
  return checkCameraView({ position: xyz('position'), target: xyz('target') });
}

/**
 * The Fit panel's saved fit, as the panel applies it: its `parameters` (`setParams` form, shorter groups
 * zero the rest), with the translation and level of `current` (the fit's translation is the body's place
 * in the photo's camera frame, not in the viewer).
 */
function readFitFile(file: Record<string, unknown>, sizes: SnapshotSizes, current: SharedState): SharedState {
  if (file.version !== 1)
    throw new StateError('version', `${JSON.stringify(file.version)} is unknown; this app reads 1`);
  const f = file.parameters;
  if (!isObject(f)) throw new StateError('parameters', 'missing or not an object');
  const skeleton = f.skeleton ?? {};
  const pose = f.pose ?? {};
  if (!isObject(skeleton)) throw new StateError('parameters.skeleton', 'must be an object');
  if (!isObject(pose)) throw new StateError('parameters.pose', 'must be an object');
  const p = zeroSnapshot(sizes);
  const optional = (field: string, v: unknown, target: Float32Array) => {
    if (v !== undefined) readArray(field, v, target, false);
  };
  optional('parameters.surface', f.surface, p.surface);
  optional('parameters.expression', f.expression, p.expression);
  optional('parameters.skeleton.coefficients', skeleton.coefficients, p.skeleton);
  optional('parameters.skeleton.attributeOffsets', skeleton.attributeOffsets, p.attributeOffsets);
  optional('parameters.pose.rotations', pose.rotations, p.rotations);
  p.translation.set(current.parameters.translation);
  return { parameters: p, level: current.level };
}

/**
 * The state in a body state file ({@link toStateJson}) or a saved fit, checked whole against `model`
 * before anything is returned: a rejected file changes nothing.
 * @param current what a saved fit leaves as it is (the translation and level)
 * @throws StateError naming the field: not JSON, an unknown format, version or field, another model, an
 * unknown name, a wrong length, a value that is not a finite float32
 */
export function parseStateJson(text: string, model: StateModel, current: SharedState): SharedState {
  let file: unknown;
  try {
    file = JSON.parse(text);
  } catch (error) {
    throw new StateError('', `not JSON (${error instanceof Error ? error.message : String(error)})`);
  }
  if (!isObject(file)) throw new StateError('', 'not a body state file (expected a JSON object)');
  const sizes: SnapshotSizes = {
    surface: model.names.surface.length,
    skeleton: model.names.skeleton.length,
    attributeOffsets: model.names.attribute.length,
    expression: model.names.expression.length,
    rotations: model.names.joint.length * 3,
    translation: 3,
  };
  if (file.format === STATE_JSON_FORMAT) return readBodyFile(file, model, sizes);
  if (file.format === FIT_FORMAT) return readFitFile(file, sizes, current);
  throw new StateError(
    'format',
    `${JSON.stringify(file.format)} is neither "${STATE_JSON_FORMAT}" nor "${FIT_FORMAT}"`,
  );
}
