import { CpuEvaluator } from '../kinematics/CpuEvaluator';
import type { Kinematics } from '../kinematics/Kinematics';
import type { AtlasModel } from '../model/AtlasModel';
import type { ModelSource } from '../model/ModelSource';
import { toModelSource } from '../model/toModelSource';
import { type Landmarks, pickLandmarks, SPINE_JOINTS } from './landmarks';
import { MeshSlicer } from './MeshSlicer';
import { containsPoint, convexHull, perimeter } from './polygon';

/** Spacing [m] of the planes the landmark scans try (docs/measurements.md, "Girths"). */
export const SCAN_STEP = 0.002;
/** The scans try every COARSE-th plane first, then the planes near the best of those. */
const COARSE = 5;
/** How far above the crotch [m] the hip scan starts: lower, the plane cuts the thighs apart. */
export const HIP_SCAN_START = 0.01;

/** The measures "Set … to" can reach by the skeleton alone. */
export type LengthMeasure = 'stature' | 'armSpan' | 'inseam';

/** What a body is measured from: its surface and skeleton (pose, translation and expression are not read). */
export interface MeasuredParameters {
  /** `[≤S]` surface coefficients β^s. */
  surface: ArrayLike<number>;
  /** `[≤K]` skeleton PCA coefficients β^k. */
  skeleton: ArrayLike<number>;
  /** `[≤A]` attribute offsets δℓ. */
  attributeOffsets: ArrayLike<number>;
}

/**
 * A body's measurements in the rest pose, metres (definitions: docs/measurements.md). A girth is
 * `null` where its plane found no torso section (a skeleton far outside the model's range).
 */
export interface Measurements {
  /** Floor (lowest sole vertex) to the top of the head. */
  stature: number;
  /** Biacromial breadth: acromion vertex to acromion vertex. */
  shoulderWidth: number;
  /** Fingertip to fingertip along the straightened arms and across the shoulder joints. */
  armSpan: number;
  /** Crotch height: floor to the lowest midline vertex. */
  inseam: number;
  /** Convex-hull perimeter of the torso's section just under the armpits. */
  chestGirth: number | null;
  /** The smallest torso girth over the lumbar spine: from the spine04 joint's plane to the spine02 joint's. */
  waistGirth: number | null;
  /** The largest torso girth from just above the crotch to the spine04 joint. */
  hipGirth: number | null;
  /** Heights above the floor [m] of the three girths' planes (`null` where not found). */
  levels: { chest: number | null; waist: number | null; hip: number | null };
}

/**
 * Measures bodies of one model in the rest pose (zero pose, zero translation, neutral face), on its own
 * base-level {@link CpuEvaluator}: the user's pose never changes a measurement. Landmarks are picked
 * once on the template ({@link pickLandmarks}). Not thread-safe; one per panel or solver.
 */
export class BodyMeasurer {
  /** The landmarks it measures between. */
  readonly landmarks: Landmarks;
  private readonly evaluator: CpuEvaluator;
  private readonly source: ModelSource;
  private readonly slicer: MeshSlicer;
  private readonly spine: number[];
  /** What the evaluator last evaluated, or null before the first measurement and after a failed one. */
  private last: { surface: Float32Array; coefficients: Float32Array; offsets: Float32Array } | null = null;

  private constructor(evaluator: CpuEvaluator, landmarks: Landmarks, source: ModelSource) {
    this.evaluator = evaluator;
    this.source = source;
    this.landmarks = landmarks;
    this.slicer = new MeshSlicer(landmarks.triangles);
    this.spine = SPINE_JOINTS.map((n) => landmarks.joint(n));
  }

  /**
   * A measurer of `model`'s bodies.
   * @param source `toModelSource(model)`, when the caller has it already
   * @throws Error naming what the model lacks for a landmark
   */
  static create(kinematics: Kinematics, model: AtlasModel, source: ModelSource = toModelSource(model)): BodyMeasurer {
    const evaluator = CpuEvaluator.create(kinematics, source, 'base');
    try {
      return new BodyMeasurer(evaluator, pickLandmarks(model, evaluator.rig.jointPositions), source);
    } catch (error) {
      evaluator.dispose();
      throw error;
    }
  }

  /**
   * `[A]` ℓ without the offsets: mean + Kᵀβ^k for the skeleton coefficients `coefficients` `[≤K]`, before
   * clamping (so that ℓ = this + δℓ, clamped to {@link BodyMeasurer.attributeRange}).
   */
  baseAttributes(coefficients: ArrayLike<number>): Float64Array {
    const { skeletonBasis, skeletonMean } = this.source.skeleton;
    const A = this.source.skeleton.attributeKinds.length;
    const out = new Float64Array(A);
    if (skeletonMean) out.set(skeletonMean);
    for (let n = 0; n < coefficients.length; n++) {
      for (let a = 0; a < A; a++) out[a] += coefficients[n] * skeletonBasis[n * A + a];
    }
    return out;
  }

