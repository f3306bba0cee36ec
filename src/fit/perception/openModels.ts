import type { Ort } from '../../kinematics/loadOrt';
import type { ModelSpec } from './modelSpecs';
import { PerceptionError } from './PerceptionError';
import { PerceptionModel, type PerceptionModelOptions } from './PerceptionModel';

/** Reads one model file's bytes (a `fetch` from the app's origin, or a file in Node). */
export type ModelLoader = (file: string) => Promise<Uint8Array>;

/**
 * Reads and loads one network.
 * @throws PerceptionError `model-missing` (the loader failed; its message kept), `model-corrupt`, `model-mismatch`
 */
export async function openModel<Role extends string>(
  ort: Ort,
  load: ModelLoader,
  spec: ModelSpec<Role>,
  options: PerceptionModelOptions = {},
): Promise<PerceptionModel<Role>> {
  let bytes: Uint8Array;
  try {
    bytes = await load(spec.file);
  } catch (e) {
    throw new PerceptionError(
      'model-missing',
      `perception model ${spec.file} could not be read: ${(e as Error).message}`,
    );
  }
  return PerceptionModel.create(ort, bytes, spec, options);
}

/**
 * Reads and loads a detector and a landmark network; where the second fails, the first is released.
 * @throws PerceptionError as {@link openModel}
 */
export async function openModelPair<A extends string, B extends string>(
  ort: Ort,
  load: ModelLoader,
  first: ModelSpec<A>,
  second: ModelSpec<B>,
  options: PerceptionModelOptions = {},
): Promise<[PerceptionModel<A>, PerceptionModel<B>]> {
  const a = await openModel(ort, load, first, options);
  try {
    return [a, await openModel(ort, load, second, options)];
  } catch (e) {
    await a.dispose();
    throw e;
  }
}
