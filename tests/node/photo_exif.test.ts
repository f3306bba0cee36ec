import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { readPhotoExif, sniffPhotoFormat } from '../../src/fit/photo/exif';

const dir = join(import.meta.dirname, '../fixtures/photo');
/** Written by Pillow (tools/perception/photo_fixtures.py), an EXIF writer independent of exif.ts. */
const expected: Record<string, { format: string; orientation: number | null; focalLength35mm: number | null }> =
  JSON.parse(readFileSync(join(dir, 'expected.json'), 'utf8'));

describe('readPhotoExif and sniffPhotoFormat on files Pillow wrote', () => {
  const files = readdirSync(dir).filter((f) => /\.(jpg|png|webp)$/.test(f));
  it('covers every fixture listed', () => {
    expect(files.sort()).toEqual(Object.keys(expected).sort());
  });
  for (const file of files) {
    it(`${file}: format, orientation and 35 mm focal length as written`, () => {
      const bytes = new Uint8Array(readFileSync(join(dir, file)));
      const want = expected[file];
      expect(sniffPhotoFormat(bytes)).toBe(want.format);
      const exif = readPhotoExif(bytes);
      expect(exif.orientation).toBe(want.orientation ?? undefined);
      expect(exif.focalLength35mm).toBe(want.focalLength35mm ?? undefined);
    });
  }
});

describe('bad bytes', () => {
  it('names no format for text, GIF, an empty file or a lone JPEG marker', () => {
    expect(sniffPhotoFormat(new TextEncoder().encode('hello, not an image'))).toBeNull();
    expect(sniffPhotoFormat(new TextEncoder().encode('GIF89a....'))).toBeNull();
    expect(sniffPhotoFormat(new Uint8Array())).toBeNull();
    expect(sniffPhotoFormat(new Uint8Array([0xff, 0xd8]))).toBeNull();
  });

  it('reads no tags from an EXIF block cut anywhere, and never throws', () => {
    const bytes = new Uint8Array(readFileSync(join(dir, 'rotated-6-focal-28.jpg')));
    for (let n = 0; n <= 120; n++) {
      const exif = readPhotoExif(bytes.subarray(0, n));
      // Cut before the Exif IFD's entry the focal length cannot be read; a partial tag is never invented.
      if (exif.focalLength35mm !== undefined) expect(exif.focalLength35mm).toBe(28);
      if (exif.orientation !== undefined) expect(exif.orientation).toBe(6);
    }
  });

  it('ignores an out-of-range orientation and a corrupt byte-order mark', () => {
    const bytes = new Uint8Array(readFileSync(join(dir, 'rotated-6-focal-28.jpg')));
    const tiff = findTiff(bytes);
    expect(tiff).toBeGreaterThan(0);
    const bad = bytes.slice();
    bad[tiff] = 0x58;
    expect(readPhotoExif(bad)).toEqual({});
    const orientationValue = findEntry(bytes, tiff, 0x0112);
    const nine = bytes.slice();
    new DataView(nine.buffer).setUint16(orientationValue, 9, bytes[tiff] === 0x49);
    expect(readPhotoExif(nine).orientation).toBeUndefined();
    expect(readPhotoExif(nine).focalLength35mm).toBe(28);
  });
});

/** Offset of the TIFF header ("II" or "MM") after JPEG's "Exif\0\0". */
function findTiff(bytes: Uint8Array): number {
  for (let i = 0; i + 6 < bytes.length; i++) {
    if (String.fromCharCode(...bytes.subarray(i, i + 6)) === 'Exif\0\0') return i + 6;
  }
  return -1;
}

/** Offset of the value of IFD0's entry `tag` in the TIFF block at `tiff` (either byte order). */
function findEntry(bytes: Uint8Array, tiff: number, tag: number): number {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const little = bytes[tiff] === 0x49;
  const ifd = tiff + view.getUint32(tiff + 4, little);
  for (let i = 0; i < view.getUint16(ifd, little); i++) {
    const entry = ifd + 2 + 12 * i;
    if (view.getUint16(entry, little) === tag) return entry + 8;
  }
  throw new Error(`tag ${tag} not found`);
}
