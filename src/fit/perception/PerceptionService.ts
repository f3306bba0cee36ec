import { PerceptionError } from './PerceptionError';
import type { PosePipeline } from './PosePipeline';
import type { PerceptionRequest, PerceptionResponse } from './protocol';
import type { RgbaImage } from './types';

/** Posts a response, transferring the listed buffers. */
export type PostResponse = (message: PerceptionResponse, transfer: Transferable[]) => void;

/** How the service gets what it runs; the Worker entry gives the browser's, tests give Node's. */
export interface PerceptionServiceHooks {
  /** Creates the pipeline (fetches and loads the models); called once, on the first run. */
  createPipeline(): Promise<PosePipeline>;
  /** Reads an `ImageBitmap` into RGBA bytes (an `OffscreenCanvas` in the Worker). */
  readBitmap(bitmap: ImageBitmap): RgbaImage;
}

interface Job {
  id: number;
  image: ImageBitmap | RgbaImage;
  person?: number;
  controller: AbortController;
}

function isRgba(image: ImageBitmap | RgbaImage): image is RgbaImage {
  return 'data' in image;
}

/**
 * The Worker's side of perception, free of Worker globals so that it runs in Node: runs requests one
 * at a time in arrival order (one onnxruntime session cannot run twice at once), reports progress,
 * cancels, and turns every failure into an `error` response with a code.
 */
export class PerceptionService {
  private readonly post: PostResponse;
  private readonly hooks: PerceptionServiceHooks;
  private pipeline: Promise<PosePipeline> | null = null;
  private readonly queue: Job[] = [];
  private current: Job | null = null;

  /**
   * @param post sends a response to the page
   * @param hooks how to make the pipeline and read bitmaps
   */
  constructor(post: PostResponse, hooks: PerceptionServiceHooks) {
    this.post = post;
    this.hooks = hooks;
  }

  /** Handles one request from the page (`configure` is the Worker entry's). */
  handle(request: PerceptionRequest): void {
    if (request.type === 'pose') {
      const { id, image, person } = request;
      this.queue.push({ id, image, person, controller: new AbortController() });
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
    const { id, controller } = job;
    const progress = (stage: 'load' | 'detect' | 'landmarks' | 'done', fraction: number) =>
      this.post({ type: 'progress', id, stage, fraction }, []);
    try {
      const image = isRgba(job.image) ? job.image : this.hooks.readBitmap(job.image);
      if (!isRgba(job.image)) job.image.close();
      if (!this.pipeline) {
        progress('load', 0);
        this.pipeline = this.hooks.createPipeline();
        // A failed load is not cached: the next run tries again (the file may have been a network blip).
        this.pipeline.catch(() => {
          this.pipeline = null;
        });
      }
      const pipeline = await this.pipeline;
      const result = await pipeline.run(image, {
        person: job.person,
        signal: controller.signal,
        onProgress: (stage, fraction) => progress(stage, 0.1 + 0.9 * fraction),
      });
      const p = result.pose;
      const transfer = [
        p.landmarks,
        p.auxiliary,
        p.worldLandmarks,
        p.mask,
        ...result.detections.map((d) => d.keypoints),
      ];
      this.post(
        { type: 'result', id, result },
        transfer.map((a) => a.buffer as ArrayBuffer),
      );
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
