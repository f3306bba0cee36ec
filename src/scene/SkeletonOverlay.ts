import {
  BufferAttribute,
  BufferGeometry,
  Color,
  LineBasicMaterial,
  LineSegments,
  Mesh,
  MeshBasicMaterial,
  Points,
  PointsMaterial,
  SphereGeometry,
} from 'three/webgpu';

/** Relative bone-length change drawn at full colour: ±25 %. */
const FULL_CHANGE = 0.25;
const NEUTRAL = new Color(0xf2f2f2);
const LONGER = new Color(0xe0352b);
const SHORTER = new Color(0x2b6de0);
/** While a slider is dragged: bones it does not move, dimmed so that the ones it moves stand out. */
const UNMOVED = new Color(0x646a78);
/** While a slider is dragged: a change of this much (relative) is drawn at full colour … */
const DRAG_FULL_CHANGE = 0.05;
/** … and any change above this (a hundredth of a percent, past float noise) at least half. */
const DRAG_THRESHOLD = 1e-4;
/** The marker of a joint under the pointer (hover) or being dragged: its default radius, metres, and colours. */
const MARKER_RADIUS = 0.012;
const MARKER_COLOURS = { hover: new Color(0x5fe3ff), drag: new Color(0xffb020) } as const;

/** How a joint is marked: under the pointer, or being dragged. */
export type JointMark = keyof typeof MARKER_COLOURS;

/**
 * A body's skeleton drawn over it: one line per bone (joint to parent) and a dot per joint, each bone
 * coloured by how the skeletal attributes changed its length against the template skeleton — red where
 * longer, blue where shorter, white where unchanged — as in the paper's figures. Drawn on top of the
 * body (no depth test) so it stays visible inside the mesh.
 *
 * While a slider is dragged ({@link SkeletonOverlay.beginHighlight}) it shows the bones that slider
 * moves: each bone is coloured by its length change since the drag began — red longer, blue shorter,
 * from half colour at the first visible change to full at ±5 % — and the bones it does not move are
 * dimmed; it is drawn then even where it is otherwise hidden.
 *
 * One joint may be marked ({@link SkeletonOverlay.markJoint}): a ball over it (drawn on top), cyan under the
 * pointer, amber while it is dragged (the viewport's joint drag).
 */
export class SkeletonOverlay extends LineSegments<BufferGeometry, LineBasicMaterial> {
  /** Marks this object as a skeleton overlay for code that walks a scene. */
  readonly isSkeletonOverlay = true;
  /** `[J]` parent per joint, −1 for the root. */
  readonly parents: Int32Array;
  private readonly restLengths: Float32Array;
  private readonly joints: Points<BufferGeometry, PointsMaterial>;
  private readonly current: Float32Array;
  private highlight: { from: Float32Array; wasVisible: boolean } | null = null;
  private readonly marker: Mesh<SphereGeometry, MeshBasicMaterial>;
  private marked = -1;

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
    this.current = new Float32Array(restJointPositions.length);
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
    this.marker = new Mesh(
      new SphereGeometry(MARKER_RADIUS, 16, 12),
      new MeshBasicMaterial({ color: MARKER_COLOURS.hover, depthTest: false, transparent: true }),
    );
    this.marker.name = 'joint-marker';
    this.marker.renderOrder = 12;
    this.marker.frustumCulled = false;
    this.marker.visible = false;
    this.add(this.marker);
    this.renderOrder = 10;
    this.frustumCulled = false;
    this.name = 'skeleton';
    this.setJointPositions(restJointPositions);
  }

  /** Moves the bones to `jointPositions` `[J,3]` (metres) and recolours them. */
  setJointPositions(jointPositions: Float32Array): void {
    this.current.set(jointPositions);
    const position = this.geometry.getAttribute('position') as BufferAttribute;
    for (let j = 1, b = 0; j < this.parents.length; j++, b++) {
      const p = this.parents[j];
      position.setXYZ(2 * b, jointPositions[p * 3], jointPositions[p * 3 + 1], jointPositions[p * 3 + 2]);
      position.setXYZ(2 * b + 1, jointPositions[j * 3], jointPositions[j * 3 + 1], jointPositions[j * 3 + 2]);
    }
    position.needsUpdate = true;
    this.recolour();
    const points = this.joints.geometry.getAttribute('position') as BufferAttribute;
    (points.array as Float32Array).set(jointPositions);
    points.needsUpdate = true;
    if (this.marked >= 0) this.marker.position.fromArray(this.current, this.marked * 3);
  }

  /**
   * Marks joint `joint` (see the class doc), or none for −1, with a ball of `radius` metres (a viewer
   * passes what a few pixels are at the joint's distance). The caller asks for a frame (the overlay
   * does not know the viewer).
   */
  markJoint(joint: number, mark: JointMark = 'hover', radius = MARKER_RADIUS): void {
    this.marked = joint >= 0 && joint < this.parents.length ? joint : -1;
    this.marker.visible = this.marked >= 0;
    this.marker.material.color.copy(MARKER_COLOURS[mark]);
    this.marker.scale.setScalar(radius / MARKER_RADIUS);
    if (this.marked >= 0) this.marker.position.fromArray(this.current, this.marked * 3);
  }

  /** The joint {@link SkeletonOverlay.markJoint} marked, −1 for none. */
  get markedJoint(): number {
    return this.marked;
  }

  /**
   * Starts showing the bones a slider moves (see the class doc), from the joints as they are now; the
   * overlay is drawn until {@link SkeletonOverlay.endHighlight}. A second call restarts from now.
   */
  beginHighlight(): void {
    const wasVisible = this.highlight ? this.highlight.wasVisible : this.visible;
    this.highlight = { from: this.current.slice(), wasVisible };
    this.visible = true;
    this.recolour();
  }

  /** Back to colouring by the change against the template, shown or hidden as before the highlight. */
  endHighlight(): void {
    if (!this.highlight) return;
    this.visible = this.highlight.wasVisible;
    this.highlight = null;
    this.recolour();
  }

  /** Whether a highlight is on ({@link SkeletonOverlay.beginHighlight}). */
  get highlighting(): boolean {
    return this.highlight !== null;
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
    this.marker.geometry.dispose();
    this.marker.material.dispose();
  }

  private recolour(): void {
    const color = this.geometry.getAttribute('color') as BufferAttribute;
    const c = new Color();
    const from = this.highlight?.from;
    for (let j = 1, b = 0; j < this.parents.length; j++, b++) {
      const p = this.parents[j];
      const reference = from ? distance(from, j, p) : this.restLengths[j];
      const change = reference > 1e-6 ? distance(this.current, j, p) / reference - 1 : 0;
      if (!from) {
        c.copy(NEUTRAL).lerp(change >= 0 ? LONGER : SHORTER, Math.min(1, Math.abs(change) / FULL_CHANGE));
      } else if (Math.abs(change) <= DRAG_THRESHOLD) {
        c.copy(UNMOVED);
      } else {
        const t = 0.5 + 0.5 * Math.min(1, Math.abs(change) / DRAG_FULL_CHANGE);
        c.copy(NEUTRAL).lerp(change > 0 ? LONGER : SHORTER, t);
      }
      color.setXYZ(2 * b, c.r, c.g, c.b);
      color.setXYZ(2 * b + 1, c.r, c.g, c.b);
    }
    color.needsUpdate = true;
  }
}

function distance(p: Float32Array, a: number, b: number): number {
  return Math.hypot(p[a * 3] - p[b * 3], p[a * 3 + 1] - p[b * 3 + 1], p[a * 3 + 2] - p[b * 3 + 2]);
}
