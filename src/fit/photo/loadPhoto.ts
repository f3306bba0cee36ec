import { type PhotoExif, type PhotoFormat, readPhotoExif, sniffPhotoFormat } from './exif';
import { applyOrientation, decoderAppliesOrientation } from './orientation';
import { PhotoError } from './PhotoError';

/** A decoded photo, upright (EXIF orientation applied) and no larger than the fitter needs. */
export interface Photo {
  /** The upright, downscaled pixels; the caller owns it (`close()` when done, or transfer it). */
  readonly bitmap: ImageBitmap;
  /** Width of `bitmap` in pixels. */
  readonly width: number;
  /** Height of `bitmap` in pixels. */
  readonly height: number;
  /** The file's format, from its signature (not its name or MIME type). */
  readonly format: PhotoFormat;
  /** The EXIF tags read from the file. */
  readonly exif: PhotoExif;
  /** Upright size of the file before downscaling, pixels. */
  readonly sourceWidth: number;
  /** Upright size of the file before downscaling, pixels. */
  readonly sourceHeight: number;
}

/** Options of {@link loadPhoto}. */
export interface LoadPhotoOptions {
  /** Longest side after downscaling, pixels (default 1280: BlazePose sees 256 px crops, more is wasted). */
  maxSide?: number;
  /** Shortest side a photo must have, pixels (default 64). */
  minSide?: number;
}

/**
 * Decodes a JPEG, PNG or WebP file the user dropped, pasted or picked, applies its EXIF orientation
 * and downscales it. The bytes stay in this page: nothing is uploaded.
 * @throws PhotoError `empty`, `not-an-image` (by signature), `unreadable` (the decoder refused it) or
 *   `too-small`
 */
export async function loadPhoto(file: Blob, options: LoadPhotoOptions = {}): Promise<Photo> {
  const maxSide = options.maxSide ?? 1280;
  const minSide = options.minSide ?? 64;
  const bytes = new Uint8Array(await file.arrayBuffer());
  const label = 'name' in file && typeof file.name === 'string' && file.name ? `"${file.name}"` : 'The file';
  if (bytes.length === 0) throw new PhotoError('empty', `${label} is empty.`);
  const format = sniffPhotoFormat(bytes);
  if (!format) {
    const type = file.type ? ` (its type says ${file.type})` : '';
    throw new PhotoError('not-an-image', `${label} is not a JPEG, PNG or WebP image${type}.`);
  }
  let decoded: ImageBitmap;
  try {
    decoded = await createImageBitmap(file, { imageOrientation: 'from-image' });
  } catch (error) {
    const reason = error instanceof Error ? `: ${error.message}` : '';
    throw new PhotoError('unreadable', `${label} looks like a ${format.toUpperCase()} but cannot be decoded${reason}.`);
  }
  const exif = readPhotoExif(bytes);
  if (exif.orientation && exif.orientation !== 1 && !(await decoderAppliesOrientation(format))) {
    const upright = await applyOrientation(decoded, exif.orientation);
    decoded.close();
    decoded = upright;
  }
  const sourceWidth = decoded.width;
  const sourceHeight = decoded.height;
  if (Math.min(sourceWidth, sourceHeight) < minSide) {
    decoded.close();
    throw new PhotoError(
      'too-small',
      `${label} is ${sourceWidth}×${sourceHeight} pixels; a photo for fitting needs at least ${minSide} on each side.`,
    );
  }
  const scale = Math.min(1, maxSide / Math.max(sourceWidth, sourceHeight));
  let bitmap = decoded;
  if (scale < 1) {
    bitmap = await createImageBitmap(decoded, {
      resizeWidth: Math.max(1, Math.round(sourceWidth * scale)),
      resizeHeight: Math.max(1, Math.round(sourceHeight * scale)),
      resizeQuality: 'high',
    });
    decoded.close();
  }
  return {
    bitmap,
    width: bitmap.width,
    height: bitmap.height,
    format,
    exif,
    sourceWidth,
    sourceHeight,
  };
}
