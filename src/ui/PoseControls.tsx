import { useState } from 'react';
import type { BodyParameters } from '../model/BodyParameters';
import { ParameterSlider } from './ParameterSlider';

/** Props of {@link PoseControls}. */
export interface PoseControlsProps {
  /** The body's parameters. */
  params: BodyParameters;
  /** `[J,3]` lower and upper angle limits, radians (the model's joint limits); ±180° where absent. */
  limits: { lower: Float32Array; upper: Float32Array } | null;
}

const AXES = ['x', 'y', 'z'] as const;

/**
 * A joint picker and its three Euler angles (XYZ, degrees on the sliders, radians in the model), each
 * slider spanning the joint's anatomical range.
 */
export function PoseControls({ params, limits }: PoseControlsProps) {
  const joints = params.names.joint;
  const [joint, setJoint] = useState(Math.max(0, joints.indexOf('upperarm01.L')));
  return (
    <div className="pose">
      <label>
        Joint{' '}
        <select value={joint} aria-label="joint" onChange={(e) => setJoint(Number(e.target.value))}>
          {joints.map((name, j) => (
            <option key={name} value={j}>
              {name}
            </option>
          ))}
        </select>
      </label>
      {AXES.map((axis, k) => (
        <ParameterSlider
          key={`${joint}-${axis}`}
          label={`${axis} angle`}
          min={limits ? (limits.lower[joint * 3 + k] * 180) / Math.PI : -180}
          max={limits ? (limits.upper[joint * 3 + k] * 180) / Math.PI : 180}
          units="°"
          initial={(params.rotations[joint * 3 + k] * 180) / Math.PI}
          onChange={(deg) => {
            const e = Array.from(params.rotations.subarray(joint * 3, joint * 3 + 3));
            e[k] = (deg * Math.PI) / 180;
            params.setJointRotation(joint, e);
          }}
        />
      ))}
    </div>
  );
}
