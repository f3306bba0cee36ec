/**
 * Stage 3 on real perception: the pipeline's own mask of two renders of the body with surface
 * component 3 at ∓2.5 (`tests/fixtures/perception/images/`, from docs/img/model/surface-3.png), through
 * `fitInput` and `fitBody` as the app runs them (docs/fitting.md, "Stage 3: surface from the silhouette").
 */
import * as ort from 'onnxruntime-web';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { fitInput } from '../../src/fit/PhotoFitter';
import { POSE_DETECTION_MODEL, POSE_LANDMARK_MODEL } from '../../src/fit/perception/modelSpecs';
import { PosePipeline } from '../../src/fit/perception/PosePipeline';
import type { PerceptionResult } from '../../src/fit/perception/protocol';
import { BodyKeypointModel } from '../../src/fit/solve/BodyKeypointModel';
import { fitBody } from '../../src/fit/solve/fitBody';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { loadDefaultModel } from './kinematicsModel';
import { fixtureImage, loadModelFile, missingModels } from './perceptionFixtures';

ort.env.wasm.numThreads = 1;
const { missing, message } = missingModels([POSE_DETECTION_MODEL.file, POSE_LANDMARK_MODEL.file]);

describe('stage 3 on perception of renders', () => {
  if (missing.length > 0) {
    if (process.env.CI) it('has its models', () => expect.fail(`${message} (CI is set: a missing input fails)`));
    else it.skip(message, () => {});
    return;
  }
  let pipeline: PosePipeline;
  let model: BodyKeypointModel;
  beforeAll(async () => {
    pipeline = await PosePipeline.create(ort, loadModelFile);
    model = BodyKeypointModel.create(await Kinematics.load(), await loadDefaultModel());
  });
  afterAll(async () => {
    await pipeline?.dispose();
  });

  it('gives component 3 its rendered sign on the front view (−1.34 for −2.5) and a plausible shape on both (largest |β^s| 1.72 and 1.63, bound 3)', async () => {
    const got: number[] = [];
    const largest: number[] = [];
    for (const name of ['body-front.png', 'body-side.png']) {
      const image = fixtureImage(name);
      const pose = await pipeline.run(image);
      const input = fitInput({ width: image.width, height: image.height, exif: {} }, {
        pose,
      } as unknown as PerceptionResult);
      expect(input.mask, 'the mask reaches the solver').toBeDefined();
      const r = await fitBody(model, input);
      const s = r.parameters.surface;
      const stage = r.energies.find((e) => e.stage === 'surface');
      got.push(s[2]);
      largest.push(Math.max(...s.map(Math.abs)));
      console.log(
        `${name}: β^s[0..5] ${s
          .slice(0, 6)
          .map((v) => v.toFixed(2))
          .join(' ')}, largest |β^s| ${largest[largest.length - 1].toFixed(2)}; ` +
          `stage 3 E ${stage?.initial.toFixed(1)} → ${stage?.final.toFixed(1)}, ${stage?.milliseconds.toFixed(0)} ms`,
      );
    }
    expect(got[0]).toBeLessThan(0);
    for (const b of largest) expect(b).toBeLessThan(3);
  }, 240_000);
});
