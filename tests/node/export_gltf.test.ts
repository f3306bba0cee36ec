/**
 * The glTF, GLB and VRM exports of a customized, posed body with an expression: each passes the
 * Khronos glTF-Validator with 0 errors, and the file reloaded and skinned reproduces the CPU reference
 * evaluator's vertices: with 8 influences by the independent reader in `gltfFile.ts`, with 4 by three.js's
 * GLTFLoader and SkinnedMesh (whose difference to the 8-influence body is measured and printed).
 */
import validator from 'gltf-validator';
import { AnimationMixer, type Mesh, type Object3D, SkinnedMesh, Vector3 } from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { beforeAll, describe, expect, it } from 'vitest';
import { BodyExporter } from '../../src/export/BodyExporter';
import { ClipError } from '../../src/export/PoseClip';
import { HUMANOID_BONES, tPoseRotations } from '../../src/export/vrm';
import { CpuEvaluator } from '../../src/kinematics/CpuEvaluator';
import { Kinematics } from '../../src/kinematics/Kinematics';
import type { AtlasModel } from '../../src/model/AtlasModel';
import { type BodyParams, ParameterError } from '../../src/model/BodyParameters';
import { toModelSource } from '../../src/model/toModelSource';
import { nodeMatrix, readAccessor, readGltf, skinnedPositions, worldMatrices } from './gltfFile';
import { loadDefaultModel } from './kinematicsModel';

let model: AtlasModel;
let kinematics: Kinematics;
let exporter: BodyExporter;
let params: BodyParams;
let J: number;
const translationAtPose = [0.05, 0.02, -0.1];
let rotationsAtPose: Float32Array;

/** `[R,3]` the CPU evaluator's posed vertices at `p` (base level), per render vertex. */
function reference(p: BodyParams, unlimited = false): Float64Array {
  const evaluator = CpuEvaluator.create(kinematics, toModelSource(model), 'base');
  try {
    if (unlimited) {
      evaluator.rig.rotationMin.fill(Number.NEGATIVE_INFINITY);
      evaluator.rig.rotationMax.fill(Number.POSITIVE_INFINITY);
    }
    evaluator.setParams(p);
    evaluator.evaluate();
    const map = evaluator.levels[0].render.renderVertices;
    const out = new Float64Array(map.length * 3);
    map.forEach((v, r) => {
      for (let c = 0; c < 3; c++) out[r * 3 + c] = evaluator.positions[v * 3 + c];
    });
    return out;
  } finally {
    evaluator.dispose();
  }
}

function maxDistance(a: ArrayLike<number>, b: ArrayLike<number>): number {
  expect(a.length).toBe(b.length);
  let m = 0;
  for (let i = 0; i < a.length; i += 3)
    m = Math.max(m, Math.hypot(a[i] - b[i], a[i + 1] - b[i + 1], a[i + 2] - b[i + 2]));
  return m;
}

async function validate(bytes: Uint8Array, what: string) {
  const report = await validator.validateBytes(bytes, { maxIssues: 50 });
  const { numErrors, numWarnings, numInfos } = report.issues;
  console.log(
    `${what}: ${bytes.length} bytes, validator ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos`,
  );
  if (numErrors) console.log(JSON.stringify(report.issues.messages.slice(0, 5)));
  return report.issues;
}

function loadThree(bytes: Uint8Array): Promise<{ scene: Object3D; animations: import('three').AnimationClip[] }> {
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
  return new Promise((resolve, reject) => new GLTFLoader().parse(buffer, '', resolve, reject));
}

/** `[R,3]` vertices of the first skinned primitive as three.js skins them (4 influences), after `update`. */
function threeSkinned(scene: Object3D): Float64Array {
  let mesh: SkinnedMesh | null = null;
  scene.traverse((o) => {
    if (!mesh && o instanceof SkinnedMesh) mesh = o;
  });
  if (!mesh) throw new Error('no SkinnedMesh in the file');
  const m = mesh as SkinnedMesh;
  scene.updateMatrixWorld(true);
  const count = (m as Mesh).geometry.getAttribute('position').count;
  const out = new Float64Array(count * 3);
  const v = new Vector3();
  for (let i = 0; i < count; i++) {
    m.getVertexPosition(i, v);
    out.set([v.x, v.y, v.z], i * 3);
  }
  return out;
}

