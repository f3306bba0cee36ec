/**
 * The VRM export loaded by a VRM runtime, pixiv's three-vrm (GLTFLoader + VRMLoaderPlugin), not by our own
 * reader: it loads without a warning; its humanoid has every bone VRM 1.0 requires, mapped to the joints
 * the docs name; the normalized rest pose is VRM's T-pose; the expression presets move the mesh as the
 * model's own face units do; and the mesh three.js skins at rest is the CPU evaluator's body at that pose.
 */
import { type VRM, VRMLoaderPlugin } from '@pixiv/three-vrm';
import { type Object3D, PropertyBinding, SkinnedMesh, Vector3 } from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { beforeAll, describe, expect, it, vi } from 'vitest';
import { BodyExporter } from '../../src/export/BodyExporter';
import { bakeBody } from '../../src/export/bakeBody';
import { buildGltf } from '../../src/export/buildGltf';
import { EXPRESSION_PRESETS, HUMANOID_BONES, standOnGround, tPoseRotations } from '../../src/export/vrm';
import { CpuEvaluator } from '../../src/kinematics/CpuEvaluator';
import { Kinematics } from '../../src/kinematics/Kinematics';
import type { AtlasModel } from '../../src/model/AtlasModel';
import type { BodyParams } from '../../src/model/BodyParameters';
import { toModelSource } from '../../src/model/toModelSource';
import { nodeMatrix, readAccessor, readGltf, skinnedPositions, worldMatrices } from './gltfFile';
import { loadDefaultModel } from './kinematicsModel';

let model: AtlasModel;
let kinematics: Kinematics;
let exporter: BodyExporter;
/** A customized body with a face baked in (jawOpen 0.3, a half smile). */
let params: BodyParams;

/** VRM 1.0's required humanoid bones (the spec's humanoid.md, "Required"). */
const REQUIRED = ['hips', 'spine', 'head'].concat(
  ...['left', 'right'].map((s) =>
    ['UpperArm', 'LowerArm', 'Hand', 'UpperLeg', 'LowerLeg', 'Foot'].map((b) => `${s}${b}`),
  ),
);

async function loadVrm(bytes: Uint8Array): Promise<{ vrm: VRM; messages: string[] }> {
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
  const loader = new GLTFLoader();
  loader.register((parser) => new VRMLoaderPlugin(parser));
  const warn = vi.spyOn(console, 'warn');
  const error = vi.spyOn(console, 'error');
  try {
    const gltf = await loader.parseAsync(buffer, '');
    const messages = [...warn.mock.calls, ...error.mock.calls].map((c) => c.join(' '));
    return { vrm: gltf.userData.vrm as VRM, messages };
  } finally {
    warn.mockRestore();
    error.mockRestore();
  }
}

/** `[R,3]` the first skinned mesh's vertices as three.js morphs and skins them now. */
function threeVertices(vrm: VRM): Float64Array {
  let mesh: SkinnedMesh | null = null;
  vrm.scene.traverse((o) => {
    if (!mesh && o instanceof SkinnedMesh) mesh = o;
  });
  if (!mesh) throw new Error('no SkinnedMesh in the VRM');
  const m = mesh as SkinnedMesh;
  vrm.scene.updateMatrixWorld(true);
  const count = m.geometry.getAttribute('position').count;
  const out = new Float64Array(count * 3);
  const v = new Vector3();
  for (let i = 0; i < count; i++) out.set(m.getVertexPosition(i, v).toArray(), i * 3);
  return out;
}

/** `[R,3]` the CPU evaluator's body at `rotations` (no joint limits), raised by `lift` metres (in double precision), per render vertex. */
function evaluate(p: BodyParams, rotations: Float32Array, lift = 0): Float64Array {
  const evaluator = CpuEvaluator.create(kinematics, toModelSource(model), 'base');
  try {
    evaluator.rig.rotationMin.fill(Number.NEGATIVE_INFINITY);
    evaluator.rig.rotationMax.fill(Number.POSITIVE_INFINITY);
    evaluator.setParams({ ...p, pose: { rotations, translation: [0, 0, 0] } });
    evaluator.evaluate();
    const map = evaluator.levels[0].render.renderVertices;
    const out = new Float64Array(map.length * 3);
    map.forEach((v, r) => {
      for (let c = 0; c < 3; c++) out[r * 3 + c] = evaluator.positions[v * 3 + c] + (c === 1 ? lift : 0);
    });
    return out;
  } finally {
    evaluator.dispose();
  }
}

