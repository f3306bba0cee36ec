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

/**
 * Draws `photo` into `canvas` (longest side `side` CSS pixels) and, once fitted, the detected keypoints
 * and their skeleton in green, the fitted body's projected keypoints in orange and, when the photo
 * shows several people, each one's detection box, numbered (the fitted one solid). Keypoints below
 * visibility 0.5 are left out.
 */
export function drawFitOverlay(
  canvas: HTMLCanvasElement,
  photo: ImageBitmap,
  side: number,
  result: PhotoFitResult | null,
): void {
  const scale = side / Math.max(photo.width, photo.height);
  canvas.width = Math.round(photo.width * scale);
  canvas.height = Math.round(photo.height * scale);
  const g = canvas.getContext('2d');
  if (!g) return;
  g.drawImage(photo, 0, 0, canvas.width, canvas.height);
  if (!result) return;
  const { keypoints, visibility } = result.input;
  const seen = (i: number) => visibility[i] >= 0.5;
  const points = (xy: ArrayLike<number>, colour: string, bones: boolean) => {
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
  };
  points(keypoints, '#3ddc84', true);
  points(result.fit.projected, '#ff9f1c', false);
  if (result.people.length < 2) return;
  result.people.forEach((d, i) => {
    g.strokeStyle = i === result.person ? '#ffffff' : 'rgba(255,255,255,0.45)';
    g.setLineDash(i === result.person ? [] : [4, 4]);
    g.lineWidth = 1;
    g.strokeRect(d.xmin * canvas.width, d.ymin * canvas.height, d.width * canvas.width, d.height * canvas.height);
    g.fillStyle = g.strokeStyle;
    g.fillText(`${i + 1}`, d.xmin * canvas.width + 3, d.ymin * canvas.height + 11);
  });
  g.setLineDash([]);
}
