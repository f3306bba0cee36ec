import { useEffect, useMemo, useState } from 'react';
import type { BodyParameters } from '../model/BodyParameters';
import { groupJoints } from '../model/poses/jointGroups';
import { ParameterSlider } from './ParameterSlider';

/** Props of {@link PoseControls}. */
export interface PoseControlsProps {
  /** The body's parameters. */
  params: BodyParameters;
  /** `[J,3]` lower and upper angle limits, radians (the model's joint limits); ±180° where absent. */
  limits: { lower: ArrayLike<number>; upper: ArrayLike<number> } | null;
  /** Changes whenever the pose was set from elsewhere (a preset, a clip, a reset): the sliders then show it. */
  revision?: number;
  /** Called after each slider edit has been set on `params`. */
  onEdited?: () => void;
  /** A joint to pick, each time a new object is passed (the one dragged in the viewport); absent for none. */
  focus?: { joint: number } | null;
}

const AXES = ['x', 'y', 'z'] as const;
// Degrees as (r·180)/π, the formula the e2e test checks the slider ranges with, bit for bit.
const degrees = (radians: number) => (radians * 180) / Math.PI;

/**
 * A joint picker, grouped by body part, and the picked joint's three Euler angles (XYZ, degrees on the
 * sliders, radians in the model), each slider spanning the joint's anatomical range.
 */
export function PoseControls({ params, limits, revision = 0, onEdited, focus = null }: PoseControlsProps) {
  const joints = params.names.joint;
  const groups = useMemo(() => groupJoints(joints), [joints]);
  const [joint, setJoint] = useState(Math.max(0, joints.indexOf('upperarm01.L')));
  useEffect(() => {
    if (focus && focus.joint >= 0 && focus.joint < joints.length) setJoint(focus.joint);
  }, [focus, joints]);
  return (
    <div className="pose-joint">
      <label>
        Joint{' '}
        <select value={joint} aria-label="joint" onChange={(e) => setJoint(Number(e.target.value))}>
          {groups.map((g) => (
            <optgroup key={g.label} label={g.label}>
              {g.joints.map((j) => (
                <option key={joints[j]} value={j}>
                  {joints[j]}
                </option>
              ))}
            </optgroup>
          ))}
        </select>
      </label>
      {AXES.map((axis, k) => (
        <ParameterSlider
          key={`${joint}-${axis}-${revision}`}
          label={`${axis} angle`}
          min={limits ? degrees(limits.lower[joint * 3 + k]) : -180}
          max={limits ? degrees(limits.upper[joint * 3 + k]) : 180}
          units="°"
          initial={degrees(params.rotations[joint * 3 + k])}
          onChange={(deg) => {
            const e = Array.from(params.rotations.subarray(joint * 3, joint * 3 + 3));
            e[k] = (deg * Math.PI) / 180;
            params.setJointRotation(joint, e);
            onEdited?.();
          }}
        />
      ))}
    </div>
  );
}
