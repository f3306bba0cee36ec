/**
 * Stage 3, the surface from the mask: the exact distance transform against brute force, the signed
 * field's bilinear gradient, the rasteriser's coverage, the posed surface and its β^s Jacobian against
 * the crate's mesh path, the silhouette energy's IRLS gradient against central differences, and fits
 * on synthetic bodies with known β^s (docs/fitting.md, "Stage 3: surface from the silhouette").
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { fitInput } from '../../src/fit/PhotoFitter';
import type { PerceptionResult } from '../../src/fit/perception/protocol';
import { BodyKeypointModel } from '../../src/fit/solve/BodyKeypointModel';
import { DistanceField } from '../../src/fit/solve/DistanceField';
import { signedDistance, squaredDistanceTransform } from '../../src/fit/solve/distanceTransform';
import { maskOutline, outlineOf } from '../../src/fit/solve/fitSurface';
import { PosedSurface } from '../../src/fit/solve/PosedSurface';
import { rasteriseMesh } from '../../src/fit/solve/rasteriseMesh';
import { SilhouetteFitProblem } from '../../src/fit/solve/SilhouetteFitProblem';
import { shrinkMask } from '../../src/fit/solve/shrinkMask';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { normal, random } from './fitSynthetic';
import { loadDefaultModel } from './kinematicsModel';
import { makeSurfaceBody, maskOf, posedMesh } from './silhouetteSynthetic';

function bruteForce(seed: Uint8Array, W: number, H: number): Float64Array {
  const out = new Float64Array(W * H).fill(Number.POSITIVE_INFINITY);
  for (let y = 0; y < H; y++)
    for (let x = 0; x < W; x++)
      for (let j = 0; j < H; j++)
        for (let i = 0; i < W; i++)
          if (seed[j * W + i]) out[y * W + x] = Math.min(out[y * W + x], (x - i) ** 2 + (y - j) ** 2);
  return out;
}

describe('stage 3: distance transform and rasteriser', () => {
  it('gives the exact squared Euclidean distance of brute force on 40 random masks (1×1 to 31×23, densities 0 to 0.5)', () => {
    const u = random(11);
    let compared = 0;
    for (let t = 0; t < 40; t++) {
      const W = 1 + Math.floor(u() * 31);
      const H = 1 + Math.floor(u() * 23);
      const density = t % 8 === 0 ? 0 : 0.5 * u() ** 2;
      const seed = Uint8Array.from({ length: W * H }, () => (u() < density ? 1 : 0));
      const got = squaredDistanceTransform(seed, W, H);
      const want = bruteForce(seed, W, H);
      for (let i = 0; i < got.length; i++) {
        if (!Number.isFinite(want[i])) expect(got[i]).toBe(Number.POSITIVE_INFINITY);
        else expect(got[i]).toBe(want[i]);
        compared++;
      }
    }
    expect(compared).toBeGreaterThan(2000);
    expect(() => squaredDistanceTransform(new Uint8Array(5), 2, 3)).toThrow(/has 5 values, expected 2×3/);
  });

  it('signs the distance to the outline (+ outside, − inside) with zero on the pixel edges', () => {
    const [W, H] = [9, 7];
    const inside = Uint8Array.from({ length: W * H }, (_, i) => (i % W >= 3 && i % W <= 5 && i >= 2 * W ? 1 : 0));
    const d = signedDistance(inside, W, H);
    expect(d[4 * W + 4]).toBe(-1.5);
    expect(d[4 * W + 3]).toBe(-0.5);
    expect(d[4 * W + 2]).toBe(0.5);
    expect(d[4 * W + 0]).toBe(2.5);
    const field = DistanceField.fromMask({ width: W, height: H, data: Float32Array.from(inside) });
    expect(field.sample(3, 4.5)).toBeCloseTo(0, 12);
    expect(field.personSize).toBe(5);
  });

  it('samples the field bilinearly with its exact gradient (central differences within 4e-9 px/px at 200 points; measured 4.0e-10)', () => {
    const u = random(5);
    const [W, H] = [40, 30];
    const data = Float32Array.from({ length: W * H }, (_, i) => (Math.hypot((i % W) - 18, i / W - 14) < 9 ? 1 : 0));
    const field = DistanceField.fromMask({ width: W, height: H, data });
    const g = new Float64Array(2);
    const h = 1e-5;
    let worst = 0;
    for (let k = 0; k < 200; k++) {
      const [x, y] = [1 + u() * (W - 2), 1 + u() * (H - 2)];
      // Stay inside one bilinear cell: the gradient jumps across cell edges.
      if (Math.abs(((x - 0.5) % 1) - 0.5) > 0.49 || Math.abs(((y - 0.5) % 1) - 0.5) > 0.49) continue;
      field.sample(x, y, g);
      const du = (field.sample(x + h, y) - field.sample(x - h, y)) / (2 * h);
      const dv = (field.sample(x, y + h) - field.sample(x, y - h)) / (2 * h);
      worst = Math.max(worst, Math.abs(du - g[0]), Math.abs(dv - g[1]));
    }
    console.log(`field gradient vs central differences: ${worst.toExponential(2)}`);
    expect(worst).toBeLessThan(4e-9);
  });

  it('rejects a bad mask, naming what is wrong', () => {
    expect(() => DistanceField.fromMask({ width: 4, height: 4, data: new Float32Array(15) })).toThrow(
      /data has 15 values, expected 4×4 = 16/,
    );
    expect(() => DistanceField.fromMask({ width: 2, height: 2, data: Float32Array.of(0, 1, Number.NaN, 0) })).toThrow(
      /data\[2\] is NaN, not a probability/,
    );
    expect(() => DistanceField.fromMask({ width: 2, height: 2, data: new Uint8Array(4) })).toThrow(
      /no pixel is the person/,
    );
    expect(() => DistanceField.fromMask({ width: 2, height: 2, data: new Uint8Array(4).fill(255) })).toThrow(
      /every pixel is the person/,
    );
    expect(() => DistanceField.fromMask({ width: 1.5, height: 2, data: new Uint8Array(3) })).toThrow(
      /the size must be/,
    );
  });

  it("shrinks perception's mask so that the solver's map u·w/W puts its outline where it was, far from the origin too (within 0.7 mask px: the threshold's half pixel and a photo pixel's share; measured 0.41 and 0.49)", () => {
    const [W, H] = [1283, 962];
    // A person edge at u = 1200.3 and v = 900.6 of the photo, where a wrong scale would show.
    const p = Float32Array.from({ length: W * H }, (_, i) => (i % W < 1200 && Math.floor(i / W) < 900 ? 1 : 0));
    p.forEach((_, i) => {
      if (i % W === 1200 && Math.floor(i / W) < 900) p[i] = 0.3;
      if (Math.floor(i / W) === 900 && i % W < 1200) p[i] = 0.6;
    });
    const mask = shrinkMask(p, W, H);
    expect([mask.width, mask.height]).toEqual([428, 321]);
    expect(mask.data).toBeInstanceOf(Uint8Array);
    const field = DistanceField.fromMask(mask);
    const [sx, sy] = [mask.width / W, mask.height / H];
    const u = field.sample(1200.3 * sx, 400 * sy);
    const v = field.sample(600 * sx, 900.6 * sy);
    console.log(`shrunk mask outline at the mapped edge: ${u.toFixed(3)}, ${v.toFixed(3)} mask px`);
    expect(Math.abs(u)).toBeLessThan(0.7);
    expect(Math.abs(v)).toBeLessThan(0.7);
    expect(() => shrinkMask(new Float32Array(3), 2, 2)).toThrow(/has 3 values, expected 2×2/);
  });

  it("hands perception's mask to the solver shrunk to 640 px as bytes, and leaves out one without an outline", () => {
    const [W, H] = [1280, 960];
    const landmarks = new Float32Array(33 * 5);
    for (let i = 0; i < 33; i++) landmarks.set([0.5, 0.2 + (0.6 * i) / 32, 0, 0.9, 0.9], 5 * i);
    const perceive = (mask: Float32Array) =>
      ({ pose: { pose: { landmarks, mask }, detections: [], person: 0 } }) as unknown as PerceptionResult;
    const photo = { width: W, height: H, exif: {} };
    const person = Float32Array.from({ length: W * H }, (_, i) => (Math.abs((i % W) - 640) < 100 ? 0.9 : 0.05));
    const input = fitInput(photo, perceive(person));
    expect(input.mask?.width).toBe(640);
    expect(input.mask?.height).toBe(480);
    expect(input.mask?.data).toBeInstanceOf(Uint8Array);
    expect(input.mask?.data[240 * 640 + 320]).toBe(Math.round(Math.fround(0.9) * 255));
    expect(fitInput(photo, perceive(new Float32Array(W * H))).mask).toBeUndefined();
  });

  it('rasterises a rectangle to exactly its pixels and triangles to within their perimeter of their area', () => {
    const rect = rasteriseMesh(Float64Array.of(2, 1, 7, 1, 7, 4, 2, 4), Uint32Array.of(0, 1, 2, 3), 10, 6);
    expect(rect.reduce((s, v) => s + v, 0)).toBe(15);
    expect(rect[1 * 10 + 2]).toBe(1);
    expect(rect[1 * 10 + 7]).toBe(0);
    const u = random(3);
    for (let t = 0; t < 20; t++) {
      const p = Float64Array.from({ length: 6 }, () => 2 + 60 * u());
      // Either winding, as a triangle stored as a quad (a, b, c, c).
      const faces = t % 2 ? Uint32Array.of(0, 1, 2, 2) : Uint32Array.of(2, 1, 0, 0);
      const count = rasteriseMesh(p, faces, 64, 64).reduce((s, v) => s + v, 0);
      const area = Math.abs((p[2] - p[0]) * (p[5] - p[1]) - (p[3] - p[1]) * (p[4] - p[0])) / 2;
      const perimeter =
        Math.hypot(p[2] - p[0], p[3] - p[1]) +
        Math.hypot(p[4] - p[2], p[5] - p[3]) +
        Math.hypot(p[0] - p[4], p[1] - p[5]);
      expect(Math.abs(count - area)).toBeLessThanOrEqual(perimeter);
    }
  });
});

describe('stage 3: the surface model and its energy', () => {
  let model: BodyKeypointModel;
  beforeAll(async () => {
    model = BodyKeypointModel.create(await Kinematics.load(), await loadDefaultModel());
  });

  it("gives the posed vertices at β^s within 7e-6 m of the crate's mesh path (measured 7.3e-7, f32), and ∂x/∂β^s within 6e-6 m/σ of its central differences (measured 5.9e-7)", () => {
    const body = makeSurfaceBody(model, 2);
    const surface = PosedSurface.create(model, body.truth, null);
    const beta = body.surface;
    const ours = surface.positions(beta);
    const crate = posedMesh(model, body.truth, beta);
    let worst = 0;
    for (let k = 0; k < ours.length; k++) worst = Math.max(worst, Math.abs(ours[k] - crate[k]));
    const S = surface.componentCount;
    let worstJ = 0;
    let largest = 0;
    const J = new Float64Array(3 * S);
    for (const i of [0, 1, 7, 40, S - 1]) {
      const plus = new Float64Array(S);
      const minus = new Float64Array(S);
      plus[i] = 0.5;
      minus[i] = -0.5;
      const a = posedMesh(model, body.truth, plus);
      const b = posedMesh(model, body.truth, minus);
      for (let v = 0; v < surface.vertexCount; v += 7) {
        surface.vertexJacobian(v, J);
        for (let c = 0; c < 3; c++) {
          const fd = a[3 * v + c] - b[3 * v + c];
          largest = Math.max(largest, Math.abs(fd));
          worstJ = Math.max(worstJ, Math.abs(fd - J[c * S + i]));
        }
      }
    }
    console.log(
      `posed surface vs crate: ${worst.toExponential(2)} m; ∂x/∂β^s vs central differences ${worstJ.toExponential(2)} m/σ (largest ${largest.toFixed(4)})`,
    );
    expect(largest).toBeGreaterThan(1e-3);
    expect(worst).toBeLessThan(7e-6);
    expect(worstJ).toBeLessThan(6e-6);
  });

  it('finds the outline: at the true surface the outline vertices lie within 1 mask pixel of the mask outline on average (measured 0.64)', () => {
    const body = makeSurfaceBody(model, 4);
    const surface = PosedSurface.create(model, body.truth, null);
    const x = surface.positions(body.surface);
    const field = DistanceField.fromMask(maskOf(model, posedMesh(model, body.truth, body.surface), body.camera));
    const { vertices, uv } = outlineOf(surface, x, body.camera, field);
    let mean = 0;
    for (let n = 0; n < vertices.length; n++)
      mean += Math.abs(field.sample(uv[2 * n], uv[2 * n + 1])) / vertices.length;
    console.log(`outline: ${vertices.length} vertices, mean |D| ${mean.toFixed(3)} mask px`);
    expect(vertices.length).toBeGreaterThan(300);
    expect(mean).toBeLessThan(1);
  });

  it('has a gradient 2·J̃ᵀr̃ within 2e-8 of directional central differences of E, relative to ‖∇E‖ (measured 2.4e-9)', () => {
    const body = makeSurfaceBody(model, 6);
    const surface = PosedSurface.create(model, body.truth, null);
    const field = DistanceField.fromMask(maskOf(model, posedMesh(model, body.truth, body.surface), body.camera, 4));
    const outline = outlineOf(surface, surface.positions(new Float64Array(surface.componentCount)), body.camera, field);
    const points = maskOutline(field, 300);
    const maskVertices = Int32Array.from(
      { length: points.length / 2 },
      (_, k) => outline.vertices[(7 * k) % outline.vertices.length],
    );
    const problem = new SilhouetteFitProblem(surface, body.camera, field, {
      outline: outline.vertices,
      maskPoints: points,
      maskVertices,
    });
    const n = normal(random(9));
    const beta = Float64Array.from({ length: surface.componentCount }, () => 0.5 * n());
    const lin = problem.linearise(beta);
    const S = surface.componentCount;
    const grad = new Float64Array(S);
    for (let r = 0; r < lin.residuals.length; r++)
      for (let i = 0; i < S; i++) grad[i] += 2 * lin.jacobian[r * S + i] * lin.residuals[r];
    const norm = Math.hypot(...grad);
    let worst = 0;
    const h = 1e-6;
    for (let t = 0; t < 6; t++) {
      const dir = Float64Array.from({ length: S }, () => n());
      const len = Math.hypot(...dir);
      const step = (s: number) => problem.energy(beta.map((v, i) => v + (s * h * dir[i]) / len)).energy;
      const fd = (step(1) - step(-1)) / (2 * h);
      const an = grad.reduce((s, g, i) => s + (g * dir[i]) / len, 0);
      worst = Math.max(worst, Math.abs(fd - an) / norm);
    }
    console.log(`silhouette gradient vs central differences: ${worst.toExponential(2)} of ‖∇E‖ = ${norm.toFixed(2)}`);
    expect(lin.terms.outline).toBeGreaterThan(0);
    expect(lin.terms.reverse).toBeGreaterThan(0);
    expect(worst).toBeLessThan(2e-8);
  });
});
