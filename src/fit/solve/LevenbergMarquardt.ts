import { normalEquations, solveCholesky } from './linalg';

/** A least-squares energy E(x) = Σ r̃ᵢ(x)² at a point, linearised: what {@link levenbergMarquardt} minimises. */
export interface Linearisation {
  /** E at the point (for robust terms the true robust energy, not Σ r̃²). */
  energy: number;
  /** Energy per term, by name. */
  terms: Record<string, number>;
  /** `[m]` residuals r̃ whose Jᵀr̃ is ½∇E (robust terms reweighted, IRLS). */
  residuals: Float64Array;
  /** `[m,p]` row-major ∂r̃/∂δ at δ = 0. */
  jacobian: Float64Array;
}

/** The problem: evaluate at a state, step a state by δ (on its manifold). */
export interface LeastSquaresProblem<S> {
  /** Parameter count p of a step δ. */
  readonly parameterCount: number;
  /** E and its terms at `state` (no Jacobian). */
  energy(state: S): { energy: number; terms: Record<string, number> };
  /** E, residuals and Jacobian at `state`. */
  linearise(state: S): Linearisation;
  /** `state` moved by δ `[p]` (a new state; `state` is kept). */
  retract(state: S, delta: Float64Array): S;
}

/** One iteration's report. */
export interface IterationReport {
  /** Iteration, from 1. */
  iteration: number;
  /** E after the iteration. */
  energy: number;
  /** E per term after the iteration. */
  terms: Record<string, number>;
  /** Damping μ after the iteration. */
  damping: number;
  /** Whether the iteration's step was taken. */
  accepted: boolean;
}

/** Why a run stopped. */
export type StopReason = 'energy converged' | 'step converged' | 'gradient converged' | 'iteration limit' | 'stalled';

/** Options of {@link levenbergMarquardt}. */
export interface MinimiseOptions {
  /** Free parameters (indices into δ); the others stay fixed. Default: all. */
  free?: readonly number[];
  /** Iteration limit (default 50). */
  maxIterations?: number;
  /** Stop when an accepted step lowers E by less than this fraction of E (default 1e-6). */
  energyTolerance?: number;
  /** Stop when ‖δ‖∞ < this (default 1e-7). */
  stepTolerance?: number;
  /** Stop when ‖g‖∞ < this (default 1e-9). */
  gradientTolerance?: number;
  /** Checked before each iteration and after each evaluation: an abort throws its reason. */
  signal?: AbortSignal;
  /** Called after every iteration. */
  onIteration?: (report: IterationReport) => void;
  /**
   * Awaited before each iteration, e.g. `() => new Promise((r) => setTimeout(r))` in a Worker, so that
   * a cancel message can arrive and abort `signal` while the solver runs.
   */
  yieldControl?: () => Promise<void>;
}

/** What {@link levenbergMarquardt} returns. */
export interface MinimiseResult<S> {
  /** The best state. */
  state: S;
  /** E there. */
  energy: number;
  /** E per term there. */
  terms: Record<string, number>;
  /** E at the start. */
  initialEnergy: number;
  /** Iterations run. */
  iterations: number;
  /** Why it stopped. */
  reason: StopReason;
}

/**
 * Levenberg–Marquardt with Marquardt's diagonal scaling and Nielsen's damping update: solve
 * (H + μ·diag(H)) δ = −g with H = J̃ᵀJ̃, g = J̃ᵀr̃; the gain ρ = (E(x) − E(x ⊕ δ)) / δᵀ(μ·diag(H)·δ − g)
 * (actual over predicted decrease); ρ > 0 takes the step and sets μ ← μ·max(1/3, 1 − (2ρ − 1)³),
 * ν ← 2; otherwise μ ← μ·ν, ν ← 2ν. Starts at μ = 1e-3·max diag(H). Minimises `problem` from `start`.
 * @throws the signal's reason when aborted
 */
export async function levenbergMarquardt<S>(
  problem: LeastSquaresProblem<S>,
  start: S,
  options: MinimiseOptions = {},
): Promise<MinimiseResult<S>> {
  const p = problem.parameterCount;
  const free = options.free ?? Array.from({ length: p }, (_, i) => i);
  const q = free.length;
  const maxIterations = options.maxIterations ?? 50;
  const eTol = options.energyTolerance ?? 1e-6;
  const sTol = options.stepTolerance ?? 1e-7;
  const gTol = options.gradientTolerance ?? 1e-9;
  options.signal?.throwIfAborted();
  let state = start;
  let lin = problem.linearise(state);
  const initialEnergy = lin.energy;
  let { h, g } = normalEquations(lin.residuals, lin.jacobian, lin.residuals.length, p, free);
  let mu = -1;
  let nu = 2;
  let iteration = 0;
  let reason: StopReason = 'iteration limit';
  while (iteration < maxIterations) {
    if (options.yieldControl) await options.yieldControl();
    options.signal?.throwIfAborted();
    iteration++;
    const diag = Array.from({ length: q }, (_, a) => Math.max(h[a * q + a], 1e-12));
    if (mu < 0) mu = 1e-3 * Math.max(...diag);
    if (Math.max(...g.map(Math.abs)) < gTol) {
      reason = 'gradient converged';
      iteration--;
      break;
    }
    const damped = h.slice();
    for (let a = 0; a < q; a++) damped[a * q + a] += mu * diag[a];
    const step = solveCholesky(
      damped,
      g.map((v) => -v),
      q,
    );
    let accepted = false;
    if (step) {
      const delta = new Float64Array(p);
      free.forEach((c, a) => {
        delta[c] = step[a];
      });
      const trial = problem.retract(state, delta);
      const next = problem.energy(trial);
      options.signal?.throwIfAborted();
      let predicted = 0;
      for (let a = 0; a < q; a++) predicted += step[a] * (mu * diag[a] * step[a] - g[a]);
      const gain = (lin.energy - next.energy) / predicted;
      if (Number.isFinite(next.energy) && gain > 0) {
        accepted = true;
        const decrease = lin.energy - next.energy;
        state = trial;
        const previous = lin.energy;
        lin = problem.linearise(state);
        ({ h, g } = normalEquations(lin.residuals, lin.jacobian, lin.residuals.length, p, free));
        mu *= Math.max(1 / 3, 1 - (2 * gain - 1) ** 3);
        nu = 2;
        options.onIteration?.({ iteration, energy: lin.energy, terms: lin.terms, damping: mu, accepted });
        if (decrease < eTol * Math.max(previous, 1e-300)) {
          reason = 'energy converged';
          break;
        }
        if (Math.max(...step.map(Math.abs)) < sTol) {
          reason = 'step converged';
          break;
        }
        continue;
      }
    }
    mu *= nu;
    nu *= 2;
    options.onIteration?.({ iteration, energy: lin.energy, terms: lin.terms, damping: mu, accepted });
    if (mu > 1e16) {
      reason = 'stalled';
      break;
    }
  }
  return { state, energy: lin.energy, terms: lin.terms, initialEnergy, iterations: iteration, reason };
}