beforeAll(async () => {
  model = await loadDefaultModel();
  kinematics = await Kinematics.load();
  exporter = new BodyExporter(kinematics, model);
  J = model.meta.joints.length;
  const joint = (name: string) => model.meta.joints.findIndex((j) => j.name === name);
  const rotations = new Float32Array(J * 3);
  const pose: [string, number, number][] = [
    ['root', 1, 0.4],
    ['spine03', 1, 0.3],
    ['head', 0, 0.2],
    ['upperarm01.L', 2, -0.6],
    ['lowerarm01.L', 0, 0.9],
    ['upperleg01.R', 0, -0.5],
    ['lowerleg01.R', 0, 0.8],
    ['finger2-2.R', 2, 0.7],
  ];
  for (const [name, axis, angle] of pose) rotations[joint(name) * 3 + axis] = angle;
  rotationsAtPose = rotations;
  const attributes = model.meta.skeletalAttributes;
  const attributeOffsets = new Float32Array(attributes.length);
  attributeOffsets[attributes.findIndex((a) => a.kind === 'scale')] = 0.15;
  attributeOffsets[attributes.findIndex((a) => a.kind !== 'scale')] = 0.03;
  const expression = new Float32Array(model.meta.expressions.length);
  for (const [name, w] of [
    ['jawOpen', 0.6],
    ['mouthSmileLeft', 0.5],
    ['eyeBlinkRight', 1],
  ] as const)
    expression[model.meta.expressions.indexOf(name)] = w;
  params = {
    surface: [1.5, -1, 0.5],
    skeleton: { coefficients: [1, -0.5], attributeOffsets },
    pose: { rotations, translation: translationAtPose },
    expression,
  };
});

