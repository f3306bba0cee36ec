import { createLimitedRig } from '../kinematics/BodyRig';
import type { Kinematics } from '../kinematics/Kinematics';
import type { BodyParams } from '../model/BodyParameters';
import type { ModelSource } from '../model/ModelSource';
import type { BakedBody } from './bakeBody';
import type { GltfDocument } from './buildGltf';
import { vrmMeta } from './vrmMeta';

const SIDES = [
  ['left', 'L'],
  ['right', 'R'],
] as const;

/** VRM 1.0 humanoid bone → the model's joint (MakeHuman's default rig names; `.L` is the body's left, +X). */
export const HUMANOID_BONES: Record<string, string> = {
  hips: 'root',
  // spine05's head is the root's own point: as VRM's spine it would be a bone of zero length.
  spine: 'spine04',
  chest: 'spine03',
  upperChest: 'spine01',
  neck: 'neck01',
  head: 'head',
  jaw: 'jaw',
  ...Object.fromEntries(
    SIDES.flatMap(([side, s]) => [
      [`${side}Eye`, `eye.${s}`],
      [`${side}Shoulder`, `clavicle.${s}`],
      [`${side}UpperArm`, `upperarm01.${s}`],
      [`${side}LowerArm`, `lowerarm01.${s}`],
      [`${side}Hand`, `wrist.${s}`],
      [`${side}ThumbMetacarpal`, `finger1-1.${s}`],
      [`${side}ThumbProximal`, `finger1-2.${s}`],
      [`${side}ThumbDistal`, `finger1-3.${s}`],
      ...['Index', 'Middle', 'Ring', 'Little'].flatMap((finger, i) =>
        ['Proximal', 'Intermediate', 'Distal'].map((part, k) => [
          `${side}${finger}${part}`,
          `finger${i + 2}-${k + 1}.${s}`,
        ]),
      ),
      [`${side}UpperLeg`, `upperleg01.${s}`],
      [`${side}LowerLeg`, `lowerleg01.${s}`],
      [`${side}Foot`, `foot.${s}`],
      [`${side}Toes`, `toes.${s}`],
    ]),
  ),
};

const both = (name: string, weight: number): [string, number][] => [
  [`${name}Left`, weight],
  [`${name}Right`, weight],
];

/** VRM 1.0 expression presets → ARKit targets and weights (a preset the face units cannot make is left out). */
export const EXPRESSION_PRESETS: Record<string, [string, number][]> = {
  aa: [['jawOpen', 0.7]],
  ih: [['jawOpen', 0.2], ...both('mouthStretch', 0.6)],
  ou: [
    ['jawOpen', 0.15],
    ['mouthPucker', 0.9],
  ],
  ee: [['jawOpen', 0.15], ...both('mouthSmile', 0.4), ...both('mouthStretch', 0.4)],
  oh: [
    ['jawOpen', 0.35],
    ['mouthFunnel', 0.8],
  ],
  happy: [...both('mouthSmile', 1), ...both('cheekSquint', 0.5)],
  angry: [...both('browDown', 1), ...both('mouthFrown', 0.5), ...both('noseSneer', 0.4)],
  sad: [['browInnerUp', 1], ...both('mouthFrown', 0.8)],
  relaxed: [...both('mouthSmile', 0.4), ...both('eyeSquint', 0.4)],
  surprised: [['browInnerUp', 1], ...both('browOuterUp', 1), ...both('eyeWide', 1), ['jawOpen', 0.4]],
  blink: both('eyeBlink', 1),
  blinkLeft: [['eyeBlinkLeft', 1]],
  blinkRight: [['eyeBlinkRight', 1]],
  lookUp: both('eyeLookUp', 1),
  lookDown: both('eyeLookDown', 1),
  // The body's left: the left eye looks out, the right eye in.
  lookLeft: [
    ['eyeLookOutLeft', 1],
    ['eyeLookInRight', 1],
  ],
  lookRight: [
    ['eyeLookInLeft', 1],
    ['eyeLookOutRight', 1],
  ],
};

/** XYZ Euler angles (R = Rx·Ry·Rz) of a row-major 3×3 rotation, as three.js's 'XYZ' order reads them. */
function eulerXyz(m: number[]): [number, number, number] {
  const y = Math.asin(Math.max(-1, Math.min(1, m[2])));
  if (Math.abs(m[2]) < 0.9999999) return [Math.atan2(-m[5], m[8]), y, Math.atan2(-m[1], m[0])];
  return [Math.atan2(m[7], m[4]), y, 0];
}

