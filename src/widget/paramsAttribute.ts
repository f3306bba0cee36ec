import type { BodyParams } from '../model/BodyParameters';
import { presetRotations } from '../model/poses/jointRotations';
import { PRESETS } from '../model/poses/presetData';

/**
 * Reads a `params` attribute: JSON in `BodyParameters.setParams` form, e.g.
 * `{"skeleton":{"attributeOffsets":[0.1]},"expression":[0,0.5]}`. Values and keys are checked when they
 * reach the body (unknown keys and values past the hard limits are refused there, named).
 * @throws Error saying what is wrong with the text
 */
export function parseParamsAttribute(value: string): BodyParams {
  let parsed: unknown;
  try {
    parsed = JSON.parse(value);
  } catch (error) {
    throw new Error(`params: not JSON (${error instanceof Error ? error.message : String(error)})`);
  }
  if (parsed === null || typeof parsed !== 'object' || Array.isArray(parsed)) {
    throw new Error('params: must be a JSON object with surface, skeleton, pose or expression');
  }
  return parsed as BodyParams;
}

/**
 * The pose of a `pose` attribute: a preset's id (`a-pose`, `t-pose`, `relaxed`, `sitting`, `walking`,
 * `running`, `arms-crossed`, `hands-on-hips`; docs/pose.md).
 * @param joints the model's joint names, or `null` before the body has loaded (the id is checked only)
 * @throws Error naming the presets where `id` is none of them
 */
export function presetPose(id: string, joints: readonly string[] | null): BodyParams {
  const preset = PRESETS.find((p) => p.id === id);
  if (!preset) throw new Error(`pose "${id}" is not one of ${PRESETS.map((p) => p.id).join(', ')}`);
  return joints ? { pose: { rotations: presetRotations(preset, joints) } } : {};
}