describe('glTF and GLB export', () => {
  it('passes the validator with 0 errors in every variant', async () => {
    const variants: [string, Uint8Array][] = [
      ['GLB, 8 influences, pose', exporter.toGlb(params, { includePose: true })],
      ['GLB, 8 influences, rest', exporter.toGlb(params)],
      ['GLB, 4 influences, pose', exporter.toGlb(params, { includePose: true, influences: 4 })],
      ['glTF embedded', new TextEncoder().encode(exporter.toGltf(params, { includePose: true }))],
      ['VRM 1.0', exporter.toVrm(params)],
    ];
    for (const [what, bytes] of variants) expect((await validate(bytes, what)).numErrors, what).toBe(0);
  });

  it('reloads with named joints, 8 u16 influences and the 52 ARKit morph targets', () => {
    const f = readGltf(exporter.toGlb(params));
    const names = model.meta.joints.map((j) => j.name);
    expect(f.json.skins[0].joints.map((n) => f.json.nodes[n].name)).toEqual(names);
    const mesh = f.json.meshes[0];
    expect(mesh.extras?.targetNames).toEqual(model.meta.expressions);
    expect(mesh.weights?.[model.meta.expressions.indexOf('jawOpen')]).toBeCloseTo(0.6, 6);
    const prim = mesh.primitives[0];
    for (const a of ['JOINTS_0', 'JOINTS_1']) expect(f.json.accessors[prim.attributes[a]].componentType).toBe(5123);
    for (const a of ['WEIGHTS_0', 'WEIGHTS_1']) expect(f.json.accessors[prim.attributes[a]].componentType).toBe(5126);
    // The inverse bind matrices are the template skeleton's rest (zero parameters), whatever the body's skeleton.
    const ibm = readAccessor(f, f.json.skins[0].inverseBindMatrices);
    const rig = kinematics.createRig(toModelSource(model).skeleton);
    rig.update();
    let worst = 0;
    for (let j = 0; j < J; j++) {
      const w = rig.worldTransforms.subarray(j * 16, j * 16 + 16);
      for (let c = 0; c < 4; c++) {
        for (let r = 0; r < 4; r++) {
          let v = 0;
          for (let k = 0; k < 4; k++) v += ibm[j * 16 + k * 4 + r] * w[c * 4 + k];
          worst = Math.max(worst, Math.abs(v - (r === c ? 1 : 0)));
        }
      }
    }
    rig.dispose();
    console.log(`IBM · T(rest) − I: max ${worst.toExponential(2)}`);
    expect(worst).toBeLessThan(1e-6); // measured 1.0e-7
  });

  it('skinned from the file with 8 influences, equals the CPU evaluator at the pose (1e-5 m)', () => {
    const f = readGltf(exporter.toGlb(params, { includePose: true }));
    const d = maxDistance(skinnedPositions(f, worldMatrices(f)), reference(params));
    console.log(`8 influences, pose in the nodes: max ${d.toExponential(2)} m from the CPU evaluator`);
    expect(d).toBeLessThan(2e-6); // measured 1.9e-7 (the product's goal: 1e-5)
  });

  it('a clip of [rest, pose]: its keys skinned from the file give the rest exactly, the pose but for its correctives', () => {
    const rotations = new Float32Array(2 * J * 3);
    rotations.set(rotationsAtPose, J * 3);
    const translation = Float32Array.of(0, 0, 0, ...translationAtPose);
    const f = readGltf(exporter.toGlb(params, { clip: { name: 'walk', fps: 30, rotations, translation } }));
    const anim = f.json.animations?.find((a) => a.name === 'walk');
    expect(anim?.channels.length).toBe(J + 1);
    const times = readAccessor(f, anim?.samplers[0].input ?? 0);
    expect(Array.from(times)).toEqual([0, Math.fround(1 / 30)]);
    const keys = new Map<number, { rotation?: number[]; translation?: number[] }>();
    for (const ch of anim?.channels ?? []) {
      const out = readAccessor(f, anim?.samplers[ch.sampler].output ?? 0);
      const width = ch.target.path === 'rotation' ? 4 : 3;
      const k = keys.get(ch.target.node) ?? {};
      k[ch.target.path as 'rotation' | 'translation'] = Array.from(out.subarray(width, 2 * width));
      keys.set(ch.target.node, k);
    }
    // The file's rest has the joints at zero pose, so the mesh at the pose can only come from the keys.
    const poseRest = { ...params, pose: { rotations: new Float32Array(J * 3), translation: [0, 0, 0] } };
    const world = worldMatrices(f, (n) => nodeMatrix({ ...f.json.nodes[n], ...keys.get(n) }));
    // The mesh keeps the rest pose's correctives, so compare with the evaluator where they are the rest's.
    const atRest = maxDistance(skinnedPositions(f, worldMatrices(f)), reference(poseRest));
    const posed = skinnedPositions(f, world);
    const d = maxDistance(posed, reference(params));
    console.log(
      `clip: rest ${atRest.toExponential(2)} m; at the pose ${d.toExponential(2)} m (pose correctives not animated)`,
    );
    expect(atRest).toBeLessThan(2e-6); // measured 1.9e-7
    // What the glTF cannot hold: the pose's correctives (measured 7.3 mm where they act most).
    expect(d).toBeLessThan(0.05);
  });

  it('three.js GLTFLoader: the 4-influence file skins as our 4-influence LBS, and differs from the 8-influence body by a measured amount', async () => {
    const bytes = exporter.toGlb(params, { includePose: true, influences: 4 });
    const { scene, animations } = await loadThree(bytes);
    expect(animations.map((a) => a.name)).toEqual(['pose']);
    const mixer = new AnimationMixer(scene);
    mixer.clipAction(animations[0]).play();
    mixer.setTime(0);
    const three = threeSkinned(scene);
    const f = readGltf(bytes);
    const ours4 = skinnedPositions(f, worldMatrices(f));
    const truth = reference(params);
    const same = maxDistance(three, ours4);
    const diff = maxDistance(three, truth);
    let mean = 0;
    for (let i = 0; i < three.length; i += 3) {
      mean += Math.hypot(three[i] - truth[i], three[i + 1] - truth[i + 1], three[i + 2] - truth[i + 2]);
    }
    mean /= three.length / 3;
    console.log(
      `three.js 4 influences vs our 4: ${same.toExponential(2)} m; vs the 8-influence body: max ${(diff * 1000).toFixed(2)} mm, mean ${(mean * 1000).toFixed(3)} mm`,
    );
    expect(same).toBeLessThan(1e-6); // measured 1.1e-7
    // GLTFLoader reads JOINTS_0/WEIGHTS_0 only and renormalises them; ours are the 4 largest, so the
    // 8-influence file skins in three.js as the 4-influence one does.
    const eight = await loadThree(exporter.toGlb(params, { includePose: true }));
    const eightMixer = new AnimationMixer(eight.scene);
    eightMixer.clipAction(eight.animations[0]).play();
    eightMixer.setTime(0);
    const asFour = maxDistance(threeSkinned(eight.scene), three);
    console.log(`three.js on the 8-influence file vs the 4-influence file: ${asFour.toExponential(2)} m`);
    expect(asFour).toBeLessThan(1e-6); // measured 3.9e-8
    // Dropping the 4 smallest influences: measured max 11.2 mm, mean 0.08 mm on this pose.
    expect(diff).toBeLessThan(0.05);
  });

  it('rejects a clip of the wrong size and NaN parameters, naming the problem', () => {
    expect(() => exporter.toGlb(params, { clip: { fps: 30, rotations: new Float32Array(5) } })).toThrow(ClipError);
    expect(() => exporter.toGlb(params, { clip: { fps: 0, rotations: new Float32Array(J * 3) } })).toThrow(/fps/);
    const bad = { ...params, surface: [Number.NaN] };
    expect(() => exporter.toGlb(bad)).toThrow(ParameterError);
    expect(() => exporter.toObj(bad)).toThrow(/surface coefficients\[0\]: NaN/);
  });
});

