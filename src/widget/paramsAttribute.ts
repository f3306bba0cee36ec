import type { BodyParams } from '../model/BodyParameters';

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