function eulerMatrix(angles: ArrayLike<number>): number[] {
  const [x, y, z] = [angles[0], angles[1], angles[2]];
  const [cx, sx, cy, sy, cz, sz] = [Math.cos(x), Math.sin(x), Math.cos(y), Math.sin(y), Math.cos(z), Math.sin(z)];
  // Rx·Ry·Rz, row-major.
  return [
    cy * cz,
    -cy * sz,
    sy,
    cx * sz + sx * sy * cz,
    cx * cz - sx * sy * sz,
    -sx * cy,
    sx * sz - cx * sy * cz,
    sx * cz + cx * sy * sz,
    cx * cy,
  ];
}

const mul3 = (a: number[], b: number[]) =>
  [0, 1, 2].flatMap((r) => [0, 1, 2].map((c) => a[r * 3] * b[c] + a[r * 3 + 1] * b[3 + c] + a[r * 3 + 2] * b[6 + c]));
const transpose3 = (a: number[]) => [a[0], a[3], a[6], a[1], a[4], a[7], a[2], a[5], a[8]];

/** Row-major rotation taking unit `u` onto unit `d` about their common perpendicular (Rodrigues). */
function rotationBetween(u: number[], d: number[]): number[] {
  const v = [u[1] * d[2] - u[2] * d[1], u[2] * d[0] - u[0] * d[2], u[0] * d[1] - u[1] * d[0]];
  const c = u[0] * d[0] + u[1] * d[1] + u[2] * d[2];
  const k = 1 / (1 + c);
  return [
    c + v[0] * v[0] * k,
    v[0] * v[1] * k - v[2],
    v[0] * v[2] * k + v[1],
    v[0] * v[1] * k + v[2],
    c + v[1] * v[1] * k,
    v[1] * v[2] * k - v[0],
    v[0] * v[2] * k - v[1],
    v[1] * v[2] * k + v[0],
    c + v[2] * v[2] * k,
  ];
}

/**
 * VRM T-pose's bone directions (the spec's tpose.md, definitions 1.4–1.8), parents first: `[joint, the
 * joint its bone points to, the unit direction it must point]`. Arm, hand and the four fingers along
 * ±X; the thumb halfway between ±X and +Z, level. The distal finger bones have no joint beyond them:
 * they keep their rest angle to the bone before.
 */
function tPoseSegments(s: 'L' | 'R', x: number): [string, string, number[]][] {
  const along = [x, 0, 0];
  const thumb = [x * Math.SQRT1_2, 0, Math.SQRT1_2];
  return [
    [`upperarm01.${s}`, `lowerarm01.${s}`, along],
    [`lowerarm01.${s}`, `wrist.${s}`, along],
    [`wrist.${s}`, `finger3-1.${s}`, along],
    [`finger1-1.${s}`, `finger1-2.${s}`, thumb],
    [`finger1-2.${s}`, `finger1-3.${s}`, thumb],
    ...[2, 3, 4, 5].flatMap((f): [string, string, number[]][] => [
      [`finger${f}-1.${s}`, `finger${f}-2.${s}`, along],
      [`finger${f}-2.${s}`, `finger${f}-3.${s}`, along],
    ]),
  ];
}

/**
 * `[J,3]` angles of a VRM T-pose for a body: zero, except that each arm, hand and finger bone is
 * turned (by the least rotation) to point along {@link tPoseSegments}' direction, the body's left arm to +X.
 * @param params the body's skeleton parameters (the pose in them is ignored)
 */
