/**
 * The girths' geometry on shapes with known answers: plane sections of a cylinder, a box and two
 * separate prisms built as quad meshes, their loops, the convex hull (against a brute-force check of
 * its defining property) and its perimeter, and point-in-polygon.
 */
import { describe, expect, it } from 'vitest';
import { MeshSlicer } from '../../src/measure/MeshSlicer';
import { containsPoint, convexHull, perimeter } from '../../src/measure/polygon';

/** A closed prism: the (x, z) outline `[n,2]` swept from y = 0 to `height` in `rings` − 1 bands, capped. */
function prism(outline: number[][], height: number, rings: number, offset = 0) {
  const n = outline.length;
  const positions: number[] = [];
  for (let r = 0; r < rings; r++) {
    for (const [x, z] of outline) positions.push(x, (height * r) / (rings - 1), z);
  }
  const quads: number[] = [];
  for (let r = 0; r + 1 < rings; r++) {
    for (let i = 0; i < n; i++) {
      const j = (i + 1) % n;
      quads.push(offset + r * n + i, offset + r * n + j, offset + (r + 1) * n + j, offset + (r + 1) * n + i);
    }
  }
  // Caps as fans of triangles (a, b, c, c) around a centre vertex.
  const [cx, cz] = outline.reduce(([a, b], [x, z]) => [a + x / n, b + z / n], [0, 0]);
  positions.push(cx, 0, cz, cx, height, cz);
  const bottom = offset + rings * n;
  for (let i = 0; i < n; i++) {
    const j = (i + 1) % n;
    quads.push(offset + j, offset + i, bottom, bottom);
    quads.push(offset + (rings - 1) * n + i, offset + (rings - 1) * n + j, bottom + 1, bottom + 1);
  }
  return { positions, quads };
}

function slicerOf(...meshes: { positions: number[]; quads: number[] }[]) {
  const positions = new Float32Array(meshes.flatMap((m) => m.positions));
  const slicer = new MeshSlicer(MeshSlicer.trianglesOfQuads(Uint32Array.from(meshes.flatMap((m) => m.quads))));
  slicer.setPositions(positions);
  return slicer;
}

const circle = (r: number, n: number, cx = 0, cz = 0) =>
  Array.from({ length: n }, (_, i) => [
    cx + r * Math.cos((2 * Math.PI * i) / n),
    cz + r * Math.sin((2 * Math.PI * i) / n),
  ]);

describe('plane sections and girths', () => {
  it('gives a cylinder of radius r the girth 2πr within the polygon error', () => {
    const r = 0.15;
    for (const n of [16, 64, 256]) {
      const slicer = slicerOf(prism(circle(r, n), 1, 11));
      const loops = slicer.loops(0.43);
      expect(loops).toHaveLength(1);
      // A point on each vertical edge and one on each quad's diagonal, which lies on the chord between
      // them (up to float32 rounding, so the hull may keep some: they add nothing to its perimeter).
      expect(loops[0].length / 2).toBe(2 * n);
      const girth = perimeter(convexHull(loops[0]));
      // The inscribed n-gon's perimeter 2nr·sin(π/n), up to the float32 rounding of the vertices (~1e-8 m each).
      expect(Math.abs(girth - 2 * n * r * Math.sin(Math.PI / n))).toBeLessThan(1e-6);
      // The polygon error 2πr − 2nr·sin(π/n) ≈ π³r/(3n²).
      expect(2 * Math.PI * r - girth).toBeGreaterThan(0);
      expect(2 * Math.PI * r - girth).toBeLessThan((Math.PI ** 3 * r) / (3 * n * n) + 1e-6);
    }
  });

  it('cuts a box in its rectangle, also through a ring of vertices', () => {
    const box = prism(
      [
        [-0.2, -0.1],
        [0.2, -0.1],
        [0.2, 0.1],
        [-0.2, 0.1],
      ],
      1,
      5,
    );
    const slicer = slicerOf(box);
    // 0.5 is a ring's height: its vertices count as above the plane, each edge is cut once.
    for (const h of [0.3, 0.5, 0.999]) {
      const loops = slicer.loops(h);
      expect(loops).toHaveLength(1);
      expect(perimeter(convexHull(loops[0]))).toBeCloseTo(2 * (0.4 + 0.2), 6);
    }
    expect(slicer.loops(-0.01)).toEqual([]);
    expect(slicer.loops(1.01)).toEqual([]);
  });

  it('hulls a concave section as a tape measure lies: across the hollow', () => {
    // An L: the hull closes the notch, so its perimeter is below the outline's.
    const outline = [
      [0, 0],
      [0.3, 0],
      [0.3, 0.1],
      [0.1, 0.1],
      [0.1, 0.3],
      [0, 0.3],
    ];
    const loop = slicerOf(prism(outline, 1, 3)).loops(0.25)[0];
    expect(perimeter(loop)).toBeCloseTo(1.2, 6);
    expect(perimeter(convexHull(loop))).toBeCloseTo(0.3 + 0.1 + Math.hypot(0.2, 0.2) + 0.1 + 0.3, 6);
  });

  it('keeps separate bodies in separate loops, and tells which holds a point', () => {
    const torso = prism(circle(0.15, 48), 1, 6);
    const arm = prism(circle(0.04, 24, 0.3, 0), 1, 6, torso.positions.length / 3);
    const loops = slicerOf(torso, arm).loops(0.5);
    expect(loops).toHaveLength(2);
    const holding = loops.filter((l) => containsPoint(l, 0.01, -0.02));
    expect(holding).toHaveLength(1);
    expect(perimeter(convexHull(holding[0]))).toBeCloseTo(2 * 48 * 0.15 * Math.sin(Math.PI / 48), 6);
    expect(loops.filter((l) => containsPoint(l, 0.3, 0.01))).toHaveLength(1);
    expect(loops.filter((l) => containsPoint(l, 0.22, 0))).toHaveLength(0);
  });

  it('finds the convex hull of scattered points: every point on the inner side of every hull edge', () => {
    let seed = 7;
    const random = () => {
      seed = (seed * 16807) % 2147483647;
      return seed / 2147483647 - 0.5;
    };
    const points = Float64Array.from({ length: 400 }, random);
    const hull = convexHull(points);
    const m = hull.length / 2;
    expect(m).toBeGreaterThan(5);
    for (let i = 0; i < m; i++) {
      const j = (i + 1) % m;
      for (let p = 0; p < points.length / 2; p++) {
        const cross =
          (hull[j * 2] - hull[i * 2]) * (points[p * 2 + 1] - hull[i * 2 + 1]) -
          (hull[j * 2 + 1] - hull[i * 2 + 1]) * (points[p * 2] - hull[i * 2]);
        expect(cross).toBeGreaterThanOrEqual(-1e-15);
      }
    }
    // Collinear points on a square's sides are dropped; the square's corners stay.
    const square = [0, 0, 0.5, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.5];
    expect(convexHull(square).length / 2).toBe(4);
    expect(perimeter(convexHull(square))).toBeCloseTo(4, 12);
  });

  it('names what is wrong with bad input', () => {
    expect(() => new MeshSlicer(new Uint32Array(4))).toThrow(/not \[T,3\]/);
    const slicer = new MeshSlicer(Uint32Array.from([0, 1, 2]));
    expect(() => slicer.setPositions(Float32Array.from([0, 0, 0, 1, Number.NaN, 0, 0, 1, 1]))).toThrow(
      /vertex 1 has y = NaN/,
    );
  });
});
