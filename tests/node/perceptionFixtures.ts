/**
 * The perception fixtures (`tests/fixtures/perception/`) and the models they need, for the node tests:
 * the images, MediaPipe's results on them (`tools/perception/mediapipe_reference.py`), and the ONNX
 * files of `public/models/perception/`, which are built (not committed) by the conversion step.
 */
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import type { RgbaImage } from '../../src/fit/perception/types';
import { decodePng } from '../e2e/png';

/** Folder of the perception ONNX files. */
export const MODELS_DIR = new URL('../../public/models/perception/', import.meta.url);
const IMAGES = new URL('../fixtures/perception/images/', import.meta.url);
const REFERENCE = new URL('../fixtures/perception/reference/', import.meta.url);

/** MediaPipe's detection, as the reference JSON holds it. */
export interface ReferenceDetection {
  score: number;
  /** xmin, ymin, width, height, normalised. */
  box: [number, number, number, number];
  /** `[K][2]`, normalised. */
  keypoints: [number, number][];
}

/** A rotated rectangle, normalised. */
export interface ReferenceRect {
  xCenter: number;
  yCenter: number;
  width: number;
  height: number;
  rotation: number;
}

/** One face of MediaPipe's face mesh. */
export interface ReferenceFace {
  detection: ReferenceDetection;
  roi: ReferenceRect;
  /** `[468][3]` x, y, z. */
  landmarks: number[][];
}

/** One hand of MediaPipe's hands. */
export interface ReferenceHand {
  detection: ReferenceDetection;
  roi: ReferenceRect;
  /** `[21][3]` x, y, z. */
  landmarks: number[][];
  /** `[21][3]` metres. */
  worldLandmarks: number[][];
  handedness: { label: string; score: number };
}

/** One image's reference (see the generator's doc for the fields). */
export interface PoseReference {
  image: string;
  sha256: string;
  width: number;
  height: number;
  detections: ReferenceDetection[];
  detection: ReferenceDetection;
  roi: ReferenceRect;
  faces: ReferenceFace[];
  hands: ReferenceHand[];
  /** MediaPipe's selfie segmentation at image resolution, subsampled as `mask`. */
  selfieMask: number[][];
  /** MediaPipe's holistic: the face found from the pose, and the hands (each null where none). */
  holistic: {
    faceLandmarks: number[][] | null;
    leftHandLandmarks: number[][] | null;
    rightHandLandmarks: number[][] | null;
  };
  /** `[33][5]` x, y, z, visibility, presence. */
  landmarks: number[][];
  /** `[33][3]` metres. */
  worldLandmarks: number[][];
  maskStride: number;
  /** `[ceil(H/s)][ceil(W/s)]`. */
  mask: number[][];
}

/** The reference of every fixture image, by image name. */
export function poseReferences(): PoseReference[] {
  return readdirSync(REFERENCE)
    .filter((f) => f.endsWith('.json'))
    .sort()
    .map((f) => JSON.parse(readFileSync(new URL(f, REFERENCE), 'utf8')) as PoseReference);
}

/** A fixture image as RGBA bytes. */
export function fixtureImage(name: string): RgbaImage {
  const png = decodePng(new Uint8Array(readFileSync(new URL(name, IMAGES))));
  return { width: png.width, height: png.height, data: png.data };
}

/** Reads a model file of {@link MODELS_DIR}. */
export async function loadModelFile(file: string): Promise<Uint8Array> {
  return new Uint8Array(readFileSync(new URL(file, MODELS_DIR)));
}

/**
 * Which of `files` are missing from {@link MODELS_DIR}, and the message a test gives for them: what
 * is missing and how to make it.
 */
export function missingModels(files: readonly string[]): { missing: string[]; message: string } {
  const missing = files.filter((f) => !existsSync(new URL(f, MODELS_DIR)));
  const message =
    `perception models missing from public/models/perception/: ${missing.join(', ')} ` +
    '(build them with the conversion step in tools/perception/, see docs/perception.md)';
  return { missing, message };
}