/** How far VRM lifts the body at its T-pose: minus its lowest vertex, metres. */
function liftOf(p: BodyParams): number {
  const names = model.meta.joints.map((j) => j.name);
  const at = evaluate(p, tPoseRotations(kinematics, toModelSource(model), p, names));
  let low = Number.POSITIVE_INFINITY;
  for (let i = 1; i < at.length; i += 3) low = Math.min(low, at[i]);
  return -low;
}

/** `[R,3]` the CPU evaluator's body at VRM's T-pose with `expression` instead of its own, lifted onto Y = 0. */
function reference(p: BodyParams, expression?: Float32Array): Float64Array {
  const names = model.meta.joints.map((j) => j.name);
  const rotations = tPoseRotations(kinematics, toModelSource(model), p, names);
  return evaluate({ ...p, expression: expression ?? p.expression }, rotations, liftOf(p));
}

function maxDistance(a: ArrayLike<number>, b: ArrayLike<number>): number {
  expect(a.length).toBe(b.length);
  let m = 0;
  for (let i = 0; i < a.length; i += 3)
    m = Math.max(m, Math.hypot(a[i] - b[i], a[i + 1] - b[i + 1], a[i + 2] - b[i + 2]));
  return m;
}

beforeAll(async () => {
  model = await loadDefaultModel();
  kinematics = await Kinematics.load();
  exporter = new BodyExporter(kinematics, model);
  const attributes = model.meta.skeletalAttributes;
  const attributeOffsets = new Float32Array(attributes.length);
  attributeOffsets[attributes.findIndex((a) => a.kind === 'scale')] = 0.15;
  attributeOffsets[attributes.findIndex((a) => a.kind !== 'scale')] = 0.03;
  const expression = new Float32Array(model.meta.expressions.length);
  expression[model.meta.expressions.indexOf('jawOpen')] = 0.3;
  expression[model.meta.expressions.indexOf('mouthSmileLeft')] = 0.5;
  params = { surface: [1.5, -1, 0.5], skeleton: { coefficients: [1, -0.5], attributeOffsets }, expression };
});

/** The humanoid bone's nearest ancestor that is a humanoid bone, by VRM 1.0's table (humanoid.md). */
const SPEC_PARENT: Record<string, string> = {
  spine: 'hips',
  chest: 'spine',
  upperChest: 'chest',
  neck: 'upperChest',
  head: 'neck',
  jaw: 'head',
  ...Object.fromEntries(
    ['left', 'right'].flatMap((s) => [
      [`${s}Eye`, 'head'],
      [`${s}Shoulder`, 'upperChest'],
      [`${s}UpperArm`, `${s}Shoulder`],
      [`${s}LowerArm`, `${s}UpperArm`],
      [`${s}Hand`, `${s}LowerArm`],
      [`${s}ThumbMetacarpal`, `${s}Hand`],
      [`${s}ThumbProximal`, `${s}ThumbMetacarpal`],
      [`${s}ThumbDistal`, `${s}ThumbProximal`],
      ...['Index', 'Middle', 'Ring', 'Little'].flatMap((f) => [
        [`${s}${f}Proximal`, `${s}Hand`],
        [`${s}${f}Intermediate`, `${s}${f}Proximal`],
        [`${s}${f}Distal`, `${s}${f}Intermediate`],
      ]),
      [`${s}UpperLeg`, 'hips'],
      [`${s}LowerLeg`, `${s}UpperLeg`],
      [`${s}Foot`, `${s}LowerLeg`],
      [`${s}Toes`, `${s}Foot`],
    ]),
  ),
};

