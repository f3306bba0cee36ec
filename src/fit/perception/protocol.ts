import type { FaceResult } from './FacePipeline';
import type { HandResult } from './HandPipeline';
import type { PerceptionErrorCode } from './PerceptionError';
import type { PoseResult, PoseStage } from './PosePipeline';
import type { SelfieMask } from './SelfieSegmenter';
import type { RgbaImage } from './types';

/**
 * Messages between the page and the perception Worker (`perception.worker.ts`). Results carry typed
 * arrays, which the Worker transfers rather than copies.
 */

/** Where the Worker finds its files: both on the page's own origin. */
export interface PerceptionConfig {
  /** Folder of the ONNX files (`<BASE_URL>models/perception/`), absolute URL. */
  modelsBase: string;
  /** Folder of onnxruntime-web's wasm files (default: loadOrt's, `<BASE_URL>ort/`), absolute URL. */
  ortBase?: string;
}

/** Page → Worker. */
export type PerceptionRequest =
  /** Sets the files' places; sent once, first. */
  | { type: 'configure'; config: PerceptionConfig }
  /** Detects people and the pose of `person` (default 0, the best); hands and face where asked. */
  | { type: 'perceive'; id: number; image: ImageBitmap | RgbaImage; options: PerceiveOptions }
  /** Cancels run `id` (queued or in flight; an in-flight network run stops at its next stage). */
  | { type: 'cancel'; id: number };

/** What a `perceive` request runs besides the pose. */
export interface PerceiveOptions {
  /** Which detected person (index, best first; default 0). */
  person?: number;
  /** Also run palm detection and hand landmarks (up to 2 hands). */
  hands?: boolean;
  /** Also find the chosen person's face from their pose and run the face mesh (holistic's way). */
  face?: boolean;
  /** Also run the selfie segmentation: a mask of every person, at the photo's resolution. */
  selfieMask?: boolean;
}

/** What a `perceive` request returns. */
export interface PerceptionResult {
  /** People, and the chosen person's landmarks and mask. */
  pose: PoseResult;
  /** Hands, where asked for. */
  hands?: HandResult;
  /** The chosen person's face, where asked for ({@link FacePipeline.runFromPose}). */
  face?: FaceResult;
  /** The selfie segmentation's mask, where asked for. */
  selfie?: SelfieMask;
}

/** Stages a run reports: the models' download and load, then {@link PoseStage}s, hands, face, selfie mask. */
export type PerceptionStage = 'load' | PoseStage | 'hands' | 'face' | 'selfie' | 'done';

/** Worker → page. */
export type PerceptionResponse =
  /** Run `id` reached `stage`; `fraction` of the whole run, 0 to 1. */
  | { type: 'progress'; id: number; stage: PerceptionStage; fraction: number }
  /** Run `id` finished. */
  | { type: 'result'; id: number; result: PerceptionResult }
  /** Run `id` failed; `code` is a {@link PerceptionErrorCode}, or `internal` for anything unforeseen. */
  | {
      type: 'error';
      id: number;
      code: PerceptionErrorCode | 'internal';
      message: string;
      bestScore?: number;
    };