  /** `[A]` each attribute's limits (the model's `skeletalAttributes[].min/max`; ±∞ where it has none). */
  get attributeRange(): { min: Float32Array; max: Float32Array } {
    return { min: this.evaluator.rig.attributeMin, max: this.evaluator.rig.attributeMax };
  }

  /** Every measurement of the body `p`. @throws KinematicsError on non-finite parameters */
  measure(p: MeasuredParameters): Measurements {
    this.evaluate(p);
    const x = this.evaluator.positions;
    const { floor, top } = this.extent(x);
    const crotch = this.crotch(x);
    this.slicer.setPositions(x);
    const chest = this.chestPlane(crotch);
    const hipStart = crotch + HIP_SCAN_START;
    const hip = this.extremeGirth(hipStart, Math.floor((this.jointY('spine04') - hipStart) / SCAN_STEP) + 1, 1);
    const waistStart = this.jointY('spine04');
    const waist = this.extremeGirth(waistStart, Math.floor((this.jointY('spine02') - waistStart) / SCAN_STEP) + 1, -1);
    const [aL, aR] = this.landmarks.acromion;
    return {
      stature: top - floor,
      shoulderWidth: this.distance(x, aL, x, aR),
      armSpan: this.armSpan(),
      inseam: crotch - floor,
      chestGirth: chest === null ? null : this.girth(chest),
      waistGirth: waist?.g ?? null,
      hipGirth: hip?.g ?? null,
      levels: {
        chest: chest === null ? null : chest - floor,
        waist: waist ? waist.h - floor : null,
        hip: hip ? hip.h - floor : null,
      },
    };
  }

  /** One of the lengths the skeleton solver drives, without the girths' scans (a fraction of {@link BodyMeasurer.measure}). */
  length(name: LengthMeasure, p: MeasuredParameters): number {
    this.evaluate(p);
    const x = this.evaluator.positions;
    if (name === 'armSpan') return this.armSpan();
    const { floor, top } = this.extent(x);
    return name === 'stature' ? top - floor : this.crotch(x) - floor;
  }

  /** Frees the evaluator's wasm memory. */
  dispose(): void {
    this.evaluator.dispose();
  }

  /**
   * Evaluates the rest-pose body of `p` unless the last evaluation was of the same surface and skeleton;
   * the blend shapes rerun only when the surface changed. A failed evaluation forgets the last body.
   */
  private evaluate(p: MeasuredParameters): void {
    const last = this.last;
    const surface = Float32Array.from(p.surface);
    const coefficients = Float32Array.from(p.skeleton);
    const offsets = Float32Array.from(p.attributeOffsets);
    const restChanged = !last || !sameValues(last.surface, surface);
    if (!restChanged && sameValues(last.coefficients, coefficients) && sameValues(last.offsets, offsets)) return;
    this.last = null;
    this.evaluator.setParams({
      surface,
      expression: [],
      skeleton: { coefficients, attributeOffsets: offsets },
      pose: { rotations: [], translation: [] },
    });
    this.evaluator.evaluate({ rest: restChanged });
    this.last = { surface, coefficients, offsets };
  }

  private extent(x: Float32Array): { floor: number; top: number } {
    const { start, count } = this.landmarks.body;
    let floor = Number.POSITIVE_INFINITY;
    let top = Number.NEGATIVE_INFINITY;
    for (let i = start; i < start + count; i++) {
      floor = Math.min(floor, x[i * 3 + 1]);
      top = Math.max(top, x[i * 3 + 1]);
    }
    return { floor, top };
  }

  private crotch(x: Float32Array): number {
    let low = Number.POSITIVE_INFINITY;
    for (const i of this.landmarks.midline) low = Math.min(low, x[i * 3 + 1]);
    return low;
  }

  private jointY(name: string): number {
    return this.evaluator.rig.jointPositions[this.landmarks.joint(name) * 3 + 1];
  }

  private distance(a: Float32Array, i: number, b: Float32Array, j: number): number {
    return Math.hypot(a[i * 3] - b[j * 3], a[i * 3 + 1] - b[j * 3 + 1], a[i * 3 + 2] - b[j * 3 + 2]);
  }

