import type { FacePipeline } from './FacePipeline';
import type { HandPipeline } from './HandPipeline';
import { PerceptionError, throwIfCancelled } from './PerceptionError';
import type { PosePipeline } from './PosePipeline';
import type {
  PerceiveOptions,
  PerceptionRequest,
  PerceptionResponse,
  PerceptionResult,
  PerceptionStage,
} from './protocol';
import type { SelfieSegmenter } from './SelfieSegmenter';
import type { RgbaImage } from './types';

/** Posts a response, transferring the listed buffers. */
export type PostResponse = (message: PerceptionResponse, transfer: Transferable[]) => void;

/** How the service gets what it runs; the Worker entry gives the browser's, tests give Node's. */
export interface PerceptionServiceHooks {
  /** Creates the pose pipeline (fetches and loads its models); called on the first run. */
  createPosePipeline(): Promise<PosePipeline>;
  /** Creates the hand pipeline; called on the first run that asks for hands. */
  createHandPipeline(): Promise<HandPipeline>;
  /** Creates the face pipeline; called on the first run that asks for a face. */
  createFacePipeline(): Promise<FacePipeline>;
  /** Creates the selfie segmenter; called on the first run that asks for its mask. */
  createSelfieSegmenter(): Promise<SelfieSegmenter>;
  /** Reads an `ImageBitmap` into RGBA bytes (an `OffscreenCanvas` in the Worker). */
  readBitmap(bitmap: ImageBitmap): RgbaImage;
}

interface Job {
  id: number;
  image: ImageBitmap | RgbaImage;
  options: PerceiveOptions;
  controller: AbortController;
}

function isRgba(image: ImageBitmap | RgbaImage): image is RgbaImage {
  return 'data' in image;
}

/** A pipeline made once and kept; a failed creation is forgotten so that the next run tries again. */
interface Lazy<T> {
  /** Whether creation has started (and not failed). */
  started(): boolean;
  /** The pipeline, created on the first call. */
  get(): Promise<T>;
}

function lazy<T>(make: () => Promise<T>): Lazy<T> {
  let value: Promise<T> | null = null;
  return {
    started: () => value !== null,
    get() {
      if (!value) {
        const made = make();
        value = made;
        made.catch(() => {
          if (value === made) value = null;
        });
      }
      return value;
    },
  };
}

/** The typed arrays of a result, each its own buffer, to transfer rather than copy. */
function buffersOf(result: PerceptionResult): ArrayBuffer[] {
  const { pose, hands, face } = result;
  const arrays: Float32Array[] = [pose.pose.landmarks, pose.pose.auxiliary, pose.pose.worldLandmarks, pose.pose.mask];
  for (const d of pose.detections) arrays.push(d.keypoints);
  for (const p of hands?.palms ?? []) arrays.push(p.keypoints);
  for (const h of hands?.hands ?? []) arrays.push(h.landmarks, h.worldLandmarks);
  for (const d of face?.detections ?? []) arrays.push(d.keypoints);
  for (const f of face?.faces ?? []) arrays.push(f.landmarks);
  if (result.selfie) arrays.push(result.selfie.mask);
  // A palm or face detection appears in its list and in its hand or face: transfer each buffer once.
  return [...new Set(arrays.map((a) => a.buffer as ArrayBuffer))];
}

/**
 * The Worker's side of perception, free of Worker globals so that it runs in Node: runs requests one
 * at a time in arrival order (one onnxruntime session cannot run twice at once), loads each
 * pipeline's models on the first run that needs them, reports progress, cancels, and turns every
 * failure into an `error` response with a code.
 */
export class PerceptionService {
  private readonly post: PostResponse;
  private readonly hooks: PerceptionServiceHooks;
  private readonly pose: Lazy<PosePipeline>;
  private readonly hands: Lazy<HandPipeline>;
  private readonly face: Lazy<FacePipeline>;
  private readonly selfie: Lazy<SelfieSegmenter>;
  private readonly queue: Job[] = [];
  private current: Job | null = null;

  /**
   * @param post sends a response to the page
   * @param hooks how to make the pipelines and read bitmaps
   */
  constructor(post: PostResponse, hooks: PerceptionServiceHooks) {
    this.post = post;
    this.hooks = hooks;
    this.pose = lazy(() => hooks.createPosePipeline());
    this.hands = lazy(() => hooks.createHandPipeline());
    this.face = lazy(() => hooks.createFacePipeline());
    this.selfie = lazy(() => hooks.createSelfieSegmenter());
  }

  /** Handles one request from the page (`configure` is the Worker entry's). */
  handle(request: PerceptionRequest): void {
    if (request.type === 'perceive') {
      const { id, image, options } = request;
      this.queue.push({ id, image, options, controller: new AbortController() });
      void this.drain();
    } else if (request.type === 'cancel') {
      const queued = this.queue.findIndex((j) => j.id === request.id);
      if (queued >= 0) {
        const [job] = this.queue.splice(queued, 1);
        this.fail(job.id, new PerceptionError('cancelled', 'perception cancelled before it started'));
      } else if (this.current?.id === request.id) this.current.controller.abort();
    }
  }

  private async drain(): Promise<void> {
    if (this.current) return;
    for (let job = this.queue.shift(); job; job = this.queue.shift()) {
      this.current = job;
      await this.runJob(job);
      this.current = null;
    }
  }

  private async runJob(job: Job): Promise<void> {
    const { id, controller, options } = job;
    const signal = controller.signal;
    const progress = (stage: PerceptionStage, fraction: number) =>
      this.post({ type: 'progress', id, stage, fraction }, []);
    try {
      const image = isRgba(job.image) ? job.image : this.hooks.readBitmap(job.image);
      if (!isRgba(job.image)) job.image.close();
      const loading =
        !this.pose.started() ||
        (options.hands && !this.hands.started()) ||
        (options.face && !this.face.started()) ||
        (options.selfieMask && !this.selfie.started());
      if (loading) progress('load', 0);
      const [pose, hands, face, selfie] = await Promise.all([
        this.pose.get(),
        options.hands ? this.hands.get() : null,
        options.face ? this.face.get() : null,
        options.selfieMask ? this.selfie.get() : null,
      ]);
      const share = 0.9 / (1 + (hands ? 1 : 0) + (face ? 1 : 0) + (selfie ? 1 : 0));
      let at = 0.1 + share;
      const result: PerceptionResult = {
        pose: await pose.run(image, {
          person: options.person,
          signal,
          onProgress: (stage, f) => {
            if (stage !== 'done') progress(stage, 0.1 + share * f);
          },
        }),
      };
      if (hands) {
        progress('hands', at);
        at += share;
        result.hands = await hands.run(image, { signal });
      }
      if (face) {
        progress('face', at);
        at += share;
        // Holistic's way: the chosen person's face, found from their pose (and small faces too).
        result.face = await face.runFromPose(image, result.pose.pose.landmarks, { signal });
      }
      if (selfie) {
        progress('selfie', at);
        await throwIfCancelled(signal, 'the selfie mask');
        result.selfie = await selfie.run(image);
      }
      progress('done', 1);
      this.post({ type: 'result', id, result }, buffersOf(result));
    } catch (e) {
      this.fail(id, e);
    }
  }

  private fail(id: number, e: unknown): void {
    if (e instanceof PerceptionError) {
      this.post({ type: 'error', id, code: e.code, message: e.message, bestScore: e.bestScore }, []);
    } else {
      this.post({ type: 'error', id, code: 'internal', message: e instanceof Error ? e.message : String(e) }, []);
    }
  }
}
