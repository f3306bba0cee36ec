/**
 * The perception networks the pipelines run: file names under `public/models/perception/` and the
 * input and output shapes they decode. Outputs are found by shape, not by tensor name, so that a
 * reconversion that renames them still loads, and one that changes a shape fails with a clear error.
 * Where two outputs share a shape (the hand model's screen and world landmarks, its presence and
 * handedness) they are told apart by their order in the file, which is the TFLite graph's.
 */

/** An output's shape, and which of the file's outputs of that shape it is (0: the first) where several share it. */
export type OutputShape = readonly number[] | { readonly shape: readonly number[]; readonly nth: number };

/** One network: its file and the shapes of its single NHWC float input and of each output it reads. */
export interface ModelSpec<Role extends string = string> {
  /** File name under the models folder. */
  readonly file: string;
  /** `[1,H,W,3]`, NHWC, float32. */
  readonly input: readonly [1, number, number, 3];
  /** Shape of each output, by the role the pipeline gives it. */
  readonly outputs: Readonly<Record<Role, OutputShape>>;
}

/** The dimensions of an {@link OutputShape}. */
export function shapeOf(output: OutputShape): readonly number[] {
  return 'shape' in output ? output.shape : output;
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

/** MediaPipe's palm detector (`palm_detection_full.tflite`, holistic's and hands' `model_complexity: 1`). */
export const PALM_DETECTION_MODEL: ModelSpec<'boxes' | 'scores'> = {
  file: 'palm_detection_full.onnx',
  input: [1, 192, 192, 3],
  outputs: { boxes: [1, 2016, 18], scores: [1, 2016, 1] },
};

/** Hand landmarks (`hand_landmark_full.tflite`): 21 points, presence, handedness, 21 world points. */
export const HAND_LANDMARK_MODEL: ModelSpec<'landmarks' | 'presence' | 'handedness' | 'world'> = {
  file: 'hand_landmark_full.onnx',
  input: [1, 224, 224, 3],
  outputs: {
    landmarks: { shape: [1, 63], nth: 0 },
    presence: { shape: [1, 1], nth: 0 },
    handedness: { shape: [1, 1], nth: 1 },
    world: { shape: [1, 63], nth: 1 },
  },
};

/** BlazeFace short range (`face_detection_short_range.tflite`). */
export const FACE_DETECTION_MODEL: ModelSpec<'boxes' | 'scores'> = {
  file: 'face_detection_short_range.onnx',
  input: [1, 128, 128, 3],
  outputs: { boxes: [1, 896, 16], scores: [1, 896, 1] },
};

/** Face mesh (`face_landmark.tflite`, without attention): 468 points and a face flag. */
export const FACE_LANDMARK_MODEL: ModelSpec<'landmarks' | 'presence'> = {
  file: 'face_landmark.onnx',
  input: [1, 192, 192, 3],
  outputs: { landmarks: [1, 1, 1, 1404], presence: [1, 1, 1, 1] },
};

/** MediaPipe's selfie segmentation (general, 256², `model_selection: 0`; ConvTranspose fixed for ONNX). */
export const SELFIE_SEGMENTATION_MODEL: ModelSpec<'mask'> = {
  file: 'selfie_segmentation.onnx',
  input: [1, 256, 256, 3],
  outputs: { mask: [1, 256, 256, 1] },
};
