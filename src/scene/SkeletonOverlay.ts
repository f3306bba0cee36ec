import {
  BufferAttribute,
  BufferGeometry,
  Color,
  LineBasicMaterial,
  LineSegments,
  Points,
  PointsMaterial,
} from 'three/webgpu';

/** Relative bone-length change drawn at full colour: ±25 %. */
const FULL_CHANGE = 0.25;
const NEUTRAL = new Color(0xf2f2f2);
const LONGER = new Color(0xe0352b);
const SHORTER = new Color(0x2b6de0);

/**
 * A body's skeleton drawn over it: one line per bone (joint to parent) and a dot per joint, each bone
 * coloured by how the skeletal attributes changed its length against the template skeleton — red where
 * longer, blue where shorter, white where unchanged — as in the paper's figures. Drawn on top of the
 * body (no depth test) so it stays visible inside the mesh.
 */
export class SkeletonOverlay extends LineSegments<BufferGeometry, LineBasicMaterial> {
  /** Marks this object as a skeleton overlay for code that walks a scene. */
  readonly isSkeletonOverlay = true;
  private readonly parents: Int32Array;
  private readonly restLengths: Float32Array;
  private readonly joints: Points<BufferGeometry, PointsMaterial>;

  /**
   * @param parents `[J]` parent per joint, −1 for the root
   * @param restJointPositions `[J,3]` template joint positions, metres (the colours' reference)
   */
  constructor(parents: Int32Array, restJointPositions: Float32Array) {
    const bones = parents.length - 1;
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new BufferAttribute(new Float32Array(bones * 6), 3));
    geometry.setAttribute('color', new BufferAttribute(new Float32Array(bones * 6), 3));
    super(geometry, new LineBasicMaterial({ vertexColors: true, depthTest: false, transparent: true }));
    this.parents = parents;
    this.restLengths = new Float32Array(parents.length);
    for (let j = 1; j < parents.length; j++) this.restLengths[j] = distance(restJointPositions, j, parents[j]);
    const points = new BufferGeometry();
    points.setAttribute('position', new BufferAttribute(new Float32Array(parents.length * 3), 3));
    this.joints = new Points(
      points,
      new PointsMaterial({ color: 0xffe08a, size: 4, sizeAttenuation: false, depthTest: false, transparent: true }),
    );
    this.joints.renderOrder = 11;
    this.joints.frustumCulled = false;
    this.add(this.joints);
    this.renderOrder = 10;
    this.frustumCulled = false;
    this.name = 'skeleton';
    this.setJointPositions(restJointPositions);
  }

  /** Moves the bones to `jointPositions` `[J,3]` (metres) and recolours them. */
  setJointPositions(jointPositions: Float32Array): void {
    const position = this.geometry.getAttribute('position') as BufferAttribute;
    const color = this.geometry.getAttribute('color') as BufferAttribute;
    const c = new Color();
    for (let j = 1, b = 0; j < this.parents.length; j++, b++) {
      const p = this.parents[j];
      position.setXYZ(2 * b, jointPositions[p * 3], jointPositions[p * 3 + 1], jointPositions[p * 3 + 2]);
      position.setXYZ(2 * b + 1, jointPositions[j * 3], jointPositions[j * 3 + 1], jointPositions[j * 3 + 2]);
      const rest = this.restLengths[j];
      const change = rest > 1e-6 ? distance(jointPositions, j, p) / rest - 1 : 0;
      const t = Math.min(1, Math.abs(change) / FULL_CHANGE);
      c.copy(NEUTRAL).lerp(change >= 0 ? LONGER : SHORTER, t);
      color.setXYZ(2 * b, c.r, c.g, c.b);
      color.setXYZ(2 * b + 1, c.r, c.g, c.b);
    }
    position.needsUpdate = true;
    color.needsUpdate = true;
    const points = this.joints.geometry.getAttribute('position') as BufferAttribute;
    (points.array as Float32Array).set(jointPositions);
    points.needsUpdate = true;
  }

  /** `[J-1]` RGB of each bone (joint j's bone at j−1), for tests and legends. */
  boneColor(joint: number): Color {
    const color = this.geometry.getAttribute('color') as BufferAttribute;
    return new Color(color.getX(2 * (joint - 1)), color.getY(2 * (joint - 1)), color.getZ(2 * (joint - 1)));
  }

  /** Frees the overlay's geometry and materials. */
  override dispose(): void {
    this.geometry.dispose();
    this.material.dispose();
    this.joints.geometry.dispose();
    this.joints.material.dispose();
  }
}

function distance(p: Float32Array, a: number, b: number): number {
  return Math.hypot(p[a * 3] - p[b * 3], p[a * 3 + 1] - p[b * 3 + 1], p[a * 3 + 2] - p[b * 3 + 2]);
}
