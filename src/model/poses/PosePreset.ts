/** A named pose: XYZ Euler angles by joint name (the model's `joints[].name`); joints not named stay at 0. */
export interface PosePreset {
  /** Stable id, e.g. `t-pose`. */
  id: string;
  /** What the button says, e.g. `T-pose`. */
  label: string;
  /** Joint name → `[3]` XYZ Euler angles (x, y, z), degrees, as the rig takes them (docs/kinematics.md). */
  degrees: Readonly<Record<string, readonly number[]>>;
}