/** The model's joints (MakeHuman's default rig) the required bones must land on, written out here. */
const EXPECTED: Record<string, string> = {
  hips: 'root',
  spine: 'spine04',
  head: 'head',
  leftUpperArm: 'upperarm01.L',
  leftLowerArm: 'lowerarm01.L',
  leftHand: 'wrist.L',
  leftUpperLeg: 'upperleg01.L',
  leftLowerLeg: 'lowerleg01.L',
  leftFoot: 'foot.L',
  rightUpperArm: 'upperarm01.R',
  rightLowerArm: 'lowerarm01.R',
  rightHand: 'wrist.R',
  rightUpperLeg: 'upperleg01.R',
  rightLowerLeg: 'lowerleg01.R',
  rightFoot: 'foot.R',
};

describe('VRM export in three-vrm 3.5.5', () => {
  let vrm: VRM;
  let messages: string[];
  beforeAll(async () => {
    ({ vrm, messages } = await loadVrm(exporter.toVrm(params)));
  });

  it('loads with no warning or error, VRM 1.0 meta filled with the CC0 sources', () => {
    expect(messages).toEqual([]);
    const meta = vrm.meta;
    expect(meta.metaVersion).toBe('1');
    if (meta.metaVersion !== '1') return;
    expect(meta.licenseUrl).toBe('https://vrm.dev/licenses/1.0/');
    expect(meta.otherLicenseUrl).toBe('https://creativecommons.org/publicdomain/zero/1.0/');
    for (const who of ['MakeHuman', 'NAVER', 'Mika Suominen']) {
      expect(meta.authors.join('; ')).toContain(who);
    }
    expect(meta.copyrightInformation).toContain('CC0');
    // The sources under other terms (anny's Apache-2.0 anchors, CMU's mocap terms) are named, not hidden.
    expect(meta.thirdPartyLicenses).toContain('Apache-2.0');
    expect(meta.thirdPartyLicenses).toContain('Carnegie Mellon');
    expect(meta.allowRedistribution).toBe(true);
  });

  it('has every required humanoid bone on the expected joint, and the spec’s parents', () => {
    const h = vrm.humanoid;
    for (const bone of REQUIRED) {
      expect(h.getRawBoneNode(bone as never)?.name, bone).toBe(PropertyBinding.sanitizeNodeName(EXPECTED[bone] ?? ''));
    }
    const mapped = Object.keys(HUMANOID_BONES);
    for (const bone of mapped) {
      expect(h.getRawBoneNode(bone as never)?.name, bone).toBe(PropertyBinding.sanitizeNodeName(HUMANOID_BONES[bone]));
    }
    console.log(`${mapped.length} humanoid bones mapped`);
    const boneOf = new Map<Object3D, string>();
    for (const bone of mapped) boneOf.set(h.getRawBoneNode(bone as never) as Object3D, bone);
    for (const bone of mapped.filter((b) => b !== 'hips')) {
      let up = h.getRawBoneNode(bone as never)?.parent ?? null;
      while (up && !boneOf.has(up)) up = up.parent;
      expect(up && boneOf.get(up), `${bone}'s humanoid parent`).toBe(SPEC_PARENT[bone]);
    }
    // tpose.md 2.1: every node's scale is positive and uniform.
    vrm.scene.traverse((o) => {
      const [x, y, z] = o.scale.toArray();
      expect(x > 0 && Math.abs(y - x) < 1e-6 * x && Math.abs(z - x) < 1e-6 * x, `${o.name} scale ${x} ${y} ${z}`).toBe(
        true,
      );
    });
  });

  it('normalized rest pose: VRM’s T-pose, facing +Z, standing on Y = 0', () => {
    const h = vrm.humanoid;
    for (const [bone, { rotation }] of Object.entries(h.normalizedRestPose)) {
      expect(rotation, bone).toEqual([0, 0, 0, 1]);
    }
    vrm.scene.updateMatrixWorld(true);
    const at = (bone: string) => {
      const node = h.getNormalizedBoneNode(bone as never);
      if (!node) throw new Error(`no normalized ${bone}`);
      return node.getWorldPosition(new Vector3());
    };
    const direction = (a: string, b: string) => at(b).sub(at(a)).normalize();
    for (const [side, x] of [
      ['left', 1],
      ['right', -1],
    ] as const) {
      const chains: [string, string, Vector3][] = [
        ['UpperArm', 'LowerArm', new Vector3(x, 0, 0)],
        ['LowerArm', 'Hand', new Vector3(x, 0, 0)],
        ['Hand', 'MiddleProximal', new Vector3(x, 0, 0)],
        ['ThumbMetacarpal', 'ThumbProximal', new Vector3(x, 0, 1).normalize()],
        ['ThumbProximal', 'ThumbDistal', new Vector3(x, 0, 1).normalize()],
        ...['Index', 'Middle', 'Ring', 'Little'].flatMap((f): [string, string, Vector3][] => [
          [`${f}Proximal`, `${f}Intermediate`, new Vector3(x, 0, 0)],
          [`${f}Intermediate`, `${f}Distal`, new Vector3(x, 0, 0)],
        ]),
      ];
      let worst = 0;
      for (const [a, b, want] of chains) {
        const angle = direction(`${side}${a}`, `${side}${b}`).angleTo(want);
        worst = Math.max(worst, angle);
        expect(angle, `${side}${a} → ${b}`).toBeLessThan(1e-5); // measured 1.7e-6 rad
      }
      console.log(`${side} arm, hand, finger and thumb bones: at most ${worst.toExponential(2)} rad off VRM's T-pose`);
      expect(Math.sign(at(`${side}Hand`).x)).toBe(x);
      const toes = direction(`${side}Foot`, `${side}Toes`);
      const yaw = (Math.atan2(toes.x, toes.z) * 180) / Math.PI;
      const leg = direction(`${side}UpperLeg`, `${side}Foot`);
      const lean = (Math.acos(-leg.y) * 180) / Math.PI;
      console.log(`${side} foot turned ${yaw.toFixed(1)}° from +Z; leg ${lean.toFixed(1)}° from vertical`);
      expect(Math.abs(yaw)).toBeLessThan(20); // measured 3.7° (the model's rest; VRM asks for 0)
      expect(lean).toBeLessThan(15); // measured 5.4° (legs a little apart, as the model stands)
    }
    // Facing +Z: the eyes ahead of the head joint, the toes ahead of the ankles.
    expect(at('leftEye').z).toBeGreaterThan(at('head').z);
    const spine = direction('hips', 'head');
    console.log(`hips → head ${((Math.acos(spine.y) * 180) / Math.PI).toFixed(1)}° from +Y`);
    expect(spine.y).toBeGreaterThan(Math.cos((10 * Math.PI) / 180)); // measured 1.9°
    let low = Number.POSITIVE_INFINITY;
    const v = threeVertices(vrm);
    for (let i = 1; i < v.length; i += 3) low = Math.min(low, v[i]);
    expect(Math.abs(low)).toBeLessThan(1e-6); // measured 6e-9 m
  });

  it('the mesh three.js skins at rest is the evaluator’s body in the T-pose (1e-5 m)', () => {
    const d = maxDistance(threeVertices(vrm), reference(params));
    console.log(`three-vrm rest mesh vs the CPU evaluator at the T-pose: max ${d.toExponential(2)} m`);
    expect(d).toBeLessThan(3e-6); // measured 2.6e-7
  });

  it('each expression preset at 1 moves the mesh as the model’s face units at the bound weights do', () => {
    const manager = vrm.expressionManager;
    if (!manager) throw new Error('no expression manager');
    const presets = Object.keys(EXPRESSION_PRESETS);
    expect(manager.expressions.map((e) => e.expressionName).sort()).toEqual([...presets].sort());
    const neutral = threeVertices(vrm);
    const names = model.meta.expressions;
    let worst = 0;
    for (const preset of presets) {
      manager.setValue(preset, 1);
      manager.update();
      const moved = threeVertices(vrm);
      manager.setValue(preset, 0);
      manager.update();
      const expression = Float32Array.from(params.expression ?? []);
      for (const [target, w] of EXPRESSION_PRESETS[preset]) expression[names.indexOf(target)] += w;
      const d = maxDistance(moved, reference(params, expression));
      let far = 0;
      for (let i = 0; i < moved.length; i += 3) {
        far = Math.max(
          far,
          Math.hypot(moved[i] - neutral[i], moved[i + 1] - neutral[i + 1], moved[i + 2] - neutral[i + 2]),
        );
      }
      console.log(`${preset}: moves up to ${(far * 1000).toFixed(1)} mm; ${d.toExponential(2)} m from the evaluator`);
      expect(far, preset).toBeGreaterThan(1e-3); // measured 3.4 (lookUp) to 31.9 mm (aa)
      worst = Math.max(worst, d);
    }
    expect(worst).toBeLessThan(3e-6); // measured 3.2e-7 m (surprised)
    expect(maxDistance(threeVertices(vrm), neutral)).toBe(0);
  });
});

