/**
 * The perception networks the pipeline runs: file names under `public/models/perception/` and the
 * input and output shapes it decodes. Outputs are found by shape, not by tensor name, so that a
 * reconversion that renames them still loads, and one that changes a shape fails with a clear error.
 */

/** One network: its file and the shapes of its single NHWC float input and of each output it reads. */
export interface ModelSpec<Role extends string = string> {
  /** File name under the models folder. */
  readonly file: string;
  /** `[1,H,W,3]`, NHWC, float32. */
  readonly input: readonly [1, number, number, 3];
  /** Shape of each output, by the role the pipeline gives it (shapes must be distinct). */
  readonly outputs: Readonly<Record<Role, readonly number[]>>;
}

/** BlazePose's detector (`pose_detection.tflite`, densified, as ONNX). */
export const POSE_DETECTION_MODEL: ModelSpec<'boxes' | 'scores'> = {
  file: 'pose_detection.onnx',
  input: [1, 224, 224, 3],
  outputs: { boxes: [1, 2254, 12], scores: [1, 2254, 1] },
};

/** BlazePose full (`pose_landmark_full.tflite`, `model_complexity: 1`): 33 + 6 landmarks, heatmap, mask. */
export const POSE_LANDMARK_MODEL: ModelSpec<'landmarks' | 'presence' | 'segmentation' | 'heatmap' | 'world'> = {
  file: 'pose_landmark_full.onnx',
  input: [1, 256, 256, 3],
  outputs: {
    landmarks: [1, 195],
    presence: [1, 1],
    segmentation: [1, 256, 256, 1],
    heatmap: [1, 64, 64, 39],
    world: [1, 117],
  },
};
