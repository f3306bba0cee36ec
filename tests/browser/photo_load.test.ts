import { describe, expect, it } from 'vitest';
import { loadPhoto } from '../../src/fit/photo/loadPhoto';
import { PhotoError } from '../../src/fit/photo/PhotoError';
import expected from '../fixtures/photo/expected.json';

const base = new URL('/tests/fixtures/photo/', location.href);

async function fixture(name: string): Promise<File> {
  const response = await fetch(new URL(name, base));
  return new File([await response.blob()], name);
}

/** RGB at (x, y) of a bitmap, read back through a canvas. */
function pixel(bitmap: ImageBitmap, x: number, y: number): number[] {
  const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
  const context = canvas.getContext('2d');
  if (!context) throw new Error('no 2d context');
  context.drawImage(bitmap, 0, 0);
  return Array.from(context.getImageData(x, y, 1, 1).data.subarray(0, 3));
}

const isRed = (p: number[]) => p[0] > 200 && p[2] < 60;
const isBlue = (p: number[]) => p[2] > 200 && p[0] < 60;

/**
 * Where the stored picture's red left half ends up once the orientation is applied (TIFF 6.0 / EXIF:
 * 2 mirrors left-right, 3 turns 180°, 4 mirrors top-bottom, 5 transposes, 6 turns 90° clockwise to view so
 * the stored left edge becomes the top, 7 transposes the other way, 8 turns 90° counter-clockwise).
 */
const RED_SIDE: Record<number, 'left' | 'right' | 'top' | 'bottom'> = {
  1: 'left',
  2: 'right',
  3: 'right',
  4: 'left',
  5: 'top',
  6: 'top',
  7: 'bottom',
  8: 'bottom',
};

describe('loadPhoto', () => {
  for (const [name, want] of Object.entries(expected)) {
    it(`${name}: upright ${want.width}×${want.height}, EXIF read`, async () => {
      const photo = await loadPhoto(await fixture(name), { minSide: 16 });
      expect([photo.width, photo.height]).toEqual([want.width, want.height]);
      expect([photo.sourceWidth, photo.sourceHeight]).toEqual([want.width, want.height]);
      expect(photo.format).toBe(want.format);
      expect(photo.exif.focalLength35mm).toBe(want.focalLength35mm ?? undefined);
      const side = RED_SIDE[want.orientation ?? 1];
      const { width: w, height: h } = photo;
      const [near, far] =
        side === 'left' || side === 'right'
          ? [pixel(photo.bitmap, w / 4, h / 2), pixel(photo.bitmap, (3 * w) / 4, h / 2)]
          : [pixel(photo.bitmap, w / 2, h / 4), pixel(photo.bitmap, w / 2, (3 * h) / 4)];
      const redFirst = side === 'left' || side === 'top';
      expect(isRed(redFirst ? near : far), `red on the ${side}`).toBe(true);
      expect(isBlue(redFirst ? far : near), 'blue opposite').toBe(true);
      photo.bitmap.close();
    });
  }

  it('downscales the longest side to maxSide, keeping the aspect', async () => {
    const photo = await loadPhoto(await fixture('rotated-6-focal-28.jpg'), { maxSide: 32, minSide: 16 });
    expect([photo.width, photo.height]).toEqual([24, 32]);
    expect([photo.sourceWidth, photo.sourceHeight]).toEqual([48, 64]);
    photo.bitmap.close();
  });

  it('refuses an empty file, text, a cut JPEG and a photo below minSide, each with its reason', async () => {
    const refusal = async (file: Blob, options = {}) => {
      try {
        await loadPhoto(file, options);
      } catch (error) {
        expect(error).toBeInstanceOf(PhotoError);
        return error as PhotoError;
      }
      throw new Error('loadPhoto accepted it');
    };
    expect((await refusal(new File([], 'empty.jpg'))).code).toBe('empty');
    const text = await refusal(new File(['name,height\nA,1.8\n'], 'people.csv', { type: 'text/csv' }));
    expect(text.code).toBe('not-an-image');
    expect(text.message).toBe('"people.csv" is not a JPEG, PNG or WebP image (its type says text/csv).');
    const jpeg = new Uint8Array(await (await fixture('plain.jpg')).arrayBuffer());
    const cut = await refusal(new File([jpeg.subarray(0, 40)], 'cut.jpg'));
    expect(cut.code).toBe('unreadable');
    expect(cut.message).toMatch(/^"cut\.jpg" looks like a JPEG but cannot be decoded/);
    const small = await refusal(await fixture('plain.png'), { minSide: 100 });
    expect(small.code).toBe('too-small');
    expect(small.message).toContain('64×48');
  });
});
