/**
 * The pose library (`src/model/poses/`, `src/ui/pose/`): presets inside the joint limits, mirroring
 * (an involution, the mirrored body by the wasm rig), the shipped clips decoded against the tool's own
 * decoded values (`tests/fixtures/clips/decoded.json`, `python -m tools.clips`), randomise within its
 * bounds and deterministic per seed, and the clip player's play, pause and loop.
 */
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { PoseDecoder } from '../../src/fit/solve/PoseDecoder';
import { BodyRig } from '../../src/kinematics/BodyRig';
import { Kinematics } from '../../src/kinematics/Kinematics';
import type { AtlasModel } from '../../src/model/AtlasModel';
import { BodyParameters } from '../../src/model/BodyParameters';
import { type ClipManifest, parseClipManifest } from '../../src/model/poses/clipManifest';
import { groupJoints } from '../../src/model/poses/jointGroups';
import {
  anglesOutsideLimits,
  type JointLimits,
  mirrorRotations,
  PoseError,
  presetRotations,
} from '../../src/model/poses/jointRotations';
import { MotionClip } from '../../src/model/poses/MotionClip';
import { PRESETS } from '../../src/model/poses/presetData';
import { SeededRandom } from '../../src/model/poses/SeededRandom';
import { toModelSource } from '../../src/model/toModelSource';
import { ClipPlayer, type ClipPlayerClock } from '../../src/scene/ClipPlayer';
import { randomPriorPose } from '../../src/ui/pose/randomPriorPose';
import { loadDefaultModel } from './kinematicsModel';

const CLIPS = new URL('../../public/clips/', import.meta.url);
const fixture = JSON.parse(readFileSync(new URL('../fixtures/clips/decoded.json', import.meta.url), 'utf8')) as {
  clips: { id: string; frames: number[]; decoded: number[][]; translation: number[][]; original: number[][] }[];
};
const SYMMETRIC = ['a-pose', 't-pose', 'relaxed', 'sitting', 'hands-on-hips'];

function readClip(manifest: ClipManifest, id: string): MotionClip {
  const entry = manifest.clips.find((c) => c.id === id);
  if (!entry) throw new Error(`no clip ${id}`);
  const bytes = readFileSync(new URL(entry.file, CLIPS));
  return MotionClip.fromBytes(
    manifest,
    entry,
    bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength),
  );
}

