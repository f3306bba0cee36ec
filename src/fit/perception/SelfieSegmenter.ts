import type { Ort } from '../../kinematics/loadOrt';
import { cropToTensor } from './cropToTensor';
import { SELFIE_SEGMENTATION_MODEL } from './modelSpecs';
import { type ModelLoader, openModel } from './openModels';
import type { PerceptionModel, PerceptionModelOptions } from './PerceptionModel';
import { wholeImageRect } from './roi';
import type { RgbaImage } from './types';

/** What {@link SelfieSegmenter.run} returns. */
export interface SelfieMask {
  /** `[H,W]` row-major at the image's resolution: probability that the pixel shows a person. */
  mask: Float32Array;
  /** Milliseconds per stage: `preprocess`, `inference`, `resize`. */
  timings: { preprocess: number; inference: number; resize: number };
}

/**
 * Resizes a map as OpenCV's `cv::resize` with `INTER_LINEAR` does (pixel centres aligned, edges
 * clamped): what `TensorsToSegmentationCalculator` does on the CPU to reach the output size.
 * @param map `[h,w]` row-major
 * @returns `[outH,outW]` row-major
 */
export function resizeBilinear(map: Float32Array, w: number, h: number, outW: number, outH: number): Float32Array {
  if (map.length !== w * h) throw new Error(`resizeBilinear: a ${w}×${h} map needs ${w * h} values, has ${map.length}`);
  const out = new Float32Array(outW * outH);
  const sx = w / outW;
  const sy = h / outH;
  for (let y = 0; y < outH; y++) {
    const fy = Math.min(h - 1, Math.max(0, (y + 0.5) * sy - 0.5));
    const y0 = Math.floor(fy);
    const y1 = Math.min(h - 1, y0 + 1);
    const ty = fy - y0;
    for (let x = 0; x < outW; x++) {
      const fx = Math.min(w - 1, Math.max(0, (x + 0.5) * sx - 0.5));
      const x0 = Math.floor(fx);
      const x1 = Math.min(w - 1, x0 + 1);
      const tx = fx - x0;
      const top = map[y0 * w + x0] * (1 - tx) + map[y0 * w + x1] * tx;
      const bottom = map[y1 * w + x0] * (1 - tx) + map[y1 * w + x1] * tx;
      out[y * outW + x] = top * (1 - ty) + bottom * ty;
    }
  }
  return out;
}

/**
 * MediaPipe's selfie segmentation (`SelfieSegmentationCpu`, general model): the whole image
 * stretched to 256×256 in [0,1], the network's probabilities resized back to the image. A mask of
 * every person in the photo, where the pose model's mask is of the chosen person's crop.
 */
export class SelfieSegmenter {
  private readonly model: PerceptionModel<'mask'>;

  private constructor(model: PerceptionModel<'mask'>) {
    this.model = model;
  }

  /**
   * Loads and checks the network.
   * @throws PerceptionError `model-missing`, `model-corrupt` or `model-mismatch`
   */
  static async create(ort: Ort, load: ModelLoader, options: PerceptionModelOptions = {}): Promise<SelfieSegmenter> {
    return new SelfieSegmenter(await openModel(ort, load, SELFIE_SEGMENTATION_MODEL, options));
  }

  /** The person mask of `image`. */
  async run(image: RgbaImage): Promise<SelfieMask> {
    const t0 = performance.now();
    const [, h, w] = this.model.spec.input;
    const crop = cropToTensor(image, wholeImageRect(image.width, image.height), {
      width: w,
      height: h,
      range: [0, 1],
      border: 'zero',
      keepAspectRatio: false,
    });
    const t1 = performance.now();
    const { mask } = await this.model.run(crop.tensor);
    const t2 = performance.now();
    const full = resizeBilinear(mask, w, h, image.width, image.height);
    return { mask: full, timings: { preprocess: t1 - t0, inference: t2 - t1, resize: performance.now() - t2 } };
  }

  /** Releases the session. */
  async dispose(): Promise<void> {
    await this.model.dispose();
  }
}
