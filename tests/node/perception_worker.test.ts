/**
 * The perception Worker's protocol: `PerceptionClient` (the page's side) talking to
 * `PerceptionService` (the Worker's side) through a stand-in port that structured-clones every
 * message with its transfer list, as `postMessage` does. Results match the pipeline run directly;
 * progress, cancellation and errors (with their codes and scores) cross the boundary. Needs the
 * perception models (see perception_pose.test.ts); the missing-model case does not.
 */
import * as ort from 'onnxruntime-web';
import { afterAll, beforeAll, describe, expect, it, vi } from 'vitest';
import { FacePipeline } from '../../src/fit/perception/FacePipeline';
import { HandPipeline } from '../../src/fit/perception/HandPipeline';
import { POSE_DETECTION_MODEL, POSE_LANDMARK_MODEL } from '../../src/fit/perception/modelSpecs';
import { PerceptionClient, type PerceptionPort } from '../../src/fit/perception/PerceptionClient';
import { PerceptionError } from '../../src/fit/perception/PerceptionError';
import { PerceptionService } from '../../src/fit/perception/PerceptionService';
import { type ModelLoader, PosePipeline } from '../../src/fit/perception/PosePipeline';
import type { PerceptionRequest, PerceptionResponse } from '../../src/fit/perception/protocol';
import { SelfieSegmenter } from '../../src/fit/perception/SelfieSegmenter';
import { fixtureImage, loadModelFile, missingModels } from './perceptionFixtures';

ort.env.wasm.numThreads = 1;

/** A Worker stand-in: the client's messages go to a service, both ways through structuredClone. */
function connect(load: ModelLoader): { port: PerceptionPort; loads: () => number } {
  let listener: ((event: MessageEvent<PerceptionResponse>) => void) | null = null;
  let creations = 0;
  const count = <T>(make: () => Promise<T>) => {
    creations++;
    return make();
  };
  const service = new PerceptionService(
    (message, transfer) => {
      const copy = structuredClone(message, { transfer });
      setTimeout(() => listener?.({ data: copy } as MessageEvent<PerceptionResponse>), 0);
    },
    {
      createPosePipeline: () => count(() => PosePipeline.create(ort, load)),
      createHandPipeline: () => count(() => HandPipeline.create(ort, load)),
      createFacePipeline: () => count(() => FacePipeline.create(ort, load)),
      createSelfieSegmenter: () => count(() => SelfieSegmenter.create(ort, load)),
      readBitmap: () => {
        throw new Error('no bitmaps in Node');
      },
    },
  );
  const port: PerceptionPort = {
    postMessage(message: PerceptionRequest, transfer: Transferable[]) {
      const copy = structuredClone(message, { transfer });
      if (copy.type !== 'configure') setTimeout(() => service.handle(copy), 0);
    },
    addEventListener(_type, l) {
      listener = l;
    },
    terminate() {
      listener = null;
    },
  };
  return { port, loads: () => creations };
}

const ORIGIN = 'http://app.test';
const config = { modelsBase: `${ORIGIN}/models/perception/` };