describe('VRM posed away from its T-pose', () => {
  it('a clip [T-pose, pose]: its first key is the body exactly, the second off by what LBS from the T-pose costs', () => {
    const names = model.meta.joints.map((j) => j.name);
    const J = names.length;
    const tPose = tPoseRotations(kinematics, toModelSource(model), params, names);
    const posed = tPose.slice();
    for (const [name, axis, angle] of [
      ['spine03', 1, 0.3],
      ['head', 0, 0.2],
      ['lowerarm01.L', 1, -0.9],
      ['upperleg01.R', 0, -0.5],
      ['lowerleg01.R', 0, 0.8],
    ] as const)
      posed[names.indexOf(name) * 3 + axis] += angle;
    const rotations = new Float32Array(2 * J * 3);
    rotations.set(tPose);
    rotations.set(posed, J * 3);
    const clip = { name: 'bend', fps: 30, rotations };
    // The same file bound to the template skeleton, as the GLB is and the VRM was: the comparison.
    const baked = bakeBody(kinematics, toModelSource(model), params, {
      pose: { rotations: tPose, translation: [0, 0, 0] },
      bakeExpression: true,
      unlimited: true,
      clip,
    });
    standOnGround(baked);
    const doc = buildGltf(baked, {
      jointNames: names,
      expressionNames: model.meta.expressions,
      influences: 8,
      name: 'template-bound',
    });
    const files = {
      'bound at the T-pose': exporter.toVrm(params, { clip }),
      'bound to the template': doc.writer.toGlb(doc.json),
    };
    const truth = evaluate(params, posed, liftOf(params));
    const rest = reference(params);
    const measured: Record<string, { first: number; max: number; mean: number }> = {};
    for (const [what, bytes] of Object.entries(files)) {
      const f = readGltf(bytes);
      const anim = f.json.animations?.find((x) => x.name === 'bend');
      if (!anim) throw new Error(`no clip in the file ${what}`);
      const atKey = (k: number) => {
        const keys = new Map<number, Record<string, number[]>>();
        for (const ch of anim.channels) {
          const width = ch.target.path === 'rotation' ? 4 : 3;
          const out = readAccessor(f, anim.samplers[ch.sampler].output);
          const key = keys.get(ch.target.node) ?? {};
          key[ch.target.path] = Array.from(out.subarray(k * width, (k + 1) * width));
          keys.set(ch.target.node, key);
        }
        return skinnedPositions(
          f,
          worldMatrices(f, (n) => nodeMatrix({ ...f.json.nodes[n], ...keys.get(n) })),
        );
      };
      const second = atKey(1);
      let mean = 0;
      for (let i = 0; i < second.length; i += 3)
        mean += Math.hypot(second[i] - truth[i], second[i + 1] - truth[i + 1], second[i + 2] - truth[i + 2]);
      measured[what] = {
        first: maxDistance(atKey(0), rest),
        max: maxDistance(second, truth),
        mean: mean / (second.length / 3),
      };
      const m = measured[what];
      console.log(
        `VRM clip, ${what}: T-pose key ${m.first.toExponential(2)} m; bent key max ${(m.max * 1000).toFixed(2)} mm, mean ${(m.mean * 1000).toFixed(3)} mm from the evaluator`,
      );
    }
    const atTPose = measured['bound at the T-pose'];
    expect(atTPose.first).toBeLessThan(3e-6); // measured 2.6e-7
    // Neither file animates the pose's correctives; binding at the T-pose adds LBS from there.
    expect(atTPose.max).toBeLessThan(0.05); // measured 9.6 mm
  });
});
