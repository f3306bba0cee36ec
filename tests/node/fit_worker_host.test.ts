/** The fit worker's message protocol in Node: init, progress, result, a cancel message mid-fit, errors. */
import { describe, expect, it } from 'vitest';
import { BodyKeypointModel } from '../../src/fit/solve/BodyKeypointModel';
import { FitWorkerHost, type FitWorkerReply } from '../../src/fit/solve/FitWorkerHost';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { makeBody } from './fitSynthetic';
import { loadDefaultModel } from './kinematicsModel';

describe('FitWorkerHost', () => {
  it('answers init, streams progress, returns a result, and stops a fit on a cancel message', async () => {
    const kinematics = await Kinematics.load();
    const model = await loadDefaultModel();
    const replies: FitWorkerReply[] = [];
    let host: FitWorkerHost | null = null;
    host = new FitWorkerHost(
      (reply) => {
        replies.push(reply);
        // Cancel fit 2 from "the page" at its third body iteration, as a message.
        if (
          reply.type === 'progress' &&
          reply.id === 2 &&
          reply.progress.stage === 'body' &&
          reply.progress.iteration === 3
        ) {
          setTimeout(() => void host?.handle({ type: 'cancel', id: 2 }), 0);
        }
      },
      async () => ({ kinematics, model }),
    );
    const probe = BodyKeypointModel.create(kinematics, model);
    const input = makeBody(probe, 1).input;
    probe.dispose();
    await host.handle({ type: 'fit', id: 0, input });
    expect(replies.pop()).toMatchObject({ type: 'error', id: 0, message: expect.stringContaining('send init') });
    await host.handle({ type: 'init', modelUrl: 'unused' });
    expect(replies.pop()).toEqual({ type: 'ready' });
    await host.handle({ type: 'fit', id: 1, input, options: { maxIterations: 4 } });
    const last = replies[replies.length - 1];
    expect(last.type).toBe('result');
    if (last.type !== 'result') return;
    // The fitted base mesh through the fitted camera: every vertex in front of it, and the body keypoints,
    // projected by the solver itself, inside the mesh's projected extent (the keypoints are joints and
    // vertices of that mesh).
    const { pixels, positions } = last.mesh;
    expect(3 * pixels.length).toBe(2 * positions.length);
    expect(positions.length / 3).toBeGreaterThan(1000);
    expect(Math.max(...positions.filter((_, i) => i % 3 === 2))).toBeLessThan(0);
    const xs = Array.from(pixels.filter((_, i) => i % 2 === 0));
    const ys = Array.from(pixels.filter((_, i) => i % 2 === 1));
    const projected = last.result.projected;
    for (let k = 0; k < projected.length / 2; k++) {
      expect(projected[2 * k]).toBeGreaterThan(Math.min(...xs) - 1);
      expect(projected[2 * k]).toBeLessThan(Math.max(...xs) + 1);
      expect(projected[2 * k + 1]).toBeGreaterThan(Math.min(...ys) - 1);
      expect(projected[2 * k + 1]).toBeLessThan(Math.max(...ys) + 1);
    }
    expect(replies.filter((r) => r.type === 'progress' && r.id === 1).length).toBeGreaterThanOrEqual(5);
    replies.length = 0;
    await host.handle({ type: 'fit', id: 2, input });
    const bodySteps = replies.filter((r) => r.type === 'progress' && r.progress.stage === 'body').length;
    expect(replies[replies.length - 1]).toMatchObject({
      type: 'error',
      id: 2,
      cancelled: true,
      message: 'fit 2 cancelled',
    });
    // The cancel arrives during iteration 4's yield: no iteration after it reports.
    expect(bodySteps).toBe(3);
  });
});
