/**
 * Geman–McClure on a squared error `s` (in units of the noise), confidence `c`, scale `tau2` = τ²:
 * ρ(s) = c·τ²·s / (τ² + s). Levenberg–Marquardt sees it as residuals r = k·e with the factor
 * k = √c·τ² / (τ² + s) on the error vector e (|e|² = s), held fixed for the step: then ½∇|r|² equals
 * ½∇ρ at the current point (iteratively reweighted least squares), and |r|² ≤ ρ.
 */
export function gemanMcClure(s: number, c: number, tau2: number): number {
  return (c * tau2 * s) / (tau2 + s);
}

/** The residual factor k = √c·τ² / (τ² + s) of {@link gemanMcClure} for squared error `s`. */
export function gemanMcClureFactor(s: number, c: number, tau2: number): number {
  return (Math.sqrt(c) * tau2) / (tau2 + s);
}
