/** A camera position on a sphere around the body's centre. */
export interface CameraOrbit {
  /** Azimuth about the vertical axis from the front (+Z), radians; positive turns toward +X. */
  theta: number;
  /** Polar angle from straight up, radians (π/2 is level with the centre). */
  phi: number;
  /** Distance from the centre, metres; `null` to frame the body. */
  radius: number | null;
}

/** The orbit a widget starts from: in front, slightly above, framing the body. */
export const DEFAULT_ORBIT: CameraOrbit = { theta: 0, phi: (80 * Math.PI) / 180, radius: null };

function angle(token: string, what: string): number {
  const m = /^(-?\d+(?:\.\d+)?)(deg|rad)?$/.exec(token);
  if (!m) throw new Error(`camera-orbit: ${what} "${token}" is not an angle (e.g. 30deg or 0.5rad)`);
  const v = Number(m[1]);
  return m[2] === 'rad' ? v : (v * Math.PI) / 180;
}

function distance(token: string): number | null {
  if (token === 'auto') return null;
  const m = /^(\d+(?:\.\d+)?)(m|cm)?$/.exec(token);
  if (!m) throw new Error(`camera-orbit: radius "${token}" is not a distance (e.g. 2.5m, 250cm or auto)`);
  const v = Number(m[1]) * (m[2] === 'cm' ? 0.01 : 1);
  if (!(v > 0)) throw new Error(`camera-orbit: radius "${token}" must be above 0`);
  return v;
}

/**
 * Parses a `camera-orbit` attribute: `"θ φ r"` as `<model-viewer>` writes it (`"30deg 75deg 2.5m"`);
 * angles in `deg` (the default) or `rad`, the radius in `m` (default) or `cm`, or `auto`; missing
 * trailing parts keep {@link DEFAULT_ORBIT}'s.
 * @throws Error naming the part that is not understood
 */
export function parseCameraOrbit(value: string): CameraOrbit {
  const tokens = value.trim().split(/\s+/).filter(Boolean);
  if (tokens.length > 3) throw new Error(`camera-orbit: "${value}" has more than three parts (θ φ radius)`);
  const phi = tokens[1] === undefined ? DEFAULT_ORBIT.phi : angle(tokens[1], 'φ');
  if (!(phi > 0 && phi < Math.PI))
    throw new Error(`camera-orbit: φ "${tokens[1]}" must lie strictly between 0 and 180deg`);
  return {
    theta: tokens[0] === undefined ? DEFAULT_ORBIT.theta : angle(tokens[0], 'θ'),
    phi,
    radius: tokens[2] === undefined ? DEFAULT_ORBIT.radius : distance(tokens[2]),
  };
}

/**
 * The camera position of `orbit` around `center` (metres, world; y up).
 * @returns `[3]` x, y, z
 */
export function orbitPosition(orbit: CameraOrbit, center: ArrayLike<number>, radius: number): [number, number, number] {
  const s = Math.sin(orbit.phi);
  return [
    center[0] + radius * s * Math.sin(orbit.theta),
    center[1] + radius * Math.cos(orbit.phi),
    center[2] + radius * s * Math.cos(orbit.theta),
  ];
}
