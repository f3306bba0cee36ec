import type { PhotoFitResult } from '../fit/PhotoFitter';

/** BlazePose's skeleton: pairs of landmark indices drawn as bones. */
const BONES: readonly [number, number][] = [
  [11, 12],
  [11, 13],
  [13, 15],
  [12, 14],
  [14, 16],
  [11, 23],
  [12, 24],
  [23, 24],
  [23, 25],
  [25, 27],
  [27, 29],
  [29, 31],
  [27, 31],
  [24, 26],
  [26, 28],
  [28, 30],
  [30, 32],
  [28, 32],
  [0, 2],
  [0, 5],
  [2, 7],
  [5, 8],
  [9, 10],
];

/** What the overlay shows over the photo. */
export type OverlayMode = 'detections' | 'fitted';

/** Options of {@link drawFitOverlay}. */
export interface FitOverlayOptions {
  /** `detections`: the person mask (blue), keypoints and skeleton (green); `fitted`: the fitted body, shaded. */
  mode: OverlayMode;
  /** `[F,4]` the model's base quads, indexing `result.mesh` (needed for `fitted`). */
  faces?: Uint32Array;
}

/**
 * Draws `photo` into `canvas` (longest side `side` pixels) and, once fitted, either the detections (the
 * person mask, the keypoints and their skeleton, each person's box when there are several) or the fitted
 * body through the fitted camera with its projected keypoints (orange). Keypoints below visibility 0.5
 * are left out.
 */
export function drawFitOverlay(
  canvas: HTMLCanvasElement,
  photo: ImageBitmap,
  side: number,
  result: PhotoFitResult | null,
  options: FitOverlayOptions = { mode: 'detections' },
): void {
  const scale = side / Math.max(photo.width, photo.height);
  canvas.width = Math.round(photo.width * scale);
  canvas.height = Math.round(photo.height * scale);
  const g = canvas.getContext('2d');
  if (!g) return;
  g.drawImage(photo, 0, 0, canvas.width, canvas.height);
  if (!result) return;
  if (options.mode === 'fitted') {
    if (options.faces) drawMesh(g, result, options.faces, scale);
    drawPoints(g, result.fit.projected, result.input.visibility, scale, '#ff9f1c', false);
    return;
  }
  drawMask(g, result, photo.width, photo.height);
  drawPoints(g, result.input.keypoints, result.input.visibility, scale, '#3ddc84', true);
  drawPeople(g, result, canvas.width, canvas.height);
}

function drawPoints(
  g: CanvasRenderingContext2D,
  xy: ArrayLike<number>,
  visibility: ArrayLike<number>,
  scale: number,
  colour: string,
  bones: boolean,
): void {
  const seen = (i: number) => visibility[i] >= 0.5;
  g.strokeStyle = colour;
  g.fillStyle = colour;
  g.lineWidth = 2;
  if (bones) {
    for (const [a, b] of BONES) {
      if (!seen(a) || !seen(b)) continue;
      g.beginPath();
      g.moveTo(xy[2 * a] * scale, xy[2 * a + 1] * scale);
      g.lineTo(xy[2 * b] * scale, xy[2 * b + 1] * scale);
      g.stroke();
    }
  }
  for (let i = 0; i < visibility.length; i++) {
    if (!seen(i)) continue;
    g.beginPath();
    g.arc(xy[2 * i] * scale, xy[2 * i + 1] * scale, 2.5, 0, 2 * Math.PI);
    g.fill();
  }
}

/** The person mask `[H,W]` at the photo's resolution, blue where it is above one half. */
function drawMask(g: CanvasRenderingContext2D, result: PhotoFitResult, width: number, height: number): void {
  const mask = result.perception.pose.pose.mask;
  if (!mask || mask.length !== width * height) return;
  const image = new ImageData(width, height);
  for (let i = 0; i < mask.length; i++) {
    image.data[4 * i] = 40;
    image.data[4 * i + 1] = 120;
    image.data[4 * i + 2] = 255;
    image.data[4 * i + 3] = mask[i] > 0.5 ? 110 : 0;
  }
  const layer = new OffscreenCanvas(width, height);
  layer.getContext('2d')?.putImageData(image, 0, 0);
  g.drawImage(layer, 0, 0, g.canvas.width, g.canvas.height);
}

function drawPeople(g: CanvasRenderingContext2D, result: PhotoFitResult, width: number, height: number): void {
  if (result.people.length < 2) return;
  result.people.forEach((d, i) => {
    g.strokeStyle = i === result.person ? '#ffffff' : 'rgba(255,255,255,0.45)';
    g.setLineDash(i === result.person ? [] : [4, 4]);
    g.lineWidth = 1;
    g.strokeRect(d.xmin * width, d.ymin * height, d.width * width, d.height * height);
    g.fillStyle = g.strokeStyle;
    g.fillText(`${i + 1}`, d.xmin * width + 3, d.ymin * height + 11);
  });
  g.setLineDash([]);
}

/**
 * The fitted base mesh's front faces, far to near, shaded by how squarely they face the camera, drawn
 * opaque on a layer that is then laid over the photo at 60 % so that overlaps do not darken.
 */
function drawMesh(g: CanvasRenderingContext2D, result: PhotoFitResult, faces: Uint32Array, scale: number): void {
  const { positions: p, pixels } = result.mesh;
  const count = p.length / 3;
  const quads: { f: number; z: number; shade: number }[] = [];
  for (let f = 0; f < faces.length / 4; f++) {
    const [a, b, c, d] = [faces[4 * f], faces[4 * f + 1], faces[4 * f + 2], faces[4 * f + 3]];
    if (Math.max(a, b, c, d) >= count) continue;
    // Area normal (c − a) × (d − b): outward for the model's counter-clockwise quads.
    const e1 = [p[3 * c] - p[3 * a], p[3 * c + 1] - p[3 * a + 1], p[3 * c + 2] - p[3 * a + 2]];
    const e2 = [p[3 * d] - p[3 * b], p[3 * d + 1] - p[3 * b + 1], p[3 * d + 2] - p[3 * b + 2]];
    const n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
    const centre = [0, 1, 2].map((k) => (p[3 * a + k] + p[3 * b + k] + p[3 * c + k] + p[3 * d + k]) / 4);
    const facing = -(n[0] * centre[0] + n[1] * centre[1] + n[2] * centre[2]);
    if (facing <= 0) continue;
    const shade = facing / (Math.hypot(...n) * Math.hypot(...centre));
    quads.push({ f, z: -centre[2], shade });
  }
  quads.sort((x, y) => y.z - x.z);
  const layer = new OffscreenCanvas(g.canvas.width, g.canvas.height);
  const l = layer.getContext('2d');
  if (!l) return;
  for (const { f, shade } of quads) {
    const level = Math.round(90 + 165 * shade);
    l.fillStyle = `rgb(${level},${Math.round(level * 0.62)},${Math.round(level * 0.3)})`;
    l.beginPath();
    for (let k = 0; k < 4; k++) {
      const v = faces[4 * f + k];
      const x = pixels[2 * v] * scale;
      const y = pixels[2 * v + 1] * scale;
      if (k === 0) l.moveTo(x, y);
      else l.lineTo(x, y);
    }
    l.closePath();
    l.fill();
  }
  g.globalAlpha = 0.6;
  g.drawImage(layer, 0, 0);
  g.globalAlpha = 1;
}
