import { type PixelRect, padToAspect } from './roi';
import type { LetterboxPadding, RgbaImage } from './types';

/**
 * The rotated crop of an image into a network's input tensor, as MediaPipe's CPU
 * `ImageToTensorCalculator` makes it (OpenCV `warpPerspective` from the rectangle's corners onto the
 * tensor's, bilinear), written out in TypeScript so that it runs and is tested in Node as in a Worker.
 * Tensor pixel (i, j) samples the rectangle at its local coordinates (i/W − ½, j/H − ½) of its size,
 * and image pixel n sits at coordinate n: the mapping MediaPipe uses, half-pixel offsets included.
 * OpenCV's fixed-point bilinear is imitated where it matters: source coordinates on a 1/32-pixel grid
 * (`INTER_BITS` 5) and the result rounded to a byte before scaling (the warp runs on the 8-bit image).
 * On the fixture images that lowers the mean landmark difference to MediaPipe's own results
 * (astronaut.png 1.9 px → 0.37 px, body-front.png 0.25 → 0.11 px; docs/perception-runtime.md, "Agreement").
 */

/** What a crop reads outside the image: zeros, or the nearest edge pixel. */
export type BorderMode = 'zero' | 'replicate';

/** Options of {@link cropToTensor}. */
export interface CropOptions {
  /** Tensor width, pixels. */
  width: number;
  /** Tensor height, pixels. */
  height: number;
  /** Values a byte 0 and a byte 255 map to (pose detector: −1, 1; landmark models: 0, 1). */
  range: readonly [number, number];
  /** Outside the image (pose detector: zero; landmark models: replicate, MediaPipe's default). */
  border: BorderMode;
  /** Pad the rectangle to the tensor's aspect ratio first (MediaPipe's `keep_aspect_ratio`). */
  keepAspectRatio: boolean;
}

/** A crop and what it takes to map back from it. */
export interface TensorCrop {
  /** `[1,H,W,3]` NHWC row-major, RGB, scaled to the options' range. */
  tensor: Float32Array;
  /** The rectangle actually sampled, in image pixels (the input one grown to the tensor's aspect). */
  rect: PixelRect;
  /** Fractions of the tensor that are padding, for the letterbox removal. */
  padding: LetterboxPadding;
}

/**
 * Samples `rect` of `image` into a tensor.
 * @throws Error when the image's data does not hold width × height × 4 bytes or the rectangle is empty
 */
export function cropToTensor(image: RgbaImage, rect: PixelRect, options: CropOptions): TensorCrop {
  const { width: iw, height: ih, data } = image;
  if (!(iw > 0 && ih > 0) || data.length !== iw * ih * 4) {
    throw new Error(`cropToTensor: image of ${iw}×${ih} needs ${iw * ih * 4} RGBA bytes, has ${data.length}`);
  }
  if (!(rect.width > 0 && rect.height > 0)) {
    throw new Error(`cropToTensor: empty rectangle ${rect.width}×${rect.height}`);
  }
  const { width: tw, height: th, range, border } = options;
  const padded = options.keepAspectRatio
    ? padToAspect(rect, tw, th)
    : { rect, padding: { left: 0, top: 0, right: 0, bottom: 0 } };
  const r = padded.rect;
  const cos = Math.cos(r.rotation);
  const sin = Math.sin(r.rotation);
  const scale = (range[1] - range[0]) / 255;
  const offset = range[0];
  const tensor = new Float32Array(tw * th * 3);
  const zero = border === 'zero';
  const rgb = [0, 0, 0];
  const add = (x: number, y: number, w: number): void => {
    if (w === 0) return;
    if (zero) {
      if (x < 0 || y < 0 || x >= iw || y >= ih) return;
    } else {
      x = x < 0 ? 0 : x >= iw ? iw - 1 : x;
      y = y < 0 ? 0 : y >= ih ? ih - 1 : y;
    }
    const p = (y * iw + x) * 4;
    rgb[0] += data[p] * w;
    rgb[1] += data[p + 1] * w;
    rgb[2] += data[p + 2] * w;
  };
  for (let j = 0; j < th; j++) {
    const ly = (j / th - 0.5) * r.height;
    for (let i = 0; i < tw; i++) {
      const lx = (i / tw - 0.5) * r.width;
      const sx = Math.round((r.xCenter + cos * lx - sin * ly) * 32) / 32;
      const sy = Math.round((r.yCenter + sin * lx + cos * ly) * 32) / 32;
      const x0 = Math.floor(sx);
      const y0 = Math.floor(sy);
      const fx = sx - x0;
      const fy = sy - y0;
      rgb[0] = rgb[1] = rgb[2] = 0;
      add(x0, y0, (1 - fx) * (1 - fy));
      add(x0 + 1, y0, fx * (1 - fy));
      add(x0, y0 + 1, (1 - fx) * fy);
      add(x0 + 1, y0 + 1, fx * fy);
      const o = (j * tw + i) * 3;
      tensor[o] = Math.round(rgb[0]) * scale + offset;
      tensor[o + 1] = Math.round(rgb[1]) * scale + offset;
      tensor[o + 2] = Math.round(rgb[2]) * scale + offset;
    }
  }
  return { tensor, rect: r, padding: padded.padding };
}

/**
 * Warps a map computed on a crop (a segmentation mask) back onto the whole image: the inverse of
 * {@link cropToTensor}'s mapping, bilinear, zero outside the crop (MediaPipe's `WarpAffineCalculator`
 * with `BORDER_ZERO`).
 * @param map `[h,w]` row-major, one value per tensor pixel
 * @param rect the rectangle the crop sampled ({@link TensorCrop.rect}), image pixels
 * @returns `[H,W]` row-major at the image's resolution
 */
export function warpToImage(
  map: Float32Array,
  w: number,
  h: number,
  rect: PixelRect,
  imageWidth: number,
  imageHeight: number,
): Float32Array {
  if (map.length !== w * h) throw new Error(`warpToImage: a ${w}×${h} map needs ${w * h} values, has ${map.length}`);
  const out = new Float32Array(imageWidth * imageHeight);
  const cos = Math.cos(rect.rotation);
  const sin = Math.sin(rect.rotation);
  const at = (x: number, y: number): number => (x < 0 || y < 0 || x >= w || y >= h ? 0 : map[y * w + x]);
  for (let y = 0; y < imageHeight; y++) {
    const dy = y - rect.yCenter;
    for (let x = 0; x < imageWidth; x++) {
      const dx = x - rect.xCenter;
      const u = ((cos * dx + sin * dy) / rect.width + 0.5) * w;
      const v = ((-sin * dx + cos * dy) / rect.height + 0.5) * h;
      const x0 = Math.floor(u);
      const y0 = Math.floor(v);
      if (x0 < -1 || y0 < -1 || x0 >= w || y0 >= h) continue;
      const fx = u - x0;
      const fy = v - y0;
      out[y * imageWidth + x] =
        at(x0, y0) * (1 - fx) * (1 - fy) +
        at(x0 + 1, y0) * fx * (1 - fy) +
        at(x0, y0 + 1) * (1 - fx) * fy +
        at(x0 + 1, y0 + 1) * fx * fy;
    }
  }
  return out;
}