describe('VRM 1.0 export', () => {
  it('maps the humanoid bones, binds the presets and stands in a T-pose that skins exactly', () => {
    const f = readGltf(exporter.toVrm(params));
    const vrm = f.json.extensions?.VRMC_vrm as {
      specVersion: string;
      meta: { licenseUrl: string; authors: string[] };
      humanoid: { humanBones: Record<string, { node: number }> };
      expressions: { preset: Record<string, { morphTargetBinds: { node: number; index: number }[] }> };
    };
    expect(f.json.extensionsUsed).toContain('VRMC_vrm');
    expect(vrm.specVersion).toBe('1.0');
    expect(vrm.meta.authors.length).toBeGreaterThan(0);
    for (const [bone, joint] of Object.entries(HUMANOID_BONES)) {
      expect(f.json.nodes[vrm.humanoid.humanBones[bone].node].name, bone).toBe(joint);
    }
    const names = f.json.meshes[0].extras?.targetNames ?? [];
    expect(names[vrm.expressions.preset.blinkLeft.morphTargetBinds[0].index]).toBe('eyeBlinkLeft');
    expect(Object.keys(vrm.expressions.preset).length).toBeGreaterThanOrEqual(17);
    // T-pose: each arm bone points along ±X (left +X), the legs keep their rest.
    const world = worldMatrices(f);
    const at = (name: string) => {
      const m = world[f.json.nodes.findIndex((n) => n.name === name)];
      return [m[12], m[13], m[14]];
    };
    for (const [s, x] of [
      ['L', 1],
      ['R', -1],
    ] as const) {
      for (const [a, b] of [
        [`upperarm01.${s}`, `lowerarm01.${s}`],
        [`lowerarm01.${s}`, `wrist.${s}`],
      ]) {
        const [p, q] = [at(a), at(b)];
        const len = Math.hypot(q[0] - p[0], q[1] - p[1], q[2] - p[2]);
        expect((x * (q[0] - p[0])) / len, `${a} along ${x > 0 ? '+' : '-'}X`).toBeGreaterThan(1 - 1e-9);
      }
    }
    // Palms down: the line across the knuckles (index to little finger) about horizontal.
    for (const s of ['L', 'R']) {
      const [a, b] = [at(`finger2-1.${s}`), at(`finger5-1.${s}`)];
      const tilt = (Math.asin((b[1] - a[1]) / Math.hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2])) * 180) / Math.PI;
      console.log(`VRM ${s} knuckles ${tilt.toFixed(1)}° from horizontal`);
      expect(Math.abs(tilt)).toBeLessThan(15); // measured 2.5°
    }
    // The file's rest is the evaluator at the T-pose with the expression baked into the vertices.
    expect(f.json.meshes[0].weights?.every((w) => w === 0)).toBe(true);
    const rotations = tPoseRotations(
      kinematics,
      toModelSource(model),
      params,
      model.meta.joints.map((j) => j.name),
    );
    // …standing on Y = 0: the evaluator's body at the T-pose, lifted by its lowest vertex.
    const atOrigin = reference({ ...params, pose: { rotations, translation: [0, 0, 0] } }, true);
    let low = Number.POSITIVE_INFINITY;
    for (let i = 1; i < atOrigin.length; i += 3) low = Math.min(low, atOrigin[i]);
    const tPose = { ...params, pose: { rotations, translation: [0, -low, 0] } };
    const skinned = skinnedPositions(f, world);
    let fileLow = Number.POSITIVE_INFINITY;
    for (let i = 1; i < skinned.length; i += 3) fileLow = Math.min(fileLow, skinned[i]);
    expect(Math.abs(fileLow)).toBeLessThan(1e-6); // measured 6.2e-9 (2.3e-8 bound to the template skeleton)
    const d = maxDistance(skinned, reference(tPose, true));
    console.log(
      `VRM rest vs the evaluator at the T-pose lifted ${(-low).toFixed(4)} m: ${d.toExponential(2)} m; lowest vertex ${fileLow.toExponential(2)} m`,
    );
    expect(d).toBeLessThan(4e-6); // measured 3.8e-7
  });
});

