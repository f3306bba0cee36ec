/**
 * Plane polygon helpers for the girths. Every polygon and point set here is `[n,2]` (u, v)
 * interleaved, metres (the sections pass (x, z)).
 */

/**
 * The convex hull of `points` `[n,2]` (Andrew's monotone chain), counter-clockwise, without collinear
 * points. Fewer than three distinct points come back as they are.
 * @returns `[m,2]` hull vertices
 */
export function convexHull(points: ArrayLike<number>): Float64Array {
  const n = points.length / 2;
  const order = Array.from({ length: n }, (_, i) => i).sort(
    (a, b) => points[a * 2] - points[b * 2] || points[a * 2 + 1] - points[b * 2 + 1],
  );
  const cross = (o: number, a: number, b: number) =>
    (points[a * 2] - points[o * 2]) * (points[b * 2 + 1] - points[o * 2 + 1]) -
    (points[a * 2 + 1] - points[o * 2 + 1]) * (points[b * 2] - points[o * 2]);
  const chain = (indices: number[]): number[] => {
    const out: number[] = [];
    for (const i of indices) {
      while (out.length >= 2 && cross(out[out.length - 2], out[out.length - 1], i) <= 0) out.pop();
      out.push(i);
    }
    return out;
  };
  if (n < 3) return Float64Array.from(points);
  const lower = chain(order);
  const upper = chain(order.slice().reverse());
  const hull = lower.slice(0, -1).concat(upper.slice(0, -1));
  const out = new Float64Array(hull.length * 2);
  hull.forEach((i, k) => {
    out[k * 2] = points[i * 2];
    out[k * 2 + 1] = points[i * 2 + 1];
  });
  return out;
}

/** Length [m] of the closed polygon `[n,2]`, its last point joined to its first. */
export function perimeter(polygon: ArrayLike<number>): number {
  const n = polygon.length / 2;
  let sum = 0;
  for (let i = 0; i < n; i++) {
    const j = (i + 1) % n;
    sum += Math.hypot(polygon[j * 2] - polygon[i * 2], polygon[j * 2 + 1] - polygon[i * 2 + 1]);
  }
  return sum;
}

/** Whether the point (u, v) lies inside the closed polygon `[n,2]` (even-odd rule). */
export function containsPoint(polygon: ArrayLike<number>, u: number, v: number): boolean {
  const n = polygon.length / 2;
  let inside = false;
  for (let i = 0; i < n; i++) {
    const j = (i + 1) % n;
    const [ui, vi, uj, vj] = [polygon[i * 2], polygon[i * 2 + 1], polygon[j * 2], polygon[j * 2 + 1]];
    if (vi > v !== vj > v && u < ui + ((v - vi) * (uj - ui)) / (vj - vi)) inside = !inside;
  }
  return inside;
}