export function tPoseRotations(
  kinematics: Kinematics,
  source: ModelSource,
  params: BodyParams,
  names: readonly string[],
): Float32Array {
  const rig = createLimitedRig(kinematics, source);
  try {
    rig.rotationMin.fill(Number.NEGATIVE_INFINITY);
    rig.rotationMax.fill(Number.POSITIVE_INFINITY);
    rig.skeletonCoefficients.set(params.skeleton?.coefficients ?? []);
    rig.attributeOffsets.set(params.skeleton?.attributeOffsets ?? []);
    const parents = source.skeleton.parents;
    const at = (name: string) => {
      const j = names.indexOf(name);
      if (j < 0) throw new Error(`VRM export: the model has no joint "${name}"`);
      return j;
    };
    for (const [, s] of SIDES) {
      const x = s === 'L' ? 1 : -1;
      for (const [bone, tip, to] of tPoseSegments(s, x)) {
        rig.update();
        const [j, c] = [at(bone), at(tip)];
        const p = rig.jointPositions;
        const u = [0, 1, 2].map((k) => p[c * 3 + k] - p[j * 3 + k]);
        const len = Math.hypot(u[0], u[1], u[2]);
        const q = rotationBetween(
          u.map((v) => v / len),
          to,
        );
        const w = rig.worldTransforms;
        const parent = parents[j] * 16;
        const col = (k: number) => [w[parent + k * 4], w[parent + k * 4 + 1], w[parent + k * 4 + 2]];
        const scale = Math.hypot(...col(0));
        // Parent's world rotation, row-major, without its scale.
        const rp = [0, 1, 2].flatMap((r) => [0, 1, 2].map((k) => col(k)[r] / scale));
        const current = eulerMatrix(rig.rotations.subarray(j * 3, j * 3 + 3));
        rig.rotations.set(eulerXyz(mul3(mul3(transpose3(rp), mul3(q, rp)), current)), j * 3);
      }
    }
    return rig.rotations.slice();
  } finally {
    rig.dispose();
  }
}

/**
 * Lifts a baked body so that its lowest vertex is at Y = 0, where VRM puts the ground: the root joint's
 * translation, the world transforms, the posed vertices and a clip's root keys all move up alike (the
 * model's origin is at the hips).
 * @returns the lift, metres
 */
export function standOnGround(baked: BakedBody): number {
  let low = Number.POSITIVE_INFINITY;
  for (let i = 1; i < baked.posed.length; i += 3) low = Math.min(low, baked.posed[i]);
  const lift = -low;
  baked.locals[baked.parents.indexOf(-1)].translation[1] += lift;
  for (let i = 1; i < baked.posed.length; i += 3) baked.posed[i] += lift;
  for (let j = 0; j < baked.parents.length; j++) baked.world[j * 16 + 13] += lift;
  const keys = baked.clip?.rootTranslation;
  if (keys) for (let i = 1; i < keys.length; i += 3) keys[i] += lift;
  return lift;
}

/**
 * Turns a glTF document of a body in a T-pose into VRM 1.0: `VRMC_vrm` with the humanoid bones,
 * meta (from the model's provenance: {@link vrmMeta}), and the expression presets bound to the ARKit morph targets.
 */
export function addVrm(
  doc: GltfDocument,
  baked: BakedBody,
  jointNames: readonly string[],
  expressionNames: readonly string[],
  name: string,
  provenance: Record<string, unknown> = {},
): void {
  const humanBones: Record<string, { node: number }> = {};
  for (const [bone, joint] of Object.entries(HUMANOID_BONES)) {
    const node = jointNames.indexOf(joint);
    if (node >= 0) humanBones[bone] = { node };
  }
  for (const required of ['hips', 'spine', 'head', 'leftUpperArm', 'leftLowerArm', 'leftHand', 'leftUpperLeg']) {
    if (!humanBones[required]) throw new Error(`VRM export: no joint for the required humanoid bone "${required}"`);
  }
  const preset: Record<string, unknown> = {};
  const hasTargets = baked.expressions.length > 0;
  for (const [expression, binds] of Object.entries(EXPRESSION_PRESETS)) {
    const morphTargetBinds = binds
      .map(([target, weight]) => ({ node: doc.meshNode, index: expressionNames.indexOf(target), weight }))
      .filter((b) => b.index >= 0);
    if (!hasTargets || morphTargetBinds.length !== binds.length) continue;
    const blinkOrLook = expression.startsWith('blink') || expression.startsWith('look');
    preset[expression] = {
      morphTargetBinds,
      isBinary: false,
      overrideBlink: blinkOrLook ? 'none' : 'blend',
      overrideLookAt: blinkOrLook ? 'none' : 'blend',
      overrideMouth: 'none',
    };
  }
  const json = doc.json;
  json.extensionsUsed = [...((json.extensionsUsed as string[] | undefined) ?? []), 'VRMC_vrm'];
  json.extensions = {
    ...((json.extensions as Record<string, unknown> | undefined) ?? {}),
    VRMC_vrm: {
      specVersion: '1.0',
      meta: vrmMeta(name, provenance),
      humanoid: { humanBones },
      expressions: { preset },
    },
  };
}