  private armSpan(): number {
    const x = this.evaluator.positions;
    const joints = this.evaluator.rig.jointPositions;
    const j = this.landmarks.joint;
    let span = this.distance(joints, j('upperarm01.L'), joints, j('upperarm01.R'));
    ['L', 'R'].forEach((side, k) => {
      const [shoulder, elbow, wrist] = ['upperarm01', 'lowerarm01', 'wrist'].map((n) => j(`${n}.${side}`));
      span += this.distance(joints, shoulder, joints, elbow) + this.distance(joints, elbow, joints, wrist);
      span += this.distance(x, this.landmarks.fingertips[k], joints, wrist);
    });
    return span;
  }

  /** (x, z) of the spine polyline at height `h`; below its lowest joint that joint's, above its highest that one's. */
  private spinePoint(h: number): [number, number] {
    const p = this.evaluator.rig.jointPositions;
    const chain = this.spine;
    for (let k = 0; k + 1 < chain.length; k++) {
      const a = chain[k] * 3;
      const b = chain[k + 1] * 3;
      if (p[a + 1] <= h && h <= p[b + 1] && p[b + 1] > p[a + 1]) {
        const t = (h - p[a + 1]) / (p[b + 1] - p[a + 1]);
        return [p[a] + t * (p[b] - p[a]), p[a + 2] + t * (p[b + 2] - p[a + 2])];
      }
    }
    const end = h < p[chain[0] * 3 + 1] ? chain[0] * 3 : chain[chain.length - 1] * 3;
    return [p[end], p[end + 2]];
  }

  /** The section loop at y = `h` that holds the spine, or null. */
  private torsoLoop(h: number): Float64Array | null {
    const [u, v] = this.spinePoint(h);
    for (const loop of this.slicer.loops(h)) if (loop.length >= 6 && containsPoint(loop, u, v)) return loop;
    return null;
  }

  private girth(h: number): number | null {
    const loop = this.torsoLoop(h);
    return loop ? perimeter(convexHull(loop)) : null;
  }

  /**
   * The largest (`sign` 1) or smallest (−1) girth over the planes h_k = `h0` + k·{@link SCAN_STEP},
   * k < `count`: every {@link COARSE}-th plane first, then every plane within {@link COARSE} of the best
   * of those (the girth varies slowly with height; tests/node/measure_model.test.ts checks that this
   * finds what the reference's plane-by-plane scan finds).
   */
  private extremeGirth(h0: number, count: number, sign: 1 | -1): { h: number; g: number } | null {
    let best: { k: number; g: number } | null = null;
    const visit = (k: number) => {
      if (k < 0 || k >= count) return;
      const g = this.girth(h0 + k * SCAN_STEP);
      if (g !== null && (best === null || sign * g > sign * best.g || (g === best.g && k < best.k))) best = { k, g };
    };
    for (let k = 0; k < count; k += COARSE) visit(k);
    const found = best as { k: number; g: number } | null;
    if (!found) return null;
    for (let k = found.k - COARSE + 1; k < found.k + COARSE; k++) if (k !== found.k) visit(k);
    const { k, g } = best as unknown as { k: number; g: number };
    return { h: h0 + k * SCAN_STEP, g };
  }

  /**
   * Scanning down from the shoulder joints in steps of {@link SCAN_STEP}, the first plane whose torso
   * loop holds neither upper arm's bone: every {@link COARSE}-th plane first, then the planes just above
   * the first coarse one that does.
   */
  private chestPlane(crotch: number): number | null {
    const p = this.evaluator.rig.jointPositions;
    const j = this.landmarks.joint;
    const bones = ['L', 'R'].map((s) => [j(`upperarm01.${s}`) * 3, j(`lowerarm01.${s}`) * 3]);
    const top = Math.min(p[bones[0][0] + 1], p[bones[1][0] + 1]);
    const count = Math.ceil((top - crotch) / SCAN_STEP) - 1;
    const below = (k: number) => {
      const h = top - k * SCAN_STEP;
      const loop = this.torsoLoop(h);
      if (!loop) return false;
      return !bones.some(([a, b]) => {
        const t = (h - p[a + 1]) / (p[b + 1] - p[a + 1]);
        return containsPoint(loop, p[a] + t * (p[b] - p[a]), p[a + 2] + t * (p[b + 2] - p[a + 2]));
      });
    };
    for (let k = COARSE; k < count + COARSE; k += COARSE) {
      const last = Math.min(k, count);
      if (!below(last)) continue;
      for (let fine = Math.max(1, k - COARSE + 1); fine < last; fine++) if (below(fine)) return top - fine * SCAN_STEP;
      return top - last * SCAN_STEP;
    }
    return null;
  }
}

function sameValues(a: Float32Array, b: Float32Array): boolean {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (!Object.is(a[i], b[i])) return false;
  return true;
}