describe('perception Worker protocol', () => {
  beforeAll(() => {
    vi.stubGlobal('location', new URL(`${ORIGIN}/`));
  });
  afterAll(() => {
    vi.unstubAllGlobals();
  });

  it('refuses model folders on another origin', () => {
    expect(
      () => new PerceptionClient({ modelsBase: 'https://cdn.example/models/' }, connect(loadModelFile).port),
    ).toThrow(/https:\/\/cdn\.example\/models\/ is not on this page's origin http:\/\/app\.test/);
  });

  it('reports a missing model as model-missing, naming the file, and tries again on the next run', async () => {
    const { port, loads } = connect(async (file) => {
      throw new Error(`${ORIGIN}/models/perception/${file}: HTTP 404 Not Found`);
    });
    const client = new PerceptionClient(config, port);
    const image = { width: 8, height: 8, data: new Uint8Array(256) };
    for (let i = 1; i <= 2; i++) {
      const e = await client.perceive(image).catch((x: unknown) => x);
      expect(e).toBeInstanceOf(PerceptionError);
      expect((e as PerceptionError).code).toBe('model-missing');
      expect((e as Error).message).toMatch(/pose_detection\.onnx could not be read: .*HTTP 404/);
      expect(loads()).toBe(i);
    }
    client.dispose();
  });

  const { missing, message } = missingModels([POSE_DETECTION_MODEL.file, POSE_LANDMARK_MODEL.file]);
  if (missing.length > 0) {
    if (process.env.CI) it('has its models', () => expect.fail(`${message} (CI is set: a missing input fails)`));
    else it.skip(message, () => {});
    return;
  }

  it('returns what the pipeline returns, with progress, loading the models once', async () => {
    const { port, loads } = connect(loadModelFile);
    const client = new PerceptionClient(config, port);
    const image = fixtureImage('bodies-pair.png');
    const stages: string[] = [];
    const got = (await client.perceive(image, { onProgress: (s, f) => stages.push(`${s} ${f.toFixed(2)}`) })).pose;
    expect(stages).toEqual(['load 0.00', 'detect 0.10', 'landmarks 0.55', 'done 1.00']);
    const direct = await PosePipeline.create(ort, loadModelFile);
    const want = await direct.run(image);
    await direct.dispose();
    expect(got.detections.length).toBe(2);
    expect(got.pose.landmarks).toEqual(want.pose.landmarks);
    expect(got.pose.worldLandmarks).toEqual(want.pose.worldLandmarks);
    expect(got.pose.mask).toEqual(want.pose.mask);
    const second = await client.perceive(image, { person: 1 });
    expect(second.pose.person).toBe(1);
    expect(second.hands).toBeUndefined();
    expect(loads()).toBe(1);
    client.dispose();
  });

  it('adds hands, face and the selfie mask where asked, loading each on the first run that needs it', async () => {
    const { port, loads } = connect(loadModelFile);
    const client = new PerceptionClient(config, port);
    const stages: string[] = [];
    const image = fixtureImage('body-front.png');
    const r = await client.perceive(image, {
      hands: true,
      face: true,
      selfieMask: true,
      onProgress: (s) => stages.push(s),
    });
    expect(stages).toEqual(['load', 'detect', 'landmarks', 'hands', 'face', 'selfie', 'done']);
    expect(loads()).toBe(4);
    expect(r.selfie?.mask.length).toBe(360 * 360);
    expect(r.hands?.hands.length).toBe(2);
    expect(r.hands?.hands[0].landmarks.length).toBe(21 * 5);
    // Found from the pose, holistic's way (the whole-image face detector misses this small face).
    expect(r.face?.faces.length).toBe(1);
    expect(r.face?.faces[0].landmarks.length).toBe(468 * 5);
    const again = await client.perceive(image, { hands: true });
    expect(again.hands?.hands.length).toBe(2);
    expect(again.selfie).toBeUndefined();
    expect(loads()).toBe(4);
    client.dispose();
  });

  it('cancels a run, queued or in flight, and carries no-person with its score', async () => {
    const { port } = connect(loadModelFile);
    const client = new PerceptionClient(config, port);
    const image = fixtureImage('body-front.png');
    // Aborted at once: the cancel message reaches the Worker while the run loads its models.
    const controller = new AbortController();
    const first = client.perceive(image, { signal: controller.signal });
    controller.abort();
    const queued = new AbortController();
    const second = client.perceive(image, { signal: queued.signal });
    queued.abort();
    const [e1, e2] = await Promise.all([first.catch((e) => e), second.catch((e) => e)]);
    expect((e1 as PerceptionError).code).toBe('cancelled');
    expect((e2 as PerceptionError).code).toBe('cancelled');
    const blank = { width: 32, height: 32, data: new Uint8Array(32 * 32 * 4).fill(255) };
    const e3 = await client.perceive(blank).catch((e) => e);
    expect((e3 as PerceptionError).code).toBe('no-person');
    expect((e3 as PerceptionError).bestScore).toBeLessThan(0.5);
    const ok = await client.perceive(image);
    expect(ok.pose.pose.landmarks.length).toBe(33 * 5);
    client.dispose();
  });
});
