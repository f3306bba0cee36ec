import type { PhotoFitResult } from '../fit/PhotoFitter';

/** Version of the JSON that {@link fitResultJson} writes. */
export const FIT_RESULT_VERSION = 1;

/**
 * A fit's result as JSON for the user to keep: the parameters (`BodyParameters.setParams` form), the
 * camera, the detections it was fitted to (pixels of the photo as fitted), the energies and times. The
 * photo itself is not included.
 */
export function fitResultJson(result: PhotoFitResult): string {
  const { fit, input } = result;
  return JSON.stringify(
    {
      format: 'atlas-web-fit',
      version: FIT_RESULT_VERSION,
      parameters: fit.parameters,
      latent: fit.latent,
      hands: fit.hands,
      camera: fit.camera,
      photo: { width: input.imageWidth, height: input.imageHeight, focalLength35mm: input.focalLength35mm ?? null },
      detections: {
        people: result.people.length,
        person: result.person,
        keypoints: Array.from(input.keypoints),
        visibility: Array.from(input.visibility),
        depth: input.depth ? Array.from(input.depth) : null,
        leftHand: input.leftHand ? Array.from(input.leftHand.keypoints) : null,
        rightHand: input.rightHand ? Array.from(input.rightHand.keypoints) : null,
      },
      fitted: { keypoints: fit.projected },
      energies: fit.energies,
      milliseconds: result.milliseconds,
    },
    null,
    1,
  );
}
