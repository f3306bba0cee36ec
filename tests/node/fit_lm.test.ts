/**
 * The solver's Levenberg–Marquardt on problems with known minima: a consistent linear system (the
 * minimum is the generating x*), Rosenbrock's function as least squares (minimum (1, 1)), fixed
 * parameters, and abort.
 */
import { describe, expect, it } from 'vitest';
import { type LeastSquaresProblem, levenbergMarquardt } from '../../src/fit/solve/LevenbergMarquardt';
import { random } from './fitSynthetic';

/** A least-squares problem on plain vectors from a residual function and its Jacobian. */
function vectorProblem(
  p: number,
  residuals: (x: Float64Array) => Float64Array,
  jacobian: (x: Float64Array) => Float64Array,
): LeastSquaresProblem<Float64Array> {
  const energy = (x: Float64Array) => residuals(x).reduce((s, v) => s + v * v, 0);
  return {
    parameterCount: p,
    energy: (x) => ({ energy: energy(x), terms: {} }),
    linearise: (x) => ({ energy: energy(x), terms: {}, residuals: residuals(x), jacobian: jacobian(x) }),
    retract: (x, d) => x.map((v, i) => v + d[i]),
  };
}

describe('levenbergMarquardt', () => {
  it('solves a consistent linear system to its generating x* within 1e-9', async () => {
    const u = random(21);
    const [m, p] = [12, 5];
    const a = Float64Array.from({ length: m * p }, () => u() - 0.5);
    const xs = Float64Array.from({ length: p }, () => 4 * u() - 2);
    const b = Float64Array.from({ length: m }, (_, i) => xs.reduce((s, v, j) => s + a[i * p + j] * v, 0));
    const problem = vectorProblem(
      p,
      (x) => Float64Array.from({ length: m }, (_, i) => x.reduce((s, v, j) => s + a[i * p + j] * v, 0) - b[i]),
      () => a,
    );
    const fit = await levenbergMarquardt(problem, new Float64Array(p));
    const err = Math.max(...fit.state.map((v, i) => Math.abs(v - xs[i])));
    expect(err).toBeLessThan(1e-9);
    expect(fit.energy).toBeLessThan(1e-18);
  });

  it("minimises Rosenbrock's function from (−1.2, 1) to (1, 1) within 1e-6", async () => {
    const problem = vectorProblem(
      2,
      (x) => Float64Array.of(10 * (x[1] - x[0] * x[0]), 1 - x[0]),
      (x) => Float64Array.of(-20 * x[0], 10, -1, 0),
    );
    const fit = await levenbergMarquardt(problem, Float64Array.of(-1.2, 1), { maxIterations: 200 });
    expect(Math.abs(fit.state[0] - 1) + Math.abs(fit.state[1] - 1)).toBeLessThan(1e-6);
    expect(fit.reason).not.toBe('iteration limit');
  });

  it('keeps parameters outside `free` fixed and rejects when aborted', async () => {
    const problem = vectorProblem(
      2,
      (x) => Float64Array.of(x[0] - 3, x[1] + 2),
      () => Float64Array.of(1, 0, 0, 1),
    );
    const fit = await levenbergMarquardt(problem, Float64Array.of(0, 5), { free: [0] });
    // The stop is relative to E, which the fixed residual (7² = 49) dominates: measured 1.0e-6 from 3.
    expect(Math.abs(fit.state[0] - 3)).toBeLessThan(1e-5);
    expect(fit.state[1]).toBe(5);
    const controller = new AbortController();
    controller.abort(new Error('stop'));
    await expect(levenbergMarquardt(problem, Float64Array.of(0, 0), { signal: controller.signal })).rejects.toThrow(
      'stop',
    );
  });
});
