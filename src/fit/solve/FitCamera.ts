/** The 35 mm film frame's diagonal, mm: `FocalLengthIn35mmFilm` scales by the diagonal (CIPA DC-008). */
export const FILM_DIAGONAL_MM = Math.hypot(36, 24);

/**
 * 35 mm-equivalent focal length assumed when a photo has no EXIF `FocalLengthIn35mmFilm`: 35 mm, a
 * diagonal field of view of 63.4°, between a phone's main camera (26 mm, 79.5°) and a portrait lens.
 */
export const DEFAULT_FOCAL_35MM = 35;

/** A {@link FitCamera} as plain data (what the solver returns and a Worker posts). */
export interface FitCameraData {
  /** Image width, pixels. */
  width: number;
  /** Image height, pixels. */
  height: number;
  /** Focal length, pixels. */
  focalPx: number;
  /** Principal point `[2]`, pixels (the image centre). */
  principalPoint: [number, number];
  /** Vertical field of view, degrees (three.js `PerspectiveCamera.fov`). */
  fovYDegrees: number;
  /** Where the focal length came from. */
  focalSource: 'exif' | 'default';
}

/**
 * A pinhole camera at the world origin in three.js's convention (looking down −Z, +Y up, +X right),
 * so the fitted body's root rotation and translation carry the extrinsics. A point X = (x, y, z) with
 * depth d = −z > 0 projects to u = c_u + f·x/d, v = c_v − f·y/d (pixels, v down, origin top-left).
 */
export class FitCamera {
  /** Image width, pixels. */
  readonly width: number;
  /** Image height, pixels. */
  readonly height: number;
  /** Focal length f, pixels. */
  readonly focalPx: number;
  /** Where {@link FitCamera.focalPx} came from. */
  readonly focalSource: 'exif' | 'default';

  /** @throws Error for a non-positive or non-finite size or focal length */
  constructor(width: number, height: number, focalPx: number, focalSource: 'exif' | 'default' = 'exif') {
    for (const [what, v] of [
      ['image width', width],
      ['image height', height],
      ['focal length', focalPx],
    ] as const) {
      if (!Number.isFinite(v) || v <= 0) throw new Error(`FitCamera: ${what} must be a positive number, got ${v}`);
    }
    this.width = width;
    this.height = height;
    this.focalPx = focalPx;
    this.focalSource = focalSource;
  }

  /**
   * The camera of a `width`×`height` photo from its EXIF `FocalLengthIn35mmFilm` (mm), or
   * {@link DEFAULT_FOCAL_35MM} when absent: f = f₃₅ / 43.27 mm · the image diagonal in pixels.
   */
  static fromFocal35mm(width: number, height: number, focal35mm?: number): FitCamera {
    if (focal35mm !== undefined && (!Number.isFinite(focal35mm) || focal35mm <= 0)) {
      throw new Error(`FitCamera: FocalLengthIn35mmFilm must be a positive number of mm, got ${focal35mm}`);
    }
    const f35 = focal35mm ?? DEFAULT_FOCAL_35MM;
    return new FitCamera(
      width,
      height,
      (f35 / FILM_DIAGONAL_MM) * Math.hypot(width, height),
      focal35mm ? 'exif' : 'default',
    );
  }

  /** Principal point u, pixels. */
  get cu(): number {
    return this.width / 2;
  }

  /** Principal point v, pixels. */
  get cv(): number {
    return this.height / 2;
  }

  /**
   * Projects points `[N,3]` (metres, camera = world frame) to `uv` `[N,2]` pixels; with `jacobian`
   * `[N,2,3]` row-major also ∂(u,v)/∂(x,y,z) per point.
   * @throws Error when a point is not in front of the camera (d ≤ 0)
   */
  project(points: ArrayLike<number>, uv: Float64Array, jacobian?: Float64Array): void {
    const f = this.focalPx;
    for (let n = 0; n < points.length / 3; n++) {
      const [x, y, z] = [points[3 * n], points[3 * n + 1], points[3 * n + 2]];
      const d = -z;
      if (!(d > 0)) throw new Error(`FitCamera.project: point ${n} is not in front of the camera (depth ${d} m)`);
      uv[2 * n] = this.cu + (f * x) / d;
      uv[2 * n + 1] = this.cv - (f * y) / d;
      if (!jacobian) continue;
      const j = 6 * n;
      jacobian[j] = f / d;
      jacobian[j + 1] = 0;
      jacobian[j + 2] = (f * x) / (d * d);
      jacobian[j + 3] = 0;
      jacobian[j + 4] = -f / d;
      jacobian[j + 5] = (-f * y) / (d * d);
    }
  }

  /** Whether every point of `points` `[N,3]` is in front of the camera (depth −z > 0). */
  seesAll(points: ArrayLike<number>): boolean {
    for (let n = 2; n < points.length; n += 3) if (!(points[n] < 0)) return false;
    return true;
  }

  /** The point at depth `d` metres whose projection is pixel (u, v): `[3]`. */
  unproject(u: number, v: number, d: number): [number, number, number] {
    return [((u - this.cu) * d) / this.focalPx, (-(v - this.cv) * d) / this.focalPx, -d];
  }

  /** Plain data, with three.js's vertical field of view. */
  toData(): FitCameraData {
    return {
      width: this.width,
      height: this.height,
      focalPx: this.focalPx,
      principalPoint: [this.cu, this.cv],
      fovYDegrees: (2 * Math.atan(this.height / 2 / this.focalPx) * 180) / Math.PI,
      focalSource: this.focalSource,
    };
  }
}