describe('file sizes (the table in docs/export.md)', () => {
  it('of the default body at base (EXPORT_SIZE_LEVELS=base,high for more): 4 influences cost less, embedding ~4/3', () => {
    const levels = (process.env.EXPORT_SIZE_LEVELS ?? 'base').split(',') as ('base' | 'high' | 'ultra')[];
    const none = {};
    for (const level of levels) {
      const ms: Record<string, number> = {};
      const timed = (name: string, f: () => { length: number }) => {
        const t = performance.now();
        const n = f().length;
        ms[name] = Math.round(performance.now() - t);
        return n;
      };
      const sizes = {
        glb: timed('glb', () => exporter.toGlb(none, { level })),
        glbPose: timed('glbPose', () => exporter.toGlb(none, { level, includePose: true })),
        glb4: timed('glb4', () => exporter.toGlb(none, { level, influences: 4 })),
        gltf: timed('gltf', () => exporter.toGltf(none, { level })),
        vrm: timed('vrm', () => exporter.toVrm(none, { level })),
        obj: timed('obj', () => exporter.toObj(none, { level })),
      };
      console.log(`sizes at ${level} (bytes): ${JSON.stringify(sizes)}; ms: ${JSON.stringify(ms)}`);
      expect(sizes.glb4).toBeLessThan(sizes.glb);
      expect(sizes.gltf / sizes.glb).toBeGreaterThan(1.3);
      expect(sizes.gltf / sizes.glb).toBeLessThan(1.34);
    }
  });
});
