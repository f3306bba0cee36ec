import { POSE_DETECTION_DECODER } from './decodeDetections';
import type { SsdDetectorConfig } from './SsdDetector';
import { POSE_DETECTION_ANCHORS } from './ssdAnchors';

/**
 * The three detectors' options, as the `mediapipe==0.10.14` wheel's graphs set them (read from the
 * `.binarypb` files with their subgraphs expanded; docs/perception-runtime.md, "Constants").
 */

/** `PoseDetectionCpu`: 224², [−1,1]; keypoints hip centre, full-body size point, shoulder centre, upper-body size point. */
export const POSE_DETECTOR: SsdDetectorConfig = {
  anchors: POSE_DETECTION_ANCHORS,
  decoder: POSE_DETECTION_DECODER,
  nmsThreshold: 0.3,
  range: [-1, 1],
};

/** `PalmDetectionCpu` (hand_landmark_tracking_cpu): 192², [0,1]; 7 keypoints, 0 the wrist, 2 the middle finger's base. */
export const PALM_DETECTOR: SsdDetectorConfig = {
  anchors: { ...POSE_DETECTION_ANCHORS, inputWidth: 192, inputHeight: 192, strides: [8, 16, 16, 16] },
  decoder: {
    ...POSE_DETECTION_DECODER,
    numBoxes: 2016,
    numCoords: 18,
    numKeypoints: 7,
    xScale: 192,
    yScale: 192,
    wScale: 192,
    hScale: 192,
  },
  nmsThreshold: 0.3,
  range: [0, 1],
};

/** `FaceDetectionShortRangeCpu`: 128², [−1,1]; 6 keypoints, 0 and 1 the eyes. */
export const FACE_DETECTOR: SsdDetectorConfig = {
  anchors: { ...POSE_DETECTION_ANCHORS, inputWidth: 128, inputHeight: 128, strides: [8, 16, 16, 16] },
  decoder: {
    ...POSE_DETECTION_DECODER,
    numBoxes: 896,
    numCoords: 16,
    numKeypoints: 6,
    xScale: 128,
    yScale: 128,
    wScale: 128,
    hScale: 128,
  },
  nmsThreshold: 0.3,
  range: [-1, 1],
};
