import type { PhotoFormat } from './exif';

/**
 * 2×1 grey pictures tagged EXIF orientation 6 (written by Pillow): a decoder that applies the tag
 * returns them 1×2. Debian's Chromium 156.0.8078.149 applies it for JPEG and not for WebP (measured); browsers differ, so
 * the page asks its own decoder once per format.
 */
const PROBES: Record<PhotoFormat, string> = {
  jpeg: '/9j/4AAQSkZJRgABAQAAAQABAAD/4QAiRXhpZgAATU0AKgAAAAgAAQESAAMAAAABAAYAAAAAAAD/2wBDABALDA4MChAODQ4SERATGCgaGBYWGDEjJR0oOjM9PDkzODdASFxOQERXRTc4UG1RV19iZ2hnPk1xeXBkeFxlZ2P/2wBDARESEhgVGC8aGi9jQjhCY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2P/wAARCAABAAIDASIAAhEBAxEB/8QAHwAAAQUBAQEBAQEAAAAAAAAAAAECAwQFBgcICQoL/8QAtRAAAgEDAwIEAwUFBAQAAAF9AQIDAAQRBRIhMUEGE1FhByJxFDKBkaEII0KxwRVS0fAkM2JyggkKFhcYGRolJicoKSo0NTY3ODk6Q0RFRkdISUpTVFVWV1hZWmNkZWZnaGlqc3R1dnd4eXqDhIWGh4iJipKTlJWWl5iZmqKjpKWmp6ipqrKztLW2t7i5usLDxMXGx8jJytLT1NXW19jZ2uHi4+Tl5ufo6erx8vP09fb3+Pn6/8QAHwEAAwEBAQEBAQEBAQAAAAAAAAECAwQFBgcICQoL/8QAtREAAgECBAQDBAcFBAQAAQJ3AAECAxEEBSExBhJBUQdhcRMiMoEIFEKRobHBCSMzUvAVYnLRChYkNOEl8RcYGRomJygpKjU2Nzg5OkNERUZHSElKU1RVVldYWVpjZGVmZ2hpanN0dXZ3eHl6goOEhYaHiImKkpOUlZaXmJmaoqOkpaanqKmqsrO0tba3uLm6wsPExcbHyMnK0tPU1dbX2Nna4uPk5ebn6Onq8vP09fb3+Pn6/9oADAMBAAIRAxEAPwAooooA/9k=',
  png: 'iVBORw0KGgoAAAANSUhEUgAAAAIAAAABCAIAAAB7QOjdAAAAGmVYSWZNTQAqAAAACAABARIAAwAAAAEABgAAAAAAANZnS2kAAAAPSURBVHicY2xoaGBgYAAAB44BguWmdUQAAAAASUVORK5CYII=',
  webp: 'UklGRlIAAABXRUJQVlA4WAoAAAAIAAAAAQAAAAAAVlA4TBEAAAAvAQAAAAdQwAIWsP+BiOh/AABFWElGGgAAAE1NACoAAAAIAAEBEgADAAAAAQAGAAAAAAAA',
};

const applies = new Map<PhotoFormat, Promise<boolean>>();

/** Whether this browser's `createImageBitmap` applies a file's EXIF orientation for `format` (asked once). */
export function decoderAppliesOrientation(format: PhotoFormat): Promise<boolean> {
  let answer = applies.get(format);
  if (!answer) {
    const bytes = Uint8Array.from(atob(PROBES[format]), (c) => c.charCodeAt(0));
    answer = createImageBitmap(new Blob([bytes], { type: `image/${format}` })).then(
      (bitmap) => {
        const turned = bitmap.width === 1 && bitmap.height === 2;
        bitmap.close();
        return turned;
      },
      () => false,
    );
    applies.set(format, answer);
  }
  return answer;
}

/**
 * `bitmap` (as stored in the file) turned upright for EXIF `orientation` 1–8, a new bitmap; the canvas
 * transform maps a stored pixel (x, y) of a w×h picture to the upright picture (TIFF 6.0's table: 6 turns
 * the stored left edge into the top, 8 into the bottom, 5 and 7 transpose, 2 and 4 mirror).
 */
export function applyOrientation(bitmap: ImageBitmap, orientation: number): Promise<ImageBitmap> {
  const { width: w, height: h } = bitmap;
  const transforms: Record<number, [number, number, number, number, number, number]> = {
    2: [-1, 0, 0, 1, w, 0],
    3: [-1, 0, 0, -1, w, h],
    4: [1, 0, 0, -1, 0, h],
    5: [0, 1, 1, 0, 0, 0],
    6: [0, 1, -1, 0, h, 0],
    7: [0, -1, -1, 0, h, w],
    8: [0, -1, 1, 0, 0, w],
  };
  const transform = transforms[orientation];
  if (!transform) return createImageBitmap(bitmap);
  const turned = orientation >= 5;
  const canvas = new OffscreenCanvas(turned ? h : w, turned ? w : h);
  const context = canvas.getContext('2d');
  if (!context) throw new Error('applyOrientation: no 2D canvas context');
  context.setTransform(...transform);
  context.drawImage(bitmap, 0, 0);
  return createImageBitmap(canvas);
}
