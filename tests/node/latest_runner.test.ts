/**
 * `LatestRunner`, which keeps onnxruntime-web's runs one at a time: a request made while a run is in
 * flight waits for the next run, a newer one supersedes it, a failed run rejects its own request only,
 * and `settled` waits for the last run.
 */
import { describe, expect, it } from 'vitest';
import { LatestRunner } from '../../src/kinematics/LatestRunner';

/** A job whose runs finish when `finish` is called, recording the input each read when it started. */
function controlledJob() {
  const started: number[] = [];
  const pending: { resolve: () => void; reject: (e: unknown) => void }[] = [];
  let input = 0;
  const job = () =>
    new Promise<void>((resolve, reject) => {
      started.push(input);
      pending.push({ resolve, reject });
    });
  const flush = () => new Promise((r) => setTimeout(r, 0));
  return {
    started,
    job,
    stage: (v: number) => {
      input = v;
    },
    finish: async (error?: unknown) => {
      const p = pending.shift();
      if (!p) throw new Error('no run in flight');
      if (error) p.reject(error);
      else p.resolve();
      await flush();
    },
  };
}

describe('LatestRunner', () => {
  it('runs the newest input after the run in flight and skips the ones in between', async () => {
    const c = controlledJob();
    const runner = new LatestRunner(c.job);
    c.stage(1);
    const a = runner.request();
    expect(runner.busy).toBe(true);
    c.stage(2);
    const b = runner.request();
    c.stage(3);
    const d = runner.request();
    await c.finish();
    await c.finish();
    expect(await Promise.all([a, b, d])).toEqual([true, false, true]);
    expect(c.started).toEqual([1, 3]);
    await runner.settled();
    expect(runner.busy).toBe(false);
  });

  it('rejects only the request whose run failed, and goes on', async () => {
    const c = controlledJob();
    const runner = new LatestRunner(c.job);
    const a = runner.request();
    const b = runner.request();
    // The expectation holds a's handler before the run fails, so its rejection is never unhandled.
    const failed = expect(a).rejects.toThrow('device lost');
    await c.finish(new Error('device lost'));
    await failed;
    await c.finish();
    expect(await b).toBe(true);
  });

  it('cancel drops the waiting request; settled waits for the one in flight', async () => {
    const c = controlledJob();
    const runner = new LatestRunner(c.job);
    const a = runner.request();
    const b = runner.request();
    runner.cancel();
    expect(await b).toBe(false);
    let settled = false;
    void runner.settled().then(() => {
      settled = true;
    });
    await new Promise((r) => setTimeout(r, 0));
    expect(settled).toBe(false);
    await c.finish();
    expect(await a).toBe(true);
    expect(settled).toBe(true);
    expect(c.started.length).toBe(1);
  });
});