describe('pose library', () => {
  let model: AtlasModel;
  let names: readonly string[];
  let limits: JointLimits;
  let manifest: ClipManifest;
  beforeAll(async () => {
    model = await loadDefaultModel();
    names = model.meta.joints.map((j) => j.name);
    limits = { lower: model.f32('jointLimits.lower'), upper: model.f32('jointLimits.upper') };
    manifest = parseClipManifest(JSON.parse(readFileSync(new URL('manifest.json', CLIPS), 'utf8')), names);
  });

  it('has the eight presets, each inside the joint limits', () => {
    expect(PRESETS.map((p) => p.id)).toEqual(
      expect.arrayContaining([
        'a-pose',
        't-pose',
        'relaxed',
        'sitting',
        'walking',
        'running',
        'arms-crossed',
        'hands-on-hips',
      ]),
    );
    for (const preset of PRESETS) {
      const theta = presetRotations(preset, names);
      // The limits are float32 radians, the presets degrees to 0.01° turned into float32 radians (the
      // generator checked them in float64). Measured: no angle outside, by any amount; 1e-6 rad leaves room
      // for the float32 rounding of an angle generated exactly on a limit.
      expect(anglesOutsideLimits(theta, limits, names, 1e-6), preset.id).toEqual([]);
      if (preset.id !== 'a-pose')
        expect(
          theta.some((v) => v !== 0),
          preset.id,
        ).toBe(true);
    }
    expect(() => presetRotations({ id: 'x', label: 'X', degrees: { 'elbow.L': [0, 0, 1] } }, names)).toThrow(
      /no joint "elbow.L"/,
    );
    expect(() => presetRotations({ id: 'x', label: 'X', degrees: { head: [0, Number.NaN, 1] } }, names)).toThrow(
      PoseError,
    );
  });

  it('mirrors: twice is the identity, symmetric presets are their own mirror, the rig gives the mirrored skeleton', async () => {
    const random = new SeededRandom(7);
    const theta = Float32Array.from({ length: names.length * 3 }, () => random.normal() * 0.4);
    expect(Array.from(mirrorRotations(mirrorRotations(theta, model.meta.joints), model.meta.joints))).toEqual(
      Array.from(theta),
    );
    for (const preset of PRESETS) {
      const p = presetRotations(preset, names);
      const m = mirrorRotations(p, model.meta.joints);
      const differs = p.some((v, i) => Math.abs(v - m[i]) > 1e-6);
      expect(differs, preset.id).toBe(!SYMMETRIC.includes(preset.id));
    }
    // The sign flips against an independent reference: the wasm rig's joint positions of the mirrored
    // pose are those of the pose, x → −x, at each joint's twin.
    const kinematics = await Kinematics.load();
    const rig = BodyRig.create(kinematics, toModelSource(model));
    const params = new BodyParameters(model.meta);
    const walking = PRESETS.find((p) => p.id === 'walking');
    if (!walking) throw new Error('no walking preset');
    const pose = presetRotations(walking, names);
    params.setParams({ pose: { rotations: pose } });
    rig.sync(params);
    const a = Float32Array.from(rig.rig.jointPositions);
    params.setParams({ pose: { rotations: mirrorRotations(pose, model.meta.joints) } });
    rig.sync(params);
    const b = rig.rig.jointPositions;
    let worst = 0;
    model.meta.joints.forEach(({ mirror }, j) => {
      const sign = [-1, 1, 1];
      for (let k = 0; k < 3; k++) worst = Math.max(worst, Math.abs(sign[k] * a[mirror * 3 + k] - b[j * 3 + k]));
    });
    // Measured 0 m: the model's skeleton is mirror-symmetric exactly, in float32 too.
    expect(worst).toBeLessThan(1e-6);
    rig.dispose();
  });

  it('decodes the shipped clips to the values the tool decoded, within the stated error of the retargeted angles', () => {
    expect(manifest.clips.length).toBeGreaterThanOrEqual(4);
    for (const expected of fixture.clips) {
      const clip = readClip(manifest, expected.id);
      const rotations = new Float64Array(names.length * 3);
      const translation = new Float64Array(3);
      expected.frames.forEach((f, i) => {
        clip.frame(f, rotations, translation);
        const values = clip.entry.channels.map(([j, k]) => rotations[j * 3 + k]);
        // The same code·step products in float64: equal to rounding (measured 0).
        expect(Math.max(...values.map((v, c) => Math.abs(v - expected.decoded[i][c])))).toBeLessThan(1e-12);
        const error = Math.max(...values.map((v, c) => Math.abs(v - expected.original[i][c]))) * (180 / Math.PI);
        // Half a code, π/32767/2 rad = 0.00275°: the quantisation's bound, which the manifest states.
        expect(error).toBeLessThanOrEqual(clip.entry.maxAngleErrorDegrees + 1e-9);
        expect(clip.entry.maxAngleErrorDegrees).toBeLessThan(0.003);
        expect(Array.from(translation).map((v, k) => Math.abs(v - expected.translation[i][k]))).toEqual([
          expect.closeTo(0, 12),
          expect.closeTo(0, 12),
          expect.closeTo(0, 12),
        ]);
        // Sampling exactly at a frame's time gives that frame.
        const sampled = new Float64Array(names.length * 3);
        clip.sample(f / clip.fps, sampled, new Float64Array(3));
        expect(Math.max(...sampled.map((v, c) => Math.abs(v - rotations[c])))).toBeLessThan(1e-12);
      });
      // Every shipped frame lies inside the limits (the tool clamped them; codes round within half a step).
      for (let f = 0; f < clip.frames; f += 7) {
        clip.frame(f, rotations, translation);
        expect(anglesOutsideLimits(rotations, limits, names, manifest.angleStep)).toEqual([]);
      }
    }
  });

  it('refuses a clip file of the wrong size and a manifest for other joints, saying why', () => {
    const entry = manifest.clips[0];
    expect(() => MotionClip.fromBytes(manifest, entry, new ArrayBuffer(10))).toThrow(/has 10 bytes/);
    const raw = JSON.parse(readFileSync(new URL('manifest.json', CLIPS), 'utf8'));
    expect(() => parseClipManifest(raw, names.slice(1))).toThrow(/another skeleton/);
    expect(() => parseClipManifest({ ...raw, version: 9 }, names)).toThrow(/version/);
    raw.clips[0].channels[0] = [500, 0];
    expect(() => parseClipManifest(raw, names)).toThrow(/clips\[0\]\.channels\[0\]/);
  });

  it('draws skeleton and surface coefficients within ±2.5 and a prior pose inside the limits, the same per seed', () => {
    const a = new SeededRandom(42).clippedNormals(20000, 2.5);
    expect(Array.from(new SeededRandom(42).clippedNormals(20000, 2.5))).toEqual(Array.from(a));
    expect(Array.from(new SeededRandom(43).clippedNormals(20, 2.5))).not.toEqual(Array.from(a.subarray(0, 20)));
    expect(Math.max(...a.map(Math.abs))).toBeLessThanOrEqual(2.5);
    const mean = a.reduce((s, v) => s + v, 0) / a.length;
    const variance = a.reduce((s, v) => s + (v - mean) ** 2, 0) / a.length;
    // N(0,1) clipped at ±2.5 has variance (2Φ(2.5) − 1) − 5φ(2.5) + 12.5(1 − Φ(2.5)) = 0.9776; 20,000 draws
    // give standard errors of ~0.007 (mean) and ~0.01 (variance): measured mean −0.0031, variance 0.9788.
    expect(Math.abs(mean)).toBeLessThan(0.05);
    expect(Math.abs(variance - 0.9776)).toBeLessThan(0.05);

    const prior = model.meta.learned.posePrior;
    if (!prior) throw new Error('the default model has no pose prior');
    const decoder = PoseDecoder.fromOnnx(model.file(prior.decoder), prior);
    const base = new Float32Array(names.length * 3);
    base[names.indexOf('finger2-1.L') * 3] = 0.3;
    const first = randomPriorPose(decoder, new SeededRandom(1), base, limits);
    expect(Array.from(randomPriorPose(decoder, new SeededRandom(1), base, limits).rotations)).toEqual(
      Array.from(first.rotations),
    );
    expect(Array.from(randomPriorPose(decoder, new SeededRandom(2), base, limits).rotations)).not.toEqual(
      Array.from(first.rotations),
    );
    expect(anglesOutsideLimits(first.rotations, limits, names)).toEqual([]);
    // The decoder poses its 37 joints; a finger it does not cover keeps the angle it had.
    expect(first.rotations[names.indexOf('finger2-1.L') * 3]).toBeCloseTo(0.3, 6);
    expect(decoder.joints.some((j) => first.rotations.subarray(j * 3, j * 3 + 3).some((v) => v !== 0))).toBe(true);
  });

  it('groups every joint into exactly one body part', () => {
    const groups = groupJoints(names);
    expect(groups.flatMap((g) => g.joints).sort((x, y) => x - y)).toEqual(names.map((_, j) => j));
    const of = (name: string) => groups.find((g) => g.joints.includes(names.indexOf(name)))?.label;
    expect([of('spine03'), of('head'), of('wrist.L'), of('finger3-2.R'), of('toes.L')]).toEqual([
      'Trunk',
      'Head and neck',
      'Left arm',
      'Right hand',
      'Left leg',
    ]);
  });

  it('plays a clip on the parameters, pauses, loops and stops at the end', () => {
    const callbacks: ((now: number) => void)[] = [];
    const clock: ClipPlayerClock = {
      request: (cb) => callbacks.push(cb),
      cancel: (handle) => {
        callbacks[handle - 1] = () => {};
      },
    };
    let now = 0;
    const step = (ms: number) => {
      now += ms;
      callbacks[callbacks.length - 1](now);
    };
    // Frames of 100 ms: below the player's cap of a second a frame, which keeps a stalled tab from skipping.
    const run = (seconds: number) => {
      for (let i = 0; i < Math.round(seconds * 10); i++) step(100);
    };
    const params = new BodyParameters(model.meta);
    const player = new ClipPlayer(params, clock);
    const clip = readClip(manifest, '02_01');
    player.load(clip);
    expect(params.rotations.some((v) => v !== 0)).toBe(true);
    player.play();
    step(0);
    run(0.5);
    expect(player.time).toBeCloseTo(0.5, 9);
    const want = new Float32Array(names.length * 3);
    clip.sample(player.time, want, new Float32Array(3));
    expect(Array.from(params.rotations)).toEqual(Array.from(want));
    player.pause();
    const revision = params.revisions.pose;
    const requested = callbacks.length;
    step(1000);
    expect([player.time, params.revisions.pose, callbacks.length]).toEqual([player.time, revision, requested]);
    expect(player.time).toBeCloseTo(0.5, 9);
    player.speed = 2;
    player.play();
    step(0);
    // The clip is 2.83 s: at 2× it reaches the end after (2.83 − 0.5) / 2 s and wraps round.
    const toEnd = (clip.duration - 0.5) / 2;
    run(Math.ceil(toEnd * 10) / 10);
    expect(player.time).toBeCloseTo(0.5 + 2 * (Math.ceil(toEnd * 10) / 10) - clip.duration, 6);
    expect(player.playing).toBe(true);
    player.loop = false;
    run(2);
    expect([player.time, player.playing]).toEqual([clip.duration, false]);
    expect(params.translation[0]).toBe(0);
    player.dispose();
  });
});
