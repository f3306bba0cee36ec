/**
 * The two EXIF tags the fitter uses, read from the bytes of a JPEG (APP1 `Exif\0\0`), PNG (`eXIf` chunk)
 * or WebP (RIFF `EXIF` chunk): the orientation (which the browser's decoder applies, so the fitter must
 * know the turned size) and the 35 mm equivalent focal length (the camera's field of view).
 */

/** The image formats the fitter accepts. */
export type PhotoFormat = 'jpeg' | 'png' | 'webp';

/** The EXIF tags read from a photo; a tag the file does not carry is `undefined`. */
export interface PhotoExif {
  /** Orientation (0x0112): 1–8 as in the TIFF/EXIF specification (1 upright, 6 turned 90° clockwise to view). */
  orientation?: number;
  /** FocalLengthIn35mmFilm (0xA405) in millimetres, > 0. */
  focalLength35mm?: number;
}

const TAG_ORIENTATION = 0x0112;
const TAG_EXIF_IFD = 0x8769;
const TAG_FOCAL_35MM = 0xa405;

/** The format of `bytes` from its signature, or `null` when it is none of JPEG, PNG and WebP. */
export function sniffPhotoFormat(bytes: Uint8Array): PhotoFormat | null {
  if (bytes.length >= 3 && bytes[0] === 0xff && bytes[1] === 0xd8 && bytes[2] === 0xff) return 'jpeg';
  const png = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];
  if (bytes.length >= 8 && png.every((b, i) => bytes[i] === b)) return 'png';
  if (bytes.length >= 12 && ascii(bytes, 0, 4) === 'RIFF' && ascii(bytes, 8, 4) === 'WEBP') return 'webp';
  return null;
}

/** The EXIF tags of a photo's bytes (`{}` when it has no EXIF block or the block is malformed). */
export function readPhotoExif(bytes: Uint8Array): PhotoExif {
  const tiff = findTiff(bytes);
  return tiff ? readTiff(tiff) : {};
}

function ascii(bytes: Uint8Array, at: number, length: number): string {
  return String.fromCharCode(...bytes.subarray(at, at + length));
}

/** The TIFF block (starting at its byte-order mark) inside a JPEG, PNG or WebP, or `null`. */
function findTiff(bytes: Uint8Array): Uint8Array | null {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  switch (sniffPhotoFormat(bytes)) {
    case 'jpeg': {
      let at = 2;
      while (at + 4 <= bytes.length && bytes[at] === 0xff) {
        const marker = bytes[at + 1];
        if (marker === 0xda || marker === 0xd9) return null;
        const length = view.getUint16(at + 2);
        if (marker === 0xe1 && length >= 8 && ascii(bytes, at + 4, 6) === 'Exif\0\0') {
          return bytes.subarray(at + 10, Math.min(bytes.length, at + 2 + length));
        }
        at += 2 + length;
      }
      return null;
    }
    case 'png': {
      let at = 8;
      while (at + 8 <= bytes.length) {
        const length = view.getUint32(at);
        const type = ascii(bytes, at + 4, 4);
        if (type === 'eXIf') return bytes.subarray(at + 8, Math.min(bytes.length, at + 8 + length));
        if (type === 'IDAT' || type === 'IEND') return null;
        at += 12 + length;
      }
      return null;
    }
    case 'webp': {
      let at = 12;
      while (at + 8 <= bytes.length) {
        const type = ascii(bytes, at, 4);
        const length = view.getUint32(at + 4, true);
        if (type === 'EXIF') {
          const block = bytes.subarray(at + 8, Math.min(bytes.length, at + 8 + length));
          // Some writers keep JPEG's "Exif\0\0" prefix inside the chunk.
          return ascii(block, 0, 6) === 'Exif\0\0' ? block.subarray(6) : block;
        }
        at += 8 + length + (length & 1);
      }
      return null;
    }
    default:
      return null;
  }
}

/** Orientation from IFD0 and the focal length from the Exif IFD of a TIFF block; malformed entries are skipped. */
function readTiff(tiff: Uint8Array): PhotoExif {
  if (tiff.length < 8) return {};
  const view = new DataView(tiff.buffer, tiff.byteOffset, tiff.byteLength);
  const order = ascii(tiff, 0, 2);
  if (order !== 'II' && order !== 'MM') return {};
  const little = order === 'II';
  if (view.getUint16(2, little) !== 42) return {};
  const out: PhotoExif = {};
  const ifd0 = readIfd(view, view.getUint32(4, little), little);
  const orientation = ifd0.get(TAG_ORIENTATION);
  if (orientation !== undefined && orientation >= 1 && orientation <= 8) out.orientation = orientation;
  const exifAt = ifd0.get(TAG_EXIF_IFD);
  if (exifAt !== undefined) {
    const focal = readIfd(view, exifAt, little).get(TAG_FOCAL_35MM);
    if (focal !== undefined && focal > 0) out.focalLength35mm = focal;
  }
  return out;
}

/** Tag → value of an IFD's SHORT and LONG entries with one value (the only kind these tags take). */
function readIfd(view: DataView, at: number, little: boolean): Map<number, number> {
  const tags = new Map<number, number>();
  if (at + 2 > view.byteLength) return tags;
  const count = view.getUint16(at, little);
  for (let i = 0; i < count; i++) {
    const entry = at + 2 + 12 * i;
    if (entry + 12 > view.byteLength) break;
    const tag = view.getUint16(entry, little);
    const type = view.getUint16(entry + 2, little);
    if (view.getUint32(entry + 4, little) !== 1) continue;
    if (type === 3) tags.set(tag, view.getUint16(entry + 8, little));
    else if (type === 4) tags.set(tag, view.getUint32(entry + 8, little));
  }
  return tags;
}
