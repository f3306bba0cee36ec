import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { faceKeypoints } from '../../src/fit/solve/FitWorkerHost';
import { parseModelMeta } from '../../src/model/modelMeta';
import { ModelFormatError } from '../../src/model/safetensors';
import { DEFAULT_MODEL_JSON } from '../support/modelFiles';

const json = JSON.parse(readFileSync(DEFAULT_MODEL_JSON, 'utf8'));

describe('face keypoints from MediaPipe face mesh landmarks', () => {
  it('reads faceMeshIndices from model.json: 14 of the 22 face keypoints have a face mesh landmark', () => {
    const meta = parseModelMeta('model.json', json);
    expect(Object.keys(meta.faceMeshIndices).length).toBe(14);
    expect(meta.faceMeshIndices).toEqual(json.faceMeshIndices);
  });

  it('refuses an index past the mesh and a name that is no face keypoint, naming the field', () => {
    const bad = (faceMeshIndices: unknown) => () => parseModelMeta('model.json', { ...json, faceMeshIndices });
    expect(bad({ ...json.faceMeshIndices, chin: 468 })).toThrow(ModelFormatError);
    expect(bad({ ...json.faceMeshIndices, chin: 468 })).toThrow(/faceMeshIndices\.chin: 468 is not a face mesh index/);
    expect(bad({ ...json.faceMeshIndices, elbow: 3 })).toThrow(/faceMeshIndices\.elbow: is not a face keypoint/);
  });

  it('takes each keypoint with an index from that landmark (visibility 1) and leaves the rest at weight 0', () => {
    // Landmark i sits at pixel (i, 1000 + i), so a keypoint's coordinates name the landmark it came from.
    const mesh = Array.from({ length: 936 }, (_, k) => (k % 2 === 0 ? k / 2 : 1000 + (k - 1) / 2));
    const names: string[] = json.keypoints.face.names;
    const { keypoints, visibility } = faceKeypoints(mesh, { names, indices: json.faceMeshIndices });
    names.forEach((name, r) => {
      const index = json.faceMeshIndices[name];
      if (index === undefined) {
        expect(visibility[r], name).toBe(0);
      } else {
        expect([keypoints[2 * r], keypoints[2 * r + 1], visibility[r]], name).toEqual([index, 1000 + index, 1]);
      }
    });
    expect(() => faceKeypoints(mesh.slice(0, 100), { names, indices: json.faceMeshIndices })).toThrow(/468×2/);
  });
});
